//! IfpMirror FMU: the in-field pointing mirror of one transceiver.
//!
//! A scanner traces the Archimedean spiral of `scan::Spiral` from the centre out to R_uc at
//! constant speed, restarting from the centre after each scan without detection, up to
//! `max_scans`. A waiter holds its nominal pointing. On the rising edge of `detected` (its own
//! camera) the mirror freezes, and `reorient_time` later moves its deflection by the measured
//! direction `target` and holds it there (`pointed`). The inertial line of sight is the
//! deflection plus the platform attitude plus the mirror's own jitter:
//!
//!   point = deflect + att + n_mirror.

use fmi2_export::{Model, StepOutcome};
use fmu_variables::ifp_mirror::Variables;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use scan::Spiral;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum Phase {
    /// A waiter before detection.
    Waiting,
    /// Tracing the spiral of a scan that started at `since`.
    Scanning {
        since: f64,
    },
    /// All scans ended without detection.
    GaveUp,
    /// Detected at `since`: deflection held at `from` until `since + T_rd`, then `to`.
    Reorienting {
        since: f64,
        from: [f64; 2],
        to: [f64; 2],
    },
    Pointed {
        at: f64,
        to: [f64; 2],
    },
}

/// White jitter of the mirror, drawn on a fixed grid from the start time and held.
#[derive(Clone, Serialize, Deserialize)]
struct MirrorJitter {
    rms: f64,
    period: f64,
    start: f64,
    /// Grid interval whose value is `value`.
    index: u64,
    value: [f64; 2],
    rng: ChaCha8Rng,
}

impl MirrorJitter {
    fn interval(&self, t: f64) -> u64 {
        ((t - self.start) / self.period + 1e-9).floor().max(0.0) as u64
    }

    fn draw(&mut self) {
        if self.rms > 0.0 {
            let (x, y): (f64, f64) = (self.rng.sample(StandardNormal), self.rng.sample(StandardNormal));
            self.value = [self.rms * x, self.rms * y];
        }
    }

    fn advance_to(&mut self, t: f64) {
        let target = self.interval(t);
        while self.index < target {
            self.index += 1;
            self.draw();
        }
    }
}

#[derive(Clone, Serialize, Deserialize)]
pub struct IfpMirror {
    spiral: Spiral,
    scan_duration: f64,
    max_scans: u32,
    reorient_time: f64,
    phase: Phase,
    scans: u32,
    scan_complete: bool,
    last_detected: bool,
    jitter: MirrorJitter,
}

impl IfpMirror {
    fn deflection(&self, time: f64) -> [f64; 2] {
        match self.phase {
            Phase::Waiting | Phase::GaveUp => [0.0; 2],
            Phase::Scanning { since } => self.spiral.position(time - since).0,
            Phase::Reorienting { since, from, to } => {
                if time >= since + self.reorient_time {
                    to
                } else {
                    from
                }
            }
            Phase::Pointed { to, .. } => to,
        }
    }
}

impl Model for IfpMirror {
    type Variables = Variables;

    fn initialize(v: &Variables, start_time: f64) -> Result<Self, String> {
        let spiral = v.spiral();
        spiral.check()?;
        let phase = match v.role {
            0 => Phase::Scanning { since: start_time },
            1 => Phase::Waiting,
            other => return Err(format!("role must be 0 (scanner) or 1 (waiter), got {other}")),
        };
        let max_scans = u32::try_from(v.max_scans)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| format!("max_scans must be at least 1, got {}", v.max_scans))?;
        if !(v.reorient_time >= 0.0 && v.reorient_time.is_finite()) {
            return Err(format!("reorient_time must be non-negative, got {}", v.reorient_time));
        }
        if !(v.mirror_jitter_rate > 0.0) {
            return Err(format!("mirror_jitter_rate must be positive, got {}", v.mirror_jitter_rate));
        }
        let seed = u64::try_from(v.seed).map_err(|_| format!("seed must be non-negative, got {}", v.seed))?;
        let mut jitter = MirrorJitter {
            rms: v.mirror_jitter_rms,
            period: 1.0 / v.mirror_jitter_rate,
            start: start_time,
            index: 0,
            value: [0.0; 2],
            rng: ChaCha8Rng::seed_from_u64(seed),
        };
        jitter.draw();
        Ok(IfpMirror {
            spiral,
            scan_duration: spiral.duration(),
            max_scans,
            reorient_time: v.reorient_time,
            phase,
            scans: 0,
            scan_complete: false,
            last_detected: false,
            jitter,
        })
    }

    fn calculate_values(&self, v: &mut Variables, time: f64) {
        let d = self.deflection(time);
        (v.deflect_x, v.deflect_y) = (d[0], d[1]);
        let j = self.jitter.value;
        v.point_x = d[0] + v.att_x + j[0];
        v.point_y = d[1] + v.att_y + j[1];
        v.scanning = matches!(self.phase, Phase::Scanning { .. });
        v.scan_complete = self.scan_complete;
        v.scans = self.scans as i32;
        v.scan_radius_now = match self.phase {
            Phase::Scanning { since } => self.spiral.position(time - since).1,
            _ => 0.0,
        };
        (v.pointed, v.pointed_time) = match self.phase {
            Phase::Pointed { at, .. } => (true, at),
            _ => (false, -1.0),
        };
        v.scan_limit = self.spiral.radius;
        v.scan_duration = self.scan_duration;
        v.revolutions = self.spiral.revolutions();
    }

    fn do_step(&mut self, v: &mut Variables, time: f64, step: f64) -> Result<StepOutcome, String> {
        let end = time + step;
        let rising = v.detected && !self.last_detected;
        self.last_detected = v.detected;
        if rising && matches!(self.phase, Phase::Waiting | Phase::Scanning { .. } | Phase::GaveUp) {
            let from = self.deflection(time);
            let to = [from[0] + v.target_x, from[1] + v.target_y];
            self.phase = Phase::Reorienting { since: time, from, to };
        }
        while let Phase::Scanning { since } = self.phase {
            let finished = since + self.scan_duration;
            if finished > end {
                break;
            }
            self.scans += 1;
            self.scan_complete = true;
            self.phase = if self.scans >= self.max_scans { Phase::GaveUp } else { Phase::Scanning { since: finished } };
        }
        if let Phase::Reorienting { since, to, .. } = self.phase {
            let at = since + self.reorient_time;
            if at <= end {
                self.phase = Phase::Pointed { at, to };
            }
        }
        self.jitter.advance_to(end);
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmi2!(IfpMirror);
