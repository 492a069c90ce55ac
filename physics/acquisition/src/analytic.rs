//! Analytical probability of acquisition failure for a receiver at a random position between
//! two spiral tracks, with radial beam jitter of RMS sigma_n, radius of detection R_d and track
//! width D_t (paper section "Acquisition failure dependency on track-width").

use std::f64::consts::{PI, SQRT_2};

fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// P_lim: the failure probability the paper designs every track width for (2 sigma, 4.55 %).
pub const DESIGN_P_FAIL: f64 = 0.0455;

/// Simpson's rule with `n` (even) panels.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h)).sum();
    (f(a) + inner + f(b)) * h / 3.0
}

const PANELS: usize = 400;

/// Eq. P_fail, the two-track model:
///   P_fail = 1/(2 D_t) int_0^{D_t/2} erfc((R_d - x)/(sqrt2 sigma_n)) erfc((x - D_t + R_d)/(sqrt2 sigma_n)) dx.
pub fn p_fail_two_track(track_width: f64, rd: f64, sigma: f64) -> f64 {
    let s = SQRT_2 * sigma;
    let f = |x: f64| erfc((rd - x) / s) * erfc((x - track_width + rd) / s);
    simpson(f, 0.0, 0.5 * track_width, PANELS) / (2.0 * track_width)
}

/// Eq. P_tot, the model of N pairs of tracks:
///   P_x(x) = prod_{k=-N+1}^{N} 1/2 [erfc((x + R_d - k D_t)/(sqrt2 sigma_n)) + erfc((R_d + k D_t - x)/(sqrt2 sigma_n))],
///   P_fail = 2/D_t int_0^{D_t/2} P_x(x) dx.
pub fn p_tot(track_width: f64, rd: f64, sigma: f64, pairs: i32) -> f64 {
    let s = SQRT_2 * sigma;
    let p_x = |x: f64| {
        (-pairs + 1..=pairs)
            .map(|k| {
                let kd = k as f64 * track_width;
                0.5 * (erfc((x + rd - kd) / s) + erfc((rd + kd - x) / s))
            })
            .product::<f64>()
    };
    2.0 / track_width * simpson(p_x, 0.0, 0.5 * track_width, PANELS)
}

/// The number of track pairs the paper's design sums Eq. P_tot over.
pub const DESIGN_PAIRS: i32 = 3;

/// The paper's design rule: the track width D_t for which Eq. P_tot over `DESIGN_PAIRS` pairs
/// gives `DESIGN_P_FAIL` at radius of detection `rd` and jitter `sigma_n`.
pub fn design_track_width(rd: f64, sigma_n: f64) -> Option<f64> {
    track_width_for(DESIGN_P_FAIL, rd, sigma_n, DESIGN_PAIRS)
}

/// The track width D_t at which Eq. P_tot (N pairs) gives `target`; P_tot grows with D_t.
pub fn track_width_for(target: f64, rd: f64, sigma: f64, pairs: i32) -> Option<f64> {
    let (mut lo, mut hi) = (1e-3 * rd, 2.0 * rd + 12.0 * sigma);
    let f = |d: f64| p_tot(d, rd, sigma, pairs) - target;
    if f(lo) > 0.0 || f(hi) < 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// T_1s = 2 pi sigma_uc^2 / (D_t gamma): mean search time of a single scan for a receiver drawn
/// from the Rayleigh distribution (paper section "The mean acquisition search time") [s].
pub fn single_scan_time(sigma_uc: f64, track_width: f64, speed: f64) -> f64 {
    2.0 * PI * sigma_uc * sigma_uc / (track_width * speed)
}

/// T_uc = pi R_uc^2 / (D_t gamma): duration of one full scan out to R_uc [s].
pub fn scan_region_time(scan_radius: f64, track_width: f64, speed: f64) -> f64 {
    PI * scan_radius * scan_radius / (track_width * speed)
}

/// Eq. multi_scan: T_ms = T_1s (1 + F^2/2 P_fail/(1 - P_fail)), the mean search time when failed
/// scans are repeated over R_uc = F sigma_uc [s].
pub fn multi_scan_time(single_scan_time: f64, confidence: f64, p_fail: f64) -> f64 {
    single_scan_time * (1.0 + 0.5 * confidence * confidence * p_fail / (1.0 - p_fail))
}

/// The correlated-jitter approximation of Fig. 5's dashed lines: a receiver at radius r is passed
/// once per revolution, T_rev = 2 pi r / gamma apart, so successive passes see jitter correlated
/// by r_xx(T_rev), and
///   P_fail = P_lim E_r[1 - r_xx(2 pi r / gamma)],
/// averaged over the Rayleigh distribution of r (sigma_uc). `acf` is the normalised
/// auto-correlation of the jitter as a function of the lag [s].
pub fn correlated_p_fail(p_lim: f64, acf: impl Fn(f64) -> f64, sigma_uc: f64, speed: f64) -> f64 {
    let rayleigh = |r: f64| r / (sigma_uc * sigma_uc) * (-0.5 * r * r / (sigma_uc * sigma_uc)).exp();
    let f = |r: f64| rayleigh(r) * (1.0 - acf(2.0 * PI * r / speed));
    // The density beyond 10 sigma_uc is below e^-50.
    p_lim * simpson(f, 0.0, 10.0 * sigma_uc, 4 * PANELS)
}

/// The acquisition problem of one configuration, everything Eq. P_tot and Eq. multi_scan need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Radius of detection R_d [rad].
    pub rd: f64,
    /// Jitter sigma_n [rad].
    pub sigma_n: f64,
    /// Pointing uncertainty sigma_uc [rad].
    pub sigma_uc: f64,
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// Confidence factor F of the scan region R_uc = F sigma_uc.
    pub confidence: f64,
    /// Track pairs N of Eq. P_tot.
    pub pairs: i32,
}

