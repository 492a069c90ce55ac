//! The serialized FMU state (fmi2SerializeFMUstate, fmi2DeSerializeFMUstate): its format, and
//! every check a buffer from outside passes before its core is used.

use crate::abi::in_range;
use crate::instance::{Core, State};
use crate::{BaseType, Causality, MAX_TIME, Model, Variables};

/// First bytes of every serialized state.
pub const STATE_MAGIC: &[u8; 8] = b"LISAACQS";
/// Version of the serialized layout; bumped whenever `Core` or a model's state changes shape.
const STATE_FORMAT: u32 = 1;

/// Serialized form: `STATE_MAGIC`, then (format version, model identifier, GUID, core) in
/// postcard, then the CRC-32 of everything before it, so that a state is never restored into a
/// different model, layout or version, and a damaged buffer is refused before it is decoded.
pub(crate) fn encode<M: Model>(core: &Core<M>) -> Result<Vec<u8>, String> {
    let mut out = STATE_MAGIC.to_vec();
    out = postcard::to_extend(&(STATE_FORMAT, M::Variables::MODEL_IDENTIFIER, M::Variables::GUID, core), out)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// The inverse of [`encode`], with every check made before the core is trusted.
pub(crate) fn decode<M: Model>(bytes: &[u8]) -> Result<Core<M>, String> {
    let body_len = bytes.len().checked_sub(4).filter(|&n| n >= STATE_MAGIC.len());
    let Some(body_len) = body_len.filter(|_| bytes.starts_with(STATE_MAGIC)) else {
        return Err("not a serialized state of a lisa-acq FMU (no header)".to_string());
    };
    let (body, crc) = bytes.split_at(body_len);
    if crc32fast::hash(body).to_le_bytes() != crc {
        return Err("serialized state is damaged (checksum mismatch)".to_string());
    }
    let (format, id, guid, core): (u32, String, String, Core<M>) = postcard::from_bytes(&body[STATE_MAGIC.len()..])
        .map_err(|e| format!("serialized state cannot be decoded: {e}"))?;
    if format != STATE_FORMAT {
        return Err(format!("serialized state has format {format}, this FMU reads {STATE_FORMAT}"));
    }
    if id != M::Variables::MODEL_IDENTIFIER || guid != M::Variables::GUID {
        return Err(format!("state was serialized by {id} {guid}, not by this FMU"));
    }
    check_core(&core)?;
    Ok(core)
}

/// Decodes and checks a serialized state of model `M` as fmi2DeSerializeFMUstate does, without an
/// instance: the entry point of the fuzzer's state targets.
pub fn check_serialized_state<M: Model>(bytes: &[u8]) -> Result<(), String> {
    decode::<M>(bytes).map(|_| ())
}

/// What a decoded core must satisfy to be used: the times the layer accepts and every parameter
/// and input within its declared range.
fn check_core<M: Model>(core: &Core<M>) -> Result<(), String> {
    let times = [Some(core.time), Some(core.start_time), core.stop_time];
    if times.iter().flatten().any(|t| !(t.abs() <= MAX_TIME)) || core.time < core.start_time {
        return Err(format!("serialized state has times outside the accepted range ({} s)", core.time));
    }
    if matches!(core.state, State::StepInProgress | State::StepCanceled) {
        return Err(format!("serialized state is in state {:?}, which this FMU never enters", core.state));
    }
    for info in M::Variables::TABLE {
        if !matches!(info.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        match info.base_type {
            BaseType::Real => in_range(info, core.vars.get_real(info.value_reference)),
            BaseType::Integer | BaseType::Enumeration => {
                in_range(info, core.vars.get_integer(info.value_reference) as f64)
            }
            BaseType::Boolean | BaseType::String => Ok(()),
        }
        .map_err(|e| format!("serialized state: {e}"))?;
    }
    Ok(())
}
