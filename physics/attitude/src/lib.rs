//! Platform attitude control and the inertial jitter it leaves: the controller and its loop
//! figures ([`controller`]) and the seeded two-axis jitter generator ([`jitter`]) that the
//! AttitudeControl FMU wraps and the Monte Carlo campaigns call directly.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod controller;
pub mod jitter;

pub use controller::Controller;
pub use jitter::{AxisDynamics, Jitter, JitterConfig, REALISATION};
