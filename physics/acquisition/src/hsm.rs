//! The Hard Sphere Model (paper section "Acquisition failure dependency on track-width"): the
//! beam centre moves along the spiral with radial jitter only, and the receiver counts as found
//! the first time the centre comes within R_d of it.

use attitude::{Jitter, JitterConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use scan::Spiral;
use std::f64::consts::PI;

/// Where the radial jitter comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RadialJitter {
    /// The platform jitter of the AttitudeControl generator (its x axis), seeded per run.
    Platform(JitterConfig),
    /// A fresh N(0, sigma^2) offset for every pass of the beam by the receiver, constant during
    /// it: the assumption behind the analytical models. Passes are separated at the angle
    /// opposite the receiver, so that no pass is split between two offsets.
    FrozenPerPass {
        sigma: f64,
    },
    None,
}

/// The outcome of one scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pass {
    pub detected: bool,
    /// Time into the scan at which the receiver was found [s].
    pub time: Option<f64>,
    /// Revolutions of the spiral completed by then.
    pub revolutions: Option<f64>,
}

/// Scans once from the centre to R_uc, sampling every `dt`, for a receiver at `receiver` [rad].
pub fn scan_once(
    spiral: &Spiral,
    rd: f64,
    receiver: [f64; 2],
    jitter: &RadialJitter,
    seed: u64,
    dt: f64,
) -> Result<Pass, String> {
    let mut platform = match jitter {
        RadialJitter::Platform(c) => Some(Jitter::new(&JitterConfig { seed, ..*c }, 0.0)?),
        _ => None,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut frozen = (i64::MIN, 0.0);
    // The angle (in [pi, 3 pi)) at which one pass by the receiver ends and the next begins.
    let opposite = receiver[1].atan2(receiver[0]).rem_euclid(2.0 * PI) + PI;
    let steps = (spiral.duration() / dt).ceil() as u64;
    for k in 0..=steps {
        let t = (k as f64 * dt).min(spiral.duration());
        let ([x, y], r) = spiral.position(t);
        let offset = match (jitter, platform.as_mut()) {
            (RadialJitter::Platform(_), Some(j)) => {
                j.advance_to(t);
                j.at(t)[0].0
            }
            (RadialJitter::FrozenPerPass { sigma }, _) => {
                let phi = 2.0 * PI * r / spiral.track_width;
                let pass = ((phi - opposite) / (2.0 * PI)).floor().max(-1.0) as i64;
                if pass != frozen.0 {
                    frozen = (pass, Normal::new(0.0, *sigma).map_err(|e| e.to_string())?.sample(&mut rng));
                }
                frozen.1
            }
            _ => 0.0,
        };
        let (ux, uy) = if r > 0.0 { (x / r, y / r) } else { (1.0, 0.0) };
        let (bx, by) = (x + offset * ux, y + offset * uy);
        if (bx - receiver[0]).hypot(by - receiver[1]) <= rd {
            return Ok(Pass { detected: true, time: Some(t), revolutions: Some(r / spiral.track_width) });
        }
    }
    Ok(Pass { detected: false, time: None, revolutions: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    const URAD: f64 = 1e-6;

    fn spiral(track_width: f64) -> Spiral {
        Spiral { track_width: track_width * URAD, speed: 30.0 * URAD, radius: 20.0 * URAD }
    }

    #[test]
    fn without_jitter_overlapping_tracks_find_every_receiver() {
        let s = spiral(4.0);
        for k in 0..50 {
            let a = k as f64 * 0.77;
            let r = (1.0 + 0.37 * k as f64) * URAD;
            let p = scan_once(&s, 2.7 * URAD, [r * a.cos(), r * a.sin()], &RadialJitter::None, 1, 0.005).unwrap();
            assert!(p.detected, "{k}");
        }
    }

    #[test]
    fn without_jitter_a_receiver_midway_between_separate_tracks_is_missed() {
        // D_t = 6 > 2 R_d = 5.4: the point midway between turns 2 and 3 along phi = 0 is missed.
        let s = spiral(6.0);
        let p = scan_once(&s, 2.7 * URAD, [15.0 * URAD, 0.0], &RadialJitter::None, 1, 0.005).unwrap();
        assert!(!p.detected);
        let hit = scan_once(&s, 2.7 * URAD, [12.0 * URAD, 0.0], &RadialJitter::None, 1, 0.005).unwrap();
        assert!(hit.detected);
    }
}
