//! The Hard Sphere Model (paper section "Acquisition failure dependency on track-width"): the
//! beam centre moves along the spiral with radial jitter only, and the receiver counts as found
//! the first time the centre comes within R_d of it.

use attitude::{Jitter, JitterConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use scan::{Near, Spiral};
use std::f64::consts::PI;
use units::InvalidParameter;

/// Why [`scan_once`] cannot scan.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ScanError {
    /// The platform jitter's configuration is refused.
    #[error(transparent)]
    Jitter(#[from] attitude::Error),
    /// The frozen jitter's sigma is not finite.
    #[error(transparent)]
    Parameter(#[from] InvalidParameter),
}

/// Where the radial jitter comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RadialJitter {
    /// The platform jitter of the AttitudeControl generator (its x axis), seeded per run.
    Platform(JitterConfig),
    /// A fresh N(0, sigma^2) offset for every pass of the beam by the receiver, constant during
    /// it: the assumption behind the analytical models. Passes are separated at the angle
    /// opposite the receiver, so that no pass is split between two offsets.
    FrozenPerPass {
        /// The offset's sigma per axis [rad].
        sigma: f64,
    },
    /// No jitter.
    None,
}

/// The outcome of one scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pass {
    /// Whether the receiver was found.
    pub detected: bool,
    /// Time into the scan at which the receiver was found [s].
    pub time: Option<f64>,
    /// Revolutions of the spiral completed by then.
    pub revolutions: Option<f64>,
}

/// How the receiver decides that the beam has found it.
#[derive(Clone, Copy)]
pub enum Detection<'a> {
    /// The paper's HSM: the beam centre comes within R_d, checked every `dt`.
    Sphere {
        /// R_d [rad].
        rd: f64,
        /// The check's interval [s].
        dt: f64,
    },
    /// As the exact model's camera: the energy of one window of `window` seconds, the received
    /// `power(distance)` [W] held over each of `samples` samples per window, exceeds `energy` [J].
    Window {
        /// Received power [W] against the beam's distance from the receiver [rad].
        power: &'a dyn Fn(f64) -> f64,
        /// The energy a window must exceed [J].
        energy: f64,
        /// The window [s].
        window: f64,
        /// Samples per window.
        samples: u32,
        /// A distance [rad] from which on no power fills a window: window x the largest power
        /// at this distance or farther stays below `energy`. Windows whose every sample lies
        /// farther are not evaluated.
        reach: f64,
    },
}

/// The spiral angle (in [pi, 3 pi)) at which the first pass by the receiver ends and the next
/// begins: the angle opposite the receiver, so that no pass is split.
fn first_pass_end(receiver: [f64; 2]) -> f64 {
    receiver[1].atan2(receiver[0]).rem_euclid(2.0 * PI) + PI
}

