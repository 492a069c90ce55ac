//! What a container FMU carries to run an SSP system inside each step of its host: the system
//! itself, packed whole ([`SYSTEM`] under `resources/`), and this description of it
//! ([`DESCRIPTION`]): the container's variables, each standing for one variable of one component,
//! the inner step, and how the master couples the components. `lisa-acq container` makes it from
//! the loaded system ([`Description::of_system`]) and writes it with the FMI 2.0 or FMI 3.0
//! model description it implies ([`Description::model_description`]); the container's binary
//! reads it back when instantiated ([`Description::read`]), so one binary serves every system.
//!
//! The interface: every component output is an output named `<component>.<variable>`, every
//! component input that no connection sets is an input, and every parameter is a parameter, with
//! the causality, variability, type, start (the system's binding, else the FMU's start), bounds
//! and description of the component's variable. Beside them, for each arm of an acquisition
//! system found by its components' names (`acquisition-timeline`), what a mission simulator
//! watches: the time of each phase of the arm's timeline, `arm<i><j>.<phase>` (-1 until it
//! happens), and `arm<i><j>.link_state`, the furthest phase reached ([`WatchedArm`]). What the
//! export layer cannot carry as one of
//! FMI 2.0's types (arrays, Binary, 64-bit and unsigned 32-bit integers, Float32 inputs and
//! parameters, structural parameters) is left out and listed in [`Made::left_out`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use acquisition_timeline::Phase;
use fmu_export_core::{BaseType, Causality, Fmi3Role, Initial, Interface, Variability, VariableInfo};
use master::{Coupling, Declaration, Standard, System, Type, Value};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt::Write as _;
use std::io::Read as _;
use std::path::Path;

/// The description's file under the container's `resources/`.
pub const DESCRIPTION: &str = "container.json";
/// The system's archive under the container's `resources/`.
pub const SYSTEM: &str = "system.ssp";
/// The layout version of [`DESCRIPTION`]; a container reads only its own.
const FORMAT: u32 = 2;
/// The largest description read, in bytes: a system of 10 000 variables takes about 4 MB.
const MAX_DESCRIPTION_BYTES: u64 = 64 << 20;
/// The log categories of every container, those the export layer logs in.
pub const LOG_CATEGORIES: [&str; 3] = ["logStatusError", "logStatusWarning", "logCalls"];

/// Why a description could not be made or read.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The description, or what it was asked to be made of, is not one a container can run.
    #[error("{0}")]
    Invalid(String),
    /// The system could not be read.
    #[error(transparent)]
    Master(#[from] master::Error),
    /// A file could not be read.
    #[error("{context}: {io}")]
    Io {
        /// What was being done, with the path.
        context: String,
        /// The operating system's error.
        io: std::io::Error,
    },
}

/// A start value, of the type the container gives the variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Start {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
}

impl Start {
    /// The value as the master passes it.
    pub fn value(&self) -> Value {
        match self {
            Start::Real(x) => Value::Real(*x),
            Start::Integer(x) => Value::Integer(*x),
            Start::Boolean(b) => Value::Boolean(*b),
            Start::String(s) => Value::String(s.clone()),
        }
    }

    fn base_type(&self) -> BaseType {
        match self {
            Start::Real(_) => BaseType::Real,
            Start::Integer(_) => BaseType::Integer,
            Start::Boolean(_) => BaseType::Boolean,
            Start::String(_) => BaseType::String,
        }
    }
}

/// One variable of the container and the component variable it stands for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exposed {
    /// What the export layer knows of it; its name is `<component>.<variable>`, or the system
    /// connector's.
    pub info: VariableInfo,
    /// Its start value (parameters and inputs).
    pub start: Option<Start>,
    /// The component variables it stands for: one, or every one a system connector sets.
    pub targets: Vec<Target>,
    /// The component variable's description, if it has one.
    pub description: Option<String>,
    /// Its unit (a Real's), one of [`Description::units`].
    pub unit: Option<String>,
    /// Its display unit, one of its unit's.
    pub display_unit: Option<String>,
    /// What of an arm's timeline it shows, for an output of [`Description::arms`] (then
    /// `targets` is empty).
    pub derived: Option<Derived>,
}

/// An arm whose timeline a container follows inside, at every inner step, as `lisa-acq run`
/// does: SC `scanner` scans, SC `waiter` waits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct WatchedArm {
    /// SC i.
    pub scanner: u8,
    /// SC j.
    pub waiter: u8,
}

impl WatchedArm {
    /// `arm<i><j>`, the prefix of its outputs' names.
    pub fn name(&self) -> String {
        format!("arm{}{}", self.scanner, self.waiter)
    }
}

/// A container output that shows an arm's timeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Derived {
    /// Its arm, an index into [`Description::arms`].
    pub arm: u32,
    /// What of the arm's timeline.
    pub shows: Shows,
}

/// What of an arm's timeline an output shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Shows {
    /// The time of a phase [s], -1 until it happens.
    Time(Phase),
    /// [`acquisition_timeline::Timeline::link_state`].
    LinkState,
}

