//! Everything lisa-acq reads from outside, each as a function of arbitrary bytes: what the
//! coverage-guided fuzzer (`fuzz/libfuzzer`) drives and the corpus replay test runs again. Each
//! must return, with a value or a clean error, for any input: no panic, no hang, no allocation
//! beyond a bound of the input's size.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use far_field_link::FarFieldLink;
use std::path::Path;

/// A modelDescription.xml, parsed and checked against the standard's rules.
pub fn model_description(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = model_description::ModelDescription::parse_checked(text);
    }
}

/// An SSP system structure description (.ssd).
pub fn system_description(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = master::ssp::parse_description(text, Path::new("fuzz.ssd"));
    }
}

/// An SSP parameter set (.ssv), with every parameter's value read.
pub fn parameter_values(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(set) = master::ssp::parse_parameter_set(text, Path::new("fuzz.ssv"))
    {
        for p in &set.parameters.parameters {
            let _ = p.value();
        }
    }
}

/// A serialized FMU state as an importer hands it to fmi2DeSerializeFMUstate.
pub fn serialized_state(data: &[u8]) {
    let _ = fmi2_export::serialized_state::check_serialized_state::<FarFieldLink>(data);
}

/// The payload of a serialized state, sealed with a valid header and checksum, so that the
/// fuzzer reaches the decoder and the checks behind the checksum (which a random change of a
/// sealed state never passes).
pub fn state_payload(data: &[u8]) {
    let mut sealed = fmi2_export::serialized_state::STATE_MAGIC.to_vec();
    sealed.extend_from_slice(data);
    let crc = crc32fast::hash(&sealed);
    sealed.extend_from_slice(&crc.to_le_bytes());
    let _ = fmi2_export::serialized_state::check_serialized_state::<FarFieldLink>(&sealed);
}

/// A fuzz target: any bytes in, nothing out but by panicking (which is the failure).
pub type Target = fn(&[u8]);

/// Every target by name: the name is its corpus directory, `fuzz/corpus/<name>/`.
pub const TARGETS: &[(&str, Target)] = &[
    ("model_description", model_description),
    ("system_description", system_description),
    ("parameter_values", parameter_values),
    ("serialized_state", serialized_state),
    ("state_payload", state_payload),
];
