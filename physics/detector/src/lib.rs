//! The acquisition sensor of one transceiver (paper section "Detection performance for variable
//! scan rates", Eq. SNR).
//!
//! For S photons of the beam integrated over t_int on a region of interest of N_pix pixels,
//!
//!   SNR = S Qe / sqrt(S Qe + N_pix t_int (N_r^2 f_s + S_sl Qe + D_dark)),
//!
//! with quantum efficiency Qe, read noise N_r per pixel and frame at frame rate f_s, dark current
//! D_dark, and stray light S_sl = I_rad Omega / (h nu) photons per pixel and second from the
//! radiant intensity I_rad through the pixel's solid angle Omega = (pixel scale * M)^2.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use rand::Rng;
use rand_distr::{Distribution, Normal, Poisson};
use serde::{Deserialize, Serialize};
use units::InvalidParameter;

/// Planck constant [J s] (exact, SI definition).
pub const PLANCK: f64 = 6.626_070_15e-34;
use units::SPEED_OF_LIGHT;

/// The acquisition sensor: optics, pixels, noise and stray light, as the AcquisitionCamera's
/// parameters give them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Detector {
    /// Laser wavelength [m], for the photon energy.
    pub wavelength: f64,
    /// Quantum efficiency Qe [1].
    pub quantum_efficiency: f64,
    /// Side of the square region of interest [pixels]; N_pix = roi_size^2.
    pub roi_size: u32,
    /// Read noise N_r [e-/pixel/frame].
    pub read_noise: f64,
    /// Frame rate f_s [Hz].
    pub frame_rate: f64,
    /// Dark current D_dark [e-/pixel/s].
    pub dark_current: f64,
    /// Stray-light radiant intensity on the detector I_rad [W/sr].
    pub stray_radiant_intensity: f64,
    /// Pixel scale on sky [rad].
    pub pixel_scale: f64,
    /// Telescope magnification M [1].
    pub magnification: f64,
    /// Point-spread function, full width at half maximum on sky [rad].
    pub psf_fwhm: f64,
    /// Field of view, full diameter on sky [rad].
    pub field_of_view: f64,
}

/// What one integration window measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Signal electrons (expected, or background-subtracted counts of a sampled frame).
    pub signal_e: f64,
    /// Signal-to-noise ratio of the window (Eq. SNR).
    pub snr: f64,
    /// Measured spot direction relative to the line of sight [rad].
    pub centroid: [f64; 2],
}

