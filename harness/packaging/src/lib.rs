//! What `lisa-acq package` does: packs each model's release cdylib into a standard `.fmu` for
//! FMI 2.0 and another for FMI 3.0, and the systems of `systems/` into `.ssp` archives holding
//! the FMUs they name, once per standard.
//!
//! An FMI 2.0 archive holds `modelDescription.xml` (the file in `modeldescriptions/`, verbatim,
//! when the binary keeps to the platform floor the file states), `binaries/linux64/<id>.so` and
//! `documentation/index.html`, generated from the description, the model's documentation
//! fragment and what the binary was measured to need of its host ([`portable`]). An FMI 3.0
//! archive holds the description generated from the same file (with the platform as an
//! `Annotation`), the same binary (it exports both standards' functions, whose names never
//! collide) under `binaries/x86_64-linux/`, the documentation and `documentation/licenses/`.
//! The systems are also packed as containers ([`container`], [`CONTAINERS`]).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod container;
mod error;
pub mod portable;
pub use error::{Error, Result};

use crate::error::io;
use crate::portable::{Needs, platform_element};
use model_description::{ModelDescription, ScalarVariable};
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// The files that make up one FMU, from its model's variables crate (which checked the
/// description when it was built).
#[derive(Debug, Clone, Copy)]
pub struct ModelFiles {
    /// The Co-Simulation model identifier.
    pub model_identifier: &'static str,
    /// `modeldescriptions/<modelIdentifier>.xml`, verbatim.
    pub model_description: &'static str,
    /// The FMI 3.0 description generated from it.
    pub model_description_3: &'static str,
    /// `modeldescriptions/<modelIdentifier>.html`, the model's documentation fragment.
    pub documentation: &'static str,
    /// The cdylib cargo builds for the model crate: `lib<snake_case>.so`.
    pub library: &'static str,
}

macro_rules! model_files {
    ($($variables:ident),*) => {
        [$(ModelFiles {
            model_identifier: $variables::MODEL_IDENTIFIER,
            model_description: $variables::MODEL_DESCRIPTION,
            model_description_3: $variables::MODEL_DESCRIPTION_3,
            documentation: $variables::DOCUMENTATION,
            library: $variables::LIBRARY,
        }),*]
    };
}

/// Every model of the project.
pub const MODELS: [ModelFiles; 4] = model_files!(
    acquisition_camera_variables,
    attitude_control_variables,
    far_field_link_variables,
    ifp_mirror_variables
);

/// An archive written, with what its binary needs of the host (none for a system).
pub struct Packed {
    /// The archive.
    pub path: PathBuf,
    /// What its binary needs of the host.
    pub needs: Option<Needs>,
}

/// The standard an archive is packed for: the master's, which knows its `binaries/` folder.
pub use master::Standard;

/// The project's license, which FMI 3.0 archives carry in `documentation/licenses/`.
const LICENSE: &str = include_str!("../../../LICENSE");

/// Packs every model of the project, then the systems, for FMI 2.0 into `out` and for FMI 3.0
/// into `out3`; returns the archives written.
pub fn package_all(lib_dir: &Path, out: &Path, out3: &Path) -> Result<Vec<Packed>> {
    let mut written = Vec::new();
    for (standard, dir) in [(Standard::Fmi2, out), (Standard::Fmi3, out3)] {
        std::fs::create_dir_all(dir).map_err(io(format!("cannot create {}", dir.display())))?;
        for m in &MODELS {
            written.push(package_one(m, lib_dir, dir, standard)?);
        }
        for (name, ssd) in SYSTEMS {
            written.push(Packed { path: package_system(name, ssd, dir)?, needs: None });
        }
        for (name, id) in CONTAINERS {
            let options = container::ContainerOptions {
                system: dir.join(format!("{name}.ssp")),
                fmu_dirs: Vec::new(),
                settings: Vec::new(),
                coupling: master::Coupling::default(),
                step: None,
                standard,
                model_identifier: Some(id.to_string()),
                conformance: master::Conformance::Strict,
            };
            let packed = container::write(&options, &lib_dir.join(container::LIBRARY), &dir.join(format!("{id}.fmu")))?;
            written.push(Packed { path: packed.path, needs: Some(packed.needs) });
        }
    }
    Ok(written)
}

