//! FMI 3.0 `modelDescription.xml` as typed Rust structs, and the rules of the standard a
//! description must satisfy before any of its code is loaded (FMI 3.0 sections 2.4.1 to 2.4.8:
//! the causality/variability/initial tables, arrays and their dimensions, clocks, units,
//! ModelStructure), each sorted into what an importer refuses and what it only warns about
//! ([`rules`]).
//!
//! What FMI 3.0 changes against FMI 2.0 for a reader: one element per variable, named after its
//! type (`<Float64>`, `<Int32>`, `<Binary>`, `<Clock>`, ...), in document order; value references
//! are unique, aliases are `<Alias>` names of one variable; a variable may be an array whose
//! dimensions are fixed or given by a structural parameter; ModelStructure names variables by
//! value reference instead of by index.
//!
//! Values are read as their XML Schema types say: a start, min or max that is not a value of the
//! variable's type (an Int8 of 300, a Binary start that is not hexBinary) makes the description
//! unreadable, as a malformed number does in FMI 2.0.

mod check;
pub mod rules;

pub use crate::{BaseUnit, Category, DefaultExperiment, DisplayUnit, Unit};
pub use fmi2_variable_kinds::{Initial, Variability};
pub use rules::Rule;
use serde::Deserialize;
use serde::de::{Deserializer, EnumAccess, VariantAccess, Visitor};
use std::collections::HashMap;
use std::fmt;

/// A rule of FMI 3.0 a description breaks, with its cases.
pub type Breach = crate::Breach<Rule>;
/// Why an FMI 3.0 description was refused.
pub type Invalid = crate::Invalid<Rule>;

/// The most elements an array may have, in its initial size or any size [`ModelDescription::shape`]
/// gives: the importer allocates its buffers from the shape, so a description (or a structural
/// parameter's value) asking for more is refused rather than allocated.
pub const MAX_ELEMENTS: u64 = 1 << 24;

/// A variable's `causality` (FMI 3.0 section 2.4.7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Set by the user, fixed or tunable.
    Parameter,
    /// Computed from parameters.
    CalculatedParameter,
    /// A parameter that may change the sizes of arrays, set in Configuration Mode only.
    StructuralParameter,
    /// Set by the environment between steps.
    Input,
    /// Read by the environment.
    Output,
    /// Internal.
    Local,
    /// The independent variable, time.
    Independent,
}

impl From<crate::Causality> for Causality {
    fn from(c: crate::Causality) -> Causality {
        match c {
            crate::Causality::Parameter => Causality::Parameter,
            crate::Causality::CalculatedParameter => Causality::CalculatedParameter,
            crate::Causality::Input => Causality::Input,
            crate::Causality::Output => Causality::Output,
            crate::Causality::Local => Causality::Local,
            crate::Causality::Independent => Causality::Independent,
        }
    }
}

/// Which of the fifteen variable elements a variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Type {
    /// `<Float32>`.
    Float32,
    /// `<Float64>`.
    Float64,
    /// `<Int8>`.
    Int8,
    /// `<UInt8>`.
    UInt8,
    /// `<Int16>`.
    Int16,
    /// `<UInt16>`.
    UInt16,
    /// `<Int32>`.
    Int32,
    /// `<UInt32>`.
    UInt32,
    /// `<Int64>`.
    Int64,
    /// `<UInt64>`.
    UInt64,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
    /// `<Binary>`.
    Binary,
    /// `<Enumeration>` (values are Int64).
    Enumeration,
    /// `<Clock>`.
    Clock,
}

impl Type {
    const ALL: [Type; 15] = [
        Type::Float32,
        Type::Float64,
        Type::Int8,
        Type::UInt8,
        Type::Int16,
        Type::UInt16,
        Type::Int32,
        Type::UInt32,
        Type::Int64,
        Type::UInt64,
        Type::Boolean,
        Type::String,
        Type::Binary,
        Type::Enumeration,
        Type::Clock,
    ];

    /// The XML element name of a variable of this type (its type definition's is this + "Type").
    pub fn name(self) -> &'static str {
        match self {
            Type::Float32 => "Float32",
            Type::Float64 => "Float64",
            Type::Int8 => "Int8",
            Type::UInt8 => "UInt8",
            Type::Int16 => "Int16",
            Type::UInt16 => "UInt16",
            Type::Int32 => "Int32",
            Type::UInt32 => "UInt32",
            Type::Int64 => "Int64",
            Type::UInt64 => "UInt64",
            Type::Boolean => "Boolean",
            Type::String => "String",
            Type::Binary => "Binary",
            Type::Enumeration => "Enumeration",
            Type::Clock => "Clock",
        }
    }

    /// Float32 or Float64.
    pub fn is_float(self) -> bool {
        matches!(self, Type::Float32 | Type::Float64)
    }

    /// The least and greatest value of an integer type (an Enumeration's are Int64's); `None`
    /// for the other types.
    pub fn integer_range(self) -> Option<(i128, i128)> {
        let range = match self {
            Type::Int8 => (i8::MIN.into(), i8::MAX.into()),
            Type::UInt8 => (0, u8::MAX.into()),
            Type::Int16 => (i16::MIN.into(), i16::MAX.into()),
            Type::UInt16 => (0, u16::MAX.into()),
            Type::Int32 => (i32::MIN.into(), i32::MAX.into()),
            Type::UInt32 => (0, u32::MAX.into()),
            Type::Int64 | Type::Enumeration => (i64::MIN.into(), i64::MAX.into()),
            Type::UInt64 => (0, u64::MAX.into()),
            _ => return None,
        };
        Some(range)
    }

    fn from_element(name: &str, suffix: &str) -> Option<Type> {
        let name = name.strip_suffix(suffix)?;
        Type::ALL.into_iter().find(|t| t.name() == name)
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One element of a start value: an array's start is a list of them, in row-major order.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// A Float32 (widened exactly) or Float64.
    Float(f64),
    /// A value of an integer type or an Enumeration, exact for all of them.
    Int(i128),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// A Binary, decoded from hexBinary.
    Binary(Vec<u8>),
}

impl fmt::Display for Start {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Start::Float(x) => write!(f, "{x}"),
            Start::Int(i) => write!(f, "{i}"),
            Start::Boolean(b) => write!(f, "{b}"),
            Start::String(s) => write!(f, "\"{}\"", crate::cut(s, 40)),
            Start::Binary(b) => write!(f, "{} bytes", b.len()),
        }
    }
}

