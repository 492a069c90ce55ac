//! FMI 2.0 `modelDescription.xml` as typed Rust structs, and the rules of the standard a
//! description must satisfy before any of its code is loaded (sections 2.2.1 to 2.2.8: the
//! causality/variability/initial table, aliases, units, ModelStructure), each sorted into what
//! an importer refuses and what it only warns about ([`rules`]).
//!
//! One parser serves both sides of the project: the code generator (`fmu-codegen`) reads our own
//! descriptions with it, strictly, to generate the FMUs' variable tables, and the `lisa-acq`
//! importer reads foreign FMUs with it, as leniently as a correct run allows.
//!
//! FMI 3.0 descriptions are read by [`fmi3`], whose rules are reported with the same [`Breach`]
//! and [`Invalid`]; [`fmi_version`] tells which of the two readers a file is for.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
pub mod fmi3;
pub mod rules;

pub use fmi2_variable_kinds::{BaseType, Causality, Initial, Variability};
use rules::Findings;
pub use rules::{Breach, Rule, RuleSet, Severity};
use serde::Deserialize;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::fmt;

/// Why a description was refused, by the reader of the standard whose rules are `R`.
#[derive(Debug, Clone, PartialEq)]
pub enum Invalid<R = Rule> {
    /// The text is not a readable description of the standard; the reason, cut short, names the
    /// construct the reader stopped at.
    Unreadable(String),
    /// The description is of another version of FMI (its `fmiVersion`).
    Version(String),
    /// The rules it breaks, each once with its cases.
    Rules(Vec<Breach<R>>),
}

impl<R: RuleSet> Invalid<R> {
    /// One line per problem: a rule broken, or why the text could not be read.
    pub fn problems(&self) -> Vec<String> {
        match self {
            Invalid::Rules(b) => b.iter().map(ToString::to_string).collect(),
            other => vec![other.to_string()],
        }
    }
}

impl<R: RuleSet> fmt::Display for Invalid<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Invalid::Unreadable(why) => write!(f, "not a readable {} model description: {why}", R::STANDARD),
            Invalid::Version(v) => write!(f, "{}", R::other_version(v)),
            Invalid::Rules(b) => {
                let lines: Vec<String> = b.iter().map(ToString::to_string).collect();
                write!(f, "{}", lines.join("\n"))
            }
        }
    }
}

impl<R: RuleSet> std::error::Error for Invalid<R> {}

/// The `<fmiModelDescription>` element.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Its `fmiVersion` attribute.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// Its `modelName` attribute.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Its `guid` attribute.
    #[serde(rename = "@guid")]
    pub guid: String,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// Its `author` attribute.
    #[serde(rename = "@author", default)]
    pub author: Option<String>,
    /// Its `version` attribute.
    #[serde(rename = "@version", default)]
    pub version: Option<String>,
    /// Its `copyright` attribute.
    #[serde(rename = "@copyright", default)]
    pub copyright: Option<String>,
    /// Its `license` attribute.
    #[serde(rename = "@license", default)]
    pub license: Option<String>,
    /// Its `generationTool` attribute.
    #[serde(rename = "@generationTool", default)]
    pub generation_tool: Option<String>,
    /// Its `generationDateAndTime` attribute.
    #[serde(rename = "@generationDateAndTime", default)]
    pub generation_date_and_time: Option<String>,
    /// Its `variableNamingConvention` attribute.
    #[serde(rename = "@variableNamingConvention", default)]
    pub variable_naming_convention: Option<String>,
    /// Its `numberOfEventIndicators` attribute.
    #[serde(rename = "@numberOfEventIndicators", default)]
    pub number_of_event_indicators: Option<u32>,
    /// Its `<CoSimulation>` child element(s).
    #[serde(rename = "CoSimulation", default)]
    pub co_simulation: Option<CoSimulation>,
    /// Its `<ModelExchange>` child element(s).
    #[serde(rename = "ModelExchange", default)]
    pub model_exchange: Option<ModelExchange>,
    /// Its `<UnitDefinitions>` child element(s).
    #[serde(rename = "UnitDefinitions", default)]
    pub unit_definitions: Option<UnitDefinitions>,
    /// Its `<TypeDefinitions>` child element(s).
    #[serde(rename = "TypeDefinitions", default)]
    pub type_definitions: Option<TypeDefinitions>,
    /// Its `<LogCategories>` child element(s).
    #[serde(rename = "LogCategories", default)]
    pub log_categories: Option<LogCategories>,
    /// Its `<DefaultExperiment>` child element(s).
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    /// Its `<ModelVariables>` child element(s).
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// Its `<ModelStructure>` child element(s).
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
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
    /// Its `canHandleVariableCommunicationStepSize` attribute.
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    /// Its `canInterpolateInputs` attribute.
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    /// Its `maxOutputDerivativeOrder` attribute.
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// Its `canRunAsynchronuously` attribute.
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    /// Its `canBeInstantiatedOnlyOncePerProcess` attribute.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// Its `canNotUseMemoryManagementFunctions` attribute.
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    /// Its `canGetAndSetFMUstate` attribute.
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    /// Its `canSerializeFMUstate` attribute.
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    /// Its `providesDirectionalDerivative` attribute.
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

/// The `<ModelExchange>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct ModelExchange {
    /// Its `modelIdentifier` attribute.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

/// The `<UnitDefinitions>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct UnitDefinitions {
    /// Its `<Unit>` child element(s).
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// The `<Unit>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Unit {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `<BaseUnit>` child element(s).
    #[serde(rename = "BaseUnit", default)]
    pub base_unit: Option<BaseUnit>,
    /// Its `<DisplayUnit>` child element(s).
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

/// displayValue = factor * value + offset, or, where `inverse`, its reciprocal.
#[derive(Debug, Clone, Deserialize)]
pub struct DisplayUnit {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `factor` attribute.
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    /// Its `offset` attribute.
    #[serde(rename = "@offset", default)]
    pub offset: f64,
    /// Its `inverse` attribute, which only FMI 3.0 has (false in FMI 2.0).
    #[serde(rename = "@inverse", default)]
    pub inverse: bool,
}

