//! `lisa-acq mc`: a single-scan Monte Carlo campaign of the acquisition failure probability
//! (`studies::single_scan`), printed beside the analytical model.

use acquisition::hsm::frozen_p_fail;
use acquisition::p_tot;
use anyhow::Result;
use std::path::PathBuf;
use studies::design::JitterMode;
use studies::single_scan::{Campaign, Summary, Tally};
use units::URAD;

pub struct McCommand {
    pub campaign: Campaign,
    pub runs: u64,
    pub seed: u64,
    pub threads: usize,
    pub results: PathBuf,
}

pub fn run(o: &McCommand) -> Result<Summary> {
    let c = &o.campaign;
    c.check(o.runs, o.threads).map_err(|e| anyhow::anyhow!(e.cli()))?;
    let experiment = c.experiment()?;
    let setup = *experiment.setup();
    let (rd, sigma_n, track_width, jitter) = (setup.rd, setup.sigma_n, setup.track_width, setup.jitter);
    let s = campaign::execute::<_, Tally>(&experiment, o.runs, o.seed, &o.results, o.threads)?.summary();
    let analytic = p_tot(track_width, rd, sigma_n, 3);
    println!(
        "{} model, controller {}, jitter {jitter}: gamma {} urad/s, D_t {:.3} urad, R_d {:.3} urad, sigma_uc {} urad, F {}",
        c.model,
        c.controller.name(),
        c.speed / URAD,
        track_width / URAD,
        rd / URAD,
        c.sigma_uc / URAD,
        c.confidence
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
    if jitter == JitterMode::Frozen {
        let geometric = frozen_p_fail(&setup.spiral(), rd, sigma_n, setup.sigma_uc, 200, 64);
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
