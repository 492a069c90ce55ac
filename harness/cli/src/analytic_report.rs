//! `lisa-acq analytic`: the paper's analytical acquisition models for one configuration
//! (`studies::analytic`), printed.

use anyhow::Result;
use studies::analytic::{Inputs, analyse};
use units::URAD;

pub fn run(i: &Inputs) -> Result<()> {
    let a = analyse(i)?;
    let paper = i.controller.paper();
    println!("Analytical acquisition model, controller {}; angles in urad, speeds in urad/s", paper.controller);
    println!("  scan speed gamma                {:>10.3}", a.speed / URAD);
    println!("  radius of detection R_d         {:>10.3}", a.rd / URAD);
    println!("  jitter sigma_n                  {:>10.3}", a.sigma_n / URAD);
    println!("  track width D_t                 {:>10.3}", a.track_width / URAD);
    println!("  P_fail, two tracks (Eq. P_fail) {:>10.4} %", 100.0 * a.p_fail_two_track);
    println!("  P_fail, N = 3 (Eq. P_tot)       {:>10.4} %", 100.0 * a.p_fail);
    println!("  T_1s                            {:>10.3} s", a.t_1s);
    println!("  T_uc (F = {})                 {:>10.3} s", i.confidence, a.t_uc);
    println!("  T_ms (Eq. multi_scan)           {:>10.3} s", a.t_ms);
    let (d_opt, p_opt, t_opt) = a.optimum;
    println!("  optimum: D_t {:.3} urad, P_fail {:.3} %, T_ms {:.3} s", d_opt / URAD, 100.0 * p_opt, t_opt);
    let (r, p) = (a.regime, a.paper_regime);
    println!(
        "  gamma_- {:.3}, gamma_+ {:.3} (from our jitter: tau_1/2 {:.2} s, tau_0 {:.2} s); regime {}",
        r.gamma_minus / URAD,
        r.gamma_plus / URAD,
        r.tau_half,
        r.tau_0,
        r.regime
    );
    println!(
        "  with the paper's widths (tau_1/2 {} s, tau_0 {} s): gamma_- {:.3}, gamma_+ {:.3}",
        p.tau_half,
        p.tau_0,
        p.gamma_minus / URAD,
        p.gamma_plus / URAD
    );
    println!(
        "  T_const = 3 T_light + 2 T_rd    {:>10.3} s (paper {} s)",
        a.t_const,
        studies::paper::CONSTELLATION_TIME
    );
    println!("  T_1arm = T_const + T_ms         {:>10.3} s", a.t_one_arm);
    println!("  T_{}arm = T_const + H({}) T_1s    {:>10.3} s (H = {:.3})", a.arms, a.arms, a.t_arms, a.harmonic);
    Ok(())
}
