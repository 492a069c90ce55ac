//! Far field of a Gaussian beam clipped by the circular transmit aperture (paper section
//! "Optical design for in-field pointing", Fig. 1c).
//!
//! With the aperture field E(r) = E0 exp(-r^2/w0^2) for r <= R_A and zero outside, the
//! Fraunhofer integral gives the far-field amplitude at angle theta, distance L:
//!
//!   U(theta) = (2 pi / (lambda L)) * integral_0^R_A E(r) J0(k r theta) r dr,   k = 2 pi / lambda.
//!
//! In the dimensionless variables u = r / R_A, v = k R_A theta, alpha = R_A / w0 the profile
//! depends on alpha alone:
//!
//!   g(v) = integral_0^1 exp(-alpha^2 u^2) J0(v u) u du,   g(0) = (1 - exp(-alpha^2)) / (2 alpha^2),
//!
//! and the intensity relative to the beam axis is F(theta) = (g(v) / g(0))^2.

use serde::{Deserialize, Serialize};
use std::sync::Arc;
use units::InvalidParameter;

use units::SPEED_OF_LIGHT;

/// g(v) by composite Simpson quadrature; the number of panels grows with v so that every
/// oscillation of J0 is resolved (error below 1e-7 of g(0) for v up to a few hundred).
pub fn aperture_integral(alpha: f64, v: f64) -> f64 {
    let panels = 2 * (32 + 4 * v.abs().ceil() as usize);
    let h = 1.0 / panels as f64;
    let f = |u: f64| (-alpha * alpha * u * u).exp() * libm::j0(v * u) * u;
    let interior: f64 = (1..panels)
        .map(|i| {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            w * f(i as f64 * h)
        })
        .sum();
    (f(0.0) + interior + f(1.0)) * h / 3.0
}

/// Beyond this v the quadrature, whose cost grows with v, gives way to [`aperture_integral_far`].
const DIRECT_END: f64 = 1000.0;

/// g(v) for large v, from integrating by parts twice: the aperture's edge dominates,
///
///   g(v) = exp(-alpha^2) (J1(v) / v - 2 alpha^2 J0(v) / v^2) + O(v^-2.5),
///
/// within 2e-3 of the edge term's envelope exp(-alpha^2) sqrt(2 / (pi v)) / v of the quadrature
/// at v = 1000 for every accepted alpha, and cheap at any v (a far field seen a hundred beam
/// widths off axis, or an aperture of many wavelengths).
pub fn aperture_integral_far(alpha: f64, v: f64) -> f64 {
    let v = v.abs();
    (-alpha * alpha).exp() * (libm::j1(v) / v - 2.0 * alpha * alpha * libm::j0(v) / (v * v))
}

/// g(0) in closed form.
pub fn aperture_integral_on_axis(alpha: f64) -> f64 {
    (1.0 - (-alpha * alpha).exp()) / (2.0 * alpha * alpha)
}

bounded_cache::bounded_cache! {
    /// The profiles used most recently, by truncation ratio, so that an instance reset and
    /// initialized again (every run of a Monte Carlo worker), and every other instance of the
    /// process, reuses the table entries computed so far instead of computing them anew; 16 of
    /// them (at most 96 kB each) so that a sweep over truncation ratios does not grow memory
    /// without bound (instances keep theirs alive however many there are).
    static PROFILES: BoundedCache<u64, Arc<Profile>> = 16;
}

/// Tabulated normalised intensity F(v) for one truncation ratio, linearly interpolated.
///
/// The table step (0.02 in v, i.e. 17 nrad on sky for the LISA telescope) keeps the
/// interpolation error below 3e-5 of the peak; beyond the table the integral is evaluated
/// directly. Each entry is computed the first time an offset needs it (one quadrature, about
/// 60 us): the whole table, 6001 entries, took a FarFieldLink 0.35 s to leave initialization,
/// while a link is mostly looked at near the few offsets its beam sweeps over. An entry is the
/// same number whenever and on whichever thread it is computed, so results do not depend on
/// the order of the lookups.
#[derive(Debug)]
pub struct Profile {
    alpha: f64,
    g0: f64,
    step: f64,
    intensity: Vec<std::sync::OnceLock<f64>>,
    /// The 1/e^2 width in v, found once: every instance initialized asks for it.
    e2_width: std::sync::OnceLock<f64>,
}

