//! Builds the four FMUs and packs them, with the `.ssp` systems, into `lisa_acq/data/`, which the
//! wheel carries: `pip install ./python` on a fresh clone needs nothing built before. The FMUs are
//! the ones `lisa-acq package` makes (the portable build, or the native one where it cannot be
//! made, said as a warning), from the same cargo workspace.

use anyhow::{Context, Result};
use std::path::Path;

fn main() -> Result<()> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let workspace = here.parent().context("python/ lies in the lisa-acq workspace")?;
    for input in ["fmus", "physics", "modeldescriptions", "systems", "harness/packaging", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={}", workspace.join(input).display());
    }
    let libraries = packaging::portable::build(workspace).or_else(|e| {
        println!("cargo:warning=the portable build of the FMUs failed ({e:#}); the wheel carries native ones");
        packaging::portable::build_native(workspace)
    })?;
    let data = here.join("lisa_acq").join("data");
    for packed in packaging::package_all(&libraries, &data)? {
        if let Some(beyond) = packed.needs.map(|n| n.beyond_floor()).filter(|b| !b.is_empty()) {
            println!("cargo:warning={} is not portable: {}", packed.path.display(), beyond.join(", "));
        }
    }
    Ok(())
}