/// A `min` or `max`: exact for integer types, so Int64 and UInt64 extremes survive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Of a Float32 or Float64.
    Float(f64),
    /// Of an integer type or an Enumeration.
    Int(i128),
}

impl Bound {
    /// Whether `start` lies on the side of the bound it should: at or above it for a `min`
    /// (`is_min`), at or below it for a `max`. Values of other kinds are not compared.
    pub fn admits(self, start: &Start, is_min: bool) -> bool {
        let order = match (self, start) {
            (Bound::Float(b), Start::Float(s)) => s.partial_cmp(&b),
            (Bound::Int(b), Start::Int(s)) => Some(s.cmp(&b)),
            _ => return true,
        };
        let outside = if is_min { std::cmp::Ordering::Less } else { std::cmp::Ordering::Greater };
        order.is_some_and(|o| o != outside)
    }
}

impl From<Bound> for Start {
    fn from(b: Bound) -> Start {
        match b {
            Bound::Float(x) => Start::Float(x),
            Bound::Int(i) => Start::Int(i),
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::Float(x) => write!(f, "{x}"),
            Bound::Int(i) => write!(f, "{i}"),
        }
    }
}

/// The size of one dimension of an array variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A size given in the description (`start`).
    Fixed(u64),
    /// The size is the value of the variable with this value reference: a structural parameter
    /// or a constant, of type UInt64.
    Parameter(u32),
}

/// An `<Alias>`: another name of the same variable.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Alias {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// Its `displayUnit` attribute (float variables only).
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
}

/// A Clock's `intervalVariability`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum IntervalVariability {
    /// The interval never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only when a parameter is set.
    Tunable,
    /// Changes at every tick.
    Changing,
    /// Counts down to the next tick.
    Countdown,
    /// Ticks are triggered, not timed.
    Triggered,
}

/// The attributes only a `<Clock>` has.
#[derive(Debug, Clone, PartialEq)]
pub struct ClockAttributes {
    /// Its `intervalVariability` attribute.
    pub interval_variability: IntervalVariability,
    /// Its `canBeDeactivated` attribute.
    pub can_be_deactivated: bool,
    /// Its `priority` attribute.
    pub priority: Option<u32>,
    /// Its `intervalDecimal` attribute.
    pub interval_decimal: Option<f64>,
    /// Its `shiftDecimal` attribute.
    pub shift_decimal: f64,
}

/// One variable of `<ModelVariables>`, whatever its element.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its `name` attribute.
    pub name: String,
    /// Its `valueReference` attribute.
    pub value_reference: u32,
    /// The element it is declared with.
    pub r#type: Type,
    /// Its `description` attribute.
    pub description: Option<String>,
    /// Its `causality` attribute (default local).
    pub causality: Causality,
    /// Its `variability` attribute, or the default the standard gives for its causality and type.
    pub variability: Variability,
    /// Its `initial` attribute, as given ([`Variable::effective_initial`] adds the default).
    pub initial: Option<Initial>,
    /// Its `canHandleMultipleSetPerTimeInstant` attribute (default true).
    pub can_handle_multiple_set_per_time_instant: bool,
    /// Its `intermediateUpdate` attribute.
    pub intermediate_update: bool,
    /// Its `previous` attribute: the value reference of its previous value.
    pub previous: Option<u32>,
    /// Its `clocks` attribute: the value references of the Clocks it belongs to.
    pub clocks: Vec<u32>,
    /// Its `declaredType` attribute.
    pub declared_type: Option<String>,
    /// Its `quantity` attribute.
    pub quantity: Option<String>,
    /// Its `unit` attribute.
    pub unit: Option<String>,
    /// Its `displayUnit` attribute.
    pub display_unit: Option<String>,
    /// Its `relativeQuantity` attribute.
    pub relative_quantity: bool,
    /// Its `unbounded` attribute.
    pub unbounded: bool,
    /// Its `min` attribute.
    pub min: Option<Bound>,
    /// Its `max` attribute.
    pub max: Option<Bound>,
    /// Its `nominal` attribute.
    pub nominal: Option<f64>,
    /// Its `derivative` attribute: the value reference of the variable it is the derivative of.
    pub derivative: Option<u32>,
    /// Its `reinit` attribute.
    pub reinit: bool,
    /// Its start value: the `start` attribute's list, or the `<Start>` elements of a String or
    /// Binary; empty where it has none.
    pub start: Vec<Start>,
    /// Its `<Dimension>` elements; empty for a scalar.
    pub dimensions: Vec<Dimension>,
    /// Its `mimeType` attribute (Binary only).
    pub mime_type: Option<String>,
    /// Its `maxSize` attribute (Binary only).
    pub max_size: Option<u64>,
    /// Its `<Alias>` elements.
    pub aliases: Vec<Alias>,
    /// The attributes of a Clock; `None` for the other types.
    pub clock: Option<ClockAttributes>,
}

impl Variable {
    /// The `initial` attribute, or the default the standard gives for this causality and
    /// variability (FMI 3.0 section 2.4.7.5); `None` where `initial` does not apply (the
    /// independent variable, Clocks, combinations the table does not allow).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.r#type == Type::Clock {
            return None;
        }
        self.initial.or_else(|| default_initial(self.causality, self.variability))
    }

    /// Whether it belongs to Clocks (has a `clocks` attribute).
    pub fn is_clocked(&self) -> bool {
        !self.clocks.is_empty()
    }
}

/// The default `initial` for a causality/variability pair, `None` where none applies.
pub fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::StructuralParameter | C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(Initial::Calculated),
        (C::Input, V::Discrete | V::Continuous) => Some(Initial::Exact),
        (C::Output | C::Local, V::Constant) => Some(Initial::Exact),
        (C::Output, V::Discrete | V::Continuous) | (C::Local, _) => Some(Initial::Calculated),
        _ => None,
    }
}

/// Whether a causality/variability pair is one of the table's legal cells (FMI 3.0 section
/// 2.4.7.4).
pub fn combination_allowed(c: Causality, v: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    matches!(
        (c, v),
        (C::StructuralParameter | C::Parameter | C::CalculatedParameter, V::Fixed | V::Tunable)
            | (C::Input, V::Discrete | V::Continuous)
            | (C::Output, V::Constant | V::Discrete | V::Continuous)
            | (C::Local, _)
            | (C::Independent, V::Continuous)
    )
}