const TABLE_STEP: f64 = 0.02;
/// v = 120 is 102 urad on sky for the LISA telescope: beyond the whole scan region.
const TABLE_END: f64 = 120.0;

impl Profile {
    fn compute(alpha: f64) -> Profile {
        let g0 = aperture_integral_on_axis(alpha);
        let n = (TABLE_END / TABLE_STEP).round() as usize;
        let intensity = (0..=n).map(|_| std::sync::OnceLock::new()).collect();
        Profile { alpha, g0, step: TABLE_STEP, intensity, e2_width: std::sync::OnceLock::new() }
    }

    /// Table entry `i`, F(i step), computed on first use.
    fn entry(&self, i: usize) -> f64 {
        *self.intensity[i].get_or_init(|| (aperture_integral(self.alpha, i as f64 * self.step) / self.g0).powi(2))
    }

    /// The profile for `alpha`, shared by every far field that uses it.
    pub fn shared(alpha: f64) -> Arc<Profile> {
        // Keyed by the bits: the same ratio, exactly, shares a table.
        PROFILES.get_or_insert_with(alpha.to_bits(), |_| Arc::new(Profile::compute(alpha)))
    }

    /// F(v) = I(v) / I(0).
    pub fn intensity(&self, v: f64) -> f64 {
        let x = v.abs() / self.step;
        let i = x.floor() as usize;
        if i + 1 < self.intensity.len() {
            let f = x - i as f64;
            self.entry(i) * (1.0 - f) + self.entry(i + 1) * f
        } else if v.abs() <= DIRECT_END {
            (aperture_integral(self.alpha, v) / self.g0).powi(2)
        } else {
            (aperture_integral_far(self.alpha, v) / self.g0).powi(2)
        }
    }

    /// The first v > 0 where the amplitude g(v) changes sign (the first dark ring), searched up
    /// to the end of the table: a weakly truncated beam (large alpha) is nearly Gaussian, its
    /// first ring lies where the truncation ripple, of relative size exp(-alpha^2), outgrows the
    /// Gaussian core, and below the quadrature's resolution the central lobe is taken to end at
    /// the table's end.
    pub fn first_null(&self) -> f64 {
        let g = |v: f64| aperture_integral(self.alpha, v);
        let mut lo = 0.0;
        while g(lo + 0.05) > 0.0 {
            lo += 0.05;
            if lo >= TABLE_END {
                return TABLE_END;
            }
        }
        bisect(g, lo, lo + 0.05, 0.0)
    }

    /// The v at which F has dropped to `level` (0 < level < 1) inside the central lobe.
    pub fn width_at(&self, level: f64) -> f64 {
        let null = self.first_null();
        bisect(|v| (aperture_integral(self.alpha, v) / self.g0).powi(2), 0.0, null, level)
    }
}

/// Root of the decreasing function `f - target` on [lo, hi] by bisection to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, target: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Geometry of one transmitter-receiver pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Laser wavelength lambda [m].
    pub wavelength: f64,
    /// Transmit aperture radius R_A [m].
    pub aperture_radius: f64,
    /// Truncation ratio alpha = R_A / w0 [1].
    pub truncation_ratio: f64,
    /// Distance L between the spacecraft [m].
    pub distance: f64,
    /// Receive aperture radius [m].
    pub rx_aperture_radius: f64,
}

impl Geometry {
    /// The paper's LISA values: 1064 nm, 40 cm aperture, R_A/w0 = 1.12, 5e9 m arm.
    pub const LISA: Geometry = Geometry {
        wavelength: 1.064e-6,
        aperture_radius: 0.2,
        truncation_ratio: 1.12,
        distance: 5e9,
        rx_aperture_radius: 0.2,
    };

