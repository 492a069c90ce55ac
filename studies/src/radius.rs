//! The radius of detection R_d (paper section "Radius of detection", Fig. 3): how close the
//! scanning beam must pass the receiver for the camera to detect it, from the same
//! `detector::Detector::snr` the AcquisitionCamera FMU evaluates, fed by the FarFieldLink far
//! field and power chain, all on the FMUs' own default parameters.

use acquisition::{radius_of_detection, Sweep};
use anyhow::{Context, Result};
use far_field::FarField;
use fmu_variables::{acquisition_camera, far_field_link};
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
        let link = far_field_link::Variables::default();
        let camera = acquisition_camera::Variables::default();
        let geometry = link.geometry();
        Ok(Sensor {
            far_field: FarField::new(geometry),
            detector: camera.detector().map_err(anyhow::Error::msg)?,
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
            .with_context(|| format!("no detection at all at {} urad/s", speed / URAD))
    }
}