/// The `initial` values allowed for a legal causality/variability pair (FMI 3.0 section 2.4.7.5).
pub fn initial_allowed(c: Causality, v: Variability, i: Initial) -> bool {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (c, v) {
        (C::Independent, _) => false,
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => matches!(i, I::Calculated | I::Approx),
        (C::StructuralParameter | C::Parameter | C::Input, _) | (_, V::Constant) => i == I::Exact,
        _ => true,
    }
}

/// The variability a variable has without a `variability` attribute (FMI 3.0 section 2.4.7.4).
fn default_variability(c: Causality, t: Type) -> Variability {
    match c {
        Causality::Parameter | Causality::CalculatedParameter | Causality::StructuralParameter => Variability::Fixed,
        _ if t.is_float() => Variability::Continuous,
        _ => Variability::Discrete,
    }
}

/// The `<CoSimulation>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct CoSimulation {
    /// Its `modelIdentifier` attribute.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// Its `needsExecutionTool` attribute.
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    /// Its `canBeInstantiatedOnlyOncePerProcess` attribute.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// Its `canGetAndSetFMUState` attribute.
    #[serde(rename = "@canGetAndSetFMUState", default)]
    pub can_get_and_set_fmu_state: bool,
    /// Its `canSerializeFMUState` attribute.
    #[serde(rename = "@canSerializeFMUState", default)]
    pub can_serialize_fmu_state: bool,
    /// Its `providesDirectionalDerivatives` attribute.
    #[serde(rename = "@providesDirectionalDerivatives", default)]
    pub provides_directional_derivative: bool,
    /// Its `providesAdjointDerivatives` attribute.
    #[serde(rename = "@providesAdjointDerivatives", default)]
    pub provides_adjoint_derivatives: bool,
    /// Its `providesPerElementDependencies` attribute.
    #[serde(rename = "@providesPerElementDependencies", default)]
    pub provides_per_element_dependencies: bool,
    /// Its `canHandleVariableCommunicationStepSize` attribute.
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    /// Its `fixedInternalStepSize` attribute.
    #[serde(rename = "@fixedInternalStepSize", default)]
    pub fixed_internal_step_size: Option<f64>,
    /// Its `maxOutputDerivativeOrder` attribute.
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// Its `recommendedIntermediateInputSmoothness` attribute.
    #[serde(rename = "@recommendedIntermediateInputSmoothness", default)]
    pub recommended_intermediate_input_smoothness: i32,
    /// Its `providesIntermediateUpdate` attribute.
    #[serde(rename = "@providesIntermediateUpdate", default)]
    pub provides_intermediate_update: bool,
    /// Its `mightReturnEarlyFromDoStep` attribute.
    #[serde(rename = "@mightReturnEarlyFromDoStep", default)]
    pub might_return_early_from_do_step: bool,
    /// Its `canReturnEarlyAfterIntermediateUpdate` attribute.
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate", default)]
    pub can_return_early_after_intermediate_update: bool,
    /// Its `hasEventMode` attribute.
    #[serde(rename = "@hasEventMode", default)]
    pub has_event_mode: bool,
    /// Its `providesEvaluateDiscreteStates` attribute.
    #[serde(rename = "@providesEvaluateDiscreteStates", default)]
    pub provides_evaluate_discrete_states: bool,
}

/// A `<ModelExchange>` or `<ScheduledExecution>` element: what this master reads of an
/// interface it does not run, the binary it names.
#[derive(Debug, Clone, Deserialize)]
pub struct OtherInterface {
    /// Its `modelIdentifier` attribute.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

/// The `<Item>` element of an enumeration type.
#[derive(Debug, Clone, Deserialize)]
pub struct Item {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `value` attribute.
    #[serde(rename = "@value")]
    pub value: i64,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

/// One element of `<TypeDefinitions>` (`<Float64Type>`, `<EnumerationType>`, ...): the defaults
/// of the variables declared with it.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDefinition {
    /// Its `name` attribute.
    pub name: String,
    /// The type of the variables it can declare.
    pub r#type: Type,
    /// Its `description` attribute.
    pub description: Option<String>,
    /// Its `quantity` attribute.
    pub quantity: Option<String>,
    /// Its `unit` attribute.
    pub unit: Option<String>,
    /// Its `displayUnit` attribute.
    pub display_unit: Option<String>,
    /// Its `min` attribute.
    pub min: Option<Bound>,
    /// Its `max` attribute.
    pub max: Option<Bound>,
    /// Its `nominal` attribute.
    pub nominal: Option<f64>,
    /// The items of an `<EnumerationType>` as (name, value).
    pub items: Vec<(String, i64)>,
}

/// An element of `<ModelStructure>`: an unknown and what it depends on.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Unknown {
    /// Its `valueReference` attribute.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Its `dependencies` attribute; `None` where it depends on all knowns.
    #[serde(rename = "@dependencies", default)]
    pub dependencies: Option<Vec<u32>>,
    /// Its `dependenciesKind` attribute.
    #[serde(rename = "@dependenciesKind", default)]
    pub dependencies_kind: Option<Vec<DependenciesKind>>,
}

/// How an unknown depends on one of its knowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DependenciesKind {
    /// No particular structure.
    Dependent,
    /// A constant factor.
    Constant,
    /// A factor fixed after initialization.
    Fixed,
    /// A factor that changes when a tunable parameter does.
    Tunable,
    /// A factor that changes at events.
    Discrete,
}

/// The `<ModelStructure>` element.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ModelStructure {
    /// Its `<Output>` elements.
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    /// Its `<ContinuousStateDerivative>` elements.
    #[serde(rename = "ContinuousStateDerivative", default)]
    pub continuous_state_derivatives: Vec<Unknown>,
    /// Its `<ClockedState>` elements.
    #[serde(rename = "ClockedState", default)]
    pub clocked_states: Vec<Unknown>,
    /// Its `<InitialUnknown>` elements.
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
    /// Its `<EventIndicator>` elements.
    #[serde(rename = "EventIndicator", default)]
    pub event_indicators: Vec<Unknown>,
}

