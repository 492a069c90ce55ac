//! The unit constants of lisa-acq, each defined once. Quantities are SI (rad, s, W, m)
//! everywhere inside; these appear only where a value enters from or leaves to a person: CLI
//! options, printed reports, plots.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// One micro-radian [rad].
pub const URAD: f64 = 1e-6;