/// The systems also packed as containers, with their model identifiers: for a host that steps
/// slower than the camera needs.
pub const CONTAINERS: [(&str, &str); 5] = [
    ("arm", "Arm"),
    ("constellation", "Constellation"),
    ("single_scan", "SingleScan"),
    ("arm_open", "ArmOpen"),
    ("constellation_open", "ConstellationOpen"),
];

/// The system descriptions of `systems/`, packed as `.ssp` next to the FMUs.
pub const SYSTEMS: [(&str, &str); 5] = [
    ("arm", include_str!("../../../systems/arm.ssd")),
    ("constellation", include_str!("../../../systems/constellation.ssd")),
    ("single_scan", include_str!("../../../systems/single_scan.ssd")),
    ("arm_open", include_str!("../../../systems/arm_open.ssd")),
    ("constellation_open", include_str!("../../../systems/constellation_open.ssd")),
];

/// `<name>.ssp`: `SystemStructure.ssd` and, under `resources/`, every FMU it names.
fn package_system(name: &str, ssd: &str, out: &Path) -> Result<PathBuf> {
    let path = out.join(format!("{name}.ssp"));
    write_atomically(&path, |file| {
        let mut zip = zip::ZipWriter::new(file);
        let deflate = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", deflate)?;
        zip.write_all(ssd.as_bytes())?;
        for m in MODELS {
            let resource = format!("resources/{}.fmu", m.model_identifier);
            if ssd.contains(&format!("source=\"{resource}\"")) {
                let bytes = std::fs::read(out.join(format!("{}.fmu", m.model_identifier)))?;
                // Stored, not deflated: an FMU is already compressed.
                zip.start_file(
                    resource.as_str(),
                    SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored),
                )?;
                zip.write_all(&bytes)?;
            }
        }
        zip.finish()?;
        Ok(())
    })?;
    Ok(path)
}

fn package_one(m: &ModelFiles, lib_dir: &Path, out: &Path, standard: Standard) -> Result<Packed> {
    let id = m.model_identifier;
    let md = ModelDescription::parse_checked(m.model_description)
        .map_err(|e| Error::Missing(format!("modeldescriptions/{id}.xml: {e}")))?;
    let lib = lib_dir.join(m.library);
    if !lib.is_file() {
        return Err(Error::Missing(format!(
            "{} not found: build the FMU libraries first (cargo build --release)",
            lib.display()
        )));
    }
    let binary = std::fs::read(&lib).map_err(io(format!("cannot read {}", lib.display())))?;
    let needs = Needs::read(&binary).map_err(|why| Error::Binary(format!("{}: {why}", lib.display())))?;
    // A binary that misses the floor is still packed (a native build where the portable one
    // could not be made), but its description says what it really needs.
    let measured = (!needs.beyond_floor().is_empty()).then_some(&needs);
    let platform_of = |measured| platform_element(standard.platform(), measured);
    let xml = match standard {
        Standard::Fmi2 => m.model_description.replace(&platform_of(None), &platform_of(measured)),
        Standard::Fmi3 => m.model_description_3.replace(
            "</fmiModelDescription>",
            &format!(
                "  <Annotations>\n    <Annotation type=\"lisa-acq\">{}</Annotation>\n  </Annotations>\n</fmiModelDescription>",
                platform_of(measured)
            ),
        ),
    };
    let platform = platform_sentence(&needs, standard);
    let path = out.join(format!("{id}.fmu"));
    write_atomically(&path, |file| {
        let mut zip = zip::ZipWriter::new(file);
        let deflate = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        let executable = deflate.unix_permissions(0o755);
        let mut files = vec![
            ("modelDescription.xml".to_string(), xml.into_bytes(), deflate),
            (format!("binaries/{}/{id}.so", standard.platform()), binary, executable),
            (
                "documentation/index.html".to_string(),
                documentation(&md, m.documentation, &platform, standard).into_bytes(),
                deflate,
            ),
        ];
        if standard == Standard::Fmi3 {
            files.push(("documentation/licenses/license.txt".to_string(), LICENSE.as_bytes().to_vec(), deflate));
        }
        for (name, bytes, options) in files {
            zip.start_file(name, options)?;
            zip.write_all(&bytes)?;
        }
        zip.finish()?;
        Ok(())
    })?;
    Ok(Packed { path, needs: Some(needs) })
}

