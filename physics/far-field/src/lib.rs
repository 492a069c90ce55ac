//! The optical link between two spacecraft: the truncated-Gaussian far field ([`beam`]), the
//! power budget to the acquisition sensor ([`budget`]) and the one-way light-time delay
//! ([`delay`]). Plain functions, shared by the FarFieldLink FMU and the `lisa-acq` harness.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod beam;
pub mod budget;
pub mod delay;

pub use beam::{FarField, Geometry, Profile};
pub use budget::PowerChain;
pub use delay::DelayLine;
