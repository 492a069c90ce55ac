//! The variables of FarFieldLink from its description: the XML stays the single source of truth.

fn main() {
    fmu_codegen::variables("FarFieldLink");
}
