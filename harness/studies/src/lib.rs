//! The studies of LISA link acquisition that `lisa-acq` runs, as a library: how the acquisition
//! systems are wired and named ([`naming`], [`systems`]), the design a study starts from
//! ([`design`]) and the numbers the paper states ([`paper`]). The command line is argument parsing
//! and printing over this crate.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analytic;
pub mod design;
pub mod error;
pub mod figures;
pub mod hosting;
pub mod jitter;
pub mod link;
pub mod options;
pub mod paper;
pub mod plot;
pub mod radius;
pub mod report_html;
pub mod run;
pub mod scan_design;
pub mod sequence;
pub mod single_scan;
pub mod step_study;
pub mod systems;

pub use acquisition_timeline::naming;
pub use error::{Error, Result};
pub use units::URAD;