/// Scans once from the centre to R_uc for a receiver at `receiver` [rad].
///
/// The jitter is radial, so the beam stays on the line through the centre and the spiral's point,
/// and the beam is no nearer the receiver than that line: whole windows (single samples for the
/// sphere) that this bound keeps beyond the detection's reach are skipped, with no effect on the
/// outcome (`scan::Spiral::next_near`). The jitter generator gives the same realisation whatever
/// times it is asked for, and the frozen offsets are drawn per pass, so the samples evaluated see
/// what they would in a scan that evaluated every sample.
pub fn scan_once(
    spiral: &Spiral,
    detection: Detection,
    receiver: [f64; 2],
    jitter: &RadialJitter,
    seed: u64,
) -> Result<Pass, ScanError> {
    let (dt, per_window, reach) = match detection {
        Detection::Sphere { dt, rd } => (dt, 1, rd),
        Detection::Window { window, samples, reach, .. } => (window / samples as f64, samples as u64, reach),
    };
    let mut collected = 0.0;
    let mut platform = match jitter {
        RadialJitter::Platform(c) => Some(Jitter::new(&JitterConfig { seed, ..*c }, 0.0)?),
        _ => None,
    };
    let mut frozen = (i64::MIN, 0.0);
    let opposite = first_pass_end(receiver);
    let duration = spiral.duration();
    let steps = (duration / dt).ceil() as u64;
    let time = |k: u64| (k as f64 * dt).min(duration);
    let mut k = 0;
    while k <= steps {
        let t = time(k);
        let phi = spiral.angle_at(t);
        if k % per_window == 0 {
            let window_end = time(k + per_window - 1);
            match spiral.next_near_from(t, phi, receiver, reach, Near::Line) {
                None => break,
                Some(near) if near > window_end => {
                    // On to the window holding the first sample at or after `near`.
                    let first = ((near / dt) - 1e-9).ceil().max(0.0) as u64;
                    k = (first / per_window * per_window).max(k + per_window);
                    continue;
                }
                Some(_) => {}
            }
        }
        let ([x, y], r) = spiral.at_angle(phi);
        let offset = match (jitter, platform.as_mut()) {
            (RadialJitter::Platform(_), Some(j)) => j.axis_at(0, t).0,
            (RadialJitter::FrozenPerPass { sigma }, _) => {
                let phi = 2.0 * PI * r / spiral.track_width;
                let pass = ((phi - opposite) / (2.0 * PI)).floor().max(-1.0) as i64;
                if pass != frozen.0 {
                    frozen = (pass, pass_offset(seed, pass, *sigma)?);
                }
                frozen.1
            }
            _ => 0.0,
        };
        let (ux, uy) = if r > 0.0 { (x / r, y / r) } else { (1.0, 0.0) };
        let (bx, by) = (x + offset * ux, y + offset * uy);
        let distance = (bx - receiver[0]).hypot(by - receiver[1]);
        let found = match detection {
            Detection::Sphere { rd, .. } => distance <= rd,
            Detection::Window { power, energy, samples, .. } => {
                collected += power(distance) * dt;
                let window_ends = (k + 1) % samples as u64 == 0;
                let found = window_ends && collected > energy;
                if window_ends {
                    collected = 0.0;
                }
                found
            }
        };
        if found {
            return Ok(Pass { detected: true, time: Some(t), revolutions: Some(r / spiral.track_width) });
        }
        k += 1;
    }
    Ok(Pass { detected: false, time: None, revolutions: None })
}

/// The frozen offset of pass `pass` (from -1 on) of the run with `seed`: its own ChaCha8 position,
/// so that a pass's offset does not depend on which passes were evaluated before it.
fn pass_offset(seed: u64, pass: i64, sigma: f64) -> Result<f64, InvalidParameter> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_word_pos((pass + 1) as u128 * 16);
    let normal = Normal::new(0.0, sigma).map_err(|_| InvalidParameter::new("sigma", "be finite", sigma))?;
    Ok(normal.sample(&mut rng))
}

/// The probability that the HSM with jitter frozen per pass misses the receiver at `receiver`,
/// computed from the spiral's geometry instead of by sampling offsets.
///
/// On a pass the beam lies at (r(phi) + n) u(phi), u the unit vector at angle phi and n the pass's
/// offset. At one phi it comes within R_d of the receiver R for the n in
///   (R.u - r(phi)) -+ sqrt(R_d^2 - |R x u|^2)   (where |R x u| <= R_d),
/// so a pass detects for n in the union of these intervals over its angles, and misses with
/// probability 1 - P(n in union), n ~ N(0, sigma^2). Passes are independent: the product over
/// passes, split at the angle opposite the receiver as in `scan_once`. Unlike Eq. P_tot this
/// keeps the spiral's true shape: its centre, its end at R_uc, and passes that cross obliquely.
pub fn frozen_miss_probability(spiral: &Spiral, rd: f64, sigma: f64, receiver: [f64; 2]) -> f64 {
    let b = spiral.b();
    let end = spiral.final_angle();
    let phi_cdf = |x: f64| 0.5 * libm::erfc(-x / (sigma * std::f64::consts::SQRT_2));
    let near = |phi: f64| {
        let (ux, uy) = (phi.cos(), phi.sin());
        let cross = receiver[0] * uy - receiver[1] * ux;
        let half = (rd * rd - cross * cross).max(0.0).sqrt();
        let centre = receiver[0] * ux + receiver[1] * uy - b * phi;
        (centre - half, centre + half)
    };
    // The angles at which the beam's line passes within R_d of the receiver: windows around its
    // direction and the opposite one (every angle when it lies within R_d of the centre).
    let distance = receiver[0].hypot(receiver[1]);
    let theta = receiver[1].atan2(receiver[0]);
    let width = if distance > rd { (rd / distance).asin() } else { PI };
    let mut miss = 1.0;
    let mut start = 0.0;
    let mut pass_end = first_pass_end(receiver);
    while start < end {
        let stop = pass_end.min(end);
        let mut intervals: Vec<(f64, f64)> = Vec::new();
        let first = ((start - width - theta) / PI).floor() as i64;
        for k in first..=first + 4 {
            let (a, z) = ((theta + k as f64 * PI - width).max(start), (theta + k as f64 * PI + width).min(stop));
            if z > a {
                // The interval ends are smooth in phi: 256 samples place them within 1e-5 R_d.
                let samples = (0..=256).map(|i| near(a + (z - a) * i as f64 / 256.0));
                intervals
                    .push(samples.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (lo, hi)| (l.min(lo), h.max(hi))));
            }
        }
        intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut covered = 0.0;
        let mut reach = f64::NEG_INFINITY;
        for (lo, hi) in intervals {
            let lo = lo.max(reach);
            if hi > lo {
                covered += phi_cdf(hi) - phi_cdf(lo);
                reach = hi;
            }
        }
        miss *= 1.0 - covered;
        start = stop;
        pass_end += 2.0 * PI;
    }
    miss
}