/// SI exponents of a unit (FMI 2.0 section 2.2.2).
#[derive(Debug, Clone, Default, Deserialize)]
pub struct BaseUnit {
    /// Its `kg` attribute.
    #[serde(rename = "@kg", default)]
    pub kg: i32,
    /// Its `m` attribute.
    #[serde(rename = "@m", default)]
    pub m: i32,
    /// Its `s` attribute.
    #[serde(rename = "@s", default)]
    pub s: i32,
    /// Its `A` attribute.
    #[serde(rename = "@A", default)]
    pub a: i32,
    /// Its `K` attribute.
    #[serde(rename = "@K", default)]
    pub k: i32,
    /// Its `mol` attribute.
    #[serde(rename = "@mol", default)]
    pub mol: i32,
    /// Its `cd` attribute.
    #[serde(rename = "@cd", default)]
    pub cd: i32,
    /// Its `rad` attribute.
    #[serde(rename = "@rad", default)]
    pub rad: i32,
    /// Its `factor` attribute.
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    /// Its `offset` attribute.
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

/// The `<TypeDefinitions>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct TypeDefinitions {
    /// Its `<SimpleType>` child element(s).
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// The `<SimpleType>` element: a name and exactly one type element, whose attributes are the
/// defaults of the variables declared with it.
#[derive(Debug, Clone, Deserialize)]
pub struct SimpleType {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// Its `<Real>` child element (without `declaredType`, `start` and `derivative`).
    #[serde(rename = "Real", default)]
    pub real: Option<RealType>,
    /// Its `<Integer>` child element (without `declaredType` and `start`).
    #[serde(rename = "Integer", default)]
    pub integer: Option<IntegerType>,
    /// Its `<Boolean>` child element.
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<BooleanType>,
    /// Its `<String>` child element.
    #[serde(rename = "String", default)]
    pub string: Option<StringType>,
    /// Its `<Enumeration>` child element.
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<EnumerationType>,
}

/// The `<Enumeration>` of a `<SimpleType>`: its items.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct EnumerationType {
    /// Its `quantity` attribute.
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    /// Its `<Item>` child elements.
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// The `<Item>` element of an enumeration type.
#[derive(Debug, Clone, Deserialize)]
pub struct Item {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `value` attribute.
    #[serde(rename = "@value")]
    pub value: i32,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

/// The `<LogCategories>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct LogCategories {
    /// Its `<Category>` child element(s).
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// The `<Category>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Category {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

/// The `<DefaultExperiment>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct DefaultExperiment {
    /// Its `startTime` attribute.
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    /// Its `stopTime` attribute.
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    /// Its `tolerance` attribute.
    #[serde(rename = "@tolerance", default)]
    pub tolerance: Option<f64>,
    /// Its `stepSize` attribute.
    #[serde(rename = "@stepSize", default)]
    pub step_size: Option<f64>,
}

/// The `<ModelVariables>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct ModelVariables {
    /// Its `<ScalarVariable>` child element(s).
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// The `<ScalarVariable>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct ScalarVariable {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `valueReference` attribute.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Its `description` attribute.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// Its `causality` attribute.
    #[serde(rename = "@causality", default = "default_causality")]
    pub causality: Causality,
    /// Its `variability` attribute.
    #[serde(rename = "@variability", default = "default_variability")]
    pub variability: Variability,
    /// Its `initial` attribute.
    #[serde(rename = "@initial", default)]
    pub initial: Option<Initial>,
    /// Its `<Real>` child element(s).
    #[serde(rename = "Real", default)]
    pub real: Option<RealType>,
    /// Its `<Integer>` child element(s).
    #[serde(rename = "Integer", default)]
    pub integer: Option<IntegerType>,
    /// Its `<Boolean>` child element(s).
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<BooleanType>,
    /// Its `<String>` child element(s).
    #[serde(rename = "String", default)]
    pub string: Option<StringType>,
    /// Its `<Enumeration>` child element(s).
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<IntegerType>,
}

fn default_causality() -> Causality {
    Causality::Local
}

fn default_variability() -> Variability {
    Variability::Continuous
}

/// The `<RealType>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct RealType {
    /// Its `declaredType` attribute.
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    /// Its `quantity` attribute.
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    /// Its `unit` attribute.
    #[serde(rename = "@unit", default)]
    pub unit: Option<String>,
    /// Its `displayUnit` attribute.
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
    /// Its `min` attribute.
    #[serde(rename = "@min", default)]
    pub min: Option<f64>,
    /// Its `max` attribute.
    #[serde(rename = "@max", default)]
    pub max: Option<f64>,
    /// Its `relativeQuantity` attribute.
    #[serde(rename = "@relativeQuantity", default)]
    pub relative_quantity: Option<bool>,
    /// Its `unbounded` attribute.
    #[serde(rename = "@unbounded", default)]
    pub unbounded: Option<bool>,
    /// Its `nominal` attribute.
    #[serde(rename = "@nominal", default)]
    pub nominal: Option<f64>,
    /// Its `start` attribute.
    #[serde(rename = "@start", default)]
    pub start: Option<f64>,
    /// Its `derivative` attribute.
    #[serde(rename = "@derivative", default)]
    pub derivative: Option<u32>,
}

/// The `<IntegerType>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct IntegerType {
    /// Its `declaredType` attribute.
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    /// Its `quantity` attribute.
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    /// Its `min` attribute.
    #[serde(rename = "@min", default)]
    pub min: Option<i32>,
    /// Its `max` attribute.
    #[serde(rename = "@max", default)]
    pub max: Option<i32>,
    /// Its `start` attribute.
    #[serde(rename = "@start", default)]
    pub start: Option<i32>,
}

/// The `<BooleanType>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct BooleanType {
    /// Its `declaredType` attribute.
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    /// Its `start` attribute.
    #[serde(rename = "@start", default)]
    pub start: Option<bool>,
}

/// The `<StringType>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct StringType {
    /// Its `declaredType` attribute.
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    /// Its `start` attribute.
    #[serde(rename = "@start", default)]
    pub start: Option<String>,
}

/// A start value of any base type.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// A Real.
    Real(f64),
    /// An Integer or Enumeration.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
}

impl fmt::Display for Start {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Start::Real(x) => write!(f, "{x}"),
            Start::Integer(i) => write!(f, "{i}"),
            Start::Boolean(b) => write!(f, "{b}"),
            Start::String(s) => write!(f, "\"{}\"", cut(s, 40)),
        }
    }
}

/// A variable without exactly one type element (a checked description has none such).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("variable '{variable}' declares {declared} type elements, not one")]
pub struct TypeElements {
    /// The variable's name.
    pub variable: String,
    /// How many of Real, Integer, Boolean, String and Enumeration it declares.
    pub declared: usize,
}

