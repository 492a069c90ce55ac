//! `lisa-acq jitter`: the platform jitter of both controllers, with the statistics the paper
//! gives for it (RMS, PSD and its cumulative integral, auto-correlation widths) and Fig. 2
//! (`studies::figures::fig2`).

use anyhow::{Context, Result};
use std::path::Path;
use studies::design::PaperController;
use studies::figures::Figure;
use studies::figures::fig2::{FILE, Fig2};
use units::URAD;

/// Measures `controllers` on the AttitudeControl FMU at `fmu`, prints their statistics beside
/// the paper's and draws Fig. 2 into `out`.
pub fn run(fmu: &Path, controllers: &[PaperController], duration: f64, seed: i32, out: &Path) -> Result<()> {
    let fig = Fig2::measure(fmu, controllers, duration, seed)?;
    println!(
        "Platform jitter per axis over {duration} s (seed {seed}), AttitudeControl FMU {}; angles in urad",
        fmu.display()
    );
    println!(
        "{:<22} {:>9} {:>9} {:>7} {:>9} {:>7} {:>9} {:>7} {:>9} {:>8} {:>8}",
        "controller",
        "rms x",
        "rms y",
        "paper",
        "tau_0 s",
        "paper",
        "tau_1/2 s",
        "paper",
        "xy corr",
        "fc mHz",
        "BW mHz"
    );
    for (c, s) in &fig.controllers {
        let paper = c.paper();
        println!(
            "{:<22} {:>9.3} {:>9.3} {:>7.2} {:>9.2} {:>7.1} {:>9.2} {:>7.1} {:>9.4} {:>8.1} {:>8.1}",
            paper.controller,
            s.rms[0] / URAD,
            s.rms[1] / URAD,
            paper.rms / URAD,
            s.tau_0,
            paper.tau_0,
            s.tau_half,
            paper.tau_half,
            s.axis_correlation,
            s.crossover * 1e3,
            s.bandwidth * 1e3
        );
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join(FILE);
    fig.svg(&path)?;
    println!("wrote {}", path.display());
    Ok(())
}