/// A component variable a container variable stands for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// The component, as the system names it.
    pub component: String,
    /// The component's variable.
    pub variable: String,
}

impl Target {
    /// `component.variable`, as the master names it in the system.
    pub fn path(&self) -> String {
        format!("{}.{}", self.component, self.variable)
    }
}

/// A unit one of the container's variables has, as its component defines it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitDefinition {
    /// Its name.
    pub name: String,
    /// Its SI exponents (kg, m, s, A, K, mol, cd, rad), factor and offset, if defined.
    pub base: Option<([i32; 8], f64, f64)>,
    /// Its display units: name, factor and offset (FMI 3.0's inverse ones are left out).
    pub display: Vec<(String, f64, f64)>,
}

impl UnitDefinition {
    fn of(u: &model_description::Unit) -> UnitDefinition {
        UnitDefinition {
            name: u.name.clone(),
            base: u.base_unit.as_ref().map(|b| ([b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad], b.factor, b.offset)),
            display: u
                .display_units
                .iter()
                .filter(|d| !d.inverse)
                .map(|d| (d.name.clone(), d.factor, d.offset))
                .collect(),
        }
    }

    fn xml(&self) -> String {
        let esc = |t: &str| quick_xml::escape::escape(t).into_owned();
        let mut x = format!("    <Unit name=\"{}\">", esc(&self.name));
        if let Some((e, factor, offset)) = &self.base {
            x.push_str("<BaseUnit");
            for (name, k) in ["kg", "m", "s", "A", "K", "mol", "cd", "rad"].iter().zip(e) {
                if *k != 0 {
                    let _ = write!(x, " {name}=\"{k}\"");
                }
            }
            if *factor != 1.0 {
                let _ = write!(x, " factor=\"{factor:?}\"");
            }
            if *offset != 0.0 {
                let _ = write!(x, " offset=\"{offset:?}\"");
            }
            x.push_str("/>");
        }
        for (name, factor, offset) in &self.display {
            let _ = write!(x, "<DisplayUnit name=\"{}\"", esc(name));
            if *factor != 1.0 {
                let _ = write!(x, " factor=\"{factor:?}\"");
            }
            if *offset != 0.0 {
                let _ = write!(x, " offset=\"{offset:?}\"");
            }
            x.push_str("/>");
        }
        x.push_str("</Unit>\n");
        x
    }
}

/// Everything a container knows of the system it runs beyond the system file itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Description {
    /// Layout version.
    pub format: u32,
    /// The container's model identifier (its binary's name).
    pub model_identifier: String,
    /// Its GUID (FMI 2.0) and instantiation token (FMI 3.0): a digest of everything else here.
    pub guid: String,
    /// The system's name.
    pub system: String,
    /// The inner communication step [s], the system's: no inner step is longer.
    pub step: f64,
    /// How the master couples the components, as `lisa-acq simulate` would.
    pub coupling: Coupling,
    /// The system's default experiment: start, stop time [s].
    pub start_time: f64,
    /// The stop time [s], if the system gives one.
    pub stop_time: Option<f64>,
    /// Every component can get, set and serialize its FMU state, so the container can too.
    pub can_serialize_state: bool,
    /// The container's variables, by value reference.
    pub variables: Vec<Exposed>,
    /// The units of its variables.
    pub units: Vec<UnitDefinition>,
    /// The arms whose timelines its outputs show.
    pub arms: Vec<WatchedArm>,
}

/// A description made from a system, and what of the system it leaves out.
pub struct Made {
    /// The description.
    pub description: Description,
    /// The component variables not exposed, each with why.
    pub left_out: Vec<String>,
}

/// The container's type for a component variable of type `t` and causality `c`, if it has one.
fn exposed_type(t: Type, c: Causality) -> Option<BaseType> {
    Some(match t {
        Type::Float64 => BaseType::Real,
        // Every Float32 is a Float64, not the other way round: only what the container reads.
        Type::Float32 if c == Causality::Output => BaseType::Real,
        Type::Int8 | Type::UInt8 | Type::Int16 | Type::UInt16 | Type::Int32 | Type::Enumeration32 => BaseType::Integer,
        Type::Boolean => BaseType::Boolean,
        Type::String => BaseType::String,
        _ => return None,
    })
}

/// The start of a variable of the container's type `t`, from the system's value.
fn start_of(t: BaseType, value: Option<Value>) -> Option<Start> {
    Some(match (t, value) {
        (BaseType::Real, Some(v)) => Start::Real(v.number()?),
        (BaseType::Real, None) => Start::Real(0.0),
        (BaseType::Integer | BaseType::Enumeration, Some(v)) => {
            Start::Integer(v.number().filter(|x| x.fract() == 0.0 && x.abs() <= i32::MAX as f64)? as i32)
        }
        (BaseType::Integer | BaseType::Enumeration, None) => Start::Integer(0),
        (BaseType::Boolean, Some(Value::Boolean(b))) => Start::Boolean(b),
        (BaseType::Boolean, None) => Start::Boolean(false),
        (BaseType::String, Some(Value::String(s))) => Start::String(s),
        (BaseType::String, None) => Start::String(String::new()),
        _ => return None,
    })
}