impl ScalarVariable {
    /// The base type, or a problem when the variable declares none or several.
    pub fn base_type(&self) -> Result<BaseType, TypeElements> {
        let declared: Vec<BaseType> = [
            (self.real.is_some(), BaseType::Real),
            (self.integer.is_some(), BaseType::Integer),
            (self.boolean.is_some(), BaseType::Boolean),
            (self.string.is_some(), BaseType::String),
            (self.enumeration.is_some(), BaseType::Enumeration),
        ]
        .into_iter()
        .filter_map(|(present, t)| present.then_some(t))
        .collect();
        match declared.as_slice() {
            [t] => Ok(*t),
            [] => Err(TypeElements { variable: self.name.clone(), declared: 0 }),
            _ => Err(TypeElements { variable: self.name.clone(), declared: declared.len() }),
        }
    }

    /// Its start value, typed; `None` where it has none.
    pub fn start(&self) -> Option<Start> {
        if let Some(r) = &self.real {
            return r.start.map(Start::Real);
        }
        if let Some(i) = self.integer.as_ref().or(self.enumeration.as_ref()) {
            return i.start.map(Start::Integer);
        }
        if let Some(b) = &self.boolean {
            return b.start.map(Start::Boolean);
        }
        self.string.as_ref().and_then(|s| s.start.clone().map(Start::String))
    }

    /// The declared [min, max] of a Real, Integer or Enumeration variable, infinite where the
    /// variable gives no bound.
    pub fn range(&self) -> (f64, f64) {
        let (min, max) = if let Some(r) = &self.real {
            (r.min, r.max)
        } else if let Some(i) = self.integer.as_ref().or(self.enumeration.as_ref()) {
            (i.min.map(f64::from), i.max.map(f64::from))
        } else {
            (None, None)
        };
        (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY))
    }

    /// The unit of a Real.
    pub fn unit(&self) -> Option<&str> {
        self.real.as_ref().and_then(|r| r.unit.as_deref())
    }

    /// The `initial` attribute, or the default the standard gives for this causality and
    /// variability (FMI 2.0 table in section 2.2.7); `None` where `initial` is not allowed.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| default_initial(self.causality, self.variability))
    }
}

/// The default `initial` for a causality/variability pair, `None` where none applies.
pub fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::Input, _) | (C::Independent, _) => None,
        (_, V::Constant) => Some(Initial::Exact),
        (C::Parameter, _) => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    }
}

/// Whether a causality/variability pair is one of the seven-by-five table's legal cells.
pub fn combination_allowed(c: Causality, v: Variability) -> bool {
    // FMI 3.0 keeps the FMI 2.0 table and adds a column, for structural parameters.
    fmi3::combination_allowed(c.into(), v)
}

/// The `initial` values allowed for a causality/variability pair.
pub fn initial_allowed(c: Causality, v: Variability, i: Initial) -> bool {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (c, v) {
        (C::Input, _) | (C::Independent, _) => false,
        (_, V::Constant) => i == I::Exact,
        (C::Parameter, _) => i == I::Exact,
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => {
            matches!(i, I::Calculated | I::Approx)
        }
        _ => true,
    }
}

/// The `<ModelStructure>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct ModelStructure {
    /// Its `<Outputs>` child element(s).
    #[serde(rename = "Outputs", default)]
    pub outputs: Option<Unknowns>,
    /// Its `<Derivatives>` child element(s).
    #[serde(rename = "Derivatives", default)]
    pub derivatives: Option<Unknowns>,
    /// Its `<InitialUnknowns>` child element(s).
    #[serde(rename = "InitialUnknowns", default)]
    pub initial_unknowns: Option<Unknowns>,
}

/// The `<Unknowns>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Unknowns {
    /// Its `<Unknown>` child element(s).
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// The `<Unknown>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Unknown {
    /// One-based index into `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: usize,
    /// Its `dependencies` attribute.
    #[serde(rename = "@dependencies", default)]
    pub dependencies: Option<String>,
    /// Its `dependenciesKind` attribute.
    #[serde(rename = "@dependenciesKind", default)]
    pub dependencies_kind: Option<String>,
}

impl Unknowns {
    fn indices(&self) -> Vec<usize> {
        self.unknowns.iter().map(|u| u.index).collect()
    }
}

/// Text from the file, cut short for a message.
fn cut(text: &str, chars: usize) -> String {
    text.chars().take(chars).collect()
}

/// The reason an XML reader gives, without what it quotes of the file: serde quotes the text it
/// could not take (`invalid type: string "root:$6$...", expected struct ...`), and a file that
/// is not XML at all (a password file named as a system) must never be echoed. What is left
/// names the construct the reader expected; schema names (in backticks) are kept.
pub fn reader_reason(reason: &str) -> String {
    let mut out = String::new();
    let mut quoted = false;
    for c in reason.chars() {
        match (c, quoted) {
            ('"', false) => {
                quoted = true;
                out.push_str("(text of the file)");
            }
            ('"', true) => quoted = false,
            (_, true) => {}
            (c, false) if c.is_control() => out.push(' '),
            (c, false) => out.push(c),
        }
    }
    cut(&out, 160)
}

/// Whether `c` is a character XML 1.0 allows in a document (its production `Char`): tab, LF, CR
/// and everything from U+0020 but U+FFFE and U+FFFF (Rust's `char` holds no surrogates).
fn xml_char(c: u32) -> bool {
    matches!(c, 0x9 | 0xA | 0xD | 0x20..=0xD7FF | 0xE000..=0xFFFD | 0x10000..=0x10FFFF)
}

