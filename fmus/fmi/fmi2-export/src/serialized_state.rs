//! The serialized FMU state of the FMI 2.0 interface (fmi2SerializeFMUstate,
//! fmi2DeSerializeFMUstate): the export core's format ([`fmu_export_core::serialized_state`]) with
//! FMI 2.0's header.

use crate::instance::Fmi2;
use crate::{Model, Variables};
use fmu_export_core::instance::Abi;

/// First bytes of every state the FMI 2.0 interface serializes.
pub const STATE_MAGIC: &[u8; 8] = Fmi2::STATE_MAGIC;

/// Decodes and checks a serialized state of model `M` as fmi2DeSerializeFMUstate does, against
/// the variables of a new instance without resources: the entry point of the fuzzer's state
/// targets.
pub fn check_serialized_state<M: Model>(bytes: &[u8]) -> Result<(), String> {
    let current = M::Variables::instantiate(None).map_err(|e| e.to_string())?;
    fmu_export_core::serialized_state::decode::<M, Fmi2>(bytes, &current).map(|_| ())
}
