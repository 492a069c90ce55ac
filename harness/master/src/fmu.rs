//! Importing an FMU archive: unpack it safely, read and check its model description before any of
//! its code is loaded, then load its linux64 binary.

use crate::archive::{unpack, Limits};
use anyhow::{bail, Context, Result};
use fmi2_import::{Instance, Library};
use model_description::{ModelDescription, ScalarVariable};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tempfile::TempDir;

/// One imported FMU, shared by all its instances.
pub struct Fmu {
    pub path: PathBuf,
    pub description: ModelDescription,
    pub model_identifier: String,
    library: Arc<Library>,
    // Declared last so it is removed after the library is closed.
    dir: TempDir,
}

impl Fmu {
    pub fn open(path: &Path) -> Result<Fmu> {
        let dir = unpack(path, Limits::default())?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .with_context(|| format!("{} has no readable modelDescription.xml", path.display()))?;
        let description = ModelDescription::parse_checked(&xml)
            .with_context(|| format!("{}: modelDescription.xml", path.display()))?;
        let cs = description.co_simulation.as_ref().context("checked: CoSimulation present")?;
        if cs.needs_execution_tool {
            bail!("{}: needs an execution tool, which this master cannot provide", path.display());
        }
        let model_identifier = cs.model_identifier.clone();
        let binary = dir.path().join("binaries").join("linux64").join(format!("{model_identifier}.so"));
        if !binary.is_file() {
            bail!("{}: no binaries/linux64/{model_identifier}.so", path.display());
        }
        let library = Library::open(&binary).map_err(anyhow::Error::msg)?;
        let (version, platform) = (library.version(), library.types_platform());
        if version != "2.0" || platform != "default" {
            bail!(
                "{}: binary reports FMI version '{version}' and platform '{platform}', expected 2.0 and default",
                path.display()
            );
        }
        Ok(Fmu { path: path.to_path_buf(), description, model_identifier, library: Arc::new(library), dir })
    }

    /// `file://` URI of the unpacked `resources/` folder, as fmi2Instantiate expects.
    pub fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.dir.path().display())
    }

    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance> {
        Ok(Instance::new(self.library.clone(), name, &self.description.guid, &self.resource_uri(), logging_on)?)
    }

    pub fn variable(&self, name: &str) -> Result<&ScalarVariable> {
        self.description.variable(name).with_context(|| format!("{} has no variable '{name}'", self.model_identifier))
    }
}
