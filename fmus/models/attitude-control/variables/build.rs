//! The variables of AttitudeControl from its description: the XML stays the single source of truth.

fn main() {
    fmu_codegen::variables("AttitudeControl");
}
