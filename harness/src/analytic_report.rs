//! `lisa-acq analytic`: the paper's analytical acquisition models for one configuration:
//! P_fail (Eqs. P_fail and P_tot), T_1s, T_uc, T_ms (Eq. multi_scan) and its optimum track width,
//! the critical speeds gamma_-/gamma_+ with the regime, and the times of one and of n arms.

use acquisition::analytic::{
    gamma_minus, gamma_plus, harmonic, p_fail_two_track, parallel_search_time, regime, scan_region_time,
    single_scan_time,
};
use acquisition::{design_track_width, Configuration};
use anyhow::{Context, Result};
use fmu_variables::{far_field_link, ifp_mirror};
use studies::radius::Sensor;

use units::URAD;

pub struct Options {
    /// 0 = 50 mHz design, 1 = 250 mHz design.
    pub controller: studies::design::Controller,
    pub speed: f64,
    pub sigma_n: Option<f64>,
    pub track_width: Option<f64>,
    pub rd: Option<f64>,
    pub sigma_uc: f64,
    pub confidence: f64,
    pub arms: u32,
    /// The AttitudeControl FMU whose jitter gives the correlation widths.
    pub attitude_fmu: std::path::PathBuf,
}

pub fn run(o: &Options) -> Result<()> {
    let rd = match o.rd {
        Some(r) => r,
        None => Sensor::defaults()?.rd(o.speed, 1.0 * URAD)?,
    };
    let paper = o.controller.paper();
    let paper_sigma = paper.rms;
    let sigma_n = o.sigma_n.unwrap_or(paper_sigma);
    let c = Configuration {
        rd,
        sigma_n,
        sigma_uc: o.sigma_uc,
        speed: o.speed,
        confidence: o.confidence,
        pairs: studies::design::DESIGN_PAIRS,
    };
    let width = match o.track_width {
        Some(d) => d,
        None => design_track_width(rd, sigma_n).context("no track width gives 4.55 %")?,
    };
    let (p, t_ms) = c.at(width);
    let t_1s = single_scan_time(o.sigma_uc, width, o.speed);
    let t_uc = scan_region_time(o.confidence * o.sigma_uc, width, o.speed);
    let (d_opt, p_opt, t_opt) = c.optimum();
    let jitter = studies::jitter::measure(&o.attitude_fmu, o.controller, 20_000.0, 1)?;
    let (g_minus, g_plus) = (gamma_minus(rd, jitter.tau_half), gamma_plus(o.sigma_uc, jitter.tau_0));
    let light_time = far_field_link::Variables::default().geometry().light_time();
    let t_const = 3.0 * light_time + 2.0 * ifp_mirror::Variables::default().reorient_time;
    let t_nps = parallel_search_time(o.arms, t_1s);

    let name = paper.controller;
    println!("Analytical acquisition model, controller {name}; angles in urad, speeds in urad/s");
    println!("  scan speed gamma                {:>10.3}", o.speed / URAD);
    println!("  radius of detection R_d         {:>10.3}", rd / URAD);
    println!("  jitter sigma_n                  {:>10.3}", sigma_n / URAD);
    println!("  track width D_t                 {:>10.3}", width / URAD);
    println!("  P_fail, two tracks (Eq. P_fail) {:>10.4} %", 100.0 * p_fail_two_track(width, rd, sigma_n));
    println!("  P_fail, N = 3 (Eq. P_tot)       {:>10.4} %", 100.0 * p);
    println!("  T_1s                            {:>10.3} s", t_1s);
    println!("  T_uc (F = {})                 {:>10.3} s", o.confidence, t_uc);
    println!("  T_ms (Eq. multi_scan)           {:>10.3} s", t_ms);
    println!("  optimum: D_t {:.3} urad, P_fail {:.3} %, T_ms {:.3} s", d_opt / URAD, 100.0 * p_opt, t_opt);
    println!(
        "  gamma_- {:.3}, gamma_+ {:.3} (from our jitter: tau_1/2 {:.2} s, tau_0 {:.2} s); regime {}",
        g_minus / URAD,
        g_plus / URAD,
        jitter.tau_half,
        jitter.tau_0,
        regime(o.speed, g_minus, g_plus)
    );
    println!(
        "  with the paper's widths (tau_1/2 {} s, tau_0 {} s): gamma_- {:.3}, gamma_+ {:.3}",
        paper.tau_half,
        paper.tau_0,
        gamma_minus(rd, paper.tau_half) / URAD,
        gamma_plus(o.sigma_uc, paper.tau_0) / URAD
    );
    println!("  T_const = 3 T_light + 2 T_rd    {:>10.3} s (paper {} s)", t_const, studies::paper::CONSTELLATION_TIME);
    println!("  T_1arm = T_const + T_ms         {:>10.3} s", t_const + t_ms);
    println!(
        "  T_{}arm = T_const + H({}) T_1s    {:>10.3} s (H = {:.3})",
        o.arms,
        o.arms,
        t_const + t_nps,
        harmonic(o.arms)
    );
    Ok(())
}
