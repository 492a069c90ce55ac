//! Any FMI 2.0 or FMI 3.0 Co-Simulation FMU or SSP system stepped by the fixed-step master, with a trace of
//! every output: `lisa-acq simulate` writes it to CSV, the Python package keeps it in memory. No
//! acquisition logic.

use crate::coupling::Coupling;
use crate::error::{Error, Result};
use crate::trace::Sink;
use crate::{Conformance, Master, Outcome, Progress, Setting, StepSource, StopWhen, System, Trace, step_ns};
use std::path::{Path, PathBuf};

/// What to simulate.
#[derive(Debug, Clone, Default)]
pub struct SimulationOptions {
    /// A `.fmu`, or an `.ssp`/`.ssd` system.
    pub path: PathBuf,
    /// Where FMUs a system names but does not hold are taken from.
    pub fmu_dirs: Vec<PathBuf>,
    /// Values for parameters and input starts (a lone FMU's component is its model identifier).
    pub settings: Vec<Setting>,
    /// The master's algorithm and whether it passes input derivatives.
    pub coupling: Coupling,
    /// Communication step [s]; `None`: the system's.
    pub step: Option<f64>,
    /// Stop time [s]; `None`: the system's.
    pub stop: Option<f64>,
    /// Seconds between trace rows; `None`: every step.
    pub trace_interval: Option<f64>,
    /// Read each trace row after the inputs of its point are set (see [`Trace::after_inputs`]).
    pub trace_after_inputs: bool,
    /// Boolean outputs `component.variable`: the run ends at the first step after which all are true.
    pub stop_when: Vec<String>,
    /// How strictly the FMUs' descriptions are held to the standard.
    pub conformance: Conformance,
}

/// A finished simulation.
pub struct Simulated<S> {
    /// The system's name.
    pub system: String,
    /// The time reached [s].
    pub time: f64,
    /// The steps taken.
    pub steps: u64,
    /// The step [s].
    pub step: f64,
    /// Why it ended, as a sentence.
    pub why: String,
    /// The trace.
    pub trace: S,
    /// What the import noticed but ran anyway ([`System::warnings`]).
    pub warnings: Vec<String>,
}

/// Loads a `.fmu` as a one-component system, anything else as an SSP system, with `settings`
/// checked before any FMU's code is loaded.
pub fn load(path: &Path, fmu_dirs: &[PathBuf], settings: &[Setting], conformance: Conformance) -> Result<System> {
    if path.extension().is_some_and(|e| e == "fmu") {
        System::single(path, settings, conformance)
    } else {
        System::load(path, fmu_dirs, settings, conformance)
    }
}

/// Runs `o`, its trace made by `trace` from the loaded system and the steps between rows.
pub fn simulate<S: Sink>(
    o: &SimulationOptions,
    trace: impl FnOnce(&System, u64) -> Result<Trace<S>>,
) -> Result<Simulated<S>> {
    // The step given is refused before any FMU is loaded, the file's once it is read.
    if let Some(step) = o.step {
        step_ns(step, StepSource::Given)?;
    }
    let mut system = load(&o.path, &o.fmu_dirs, &o.settings, o.conformance)?;
    o.coupling.apply(&mut system);
    let step = match o.step {
        Some(step) => step,
        None => {
            let step = system.step_size.ok_or_else(|| {
                Error::Run("no step size: the file states none; give one (--step, or step= in Python)".into())
            })?;
            step_ns(step, StepSource::File(&o.path))?;
            step
        }
    };
    let stop = o.stop.or(system.stop_time).ok_or_else(|| {
        Error::Run("no stop time: the file states none; give one (--stop, or stop= in Python)".into())
    })?;
    let every = o.trace_interval.map_or(1, |i| (i / step).round() as u64);
    let mut trace = trace(&system, every)?;
    if o.trace_after_inputs {
        trace = trace.after_inputs();
    }
    let mut condition = StopWhen(o.stop_when.iter().map(|p| system.variable(p)).collect::<Result<Vec<_>>>()?);
    let mut m = Master::new(&mut system, o.coupling.algorithm(), step)?;
    m.stop_at(stop)?;
    let mut progress = Progress::new(m.time(), stop, step);
    m.initialize()?;
    let outcome = m.run_until(Some(stop), &mut [&mut condition, &mut trace, &mut progress])?;
    m.terminate()?;
    let why = match outcome {
        Outcome::Ended(e) => format!("component '{}' asked to end the simulation ({})", e.component, e.how),
        Outcome::Observer(_) => format!("stop condition {} met", o.stop_when.join(" & ")),
        Outcome::StopTime => "stop time reached".into(),
    };
    let (time, steps) = (m.time(), m.steps());
    Ok(Simulated {
        system: system.name.clone(),
        time,
        steps,
        step,
        why,
        trace: trace.into_sink(),
        warnings: system.warnings.clone(),
    })
}
