//! Importing an FMU archive: unpack it safely, read and check its model description, and only
//! when the importer has checked everything else too, load its linux64 binary.

use crate::archive::{Limits, Unpacked, unpack};
use crate::error::{Error, Result, Within};
use crate::instance::Instance;
use crate::ssp::Value;
use crate::system::Variable;
use crate::types::Type;
use fmi2_import::Library;
use model_description::{
    Breach, Causality, DefaultExperiment, ModelDescription, ScalarVariable, Start, Variability, fmi3,
};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The largest modelDescription.xml read, in bytes (large generated models reach tens of MB).
const MAX_MODEL_DESCRIPTION_BYTES: u64 = 256 << 20;

/// How strictly an FMU's model description is held to the standard.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Conformance {
    /// Refuse what would make a run wrong or unsafe, warn about the rest (what fmpy, libcosim and
    /// FMI Library run, this master runs).
    #[default]
    Lenient,
    /// Refuse every rule broken (`--strict`).
    Strict,
}

impl Conformance {
    /// [`Conformance::Strict`] when `strict`, else the default.
    pub fn strict_if(strict: bool) -> Conformance {
        if strict { Conformance::Strict } else { Conformance::Lenient }
    }
}

/// The version of FMI an FMU implements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// One variable as the master sees it, whichever standard declared it.
#[derive(Debug, Clone, PartialEq)]
pub struct Declaration {
    /// Its name.
    pub name: String,
    /// Its value reference (shared by FMI 2.0 aliases).
    pub value_reference: u32,
    /// The type of each of its values.
    pub r#type: Type,
    /// Its causality (an FMI 3.0 structural parameter is a parameter, `structural`).
    pub causality: Causality,
    /// An FMI 3.0 structural parameter: it sizes arrays, and is fixed at its start value here.
    pub structural: bool,
    /// Its variability.
    pub variability: Variability,
    /// Its start values, one per element (none if it has no start).
    pub start: Vec<Value>,
    /// Its dimensions, outermost first, with structural parameters at their start values; empty
    /// for a scalar.
    pub shape: Vec<u64>,
    /// Its declared [min, max], infinite where not bounded (numbers only).
    pub range: (f64, f64),
    /// The declared type it takes its attributes from (an enumeration's, for SSP connectors).
    pub declared_type: Option<String>,
    /// An Enumeration's item values, the only values it takes (empty for the other types, and
    /// for an Enumeration whose declared type is missing, which a lenient read lets through).
    pub items: Vec<i64>,
    /// For one element of an array (`name[i,j]`): its place among the array's values, and how
    /// many values the array holds.
    pub element: Option<(u32, u32)>,
}

impl Declaration {
    /// How many values it holds: the product of its dimensions, 1 for a scalar.
    pub fn values(&self) -> u64 {
        self.shape.iter().product()
    }

    /// Whether it holds several values, or might (an array of 0 or 1 elements is still one).
    pub fn is_array(&self) -> bool {
        !self.shape.is_empty()
    }