/// Where the archive's binary loads, for its documentation.
fn platform_sentence(needs: &Needs, standard: Standard) -> String {
    let beyond = needs.beyond_floor();
    let floor = if beyond.is_empty() {
        format!("within the {} floor, so it loads on {}", crate::portable::FLOOR, crate::portable::LOADS_ON)
    } else {
        format!(
            "a native build beyond the {} floor ({}): it loads only where glibc is at least as new",
            crate::portable::FLOOR,
            beyond.join(", ")
        )
    };
    format!("<code>binaries/{}</code> {}: {floor}.", standard.platform(), escape(&needs.summary()))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn start_text(v: &ScalarVariable) -> String {
    use model_description::Start;
    match v.start() {
        Some(Start::Real(x)) => format!("{x:e}"),
        Some(Start::Integer(i)) => i.to_string(),
        Some(Start::Boolean(b)) => b.to_string(),
        Some(Start::String(s)) => format!("\"{}\"", escape(&s)),
        None => String::new(),
    }
}

/// `documentation/index.html`: the model's own text, then every variable with its unit,
/// causality, start value, the range the FMU accepts, and description (which names where the
/// default comes from).
pub fn documentation(md: &ModelDescription, fragment: &str, platform: &str, standard: Standard) -> String {
    let mut rows = String::new();
    for v in md.variables() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.value_reference,
            v.causality,
            v.variability,
            v.unit().map(escape).unwrap_or_default(),
            start_text(v),
            match v.range() {
                (min, max) if min.is_finite() || max.is_finite() => format!("[{min}, {max}]"),
                _ => String::new(),
            },
            escape(v.description.as_deref().unwrap_or(""))
        ));
    }
    let name = escape(&md.model_name);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;vertical-align:top}}</style>\n\
</head><body>\n<h1>{name}</h1>\n<p>{}</p>\n<p>{} Co-Simulation, {} <code>{}</code>, built by lisa-acq.</p>\n<p>{platform}</p>\n{fragment}\n\
<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>vr</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>accepted range</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        escape(md.description.as_deref().unwrap_or("")),
        standard.name(),
        if standard == Standard::Fmi2 { "GUID" } else { "instantiation token" },
        escape(&md.guid),
    )
}

/// Writes `path` through a temporary file renamed over it, so that a master loading the archive
/// meanwhile (a campaign starting its workers) sees the old file or the new one, never half of one.
fn write_atomically(path: &Path, write: impl FnOnce(std::fs::File) -> zip::result::ZipResult<()>) -> Result<()> {
    let partial = path.with_extension("partial");
    let file = std::fs::File::create(&partial).map_err(io(format!("cannot create {}", partial.display())))?;
    write(file).map_err(|e| Error::Io { context: format!("cannot write {}", partial.display()), io: e.into() })?;
    std::fs::rename(&partial, path).map_err(io(format!("cannot replace {}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_names_follow_cargo() {
        let ffl = MODELS.iter().find(|m| m.model_identifier == "FarFieldLink").unwrap();
        assert_eq!(ffl.library, "libfar_field_link.so");
    }

    #[test]
    fn documentation_lists_every_variable() {
        for m in MODELS {
            let md = ModelDescription::parse_checked(m.model_description).unwrap();
            let html = documentation(&md, m.documentation, "", Standard::Fmi3);
            for v in md.variables() {
                assert!(html.contains(&format!("<code>{}</code>", v.name)), "{}: {}", m.model_identifier, v.name);
            }
        }
    }
}
