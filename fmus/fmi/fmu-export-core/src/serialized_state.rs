//! The serialized FMU state (fmi2SerializeFMUstate, fmi3SerializeFMUState and their inverses):
//! its format, and every check a buffer from outside passes before its core is used.
//!
//! Each ABI writes its own header ([`Abi::STATE_MAGIC`]) and layout version: the cores of the two
//! ABIs differ in their state machine, so a state serialized through one is refused by the other,
//! with a message saying so, rather than decoded into states it does not have.

use crate::calls::in_range;
use crate::instance::{Abi, Saved, StateMachine};
use crate::{BaseType, Causality, MAX_TIME, Model, Variables};

/// Serialized form: `A::STATE_MAGIC`, then (format version, model identifier, GUID, core) in
/// postcard, then the CRC-32 of everything before it, so that a state is never restored into a
/// different model, ABI, layout or version, and a damaged buffer is refused before it is decoded.
pub fn encode<M: Model, A: Abi>(core: &Saved<M, A::State>) -> Result<Vec<u8>, String> {
    let mut out = A::STATE_MAGIC.to_vec();
    let interface = core.vars.interface();
    out = postcard::to_extend(&(A::STATE_FORMAT, &interface.model_identifier, &interface.guid, core), out)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// The inverse of [`encode`], with every check made before the core is trusted: among them, that
/// it was saved by an FMU of the interface of `current`, the variables of the instance restoring it.
pub fn decode<M: Model, A: Abi>(bytes: &[u8], current: &M::Variables) -> Result<Saved<M, A::State>, String> {
    let magic = A::STATE_MAGIC;
    let body_len = bytes.len().checked_sub(4).filter(|&n| n >= magic.len());
    let Some(body_len) = body_len.filter(|_| bytes.starts_with(magic)) else {
        if let Some((_, standard)) = A::FOREIGN_STATES.iter().find(|(m, _)| bytes.starts_with(&m[..])) {
            return Err(format!(
                "this state was serialized through the {standard} interface; the {} interface restores only its own",
                A::STANDARD
            ));
        }
        return Err("not a serialized state of a lisa-acq FMU (no header)".to_string());
    };
    let (body, crc) = bytes.split_at(body_len);
    if crc32fast::hash(body).to_le_bytes() != crc {
        return Err("serialized state is damaged (checksum mismatch)".to_string());
    }
    let (format, id, guid, mut core): (u32, String, String, Saved<M, A::State>) =
        postcard::from_bytes(&body[magic.len()..]).map_err(|e| format!("serialized state cannot be decoded: {e}"))?;
    if format != A::STATE_FORMAT {
        return Err(format!("serialized state has format {format}, this FMU reads {}", A::STATE_FORMAT));
    }
    let interface = current.interface();
    if id != interface.model_identifier || guid != interface.guid {
        // The names come from outside: shown cut short.
        let shown = |s: &str| s.chars().take(64).collect::<String>();
        return Err(format!("state was serialized by {} {}, not by this FMU", shown(&id), shown(&guid)));
    }
    core.vars.adopt(current);
    if core.vars.interface() != interface || !core.vars.consistent() {
        return Err("serialized state holds variables that are not this FMU's".to_string());
    }
    check_core::<M, A::State>(&core)?;
    Ok(core)
}

/// What a decoded core must satisfy to be used: the times the layer accepts and every parameter
/// and input within its declared range.
fn check_core<M: Model, S: StateMachine>(core: &Saved<M, S>) -> Result<(), String> {
    let times = [Some(core.time), Some(core.start_time), core.stop_time];
    if times.iter().flatten().any(|t| !(t.abs() <= MAX_TIME)) || core.time < core.start_time {
        return Err(format!("serialized state has times outside the accepted range ({} s)", core.time));
    }
    if !core.state.restorable() {
        return Err(format!("serialized state is in state {:?}, which this FMU never enters", core.state));
    }
    for info in core.vars.interface().table.iter() {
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