impl Configuration {
    /// (P_fail, T_ms) at a track width.
    pub fn at(&self, track_width: f64) -> (f64, f64) {
        let p = p_tot(track_width, self.rd, self.sigma_n, self.pairs);
        let t1s = single_scan_time(self.sigma_uc, track_width, self.speed);
        (p, multi_scan_time(t1s, self.confidence, p))
    }

    /// The track width that minimises T_ms, by golden-section search over (0.5 R_d, 2 R_d + 6 sigma_n);
    /// returns (D_t, P_fail, T_ms).
    pub fn optimum(&self) -> (f64, f64, f64) {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (0.5 * self.rd, 2.0 * self.rd + 6.0 * self.sigma_n);
        let t = |d: f64| self.at(d).1;
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        for _ in 0..200 {
            if t(c) < t(d) {
                b = d;
            } else {
                a = c;
            }
            c = b - g * (b - a);
            d = a + g * (b - a);
        }
        let best = 0.5 * (a + b);
        let (p, tms) = self.at(best);
        (best, p, tms)
    }
}

/// gamma_- = 2 R_d / tau_1/2 (Eq. gamma_low): below it, integration windows decorrelate [rad/s].
pub fn gamma_minus(rd: f64, tau_half: f64) -> f64 {
    2.0 * rd / tau_half
}

/// gamma_+ = 2 pi sqrt(pi/2) sigma_uc / tau_0 (Eq. gamma_high): above it, jitter stays correlated
/// from one revolution to the next [rad/s].
pub fn gamma_plus(sigma_uc: f64, tau_0: f64) -> f64 {
    2.0 * PI * (PI / 2.0).sqrt() * sigma_uc / tau_0
}

/// The regime of the paper's Table 1 a scan speed falls in: 1 below gamma_-, 2 between, 3 above.
pub fn regime(speed: f64, gamma_minus: f64, gamma_plus: f64) -> u8 {
    if speed < gamma_minus {
        1
    } else if speed <= gamma_plus {
        2
    } else {
        3
    }
}

/// H(n) = 1 + 1/2 + ... + 1/n.
pub fn harmonic(n: u32) -> f64 {
    (1..=n).map(|k| 1.0 / k as f64).sum()
}

/// T_nps = H(n) T_1s: mean time until all of n arms scanned in parallel have found their
/// receivers, each search time exponential with mean T_1s (Eq. 3parallel) [s].
pub fn parallel_search_time(arms: u32, single_scan_time: f64) -> f64 {
    harmonic(arms) * single_scan_time
}

#[cfg(test)]
mod tests {
    use super::*;

    use units::URAD;

    #[test]
    fn track_widths_match_the_physics_notes() {
        let cases =
            [(0.0455, 2.7, 1.4, 3.57), (0.0455, 3.0, 0.7, 5.69), (0.0027, 2.7, 1.4, 1.88), (0.0027, 3.0, 0.7, 4.13)];
        for (p, rd, sigma, dt) in cases {
            let got = track_width_for(p, rd * URAD, sigma * URAD, 3).unwrap() / URAD;
            assert!((got - dt).abs() < 0.01, "P {p}, R_d {rd}, sigma {sigma}: {got} vs {dt}");
        }
    }