/// The expected failure probability of the frozen-per-pass HSM for receivers drawn from
/// N(0, sigma_uc^2) per axis and kept inside R_uc: `frozen_miss_probability` averaged with
/// the midpoint rule over `radii` rings of equal probability, `angles` receivers on each.
pub fn frozen_p_fail(spiral: &Spiral, rd: f64, sigma: f64, sigma_uc: f64, radii: usize, angles: usize) -> f64 {
    let inside = 1.0 - (-0.5 * (spiral.radius / sigma_uc).powi(2)).exp();
    let mut total = 0.0;
    for i in 0..radii {
        let q = inside * (i as f64 + 0.5) / radii as f64;
        let r = sigma_uc * (-2.0 * (1.0 - q).ln()).sqrt();
        for j in 0..angles {
            let a = 2.0 * PI * (j as f64 + 0.5) / angles as f64;
            total += frozen_miss_probability(spiral, rd, sigma, [r * a.cos(), r * a.sin()]);
        }
    }
    total / (radii * angles) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    use units::URAD;

    fn sphere(rd: f64, dt: f64) -> Detection<'static> {
        Detection::Sphere { rd: rd * URAD, dt }
    }

    #[test]
    fn a_window_detects_where_its_energy_says() {
        // 1 W within 2.7 urad of the beam, none beyond; the track 1 urad inside the receiver
        // crosses that disc along a 5 urad chord, 0.167 s at 30 urad/s.
        let s = spiral(4.0);
        let power = |d: f64| if d <= 2.7 * URAD { 1.0 } else { 0.0 };
        let receiver = [9.0 * URAD, 0.0];
        // Some 0.1 s window lies wholly inside the crossing: 0.1 J.
        let short = Detection::Window { power: &power, energy: 0.05, window: 0.1, samples: 10, reach: 2.7 * URAD };
        assert!(scan_once(&s, short, receiver, &RadialJitter::None, 1).unwrap().detected);
        // Half a second inside one window never happens.
        let long = Detection::Window { power: &power, energy: 0.5, window: 1.0, samples: 100, reach: 2.7 * URAD };
        assert!(!scan_once(&s, long, receiver, &RadialJitter::None, 1).unwrap().detected);
    }

    #[test]
    fn skipping_what_cannot_detect_changes_no_outcome() {
        // The same runs evaluated at every sample (an infinite reach skips nothing) and with the
        // skips: the same detections at the same times, for every jitter and both detections.
        let s = Spiral { track_width: 5.8 * URAD, speed: 6.0 * URAD, radius: 30.0 * URAD };
        let rd = 3.0 * URAD;
        let power = |d: f64| (-2.0 * (d / (2.5 * URAD)).powi(2)).exp();
        let platform = RadialJitter::Platform(attitude::JitterConfig {
            controller: attitude::Controller::LOW,
            str_noise: 4.848e-6,
            str_rate: 10.0,
            torque_noise_asd: 1e-6,
            inertia: 1000.0,
            internal_rate: 100.0,
            seed: 0,
        });
        let mut detected = 0;
        for seed in 0..60u64 {
            let a = seed as f64 * 2.4;
            let r = (2.0 + 0.45 * seed as f64) * URAD;
            let receiver = [r * a.cos(), r * a.sin()];
            for jitter in [platform, RadialJitter::FrozenPerPass { sigma: 0.7 * URAD }, RadialJitter::None] {
                let dt = rd / s.speed / 10.0;
                // The sphere as a window of one sample that any power fills.
                let inside = |d: f64| if d <= rd { 1.0 } else { 0.0 };
                let sphere = Detection::Window {
                    power: &inside,
                    energy: 0.5 * dt,
                    window: dt,
                    samples: 1,
                    reach: f64::INFINITY,
                };
                let window =
                    |reach| Detection::Window { power: &power, energy: 0.12, window: 1.0 / 6.0, samples: 2, reach };
                // exp(-2 (4.5 / 2.5)^2) / 6 < 0.12 / 10^4 / 6: nothing fills a window from 4.5 urad on.
                for (skipping, every) in
                    [(Detection::Sphere { rd, dt }, sphere), (window(4.5 * URAD), window(f64::INFINITY))]
                {
                    let a = scan_once(&s, skipping, receiver, &jitter, seed).unwrap();
                    let b = scan_once(&s, every, receiver, &jitter, seed).unwrap();
                    assert_eq!(a, b, "seed {seed}, receiver {receiver:?}, {jitter:?}");
                    detected += a.detected as u32;
                }
            }
        }
        // Both outcomes occur.
        assert!(detected > 20 && detected < 340, "{detected}");
    }

    fn spiral(track_width: f64) -> Spiral {
        Spiral { track_width: track_width * URAD, speed: 30.0 * URAD, radius: 20.0 * URAD }
    }

    #[test]
    fn frozen_passes_miss_as_often_as_the_geometry_predicts() {
        // Receivers within the first turns, where the spiral is least like Eq. P_tot's straight
        // tracks, and further out between tracks: sampled offsets against the integral over them.
        let s = Spiral { track_width: 5.8 * URAD, speed: 6.0 * URAD, radius: 14.0 * URAD };
        let (rd, sigma) = (3.0 * URAD, 0.7 * URAD);
        let jitter = RadialJitter::FrozenPerPass { sigma };
        for receiver in [[0.0, 3.5], [4.5, 1.0], [-5.5, 0.3], [8.9, 0.2], [-6.0, 8.3]] {
            let receiver = receiver.map(|x| x * URAD);
            let expected = frozen_miss_probability(&s, rd, sigma, receiver);
            let runs = 4000;
            let misses = (0..runs)
                .filter(|&seed| {
                    !scan_once(&s, Detection::Sphere { rd, dt: rd / s.speed / 20.0 }, receiver, &jitter, seed)
                        .unwrap()
                        .detected
                })
                .count() as f64;
            let p = misses / runs as f64;
            let tolerance = 4.0 * (expected * (1.0 - expected) / runs as f64).sqrt() + 1e-3;
            assert!((p - expected).abs() < tolerance, "{receiver:?}: sampled {p}, geometry {expected}");
        }
    }

    #[test]
    fn frozen_geometry_without_jitter_is_all_or_nothing() {
        let s = spiral(6.0);
        let sigma = 1e-4 * URAD;
        assert!(frozen_miss_probability(&s, 2.7 * URAD, sigma, [15.0 * URAD, 0.0]) > 1.0 - 1e-9);
        assert!(frozen_miss_probability(&s, 2.7 * URAD, sigma, [12.0 * URAD, 0.0]) < 1e-9);
    }

    #[test]
    fn without_jitter_overlapping_tracks_find_every_receiver() {
        let s = spiral(4.0);
        for k in 0..50 {
            let a = k as f64 * 0.77;
            let r = (1.0 + 0.37 * k as f64) * URAD;
            let p = scan_once(&s, sphere(2.7, 0.005), [r * a.cos(), r * a.sin()], &RadialJitter::None, 1).unwrap();
            assert!(p.detected, "{k}");
        }
    }

    #[test]
    fn without_jitter_a_receiver_midway_between_separate_tracks_is_missed() {
        // D_t = 6 > 2 R_d = 5.4: the point midway between turns 2 and 3 along phi = 0 is missed.
        let s = spiral(6.0);
        let p = scan_once(&s, sphere(2.7, 0.005), [15.0 * URAD, 0.0], &RadialJitter::None, 1).unwrap();
        assert!(!p.detected);
        let hit = scan_once(&s, sphere(2.7, 0.005), [12.0 * URAD, 0.0], &RadialJitter::None, 1).unwrap();
        assert!(hit.detected);
    }
}
