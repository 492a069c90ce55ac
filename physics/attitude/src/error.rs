//! Why a controller or a jitter configuration is refused.

use crate::jitter::MAX_SUBSTEPS;
use units::InvalidParameter;

/// A controller or a jitter configuration that no jitter can be generated from.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Error {
    /// A noise, a rate or the inertia is outside its physical range.
    #[error(transparent)]
    Parameter(#[from] InvalidParameter),
    /// The internal grid does not divide the star-tracker period into a whole number of steps
    /// (from 1 to [`MAX_SUBSTEPS`]).
    #[error(
        "internal_rate {internal_rate} Hz must be an integer multiple of str_rate {str_rate} Hz, at most {max} times it",
        max = MAX_SUBSTEPS
    )]
    Substeps {
        /// The internal grid's rate [Hz].
        internal_rate: f64,
        /// The star tracker's sample rate [Hz].
        str_rate: f64,
    },
    /// The controller's transfer function is not proper and third order (its leading
    /// denominator coefficient is zero) or has a coefficient that is not finite.
    #[error("controller denominator must be third order with finite coefficients, got {num:?} / {den:?}")]
    ImproperController {
        /// Its numerator coefficients, highest power first.
        num: [f64; 4],
        /// Its denominator coefficients, highest power first.
        den: [f64; 4],
    },
    /// The loop the controller closes, sampled by the star tracker, is unstable: the jitter has
    /// no stationary distribution to start from.
    #[error(
        "the controller does not stabilise the loop sampled at {str_rate} Hz (spectral radius {spectral_radius:.4})"
    )]
    Unstable {
        /// The star tracker's sample rate [Hz].
        str_rate: f64,
        /// Largest eigenvalue modulus of the sampled loop (1 or more, or NaN).
        spectral_radius: f64,
    },
}
