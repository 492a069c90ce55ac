//! The lisa-acq co-simulation master: imports FMI 2.0 and FMI 3.0 Co-Simulation FMUs (ours or
//! anyone's, both standards in one system), builds systems from SSP 1.0 descriptions and steps them with one step loop, a pluggable
//! algorithm (Jacobi, Gauss-Seidel) and observers (traces, stop conditions, progress).

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod algorithm;
pub mod archive;
pub mod coupling;
pub mod error;
pub mod fmu;
pub mod instance;
pub mod master;
pub mod observer;
pub mod simulate;
pub mod ssp;
pub mod system;
pub mod trace;
pub mod types;

pub use algorithm::{Algorithm, Ended, GaussSeidel, Jacobi, LongSteps};
pub use coupling::Coupling;
pub use error::{Error, Result, Within};
pub use fmu::{Conformance, Declaration, Fmu, Standard};
/// How text from a file or an FMU is shown: control characters escaped ([`shown`]), long texts
/// cut ([`bounded`]); every message of the master shows what it quotes this way.
pub use fmu_import_core::{bounded, cut, shown};
pub use master::{Master, Outcome, StepSource, run_in_progress, step_ns};
pub use observer::{Flow, Observed, Observer, Progress, StopWhen};
pub use ssp::Value;
pub use system::{Boundary, Setting, System, Variable, identity};
pub use trace::Trace;
pub use types::Type;
