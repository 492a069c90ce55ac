//! The kinds an FMI 2.0 variable is declared with (FMI 2.0 section 2.2.7): its base type,
//! causality, variability and initial. Read from a modelDescription.xml by `model-description`
//! and used by the export layer without an XML parser.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use serde::{Deserialize, Serialize};
use std::fmt;

/// A variable's `causality` (FMI 2.0 section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Set by the user, fixed or tunable.
    Parameter,
    /// Computed from parameters.
    CalculatedParameter,
    /// Set by the environment between steps.
    Input,
    /// Read by the environment.
    Output,
    /// Internal.
    Local,
    /// The independent variable, time.
    Independent,
}

/// A variable's `variability`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only when a parameter is set between steps.
    Tunable,
    /// Changes at events, in co-simulation at communication points.
    Discrete,
    /// May change at any time (Reals only).
    Continuous,
}

/// A variable's `initial`: how its start value is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is an iteration start.
    Approx,
    /// Computed during initialization; no start value.
    Calculated,
}

/// Which of the five types a variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BaseType {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
    /// `<Enumeration>`.
    Enumeration,
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}
