//! Importing an FMU archive: unpack it safely, read and check its model description, and only
//! when the importer has checked everything else too, load its linux64 binary.

use crate::archive::{Limits, Unpacked, unpack};
use crate::error::{Error, Result, Within};
use fmi2_import::{Instance, Library};
use model_description::{Breach, ModelDescription, ScalarVariable};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The largest modelDescription.xml read, in bytes (large generated models reach tens of MB).
const MAX_MODEL_DESCRIPTION_BYTES: u64 = 256 << 20;

/// How strictly an FMU's model description is held to the standard.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Conformance {
    /// Refuse what would make a run wrong or unsafe, warn about the rest (what fmpy, libcosim and
    /// FMI Library run, this master runs).
    #[default]
    Lenient,
    /// Refuse every rule broken (`--strict`).
    Strict,
}

impl Conformance {
    /// [`Conformance::Strict`] when `strict`, else the default.
    pub fn strict_if(strict: bool) -> Conformance {
        if strict { Conformance::Strict } else { Conformance::Lenient }
    }
}

/// One imported FMU, shared by all its instances.
pub struct Fmu {
    /// The `.fmu` archive it was read from.
    pub path: PathBuf,
    /// Its checked model description.
    pub description: ModelDescription,
    /// Its Co-Simulation model identifier, the binary's name.
    pub model_identifier: String,
    /// The rules of FMI 2.0 its description breaks that the master does not act on.
    pub warnings: Vec<Breach>,
    /// What messages call it: the path the user gave, or its place in a system archive.
    pub shown: String,
    binary: PathBuf,
    library: OnceLock<Arc<Library>>,
    // Declared last so it is removed after the library is closed.
    dir: Unpacked,
}

impl Fmu {
    /// Unpacks and checks an FMU without running any of its code.
    pub fn read(path: &Path, conformance: Conformance) -> Result<Fmu> {
        Fmu::read_as(path, &path.display().to_string(), conformance)
    }

    /// [`Fmu::read`] of an FMU that messages call `shown` (`system.ssp:resources/X.fmu` for one
    /// unpacked from a system, rather than its temporary path).
    pub fn read_as(path: &Path, shown: &str, conformance: Conformance) -> Result<Fmu> {
        let dir = unpack(path, Limits::default()).map_err(|e| Error::Fmu(format!("{shown}: {e}")))?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = crate::ssp::read_bounded(&md_path, MAX_MODEL_DESCRIPTION_BYTES)
            .map_err(|e| Error::Fmu(format!("{shown} has no readable modelDescription.xml: {e}")))?;
        let (description, warnings) = match conformance {
            Conformance::Lenient => ModelDescription::parse_lenient(&xml),
            Conformance::Strict => ModelDescription::parse_checked(&xml).map(|md| (md, Vec::new())),
        }
        .map_err(|e| Error::Fmu(format!("{shown}: modelDescription.xml is refused: {e}")))?;
        let Some(cs) = description.co_simulation.as_ref() else {
            return Err(Error::Fmu(format!("{shown}: no CoSimulation element")));
        };
        if cs.needs_execution_tool {
            return Err(Error::Fmu(format!("{shown}: needs an execution tool, which this master cannot provide")));
        }
        let model_identifier = cs.model_identifier.clone();
        let binary = dir.path().join("binaries").join("linux64").join(format!("{model_identifier}.so"));
        if !std::fs::symlink_metadata(&binary).is_ok_and(|m| m.is_file()) {
            return Err(Error::Fmu(format!("{shown}: no binaries/linux64/{model_identifier}.so")));
        }
        Ok(Fmu {
            path: path.to_path_buf(),
            description,
            model_identifier,
            warnings,
            shown: shown.to_string(),
            binary,
            library: OnceLock::new(),
            dir,
        })
    }

    /// Loads the FMU's binary (runs its code: library constructors) and checks what it reports.
    pub fn load(&self) -> Result<()> {
        if self.library.get().is_some() {
            return Ok(());
        }
        let library = Library::open(&self.binary).within(|| &self.shown)?;
        let (version, platform) = (library.version(), library.types_platform());
        if version != "2.0" || platform != "default" {
            return Err(Error::Fmu(format!(
                "{}: binary reports FMI version '{version}' and platform '{platform}', expected 2.0 and default",
                self.shown
            )));
        }
        let _ = self.library.set(Arc::new(library));
        Ok(())
    }

    /// [`Fmu::read`], then [`Fmu::load`].
    pub fn open(path: &Path, conformance: Conformance) -> Result<Fmu> {
        let fmu = Fmu::read(path, conformance)?;
        fmu.load()?;
        Ok(fmu)
    }

    /// Its warnings as one line for a person (none if there are none), naming the file and, per
    /// rule broken, the rule, its section and how many cases there are, with the first few.
    pub fn warning_lines(&self) -> Vec<String> {
        if self.warnings.is_empty() {
            return Vec::new();
        }
        let file = &self.shown;
        let n = self.warnings.len();
        let rules: Vec<String> = self.warnings.iter().map(Breach::brief).collect();
        vec![format!(
            "{file} runs, although its modelDescription.xml breaks {n} rule{} of FMI 2.0 that the master does not act \
             on (--strict refuses it): {}",
            if n == 1 { "" } else { "s" },
            rules.join(" | ")
        )]
    }

    /// `file://` URI of the unpacked `resources/` folder, as fmi2Instantiate expects.
    pub fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.dir.path().display())
    }

    /// An instance called `name` (fmi2Instantiate); the binary must be loaded.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance> {
        let Some(library) = self.library.get() else {
            return Err(Error::Fmu(format!("{}: its binary is not loaded", self.shown)));
        };
        Ok(Instance::new(library.clone(), name, &self.description.guid, &self.resource_uri(), logging_on)?)
    }

    /// Its variable `name`, or an error naming the FMU.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable> {
        self.description
            .variable(name)
            .ok_or_else(|| Error::Setting(format!("{} has no variable '{name}'", self.model_identifier)))
    }
}