    /// The variable of component `component` it declares.
    pub fn variable(&self, component: usize) -> Variable {
        let (element, len) = match self.element {
            Some((at, len)) => (Some(at), len),
            None => (None, self.values() as u32),
        };
        Variable { component, value_reference: self.value_reference, base_type: self.r#type, len, element }
    }

    /// Element `indices` (from 1, as in `name[i,j]`) of this array, or why there is none.
    fn element_at(&self, indices: &[u64]) -> std::result::Result<Declaration, String> {
        if indices.len() != self.shape.len() || indices.iter().zip(&self.shape).any(|(&i, &n)| i < 1 || i > n) {
            return Err(format!("'{}' has the shape {:?}, which has no element {indices:?}", self.name, self.shape));
        }
        let at = indices.iter().zip(&self.shape).fold(0, |at, (&i, &n)| at * n + (i - 1));
        let name = format!("{}[{}]", self.name, indices.iter().map(u64::to_string).collect::<Vec<_>>().join(","));
        Ok(Declaration {
            name,
            start: self.start.get(at as usize).cloned().into_iter().collect(),
            shape: Vec::new(),
            element: Some((at as u32, self.values() as u32)),
            ..self.clone()
        })
    }

    /// An FMI 3.0 variable, its structural parameters at their start values; the error names
    /// the variable.
    fn of_fmi3(md: &fmi3::ModelDescription, v: &fmi3::Variable) -> std::result::Result<Declaration, String> {
        use fmi3::Type as T;
        let t = match v.r#type {
            T::Float64 => Type::Float64,
            T::Float32 => Type::Float32,
            T::Int8 => Type::Int8,
            T::UInt8 => Type::UInt8,
            T::Int16 => Type::Int16,
            T::UInt16 => Type::UInt16,
            T::Int32 => Type::Int32,
            T::UInt32 => Type::UInt32,
            T::Int64 => Type::Int64,
            T::UInt64 => Type::UInt64,
            T::Boolean => Type::Boolean,
            T::String => Type::String,
            T::Binary => Type::Binary,
            T::Enumeration => Type::Enumeration64,
            T::Clock => return Err(format!("variable '{}' is a Clock", v.name)),
        };
        let start = v
            .start
            .iter()
            .map(|s| match (s, t) {
                (fmi3::Start::Float(x), Type::Float32) => Some(Value::Float32(*x as f32)),
                (fmi3::Start::Float(x), _) => Some(Value::Real(*x)),
                (fmi3::Start::Int(i), _) => Value::of_integer(t, *i),
                (fmi3::Start::Boolean(b), _) => Some(Value::Boolean(*b)),
                (fmi3::Start::String(s), _) => Some(Value::String(s.clone())),
                (fmi3::Start::Binary(b), _) => Some(Value::Binary(b.clone())),
            })
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| format!("variable '{}': a start value is not a {}", v.name, v.r#type))?;
        let shape = md.shape(v, |_| None).map_err(|e| e.to_string())?;
        if shape.iter().product::<u64>() > u64::from(u32::MAX) {
            return Err(format!("variable '{}' has more values than this master passes", v.name));
        }
        let bound = |b: Option<fmi3::Bound>, unbounded: f64| match b {
            Some(fmi3::Bound::Float(x)) => x,
            Some(fmi3::Bound::Int(i)) => i as f64,
            None => unbounded,
        };
        let (causality, structural) = match v.causality {
            fmi3::Causality::Parameter => (Causality::Parameter, false),
            fmi3::Causality::StructuralParameter => (Causality::Parameter, true),
            fmi3::Causality::CalculatedParameter => (Causality::CalculatedParameter, false),
            fmi3::Causality::Input => (Causality::Input, false),
            fmi3::Causality::Output => (Causality::Output, false),
            fmi3::Causality::Local => (Causality::Local, false),
            fmi3::Causality::Independent => (Causality::Independent, false),
        };
        Ok(Declaration {
            name: v.name.clone(),
            value_reference: v.value_reference,
            r#type: t,
            causality,
            structural,
            variability: v.variability,
            start,
            shape,
            range: (bound(v.min, f64::NEG_INFINITY), bound(v.max, f64::INFINITY)),
            declared_type: v.declared_type.clone(),
            items: match t {
                Type::Enumeration64 => md
                    .type_definitions
                    .iter()
                    .find(|d| Some(&d.name) == v.declared_type.as_ref())
                    .map(|d| d.items.iter().map(|(_, value)| *value).collect())
                    .unwrap_or_default(),
                _ => Vec::new(),
            },
            element: None,
        })
    }

    fn of_fmi2(md: &ModelDescription, v: &ScalarVariable) -> Result<Declaration> {
        let t = match v.base_type()? {
            model_description::BaseType::Real => Type::Float64,
            model_description::BaseType::Integer => Type::Int32,
            model_description::BaseType::Enumeration => Type::Enumeration32,
            model_description::BaseType::Boolean => Type::Boolean,
            model_description::BaseType::String => Type::String,
        };
        let start = v.start().map(|s| match s {
            Start::Real(x) => Value::Real(x),
            Start::Integer(i) => Value::Integer(i),
            Start::Boolean(b) => Value::Boolean(b),
            Start::String(s) => Value::String(s),
        });
        Ok(Declaration {
            name: v.name.clone(),
            value_reference: v.value_reference,
            r#type: t,
            causality: v.causality,
            structural: false,
            variability: v.variability,
            start: start.into_iter().collect(),
            shape: Vec::new(),
            range: v.range(),
            declared_type: v.enumeration.as_ref().and_then(|e| e.declared_type.clone()),
            items: match (t, v.enumeration.as_ref().and_then(|e| e.declared_type.as_ref())) {
                (Type::Enumeration32, Some(declared)) => md
                    .type_definitions
                    .iter()
                    .flat_map(|d| &d.simple_types)
                    .find(|d| &d.name == declared)
                    .and_then(|d| d.enumeration.as_ref())
                    .map(|e| e.items.iter().map(|i| i64::from(i.value)).collect())
                    .unwrap_or_default(),
                _ => Vec::new(),
            },
            element: None,
        })
    }
}

/// The checked model description, of its standard.
#[derive(Debug, Clone)]
pub enum Description {
    /// An FMI 2.0 description.
    Fmi2(Box<ModelDescription>),
    /// An FMI 3.0 description.
    Fmi3(Box<fmi3::ModelDescription>),
}

impl Description {
    /// Whether its Co-Simulation interface can get, set and serialize its FMU state
    /// (`canGetAndSetFMUstate` and `canSerializeFMUstate`).
    pub fn can_serialize_state(&self) -> bool {
        match self {
            Description::Fmi2(md) => {
                md.co_simulation.as_ref().is_some_and(|cs| cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state)
            }
            Description::Fmi3(md) => {
                md.co_simulation.as_ref().is_some_and(|cs| cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state)
            }
        }
    }
}

impl Standard {
    /// The folder of `binaries/` that holds the x86-64 Linux binary.
    pub fn platform(self) -> &'static str {
        match self {
            Standard::Fmi2 => "linux64",
            Standard::Fmi3 => "x86_64-linux",
        }
    }