/// What a component variable's model description says of it beyond its declaration: its
/// description, its unit with the unit's definition, and its display unit.
struct Said<'a> {
    description: Option<String>,
    unit: Option<(String, Option<&'a model_description::Unit>)>,
    display_unit: Option<String>,
}

fn said<'a>(fmu: &'a master::Fmu, name: &str) -> Said<'a> {
    let (description, unit, display_unit, units) = match &fmu.description {
        master::fmu::Description::Fmi2(md) => {
            let v = md.variable(name);
            let units = md.unit_definitions.as_ref().map_or(&[][..], |u| &u.units[..]);
            (
                v.and_then(|v| v.description.clone()),
                v.and_then(|v| v.unit()).map(str::to_string),
                v.and_then(|v| v.real.as_ref()).and_then(|r| r.display_unit.clone()),
                units,
            )
        }
        master::fmu::Description::Fmi3(md) => {
            let v = md.variables.iter().find(|v| v.name == name);
            (
                v.and_then(|v| v.description.clone()),
                v.and_then(|v| v.unit.clone()),
                v.and_then(|v| v.display_unit.clone()),
                &md.unit_definitions[..],
            )
        }
    };
    let unit = unit.map(|u| {
        let defined = units.iter().find(|d| d.name == u);
        (u, defined)
    });
    Said { description, unit, display_unit }
}

