//! Platform attitude control and the inertial jitter it leaves: the controller and its loop
//! figures ([`controller`]) and the seeded two-axis jitter generator ([`jitter`]) that the
//! AttitudeControl FMU wraps and the Monte Carlo campaigns call directly; [`Error`] says why a
//! controller or a configuration is refused.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod controller;
mod error;
pub mod jitter;

pub use controller::Controller;
pub use error::Error;
pub use jitter::{AxisDynamics, Jitter, JitterConfig, REALISATION};
