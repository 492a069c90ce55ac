//! `lisa-acq simulate`: runs any FMI 2.0 Co-Simulation FMU or SSP system with the fixed-step
//! master and writes the trace of every output; no acquisition logic.

use anyhow::{Context, Result};
use master::{Algorithm, Master, System, Trace};
use std::path::{Path, PathBuf};

pub struct Options {
    pub path: PathBuf,
    pub fmu_dirs: Vec<PathBuf>,
    pub sets: Vec<String>,
    pub algorithm: Algorithm,
    pub step: Option<f64>,
    pub stop: Option<f64>,
    pub trace: PathBuf,
    pub trace_interval: Option<f64>,
    /// Boolean outputs `component.variable`: the run ends at the first step after which all are true.
    pub stop_when: Vec<String>,
}

/// Loads a `.fmu` as a one-component system, anything else as an SSP system.
pub fn load(path: &Path, fmu_dirs: &[PathBuf]) -> Result<System> {
    if path.extension().is_some_and(|e| e == "fmu") {
        System::single(path)
    } else {
        System::load(path, fmu_dirs)
    }
}

pub fn simulate(o: &Options) -> Result<()> {
    let mut system = load(&o.path, &o.fmu_dirs)?;
    for s in &o.sets {
        let (path, value) =
            s.split_once('=').with_context(|| format!("--set {s}: expected component.variable=value"))?;
        system.set(path, value)?;
    }
    let step = o.step.or(system.step_size).context("no step size: give --step")?;
    let stop = o.stop.or(system.stop_time).context("no stop time: give --stop")?;
    let every = o.trace_interval.map_or(1, |i| (i / step).round() as u64);
    let mut trace = Trace::create(&o.trace, &system, every)?;
    let conditions = o.stop_when.iter().map(|p| system.variable(p)).collect::<Result<Vec<_>>>()?;
    let mut m = Master::new(&mut system, o.algorithm, step)?;
    m.initialize()?;
    let steps = ((stop - m.time()) / step).round() as u64;
    trace.record(&mut m)?;
    let mut met = false;
    while m.steps() < steps && !met {
        m.step()?;
        trace.record(&mut m)?;
        met = !conditions.is_empty()
            && conditions.iter().map(|c| m.boolean(c)).collect::<Result<Vec<_>>>()?.iter().all(|&b| b);
    }
    let (end, done) = (m.time(), m.steps());
    trace.flush_at(&mut m)?;
    let why = if met { format!("stop condition {} met", o.stop_when.join(" & ")) } else { "stop time reached".into() };
    println!(
        "simulated '{}' to t = {end} s in {done} steps of {step} s ({why}); wrote {}",
        m.system.name,
        o.trace.display()
    );
    Ok(())
}