    /// As people name it.
    pub fn name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        }
    }
}

/// The loaded binary, of its standard.
enum Loaded {
    Fmi2(Arc<Library>),
    Fmi3(Arc<fmi3_import::Library>),
}

/// What [`Fmu::read_as`] takes from a description of either standard. A refusal is the
/// description's (`Err(Ok(invalid))`, said with the file) or the importer's (`Err(Err(error))`).
struct Read {
    standard: Standard,
    description: Description,
    variables: Vec<Declaration>,
    default_experiment: DefaultExperiment,
    token: String,
    max_output_derivative_order: u32,
    can_interpolate_inputs: bool,
    model_identifier: String,
    warnings: Vec<String>,
}

/// A description's refusal, of its standard's rules, as text.
type ReadResult = std::result::Result<Read, std::result::Result<String, Error>>;

/// The importer's own refusals of a description, named after the FMU.
fn refuse(shown: &str, why: &str) -> std::result::Result<String, Error> {
    Err(Error::Fmu(format!("{shown}: {why}")))
}

impl Read {
    fn fmi2(xml: &str, conformance: Conformance, shown: &str) -> ReadResult {
        let (description, warnings) = match conformance {
            Conformance::Lenient => ModelDescription::parse_lenient(xml),
            Conformance::Strict => ModelDescription::parse_checked(xml).map(|md| (md, Vec::new())),
        }
        .map_err(|e| Ok(e.to_string()))?;
        let Some(cs) = description.co_simulation.as_ref() else { return Err(refuse(shown, "no CoSimulation element")) };
        if cs.needs_execution_tool {
            return Err(refuse(shown, "needs an execution tool, which this master cannot provide"));
        }
        let variables = description
            .variables()
            .iter()
            .map(|v| Declaration::of_fmi2(&description, v))
            .collect::<Result<Vec<_>>>()
            .within(|| shown)
            .map_err(Err)?;
        Ok(Read {
            standard: Standard::Fmi2,
            variables,
            default_experiment: description.default_experiment.clone().unwrap_or_default(),
            token: description.guid.clone(),
            max_output_derivative_order: cs.max_output_derivative_order,
            can_interpolate_inputs: cs.can_interpolate_inputs,
            model_identifier: cs.model_identifier.clone(),
            description: Description::Fmi2(Box::new(description)),
            warnings: warnings.iter().map(Breach::brief).collect(),
        })
    }

    fn fmi3(xml: &str, conformance: Conformance, shown: &str) -> ReadResult {
        // What this master cannot run at all is said before the rules, which would refuse a
        // Scheduled Execution FMU only for lacking Co-Simulation.
        let read = fmi3::ModelDescription::parse(xml).map_err(|e| Ok(e.to_string()))?;
        let scheduled = "Scheduled Execution (FMI 3.0 chapter 5) and clocked Co-Simulation, which this master does \
                         not run: it runs Co-Simulation without event mode";
        if read.co_simulation.is_none() && read.scheduled_execution.is_some() {
            return Err(refuse(shown, &format!("offers only {scheduled}")));
        }
        if read.has_clocks() {
            return Err(refuse(shown, &format!("declares Clock variables, which belong to {scheduled}")));
        }
        let (description, warnings) = match conformance {
            Conformance::Lenient => fmi3::ModelDescription::parse_lenient(xml),
            Conformance::Strict => fmi3::ModelDescription::parse_checked(xml).map(|md| (md, Vec::new())),
        }
        .map_err(|e| Ok(e.to_string()))?;
        let Some(cs) = description.co_simulation.as_ref() else { return Err(refuse(shown, "no CoSimulation element")) };
        if cs.needs_execution_tool {
            return Err(refuse(shown, "needs an execution tool, which this master cannot provide"));
        }
        let mut variables = Vec::new();
        for v in &description.variables {
            let declared = Declaration::of_fmi3(&description, v).map_err(|e| refuse(shown, &e))?;
            for alias in &v.aliases {
                variables.push(Declaration { name: alias.name.clone(), ..declared.clone() });
            }
            variables.push(declared);
        }
        Ok(Read {
            standard: Standard::Fmi3,
            variables,
            default_experiment: description.default_experiment.clone().unwrap_or_default(),
            token: description.instantiation_token.clone(),
            max_output_derivative_order: cs.max_output_derivative_order,
            can_interpolate_inputs: false,
            model_identifier: cs.model_identifier.clone(),
            description: Description::Fmi3(Box::new(description)),
            warnings: warnings.iter().map(fmi3::Breach::brief).collect(),
        })
    }
}