    /// Dimensionless far-field coordinate v = k R_A theta for an angle theta [rad].
    pub fn v(&self, theta: f64) -> f64 {
        2.0 * std::f64::consts::PI / self.wavelength * self.aperture_radius * theta
    }

    /// Angle [rad] for a dimensionless coordinate v.
    pub fn theta(&self, v: f64) -> f64 {
        v / self.v(1.0)
    }

    /// Share of the Gaussian's power outside the aperture: exp(-2 alpha^2).
    pub fn clipped_fraction(&self) -> f64 {
        (-2.0 * self.truncation_ratio.powi(2)).exp()
    }

    /// On-axis far-field intensity per transmitted (unclipped Gaussian) power [1/m^2]:
    /// I0/P = (2 pi/(lambda L))^2 (2 alpha^2/pi) R_A^2 g(0)^2.
    pub fn peak_intensity_per_watt(&self) -> f64 {
        let a = self.truncation_ratio;
        let k_l = 2.0 * std::f64::consts::PI / (self.wavelength * self.distance);
        k_l * k_l
            * (2.0 * a * a / std::f64::consts::PI)
            * self.aperture_radius.powi(2)
            * aperture_integral_on_axis(a).powi(2)
    }

    /// On-axis link loss: power into the receive aperture per transmitted power,
    /// (I0/P) pi R_rx^2 (equals 2 (pi R_A R_rx/(lambda L))^2 (1 - e^{-alpha^2})^2 / alpha^2).
    pub fn link_loss(&self) -> f64 {
        self.peak_intensity_per_watt() * std::f64::consts::PI * self.rx_aperture_radius.powi(2)
    }

    /// One-way light time L/c [s].
    pub fn light_time(&self) -> f64 {
        self.distance / SPEED_OF_LIGHT
    }

    /// Checks the geometry, naming the first quantity that is not physical.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        for (name, x) in [
            ("wavelength", self.wavelength),
            ("aperture_radius", self.aperture_radius),
            ("truncation_ratio", self.truncation_ratio),
            ("distance", self.distance),
            ("rx_aperture_radius", self.rx_aperture_radius),
        ] {
            InvalidParameter::check_positive(name, x)?;
        }
        Ok(())
    }
}

/// The far field of one transmitter seen at the receiver's distance.
#[derive(Debug, Clone)]
pub struct FarField {
    /// The link's geometry and optics.
    pub geometry: Geometry,
    profile: Arc<Profile>,
}

impl FarField {
    /// The far field of `geometry`, its profile shared with every far field of the same
    /// truncation ratio.
    pub fn new(geometry: Geometry) -> FarField {
        FarField { geometry, profile: Profile::shared(geometry.truncation_ratio) }
    }

    /// F(theta) = I(theta)/I(0) at an angle theta [rad] off the beam axis.
    pub fn intensity(&self, theta: f64) -> f64 {
        self.profile.intensity(self.geometry.v(theta))
    }

    /// 1/e^2 half-angle of the far-field intensity [rad].
    pub fn beam_radius(&self) -> f64 {
        let v = *self.profile.e2_width.get_or_init(|| self.profile.width_at((-2.0f64).exp()));
        self.geometry.theta(v)
    }

    /// Half width at half maximum [rad].
    pub fn hwhm(&self) -> f64 {
        self.geometry.theta(self.profile.width_at(0.5))
    }

