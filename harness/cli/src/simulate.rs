//! `lisa-acq simulate`: runs any FMI 2.0 Co-Simulation FMU or SSP system with the fixed-step
//! master and writes the trace of every output; no acquisition logic.

use anyhow::Result;
use master::Trace;
use std::path::PathBuf;

pub struct SimulateCommand {
    pub simulation: master::simulate::SimulationOptions,
    pub trace: PathBuf,
}

pub fn simulate(o: &SimulateCommand) -> Result<()> {
    let s = master::simulate::simulate(&o.simulation, |system, every| {
        crate::warn_all(&system.warnings);
        output_files::check(&[("--trace", &o.trace)], &system.inputs)?;
        Trace::create(&o.trace, system, every)
    })?;
    println!(
        "simulated '{}' to t = {} s in {} steps of {} s ({}); wrote {}",
        s.system,
        s.time,
        s.steps,
        s.step,
        s.why,
        o.trace.display()
    );
    Ok(())
}
