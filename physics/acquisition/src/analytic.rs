//! Analytical probability of acquisition failure for a receiver at a random position between
//! two spiral tracks, with radial beam jitter of RMS sigma_n, radius of detection R_d and track
//! width D_t (paper section "Acquisition failure dependency on track-width").

use std::f64::consts::SQRT_2;

fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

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

#[cfg(test)]
mod tests {
    use super::*;

    const URAD: f64 = 1e-6;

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