/// The `<fmiModelDescription>` element of an FMI 3.0 description.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    /// Its `fmiVersion` attribute.
    pub fmi_version: String,
    /// Its `modelName` attribute.
    pub model_name: String,
    /// Its `instantiationToken` attribute.
    pub instantiation_token: String,
    /// Its `description` attribute.
    pub description: Option<String>,
    /// Its `author` attribute.
    pub author: Option<String>,
    /// Its `version` attribute.
    pub version: Option<String>,
    /// Its `copyright` attribute.
    pub copyright: Option<String>,
    /// Its `license` attribute.
    pub license: Option<String>,
    /// Its `generationTool` attribute.
    pub generation_tool: Option<String>,
    /// Its `generationDateAndTime` attribute.
    pub generation_date_and_time: Option<String>,
    /// Its `variableNamingConvention` attribute.
    pub variable_naming_convention: Option<String>,
    /// Its `<CoSimulation>` element.
    pub co_simulation: Option<CoSimulation>,
    /// Its `<ModelExchange>` element.
    pub model_exchange: Option<OtherInterface>,
    /// Its `<ScheduledExecution>` element.
    pub scheduled_execution: Option<OtherInterface>,
    /// The `<Unit>` elements of its `<UnitDefinitions>`.
    pub unit_definitions: Vec<Unit>,
    /// The elements of its `<TypeDefinitions>`.
    pub type_definitions: Vec<TypeDefinition>,
    /// The `<Category>` elements of its `<LogCategories>`.
    pub log_categories: Vec<Category>,
    /// Its `<DefaultExperiment>` element.
    pub default_experiment: Option<DefaultExperiment>,
    /// Its variables, in document order.
    pub variables: Vec<Variable>,
    /// Its `<ModelStructure>` element.
    pub model_structure: ModelStructure,
}

/// Why [`ModelDescription::shape`] cannot give a variable's shape.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShapeError {
    /// A dimension names a value reference whose value is not known.
    #[error(
        "variable '{variable}': dimension {dimension} is the value of value reference {value_reference}, which is no UInt64 variable with one start value"
    )]
    Unsized {
        /// The variable's name.
        variable: String,
        /// The dimension, counted from 1.
        dimension: usize,
        /// The value reference the dimension names.
        value_reference: u32,
    },
    /// The array would have more than [`MAX_ELEMENTS`] elements.
    #[error("variable '{variable}' would have more than {MAX_ELEMENTS} elements")]
    TooLarge {
        /// The variable's name.
        variable: String,
    },
}

impl ModelDescription {
    /// Parses a description; the error names what could not be read (or the other FMI version
    /// the file is of), never the file's content beyond a short excerpt of the reader's reason.
    pub fn parse(xml: &str) -> Result<Self, Invalid> {
        let version = crate::fmi_version(xml).map_err(|e| match e {
            crate::Invalid::Unreadable(why) => Invalid::Unreadable(why),
            other => Invalid::Unreadable(other.to_string()),
        })?;
        if !version.starts_with("3.") {
            return Err(Invalid::Version(crate::cut(&version, 16)));
        }
        let raw: RawDescription = crate::from_xml(xml).map_err(Invalid::Unreadable)?;
        raw.into_typed().map_err(Invalid::Unreadable)
    }

    /// Parses and checks a description strictly: every rule broken refuses it.
    pub fn parse_checked(xml: &str) -> Result<Self, Invalid> {
        let md = Self::parse(xml)?;
        let breaches = md.check();
        crate::checked(md, breaches)
    }

    /// Parses and checks a description as an importer runs it: refused only for the rules whose
    /// breach would make a run wrong or unsafe ([`crate::Severity::Refuse`]); the others are
    /// returned, to be said as warnings.
    pub fn parse_lenient(xml: &str) -> Result<(Self, Vec<Breach>), Invalid> {
        let md = Self::parse(xml)?;
        let breaches = md.check();
        crate::lenient(md, breaches)
    }

    /// The variable called `name`, or that has an alias called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name || v.aliases.iter().any(|a| a.name == name))
    }

    /// The variable with value reference `vr`.
    pub fn by_reference(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// Whether the model has Clocks or clocked variables: an importer that does not run
    /// Scheduled Execution or clocked Co-Simulation refuses such a model.
    pub fn has_clocks(&self) -> bool {
        self.variables.iter().any(|v| v.r#type == Type::Clock || v.is_clocked())
    }

    /// The shape of `v` given the values of the structural parameters (`value_of(vr)`), or their
    /// start values where `value_of` returns `None`; empty for a scalar. An error names the
    /// variable whose size is unknown or larger than [`MAX_ELEMENTS`].
    pub fn shape(&self, v: &Variable, value_of: impl Fn(u32) -> Option<u64>) -> Result<Vec<u64>, ShapeError> {
        let mut shape = Vec::with_capacity(v.dimensions.len());
        let mut elements: u64 = 1;
        for (k, d) in v.dimensions.iter().enumerate() {
            let size =
                match *d {
                    Dimension::Fixed(n) => n,
                    Dimension::Parameter(vr) => {
                        value_of(vr).or_else(|| size_start(self.by_reference(vr))).ok_or_else(|| {
                            ShapeError::Unsized { variable: v.name.clone(), dimension: k + 1, value_reference: vr }
                        })?
                    }
                };
            elements = elements
                .checked_mul(size)
                .filter(|&n| n <= MAX_ELEMENTS)
                .ok_or_else(|| ShapeError::TooLarge { variable: v.name.clone() })?;
            shape.push(size);
        }
        Ok(shape)
    }
}

/// The start value of a UInt64 variable that has exactly one: the size it gives a dimension.
fn size_start(v: Option<&Variable>) -> Option<u64> {
    match v {
        Some(Variable { r#type: Type::UInt64, start, .. }) => match start.as_slice() {
            [Start::Int(n)] => u64::try_from(*n).ok(),
            _ => None,
        },
        _ => None,
    }
}

/// An element of a list of mixed element kinds (ModelVariables, TypeDefinitions): its name and
/// its content, read with `T`.
struct Tagged<T> {
    element: String,
    content: T,
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Tagged<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct TaggedVisitor<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for TaggedVisitor<T> {
            type Value = Tagged<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an element")
            }
            fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Tagged<T>, A::Error> {
                let (element, content) = data.variant::<String>()?;
                Ok(Tagged { element, content: content.newtype_variant()? })
            }
        }
        d.deserialize_enum("element", &[], TaggedVisitor(std::marker::PhantomData))
    }
}