/// Refuses a document holding a character XML 1.0 forbids (the control characters other than
/// tab, LF and CR; U+FFFE, U+FFFF), written raw or as a character reference (`&#27;`,
/// `&#x1b;`), which the XML reader would otherwise pass on into names and texts a terminal
/// acts on. The reason names the character and its line, never the text around it. A
/// reference inside a comment or CDATA section, where it is no reference, is refused too: no
/// description of ours or anyone's needs one there.
pub fn xml_characters(xml: &str) -> Result<(), String> {
    let line = |at: usize| xml[..at].bytes().filter(|&b| b == b'\n').count() + 1;
    if let Some((at, c)) = xml.char_indices().find(|&(_, c)| !xml_char(c as u32)) {
        return Err(format!("line {}: character U+{:04X} is not allowed in XML 1.0", line(at), c as u32));
    }
    let mut rest = 0;
    while let Some(found) = xml[rest..].find("&#") {
        let at = rest + found;
        let body = &xml[at + 2..];
        let end = body.find(';').filter(|&e| e <= 12).unwrap_or(0);
        let (digits, radix) = match body[..end].strip_prefix(['x']) {
            Some(hex) => (hex, 16),
            None => (&body[..end], 10),
        };
        // A malformed reference is the XML reader's to refuse; a well-formed one must name a Char.
        if let Ok(c) = u32::from_str_radix(digits, radix)
            && !digits.is_empty()
            && !xml_char(c)
        {
            return Err(format!(
                "line {}: character reference &#{}; (U+{c:04X}) is not allowed in XML 1.0",
                line(at),
                &body[..end]
            ));
        }
        rest = at + 2;
    }
    Ok(())
}

/// Reads `xml` as `T`, the one way this workspace reads its XML (FMI 2.0 and 3.0 descriptions,
/// SSP files): [`xml_characters`] first, then the serde reader; the reason is
/// [`reader_reason`]'s, never the file's text.
pub fn from_xml<'de, T: serde::Deserialize<'de>>(xml: &'de str) -> Result<T, String> {
    xml_characters(xml)?;
    quick_xml::de::from_str(xml).map_err(|e| reader_reason(&e.to_string()))
}

/// The `fmiVersion` attribute of the root element, read without reading the rest of the
/// document, so that an importer can choose the reader of the standard the file is of.
pub fn fmi_version(xml: &str) -> Result<String, Invalid> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let unreadable = |why: &str| Invalid::Unreadable(why.to_string());
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => {
                if e.name().as_ref() != b"fmiModelDescription" {
                    return Err(unreadable("the root element is not fmiModelDescription"));
                }
                let version = e.attributes().flatten().find(|a| a.key.as_ref() == b"fmiVersion");
                return match version.map(|a| a.unescape_value()) {
                    Some(Ok(v)) => Ok(v.into_owned()),
                    Some(Err(_)) => Err(unreadable("the fmiVersion attribute cannot be unescaped")),
                    None => Err(unreadable("the root element has no fmiVersion attribute")),
                };
            }
            Ok(Event::Eof) => return Err(unreadable("there is no root element")),
            Ok(_) => {}
            Err(e) => return Err(Invalid::Unreadable(reader_reason(&e.to_string()))),
        }
    }
}

/// A description read strictly: refused for any breach.
fn checked<M, R: RuleSet>(md: M, breaches: Vec<Breach<R>>) -> Result<M, Invalid<R>> {
    if breaches.is_empty() { Ok(md) } else { Err(Invalid::Rules(breaches)) }
}

/// A description read as an importer runs it: refused for the breaches of rules that refuse, the
/// others returned as warnings.
fn lenient<M, R: RuleSet>(md: M, breaches: Vec<Breach<R>>) -> Result<(M, Vec<Breach<R>>), Invalid<R>> {
    let (refused, warned): (Vec<Breach<R>>, Vec<Breach<R>>) =
        breaches.into_iter().partition(|b| b.rule.severity() == Severity::Refuse);
    if refused.is_empty() { Ok((md, warned)) } else { Err(Invalid::Rules(refused)) }
}

impl ModelDescription {
    /// Parses a description; the error names what could not be read (or the other FMI version
    /// the file is of), never the file's content beyond a short excerpt of the reader's reason.
    pub fn parse(xml: &str) -> Result<Self, Invalid> {
        let version = |md_version: &str| (md_version != "2.0").then(|| Invalid::Version(cut(md_version, 16)));
        match from_xml::<ModelDescription>(xml) {
            Ok(md) => match version(&md.fmi_version) {
                Some(e) => Err(e),
                None => Ok(md),
            },
            Err(reason) => {
                let other = fmi_version(xml).ok();
                match other.as_deref().and_then(version) {
                    Some(e) => Err(e),
                    None => Err(Invalid::Unreadable(reason)),
                }
            }
        }
    }

    /// Parses and checks a description strictly: every rule broken refuses it. The form
    /// the code generator reads our own descriptions with, and the importer's under `--strict`.
    pub fn parse_checked(xml: &str) -> Result<Self, Invalid> {
        let md = Self::parse(xml)?;
        let breaches = md.check();
        checked(md, breaches)
    }

    /// Parses and checks a description as an importer runs it: refused only for the rules whose
    /// breach would make a run wrong or unsafe ([`Severity::Refuse`]); the others are returned, to
    /// be said as warnings.
    pub fn parse_lenient(xml: &str) -> Result<(Self, Vec<Breach>), Invalid> {
        let md = Self::parse(xml)?;
        let breaches = md.check();
        lenient(md, breaches)
    }

