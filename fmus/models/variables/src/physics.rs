//! How each FMU's parameters map onto the configuration of the physics crates, written once so
//! that the FMU and the harness (which runs the physics directly) can never disagree.

use crate::{acquisition_camera, attitude_control, far_field_link, ifp_mirror};
use attitude::{Controller, JitterConfig};
use detector::Detector;
use far_field::{Geometry, PowerChain};
use scan::Spiral;

impl far_field_link::Variables {
    /// The link's geometry and optics from its parameters.
    pub fn geometry(&self) -> Geometry {
        Geometry {
            wavelength: self.wavelength,
            aperture_radius: self.aperture_radius,
            truncation_ratio: self.truncation_ratio,
            distance: self.distance,
            rx_aperture_radius: self.rx_aperture_radius,
        }
    }

    /// The power chain from laser to acquisition sensor from its parameters.
    pub fn power_chain(&self) -> PowerChain {
        PowerChain {
            laser_power: self.laser_power,
            delivery_efficiency: self.delivery_efficiency,
            wavefront_efficiency: self.wavefront_efficiency,
            mode_efficiency: self.mode_efficiency,
            rx_transmission: self.rx_transmission,
            sensor_share: self.sensor_share,
        }
    }
}

impl attitude_control::Variables {
    /// The controller selected by `controller` (0 = K_low, 1 = K_mid, 2 = custom).
    pub fn selected_controller(&self) -> Result<Controller, String> {
        match self.controller {
            0 => Ok(Controller::LOW),
            1 => Ok(Controller::MID),
            2 => Ok(Controller {
                num: [self.k_num_3, self.k_num_2, self.k_num_1, self.k_num_0],
                den: [self.k_den_3, self.k_den_2, self.k_den_1, self.k_den_0],
            }),
            other => Err(format!("controller must be 0 (low), 1 (mid) or 2 (custom), got {other}")),
        }
    }

    /// Everything that defines the jitter realisation, from the parameters.
    pub fn jitter_config(&self) -> Result<JitterConfig, String> {
        Ok(JitterConfig {
            controller: self.selected_controller()?,
            str_noise: self.str_noise,
            str_rate: self.str_rate,
            torque_noise_asd: self.torque_noise_asd,
            inertia: self.inertia,
            internal_rate: self.internal_rate,
            seed: u64::try_from(self.seed).map_err(|_| format!("seed must be non-negative, got {}", self.seed))?,
        })
    }
}

impl acquisition_camera::Variables {
    /// The detector from the camera's parameters; refuses unknown modes.
    pub fn detector(&self) -> Result<Detector, String> {
        Ok(Detector {
            wavelength: self.wavelength,
            quantum_efficiency: self.quantum_efficiency,
            roi_size: u32::try_from(self.roi_size)
                .map_err(|_| format!("roi_size must be positive, got {}", self.roi_size))?,
            read_noise: self.read_noise,
            frame_rate: self.frame_rate,
            dark_current: self.dark_current,
            stray_radiant_intensity: self.stray_radiant_intensity,
            pixel_scale: self.pixel_scale,
            magnification: self.magnification,
            psf_fwhm: self.psf_fwhm,
            field_of_view: self.field_of_view,
        })
    }
}

impl ifp_mirror::Variables {
    /// R_uc: `scan_radius`, or `scan_confidence` * `sigma_uc` when it is 0.
    pub fn scan_limit(&self) -> f64 {
        if self.scan_radius > 0.0 {
            self.scan_radius
        } else {
            self.scan_confidence * self.sigma_uc
        }
    }

    /// The scan's spiral from the mirror's parameters.
    pub fn spiral(&self) -> Spiral {
        Spiral { track_width: self.track_width, speed: self.scan_speed, radius: self.scan_limit() }
    }
}
