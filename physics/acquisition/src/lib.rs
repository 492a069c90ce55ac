//! Acquisition performance: the radius of detection R_d (paper Eq. Signal inverted through
//! Eq. SNR, Fig. 1d and Fig. 3) and the analytical failure models (Eqs. P_fail and P_tot).

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod analytic;
pub mod detection;
pub mod hsm;

pub use analytic::{Configuration, DESIGN_P_FAIL, design_track_width, p_fail_two_track, p_tot, track_width_for};
pub use detection::{Sweep, radius_of_detection, swept_signal};