#[derive(Deserialize)]
struct RawDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@author", default)]
    author: Option<String>,
    #[serde(rename = "@version", default)]
    version: Option<String>,
    #[serde(rename = "@copyright", default)]
    copyright: Option<String>,
    #[serde(rename = "@license", default)]
    license: Option<String>,
    #[serde(rename = "@generationTool", default)]
    generation_tool: Option<String>,
    #[serde(rename = "@generationDateAndTime", default)]
    generation_date_and_time: Option<String>,
    #[serde(rename = "@variableNamingConvention", default)]
    variable_naming_convention: Option<String>,
    #[serde(rename = "ModelExchange", default)]
    model_exchange: Option<OtherInterface>,
    #[serde(rename = "CoSimulation", default)]
    co_simulation: Option<CoSimulation>,
    #[serde(rename = "ScheduledExecution", default)]
    scheduled_execution: Option<OtherInterface>,
    #[serde(rename = "UnitDefinitions", default)]
    unit_definitions: Option<RawUnits>,
    #[serde(rename = "TypeDefinitions", default)]
    type_definitions: Option<RawList<RawTypeDefinition>>,
    #[serde(rename = "LogCategories", default)]
    log_categories: Option<crate::LogCategories>,
    #[serde(rename = "DefaultExperiment", default)]
    default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: RawList<RawVariable>,
    #[serde(rename = "ModelStructure", default)]
    model_structure: ModelStructure,
}

#[derive(Deserialize)]
struct RawUnits {
    #[serde(rename = "Unit", default)]
    units: Vec<Unit>,
}

#[derive(Deserialize)]
struct RawList<T> {
    #[serde(rename = "$value", default = "Vec::new")]
    elements: Vec<Tagged<T>>,
}

#[derive(Deserialize)]
struct RawTypeDefinition {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@quantity", default)]
    quantity: Option<String>,
    #[serde(rename = "@unit", default)]
    unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    display_unit: Option<String>,
    #[serde(rename = "@min", default)]
    min: Option<String>,
    #[serde(rename = "@max", default)]
    max: Option<String>,
    #[serde(rename = "@nominal", default)]
    nominal: Option<f64>,
    #[serde(rename = "Item", default)]
    items: Vec<Item>,
}

#[derive(Deserialize)]
struct RawDimension {
    #[serde(rename = "@start", default)]
    start: Option<u64>,
    #[serde(rename = "@valueReference", default)]
    value_reference: Option<u32>,
}

#[derive(Deserialize)]
struct RawStart {
    #[serde(rename = "@value", default)]
    value: String,
}

#[derive(Deserialize)]
struct RawVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@causality", default = "local")]
    causality: Causality,
    #[serde(rename = "@variability", default)]
    variability: Option<Variability>,
    #[serde(rename = "@initial", default)]
    initial: Option<Initial>,
    #[serde(rename = "@canHandleMultipleSetPerTimeInstant", default = "yes")]
    can_handle_multiple_set_per_time_instant: bool,
    #[serde(rename = "@intermediateUpdate", default)]
    intermediate_update: bool,
    #[serde(rename = "@previous", default)]
    previous: Option<u32>,
    #[serde(rename = "@clocks", default)]
    clocks: Vec<u32>,
    #[serde(rename = "@declaredType", default)]
    declared_type: Option<String>,
    #[serde(rename = "@quantity", default)]
    quantity: Option<String>,
    #[serde(rename = "@unit", default)]
    unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", default)]
    relative_quantity: bool,
    #[serde(rename = "@unbounded", default)]
    unbounded: bool,
    #[serde(rename = "@min", default)]
    min: Option<String>,
    #[serde(rename = "@max", default)]
    max: Option<String>,
    #[serde(rename = "@nominal", default)]
    nominal: Option<f64>,
    #[serde(rename = "@derivative", default)]
    derivative: Option<u32>,
    #[serde(rename = "@reinit", default)]
    reinit: bool,
    #[serde(rename = "@start", default)]
    start: Option<String>,
    #[serde(rename = "@mimeType", default)]
    mime_type: Option<String>,
    #[serde(rename = "@maxSize", default)]
    max_size: Option<u64>,
    #[serde(rename = "@intervalVariability", default)]
    interval_variability: Option<IntervalVariability>,
    #[serde(rename = "@canBeDeactivated", default)]
    can_be_deactivated: bool,
    #[serde(rename = "@priority", default)]
    priority: Option<u32>,
    #[serde(rename = "@intervalDecimal", default)]
    interval_decimal: Option<f64>,
    #[serde(rename = "@shiftDecimal", default)]
    shift_decimal: f64,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<RawDimension>,
    #[serde(rename = "Start", default)]
    starts: Vec<RawStart>,
    #[serde(rename = "Alias", default)]
    aliases: Vec<Alias>,
}

fn local() -> Causality {
    Causality::Local
}

fn yes() -> bool {
    true
}

/// One value of type `t` as XML Schema spells it (xs:float, xs:double, xs:byte, ...,
/// xs:boolean); `None` where it is not one.
fn value(t: Type, text: &str) -> Option<Start> {
    if let Some((lo, hi)) = t.integer_range() {
        return text.parse::<i128>().ok().filter(|i| (lo..=hi).contains(i)).map(Start::Int);
    }
    match t {
        Type::Float32 => text.parse::<f32>().ok().map(|x| Start::Float(x.into())),
        Type::Float64 => text.parse::<f64>().ok().map(Start::Float),
        Type::Boolean => match text {
            "true" | "1" => Some(Start::Boolean(true)),
            "false" | "0" => Some(Start::Boolean(false)),
            _ => None,
        },
        _ => None,
    }
}

/// xs:hexBinary: pairs of hexadecimal digits.
fn hex(text: &str) -> Option<Vec<u8>> {
    let text = text.trim();
    if !text.len().is_multiple_of(2) || !text.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    text.as_bytes().chunks(2).map(|pair| u8::from_str_radix(std::str::from_utf8(pair).ok()?, 16).ok()).collect()
}

/// A `min` or `max` of type `t`.
fn bound(t: Type, what: &str, text: Option<&str>) -> Result<Option<Bound>, String> {
    let Some(text) = text else { return Ok(None) };
    match value(t, text.trim()) {
        Some(Start::Float(x)) => Ok(Some(Bound::Float(x))),
        Some(Start::Int(i)) => Ok(Some(Bound::Int(i))),
        _ => Err(format!("{what} is not a value of type {t}")),
    }
}

