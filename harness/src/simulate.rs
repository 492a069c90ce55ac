//! `lisa-acq simulate`: runs any FMI 2.0 Co-Simulation FMU or SSP system with the fixed-step
//! master and writes the trace of every output; no acquisition logic.

use anyhow::{Context, Result};
use master::{Master, Outcome, Progress, StopWhen, System, Trace};
use std::path::{Path, PathBuf};

pub struct Options {
    pub path: PathBuf,
    pub fmu_dirs: Vec<PathBuf>,
    pub sets: Vec<String>,
    /// The master's algorithm and whether it passes input derivatives.
    pub coupling: studies::coupling::Coupling,
    pub step: Option<f64>,
    pub stop: Option<f64>,
    pub trace: PathBuf,
    pub trace_interval: Option<f64>,
    /// Read each trace row after the inputs of its point are set (see [`Trace::after_inputs`]).
    pub trace_after_inputs: bool,
    /// Boolean outputs `component.variable`: the run ends at the first step after which all are true.
    pub stop_when: Vec<String>,
}

/// Loads a `.fmu` as a one-component system, anything else as an SSP system, with the overrides
/// `sets` checked before any FMU's code is loaded.
pub fn load(path: &Path, fmu_dirs: &[PathBuf], sets: &[String]) -> Result<System> {
    if path.extension().is_some_and(|e| e == "fmu") {
        System::single(path, sets)
    } else {
        System::load(path, fmu_dirs, sets)
    }
}

pub fn simulate(o: &Options) -> Result<()> {
    let mut system = load(&o.path, &o.fmu_dirs, &o.sets)?;
    o.coupling.apply(&mut system);
    let step = o.step.or(system.step_size).context("no step size: give --step")?;
    let stop = o.stop.or(system.stop_time).context("no stop time: give --stop")?;
    let every = o.trace_interval.map_or(1, |i| (i / step).round() as u64);
    let mut trace = Trace::create(&o.trace, &system, every)?;
    if o.trace_after_inputs {
        trace = trace.after_inputs();
    }
    let mut condition = StopWhen(o.stop_when.iter().map(|p| system.variable(p)).collect::<Result<Vec<_>>>()?);
    let mut m = Master::new(&mut system, o.coupling.algorithm(), step)?;
    m.stop_at(stop)?;
    let mut progress = Progress::new(m.time(), stop, step);
    m.initialize()?;
    let outcome = m.run_until(Some(stop), &mut [&mut condition, &mut trace, &mut progress])?;
    let why = match outcome {
        Outcome::Ended(e) => format!("component '{}' asked to end the simulation (fmi2Terminated)", e.component),
        Outcome::Observer(_) => format!("stop condition {} met", o.stop_when.join(" & ")),
        Outcome::StopTime => "stop time reached".into(),
    };
    println!(
        "simulated '{}' to t = {} s in {} steps of {step} s ({why}); wrote {}",
        m.system.name,
        m.time(),
        m.steps(),
        o.trace.display()
    );
    Ok(())
}