/// One imported FMU, shared by all its instances.
pub struct Fmu {
    /// The `.fmu` archive it was read from.
    pub path: PathBuf,
    /// The standard it implements.
    pub standard: Standard,
    /// Its checked model description.
    pub description: Description,
    /// Its variables, in description order.
    pub variables: Vec<Declaration>,
    by_name: HashMap<String, usize>,
    /// Its default experiment (empty if it gives none).
    pub default_experiment: DefaultExperiment,
    /// The token an instance is created with: FMI 2.0's guid, FMI 3.0's instantiationToken.
    pub token: String,
    /// Its `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// Whether it `canInterpolateInputs` (FMI 2.0; FMI 3.0 has no input derivatives).
    pub can_interpolate_inputs: bool,
    /// Its Co-Simulation model identifier, the binary's name.
    pub model_identifier: String,
    /// The rules of its standard its description breaks that the master does not act on, each
    /// in brief: the rule, its section, its cases.
    pub warnings: Vec<String>,
    /// What messages call it: the path the user gave, or its place in a system archive.
    pub shown: String,
    binary: PathBuf,
    library: OnceLock<Loaded>,
    // Declared last so it is removed after the library is closed.
    dir: Unpacked,
}

impl Fmu {
    /// Unpacks and checks an FMU without running any of its code.
    pub fn read(path: &Path, conformance: Conformance) -> Result<Fmu> {
        Fmu::read_as(path, &path.display().to_string(), conformance)
    }

    /// [`Fmu::read`] of an FMU that messages call `shown` (`system.ssp:resources/X.fmu` for one
    /// unpacked from a system, rather than its temporary path).
    pub fn read_as(path: &Path, shown: &str, conformance: Conformance) -> Result<Fmu> {
        let dir = unpack(path, Limits::default()).map_err(|e| Error::Fmu(format!("{shown}: {e}")))?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = crate::ssp::read_bounded(&md_path, MAX_MODEL_DESCRIPTION_BYTES)
            .map_err(|e| Error::Fmu(format!("{shown} has no readable modelDescription.xml: {e}")))?;
        let refused = |e: String| Error::Fmu(format!("{shown}: modelDescription.xml is refused: {e}"));
        let version = model_description::fmi_version(&xml).map_err(|e| refused(e.to_string()))?;
        let read = if version.starts_with("3.") {
            Read::fmi3(&xml, conformance, shown)
        } else {
            Read::fmi2(&xml, conformance, shown)
        }
        .map_err(|e| e.map_or_else(|e| e, refused))?;
        let (platform, id) = (read.standard.platform(), &read.model_identifier);
        let binary = dir.path().join("binaries").join(platform).join(format!("{id}.so"));
        if !std::fs::symlink_metadata(&binary).is_ok_and(|m| m.is_file()) {
            return Err(Error::Fmu(format!("{shown}: no binaries/{platform}/{id}.so")));
        }
        Ok(Fmu {
            path: path.to_path_buf(),
            standard: read.standard,
            by_name: names(&read.variables),
            variables: read.variables,
            default_experiment: read.default_experiment,
            token: read.token,
            max_output_derivative_order: read.max_output_derivative_order,
            can_interpolate_inputs: read.can_interpolate_inputs,
            description: read.description,
            model_identifier: read.model_identifier,
            warnings: read.warnings,
            shown: shown.to_string(),
            binary,
            library: OnceLock::new(),
            dir,
        })
    }

