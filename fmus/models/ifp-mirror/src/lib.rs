//! IfpMirror FMU: the in-field pointing mirror of one transceiver.
//!
//! A scanner traces the Archimedean spiral of `scan::Spiral` from the centre out to R_uc at
//! constant speed, restarting from the centre after each scan without detection, up to
//! `max_scans`. A waiter holds its nominal pointing. On the rising edge of `detected` (its own
//! camera) the mirror freezes, and `reorient_time` after the detection (`detection_time`) moves
//! its deflection to the measured direction `target` added to the deflection of the line of
//! sight it was measured against (`target_time`), and holds it there (`pointed`). The inertial line of sight is the
//! deflection plus the platform attitude plus the mirror's own jitter:
//!
//!   point = deflect + att + n_mirror.

#![warn(missing_docs)]
use fmi2_export::{Model, ModelError, StepOutcome};
use ifp_mirror_variables::Variables;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use scan::Spiral;
use serde::{Deserialize, Serialize};
use units::InvalidParameter;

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

/// The model's state between steps: the spiral, the phase (scanning, re-orienting, pointed)
/// and the mirror jitter.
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
    /// The deflection at an earlier `time` of the current phase, or of the scan before it when a
    /// new scan has begun since (the scan law is known, so no history needs keeping).
    fn deflection_at(&self, time: f64) -> [f64; 2] {
        match self.phase {
            Phase::Scanning { since } if time < since && self.scans > 0 => {
                self.spiral.position((time - since + self.scan_duration).max(0.0)).0
            }
            Phase::Scanning { since } => self.spiral.position((time - since).max(0.0)).0,
            _ => self.deflection(time),
        }
    }

    /// The deflection's rate of change between the jumps of re-pointing: the scan's velocity.
    fn deflection_rate(&self, time: f64) -> [f64; 2] {
        match self.phase {
            Phase::Scanning { since } => self.spiral.velocity(time - since),
            _ => [0.0; 2],
        }
    }

    /// The earliest time from `time` on at which the deflection can lie within `reach` of `w`,
    /// or at which its motion changes (a scan's end, the re-pointing), whichever is first; `time`
    /// when it may now or `reach` is not positive; the largest double if never.
    fn reach_time(&self, time: f64, w: [f64; 2], reach: f64) -> f64 {
        let near = |d: [f64; 2]| (d[0] - w[0]).hypot(d[1] - w[1]) <= reach;
        if !(reach > 0.0) {
            return time;
        }
        match self.phase {
            Phase::Scanning { since } => self
                .spiral
                .next_near(time - since, w, reach, scan::Near::Point)
                .map_or(since + self.scan_duration, |t| since + t)
                .max(time),
            Phase::Reorienting { since, from, .. } if time < since + self.reorient_time => {
                if near(from) {
                    time
                } else {
                    since + self.reorient_time
                }
            }
            _ => {
                if near(self.deflection(time)) {
                    time
                } else {
                    f64::MAX
                }
            }
        }
    }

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
    fmi2_export::saved_as_copy!();

    fn initialize(v: &Variables, start_time: f64) -> Result<Self, ModelError> {
        let spiral = v.spiral();
        spiral.check()?;
        let phase = match v.role {
            0 => Phase::Scanning { since: start_time },
            1 => Phase::Waiting,
            other => return Err(InvalidParameter::new("role", "be 0 (scanner) or 1 (waiter)", other).into()),
        };
        let max_scans = u32::try_from(v.max_scans)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| InvalidParameter::new("max_scans", "be at least 1", v.max_scans))?;
        if !(v.reorient_time >= 0.0 && v.reorient_time.is_finite()) {
            return Err(InvalidParameter::new("reorient_time", "be non-negative", v.reorient_time).into());
        }
        if !(v.mirror_jitter_rate > 0.0) {
            return Err(InvalidParameter::new("mirror_jitter_rate", "be positive", v.mirror_jitter_rate).into());
        }
        let seed = u64::try_from(v.seed).map_err(|_| InvalidParameter::new("seed", "be non-negative", v.seed))?;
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
        v.point_time = time;
        v.reach_time = self.reach_time(time, [v.watch_x, v.watch_y], v.watch_reach);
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

    fn do_step(&mut self, v: &mut Variables, _rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        let end = time + step;
        let rising = v.detected && !self.last_detected;
        self.last_detected = v.detected;
        if rising && matches!(self.phase, Phase::Waiting | Phase::Scanning { .. } | Phase::GaveUp) {
            // The target was measured against the line of sight of target_time, which the
            // detection reaches a few communication steps later: applied to the deflection of
            // that time, the new direction does not depend on the step or the master's order.
            // Up to the step's end: a master that stepped the camera first (Gauss-Seidel) hands
            // over a detection made during this very step.
            let known = |t: f64| (0.0..=end).contains(&t);
            let measured_against =
                if known(v.target_time) { self.deflection_at(v.target_time) } else { self.deflection(time) };
            let to = [measured_against[0] + v.target_x, measured_against[1] + v.target_y];
            let since = if known(v.detection_time) { v.detection_time } else { time };
            self.phase = Phase::Reorienting { since, from: self.deflection(time), to };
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

    /// The pointing's first derivative as the mirror moves it: the scan's velocity (the attitude
    /// is an input and the mirror jitter is held between its draws), so a master can pass the
    /// beam's motion within the next step to the link.
    fn output_derivative(&self, _v: &Variables, vr: u32, order: i32, time: f64) -> Option<f64> {
        use ifp_mirror_variables::vr;
        let rate = self.deflection_rate(time);
        match (vr, order) {
            (vr::POINT_X | vr::DEFLECT_X, 1) => Some(rate[0]),
            (vr::POINT_Y | vr::DEFLECT_Y, 1) => Some(rate[1]),
            (vr::POINT_TIME, 1) => Some(1.0),
            (vr::SCAN_RADIUS_NOW, 1) => Some(match self.phase {
                Phase::Scanning { since } => {
                    let (d, r) = self.spiral.position(time - since);
                    if r > 0.0 { (d[0] * rate[0] + d[1] * rate[1]) / r } else { self.spiral.speed }
                }
                _ => 0.0,
            }),
            _ => None,
        }
    }
}

fmi2_export::export_fmi2!(IfpMirror);
fmi3_export::export_fmi3!(IfpMirror);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_deflection_comes_within_reach_before_reach_time() {
        let v = Variables::default();
        let mut mirror = IfpMirror::initialize(&v, 0.0).unwrap();
        let (w, reach) = ([14e-6, -9e-6], 6e-6);
        // The default scan, 200 urad/s: a pass lasts some 0.05 s.
        let (mut t, step) = (0.0, 0.0005);
        let mut visits = 0;
        while t < mirror.scan_duration {
            let next = mirror.reach_time(t, w, reach);
            assert!(next >= t);
            // Every time before `next` keeps its distance.
            let mut u = t;
            while u < next.min(mirror.scan_duration) {
                let d = mirror.deflection(u);
                assert!((d[0] - w[0]).hypot(d[1] - w[1]) > reach, "{u} s, before {next} s");
                u += step;
            }
            if next < mirror.scan_duration {
                visits += 1;
            }
            // On past the pass.
            t = next + 0.1;
        }
        assert!(visits >= 2, "{visits}");
        // Without a watch every time may matter; a held mirror far away never comes near.
        assert_eq!(mirror.reach_time(3.0, w, 0.0), 3.0);
        mirror.phase = Phase::Pointed { at: 1.0, to: [40e-6, 0.0] };
        assert_eq!(mirror.reach_time(3.0, w, reach), f64::MAX);
    }

    /// A scanner told at `detect_at` (the first communication point after it) of a detection made
    /// at 5.3 s against its line of sight of 5.2 s (inside the first scan): the direction it re-points to.
    fn repointed(step: f64) -> [f64; 2] {
        let mut v = Variables::default();
        let mut mirror = IfpMirror::initialize(&v, 0.0).unwrap();
        let (mut t, mut k) = (0.0, 0u64);
        while !matches!(mirror.phase, Phase::Pointed { .. }) {
            if t >= 5.3 {
                (v.detected, v.target_x, v.target_y, v.target_time, v.detection_time) = (true, 3e-6, -2e-6, 5.2, 5.3);
            }
            mirror.do_step(&mut v, &[], t, step).unwrap();
            k += 1;
            t = k as f64 * step;
        }
        mirror.calculate_values(&mut v, t);
        assert!((v.pointed_time - (5.3 + v.reorient_time)).abs() < 1e-12, "re-orientation counted from the detection");
        [v.deflect_x, v.deflect_y]
    }

    #[test]
    fn the_repointed_direction_does_not_depend_on_the_step() {
        let reference = repointed(0.0025);
        let v = Variables::default();
        let mirror = IfpMirror::initialize(&v, 0.0).unwrap();
        let at = mirror.spiral.position(5.2).0;
        assert!((reference[0] - (at[0] + 3e-6)).abs() < 1e-15 && (reference[1] - (at[1] - 2e-6)).abs() < 1e-15);
        for step in [0.005, 0.01, 0.02, 0.05, 0.2, 0.35] {
            let d = repointed(step);
            assert!((d[0] - reference[0]).abs() < 1e-12 && (d[1] - reference[1]).abs() < 1e-12, "{step}: {d:?}");
        }
    }

    #[test]
    fn a_detection_made_during_the_step_counts_from_its_own_time() {
        // As a Gauss-Seidel master hands it over: the camera already stepped to the step's end.
        let mut v = Variables::default();
        let mut mirror = IfpMirror::initialize(&v, 0.0).unwrap();
        mirror.do_step(&mut v, &[], 0.0, 5.0).unwrap();
        (v.detected, v.target_time, v.detection_time) = (true, 5.002, 5.0025);
        mirror.do_step(&mut v, &[], 5.0, 0.0025).unwrap();
        assert!(matches!(mirror.phase, Phase::Reorienting { since, .. } if since == 5.0025));
    }

    #[test]
    fn a_measurement_from_the_scan_before_uses_that_scan() {
        let v = Variables { max_scans: 3, ..Variables::default() };
        let mut mirror = IfpMirror::initialize(&v, 0.0).unwrap();
        let mut w = v.clone();
        let d = mirror.scan_duration;
        mirror.do_step(&mut w, &[], 0.0, d + 0.01).unwrap();
        assert_eq!(mirror.scans, 1);
        let before = mirror.deflection_at(d - 0.5);
        assert_eq!(before, mirror.spiral.position(d - 0.5).0);
    }
}