impl Description {
    /// The description of a container of `system`, stepped inside by `step` [s] with `coupling`.
    pub fn of_system(system: &System, model_identifier: &str, step: f64, coupling: Coupling) -> Result<Made, Error> {
        if !is_c_identifier(model_identifier) {
            return Err(Error::Invalid(format!(
                "model identifier '{}' is not a C identifier (letters, digits and _, not starting with a digit)",
                model_identifier.chars().take(64).collect::<String>()
            )));
        }
        if !(step > 0.0 && step.is_finite()) {
            return Err(Error::Invalid(format!("step {step} s is not a positive finite time")));
        }
        let connected: HashSet<(usize, Type, u32)> = system
            .connections
            .iter()
            .map(|c| (c.to.component, c.to.base_type.reference_space(), c.to.value_reference))
            .collect();
        let (mut variables, mut left_out, mut units) = (Vec::new(), Vec::new(), Vec::new());
        // Where the system declares connectors of a kind, those are the container's variables
        // of that kind; of the other kinds, every component's.
        let declared = |k: Causality| system.boundary.iter().any(|b| b.causality == k);
        for (ci, c) in system.components.iter().enumerate() {
            // One container variable per component variable: an alias (one value reference and
            // type under another name) would be a second name for the same value.
            let mut seen = HashSet::new();
            for d in &c.fmu.variables {
                let exposed = match d.causality {
                    Causality::Output | Causality::Parameter => !declared(d.causality),
                    Causality::Input => {
                        !declared(Causality::Input)
                            && !connected.contains(&(ci, d.r#type.reference_space(), d.value_reference))
                    }
                    _ => false,
                };
                if !exposed || !seen.insert((d.r#type.reference_space(), d.value_reference)) {
                    continue;
                }
                let path = format!("{}.{}", c.name, d.name);
                let vr = variables.len() as u32;
                match exposed_as(system, &path, &[(ci, d)], vr, &mut units)? {
                    Ok(x) => variables.push(x),
                    Err(why) => left_out.push(format!("{path}: {why}")),
                }
            }
        }
        for b in &system.boundary {
            let targets: Vec<(usize, &Declaration)> = b
                .variables
                .iter()
                .filter_map(|v| {
                    let fmu = &system.components[v.component].fmu;
                    let name = fmu.name_of(v.value_reference, v.base_type)?;
                    Some((v.component, fmu.variable(name).ok()?))
                })
                .collect();
            if targets.is_empty() {
                left_out.push(format!("system connector {}: joined to no component", b.name));
                continue;
            }
            let vr = variables.len() as u32;
            match exposed_as(system, &b.name, &targets, vr, &mut units)? {
                Ok(x) => variables.push(x),
                Err(why) => left_out.push(format!("system connector {}: {why}", b.name)),
            }
        }
        let arms = if declared(Causality::Output) {
            Vec::new()
        } else {
            arms_of(system, &mut variables, &mut units, &mut left_out)
        };
        let mut description = Description {
            format: FORMAT,
            model_identifier: model_identifier.to_string(),
            guid: String::new(),
            system: system.name.clone(),
            step,
            coupling,
            start_time: system.start_time,
            stop_time: system.stop_time,
            can_serialize_state: system.components.iter().all(|c| c.fmu.description.can_serialize_state()),
            variables,
            units,
            arms,
        };
        description.guid = description.digest();
        description.check()?;
        Ok(Made { description, left_out })
    }

    /// A digest of the description but its GUID, as a GUID: a container of another system, or
    /// of the same one with other variables, has another.
    fn digest(&self) -> String {
        use sha2::Digest as _;
        let unsigned = Description { guid: String::new(), ..self.clone() };
        let json = serde_json::to_vec(&unsigned).expect("a description serializes");
        let h: Vec<String> = sha2::Sha256::digest(&json)[..16].iter().map(|b| format!("{b:02x}")).collect();
        let h = h.concat();
        format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
    }

    /// The description in `resources`, checked before any of it is used.
    pub fn read(resources: &Path) -> Result<Description, Error> {
        let path = resources.join(DESCRIPTION);
        let io = |io| Error::Io { context: format!("cannot read {}", path.display()), io };
        let mut text = Vec::new();
        std::fs::File::open(&path).map_err(io)?.take(MAX_DESCRIPTION_BYTES + 1).read_to_end(&mut text).map_err(io)?;
        if text.len() as u64 > MAX_DESCRIPTION_BYTES {
            return Err(Error::Invalid(format!("{} is larger than {MAX_DESCRIPTION_BYTES} bytes", path.display())));
        }
        let d: Description = serde_json::from_slice(&text)
            .map_err(|e| Error::Invalid(format!("{} is not a container description: {e}", path.display())))?;
        d.check().map_err(|e| Error::Invalid(format!("{}: {e}", path.display())))?;
        Ok(d)
    }

    /// The description as [`Description::read`] reads it.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a description serializes")
    }

    /// What a description must satisfy to be run: its layout, its digest, dense value
    /// references, unique names each standing for a component variable (an output for one), and starts
    /// of the variables' types within their bounds.
    fn check(&self) -> Result<(), Error> {
        let bad = |why: String| Err(Error::Invalid(why));
        if self.format != FORMAT {
            return bad(format!("format {} is not this container's {FORMAT}", self.format));
        }
        if !is_c_identifier(&self.model_identifier) {
            return bad("the model identifier is not a C identifier".into());
        }
        if !(self.step > 0.0 && self.step.is_finite() && self.start_time.is_finite()) {
            return bad("the step or the start time is not a finite time (the step positive)".into());
        }
        if self.guid != self.digest() {
            return bad(
                "its GUID is not the digest of its contents (edited, damaged, or written by another build of lisa-acq \
                 than this container's binary)"
                    .into(),
            );
        }
        let mut names = HashSet::new();
        for (i, v) in self.variables.iter().enumerate() {
            let name = &v.info.name;
            if v.info.value_reference as usize != i {
                return bad(format!("variable {i} has value reference {}", v.info.value_reference));
            }
            if !names.insert(name.clone()) {
                return bad(format!("variable {i}: its name is used twice"));
            }
            match v.derived {
                Some(d) => {
                    let shown = matches!(
                        (d.shows, v.info.base_type),
                        (Shows::Time(_), BaseType::Real) | (Shows::LinkState, BaseType::Integer)
                    );
                    if !(v.targets.is_empty() && v.info.causality == Causality::Output && shown)
                        || d.arm as usize >= self.arms.len()
                    {
                        return bad(format!("variable {i}: it shows an arm's timeline but is not one of its outputs"));
                    }
                }
                None if v.targets.is_empty() || (v.info.causality == Causality::Output && v.targets.len() != 1) => {
                    return bad(format!("variable {i}: it stands for no component variable, or an output for several"));
                }
                None => {}
            }
            if let Some(u) = &v.unit {
                let Some(defined) = self.units.iter().find(|d| d.name == *u) else {
                    return bad(format!("variable {i}: its unit is not one of the description's"));
                };
                if v.display_unit.as_ref().is_some_and(|d| !defined.display.iter().any(|x| x.0 == *d)) {
                    return bad(format!("variable {i}: its display unit is not one of its unit's"));
                }
            }
            if v.info.fmi3 != Fmi3Role::Same || v.info.base_type == BaseType::Enumeration {
                return bad(format!("variable {i}: only FMI 2.0's Real, Integer, Boolean and String are exposed"));
            }
            let needs_start = v.info.causality != Causality::Output;
            match &v.start {
                Some(s) if needs_start && s.base_type() == v.info.base_type => {
                    let x = match s {
                        Start::Real(x) => Some(*x),
                        Start::Integer(x) => Some(*x as f64),
                        _ => None,
                    };
                    if x.is_some_and(|x| !(x >= v.info.min && x <= v.info.max)) {
                        return bad(format!("variable {i}: its start lies outside its bounds"));
                    }
                }
                None if !needs_start => {}
                _ => return bad(format!("variable {i}: its start is missing, not allowed or of another type")),
            }
        }
        Ok(())
    }

    /// What the export layer knows of the container.
    pub fn interface(&self) -> Interface {
        Interface {
            model_identifier: Cow::Owned(self.model_identifier.clone()),
            guid: Cow::Owned(self.guid.clone()),
            table: Cow::Owned(self.variables.iter().map(|v| v.info.clone()).collect()),
            log_categories: Cow::Owned(LOG_CATEGORIES.iter().map(|c| Cow::Borrowed(*c)).collect()),
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
        }
    }

    /// The container's `modelDescription.xml` in `standard`, with `platform` (the element that
    /// says where its binary loads, or nothing) in the tool's annotation.
    pub fn model_description(&self, standard: Standard, platform: &str) -> String {
        let esc = |t: &str| quick_xml::escape::escape(t).into_owned();
        let id = esc(&self.model_identifier);
        let state = self.can_serialize_state;
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let what = format!(
            "The SSP system '{}' run inside each step of its host by lisa-acq's master, at its own step of {} s",
            self.system, self.step
        );
        let tool = format!("lisa-acq {} container", env!("CARGO_PKG_VERSION"));
        let _ = match standard {
            Standard::Fmi2 => writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{}\" description=\"{}\" \
                 generationTool=\"{tool}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n  \
                 <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
                 canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
                 canGetAndSetFMUstate=\"{state}\" canSerializeFMUstate=\"{state}\"/>",
                self.guid,
                esc(&what)
            ),
            Standard::Fmi3 => writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" instantiationToken=\"{}\" \
                 description=\"{}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">\n  \
                 <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canGetAndSetFMUState=\"{state}\" canSerializeFMUState=\"{state}\" hasEventMode=\"false\" \
                 providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" \
                 maxOutputDerivativeOrder=\"0\"/>",
                self.guid,
                esc(&what)
            ),
        };
        if !self.units.is_empty() {
            x.push_str("  <UnitDefinitions>\n");
            for u in &self.units {
                x.push_str(&u.xml());
            }
            x.push_str("  </UnitDefinitions>\n");
        }
        x.push_str("  <LogCategories>\n");
        for c in LOG_CATEGORIES {
            let _ = writeln!(x, "    <Category name=\"{c}\"/>");
        }
        x.push_str("  </LogCategories>\n");
        let mut experiment = format!("  <DefaultExperiment startTime=\"{:?}\"", self.start_time);
        if let Some(stop) = self.stop_time {
            let _ = write!(experiment, " stopTime=\"{stop:?}\"");
        }
        let _ = writeln!(x, "{experiment} stepSize=\"{:?}\"/>", self.step);
        if standard == Standard::Fmi2 && !platform.is_empty() {
            let _ = writeln!(
                x,
                "  <VendorAnnotations>\n    <Tool name=\"lisa-acq\">\n      {platform}\n    </Tool>\n  </VendorAnnotations>"
            );
        }
        x.push_str("  <ModelVariables>\n");
        if standard == Standard::Fmi3 {
            let _ = writeln!(
                x,
                "    <Float64 name=\"time\" valueReference=\"{}\" causality=\"independent\" variability=\"continuous\"/>",
                self.variables.len()
            );
        }
        for v in &self.variables {
            x.push_str(&variable_xml(v, standard));
        }
        x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
        let outputs: Vec<&Exposed> = self.variables.iter().filter(|v| v.info.causality == Causality::Output).collect();
        match standard {
            Standard::Fmi2 => {
                // FMI 2.0 numbers the variables from 1 in ModelStructure.
                for list in ["Outputs", "InitialUnknowns"] {
                    if !outputs.is_empty() {
                        let _ = writeln!(x, "    <{list}>");
                        for v in &outputs {
                            let _ = writeln!(x, "      <Unknown index=\"{}\"/>", v.info.value_reference + 1);
                        }
                        let _ = writeln!(x, "    </{list}>");
                    }
                }
            }
            Standard::Fmi3 => {
                for list in ["Output", "InitialUnknown"] {
                    for v in &outputs {
                        let _ = writeln!(x, "    <{list} valueReference=\"{}\"/>", v.info.value_reference);
                    }
                }
            }
        }
        x.push_str("  </ModelStructure>\n");
        if standard == Standard::Fmi3 && !platform.is_empty() {
            let _ = writeln!(
                x,
                "  <Annotations>\n    <Annotation type=\"lisa-acq\">{platform}</Annotation>\n  </Annotations>"
            );
        }
        x.push_str("</fmiModelDescription>\n");
        x
    }
}