    /// Loads the FMU's binary (runs its code: library constructors) and checks what it reports.
    pub fn load(&self) -> Result<()> {
        if self.library.get().is_some() {
            return Ok(());
        }
        let loaded = match self.standard {
            Standard::Fmi2 => {
                let library = Library::open(&self.binary).within(|| &self.shown)?;
                let (version, platform) = (library.version(), library.types_platform());
                if version != "2.0" || platform != "default" {
                    return Err(Error::Fmu(format!(
                        "{}: binary reports FMI version '{version}' and platform '{platform}', expected 2.0 and default",
                        self.shown
                    )));
                }
                Loaded::Fmi2(Arc::new(library))
            }
            Standard::Fmi3 => {
                let library = fmi3_import::Library::open(&self.binary).within(|| &self.shown)?;
                let version = library.version();
                if !version.starts_with("3.") {
                    return Err(Error::Fmu(format!(
                        "{}: binary reports FMI version '{version}', expected 3.0",
                        self.shown
                    )));
                }
                Loaded::Fmi3(Arc::new(library))
            }
        };
        let _ = self.library.set(loaded);
        Ok(())
    }

    /// [`Fmu::read`], then [`Fmu::load`].
    pub fn open(path: &Path, conformance: Conformance) -> Result<Fmu> {
        let fmu = Fmu::read(path, conformance)?;
        fmu.load()?;
        Ok(fmu)
    }

    /// Its warnings as one line for a person (none if there are none), naming the file and, per
    /// rule broken, the rule, its section and how many cases there are, with the first few.
    pub fn warning_lines(&self) -> Vec<String> {
        if self.warnings.is_empty() {
            return Vec::new();
        }
        let file = &self.shown;
        let n = self.warnings.len();
        vec![format!(
            "{file} runs, although its modelDescription.xml breaks {n} rule{} of {} that the master does not act \
             on (--strict refuses it): {}",
            if n == 1 { "" } else { "s" },
            self.standard.name(),
            self.warnings.join(" | ")
        )]
    }

    /// `file://` URI of the unpacked `resources/` folder, as fmi2Instantiate expects.
    pub fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.dir.path().display())
    }

    /// An instance called `name` (fmi2Instantiate, fmi3InstantiateCoSimulation); the binary
    /// must be loaded.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance> {
        Ok(match self.library.get() {
            None => return Err(Error::Fmu(format!("{}: its binary is not loaded", self.shown))),
            Some(Loaded::Fmi2(library)) => Instance::Fmi2(fmi2_import::Instance::new(
                library.clone(),
                name,
                &self.token,
                &self.resource_uri(),
                logging_on,
            )?),
            Some(Loaded::Fmi3(library)) => {
                // FMI 3.0 section 2.3.1: the resources folder's path with a trailing separator,
                // or NULL (here "") when the FMU has none.
                let resources = self.dir.path().join("resources");
                let path = if resources.is_dir() { format!("{}/", resources.display()) } else { String::new() };
                let instance = fmi3_import::Instance::new(library.clone(), name, &self.token, &path, logging_on)?;
                Instance::Fmi3 { instance, start: 0.0, stop: None }
            }
        })
    }

    /// Its variable `name`, or an error naming the FMU.
    pub fn variable(&self, name: &str) -> Result<&Declaration> {
        self.by_name
            .get(name)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| Error::Setting(format!("{} has no variable '{name}'", self.model_identifier)))
    }

    /// Its variable `name`, or the element of an array that `name[i]` or `name[i,j]` names (from
    /// 1, as traces name them), or an error naming the FMU.
    pub fn variable_or_element(&self, name: &str) -> Result<std::borrow::Cow<'_, Declaration>> {
        if let Ok(v) = self.variable(name) {
            return Ok(std::borrow::Cow::Borrowed(v));
        }
        let element = name.strip_suffix(']').and_then(|n| n.split_once('[')).and_then(|(array, indices)| {
            let indices: Option<Vec<u64>> = indices.split(',').map(|i| i.trim().parse().ok()).collect();
            Some((self.variable(array).ok().filter(|v| v.is_array())?, indices?))
        });
        match element {
            Some((array, indices)) => array
                .element_at(&indices)
                .map(std::borrow::Cow::Owned)
                .map_err(|e| Error::Setting(format!("{}: {e}", self.model_identifier))),
            None => self.variable(name).map(std::borrow::Cow::Borrowed),
        }
    }

    /// The name of the variable of type `t` with value reference `vr` (the first of FMI 2.0
    /// aliases), if there is one.
    pub fn name_of(&self, vr: u32, t: Type) -> Option<&str> {
        self.variables
            .iter()
            .find(|v| v.value_reference == vr && v.r#type.reference_space() == t.reference_space())
            .map(|v| v.name.as_str())
    }
}

/// Each variable's index by its name.
fn names(variables: &[Declaration]) -> HashMap<String, usize> {
    variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect()
}
