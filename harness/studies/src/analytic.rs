//! The paper's analytical acquisition model evaluated for one configuration: P_fail (Eqs. P_fail
//! and P_tot), T_1s, T_uc, T_ms (Eq. multi_scan) and its optimum track width, the critical speeds
//! gamma_-/gamma_+ with the regime, and the times of one arm and of n arms in parallel.
//!
//! R_d comes from the camera (`crate::radius`) unless given, the correlation widths from the
//! AttitudeControl FMU's jitter (`crate::jitter`), the delays from the FMUs' defaults.

use crate::design::{DESIGN_PAIRS, PaperController};
use crate::error::Result;
use crate::radius::Sensor;
use acquisition::Configuration;
use acquisition::analytic::{
    gamma_minus, gamma_plus, harmonic, p_fail_two_track, parallel_search_time, regime, scan_region_time,
    single_scan_time,
};
use far_field_link_variables as far_field_link;
use ifp_mirror_variables as ifp_mirror;
use serde::Serialize;
use std::path::PathBuf;
use units::URAD;

/// The configuration.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The attitude controller.
    pub controller: PaperController,
    /// gamma [rad/s].
    pub speed: f64,
    /// sigma_n [rad]; `None`: the paper's for the controller.
    pub sigma_n: Option<f64>,
    /// D_t [rad]; `None`: the design width (an analytical 4.55 %).
    pub track_width: Option<f64>,
    /// R_d [rad]; `None`: the camera's at gamma.
    pub rd: Option<f64>,
    /// sigma_uc [rad].
    pub sigma_uc: f64,
    /// F.
    pub confidence: f64,
    /// The number of arms searched in parallel.
    pub arms: u32,
    /// The AttitudeControl FMU whose jitter gives the correlation widths.
    pub attitude_fmu: PathBuf,
}

/// The critical speeds from a pair of correlation widths.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Regime {
    /// tau_1/2 [s].
    pub tau_half: f64,
    /// tau_0 [s].
    pub tau_0: f64,
    /// gamma_- [rad/s].
    pub gamma_minus: f64,
    /// gamma_+ [rad/s].
    pub gamma_plus: f64,
    /// The regime gamma lies in: 1 below gamma_-, 2 between, 3 above.
    pub regime: u8,
}

/// The model's numbers for one configuration.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// gamma [rad/s].
    pub speed: f64,
    /// R_d [rad].
    pub rd: f64,
    /// sigma_n [rad].
    pub sigma_n: f64,
    /// D_t [rad].
    pub track_width: f64,
    /// Eq. P_fail, two tracks.
    pub p_fail_two_track: f64,
    /// Eq. P_tot, N = 3.
    pub p_fail: f64,
    /// T_1s [s].
    pub t_1s: f64,
    /// T_uc [s].
    pub t_uc: f64,
    /// T_ms, Eq. multi_scan [s].
    pub t_ms: f64,
    /// The optimum: D_t [rad], P_fail, T_ms [s].
    pub optimum: (f64, f64, f64),
    /// With our jitter's correlation widths.
    pub regime: Regime,
    /// With the paper's.
    pub paper_regime: Regime,
    /// T_light [s].
    pub light_time: f64,
    /// T_const = 3 T_light + 2 T_rd [s].
    pub t_const: f64,
    /// T_1arm = T_const + T_ms [s].
    pub t_one_arm: f64,
    /// n.
    pub arms: u32,
    /// H(n).
    pub harmonic: f64,
    /// T_narm = T_const + H(n) T_1s [s].
    pub t_arms: f64,
}

/// Evaluates the model for `i`.
pub fn analyse(i: &Inputs) -> Result<Analysis> {
    let rd = match i.rd {
        Some(r) => r,
        None => Sensor::defaults()?.rd(i.speed, 1.0 * URAD)?,
    };
    let paper = i.controller.paper();
    let sigma_n = i.sigma_n.unwrap_or(paper.rms);
    let c = Configuration {
        rd,
        sigma_n,
        sigma_uc: i.sigma_uc,
        speed: i.speed,
        confidence: i.confidence,
        pairs: DESIGN_PAIRS,
    };
    let track_width = match i.track_width {
        Some(d) => d,
        None => crate::design::designed_track_width(rd, sigma_n)?,
    };
    let (p_fail, t_ms) = c.at(track_width);
    let t_1s = single_scan_time(i.sigma_uc, track_width, i.speed);
    let jitter = crate::jitter::measure(&i.attitude_fmu, i.controller, 20_000.0, 1)?;
    let regime_of = |tau_half: f64, tau_0: f64| {
        let (g_minus, g_plus) = (gamma_minus(rd, tau_half), gamma_plus(i.sigma_uc, tau_0));
        Regime { tau_half, tau_0, gamma_minus: g_minus, gamma_plus: g_plus, regime: regime(i.speed, g_minus, g_plus) }
    };
    let light_time = far_field_link::Variables::default().geometry().light_time();
    let t_const = 3.0 * light_time + 2.0 * ifp_mirror::Variables::default().reorient_time;
    Ok(Analysis {
        speed: i.speed,
        rd,
        sigma_n,
        track_width,
        p_fail_two_track: p_fail_two_track(track_width, rd, sigma_n),
        p_fail,
        t_1s,
        t_uc: scan_region_time(i.confidence * i.sigma_uc, track_width, i.speed),
        t_ms,
        optimum: c.optimum(),
        regime: regime_of(jitter.tau_half, jitter.tau_0),
        paper_regime: regime_of(paper.tau_half, paper.tau_0),
        light_time,
        t_const,
        t_one_arm: t_const + t_ms,
        arms: i.arms,
        harmonic: harmonic(i.arms),
        t_arms: t_const + parallel_search_time(i.arms, t_1s),
    })
}