impl Detector {
    /// Refuses parameters outside their physical ranges, naming the first one.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        let positive = [
            ("wavelength", self.wavelength),
            ("frame_rate", self.frame_rate),
            ("pixel_scale", self.pixel_scale),
            ("magnification", self.magnification),
            ("psf_fwhm", self.psf_fwhm),
            ("field_of_view", self.field_of_view),
        ];
        for (name, x) in positive {
            InvalidParameter::check_positive(name, x)?;
        }
        for (name, x) in [
            ("read_noise", self.read_noise),
            ("dark_current", self.dark_current),
            ("stray_radiant_intensity", self.stray_radiant_intensity),
        ] {
            InvalidParameter::check_non_negative(name, x)?;
        }
        if !(self.quantum_efficiency > 0.0 && self.quantum_efficiency <= 1.0) {
            return Err(InvalidParameter::new("quantum_efficiency", "lie in (0, 1]", self.quantum_efficiency));
        }
        if self.roi_size == 0 {
            return Err(InvalidParameter::new("roi_size", "be at least 1 pixel", self.roi_size));
        }
        Ok(())
    }

    /// h nu [J].
    pub fn photon_energy(&self) -> f64 {
        PLANCK * SPEED_OF_LIGHT / self.wavelength
    }

    /// Omega: solid angle of one pixel at the detector, (pixel scale * M)^2 [sr].
    pub fn pixel_solid_angle(&self) -> f64 {
        (self.pixel_scale * self.magnification).powi(2)
    }

    /// I_rad Omega: stray-light power on one pixel [W].
    pub fn stray_power_per_pixel(&self) -> f64 {
        self.stray_radiant_intensity * self.pixel_solid_angle()
    }

    /// S_sl: stray-light photons per pixel and second.
    pub fn stray_rate(&self) -> f64 {
        self.stray_power_per_pixel() / self.photon_energy()
    }

    /// N_pix.
    pub fn roi_pixels(&self) -> f64 {
        (self.roi_size as f64).powi(2)
    }

    /// Mean background electrons per pixel and second: stray light and dark current.
    pub fn background_rate(&self) -> f64 {
        self.stray_rate() * self.quantum_efficiency + self.dark_current
    }

    /// Noise variance per pixel and second [e-^2/s]: N_r^2 f_s + S_sl Qe + D_dark.
    pub fn noise_variance_rate(&self) -> f64 {
        self.read_noise.powi(2) * self.frame_rate + self.background_rate()
    }

    /// The paper's Eq. SNR for `signal_photons` integrated over `t_int` seconds; 0 where there is
    /// neither signal nor noise (a noiseless detector in the dark), not 0/0.
    pub fn snr(&self, signal_photons: f64, t_int: f64) -> f64 {
        let e = signal_photons * self.quantum_efficiency;
        let noise = (e + self.roi_pixels() * t_int * self.noise_variance_rate()).sqrt();
        if noise == 0.0 { 0.0 } else { e / noise }
    }

    /// Photons needed for a given SNR: the inverse of Eq. SNR,
    /// S Qe = (k^2 + sqrt(k^4 + 4 k^2 B)) / 2 with B = N_pix t_int (...).
    pub fn photons_for_snr(&self, snr: f64, t_int: f64) -> f64 {
        let k2 = snr * snr;
        let b = self.roi_pixels() * t_int * self.noise_variance_rate();
        0.5 * (k2 + (k2 * k2 + 4.0 * k2 * b).sqrt()) / self.quantum_efficiency
    }

    /// Photons of `energy` joules.
    pub fn photons(&self, energy: f64) -> f64 {
        energy / self.photon_energy()
    }

    /// Whether a direction relative to the line of sight lies inside the field of view.
    pub fn in_field(&self, spot: [f64; 2]) -> bool {
        spot[0].hypot(spot[1]) <= 0.5 * self.field_of_view
    }

    /// Gaussian sigma of the PSF on sky [rad].
    pub fn psf_sigma(&self) -> f64 {
        self.psf_fwhm / (2.0 * (2.0 * std::f64::consts::LN_2).sqrt())
    }

    /// 1-sigma error per axis of a centre-of-gravity centroid over the ROI [rad]:
    ///   sigma_c^2 = [S_e (sigma_psf^2 + p^2/12) + v N^2 (N^2 - 1) p^2 / 12] / S_e^2,
    /// the signal's own shot noise spread over the PSF plus the background noise v per pixel
    /// weighted by each pixel's distance from the spot (ROI of N x N pixels of size p, centred
    /// on the spot, background subtracted).
    pub fn centroid_sigma(&self, signal_e: f64, t_int: f64) -> f64 {
        if signal_e <= 0.0 {
            return f64::INFINITY;
        }
        let p = self.pixel_scale;
        let n = self.roi_size as f64;
        let v = t_int * self.noise_variance_rate();
        let var = signal_e * (self.psf_sigma().powi(2) + p * p / 12.0) + v * n * n * (n * n - 1.0) * p * p / 12.0;
        var.sqrt() / signal_e
    }

    /// Expected-value detection (the paper's): the SNR of the expected counts, and a centroid with
    /// the CoG error the SNR implies.
    pub fn expected<R: Rng>(&self, rng: &mut R, signal_photons: f64, spot: [f64; 2], t_int: f64) -> Measurement {
        let signal_e = signal_photons * self.quantum_efficiency;
        let sigma = self.centroid_sigma(signal_e, t_int);
        let centroid = if sigma.is_finite() {
            let n = Normal::new(0.0, sigma).expect("finite sigma");
            [spot[0] + n.sample(rng), spot[1] + n.sample(rng)]
        } else {
            [0.0, 0.0]
        };
        Measurement { signal_e, snr: self.snr(signal_photons, t_int), centroid }
    }

    /// The grid index of the first column (row) of the ROI read for a spot at `x0` on one axis:
    /// k0 = round(x0 / p - N / 2), so that the ROI is placed on the spot to within half a pixel.
    fn roi_origin(&self, x0: f64) -> i64 {
        (x0 / self.pixel_scale - self.roi_size as f64 / 2.0).round() as i64
    }

    /// The expected frame of one window (no noise): the ROI's photo-electrons per pixel,
    ///
    ///   E_ij = S_e f_i(x0) f_j(y0) + B,   f_k(x0) = Phi((k + 1) p; x0, sigma_psf) - Phi(k p; x0, sigma_psf),
    ///
    /// the `signal_e` electrons of the spot spread by the Gaussian PSF (sigma_psf from
    /// `psf_fwhm`) integrated over each pixel (pixel k covers [k p, (k + 1) p) on sky from the line
    /// of sight, the ROI starts at k0 = round(x0 / p - N / 2) per axis), on the mean background
    /// B = (S_sl Qe + D_dark) t_int of the noise terms of Eq. SNR.
    pub fn expected_frame(&self, signal_e: f64, spot: [f64; 2], t_int: f64) -> Frame {
        let p = self.pixel_scale;
        let n = self.roi_size as i64;
        let sigma = self.psf_sigma();
        // Share of the PSF falling on each pixel column (row) of the ROI, per axis.
        let shares = |x0: f64| -> (i64, Vec<f64>) {
            let k0 = self.roi_origin(x0);
            let cdf = |x: f64| 0.5 * libm::erfc(-(x - x0) / (sigma * std::f64::consts::SQRT_2));
            (k0, (k0..k0 + n).map(|k| cdf((k + 1) as f64 * p) - cdf(k as f64 * p)).collect())
        };
        let (kx, sx) = shares(spot[0]);
        let (ky, sy) = shares(spot[1]);
        let background = self.background_rate() * t_int;
        let electrons = sy.iter().flat_map(|&fy| sx.iter().map(move |&fx| signal_e * fx * fy + background)).collect();
        Frame { origin: [kx, ky], size: self.roi_size, pixel_scale: p, background, electrons }
    }

    /// A real frame: the expected frame ([`Self::expected_frame`]) with Poisson shot noise of
    /// signal, stray light and dark current and Gaussian read noise of f_s t_int frames drawn in
    /// each pixel; detection and centroid from the measured counts with the known mean background
    /// subtracted ([`Frame::centre_of_gravity`]), the SNR that of Eq. SNR with the measured signal.
    pub fn sampled<R: Rng>(
        &self,
        rng: &mut R,
        signal_photons: f64,
        spot: [f64; 2],
        t_int: f64,
    ) -> (Measurement, Frame) {
        let read = self.read_noise * (self.frame_rate * t_int).sqrt();
        let mut frame = self.expected_frame(signal_photons * self.quantum_efficiency, spot, t_int);
        let read_noise = Normal::new(0.0, read.max(f64::MIN_POSITIVE)).expect("finite read noise");
        for e in &mut frame.electrons {
            let mean = *e;
            let shot = if mean > 0.0 { Poisson::new(mean).expect("positive mean").sample(rng) } else { 0.0 };
            *e = shot + if read > 0.0 { read_noise.sample(rng) } else { 0.0 };
        }
        let (sum, centroid) = frame.centre_of_gravity();
        let noise = self.roi_pixels() * t_int * self.noise_variance_rate();
        let snr = sum / (sum.max(0.0) + noise).sqrt();
        (Measurement { signal_e: sum, snr, centroid }, frame)
    }
}

