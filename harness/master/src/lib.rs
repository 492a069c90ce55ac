//! The lisa-acq co-simulation master: imports FMI 2.0 Co-Simulation FMUs (ours or anyone's),
//! builds systems from SSP 1.0 descriptions and steps them with Jacobi or Gauss-Seidel.

pub mod archive;
pub mod fmu;
pub mod master;
pub mod ssp;
pub mod system;
pub mod trace;

pub use fmu::Fmu;
pub use master::{Algorithm, Master};
pub use ssp::Value;
pub use system::{System, Variable};
pub use trace::Trace;