impl RawDescription {
    fn into_typed(self) -> Result<ModelDescription, String> {
        let type_definitions = self.type_definitions.map_or(Ok(Vec::new()), |list| {
            list.elements.into_iter().map(|e| e.content.into_typed(&e.element)).collect()
        })?;
        let variables: Vec<Variable> = self
            .model_variables
            .elements
            .into_iter()
            .map(|e| e.content.into_typed(&e.element))
            .collect::<Result<_, _>>()?;
        Ok(ModelDescription {
            fmi_version: self.fmi_version,
            model_name: self.model_name,
            instantiation_token: self.instantiation_token,
            description: self.description,
            author: self.author,
            version: self.version,
            copyright: self.copyright,
            license: self.license,
            generation_tool: self.generation_tool,
            generation_date_and_time: self.generation_date_and_time,
            variable_naming_convention: self.variable_naming_convention,
            co_simulation: self.co_simulation,
            model_exchange: self.model_exchange,
            scheduled_execution: self.scheduled_execution,
            unit_definitions: self.unit_definitions.map(|u| u.units).unwrap_or_default(),
            type_definitions,
            log_categories: self.log_categories.map(|c| c.categories).unwrap_or_default(),
            default_experiment: self.default_experiment,
            variables,
            model_structure: self.model_structure,
        })
    }
}

