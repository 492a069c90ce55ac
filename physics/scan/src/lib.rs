//! The search spiral of the scanning spacecraft (paper Fig. 1b): an Archimedean spiral
//! r = D_t phi / (2 pi) of track width D_t, traced from the centre outwards at constant linear
//! speed gamma along the curve, up to the scan radius R_uc.
//!
//! With b = D_t / (2 pi) the arc length from the centre to angle phi is
//!
//!   s(phi) = (b / 2) (phi sqrt(1 + phi^2) + asinh(phi)),
//!
//! so the position at time t is found exactly by solving s(phi) = gamma t for phi (Newton's
//! method, which converges monotonically from above because s is convex), including near the
//! centre where the small-angle forms r ~ sqrt(2 b gamma t) do not hold.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use units::InvalidParameter;

/// One scan's spiral: its track width, speed along the curve and the radius it ends at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spiral {
    /// Track width D_t: radial distance between adjacent turns [rad].
    pub track_width: f64,
    /// Linear speed gamma along the curve [rad/s].
    pub speed: f64,
    /// Scan radius R_uc at which one scan ends [rad].
    pub radius: f64,
}

impl Spiral {
    /// Refuses a non-positive or non-finite width, speed or radius, naming it.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        for (name, x) in [("track_width", self.track_width), ("scan_speed", self.speed), ("scan radius", self.radius)] {
            InvalidParameter::check_positive(name, x)?;
        }
        Ok(())
    }

    /// The spiral's radius per angle, r = b phi: b = D_t / (2 pi) [rad/rad].
    pub fn b(&self) -> f64 {
        self.track_width / (2.0 * PI)
    }

    /// Arc length from the centre to angle phi [rad on sky].
    pub fn arc_length(&self, phi: f64) -> f64 {
        Self::arc_length_of(self.b(), phi, (1.0 + phi * phi).sqrt())
    }

    /// s(phi) with q = sqrt(1 + phi^2) given: asinh(phi) = ln(phi + q) for the angles of a
    /// spiral (phi >= 0), a logarithm and no more.
    fn arc_length_of(b: f64, phi: f64, q: f64) -> f64 {
        0.5 * b * (phi * q + (phi + q).ln())
    }

    /// The angle phi at which the arc length is s.
    pub fn angle_at_arc_length(&self, s: f64) -> f64 {
        if s <= 0.0 {
            return 0.0;
        }
        let b = self.b();
        let mut phi = (2.0 * s / b).sqrt();
        for _ in 0..100 {
            let q = (1.0 + phi * phi).sqrt();
            let step = (Self::arc_length_of(b, phi, q) - s) / (b * q);
            phi -= step;
            if step.abs() <= 1e-15 * phi.max(1.0) {
                break;
            }
        }
        phi
    }

    /// Final angle of one scan: r(phi_end) = R_uc.
    pub fn final_angle(&self) -> f64 {
        self.radius / self.b()
    }

    /// Number of turns of one scan.
    pub fn revolutions(&self) -> f64 {
        self.final_angle() / (2.0 * PI)
    }

    /// Duration of one scan from the centre to R_uc [s]: the exact T_uc.
    pub fn duration(&self) -> f64 {
        self.arc_length(self.final_angle()) / self.speed
    }

    /// Deflection (x, y) [rad] and radius [rad] a time t after the scan started (t within one
    /// scan).
    pub fn position(&self, t: f64) -> ([f64; 2], f64) {
        self.at_angle(self.angle_at_arc_length(self.speed * t))
    }

    /// Deflection (x, y) [rad] and radius [rad] at spiral angle phi.
    pub fn at_angle(&self, phi: f64) -> ([f64; 2], f64) {
        let r = self.b() * phi;
        let (sin, cos) = phi.sin_cos();
        ([r * cos, r * sin], r)
    }

    /// Velocity (dx/dt, dy/dt) [rad/s] a time t after the scan started: with ds/dphi =
    /// b sqrt(1 + phi^2) and ds/dt = gamma, dphi/dt = gamma / (b sqrt(1 + phi^2)), and
    /// d(b phi cos phi, b phi sin phi)/dphi = b (cos phi - phi sin phi, sin phi + phi cos phi).
    pub fn velocity(&self, t: f64) -> [f64; 2] {
        let phi = self.angle_at_arc_length(self.speed * t);
        let (sin, cos) = phi.sin_cos();
        let per_angle = self.speed / (1.0 + phi * phi).sqrt();
        [per_angle * (cos - phi * sin), per_angle * (sin + phi * cos)]
    }
}

/// Which beam positions can come near a direction, for [`Spiral::next_near`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Near {
    /// The spiral's point itself, displaced in any direction by at most the reach: it lies
    /// within the reach of the direction only where its radius does and, seen from the centre,
    /// within asin(reach / |w|) of the direction's angle.
    Point,
    /// Any point of the ray through the spiral's point, displaced along it by any amount (radial
    /// jitter): only its distance to the line through the centre bounds it, |w| |sin(phi -
    /// phi_w)|, on either side of the centre.
    Line,
}

impl Spiral {
    /// The spiral angle a time t after the scan started.
    pub fn angle_at(&self, t: f64) -> f64 {
        self.angle_at_arc_length(self.speed * t)
    }

    /// The time into the scan at which the spiral reaches angle phi.
    pub fn time_at_angle(&self, phi: f64) -> f64 {
        self.arc_length(phi) / self.speed
    }

    /// The earliest time, from `t` on and within the scan, at which the beam can be within
    /// `reach` [rad] of the direction `w` [rad], as `near` says what the beam can be; `None`
    /// when no such time remains. A lower bound on the distance decides, so the times returned
    /// are a superset of those at which the beam is that near, and a search may skip every time
    /// before the one returned.
    pub fn next_near(&self, t: f64, w: [f64; 2], reach: f64, near: Near) -> Option<f64> {
        self.next_near_from(t, self.angle_at(t.max(0.0)), w, reach, near)
    }

