//! `lisa-acq container`: any system the master runs, packed as one Co-Simulation FMU for a host
//! that steps slower than its components need.
//!
//! The archive holds the container's binary (`lisa-acq-container`, built once for every system)
//! under its model identifier, the model description of its variables, and under `resources/`
//! the system as the run would configure it (its FMUs inside, the `--set` values bound) and the
//! description the binary reads when it is instantiated (`container-description`).

use crate::error::{Error, Result, io};
use crate::portable::{Needs, platform_element};
use container_description::{DESCRIPTION, Description, SYSTEM};
use master::{Conformance, Coupling, Setting, Standard};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// The container's binary as cargo builds it.
pub const LIBRARY: &str = "liblisa_acq_container.so";

/// What to pack.
#[derive(Debug, Clone)]
pub struct ContainerOptions {
    /// The system: an `.ssp`, or an `.ssd` with its FMUs.
    pub system: PathBuf,
    /// Where FMUs a system names but does not hold are taken from.
    pub fmu_dirs: Vec<PathBuf>,
    /// Values bound to parameters and input starts, over the system's own.
    pub settings: Vec<Setting>,
    /// How the master couples the components inside.
    pub coupling: Coupling,
    /// The inner step [s]; `None`: the system's.
    pub step: Option<f64>,
    /// The standard of the container.
    pub standard: Standard,
    /// Its model identifier; `None`: the system's name, made a C identifier.
    pub model_identifier: Option<String>,
    /// How strictly the components' descriptions are held to their standard.
    pub conformance: Conformance,
}

/// A container written.
pub struct Packed {
    /// The archive.
    pub path: PathBuf,
    /// Its model identifier.
    pub model_identifier: String,
    /// Its variables.
    pub variables: usize,
    /// The component variables it does not expose, each with why.
    pub left_out: Vec<String>,
    /// What its binary needs of the host.
    pub needs: Needs,
}

/// A system's name made a C identifier: what is not a letter, digit or `_` becomes `_`.
fn identifier_of(name: &str) -> String {
    let mut id: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        id.insert(0, '_');
    }
    id
}

/// Packs the container of `o.system` into `out`, its binary taken from `library`.
pub fn write(o: &ContainerOptions, library: &Path, out: &Path) -> Result<Packed> {
    let binary = std::fs::read(library).map_err(io(format!(
        "cannot read the container's binary {} (build it: cargo build --release)",
        library.display()
    )))?;
    write_with(o, binary, &library.display().to_string(), out)
}

/// The container's binary inside a container archive (every container holds the same one),
/// for a tool that carries containers but not the binary alone (the Python package).
pub fn binary_of(container: &Path) -> Result<Vec<u8>> {
    let file = std::fs::File::open(container).map_err(io(format!("cannot open {}", container.display())))?;
    let bad = |why: String| Error::Missing(format!("{}: {why}", container.display()));
    let mut zip = zip::ZipArchive::new(file).map_err(|e| bad(format!("not a zip archive ({e})")))?;
    let name = (0..zip.len())
        .filter_map(|i| zip.name_for_index(i).map(str::to_string))
        .find(|n| n.starts_with("binaries/") && n.ends_with(".so"))
        .ok_or_else(|| bad("holds no binary".into()))?;
    let mut entry = zip.by_name(&name).map_err(|e| bad(format!("cannot read {name} ({e})")))?;
    // A container's binary is a few megabytes; more is not one.
    const MOST: u64 = 256 << 20;
    if entry.size() > MOST {
        return Err(bad(format!("{name} is larger than {MOST} bytes")));
    }
    let mut bytes = Vec::with_capacity(entry.size() as usize);
    std::io::Read::read_to_end(&mut std::io::Read::take(&mut entry, MOST), &mut bytes)
        .map_err(io(format!("cannot read {name} of {}", container.display())))?;
    Ok(bytes)
}

/// [`write`] with the binary given, `shown` naming where it came from.
pub fn write_with(o: &ContainerOptions, binary: Vec<u8>, shown: &str, out: &Path) -> Result<Packed> {
    let mut system = master::simulate::load(&o.system, &o.fmu_dirs, &o.settings, o.conformance)?;
    output_files::check(&[("--out", out)], &system.inputs)?;
    o.coupling.apply(&mut system);
    let step = match o.step {
        Some(step) => step,
        None => system.step_size.ok_or_else(|| {
            Error::Missing(format!("{} states no step size: give the inner step (--step)", o.system.display()))
        })?,
    };
    // The master's one rule, here, where the CLI and Python both make containers: a step its
    // integer clock cannot keep would be refused only when the container is instantiated.
    let source = if o.step.is_some() { master::StepSource::Given } else { master::StepSource::File(&o.system) };
    master::step_ns(step, source)?;
    let id = o.model_identifier.clone().unwrap_or_else(|| identifier_of(&system.name));
    let made = Description::of_system(&system, &id, step, o.coupling)?;
    let ssp = system.to_ssp(step)?;
    let needs = Needs::read(&binary).map_err(|why| Error::Binary(format!("{shown}: {why}")))?;
    let measured = (!needs.beyond_floor().is_empty()).then_some(&needs);
    let platform = platform_element(o.standard.platform(), measured);
    let xml = made.description.model_description(o.standard, &platform);
    let deflate = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    // The system's archive holds FMUs, already compressed.
    let stored = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let mut files = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes(), deflate),
        (format!("binaries/{}/{id}.so", o.standard.platform()), binary, deflate.unix_permissions(0o755)),
        (format!("resources/{DESCRIPTION}"), made.description.to_json().into_bytes(), deflate),
        (format!("resources/{SYSTEM}"), ssp, stored),
    ];
    if o.standard == Standard::Fmi3 {
        files.push(("documentation/licenses/license.txt".to_string(), crate::LICENSE.as_bytes().to_vec(), deflate));
    }
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let packing =
        |e: zip::result::ZipError| Error::Io { context: format!("cannot pack {}", out.display()), io: e.into() };
    for (name, bytes, options) in files {
        zip.start_file(name, options).map_err(packing)?;
        zip.write_all(&bytes).map_err(|e| packing(e.into()))?;
    }
    let archive = zip.finish().map_err(packing)?.into_inner();
    output_files::write(out, archive)?;
    Ok(Packed {
        path: out.to_path_buf(),
        model_identifier: id,
        variables: made.description.variables.len(),
        left_out: made.left_out,
        needs,
    })
}

#[cfg(test)]
mod tests {
    use super::identifier_of;

    #[test]
    fn a_system_name_becomes_a_c_identifier() {
        assert_eq!(identifier_of("arm"), "arm");
        assert_eq!(identifier_of("single scan-2"), "single_scan_2");
        assert_eq!(identifier_of("3arms"), "_3arms");
    }
}