/// One frame of the region of interest the camera reads: photo-electrons per pixel, and where
/// the pixels lie on sky.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// The grid index (k_x, k_y) of the first column and row: column i covers
    /// [(k_x + i) p, (k_x + i + 1) p) on sky from the line of sight, row j likewise in y.
    pub origin: [i64; 2],
    /// Its side N [pixels].
    pub size: u32,
    /// The pixel scale p on sky [rad].
    pub pixel_scale: f64,
    /// The mean background B per pixel [e-]: stray light and dark current over the window.
    pub background: f64,
    /// Electrons of row j, column i at j N + i (row-major, y then x).
    pub electrons: Vec<f64>,
}

impl Frame {
    /// The background-subtracted sum and centre of gravity [rad] of the frame:
    ///
    ///   S = sum_ij (E_ij - B),   c_x = sum_ij (E_ij - B) (k_x + i + 1/2) p / S,
    ///
    /// c_y likewise; the centroid is (0, 0) where S is not positive. The sums run row by row,
    /// column by column, so that a user who repeats them in that order gets the same numbers.
    pub fn centre_of_gravity(&self) -> (f64, [f64; 2]) {
        let n = self.size as usize;
        let p = self.pixel_scale;
        let (mut sum, mut mx, mut my) = (0.0, 0.0, 0.0);
        for (index, &e) in self.electrons.iter().enumerate() {
            let (j, i) = (index / n, index % n);
            let counts = e - self.background;
            let (x, y) = ((self.origin[0] + i as i64) as f64 + 0.5, (self.origin[1] + j as i64) as f64 + 0.5);
            sum += counts;
            mx += counts * x * p;
            my += counts * y * p;
        }
        let centroid = if sum > 0.0 { [mx / sum, my / sum] } else { [0.0, 0.0] };
        (sum, centroid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    pub fn lisa() -> Detector {
        Detector {
            wavelength: 1.064e-6,
            quantum_efficiency: 0.7,
            roi_size: 9,
            read_noise: 15.0,
            frame_rate: 500.0,
            dark_current: 1.2e5,
            stray_radiant_intensity: 200e-6,
            pixel_scale: 0.94e-6,
            magnification: 134.0,
            psf_fwhm: 3.75e-6,
            field_of_view: 400e-6,
        }
    }

    #[test]
    fn a_noiseless_detector_in_the_dark_has_snr_zero_not_nan() {
        let dark = Detector { read_noise: 0.0, dark_current: 0.0, stray_radiant_intensity: 0.0, ..lisa() };
        assert_eq!(dark.snr(0.0, 0.01), 0.0);
        assert_eq!(dark.snr(100.0, 0.01), (100.0f64 * 0.7).sqrt());
    }

    #[test]
    fn stray_light_matches_the_paper() {
        let d = lisa();
        assert!((d.pixel_solid_angle() / 1.6e-8 - 1.0).abs() < 0.01);
        assert!((d.stray_power_per_pixel() / 3.2e-12 - 1.0).abs() < 0.01);
        assert!((d.stray_rate() / 1.71e7 - 1.0).abs() < 0.01);
    }

    #[test]
    fn snr_inversion_round_trips() {
        let d = lisa();
        let s = d.photons_for_snr(40.0, 5e-3);
        assert!((d.snr(s, 5e-3) - 40.0).abs() < 1e-9);
    }

    #[test]
    fn sampled_frames_agree_with_expected_values() {
        let d = lisa();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let t = 5e-3;
        let photons = d.photons_for_snr(40.0, t);
        // On a pixel centre the ROI is centred on the spot and encloses erf(N p / (2 sqrt2 sigma))^2
        // of the PSF.
        let p = d.pixel_scale;
        let spot = [1.5 * p, -2.5 * p];
        let enclosed = libm::erf(4.5 * p / (std::f64::consts::SQRT_2 * d.psf_sigma())).powi(2);
        let runs = 2000;
        let ms: Vec<Measurement> = (0..runs).map(|_| d.sampled(&mut rng, photons, spot, t).0).collect();
        let mean = ms.iter().map(|m| m.signal_e).sum::<f64>() / runs as f64;
        let expected = photons * d.quantum_efficiency * enclosed;
        assert!((mean / expected - 1.0).abs() < 0.01, "{mean} vs {expected}");
        let sigma = d.centroid_sigma(photons * d.quantum_efficiency, t);
        let scatter = (ms.iter().map(|m| (m.centroid[0] - spot[0]).powi(2)).sum::<f64>() / runs as f64).sqrt();
        assert!((scatter / sigma - 1.0).abs() < 0.1, "{scatter} vs {sigma}");
        // The paper's claim: at SNR 40 the CoG error stays below a third of a pixel.
        assert!(sigma < d.pixel_scale / 3.0);
    }

    /// The bound on |c_x - x0| of the expected frame's centre of gravity per axis: the infinite
    /// pixel grid has its mean at x0 (to the aliasing term p exp(-2 pi^2 sigma^2 / p^2), 1e-25 p
    /// here), so the ROI's centre of gravity is off by the moment of the PSF outside it,
    /// |c_x - x0| <= sum over both edges of [sigma phi(beta) + p/2 Q(beta)] / (1 - m_out), with
    /// beta the edge's distance from x0 in sigmas, Q the normal tail and m_out the PSF mass outside.
    fn truncation_bound(d: &Detector, frame: &Frame, x0: f64, axis: usize) -> f64 {
        let (p, sigma) = (d.pixel_scale, d.psf_sigma());
        let edges = [frame.origin[axis] as f64 * p, (frame.origin[axis] + frame.size as i64) as f64 * p];
        let betas = [(x0 - edges[0]) / sigma, (edges[1] - x0) / sigma];
        let tail = |b: f64| 0.5 * libm::erfc(b / std::f64::consts::SQRT_2);
        let pdf = |b: f64| (-0.5 * b * b).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let moment: f64 = betas.iter().map(|&b| sigma * pdf(b) + 0.5 * p * tail(b)).sum();
        moment / (1.0 - betas.iter().map(|&b| tail(b)).sum::<f64>())
    }

    #[test]
    fn the_expected_frame_holds_the_enclosed_signal_on_the_background_centred_on_the_spot() {
        let d = lisa();
        let t = 5e-3;
        let signal_e = d.photons_for_snr(40.0, t) * d.quantum_efficiency;
        let p = d.pixel_scale;
        for spot in [[1.5 * p, -2.5 * p], [1.3 * p, -0.8 * p], [-7.77 * p, 3.02 * p]] {
            let frame = d.expected_frame(signal_e, spot, t);
            assert_eq!(frame.electrons.len(), 81);
            assert!((frame.background / (d.background_rate() * t) - 1.0).abs() < 1e-15);
            let min = frame.electrons.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(min > frame.background, "every pixel holds some signal on the background");
            let (sum, cog) = frame.centre_of_gravity();
            let enclosed = |axis: usize| {
                let cdf = |x: f64| 0.5 * libm::erfc(-(x - spot[axis]) / (std::f64::consts::SQRT_2 * d.psf_sigma()));
                let k0 = frame.origin[axis] as f64;
                cdf((k0 + 9.0) * p) - cdf(k0 * p)
            };
            let expected = signal_e * enclosed(0) * enclosed(1);
            assert!((sum / expected - 1.0).abs() < 1e-9, "{sum} vs {expected}");
            for axis in 0..2 {
                let (error, bound) = ((cog[axis] - spot[axis]).abs(), truncation_bound(&d, &frame, spot[axis], axis));
                assert!(error <= bound, "axis {axis} of {spot:?}: {error} beyond {bound}");
                assert!(bound < 0.06 * p, "the 9-pixel ROI leaves little of the PSF out: {bound}");
            }
        }
        // Off the ROI's centre the truncation is real, and the bound is of its size.
        let spot = [1.3 * p, -0.8 * p];
        let frame = d.expected_frame(signal_e, spot, t);
        let error = (frame.centre_of_gravity().1[1] - spot[1]).abs();
        assert!(error > 0.2 * truncation_bound(&d, &frame, spot[1], 1), "{error}");
    }

    #[test]
    fn a_sampled_frame_is_the_expected_one_with_noise_and_its_centre_of_gravity_is_the_measurement() {
        let d = lisa();
        let t = 5e-3;
        let photons = d.photons_for_snr(40.0, t);
        let spot = [0.3 * d.pixel_scale, 0.1 * d.pixel_scale];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let expected = d.expected_frame(photons * d.quantum_efficiency, spot, t);
        let runs = 400;
        let mut mean = vec![0.0; expected.electrons.len()];
        for _ in 0..runs {
            let (m, frame) = d.sampled(&mut rng, photons, spot, t);
            assert_eq!(
                (frame.origin, frame.size, frame.background),
                (expected.origin, expected.size, expected.background)
            );
            assert_eq!(frame.centre_of_gravity(), (m.signal_e, m.centroid));
            mean.iter_mut().zip(&frame.electrons).for_each(|(s, e)| *s += e / runs as f64);
        }
        // Each pixel's mean against its expectation, within 4 standard errors of the shot and read noise.
        let read = d.read_noise.powi(2) * d.frame_rate * t;
        for (m, e) in mean.iter().zip(&expected.electrons) {
            let standard_error = ((e + read) / runs as f64).sqrt();
            assert!((m - e).abs() < 4.0 * standard_error, "{m} vs {e}");
        }
    }
}