    /// [`Spiral::next_near`] with the spiral angle at `t`, `phi`, known.
    pub fn next_near_from(&self, t: f64, phi: f64, w: [f64; 2], reach: f64, near: Near) -> Option<f64> {
        let distance = w[0].hypot(w[1]);
        let end = self.final_angle();
        let (mut from, mut to) = (phi, end);
        if near == Near::Point {
            from = from.max((distance - reach) / self.b());
            to = to.min((distance + reach) / self.b());
        }
        if reach < distance {
            // Within half_width of the direction's angle, once a turn (a point) or every half
            // turn (the line, both sides of the centre); widened by a hair against rounding.
            let half_width = (reach / distance).asin() * (1.0 + 1e-9) + 1e-12;
            let period = if near == Near::Point { 2.0 * PI } else { PI };
            let into = (from - w[1].atan2(w[0]) + half_width).rem_euclid(period);
            if into > 2.0 * half_width {
                from += period - into;
            }
        }
        (from <= to).then(|| self.time_at_angle(from).max(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use units::URAD;

    fn spiral() -> Spiral {
        Spiral { track_width: 5.7 * URAD, speed: 6.0 * URAD, radius: 3.44 * 14.5 * URAD }
    }

    /// Brute force: the first sample time from `t` at which `near`'s lower bound on the distance
    /// is within `reach`.
    fn first_near(s: &Spiral, t: f64, w: [f64; 2], reach: f64, near: Near) -> Option<f64> {
        let dt = 1e-3;
        let (mut k, end) = ((t / dt).ceil() as u64, s.duration());
        while k as f64 * dt <= end {
            let tk = k as f64 * dt;
            let ([x, y], _) = s.position(tk);
            let (sin, cos) = s.angle_at(tk).sin_cos();
            let d = match near {
                Near::Point => (x - w[0]).hypot(y - w[1]),
                Near::Line => (w[0] * sin - w[1] * cos).abs(),
            };
            if d <= reach {
                return Some(tk);
            }
            k += 1;
        }
        None
    }

    #[test]
    fn next_near_skips_only_what_cannot_be_near() {
        let s = spiral();
        for (w, reach) in [([20e-6, 5e-6], 3e-6), ([-7e-6, -30e-6], 8e-6), ([1e-6, 0.5e-6], 3e-6), ([60e-6, 0.0], 4e-6)]
        {
            for near in [Near::Point, Near::Line] {
                for t in [0.0, 13.7, 100.0, 240.0] {
                    let found = s.next_near(t, w, reach, near);
                    match (found, first_near(&s, t, w, reach, near)) {
                        (Some(a), Some(b)) => {
                            assert!(a >= t && a <= b + 1e-9, "{w:?} {near:?} from {t}: {a} after {b}")
                        }
                        (None, Some(b)) => panic!("{w:?} {near:?} from {t}: none, but near at {b}"),
                        _ => {}
                    }
                }
            }
        }
        // Far outside the scan a point never comes near; the line does, once a half turn.
        assert_eq!(s.next_near(0.0, [200e-6, 0.0], 3e-6, Near::Point), None);
        let line = s.next_near(0.0, [200e-6, 0.0], 3e-6, Near::Line).unwrap();
        assert!(s.angle_at(line).rem_euclid(PI) < 0.02 || s.angle_at(line).rem_euclid(PI) > PI - 0.02);
    }

    #[test]
    fn constant_speed_along_the_curve_even_at_the_centre() {
        let s = spiral();
        let dt = 1e-3;
        for t in [1e-3, 0.05, 0.3, 2.0, 100.0, 1000.0] {
            let (a, _) = s.position(t);
            let (b, _) = s.position(t + dt);
            let v = (b[0] - a[0]).hypot(b[1] - a[1]) / dt;
            assert!((v / s.speed - 1.0).abs() < 1e-4, "t={t}: {v}");
        }
    }

    #[test]
    fn velocity_is_the_derivative_of_the_position() {
        let s = spiral();
        for t in [1e-3, 0.05, 0.3, 2.0, 100.0, 1000.0f64] {
            let h = 1e-6 * t.max(1.0);
            let (a, _) = s.position(t - h);
            let (b, _) = s.position(t + h);
            let v = s.velocity(t);
            for i in 0..2 {
                assert!((v[i] - (b[i] - a[i]) / (2.0 * h)).abs() < 1e-6 * s.speed, "t={t}: {v:?}");
            }
            assert!((v[0].hypot(v[1]) / s.speed - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn arc_length_inversion_is_exact() {
        let s = spiral();
        for phi in [1e-6, 0.01, 1.0, 10.0, 55.0] {
            let back = s.angle_at_arc_length(s.arc_length(phi));
            assert!((back - phi).abs() <= 1e-12 * phi.max(1e-3), "{phi} {back}");
        }
    }

    #[test]
    fn duration_approaches_the_area_formula() {
        // T_uc = pi R_uc^2 / (D_t gamma) for many turns; the excess length is
        // (b/2)(1/2 + ln 2 phi) to leading order.
        let s = spiral();
        let area = PI * s.radius.powi(2) / (s.track_width * s.speed);
        let phi = s.final_angle();
        let excess = 0.5 * s.b() * (0.5 + (2.0 * phi).ln()) / s.speed;
        assert!(((s.duration() - area) / excess - 1.0).abs() < 1e-3, "{} vs {area}", s.duration());
        let (_, r) = s.position(s.duration());
        assert!((r / s.radius - 1.0).abs() < 1e-12);
    }
}
