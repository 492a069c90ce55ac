//! `lisa-acq mc`: a single-scan Monte Carlo campaign of the acquisition failure probability
//! (`studies::single_scan`), printed beside the analytical model.

use acquisition::hsm::frozen_p_fail;
use acquisition::p_tot;
use anyhow::Result;
use std::path::PathBuf;
use studies::coupling::Coupling;
use studies::design::{Controller, Jitter, Model};
use studies::single_scan::{execute, Exact, ScanSetup, Summary};
use units::URAD;

pub struct Options {
    pub model: Model,
    pub controller: Controller,
    pub speed: f64,
    pub track_width: Option<f64>,
    pub sigma_uc: f64,
    pub confidence: f64,
    pub jitter: Jitter,
    pub runs: u64,
    pub seed: u64,
    pub threads: usize,
    pub results: PathBuf,
    pub system: PathBuf,
    pub fmu_dirs: Vec<PathBuf>,
    /// Exact model: long steps where nothing can happen.
    pub long_steps: bool,
}

pub fn run(o: &Options) -> Result<Summary> {
    let jitter = o.jitter;
    let design = ScanSetup::design(o.controller, o.speed)?;
    let setup = ScanSetup {
        track_width: o.track_width.unwrap_or(design.track_width),
        sigma_uc: o.sigma_uc,
        confidence: o.confidence,
        jitter,
        ..design
    };
    let (rd, sigma_n, track_width) = (setup.rd, setup.sigma_n, setup.track_width);
    let exact = Exact {
        setup,
        system: o.system.clone(),
        fmu_dirs: o.fmu_dirs.clone(),
        step: None,
        coupling: Coupling::default(),
        long_steps: o.long_steps,
    };
    let s = execute(o.model, &exact, o.runs, o.seed, &o.results, o.threads)?;
    let analytic = p_tot(track_width, rd, sigma_n, 3);
    println!(
        "{} model, controller {}, jitter {jitter}: gamma {} urad/s, D_t {:.3} urad, R_d {:.3} urad, sigma_uc {} urad, F {}",
        o.model,
        o.controller.name(),
        o.speed / URAD,
        track_width / URAD,
        rd / URAD,
        o.sigma_uc / URAD,
        o.confidence
    );
    println!(
        "  P_fail {:.4} % [{:.4}, {:.4}] (95 % Clopper-Pearson), {} misses of {} receivers inside R_uc",
        100.0 * s.p_fail.value,
        100.0 * s.p_fail.low,
        100.0 * s.p_fail.high,
        s.p_fail.successes,
        s.p_fail.trials
    );
    println!("  analytical (Eq. P_tot, N = 3, sigma_n {} urad): {:.4} %", sigma_n / URAD, 100.0 * analytic);
    if jitter == Jitter::Frozen {
        let geometric = frozen_p_fail(&setup.spiral(), rd, sigma_n, o.sigma_uc, 200, 64);
        println!("  expected with frozen passes on this spiral (integrated, not sampled): {:.4} %", 100.0 * geometric);
    }
    println!(
        "  receivers outside R_uc: {:.3} % ({} of {})",
        100.0 * s.outside.value,
        s.outside.successes,
        s.outside.trials
    );
    println!("  mean time to find the receiver: {:.3} s; results in {}", s.mean_time, o.results.display());
    Ok(s)
}
