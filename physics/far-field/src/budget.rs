//! Power budget from the laser to the acquisition sensor (paper section "Optical design for
//! in-field pointing"; P_max of Eq. Signal).

use crate::beam::Geometry;
use serde::{Deserialize, Serialize};
use units::InvalidParameter;

/// The efficiency chain of one one-way link, each factor a named quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerChain {
    /// Laser output power [W].
    pub laser_power: f64,
    /// Share of the laser power delivered to the optical bench [1].
    pub delivery_efficiency: f64,
    /// Transmission after wavefront error loss [1].
    pub wavefront_efficiency: f64,
    /// Remaining transmit-path and mode-mismatch losses [1].
    pub mode_efficiency: f64,
    /// Receive-path transmission from the telescope aperture to the acquisition beam splitter [1].
    pub rx_transmission: f64,
    /// Share of the received power that reaches the acquisition sensor [1].
    pub sensor_share: f64,
}

impl PowerChain {
    /// Power transmitted into the far field as a Gaussian of that total power [W].
    pub fn transmitted_power(&self) -> f64 {
        self.laser_power * self.delivery_efficiency * self.wavefront_efficiency * self.mode_efficiency
    }

    /// Power collected by the receive telescope on the beam axis [W]:
    /// P_tel = P_laser eta_delivery eta_wavefront eta_mode * link_loss.
    pub fn telescope_peak_power(&self, geometry: &Geometry) -> f64 {
        self.transmitted_power() * geometry.link_loss()
    }

    /// P_max of the paper's Eq. Signal: power on the acquisition sensor on the beam axis [W].
    pub fn sensor_peak_power(&self, geometry: &Geometry) -> f64 {
        self.telescope_peak_power(geometry) * self.rx_transmission * self.sensor_share
    }

    /// Checks that every factor is physical, naming the first that is not.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        InvalidParameter::check_non_negative("laser_power", self.laser_power)?;
        for (name, x) in [
            ("delivery_efficiency", self.delivery_efficiency),
            ("wavefront_efficiency", self.wavefront_efficiency),
            ("mode_efficiency", self.mode_efficiency),
            ("rx_transmission", self.rx_transmission),
            ("sensor_share", self.sensor_share),
        ] {
            if !(0.0..=1.0).contains(&x) {
                return Err(InvalidParameter::new(name, "lie in [0, 1]", x));
            }
        }
        Ok(())
    }
}