    /// Every ScalarVariable, in order (index = position - 1 in ModelStructure).
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.model_variables.variables
    }

    /// The variable called `name` (any name of an alias set: each is a variable of its own).
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables().iter().find(|v| v.name == name)
    }

    /// Every rule of FMI 2.0 for a Co-Simulation description that can be decided from the XML
    /// alone and that the description breaks, each once with all its cases, in rule order.
    pub fn check(&self) -> Vec<Breach> {
        let mut f = Findings::default();
        if self.fmi_version != "2.0" {
            f.add(Rule::FmiVersion, format!("it is \"{}\"", cut(&self.fmi_version, 16)));
        }
        if self.guid.trim().is_empty() {
            f.add(Rule::Guid, "it is empty".into());
        }
        match &self.co_simulation {
            None => f.add(Rule::CoSimulation, "there is none".into()),
            Some(cs) => {
                let id = &cs.model_identifier;
                if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    f.add(Rule::ModelIdentifier, format!("'{id}'"));
                }
            }
        }
        let units: HashMap<&str, &Unit> =
            self.unit_definitions.iter().flat_map(|u| u.units.iter().map(|u| (u.name.as_str(), u))).collect();
        let types: HashSet<&str> =
            self.type_definitions.iter().flat_map(|t| t.simple_types.iter().map(|t| t.name.as_str())).collect();

        let mut names = HashSet::new();
        for v in self.variables() {
            let n = &v.name;
            if !names.insert(n.as_str()) {
                f.add(Rule::UniqueNames, format!("'{n}'"));
            }
            let ty = match v.base_type() {
                Ok(t) => t,
                Err(e) => {
                    f.add(Rule::OneType, e.to_string());
                    continue;
                }
            };
            if !combination_allowed(v.causality, v.variability) {
                f.add(Rule::CausalityVariability, format!("'{n}' is {:?} and {:?}", v.causality, v.variability));
            }
            if let Some(i) = v.initial
                && !initial_allowed(v.causality, v.variability, i)
            {
                f.add(
                    Rule::InitialAllowed,
                    format!("'{n}': initial {i:?} with {:?} and {:?}", v.causality, v.variability),
                );
            }
            let start_needed = v.causality == Causality::Input
                || matches!(v.effective_initial(), Some(Initial::Exact | Initial::Approx));
            let start_forbidden =
                v.causality == Causality::Independent || v.effective_initial() == Some(Initial::Calculated);
            match (v.start().is_some(), start_needed, start_forbidden) {
                (false, true, _) => f.add(Rule::StartNeeded, format!("'{n}' has none")),
                (true, _, true) => f.add(Rule::StartForbidden, format!("'{n}' has one")),
                _ => {}
            }
            if ty != BaseType::Real && v.variability == Variability::Continuous {
                f.add(Rule::ContinuousReal, format!("{ty} '{n}'"));
            }
            if let Some(r) = &v.real {
                let unit = r.unit.as_deref().and_then(|u| units.get(u));
                if let (Some(u), None) = (&r.unit, unit) {
                    f.add(Rule::UnitDefined, format!("'{n}' uses unit '{u}'"));
                }
                if let Some(d) = &r.display_unit
                    && !unit.is_some_and(|u| u.display_units.iter().any(|x| &x.name == d))
                {
                    f.add(Rule::UnitDefined, format!("'{n}' uses displayUnit '{d}', which its unit does not define"));
                }
                if let Some(state) = r.derivative {
                    let is_real = (state as usize)
                        .checked_sub(1)
                        .and_then(|k| self.variables().get(k))
                        .is_some_and(|s| s.real.is_some());
                    if !is_real {
                        f.add(Rule::DerivativeIndex, format!("'{n}': derivative=\"{state}\""));
                    }
                }
                if let (Some(lo), Some(hi)) = (r.min, r.max)
                    && lo > hi
                {
                    f.add(Rule::Range, format!("'{n}': min {lo} exceeds max {hi}"));
                }
                if let Some(s) = r.start
                    && (r.min.is_some_and(|lo| s < lo) || r.max.is_some_and(|hi| s > hi))
                {
                    f.add(Rule::Range, format!("'{n}': start {s} lies outside [min, max]"));
                }
            }
            let declared = v
                .real
                .as_ref()
                .and_then(|r| r.declared_type.as_ref())
                .or(v.integer.as_ref().and_then(|i| i.declared_type.as_ref()))
                .or(v.enumeration.as_ref().and_then(|i| i.declared_type.as_ref()));
            if let Some(t) = declared
                && !types.contains(t.as_str())
            {
                f.add(Rule::TypeDefined, format!("'{n}' uses declaredType '{t}'"));
            }
        }
        let aliases = self.alias_sets();
        self.check_aliases(&aliases, &mut f);
        self.check_structure(&aliases, &mut f);
        f.into_sorted()
    }

    /// The alias sets (FMI 2.0 section 2.2.7): for every variable with a base type, the
    /// zero-based indices of the variables that share its value reference and base type
    /// (Enumerations share the Integer accessors, so they share its reference space), in order.
    fn alias_sets(&self) -> HashMap<(BaseType, u32), Vec<usize>> {
        let mut sets: HashMap<(BaseType, u32), Vec<usize>> = HashMap::new();
        for (i, v) in self.variables().iter().enumerate() {
            if let Ok(t) = v.base_type() {
                sets.entry((reference_space(t), v.value_reference)).or_default().push(i);
            }
        }
        sets
    }

    /// Aliases are one value: they may differ in name, description, causality and units, but
    /// not in the start value they give it (the standard lets only one of them give one; the
    /// same value twice is only warned about), and a constant cannot share its value with a
    /// variable that changes or can be set.
    fn check_aliases(&self, sets: &HashMap<(BaseType, u32), Vec<usize>>, f: &mut Findings) {
        let vars = self.variables();
        let mut ordered: Vec<(&(BaseType, u32), &Vec<usize>)> = sets.iter().filter(|(_, s)| s.len() > 1).collect();
        ordered.sort_by_key(|(_, s)| s[0]);
        for ((t, vr), set) in ordered {
            let with_start: Vec<(&str, Start)> = set
                .iter()
                .filter(|&&i| vars[i].variability != Variability::Constant)
                .filter_map(|&i| vars[i].start().map(|s| (vars[i].name.as_str(), s)))
                .collect();
            let differing = with_start.iter().skip(1).find(|(_, s)| *s != with_start[0].1);
            if let (None, [(first, _), (second, _), ..]) = (differing, with_start.as_slice()) {
                f.add(Rule::AliasOneStart, format!("{t} value reference {vr}: '{first}' and '{second}' both give it"));
            }
            if let Some((other, s)) = differing {
                f.add(
                    Rule::AliasStarts,
                    format!(
                        "{t} value reference {vr}: '{}' starts at {}, '{other}' at {}",
                        with_start[0].0, with_start[0].1, s
                    ),
                );
            }
            let constant = set.iter().filter(|&&i| vars[i].variability == Variability::Constant).count();
            if constant > 0 && constant < set.len() {
                let changing = set.iter().find(|&&i| vars[i].variability != Variability::Constant).copied();
                let fixed = set.iter().find(|&&i| vars[i].variability == Variability::Constant).copied();
                if let (Some(c), Some(k)) = (changing, fixed) {
                    f.add(
                        Rule::AliasConstant,
                        format!("{t} value reference {vr}: '{}' is constant, '{}' is not", vars[k].name, vars[c].name),
                    );
                }
            }
        }
    }

    /// ModelStructure (FMI 2.0 section 2.2.8): Outputs lists exactly the outputs; Derivatives,
    /// optional for Co-Simulation, only state derivatives (Real variables with a `derivative`
    /// attribute); InitialUnknowns exactly (1) the outputs with initial approx/calculated, (2) the
    /// calculated parameters and (3) the states and derivatives of Derivatives with initial
    /// approx/calculated; every dependency a variable index, and `dependenciesKind`, where given,
    /// one of the five kinds for each dependency. An alias set counts as one variable: exporters
    /// list one of its names.
    fn check_structure(&self, sets: &HashMap<(BaseType, u32), Vec<usize>>, f: &mut Findings) {
        let vars = self.variables();
        let valid = |i: usize| (1..=vars.len()).contains(&i);
        // The one-based index of the first variable of an alias set stands for the set.
        let canonical = |i: usize| -> usize {
            vars[i - 1]
                .base_type()
                .ok()
                .and_then(|t| sets.get(&(reference_space(t), vars[i - 1].value_reference)))
                .map_or(i, |s| s[0] + 1)
        };
        let name = |i: usize| format!("'{}' (index {i})", vars[i - 1].name);
        let listed = |u: &Option<Unknowns>| u.as_ref().map(Unknowns::indices).unwrap_or_default();
        let ms = &self.model_structure;
        for (what, list) in [
            ("Outputs", listed(&ms.outputs)),
            ("InitialUnknowns", listed(&ms.initial_unknowns)),
            ("Derivatives", listed(&ms.derivatives)),
        ] {
            for &i in list.iter().filter(|&&i| !valid(i)) {
                f.add(Rule::StructureIndices, format!("{what}: index {i} is not a variable (1..={})", vars.len()));
            }
            if list.windows(2).any(|w| w[0] >= w[1]) {
                f.add(Rule::StructureIndices, format!("{what}: indices not ascending or listed twice"));
            }
        }
        // Compares the variables a list names with those it should name, alias sets as one.
        let compare = |rule: Rule, listed: Vec<usize>, expected: &BTreeSet<usize>, f: &mut Findings| {
            let listed: BTreeSet<usize> = listed.into_iter().filter(|&i| valid(i)).map(canonical).collect();
            for &i in expected.difference(&listed) {
                f.add(rule, format!("{} is missing", name(i)));
            }
            for &i in listed.difference(expected) {
                f.add(rule, format!("{} is listed but does not belong", name(i)));
            }
        };
        let outputs: BTreeSet<usize> =
            (1..=vars.len()).filter(|&i| vars[i - 1].causality == Causality::Output).map(canonical).collect();
        compare(Rule::StructureOutputs, listed(&ms.outputs), &outputs, f);

        // A derivative's `derivative` attribute names its state (checked per variable).
        let derivatives: Vec<usize> = listed(&ms.derivatives).into_iter().filter(|&i| valid(i)).collect();
        let mut states = HashSet::new();
        for &i in &derivatives {
            match vars[i - 1].real.as_ref().and_then(|r| r.derivative) {
                Some(state) => {
                    states.insert(state as usize);
                }
                None => f.add(Rule::StructureDerivatives, format!("{} has no derivative attribute", name(i))),
            }
        }
        let initial: BTreeSet<usize> = (1..=vars.len())
            .filter(|&i| {
                let v = &vars[i - 1];
                let not_exact = matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated));
                (v.causality == Causality::Output && not_exact)
                    || v.causality == Causality::CalculatedParameter
                    || ((derivatives.contains(&i) || states.contains(&i)) && not_exact)
            })
            .map(canonical)
            .collect();
        compare(Rule::StructureInitialUnknowns, listed(&ms.initial_unknowns), &initial, f);

        let kinds = ["dependent", "constant", "fixed", "tunable", "discrete"];
        for (what, u) in
            [("Outputs", &ms.outputs), ("Derivatives", &ms.derivatives), ("InitialUnknowns", &ms.initial_unknowns)]
        {
            for unknown in u.iter().flat_map(|u| u.unknowns.iter()) {
                let deps: Vec<&str> = unknown.dependencies.iter().flat_map(|d| d.split_whitespace()).collect();
                for dep in &deps {
                    if !dep.parse::<usize>().is_ok_and(valid) {
                        f.add(
                            Rule::StructureDependencies,
                            format!(
                                "{what}: dependency '{}' of index {} is not a variable index",
                                cut(dep, 20),
                                unknown.index
                            ),
                        );
                    }
                }
                let Some(kind) = &unknown.dependencies_kind else { continue };
                let listed_kinds: Vec<&str> = kind.split_whitespace().collect();
                if unknown.dependencies.is_none() || listed_kinds.len() != deps.len() {
                    f.add(
                        Rule::StructureDependencies,
                        format!(
                            "{what}: index {} gives {} dependenciesKind for {} dependencies",
                            unknown.index,
                            listed_kinds.len(),
                            deps.len()
                        ),
                    );
                }
                for k in listed_kinds.iter().filter(|k| !kinds.contains(k)) {
                    f.add(
                        Rule::StructureDependencies,
                        format!("{what}: dependenciesKind '{}' of index {}", cut(k, 20), unknown.index),
                    );
                }
            }
        }
    }
}