/// The container's variable `name`, value reference `vr`, standing for the component variables
/// `targets` (one, or every one a system connector sets; the first gives the declaration), with
/// the unit it has added to `units`; or why there is none.
fn exposed_as(
    system: &System,
    name: &str,
    targets: &[(usize, &Declaration)],
    vr: u32,
    units: &mut Vec<UnitDefinition>,
) -> Result<Result<Exposed, String>, Error> {
    let (ci, d) = targets[0];
    let info = match expose(name, d, vr) {
        Ok(info) => info,
        Err(why) => return Ok(Err(why)),
    };
    for &(_, other) in &targets[1..] {
        if exposed_type(other.r#type, other.causality) != Some(info.base_type) {
            return Ok(Err(format!("sets variables of types {} and {}", d.r#type.name(), other.r#type.name())));
        }
    }
    let fmu = &system.components[ci].fmu;
    let said = said(fmu, &d.name);
    let (unit, display_unit) = match said.unit.filter(|_| info.base_type == BaseType::Real) {
        Some((unit, definition)) => {
            let definition = definition.map(UnitDefinition::of).unwrap_or_else(|| UnitDefinition {
                name: unit.clone(),
                base: None,
                display: Vec::new(),
            });
            let display = said.display_unit.filter(|d| definition.display.iter().any(|x| x.0 == *d));
            if !units.iter().any(|u| u.name == unit) {
                units.push(definition);
            }
            (Some(unit), display)
        }
        None => (None, None),
    };
    let path = format!("{}.{}", system.components[ci].name, d.name);
    let start = match d.causality {
        Causality::Output => None,
        _ => Some(
            start_of(info.base_type, system.parameter(&path)?)
                .ok_or_else(|| Error::Invalid(format!("{path}: its start value is not a {}", info.base_type)))?,
        ),
    };
    let targets = targets
        .iter()
        .map(|&(c, v)| Target { component: system.components[c].name.clone(), variable: v.name.clone() })
        .collect();
    Ok(Ok(Exposed { info, start, targets, description: said.description, unit, display_unit, derived: None }))
}

/// The arms of `system` whose timelines a container can follow, each with its outputs added to
/// `variables` (and the second to `units`); where the system's names say there is an arm but
/// it lacks what its timeline is read from, or its outputs' names are taken, why, in
/// `left_out`.
fn arms_of(
    system: &System,
    variables: &mut Vec<Exposed>,
    units: &mut Vec<UnitDefinition>,
    left_out: &mut Vec<String>,
) -> Vec<WatchedArm> {
    let scanners = match acquisition_timeline::scanners(system) {
        Ok(s) => s,
        Err(e) => {
            left_out.push(format!("the arms' timelines: {e}"));
            return Vec::new();
        }
    };
    let mut arms = Vec::new();
    for (scanner, waiter) in scanners {
        let arm = WatchedArm { scanner, waiter };
        let (i, j, name) = (scanner, waiter, arm.name());
        let readable = acquisition_timeline::Watch::of(system, i, j)
            .and_then(|_| acquisition_timeline::light_time(system, &acquisition_timeline::naming::link(i, j)));
        if let Err(e) = readable {
            left_out.push(format!("the timeline of {name}: {e}"));
            continue;
        }
        let output = |suffix: &str, base_type, (min, max), vr| VariableInfo {
            name: Cow::Owned(format!("{name}.{suffix}")),
            value_reference: vr,
            base_type,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            min,
            max,
            fmi3: Fmi3Role::Same,
        };
        let derived = |shows| Some(Derived { arm: arms.len() as u32, shows });
        let mut shown: Vec<Exposed> = Phase::ALL
            .iter()
            .map(|&p| Exposed {
                info: output(p.name(), BaseType::Real, (-1.0, f64::INFINITY), 0),
                start: None,
                targets: Vec::new(),
                description: Some(format!("When SC{i}'s scan of SC{j} reached '{}' [s]; -1 until then", p.said())),
                unit: Some("s".into()),
                display_unit: None,
                derived: derived(Shows::Time(p)),
            })
            .collect();
        let states: Vec<String> =
            Phase::ALL.iter().enumerate().map(|(k, p)| format!("{} {}", k + 1, p.said())).collect();
        shown.push(Exposed {
            info: output("link_state", BaseType::Integer, (0.0, Phase::ALL.len() as f64), 0),
            start: None,
            targets: Vec::new(),
            description: Some(format!(
                "The furthest phase SC{i}'s scan of SC{j} reached: 0 searching, {}",
                states.join(", ")
            )),
            unit: None,
            display_unit: None,
            derived: derived(Shows::LinkState),
        });
        if shown.iter().any(|x| variables.iter().any(|v| v.info.name == x.info.name)) {
            left_out.push(format!("the timeline of {name}: a component variable has the name of one of its outputs"));
            continue;
        }
        for mut x in shown {
            x.info.value_reference = variables.len() as u32;
            variables.push(x);
        }
        if !units.iter().any(|u| u.name == "s") {
            units.push(UnitDefinition {
                name: "s".into(),
                base: Some(([0, 0, 1, 0, 0, 0, 0, 0], 1.0, 0.0)),
                display: Vec::new(),
            });
        }
        arms.push(arm);
    }
    arms
}

/// The container's variable of the component variable `d` at `path`, with value reference
/// `vr`, or why it has none.
fn expose(path: &str, d: &Declaration, vr: u32) -> Result<VariableInfo, String> {
    if d.is_array() || d.element.is_some() {
        return Err("an array, which the container does not expose".into());
    }
    if d.structural {
        return Err("a structural parameter, fixed at its start value".into());
    }
    let base_type = exposed_type(d.r#type, d.causality).ok_or_else(|| {
        format!("a {} {:?}, which FMI 2.0's types cannot carry exactly", d.r#type.name(), d.causality)
    })?;
    let initial = match d.causality {
        Causality::Output => Some(Initial::Calculated),
        Causality::Parameter => Some(Initial::Exact),
        _ => None,
    };
    // A Real output's variability is the component's; an Integer, Boolean or String is at most
    // discrete, which FMI 2.0 requires.
    let variability = match (base_type, d.variability) {
        (BaseType::Real, v) => v,
        (_, Variability::Continuous) => Variability::Discrete,
        (_, v) => v,
    };
    let (min, max) = match base_type {
        BaseType::Integer => {
            let (lo, hi) = integer_range(d.r#type);
            (d.range.0.max(lo), d.range.1.min(hi))
        }
        BaseType::Real => d.range,
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    };
    Ok(VariableInfo {
        name: Cow::Owned(path.to_string()),
        value_reference: vr,
        base_type,
        causality: d.causality,
        variability,
        initial,
        min,
        max,
        fmi3: Fmi3Role::Same,
    })
}

/// The values of an integer type the container carries as an FMI 2.0 Integer.
fn integer_range(t: Type) -> (f64, f64) {
    match t {
        Type::Int8 => (i8::MIN as f64, i8::MAX as f64),
        Type::UInt8 => (0.0, u8::MAX as f64),
        Type::Int16 => (i16::MIN as f64, i16::MAX as f64),
        Type::UInt16 => (0.0, u16::MAX as f64),
        _ => (i32::MIN as f64, i32::MAX as f64),
    }
}

/// One `<ScalarVariable>` (FMI 2.0) or typed variable element (FMI 3.0).
fn variable_xml(v: &Exposed, standard: Standard) -> String {
    let esc = |t: &str| quick_xml::escape::escape(t).into_owned();
    let i = &v.info;
    let causality = match i.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    };
    let variability = match i.variability {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    };
    let mut attributes = format!(
        "name=\"{}\" valueReference=\"{}\" causality=\"{causality}\" variability=\"{variability}\"",
        esc(&i.name),
        i.value_reference,
    );
    if let Some(initial) = i.initial {
        let initial = match initial {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        };
        let _ = write!(attributes, " initial=\"{initial}\"");
    }
    if let Some(d) = &v.description {
        let _ = write!(attributes, " description=\"{}\"", esc(d));
    }
    let mut typed = String::new();
    if let Some(u) = &v.unit {
        let _ = write!(typed, " unit=\"{}\"", esc(u));
    }
    if let Some(d) = &v.display_unit {
        let _ = write!(typed, " displayUnit=\"{}\"", esc(d));
    }
    if matches!(i.base_type, BaseType::Real | BaseType::Integer) {
        let bound = |x: f64| if i.base_type == BaseType::Integer { format!("{}", x as i64) } else { format!("{x:?}") };
        if i.min.is_finite() {
            let _ = write!(typed, " min=\"{}\"", bound(i.min));
        }
        if i.max.is_finite() {
            let _ = write!(typed, " max=\"{}\"", bound(i.max));
        }
    }
    let start = match &v.start {
        Some(Start::Real(x)) => Some(format!("{x:?}")),
        Some(Start::Integer(x)) => Some(x.to_string()),
        Some(Start::Boolean(b)) => Some(b.to_string()),
        Some(Start::String(s)) => Some(esc(s)),
        None => None,
    };
    match standard {
        Standard::Fmi2 => {
            let element = match i.base_type {
                BaseType::Real => "Real",
                BaseType::Integer | BaseType::Enumeration => "Integer",
                BaseType::Boolean => "Boolean",
                BaseType::String => "String",
            };
            if let Some(s) = start {
                let _ = write!(typed, " start=\"{s}\"");
            }
            format!("    <ScalarVariable {attributes}>\n      <{element}{typed}/>\n    </ScalarVariable>\n")
        }
        Standard::Fmi3 => {
            let element = match i.base_type {
                BaseType::Real => "Float64",
                BaseType::Integer | BaseType::Enumeration => "Int32",
                BaseType::Boolean => "Boolean",
                BaseType::String => "String",
            };
            match (i.base_type, start) {
                (BaseType::String, Some(s)) => {
                    format!("    <String {attributes}>\n      <Start value=\"{s}\"/>\n    </String>\n")
                }
                (_, Some(s)) => format!("    <{element} {attributes}{typed} start=\"{s}\"/>\n"),
                (_, None) => format!("    <{element} {attributes}{typed}/>\n"),
            }
        }
    }
}

/// Whether `s` can name a binary and its C functions.
fn is_c_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic() || f == '_') && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A description of two components' variables: a Real output with a unit and an Integer
    /// parameter.
    fn sample() -> Description {
        let info = |name: &str, vr, base_type, causality, variability, initial, (min, max)| VariableInfo {
            name: Cow::Owned(name.to_string()),
            value_reference: vr,
            base_type,
            causality,
            variability,
            initial,
            min,
            max,
            fmi3: Fmi3Role::Same,
        };
        let mut d = Description {
            format: FORMAT,
            model_identifier: "Pair".into(),
            guid: String::new(),
            system: "pair".into(),
            step: 0.0025,
            coupling: Coupling::default(),
            start_time: 0.0,
            stop_time: Some(10.0),
            can_serialize_state: true,
            variables: vec![
                Exposed {
                    info: info(
                        "a.y",
                        0,
                        BaseType::Real,
                        Causality::Output,
                        Variability::Continuous,
                        Some(Initial::Calculated),
                        (f64::NEG_INFINITY, f64::INFINITY),
                    ),
                    start: None,
                    targets: vec![Target { component: "a".into(), variable: "y".into() }],
                    description: Some("an angle & more".into()),
                    unit: Some("rad".into()),
                    display_unit: Some("urad".into()),
                    derived: None,
                },
                Exposed {
                    info: info(
                        "b.n",
                        1,
                        BaseType::Integer,
                        Causality::Parameter,
                        Variability::Fixed,
                        Some(Initial::Exact),
                        (1.0, 10.0),
                    ),
                    start: Some(Start::Integer(3)),
                    targets: vec![Target { component: "b".into(), variable: "n".into() }],
                    description: None,
                    unit: None,
                    display_unit: None,
                    derived: None,
                },
            ],
            units: vec![UnitDefinition {
                name: "rad".into(),
                base: Some(([0, 0, 0, 0, 0, 0, 0, 1], 1.0, 0.0)),
                display: vec![("urad".into(), 1e6, 0.0)],
            }],
            arms: Vec::new(),
        };
        d.guid = d.digest();
        d
    }

    fn written(d: &Description) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(DESCRIPTION), d.to_json()).unwrap();
        dir
    }

    #[test]
    fn a_description_reads_back_as_written() {
        let d = sample();
        assert_eq!(Description::read(written(&d).path()).unwrap(), d);
    }

    #[test]
    fn a_description_edited_or_inconsistent_is_refused_naming_why() {
        let mut edited = sample();
        edited.step = 0.25;
        let e = Description::read(written(&edited).path()).unwrap_err().to_string();
        assert!(e.contains("not the digest of its contents"), "{e}");
        let resealed = |change: &dyn Fn(&mut Description)| {
            let mut d = sample();
            change(&mut d);
            d.guid = d.digest();
            Description::read(written(&d).path()).unwrap_err().to_string()
        };
        assert!(resealed(&|d| d.variables[1].info.value_reference = 7).contains("value reference 7"));
        assert!(resealed(&|d| d.variables[1].start = Some(Start::Integer(11))).contains("outside its bounds"));
        assert!(resealed(&|d| d.variables[1].start = None).contains("start is missing"));
        assert!(resealed(&|d| d.units.clear()).contains("unit is not one of"));
        assert!(resealed(&|d| d.variables[0].info.name = "b.n".into()).contains("used twice"));
        assert!(resealed(&|d| d.format = FORMAT + 1).contains(&format!("format {}", FORMAT + 1)));
        let timeline = "shows an arm's timeline but is not one of its outputs";
        let shown = Derived { arm: 0, shows: Shows::Time(Phase::Established) };
        // An arm's output naming an arm the description does not follow.
        assert!(resealed(&|d| d.variables[0].derived = Some(shown)).contains(timeline));
        let arm = WatchedArm { scanner: 1, waiter: 2 };
        // Or standing for a component variable too, or of the wrong type for what it shows.
        assert!(resealed(&|d| (d.arms.push(arm), d.variables[0].derived = Some(shown)).1).contains(timeline));
        let state = Derived { arm: 0, shows: Shows::LinkState };
        let real_state = |d: &mut Description| {
            d.arms.push(arm);
            d.variables[0].targets.clear();
            d.variables[0].derived = Some(state);
        };
        assert!(resealed(&real_state).contains(timeline));
    }

    #[test]
    fn a_file_that_is_no_description_is_refused_naming_the_file_not_echoing_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(DESCRIPTION), "\u{1b}[31m not json").unwrap();
        let e = Description::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains(DESCRIPTION) && !e.contains('\u{1b}'), "{e}");
    }

    #[test]
    fn the_model_descriptions_keep_every_rule_of_both_standards() {
        let d = sample();
        let platform = "<Platform binaries=\"linux64\"/>";
        let md =
            model_description::ModelDescription::parse_checked(&d.model_description(Standard::Fmi2, platform)).unwrap();
        assert_eq!(md.guid, d.guid);
        assert_eq!(md.variable("a.y").and_then(|v| v.unit()), Some("rad"));
        let md3 =
            model_description::fmi3::ModelDescription::parse_checked(&d.model_description(Standard::Fmi3, platform))
                .unwrap();
        assert_eq!(md3.instantiation_token, d.guid);
        assert_eq!(md3.variables.len(), 3, "the two and the independent variable time");
    }

    #[test]
    fn the_interface_is_the_variables_in_order() {
        let i = sample().interface();
        assert_eq!(i.table.len(), 2);
        assert_eq!(i.table[1].name, "b.n");
        assert_eq!(i.log_categories.len(), LOG_CATEGORIES.len());
    }
}
