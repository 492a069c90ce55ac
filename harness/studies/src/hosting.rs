//! A system run as its container (`lisa-acq container`) by a host stepping slower than the
//! system: what the full-sequence campaigns ([`crate::sequence::FullSequence`]) and the exact
//! single scan ([`crate::single_scan::Exact`]) share when they run hosted. Each run is configured
//! on the system as ever; every parameter of the container then takes the configured system's
//! value, and the host reads the container's outputs, named `<component>.<variable>` as the
//! system's variables they stand for.

use crate::error::{Result, fail};
use master::{Coupling, System, Variable};
use std::path::PathBuf;

/// Where a campaign's system runs: its container, in a host at its own step.
#[derive(Debug, Clone)]
pub struct InHost {
    /// The container of the system (Arm.fmu, Constellation.fmu, SingleScan.fmu of
    /// `lisa-acq package`), or a host system (`.ssp`, `.ssd`) holding it as its component
    /// [`CONTAINER`] beside components of the system's own (an open arm's AttitudeControls),
    /// which are configured as the system's of their names.
    pub container: PathBuf,
    /// The host's communication step [s].
    pub step: f64,
}

/// The name of the container in a host system of [`InHost`].
pub const CONTAINER: &str = "container";

impl InHost {
    /// Adds the container and the host's step to a campaign's description; only hosted
    /// campaigns carry them, so that the system's own still resume.
    pub fn describe(&self, d: &mut serde_json::Value) -> Result<()> {
        d["container"] = self.container.file_name().map(|f| f.to_string_lossy().to_string()).into();
        d["container_identity"] = master::identity(&self.container, &[])?.into();
        d["host_step"] = self.step.into();
        Ok(())
    }
}

/// A container loaded as a system of one component, or a host system holding it, with the
/// parameters it takes from the configured system.
pub struct Hosted {
    /// The host's system, which the host's master steps.
    pub system: System,
    /// The host's communication step [s].
    pub step: f64,
    /// The container's component in it.
    component: String,
    /// Its parameters, each with the configured system's variable that gives its value.
    parameters: Vec<(String, String)>,
}

impl Hosted {
    /// Loads the container of `host` for the system `inner`. What the campaign would choose for
    /// the system itself, a step other than its file's and a coupling, is the container's own
    /// inside, so it is refused rather than ignored.
    pub fn load(host: &InHost, inner: &System, step: Option<f64>, coupling: Coupling) -> Result<Hosted> {
        let at = host.container.display();
        if let Some(step) = step {
            fail!(Study, "{at}: the container steps its system at its own step, not at {step} s");
        }
        if coupling != Coupling::default() {
            fail!(Study, "{at}: the container couples its system as it was made, not with {}", coupling.name());
        }
        let outer = master::simulate::load(&host.container, &[], &[], master::Conformance::default())?;
        let c = match outer.components.iter().find(|c| c.name == CONTAINER) {
            Some(c) => c,
            None if outer.components.len() == 1 => &outer.components[0],
            None => fail!(Study, "{at}: no component '{CONTAINER}'"),
        };
        let is_parameter = |d: &&master::Declaration| d.causality == model_description::Causality::Parameter;
        let mut parameters: Vec<(String, String)> = c
            .fmu
            .variables
            .iter()
            .filter(is_parameter)
            .map(|d| (format!("{}.{}", c.name, d.name), d.name.clone()))
            .collect();
        // The host's own components of the system's names take their parameters too.
        for k in outer.components.iter().filter(|k| k.name != c.name) {
            for d in k.fmu.variables.iter().filter(is_parameter) {
                let path = format!("{}.{}", k.name, d.name);
                if inner.variable(&path).is_ok() {
                    parameters.push((path.clone(), path));
                }
            }
        }
        let component = c.name.clone();
        Ok(Hosted { system: outer, step: host.step, component, parameters })
    }

    /// The name in the host of what the container calls `name` (an inner component or one of
    /// the inner system's variables).
    pub fn named(&self, name: &str) -> String {
        format!("{}.{name}", self.component)
    }

    /// The host's variable that stands for the variable `v` of the system `inner`.
    pub fn variable(&self, inner: &System, v: &Variable) -> Result<Variable> {
        Ok(self.system.variable(&self.named(&inner.name_of(v)))?)
    }

    /// Sets every parameter of the container to the value the configured system `inner` gives
    /// it; what the system leaves to its FMUs' defaults the container leaves to its own.
    pub fn configure(&mut self, inner: &System) -> Result<()> {
        for (outer, inner_path) in &self.parameters {
            if let Some(value) = inner.parameter(inner_path)? {
                self.system.set(outer, value)?;
            }
        }
        Ok(())
    }
}