impl RawTypeDefinition {
    fn into_typed(self, element: &str) -> Result<TypeDefinition, String> {
        let name = crate::cut(&self.name, 60);
        let r#type = Type::from_element(element, "Type")
            .ok_or_else(|| format!("type definition '{name}' is of no FMI 3.0 type definition element"))?;
        let in_type = |e: String| format!("type definition '{name}': {e}");
        Ok(TypeDefinition {
            min: bound(r#type, "min", self.min.as_deref()).map_err(in_type)?,
            max: bound(r#type, "max", self.max.as_deref()).map_err(in_type)?,
            name: self.name,
            r#type,
            description: self.description,
            quantity: self.quantity,
            unit: self.unit,
            display_unit: self.display_unit,
            nominal: self.nominal,
            items: self.items.into_iter().map(|i| (i.name, i.value)).collect(),
        })
    }
}

impl RawVariable {
    fn into_typed(self, element: &str) -> Result<Variable, String> {
        let name = crate::cut(&self.name, 60);
        let t = Type::from_element(element, "")
            .ok_or_else(|| format!("variable '{name}' is of no FMI 3.0 variable element"))?;
        let in_variable = |e: String| format!("variable '{name}': {e}");
        let start = match (t, &self.start) {
            (Type::String | Type::Binary, Some(_)) => {
                return Err(in_variable(format!("a {t} gives its start values as <Start> elements")));
            }
            (Type::String, None) => self.starts.into_iter().map(|s| Start::String(s.value)).collect(),
            (Type::Binary, None) => self
                .starts
                .iter()
                .map(|s| hex(&s.value).map(Start::Binary))
                .collect::<Option<_>>()
                .ok_or_else(|| in_variable("a Binary start value is not hexBinary".into()))?,
            (_, Some(text)) => text
                .split_whitespace()
                .map(|item| value(t, item))
                .collect::<Option<_>>()
                .ok_or_else(|| in_variable(format!("a start value is not a value of type {t}")))?,
            (_, None) => Vec::new(),
        };
        let dimensions = self
            .dimensions
            .iter()
            .map(|d| match (d.start, d.value_reference) {
                (Some(n), None) => Ok(Dimension::Fixed(n)),
                (None, Some(vr)) => Ok(Dimension::Parameter(vr)),
                _ => Err(in_variable("a Dimension needs exactly one of start and valueReference".into())),
            })
            .collect::<Result<_, _>>()?;
        let clock = match (t, self.interval_variability) {
            (Type::Clock, Some(interval_variability)) => Some(ClockAttributes {
                interval_variability,
                can_be_deactivated: self.can_be_deactivated,
                priority: self.priority,
                interval_decimal: self.interval_decimal,
                shift_decimal: self.shift_decimal,
            }),
            (Type::Clock, None) => return Err(in_variable("a Clock needs an intervalVariability".into())),
            _ => None,
        };
        Ok(Variable {
            min: bound(t, "min", self.min.as_deref()).map_err(in_variable)?,
            max: bound(t, "max", self.max.as_deref()).map_err(in_variable)?,
            variability: self.variability.unwrap_or_else(|| default_variability(self.causality, t)),
            name: self.name,
            value_reference: self.value_reference,
            r#type: t,
            description: self.description,
            causality: self.causality,
            initial: self.initial,
            can_handle_multiple_set_per_time_instant: self.can_handle_multiple_set_per_time_instant,
            intermediate_update: self.intermediate_update,
            previous: self.previous,
            clocks: self.clocks,
            declared_type: self.declared_type,
            quantity: self.quantity,
            unit: self.unit,
            display_unit: self.display_unit,
            relative_quantity: self.relative_quantity,
            unbounded: self.unbounded,
            nominal: self.nominal,
            derivative: self.derivative,
            reinit: self.reinit,
            start,
            dimensions,
            mime_type: self.mime_type,
            max_size: self.max_size,
            aliases: self.aliases,
            clock,
        })
    }
}

/// The variables by value reference (the first of each, where a description repeats one).
fn by_reference(vars: &[Variable]) -> HashMap<u32, &Variable> {
    let mut map = HashMap::with_capacity(vars.len());
    for v in vars {
        map.entry(v.value_reference).or_insert(v);
    }
    map
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::RuleSet;

    /// A consistent description with an array sized by a structural parameter, a state and its
    /// derivative, an output array, a declared type, units and an Enumeration.
    pub(crate) const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="T" instantiationToken="{1}">
  <CoSimulation modelIdentifier="T"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Length" unit="m"/>
    <EnumerationType name="Mode"><Item name="a" value="1"/><Item name="b" value="2"/></EnumerationType>
  </TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" unit="s"/>
    <UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="2" min="1" max="8"/>
    <Float64 name="gain" valueReference="2" causality="parameter" variability="tunable" start="1 2"><Dimension valueReference="1"/></Float64>
    <Float64 name="u" valueReference="3" causality="input" start="0" unit="m" displayUnit="mm"/>
    <Float64 name="x" valueReference="4" declaredType="Length" start="1" initial="exact"/>
    <Float64 name="der(x)" valueReference="5" derivative="4"/>
    <Float64 name="y" valueReference="6" causality="output"><Dimension start="3"/></Float64>
    <Enumeration name="mode" valueReference="7" declaredType="Mode" causality="parameter" variability="fixed" start="2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies="3 4" dependenciesKind="constant dependent"/>
    <ContinuousStateDerivative valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>"#;

    /// GOOD with `from` (which it must contain) replaced by `to`.
    pub(crate) fn good_with(from: &str, to: &str) -> String {
        assert!(GOOD.contains(from), "{from}");
        GOOD.replacen(from, to, 1)
    }

    /// A description of one variable element (after the independent one) and no ModelStructure
    /// worth checking.
    fn one(variable: &str) -> String {
        format!(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="T" instantiationToken="{{1}}"><CoSimulation modelIdentifier="T"/>
            <ModelVariables><Float64 name="time" valueReference="0" causality="independent"/>{variable}</ModelVariables>
            <ModelStructure/></fmiModelDescription>"#
        )
    }

    fn unreadable(variable: &str) -> String {
        match ModelDescription::parse(&one(variable)) {
            Err(Invalid::Unreadable(why)) => why,
            other => panic!("{variable}: {other:?}"),
        }
    }

    #[test]
    fn a_consistent_description_reads_and_passes() {
        let md = ModelDescription::parse_checked(GOOD).unwrap();
        assert_eq!(md.variables.len(), 8);
        let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "n", "gain", "u", "x", "der(x)", "y", "mode"]);
        let gain = md.variable("gain").unwrap();
        assert_eq!(
            (gain.r#type, gain.causality, gain.variability),
            (Type::Float64, Causality::Parameter, Variability::Tunable)
        );
        assert_eq!(gain.start, [Start::Float(1.0), Start::Float(2.0)]);
        assert_eq!(gain.dimensions, [Dimension::Parameter(1)]);
        assert_eq!(md.by_reference(5).unwrap().derivative, Some(4));
        assert_eq!(
            md.model_structure.outputs[0].dependencies_kind,
            Some(vec![DependenciesKind::Constant, DependenciesKind::Dependent])
        );
        assert_eq!(md.type_definitions[1].items, [("a".to_string(), 1), ("b".to_string(), 2)]);
        assert!(md.unit_definitions[0].display_units[0].factor == 1000.0);
        assert!(!md.has_clocks());
        // Defaults the standard gives: continuous for floats, calculated for what is computed.
        let x = md.variable("der(x)").unwrap();
        assert_eq!(
            (x.causality, x.variability, x.effective_initial()),
            (Causality::Local, Variability::Continuous, Some(Initial::Calculated))
        );
        assert_eq!(md.variable("mode").unwrap().effective_initial(), Some(Initial::Exact));
    }

    #[test]
    fn shapes_come_from_the_structural_parameters() {
        let md = ModelDescription::parse(GOOD).unwrap();
        let gain = md.variable("gain").unwrap();
        assert_eq!(md.shape(gain, |_| None), Ok(vec![2]));
        assert_eq!(md.shape(gain, |vr| (vr == 1).then_some(5)), Ok(vec![5]));
        assert_eq!(md.shape(md.variable("y").unwrap(), |_| Some(9)), Ok(vec![3]));
        assert_eq!(md.shape(md.variable("u").unwrap(), |_| None), Ok(vec![]));
        // A value set at run time is bounded as a declared one is.
        let e = md.shape(gain, |_| Some(MAX_ELEMENTS + 1)).unwrap_err();
        assert_eq!(e.to_string(), format!("variable 'gain' would have more than {MAX_ELEMENTS} elements"));
        let e = md.shape(gain, |_| Some(u64::MAX)).unwrap_err();
        assert!(matches!(e, ShapeError::TooLarge { .. }), "{e}");
        let md = ModelDescription::parse(&good_with(
            r#"<Dimension valueReference="1"/>"#,
            r#"<Dimension valueReference="3"/>"#,
        ))
        .unwrap();
        let e = md.shape(md.variable("gain").unwrap(), |_| None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "variable 'gain': dimension 1 is the value of value reference 3, which is no UInt64 variable with one start value"
        );
    }

    #[test]
    fn every_type_reads_with_its_start_values() {
        let vars = r#"
            <Float32 name="f32" valueReference="1" causality="parameter" start="0.1 -INF" min="-INF"><Dimension start="2"/></Float32>
            <Float64 name="f64" valueReference="2" causality="input" start="1e300" nominal="2"/>
            <Int8 name="i8" valueReference="3" causality="input" start="-128 127" min="-128" max="127"><Dimension start="2"/></Int8>
            <UInt8 name="u8" valueReference="4" causality="input" start="255"/>
            <Int16 name="i16" valueReference="5" causality="input" start="-32768"/>
            <UInt16 name="u16" valueReference="6" causality="input" start="65535"/>
            <Int32 name="i32" valueReference="7" causality="input" start="-2147483648"/>
            <UInt32 name="u32" valueReference="8" causality="input" start="4294967295"/>
            <Int64 name="i64" valueReference="9" causality="input" start="-9223372036854775808" min="-9223372036854775808" max="9223372036854775807"/>
            <UInt64 name="u64" valueReference="10" causality="input" start="18446744073709551615" max="18446744073709551615"/>
            <Boolean name="b" valueReference="11" causality="input" start="true 0 1 false"><Dimension start="4"/></Boolean>
            <String name="s" valueReference="12" causality="input"><Dimension start="2"/><Start value="a b"/><Start value=""/></String>
            <Binary name="bin" valueReference="13" causality="input" maxSize="8"><Start value="666F6f"/></Binary>
            <Enumeration name="e" valueReference="14" declaredType="E" causality="input" start="-3"/>
            <Clock name="c" valueReference="15" causality="input" intervalVariability="constant" intervalDecimal="0.5" priority="1"/>
            <Int32 name="ticks" valueReference="16" causality="output" clocks="15"><Alias name="ticks_alias"/></Int32>"#;
        let md = ModelDescription::parse(&one(vars)).unwrap();
        let v = |name: &str| md.variable(name).unwrap();
        let starts = |name: &str| v(name).start.clone();
        assert_eq!(starts("f32"), [Start::Float(f64::from(0.1f32)), Start::Float(f64::NEG_INFINITY)]);
        assert_eq!(v("f32").min, Some(Bound::Float(f64::NEG_INFINITY)));
        assert_eq!(starts("f64"), [Start::Float(1e300)]);
        assert_eq!(v("f64").nominal, Some(2.0));
        assert_eq!(starts("i8"), [Start::Int(-128), Start::Int(127)]);
        assert_eq!(starts("u8"), [Start::Int(255)]);
        assert_eq!(starts("i16"), [Start::Int(-32768)]);
        assert_eq!(starts("u16"), [Start::Int(65535)]);
        assert_eq!(starts("i32"), [Start::Int(i32::MIN.into())]);
        assert_eq!(starts("u32"), [Start::Int(u32::MAX.into())]);
        assert_eq!(starts("i64"), [Start::Int(i64::MIN.into())]);
        assert_eq!(
            (v("i64").min, v("i64").max),
            (Some(Bound::Int(i64::MIN.into())), Some(Bound::Int(i64::MAX.into())))
        );
        assert_eq!(starts("u64"), [Start::Int(u64::MAX.into())]);
        assert_eq!(v("u64").max, Some(Bound::Int(u64::MAX.into())));
        let booleans: Vec<Start> = [true, false, true, false].map(Start::Boolean).into();
        assert_eq!(starts("b"), booleans);
        assert_eq!(starts("s"), [Start::String("a b".into()), Start::String(String::new())]);
        assert_eq!(starts("bin"), [Start::Binary(b"foo".to_vec())]);
        assert_eq!((v("bin").max_size, v("bin").mime_type.as_deref()), (Some(8), None));
        assert_eq!(starts("e"), [Start::Int(-3)]);
        let types: Vec<&str> = md.variables.iter().map(|v| v.r#type.name()).collect();
        assert_eq!(
            types,
            [
                "Float64",
                "Float32",
                "Float64",
                "Int8",
                "UInt8",
                "Int16",
                "UInt16",
                "Int32",
                "UInt32",
                "Int64",
                "UInt64",
                "Boolean",
                "String",
                "Binary",
                "Enumeration",
                "Clock",
                "Int32"
            ]
        );
        let clock = v("c").clock.as_ref().unwrap();
        assert_eq!(
            (clock.interval_variability, clock.interval_decimal, clock.priority),
            (IntervalVariability::Constant, Some(0.5), Some(1))
        );
        assert_eq!(v("c").variability, Variability::Discrete);
        assert_eq!(v("ticks_alias").name, "ticks");
        assert_eq!(v("ticks").clocks, [15]);
        assert!(md.has_clocks());
    }

    #[test]
    fn values_that_are_not_of_their_type_are_unreadable_and_named() {
        for (variable, why) in [
            (
                r#"<Int8 name="k" valueReference="1" start="300"/>"#,
                "variable 'k': a start value is not a value of type Int8",
            ),
            (
                r#"<UInt64 name="k" valueReference="1" start="-1"/>"#,
                "variable 'k': a start value is not a value of type UInt64",
            ),
            (
                r#"<Boolean name="k" valueReference="1" start="yes"/>"#,
                "variable 'k': a start value is not a value of type Boolean",
            ),
            (r#"<Int32 name="k" valueReference="1" max="1.5"/>"#, "variable 'k': max is not a value of type Int32"),
            (r#"<Boolean name="k" valueReference="1" min="0"/>"#, "variable 'k': min is not a value of type Boolean"),
            (
                r#"<Binary name="k" valueReference="1"><Start value="abc"/></Binary>"#,
                "variable 'k': a Binary start value is not hexBinary",
            ),
            (
                r#"<Binary name="k" valueReference="1"><Start value="+f"/></Binary>"#,
                "variable 'k': a Binary start value is not hexBinary",
            ),
            (
                r#"<String name="k" valueReference="1" start="a"/>"#,
                "variable 'k': a String gives its start values as <Start> elements",
            ),
            (
                r#"<Float64 name="k" valueReference="1"><Dimension start="2" valueReference="3"/></Float64>"#,
                "variable 'k': a Dimension needs exactly one of start and valueReference",
            ),
            (
                r#"<Float64 name="k" valueReference="1"><Dimension/></Float64>"#,
                "variable 'k': a Dimension needs exactly one of start and valueReference",
            ),
            (r#"<Clock name="k" valueReference="1"/>"#, "variable 'k': a Clock needs an intervalVariability"),
            (r#"<Float128 name="k" valueReference="1"/>"#, "variable 'k' is of no FMI 3.0 variable element"),
        ] {
            assert_eq!(unreadable(variable), why);
        }
        let e = ModelDescription::parse(&one(r#"<Int8 name="k" valueReference="1" start="secret"/>"#)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "not a readable FMI 3.0 model description: variable 'k': a start value is not a value of type Int8"
        );
        // What serde quotes of the file is not echoed.
        let e = ModelDescription::parse(&one(r#"<Int8 name="k" valueReference="secret"/>"#)).unwrap_err().to_string();
        assert!(e.starts_with("not a readable FMI 3.0 model description: ") && !e.contains("secret"), "{e}");
    }

    #[test]
    fn other_versions_are_sent_to_their_reader() {
        let fmi2 = GOOD.replace(r#"fmiVersion="3.0""#, r#"fmiVersion="2.0""#);
        let e = ModelDescription::parse(&fmi2).unwrap_err();
        assert_eq!(e, Invalid::Version("2.0".into()));
        assert_eq!(
            e.to_string(),
            "fmiVersion=\"2.0\": an FMI 2.0 description, read with model_description::ModelDescription"
        );
        let e = ModelDescription::parse("<fmiModelDescription/>").unwrap_err().to_string();
        assert_eq!(e, "not a readable FMI 3.0 model description: the root element has no fmiVersion attribute");
        // Versions 3.x are read, and judged by the pattern of the schema.
        let md = ModelDescription::parse(&GOOD.replace(r#"fmiVersion="3.0""#, r#"fmiVersion="3.1.2-dev""#)).unwrap();
        assert!(md.check().is_empty(), "{:?}", md.check());
    }

    #[test]
    fn a_breach_names_the_standard_and_its_section() {
        let b = Breach { rule: Rule::UniqueValueReferences, cases: vec!["'a' and 'b' share 1".into()] };
        assert_eq!(
            b.to_string(),
            "every variable must have its own valueReference (FMI 3.0 section 2.4.7.4): 1 case: 'a' and 'b' share 1"
        );
        assert_eq!(b.brief(), "unique value references (section 2.4.7.4), 1 case: 'a' and 'b' share 1");
        assert!(Rule::ArraySize.text().contains(&MAX_ELEMENTS.to_string()));
    }
}