    /// Angle of the first dark ring [rad].
    pub fn first_null(&self) -> f64 {
        self.geometry.theta(self.profile.first_null())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use units::URAD;

    #[test]
    fn every_accepted_truncation_ratio_has_a_central_lobe_found_in_bounded_time() {
        for alpha in [0.2, 0.5, 1.12, 2.0, 2.5, 3.0] {
            let p = Profile::compute(alpha);
            let (null, e2) = (p.first_null(), p.width_at((-2.0f64).exp()));
            assert!(e2 > 0.0 && e2 < null && null <= TABLE_END, "alpha {alpha}: {e2} {null}");
        }
    }

    #[test]
    fn the_edge_asymptote_takes_over_from_the_quadrature_without_a_jump() {
        for alpha in [0.2, 1.12, 3.0] {
            // Compared where J0 and J1 are both far from their zeros, relative to the envelope.
            for v in [DIRECT_END - 1.3, DIRECT_END + 0.4] {
                let (direct, far) = (aperture_integral(alpha, v), aperture_integral_far(alpha, v));
                let envelope = (-alpha * alpha).exp() * (2.0 / (std::f64::consts::PI * v)).sqrt() / v;
                assert!((direct - far).abs() < 2e-3 * envelope, "alpha {alpha}, v {v}: {direct} vs {far}");
            }
        }
        let p = Profile::compute(1.12);
        assert!(p.intensity(1e12) < 1e-30 && p.intensity(1e12) >= 0.0);
    }

    fn lisa() -> FarField {
        FarField::new(Geometry::LISA)
    }

    #[test]
    fn quadrature_matches_closed_form_on_axis() {
        let a = 1.12;
        let rel = aperture_integral(a, 0.0) / aperture_integral_on_axis(a) - 1.0;
        assert!(rel.abs() < 1e-7, "{rel}");
    }

    #[test]
    fn beam_widths_match_the_physics_notes() {
        let ff = lisa();
        assert!((ff.beam_radius() / URAD - 2.505).abs() < 0.005, "{}", ff.beam_radius());
        assert!((ff.hwhm() / URAD - 1.544).abs() < 0.005, "{}", ff.hwhm());
        assert!((ff.first_null() / URAD - 3.97).abs() < 0.01, "{}", ff.first_null());
    }

    #[test]
    fn clipped_fraction_and_link_loss() {
        let g = Geometry::LISA;
        assert!((g.clipped_fraction() - 0.0814).abs() < 5e-5);
        let a: f64 = g.truncation_ratio;
        let closed = 2.0
            * (std::f64::consts::PI * g.aperture_radius * g.rx_aperture_radius / (g.wavelength * g.distance)).powi(2)
            * (1.0 - (-a * a).exp()).powi(2)
            / (a * a);
        assert!((g.link_loss() / closed - 1.0).abs() < 1e-12);
        assert!((g.link_loss() / 4.545e-10 - 1.0).abs() < 0.01, "{}", g.link_loss());
    }

    #[test]
    fn tail_is_below_the_gaussian() {
        let ff = lisa();
        let f = ff.intensity(3.3 * URAD);
        assert!((f / 0.0163 - 1.0).abs() < 0.02, "{f}");
        let w = ff.beam_radius();
        let gaussian = (-2.0 * (3.3 * URAD / w).powi(2)).exp();
        assert!((gaussian - 0.0311).abs() < 5e-4, "{gaussian}");
    }

    #[test]
    fn table_agrees_with_direct_integral_to_a_thousandth_of_peak() {
        let ff = lisa();
        let p = Profile::shared(1.12);
        let mut worst: f64 = 0.0;
        for i in 0..5000 {
            let v = i as f64 * 0.0237;
            let direct = (aperture_integral(1.12, v) / p.g0).powi(2);
            worst = worst.max((p.intensity(v) - direct).abs());
        }
        assert!(worst < 1e-4, "{worst}");
        // Beyond the table the direct integral takes over without a jump.
        let edge = ff.geometry.theta(TABLE_END);
        let (a, b) = (ff.intensity(edge * 0.99999), ff.intensity(edge * 1.00001));
        assert!((a - b).abs() < 1e-9, "{a} {b}");
    }

    #[test]
    fn light_time_of_a_lisa_arm() {
        assert!((Geometry::LISA.light_time() - 16.678).abs() < 1e-3);
    }
}
