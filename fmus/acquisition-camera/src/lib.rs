//! AcquisitionCamera FMU: the acquisition sensor of one transceiver.
//!
//! The incident beam power is integrated over windows of `integration_time` laid on a fixed
//! grid from the start time, so the result does not depend on the communication steps. At the
//! end of each window the signal photons S = E / (h nu) give the SNR of the paper's Eq. SNR
//! (see `detector`), either of the expected counts or of a sampled frame (`noise_model`);
//! `detected` latches at the first window above `snr_threshold`. The centroid is the
//! energy-weighted mean spot direction over the window plus the measurement error the SNR
//! implies (expected mode) or the CoG of the sampled frame. Light from outside the field of
//! view is not seen. `centroid_time` says against which line of sight the centroid was measured
//! (the energy-weighted `spot_time` of the window), so that the mirror can apply it to its
//! pointing of that time whatever the communication step and the master's order.

use detector::{Detector, Measurement};
use fmi2_export::{Model, StepOutcome};
use fmu_variables::acquisition_camera::Variables;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum NoiseModel {
    Expected,
    Sampled,
}

/// Below this expected SNR a sampled frame cannot reach any sensible threshold (a 35-sigma
/// excursion at the default of 40), so the frame is not drawn and the expected values stand.
const NEGLIGIBLE_SNR: f64 = 5.0;

#[derive(Clone, Serialize, Deserialize)]
pub struct AcquisitionCamera {
    detector: Detector,
    integration_time: f64,
    snr_threshold: f64,
    noise_model: NoiseModel,
    start: f64,
    /// Index of the window being integrated: [start + k t_int, start + (k + 1) t_int).
    window: u64,
    /// Energy [J], energy-weighted spot direction [J rad] and energy-weighted time of the line of
    /// sight the spot was seen against [J s] of the current window; whether that time is known
    /// for all of it.
    energy: f64,
    moment: [f64; 2],
    time_moment: f64,
    time_known: bool,
    /// The last window's measurement and the time of its line of sight (-1: unknown).
    last: Option<(Measurement, f64)>,
    /// The window that detected: its end, measurement and line-of-sight time.
    detection: Option<(f64, Measurement, f64)>,
    rng: ChaCha8Rng,
}

impl AcquisitionCamera {
    fn finish_window(&mut self, end: f64) {
        let photons = self.detector.photons(self.energy);
        let spot =
            if self.energy > 0.0 { [self.moment[0] / self.energy, self.moment[1] / self.energy] } else { [0.0, 0.0] };
        let t = self.integration_time;
        let expected_snr = self.detector.snr(photons, t);
        let m = match self.noise_model {
            NoiseModel::Sampled if expected_snr >= NEGLIGIBLE_SNR => {
                self.detector.sampled(&mut self.rng, photons, spot, t)
            }
            _ => self.detector.expected(&mut self.rng, photons, spot, t),
        };
        let seen_at = if self.energy > 0.0 && self.time_known { self.time_moment / self.energy } else { -1.0 };
        if self.detection.is_none() && m.snr > self.snr_threshold {
            self.detection = Some((end, m, seen_at));
        }
        self.last = Some((m, seen_at));
        self.window += 1;
        self.energy = 0.0;
        self.moment = [0.0; 2];
        self.time_moment = 0.0;
        self.time_known = true;
    }

    /// Adds the light of `dt` seconds at `power` on `spot`, a direction measured against the line
    /// of sight of time `spot_time` (negative: unknown).
    fn accumulate(&mut self, power: f64, spot: [f64; 2], spot_time: f64, dt: f64) {
        let e = power * dt.max(0.0);
        self.energy += e;
        self.moment[0] += e * spot[0];
        self.moment[1] += e * spot[1];
        self.time_moment += e * spot_time;
        self.time_known &= e == 0.0 || spot_time >= 0.0;
    }
}

impl Model for AcquisitionCamera {
    type Variables = Variables;

    fn initialize(v: &Variables, start_time: f64) -> Result<Self, String> {
        let detector = v.detector()?;
        detector.check()?;
        if !(v.integration_time > 0.0 && v.integration_time.is_finite()) {
            return Err(format!("integration_time must be positive, got {}", v.integration_time));
        }
        if !(v.snr_threshold > 0.0) {
            return Err(format!("snr_threshold must be positive, got {}", v.snr_threshold));
        }
        let noise_model = match v.noise_model {
            0 => NoiseModel::Expected,
            1 => NoiseModel::Sampled,
            other => return Err(format!("noise_model must be 0 (expected) or 1 (sampled), got {other}")),
        };
        let seed = u64::try_from(v.seed).map_err(|_| format!("seed must be non-negative, got {}", v.seed))?;
        Ok(AcquisitionCamera {
            detector,
            integration_time: v.integration_time,
            snr_threshold: v.snr_threshold,
            noise_model,
            start: start_time,
            window: 0,
            energy: 0.0,
            moment: [0.0; 2],
            time_moment: 0.0,
            time_known: true,
            last: None,
            detection: None,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    fn calculate_values(&self, v: &mut Variables, _time: f64) {
        let d = &self.detector;
        v.pixel_solid_angle = d.pixel_solid_angle();
        v.stray_power_per_pixel = d.stray_power_per_pixel();
        v.stray_rate = d.stray_rate();
        v.photons_for_detection = d.photons_for_snr(self.snr_threshold, self.integration_time);
        v.max_step = self.integration_time / 2.0;
        let (last, last_seen_at) =
            self.last.unwrap_or((Measurement { signal_e: 0.0, snr: 0.0, centroid: [0.0; 2] }, -1.0));
        v.snr = last.snr;
        v.signal_e = last.signal_e;
        v.windows = i32::try_from(self.window).unwrap_or(i32::MAX);
        v.detected = self.detection.is_some();
        v.locked = last.snr > self.snr_threshold;
        v.detection_time = self.detection.map_or(-1.0, |(t, _, _)| t);
        let (centroid, seen_at) = self.detection.map_or((last.centroid, last_seen_at), |(_, m, at)| (m.centroid, at));
        (v.centroid_x, v.centroid_y) = (centroid[0], centroid[1]);
        v.centroid_time = seen_at;
    }

    fn do_step(&mut self, v: &mut Variables, time: f64, step: f64) -> Result<StepOutcome, String> {
        let (spot, spot_time) = ([v.spot_x, v.spot_y], v.spot_time);
        let power = if self.detector.in_field(spot) { v.sensor_power } else { 0.0 };
        let end = time + step;
        let mut at = time;
        loop {
            let boundary = self.start + (self.window + 1) as f64 * self.integration_time;
            if boundary > end + 1e-9 * self.integration_time {
                self.accumulate(power, spot, spot_time, end - at);
                break;
            }
            self.accumulate(power, spot, spot_time, boundary - at);
            self.finish_window(boundary);
            at = boundary;
        }
        Ok(StepOutcome::Continue)
    }

    /// Half a window: the inputs are held over each step, so a longer step sees one power and
    /// spot for a whole window or more.
    fn max_step(&self) -> Option<(f64, &'static str)> {
        Some((
            self.integration_time / 2.0,
            "the sensor power and spot are held over each step, so every window inside it sees the same light \
             and detections, centroids and their times depend on the step",
        ))
    }
}

fmi2_export::export_fmi2!(AcquisitionCamera);
