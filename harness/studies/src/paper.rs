//! Every number the paper (Hechenblaikner, Delchambre and Ziegler, *Optical link acquisition
//! for the LISA mission with in-field pointing architecture*) states as a result, with where it
//! states it, in SI units. They are targets: the reports set ours beside them and the tests
//! compare against them. No code path that computes one of these quantities reads it.
//!
//! The design inputs the paper chooses (sigma_uc, F, the 4.55 % design failure rate) are what a
//! study starts from, not what it finds: they are in [`crate::design`].

use crate::URAD;
use crate::design::PaperController;

/// The platform jitter of one attitude controller (section "Spacecraft control", Fig. 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JitterFigures {
    /// How the paper names the controller.
    pub controller: &'static str,
    /// RMS jitter per axis, sigma_n [rad].
    pub rms: f64,
    /// First zero of the auto-correlation, tau_0 [s].
    pub tau_0: f64,
    /// Half width of the auto-correlation, tau_1/2 [s].
    pub tau_half: f64,
}

/// The jitter of the low (50 mHz) and mid (250 mHz) controllers, in the order of the FMU's
/// `controller` parameter (0, 1).
pub const JITTER: [JitterFigures; 2] = [
    JitterFigures { controller: "low (50 mHz design)", rms: 0.7 * URAD, tau_0: 13.2, tau_half: 5.5 },
    JitterFigures { controller: "mid (250 mHz design)", rms: 1.4 * URAD, tau_0: 2.4, tau_half: 0.9 },
];

/// R_d read off Fig. 3 at the scan speeds the text quotes: (gamma [rad/s], R_d [rad]).
pub const RADIUS_OF_DETECTION: [(f64, f64); 4] =
    [(1.0 * URAD, 3.3 * URAD), (6.0 * URAD, 3.0 * URAD), (30.0 * URAD, 2.7 * URAD), (500.0 * URAD, 1.8 * URAD)];

/// One of the two operating points of Fig. 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// The attitude controller.
    pub controller: PaperController,
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// R_d at that speed (Fig. 3) [rad].
    pub rd: f64,
    /// The track width D_t for an analytical P_fail of 4.55 % [rad]; for the mid controller the
    /// paper's 3.5 is a slip (it gives 4.27 %, see the physics notes).
    pub track_width: f64,
}

/// Fig. 4: the mid controller at 30 urad/s and the low one at 6 urad/s.
pub const FIG4: [OperatingPoint; 2] = [
    OperatingPoint { controller: PaperController::Mid, speed: 30.0 * URAD, rd: 2.7 * URAD, track_width: 3.5 * URAD },
    OperatingPoint { controller: PaperController::Low, speed: 6.0 * URAD, rd: 3.0 * URAD, track_width: 5.7 * URAD },
];

/// Fig. 5: the speeds gamma_- and gamma_+ that bound the regime where jitter decorrelates from
/// one revolution to the next, per controller (low, mid) [rad/s].
pub const REGIME_LIMITS: [(f64, f64); 2] = [(1.1 * URAD, 8.65 * URAD), (7.4 * URAD, 47.6 * URAD)];

/// Fig. 6: the mean search time of the 50 mHz design at 1 and 200 urad/s: (gamma [rad/s], T [s]).
pub const SEARCH_TIMES: [(f64, f64); 2] = [(1.0 * URAD, 240.0), (200.0 * URAD, 1.8)];

/// The constellation's acquisition time T_const = 3 T_light + 2 T_rd (section "Acquisition
/// time") [s]; the paper rounds T_light to 16.7 s.
pub const CONSTELLATION_TIME: f64 = 52.1;

/// The acquisition time of one arm, T_const + T_ms at 200 urad/s with the 50 mHz design
/// (section "Acquiring the constellation") [s].
pub const ARM_ACQUISITION_TIME: f64 = 53.9;

/// The constellation's acquisition time with its three arms searched in parallel,
/// T_const + H(3) T_1s (section "Acquiring the constellation") [s].
pub const PARALLEL_ACQUISITION_TIME: f64 = 55.4;

/// Fig. 7: the mean multi-scan search time of the 50 mHz design at 6 urad/s against the track
/// width, its optimum and the design point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchTimeOptimum {
    /// The shortest T_ms [s] ...
    pub optimum_time: f64,
    /// ... at this track width [rad] ...
    pub optimum_track_width: f64,
    /// ... where P_fail is this.
    pub optimum_p_fail: f64,
    /// T_ms at the design track width [s].
    pub design_time: f64,
    /// The design track width (F = 3.44) [rad].
    pub design_track_width: f64,
}

/// Fig. 7's numbers.
pub const FIG7: SearchTimeOptimum = SearchTimeOptimum {
    optimum_time: 48.0,
    optimum_track_width: 5.2 * URAD,
    optimum_p_fail: 0.0216,
    design_time: 49.5,
    design_track_width: 5.7 * URAD,
};

/// The link budget (section "Optical design for in-field pointing", Fig. 1c and its table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkBudget {
    /// Share of the beam's power the transmit aperture clips.
    pub clipped_fraction: f64,
    /// Far-field 1/e^2 half-angle [rad].
    pub beam_radius: f64,
    /// Far-field 1/e^2 radius at the arm's distance [m].
    pub beam_radius_at_receiver: f64,
    /// On-axis link loss: received over transmitted power.
    pub link_loss: f64,
    /// Power at the receive telescope on the beam's axis [W].
    pub telescope_peak_power: f64,
    /// P_max: power on the acquisition sensor on the beam's axis [W].
    pub sensor_peak_power: f64,
    /// One-way light time [s].
    pub light_time: f64,
}

/// The paper's link budget.
pub const LINK: LinkBudget = LinkBudget {
    clipped_fraction: 0.08,
    beam_radius: 2.5 * URAD,
    beam_radius_at_receiver: 12.5e3,
    link_loss: 4.5e-10,
    telescope_peak_power: 540e-12,
    sensor_peak_power: 22e-12,
    light_time: 16.7,
};
