//! The radius of detection R_d (paper section "Radius of detection", Fig. 3): how close the
//! scanning beam must pass the receiver for the camera to detect it, from the same
//! `detector::Detector::snr` the AcquisitionCamera FMU evaluates, fed by the FarFieldLink far
//! field and power chain, all on the FMUs' own default parameters.

use crate::error::{Error, Result};
use acquisition::{Sweep, radius_of_detection, track_width_for};
use acquisition_camera_variables as acquisition_camera;
use far_field::FarField;
use far_field_link_variables as far_field_link;
use units::URAD;

/// The acquisition sensor as the FMUs' defaults configure it: everything R_d depends on.
pub struct Sensor {
    /// The far field of the beam.
    pub far_field: FarField,
    /// The camera's detector.
    pub detector: detector::Detector,
    /// The sensor power on the beam's axis, P_max [W].
    pub peak_power: f64,
    /// The SNR a window must exceed to detect.
    pub snr_threshold: f64,
}

impl Sensor {
    /// From the FarFieldLink and AcquisitionCamera defaults.
    pub fn defaults() -> Result<Sensor> {
        Sensor::new(&far_field_link::Variables::default(), &acquisition_camera::Variables::default())
    }

    /// From a FarFieldLink's and an AcquisitionCamera's parameters.
    pub fn new(link: &far_field_link::Variables, camera: &acquisition_camera::Variables) -> Result<Sensor> {
        let geometry = link.geometry();
        Ok(Sensor {
            far_field: FarField::new(geometry),
            detector: camera.detector()?,
            peak_power: link.power_chain().sensor_peak_power(&geometry),
            snr_threshold: camera.snr_threshold,
        })
    }

    /// R_d [rad] at scan speed `speed` [rad/s] with the window path gamma t_int = `window_path`.
    pub fn rd(&self, speed: f64, window_path: f64) -> Result<f64> {
        let sweep = Sweep {
            far_field: &self.far_field,
            detector: &self.detector,
            peak_power: self.peak_power,
            speed,
            integration_time: window_path / speed,
        };
        radius_of_detection(&sweep, self.snr_threshold)
            .ok_or_else(|| Error::Study(format!("no detection at all at {} urad/s", speed / URAD)))
    }
}

impl Sensor {
    /// The energy one window of `window` seconds must collect for the camera's SNR threshold [J].
    pub fn window_energy(&self, window: f64) -> f64 {
        self.detector.photons_for_snr(self.snr_threshold, window) * self.detector.photon_energy()
    }

    /// The distance [rad] from which on the far field cannot fill a window of `window` seconds:
    /// the window times the largest power at that distance or farther stays below
    /// [`Sensor::window_energy`]. Searched on a grid of 0.01 urad out to 100 urad, one grid step
    /// added for the power between the grid points (the far field varies little over
    /// 0.01 urad); 100 urad if nothing nearer.
    pub fn window_reach(&self, window: f64) -> f64 {
        let (grid, points) = (0.01 * URAD, 10_000);
        let energy = self.window_energy(window);
        let power: Vec<f64> =
            (0..=points).map(|i| self.peak_power * self.far_field.intensity(i as f64 * grid)).collect();
        let mut beyond = 0.0f64;
        let mut reach = points;
        for i in (0..=points).rev() {
            beyond = beyond.max(power[i]);
            if window * beyond >= energy {
                break;
            }
            reach = i;
        }
        (reach + 1).min(points) as f64 * grid
    }
}

/// Failure probabilities of the Fig. 3 track-width curves: 2 sigma and 3 sigma.
pub const TARGETS: [f64; 2] = [acquisition::DESIGN_P_FAIL, 0.0027];
/// Number of track pairs in Eq. P_tot, as in the paper's design.
pub const PAIRS: i32 = crate::design::DESIGN_PAIRS;

/// One row of the Fig. 3 table: gamma, R_d, then D_t for each (sigma_n, target).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// R_d [rad].
    pub rd: f64,
    /// D_t [rad] per (sigma_n, target), sigma_n outer; `None` where no width gives the target.
    pub track_widths: Vec<Option<f64>>,
}

/// Fig. 3's rows at `speeds`, with the track widths for every sigma_n of `sigmas` [rad] and
/// every target of `TARGETS`, the camera integrating over `window_path` = gamma t_int [rad].
pub fn table(setup: &Sensor, speeds: &[f64], sigmas: &[f64], window_path: f64) -> Result<Vec<Row>> {
    speeds
        .iter()
        .map(|&speed| {
            let rd = setup.rd(speed, window_path)?;
            let track_widths =
                sigmas.iter().flat_map(|&s| TARGETS.iter().map(move |&p| track_width_for(p, rd, s, PAIRS))).collect();
            Ok(Row { speed, rd, track_widths })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_window_fills_beyond_its_reach_and_r_d_lies_within_it() {
        let sensor = Sensor::defaults().unwrap();
        for g in [0.2, 6.0, 30.0, 500.0] {
            let speed = g * URAD;
            let window = 1.0 * URAD / speed;
            let reach = sensor.window_reach(window);
            let rd = sensor.rd(speed, 1.0 * URAD).unwrap();
            assert!(reach > rd && reach < 3.0 * rd, "{g} urad/s: reach {reach}, R_d {rd}");
            let power = |d: f64| sensor.peak_power * sensor.far_field.intensity(d);
            for k in 0..400 {
                let d = reach + k as f64 * 0.05 * URAD;
                assert!(window * power(d) < sensor.window_energy(window), "{g} urad/s at {d}");
            }
        }
    }
}