    #[test]
    fn the_paper_s_3_5_urad_gives_4_27_percent() {
        let p = p_tot(3.5 * URAD, 2.7 * URAD, 1.4 * URAD, 3);
        assert!((p - 0.0427).abs() < 0.0005, "{p}");
    }

    fn fig7_point() -> Configuration {
        Configuration {
            rd: 3.0 * URAD,
            sigma_n: 0.7 * URAD,
            sigma_uc: 14.5 * URAD,
            speed: 6.0 * URAD,
            confidence: 3.44,
            pairs: 3,
        }
    }

    #[test]
    fn optimum_multi_scan_time_matches_the_physics_notes() {
        let (d, p, t) = fig7_point().optimum();
        assert!((d / URAD - 5.19).abs() < 0.01, "{}", d / URAD);
        assert!((p - 0.0220).abs() < 0.0005, "{p}");
        assert!((t - 48.1).abs() < 0.1, "{t}");
        let (_, at_5_7) = fig7_point().at(5.7 * URAD);
        assert!((49.5..=49.7).contains(&at_5_7), "{at_5_7}");
    }

    #[test]
    fn critical_speeds_and_parallel_arms() {
        assert!((gamma_plus(14.5 * URAD, 13.2) / URAD - 8.65).abs() < 0.01);
        assert!((gamma_plus(14.5 * URAD, 2.4) / URAD - 47.6).abs() < 0.05);
        assert!((gamma_minus(3.0 * URAD, 5.5) / URAD - 1.09).abs() < 0.01);
        assert_eq!(regime(6.0, 1.1, 8.7), 2);
        assert!((harmonic(3) - 11.0 / 6.0).abs() < 1e-15);
        assert!((parallel_search_time(3, 2.0) - 11.0 / 3.0).abs() < 1e-12);
        let t_uc = scan_region_time(3.44 * 14.5 * URAD, 5.7 * URAD, 6.0 * URAD);
        let t_1s = single_scan_time(14.5 * URAD, 5.7 * URAD, 6.0 * URAD);
        assert!((t_uc / t_1s - 3.44f64.powi(2) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn correlated_p_fail_spans_uncorrelated_to_fully_correlated_passes() {
        let sigma_uc = 14.5 * URAD;
        assert!((correlated_p_fail(0.0455, |_| 0.0, sigma_uc, 1.0 * URAD) - 0.0455).abs() < 1e-6);
        assert!(correlated_p_fail(0.0455, |_| 1.0, sigma_uc, 1.0 * URAD).abs() < 1e-12);
        // r_xx = exp(-tau/tau_c): E[1 - exp(-a r)] over the Rayleigh distribution has the closed
        // form a sigma sqrt(pi/2) exp(a^2 sigma^2/2) erfc(a sigma/sqrt2), a = 2 pi/(gamma tau_c).
        let (tau_c, speed) = (11.0, 30.0 * URAD);
        let a = 2.0 * PI / (speed * tau_c);
        let x = a * sigma_uc;
        let expected = x * (0.5 * PI).sqrt() * (0.5 * x * x).exp() * erfc(x / SQRT_2);
        let p = correlated_p_fail(1.0, |t| (-t / tau_c).exp(), sigma_uc, speed);
        assert!((p - expected).abs() < 1e-6, "{p} vs {expected}");
    }

    #[test]
    fn two_track_and_n_pair_models_agree_for_wide_tracks() {
        let (rd, sigma) = (3.0 * URAD, 0.7 * URAD);
        for dt in [4.5, 5.7, 6.5] {
            let (a, b) = (p_fail_two_track(dt * URAD, rd, sigma), p_tot(dt * URAD, rd, sigma, 3));
            assert!((a / b - 1.0).abs() < 0.01, "{dt}: {a} vs {b}");
        }
        // and depart for narrow tracks with strong jitter, as the paper's Fig. 4 shows.
        let (rd, sigma) = (2.7 * URAD, 1.4 * URAD);
        let (a, b) = (p_fail_two_track(2.0 * URAD, rd, sigma), p_tot(2.0 * URAD, rd, sigma, 3));
        assert!(a > 1.5 * b, "{a} vs {b}");
    }
}
