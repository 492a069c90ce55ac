//! The unit constants of lisa-acq, each defined once. Quantities are SI (rad, s, W, m)
//! everywhere inside; these appear only where a value enters from or leaves to a person: CLI
//! options, printed reports, plots.
//!
//! Also the one error every physics crate refuses a quantity with, [`InvalidParameter`]: a
//! value outside the range its physics allows, named as its owner spells it.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// One micro-radian [rad].
pub const URAD: f64 = 1e-6;

/// Speed of light in vacuum [m/s] (exact, SI definition): the far field's light time, a
/// photon's energy, and when a re-pointed beam reaches the other spacecraft.
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// A parameter outside the range its physics (or its model's encoding) allows: a width that is
/// not positive, an efficiency above 1, a mode index no mode has. Its message reads
/// "{name} must {requirement}, got {value}".
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} must {requirement}, got {value}")]
pub struct InvalidParameter {
    /// The parameter, as its owner spells it (a field, an FMU variable): `track_width`.
    pub name: &'static str,
    /// What it must do, the words after "must": `be positive and finite`, `lie in [0, 1]`.
    pub requirement: &'static str,
    /// The value refused; an integer parameter's too (exact up to 2^53).
    pub value: f64,
}

impl InvalidParameter {
    /// The requirement of a quantity that must be above zero and finite.
    pub const POSITIVE: &'static str = "be positive and finite";
    /// The requirement of a quantity that must be zero or more and finite.
    pub const NON_NEGATIVE: &'static str = "be non-negative and finite";

    /// `name` refused at `value` for not meeting `requirement`.
    pub fn new(name: &'static str, requirement: &'static str, value: impl Into<f64>) -> InvalidParameter {
        InvalidParameter { name, requirement, value: value.into() }
    }

    /// Refuses `value` unless it is positive and finite (NaN included).
    pub fn check_positive(name: &'static str, value: f64) -> Result<(), InvalidParameter> {
        if value > 0.0 && value.is_finite() { Ok(()) } else { Err(InvalidParameter::new(name, Self::POSITIVE, value)) }
    }

    /// Refuses `value` unless it is non-negative and finite (NaN included).
    pub fn check_non_negative(name: &'static str, value: f64) -> Result<(), InvalidParameter> {
        if value >= 0.0 && value.is_finite() {
            Ok(())
        } else {
            Err(InvalidParameter::new(name, Self::NON_NEGATIVE, value))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_names_the_parameter_its_requirement_and_the_value() {
        assert_eq!(
            InvalidParameter::check_positive("track_width", -1e-6).unwrap_err().to_string(),
            "track_width must be positive and finite, got -0.000001"
        );
        assert_eq!(
            InvalidParameter::check_non_negative("read_noise", f64::NAN).unwrap_err().to_string(),
            "read_noise must be non-negative and finite, got NaN"
        );
        assert_eq!(
            InvalidParameter::new("seed", "be non-negative", -3).to_string(),
            "seed must be non-negative, got -3"
        );
        assert!(InvalidParameter::check_positive("x", f64::INFINITY).is_err());
        assert!(InvalidParameter::check_non_negative("x", 0.0).is_ok());
    }
}