/// The value-reference space of a base type: Enumerations share the Integer accessors.
pub fn reference_space(t: BaseType) -> BaseType {
    if t == BaseType::Enumeration { BaseType::Integer } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(vars: &str, outputs: &str, initial: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="T" guid="{{1}}">
  <CoSimulation modelIdentifier="T"/>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/></Unit></UnitDefinitions>
  <ModelVariables>{vars}</ModelVariables>
  <ModelStructure><Outputs>{outputs}</Outputs><InitialUnknowns>{initial}</InitialUnknowns></ModelStructure>
</fmiModelDescription>"#
        )
    }

    const GOOD: &str = r#"
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0" unit="rad"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>"#;

    #[test]
    fn consistent_description_passes() {
        let md =
            ModelDescription::parse_checked(&doc(GOOD, r#"<Unknown index="3"/>"#, r#"<Unknown index="3"/>"#)).unwrap();
        assert_eq!(md.variables().len(), 3);
        assert_eq!(md.variable("k").unwrap().start(), Some(Start::Integer(3)));
        assert_eq!(md.co_simulation.unwrap().model_identifier, "T");
    }

    #[test]
    fn characters_xml_forbids_are_refused_raw_or_as_references() {
        let named = |name: &str| doc(&GOOD.replace("name=\"y\"", &format!("name=\"{name}\"")), "", "");
        assert!(ModelDescription::parse(&named("y&#9;&#10;&#13;&#x20;")).is_ok(), "tab, LF, CR and space are Chars");
        for (name, said) in [
            ("y\x1b[2J", "line 8: character U+001B is not allowed in XML 1.0"),
            ("y&#27;[2J", "line 8: character reference &#27; (U+001B) is not allowed in XML 1.0"),
            ("y&#x1B;", "line 8: character reference &#x1B; (U+001B) is not allowed in XML 1.0"),
            ("y&#0;", "line 8: character reference &#0; (U+0000) is not allowed in XML 1.0"),
            ("y\u{fffe}", "line 8: character U+FFFE is not allowed in XML 1.0"),
        ] {
            let e = ModelDescription::parse(&named(name)).unwrap_err().to_string();
            assert!(e.ends_with(said) && !e.contains('\x1b'), "{name:?}: {e}");
        }
        let fmi3 = crate::fmi3::tests::GOOD.replacen("name=\"", "name=\"&#27;", 1);
        let e = crate::fmi3::ModelDescription::parse(&fmi3).unwrap_err().to_string();
        assert!(e.contains("character reference &#27; (U+001B) is not allowed in XML 1.0"), "{e}");
    }

    fn problems(vars: &str, outputs: &str, initial: &str) -> String {
        ModelDescription::parse_checked(&doc(vars, outputs, initial)).unwrap_err().to_string()
    }

    fn rules(vars: &str, outputs: &str, initial: &str) -> Vec<Rule> {
        ModelDescription::parse(&doc(vars, outputs, initial)).unwrap().check().iter().map(|b| b.rule).collect()
    }

    /// Aliases of every base type, as exporters write them after alias elimination: one value,
    /// several names, one start value (or the same one twice).
    const ALIASES: &str = r#"
    <ScalarVariable name="x" valueReference="7" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="x_alias" valueReference="7" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="8" causality="parameter" variability="fixed"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="gain_copy" valueReference="8" causality="parameter" variability="fixed"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="7" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="7" variability="discrete"><Enumeration declaredType="E"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="7" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="b2" valueReference="7" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="s" valueReference="7" causality="parameter" variability="fixed"><String start="a"/></ScalarVariable>
    <ScalarVariable name="s2" valueReference="7" variability="discrete"><String/></ScalarVariable>"#;

    #[test]
    fn aliases_of_every_type_are_one_value_and_no_breach() {
        let xml = doc(ALIASES, r#"<Unknown index="1"/>"#, r#"<Unknown index="1"/>"#).replace(
            "<ModelVariables>",
            r#"<TypeDefinitions><SimpleType name="E"/></TypeDefinitions><ModelVariables>"#,
        );
        // The same start twice is against the letter of section 2.2.7, not against the run.
        let (_, warned) = ModelDescription::parse_lenient(&xml).unwrap();
        assert_eq!(warned.len(), 1, "{warned:?}");
        assert_eq!(warned[0].rule, Rule::AliasOneStart);
        assert_eq!(warned[0].cases, ["Real value reference 8: 'gain' and 'gain_copy' both give it"]);
        let xml = xml.replace(
            r#"name="gain_copy" valueReference="8" causality="parameter" variability="fixed"><Real start="2"/>"#,
            r#"name="gain_copy" valueReference="8" variability="fixed" initial="calculated"><Real/>"#,
        );
        let md = ModelDescription::parse_checked(&xml).unwrap();
        assert_eq!(md.variable("x_alias").unwrap().value_reference, 7);
        // Listing every name of an output alias set is as good as listing one.
        ModelDescription::parse_checked(
            &xml.replace(r#"<Outputs><Unknown index="1"/>"#, r#"<Outputs><Unknown index="1"/><Unknown index="2"/>"#),
        )
        .unwrap();
    }

    #[test]
    fn aliases_that_conflict_are_refused() {
        let differ = r#"
        <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
        <ScalarVariable name="u2" valueReference="0" causality="input"><Real start="1"/></ScalarVariable>
        <ScalarVariable name="c" valueReference="1" causality="output" variability="constant"><Real start="3"/></ScalarVariable>
        <ScalarVariable name="p" valueReference="1" causality="parameter" variability="fixed"><Real start="3"/></ScalarVariable>"#;
        let e = ModelDescription::parse_lenient(&doc(differ, r#"<Unknown index="3"/>"#, "")).unwrap_err().to_string();
        assert!(e.contains("Real value reference 0: 'u' starts at 0, 'u2' at 1"), "{e}");
        assert!(e.contains("Real value reference 1: 'c' is constant, 'p' is not"), "{e}");
        assert!(e.contains("(FMI 2.0 section 2.2.7)"), "{e}");
    }

    #[test]
    fn a_name_used_twice_is_refused() {
        let vars = GOOD.to_string()
            + r#"<ScalarVariable name="u" valueReference="9" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>"#;
        let e = ModelDescription::parse_lenient(&doc(&vars, r#"<Unknown index="3"/>"#, r#"<Unknown index="3"/>"#))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("variable names must be unique (FMI 2.0 section 2.2.7): 1 case: 'u'"), "{e}");
    }

    #[test]
    fn metadata_slips_warn_and_run() {
        // Undefined unit, missing start of an input, empty ModelStructure lists.
        let vars = r#"<ScalarVariable name="u" valueReference="0" causality="input"><Real unit="m"/></ScalarVariable>
        <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>"#;
        let (md, warnings) = ModelDescription::parse_lenient(&doc(vars, "", "")).unwrap();
        assert_eq!(md.variables().len(), 2);
        let warned: Vec<Rule> = warnings.iter().map(|b| b.rule).collect();
        assert_eq!(
            warned,
            [Rule::StartNeeded, Rule::UnitDefined, Rule::StructureOutputs, Rule::StructureInitialUnknowns]
        );
        assert!(warnings.iter().all(|b| b.rule.severity() == Severity::Warn));
        let strict = ModelDescription::parse_checked(&doc(vars, "", "")).unwrap_err();
        assert_eq!(strict.problems().len(), 4, "{strict}");
        assert!(strict.to_string().contains(
            "ModelStructure/InitialUnknowns must list exactly the outputs with initial approx or calculated"
        ));
        assert!(strict.to_string().contains("'y' (index 2) is missing"), "{strict}");
    }

    #[test]
    fn illegal_combinations_are_named() {
        let vars = r#"<ScalarVariable name="p" valueReference="0" causality="parameter" variability="continuous"><Real start="1"/></ScalarVariable>
        <ScalarVariable name="q" valueReference="1" causality="parameter" variability="fixed" initial="calculated"><Real/></ScalarVariable>"#;
        let e = problems(vars, "", "");
        assert!(e.contains("'p' is Parameter and Continuous"), "{e}");
        assert!(e.contains("'q': initial Calculated with Parameter and Fixed"), "{e}");
    }

    #[test]
    fn missing_start_and_undefined_unit_are_named() {
        let vars = r#"<ScalarVariable name="u" valueReference="0" causality="input"><Real unit="m"/></ScalarVariable>"#;
        let e = problems(vars, "", "");
        assert!(e.contains("'u' has none"), "{e}");
        assert!(e.contains("'u' uses unit 'm'"), "{e}");
    }

    #[test]
    fn incomplete_model_structure_is_named() {
        let e = problems(GOOD, "", r#"<Unknown index="3"/>"#);
        assert!(e.contains("ModelStructure/Outputs must list exactly the outputs (FMI 2.0 section 2.2.8): 1 case: 'y' (index 3) is missing"), "{e}");
    }

    /// A bouncing ball's structure: h (state, exact), der(h) (calculated), v (state, exact),
    /// der(v) (calculated), g (parameter); outputs h and v.
    const BALL: &str = r#"
    <ScalarVariable name="h" valueReference="0" causality="output" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="1"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="2" causality="output" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="3"><Real derivative="3"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="4" causality="parameter" variability="fixed"><Real start="-9.81"/></ScalarVariable>"#;

    fn ball(derivatives: &str, initial: &str) -> String {
        doc(BALL, r#"<Unknown index="1"/><Unknown index="3"/>"#, initial)
            .replace("</Outputs>", &format!("</Outputs><Derivatives>{derivatives}</Derivatives>"))
    }

    #[test]
    fn state_derivatives_belong_in_the_initial_unknowns() {
        let derivatives = r#"<Unknown index="2" dependencies="3" dependenciesKind="constant"/><Unknown index="4" dependencies="5" dependenciesKind="dependent"/>"#;
        ModelDescription::parse_checked(&ball(derivatives, r#"<Unknown index="2"/><Unknown index="4"/>"#)).unwrap();
        let e = ModelDescription::parse_checked(&ball(derivatives, "")).unwrap_err().to_string();
        assert!(e.contains("2 cases: 'der(h)' (index 2) is missing; 'der(v)' (index 4) is missing"), "{e}");
        // Without Derivatives (allowed for Co-Simulation) nothing of (3) is expected.
        ModelDescription::parse_checked(&ball("", "")).unwrap();
    }

    #[test]
    fn derivatives_and_dependency_kinds_are_checked() {
        let e = ModelDescription::parse_checked(&ball(r#"<Unknown index="5"/>"#, "")).unwrap_err().to_string();
        assert!(e.contains("'g' (index 5) has no derivative attribute"), "{e}");
        let bad_kinds = r#"<Unknown index="2" dependencies="3" dependenciesKind="linear"/><Unknown index="4" dependenciesKind="constant"/>"#;
        let e = ModelDescription::parse_checked(&ball(bad_kinds, r#"<Unknown index="2"/><Unknown index="4"/>"#))
            .unwrap_err()
            .to_string();
        assert!(e.contains("dependenciesKind 'linear' of index 2"), "{e}");
        assert!(e.contains("index 4 gives 1 dependenciesKind for 0 dependencies"), "{e}");
        let e = problems(&BALL.replace(r#"derivative="3""#, r#"derivative="9""#), "", "");
        assert!(e.contains("'der(v)': derivative=\"9\""), "{e}");
    }

    #[test]
    fn the_refused_and_the_warned_rules() {
        assert_eq!(rules(GOOD, r#"<Unknown index="3"/>"#, r#"<Unknown index="3"/>"#), []);
        let refused: Vec<Rule> = [
            Rule::FmiVersion,
            Rule::CoSimulation,
            Rule::ModelIdentifier,
            Rule::UniqueNames,
            Rule::OneType,
            Rule::AliasStarts,
            Rule::AliasConstant,
        ]
        .into();
        for r in &refused {
            assert_eq!(r.severity(), Severity::Refuse, "{r:?}");
        }
        for r in [Rule::Guid, Rule::Range, Rule::StructureOutputs, Rule::StructureInitialUnknowns, Rule::UnitDefined] {
            assert_eq!(r.severity(), Severity::Warn, "{r:?}");
        }
    }

    #[test]
    fn what_the_reader_quotes_of_a_file_is_never_echoed() {
        let e = ModelDescription::parse("root:$6$secrethash:19000:0:99999:7:::").unwrap_err().to_string();
        assert!(!e.contains("secrethash"), "{e}");
        assert!(e.starts_with("not a readable FMI 2.0 model description: "), "{e}");
        assert_eq!(
            reader_reason("invalid type: string \"root:$6$x\", expected struct Y"),
            "invalid type: string (text of the file), expected struct Y"
        );
    }

    #[test]
    fn the_version_is_read_from_the_root_alone() {
        let xml = doc(GOOD, "", "").replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
        assert_eq!(fmi_version(&xml).unwrap(), "3.0");
        // The variables are not read: what follows the root's start tag may be anything.
        assert_eq!(fmi_version(r#"<fmiModelDescription fmiVersion="2.0"><Junk"#).unwrap(), "2.0");
        for (xml, why) in [
            ("<fmiModelDescription modelName=\"m\"/>", "the root element has no fmiVersion attribute"),
            ("<Ssd fmiVersion=\"2.0\"/>", "the root element is not fmiModelDescription"),
            ("", "there is no root element"),
        ] {
            assert_eq!(fmi_version(xml), Err(Invalid::Unreadable(why.into())), "{xml}");
        }
    }

    #[test]
    fn unreadable_xml_and_other_versions_are_named() {
        let e = ModelDescription::parse("<fmiModelDescription").unwrap_err().to_string();
        assert!(e.starts_with("not a readable FMI 2.0 model description"), "{e}");
        let fmi1 = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="1.0" modelName="m" modelIdentifier="m" guid="{1}" numberOfContinuousStates="0" numberOfEventIndicators="0"><ModelVariables/></fmiModelDescription>"#;
        let e = ModelDescription::parse(fmi1).unwrap_err().to_string();
        assert_eq!(e, "fmiVersion=\"1.0\": FMI 1.0 is not supported (this master imports FMI 2.0 Co-Simulation FMUs)");
        let e = ModelDescription::parse(&doc(GOOD, "", "").replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "fmiVersion=\"3.0\": an FMI 3.0 description, read with model_description::fmi3");
    }
}
