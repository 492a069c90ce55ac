//! A system of FMU instances built from an SSP description, every name, type and connection
//! checked against the FMUs' own model descriptions before anything is simulated.

use crate::fmu::{Conformance, Fmu};
use crate::ssp::{SystemFile, Value};
use anyhow::{Context, Result, bail};
use fmi2_import::Instance;
use model_description::{BaseType, Causality, ScalarVariable, reference_space};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One variable of one component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variable {
    /// The component's index in the system.
    pub component: usize,
    /// The variable's value reference in its FMU.
    pub value_reference: u32,
    /// Its type.
    pub base_type: BaseType,
}

/// One connection: an output (or calculated parameter) into an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection {
    /// The source.
    pub from: Variable,
    /// The input it sets.
    pub to: Variable,
    /// Both ends can carry a first time derivative (FMI 2.0 section 4.2.1): a continuous Real
    /// output of an FMU with `maxOutputDerivativeOrder` >= 1 into a continuous Real input of one
    /// that `canInterpolateInputs`. Passed only when [`System::input_derivatives`] is on.
    pub derivatives: bool,
}

/// One component: an instance of an FMU, with its bound parameters.
pub struct Component {
    /// Its name in the system.
    pub name: String,
    /// The FMU it instantiates.
    pub fmu: Arc<Fmu>,
    /// The instance.
    pub instance: Instance,
    /// Values applied before initialization: the system file's bindings, then overrides.
    pub parameters: Vec<(Variable, Value)>,
}

/// A system of instantiated components and their connections, checked before any binary was
/// loaded.
pub struct System {
    /// Its name (the SSD's system, or the FMU's model identifier).
    pub name: String,
    /// The components, in declaration order.
    pub components: Vec<Component>,
    /// The connections, in declaration order.
    pub connections: Vec<Connection>,
    /// The default experiment's start time [s].
    pub start_time: f64,
    /// The default experiment's stop time [s], if it gives one.
    pub stop_time: Option<f64>,
    /// The file's communication step [s], if it gives one.
    pub step_size: Option<f64>,
    /// Pass first derivatives along the connections that can carry them. Off by default: masters
    /// that do not (libcosim, Ecos, fmpy's) then get the very same answer from the same file.
    pub input_derivatives: bool,
    /// What the import noticed but runs anyway, one line each: rules of FMI 2.0 an FMU breaks
    /// (once per FMU), what of the system file is not acted on, inputs left unconnected.
    pub warnings: Vec<String>,
    /// Every file the system was read from (the system file, and the FMUs and parameter files
    /// a bare `.ssd` names): what no output of a run may overwrite.
    pub inputs: Vec<PathBuf>,
    /// The unpacked `.ssp` the FMUs were read from, kept so that [`System::write_ssp`] can pack
    /// them again.
    pub(crate) _archive: Option<crate::archive::Unpacked>,
}

fn base_type_name(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Real",
        BaseType::Integer | BaseType::Enumeration => "Integer",
        BaseType::Boolean => "Boolean",
        BaseType::String => "String",
    }
}

fn value_type(v: &Value) -> &'static str {
    match v {
        Value::Real(_) => "Real",
        Value::Integer(_) => "Integer",
        Value::Boolean(_) => "Boolean",
        Value::String(_) => "String",
    }
}

/// Parses a value given on the command line as the variable's type.
pub fn parse_value(text: &str, t: BaseType) -> Result<Value> {
    Ok(match t {
        BaseType::Real => Value::Real(text.parse().with_context(|| format!("'{text}' is not a Real"))?),
        BaseType::Integer | BaseType::Enumeration => {
            Value::Integer(text.parse().with_context(|| format!("'{text}' is not an Integer"))?)
        }
        BaseType::Boolean => Value::Boolean(match text {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => bail!("'{text}' is not a Boolean (true/false)"),
        }),
        BaseType::String => Value::String(text.to_string()),
    })
}

/// A component before its FMU's code is loaded: everything the system file says of it, checked.
struct Planned {
    name: String,
    fmu: Arc<Fmu>,
    parameters: Vec<(Variable, Value)>,
}

/// Checks a value for a variable against its type, causality and declared range, and adds it to
/// `parameters` (replacing an earlier value of the same variable).
fn bind_checked(
    parameters: &mut Vec<(Variable, Value)>,
    component: usize,
    component_name: &str,
    fmu: &Fmu,
    name: &str,
    value: Value,
) -> Result<()> {
    let v = fmu.variable(name).with_context(|| format!("parameter {component_name}.{name}"))?;
    let t = v.base_type().map_err(anyhow::Error::msg)?;
    if base_type_name(t) != value_type(&value) {
        bail!("parameter {component_name}.{name}: a {} value for a {} variable", value_type(&value), base_type_name(t));
    }
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        bail!("parameter {component_name}.{name}: a {:?} variable cannot be given a value", v.causality);
    }
    let x = match value {
        Value::Real(x) => Some(x),
        Value::Integer(i) => Some(i as f64),
        _ => None,
    };
    if let Some(x) = x {
        let (min, max) = v.range();
        if !x.is_finite() || x < min || x > max {
            bail!("parameter {component_name}.{name}: value {x} lies outside [{min}, {max}] or is not finite");
        }
    }
    let var = Variable { component, value_reference: v.value_reference, base_type: t };
    parameters.retain(|(p, _)| *p != var);
    parameters.push((var, value));
    Ok(())
}

/// [`bind_checked`] of a value given as text (`--set`), parsed as the variable's type.
fn bind_text(
    parameters: &mut Vec<(Variable, Value)>,
    component: usize,
    component_name: &str,
    fmu: &Fmu,
    name: &str,
    text: &str,
) -> Result<()> {
    let t = fmu.variable(name)?.base_type().map_err(anyhow::Error::msg)?;
    let value = parse_value(text, t).with_context(|| format!("set {component_name}.{name}"))?;
    bind_checked(parameters, component, component_name, fmu, name, value)
}

/// Applies `component.variable=value` overrides, checked as the file's own values are.
fn apply_sets(planned: &mut [Planned], sets: &[String]) -> Result<()> {
    for s in sets {
        let (target, text) =
            s.split_once('=').with_context(|| format!("set {s}: expected component.variable=value"))?;
        let (component, name) =
            target.split_once('.').with_context(|| format!("set {s}: '{target}' is not component.variable"))?;
        let ci = planned
            .iter()
            .position(|p| p.name == component)
            .with_context(|| format!("set {s}: the system has no component '{component}'"))?;
        let p = &mut planned[ci];
        bind_text(&mut p.parameters, ci, &p.name, &p.fmu, name, text)?;
    }
    Ok(())
}

/// Loads the binaries of checked components (their code runs from here on) and instantiates them.
fn instantiate(planned: Vec<Planned>) -> Result<Vec<Component>> {
    planned
        .into_iter()
        .map(|p| {
            p.fmu.load().with_context(|| format!("component '{}'", p.name))?;
            let instance = p.fmu.instantiate(&p.name, false).with_context(|| format!("component '{}'", p.name))?;
            Ok(Component { name: p.name, fmu: p.fmu, instance, parameters: p.parameters })
        })
        .collect()
}

impl System {
    /// Loads a `.ssd` or `.ssp` with the overrides `sets` (`component.variable=value`).
    ///
    /// Everything is checked before any FMU's code runs: every path the file names stays inside
    /// the system, every model description is read, and connectors, connections, parameter names,
    /// types and ranges are checked against them; only then are the binaries loaded and
    /// instantiated. A component whose FMU is missing from the system is an error, unless
    /// `fmu_dirs` (the user's `--fmu-dir`) holds a file of that name, which is then used and
    /// named on stderr.
    ///
    /// With [`Conformance::Lenient`] an FMU whose description breaks only rules the master does
    /// not act on runs, and each rule is one line of [`System::warnings`].
    pub fn load(path: &Path, fmu_dirs: &[PathBuf], sets: &[String], conformance: Conformance) -> Result<System> {
        let file = SystemFile::open(path)?;
        let d = &file.description;
        let mut warnings = file.warnings();
        let mut fmus: HashMap<PathBuf, Arc<Fmu>> = HashMap::new();
        let mut planned: Vec<Planned> = Vec::new();
        let mut index = HashMap::new();
        for c in &d.system.elements.components {
            if index.insert(c.name.clone(), planned.len()).is_some() {
                bail!("{}: component name '{}' is used twice", path.display(), c.name);
            }
            if c.kind.as_deref().is_some_and(|k| k != "application/x-fmu-sharedlibrary") {
                bail!("component '{}': type '{}' is not an FMU", c.name, c.kind.as_deref().unwrap_or(""));
            }
            let source = resolve(&file.root, &c.source, fmu_dirs).with_context(|| format!("component '{}'", c.name))?;
            let fmu = match fmus.get(&source) {
                Some(f) => f.clone(),
                None => {
                    // An FMU unpacked from the archive is named by its place there, not its temporary path.
                    let shown = match (&file.unpacked, source.strip_prefix(&file.root)) {
                        (Some(_), Ok(inside)) => format!("{}:{}", path.display(), inside.display()),
                        _ => source.display().to_string(),
                    };
                    let f = Arc::new(
                        Fmu::read_as(&source, &shown, conformance)
                            .with_context(|| format!("component '{}'", c.name))?,
                    );
                    warnings.extend(f.warning_lines());
                    fmus.insert(source.clone(), f.clone());
                    f
                }
            };
            planned.push(Planned { name: c.name.clone(), fmu, parameters: Vec::new() });
        }

        // Connectors: each must be a variable of the FMU with that causality and type.
        // Every declared input connector, with the value it sets (aliases set one value).
        let mut inputs: Vec<(usize, String, (BaseType, u32))> = Vec::new();
        for (ci, c) in d.system.elements.components.iter().enumerate() {
            for k in &c.connectors.connectors {
                let v =
                    planned[ci].fmu.variable(&k.name).with_context(|| format!("connector {}.{}", c.name, k.name))?;
                let causality = match k.kind.as_str() {
                    "input" => Causality::Input,
                    "output" => Causality::Output,
                    "parameter" => Causality::Parameter,
                    "calculatedParameter" => Causality::CalculatedParameter,
                    other => bail!("connector {}.{}: kind '{other}' is not supported", c.name, k.name),
                };
                if v.causality != causality {
                    bail!(
                        "connector {}.{} is declared {}, but the FMU's variable is {:?}",
                        c.name,
                        k.name,
                        k.kind,
                        v.causality
                    );
                }
                let t = v.base_type().map_err(anyhow::Error::msg)?;
                if let Some(declared) = k.declared_type() {
                    let actual = if t == BaseType::Enumeration { "Enumeration" } else { base_type_name(t) };
                    if declared != actual {
                        bail!(
                            "connector {}.{} is declared {declared}, but the FMU's variable is {actual}",
                            c.name,
                            k.name,
                        );
                    }
                }
                if causality == Causality::Input {
                    inputs.push((ci, k.name.clone(), (reference_space(t), v.value_reference)));
                }
            }
        }
        let mut connections = Vec::new();
        let mut connected: HashMap<(usize, BaseType, u32), String> = HashMap::new();
        for conn in &d.system.connections.connections {
            let what = format!(
                "connection {}.{} -> {}.{}",
                conn.start_element, conn.start_connector, conn.end_element, conn.end_connector
            );
            let endpoint = |element: &str, connector: &str| -> Result<(usize, &ScalarVariable)> {
                let ci = *index.get(element).with_context(|| format!("{what}: no component '{element}'"))?;
                let declared =
                    d.system.elements.components[ci].connectors.connectors.iter().any(|k| k.name == connector);
                if !declared {
                    bail!("{what}: {element} declares no connector '{connector}'");
                }
                planned[ci].fmu.variable(connector).map(|v| (ci, v))
            };
            let (fi, fv) = endpoint(&conn.start_element, &conn.start_connector)?;
            let (ti, tv) = endpoint(&conn.end_element, &conn.end_connector)?;
            if !matches!(fv.causality, Causality::Output | Causality::CalculatedParameter) {
                bail!("{what}: the start must be an output, {} is {:?}", conn.start_connector, fv.causality);
            }
            if tv.causality != Causality::Input {
                bail!("{what}: the end must be an input, {} is {:?}", conn.end_connector, tv.causality);
            }
            let (ft, tt) = (fv.base_type().map_err(anyhow::Error::msg)?, tv.base_type().map_err(anyhow::Error::msg)?);
            if base_type_name(ft) != base_type_name(tt) {
                bail!("{what}: type mismatch, {} to {}", base_type_name(ft), base_type_name(tt));
            }
            // Aliases are one value: connecting two of their names sets it twice.
            if let Some(first) = connected.insert((ti, reference_space(tt), tv.value_reference), what.clone()) {
                bail!("{what}: input {}.{} is already set by {first}", conn.end_element, conn.end_connector);
            }
            let capability = |ci: usize| planned[ci].fmu.description.co_simulation.as_ref();
            let continuous_real = |v: &ScalarVariable, t| {
                t == BaseType::Real && v.variability == model_description::Variability::Continuous
            };
            let derivatives = continuous_real(fv, ft)
                && continuous_real(tv, tt)
                && capability(fi).is_some_and(|c| c.max_output_derivative_order >= 1)
                && capability(ti).is_some_and(|c| c.can_interpolate_inputs);
            connections.push(Connection {
                from: Variable { component: fi, value_reference: fv.value_reference, base_type: ft },
                to: Variable { component: ti, value_reference: tv.value_reference, base_type: tt },
                derivatives,
            });
        }
        let mut unconnected: Vec<String> = inputs
            .iter()
            .filter(|(ci, _, (t, vr))| !connected.contains_key(&(*ci, *t, *vr)))
            .map(|(ci, name, _)| format!("{}.{name}", planned[*ci].name))
            .collect();
        // SSP 1.0 lets an input connector stay unconnected (it keeps its start value); said, since
        // it is more often a wiring slip than meant.
        if !unconnected.is_empty() {
            unconnected.sort();
            warnings.push(format!(
                "{}: input connectors without a connection keep their start values: {}",
                path.display(),
                unconnected.join(", ")
            ));
        }

        let mut read: Vec<PathBuf> = vec![path.to_path_buf()];
        read.extend(fmus.keys().cloned());
        for (ci, c) in d.system.elements.components.iter().enumerate() {
            let (values, files) = file.parameters(c)?;
            read.extend(files);
            for (name, value) in values {
                let p = &mut planned[ci];
                bind_checked(&mut p.parameters, ci, &p.name, &p.fmu, &name, value)?;
            }
        }
        apply_sets(&mut planned, sets)?;
        let components = instantiate(planned)?;
        let experiment = d.default_experiment.as_ref();
        Ok(System {
            name: d.system.name.clone(),
            components,
            connections,
            start_time: experiment.and_then(|e| e.start_time).unwrap_or(0.0),
            stop_time: experiment.and_then(|e| e.stop_time),
            step_size: experiment.and_then(|e| e.step_size()),
            input_derivatives: false,
            warnings,
            inputs: read,
            _archive: file.unpacked,
        })
    }

    /// A system of one FMU, named after its model identifier, with the FMU's default experiment
    /// and the overrides `sets` (`<modelIdentifier>.variable=value`), checked before it is loaded.
    pub fn single(path: &Path, sets: &[String], conformance: Conformance) -> Result<System> {
        let fmu = Arc::new(Fmu::read(path, conformance)?);
        let warnings = fmu.warning_lines();
        let name = fmu.model_identifier.clone();
        let experiment = fmu.description.default_experiment.clone().unwrap_or_default();
        let mut planned = vec![Planned { name: name.clone(), fmu, parameters: Vec::new() }];
        apply_sets(&mut planned, sets)?;
        Ok(System {
            name,
            components: instantiate(planned)?,
            connections: Vec::new(),
            start_time: experiment.start_time.unwrap_or(0.0),
            stop_time: experiment.stop_time,
            step_size: experiment.step_size,
            input_derivatives: false,
            warnings,
            inputs: vec![path.to_path_buf()],
            _archive: None,
        })
    }

    /// Resets every instance (fmi2Reset) for another run; bound parameters stay and are applied
    /// again at the next initialization.
    pub fn reset(&mut self) -> Result<()> {
        for c in &mut self.components {
            c.instance.reset().with_context(|| format!("component '{}'", c.name))?;
        }
        Ok(())
    }

    /// The index of the component called `name`.
    pub fn component_index(&self, name: &str) -> Result<usize> {
        self.components
            .iter()
            .position(|c| c.name == name)
            .with_context(|| format!("system '{}' has no component '{name}'", self.name))
    }

    /// `component.variable`.
    pub fn variable(&self, path: &str) -> Result<Variable> {
        let (c, v) = path.split_once('.').with_context(|| format!("'{path}' is not component.variable"))?;
        let ci = self.component_index(c)?;
        let sv = self.components[ci].fmu.variable(v)?;
        Ok(Variable {
            component: ci,
            value_reference: sv.value_reference,
            base_type: sv.base_type().map_err(anyhow::Error::msg)?,
        })
    }

    /// Sets a parameter (or input start value) given as `component.variable` and text.
    pub fn set(&mut self, path: &str, text: &str) -> Result<()> {
        let (component, name) = path.split_once('.').with_context(|| format!("'{path}' is not component.variable"))?;
        let ci = self.component_index(component)?;
        let c = &mut self.components[ci];
        bind_text(&mut c.parameters, ci, &c.name, &c.fmu, name, text)
    }

    /// The value bound to a parameter, or its start value in the model description.
    pub fn parameter(&self, path: &str) -> Result<Option<Value>> {
        let v = self.variable(path)?;
        if let Some((_, value)) = self.components[v.component].parameters.iter().find(|(p, _)| *p == v) {
            return Ok(Some(value.clone()));
        }
        let name = path.split_once('.').map(|(_, n)| n).unwrap_or(path);
        let sv = self.components[v.component].fmu.variable(name)?;
        Ok(sv.start().map(|s| match s {
            model_description::Start::Real(x) => Value::Real(x),
            model_description::Start::Integer(i) => Value::Integer(i),
            model_description::Start::Boolean(b) => Value::Boolean(b),
            model_description::Start::String(s) => Value::String(s),
        }))
    }

    /// The current value of a Real variable, read from its instance.
    pub fn real(&mut self, v: &Variable) -> Result<f64> {
        let mut x = [0.0];
        self.components[v.component].instance.get_real(&[v.value_reference], &mut x)?;
        Ok(x[0])
    }

    /// The current value of `v`.
    pub fn read(&mut self, v: &Variable) -> Result<Value> {
        let c = &mut self.components[v.component];
        let r = [v.value_reference];
        let value = match v.base_type {
            BaseType::Real => {
                let mut x = [0.0];
                c.instance.get_real(&r, &mut x).map(|_| Value::Real(x[0]))
            }
            BaseType::Integer | BaseType::Enumeration => {
                let mut x = [0];
                c.instance.get_integer(&r, &mut x).map(|_| Value::Integer(x[0]))
            }
            BaseType::Boolean => {
                let mut x = [false];
                c.instance.get_boolean(&r, &mut x).map(|_| Value::Boolean(x[0]))
            }
            BaseType::String => c.instance.get_string(&r).map(|mut s| Value::String(s.remove(0))),
        };
        value.with_context(|| format!("component '{}'", c.name))
    }

    /// Sets a variable of its instance.
    /// The first time derivative of a Real output now (fmi2GetRealOutputDerivatives).
    pub fn read_rate(&mut self, v: &Variable) -> Result<f64> {
        let c = &mut self.components[v.component];
        let mut x = [0.0];
        c.instance
            .get_real_output_derivatives(&[v.value_reference], &[1], &mut x)
            .with_context(|| format!("component '{}'", c.name))?;
        Ok(x[0])
    }

    /// Sets the first time derivative of a Real input for the next step.
    pub fn write_rate(&mut self, v: &Variable, rate: f64) -> Result<()> {
        let c = &mut self.components[v.component];
        c.instance
            .set_real_input_derivatives(&[v.value_reference], &[1], &[rate])
            .with_context(|| format!("component '{}'", c.name))
    }

    /// Sets `v` to `value`.
    pub fn write(&mut self, v: &Variable, value: &Value) -> Result<()> {
        let c = &mut self.components[v.component];
        write(&mut c.instance, v.value_reference, value).with_context(|| format!("component '{}'", c.name))
    }

    /// `component.variable` of `v`, for messages.
    pub fn name_of(&self, v: &Variable) -> String {
        let c = &self.components[v.component];
        let name = c
            .fmu
            .description
            .variables()
            .iter()
            .find(|s| {
                s.value_reference == v.value_reference
                    && s.base_type().ok().map(base_type_name) == Some(base_type_name(v.base_type))
            })
            .map_or_else(|| format!("vr{}", v.value_reference), |s| s.name.clone());
        format!("{}.{name}", c.name)
    }
}

/// What defines a system's runs, as a text that differs whenever they may: the SHA-256 of every
/// file it is read from, in order (the `.ssp`, which holds its FMUs; or the `.ssd` with each FMU
/// and parameter file it names, as [`System::load`] would take them), read without loading any
/// FMU. A campaign's results file records it, and a resume with another system is refused.
pub fn identity(path: &Path, fmu_dirs: &[PathBuf]) -> Result<String> {
    use sha2::Digest as _;
    let mut files = vec![path.to_path_buf()];
    // What is not an archive is read as a bare .ssd, as System::load reads it.
    if !path.extension().is_some_and(|e| e == "ssp" || e == "fmu") {
        let file = SystemFile::open(path)?;
        for c in &file.description.system.elements.components {
            files.push(
                resolve_quietly(&file.root, &c.source, fmu_dirs).with_context(|| format!("component '{}'", c.name))?,
            );
            for b in &c.parameter_bindings.bindings {
                if let Some(source) = &b.source {
                    files.push(crate::ssp::confined(&file.root, "ParameterBinding source", source)?);
                }
            }
        }
    }
    let mut all = sha2::Sha256::new();
    for f in &files {
        let mut hasher = sha2::Sha256::new();
        let mut reader = std::fs::File::open(f).with_context(|| format!("cannot read {}", f.display()))?;
        std::io::copy(&mut reader, &mut hasher).with_context(|| format!("cannot read {}", f.display()))?;
        all.update(hasher.finalize());
    }
    Ok(format!("sha256:{:x}", all.finalize()))
}

/// [`resolve`] without saying where a component's FMU came from.
fn resolve_quietly(root: &Path, source: &str, fmu_dirs: &[PathBuf]) -> Result<PathBuf> {
    let inside = crate::ssp::confined(root, "Component source", source)?;
    if inside.is_file() {
        return Ok(inside);
    }
    let name = Path::new(source).file_name().context("source names no file")?;
    fmu_dirs
        .iter()
        .map(|d| d.join(name))
        .find(|p| p.is_file())
        .with_context(|| format!("FMU '{source}' is not in the system (give --fmu-dir to take it from a directory)"))
}

/// The FMU a component's `source` names: inside the system, or (only when the user gave
/// `fmu_dirs`) a file of the same name there, which is then said on stderr.
fn resolve(root: &Path, source: &str, fmu_dirs: &[PathBuf]) -> Result<PathBuf> {
    let found = resolve_quietly(root, source, fmu_dirs)?;
    if !found.starts_with(root) {
        eprintln!("note: '{source}' is not in the system; using {} from --fmu-dir", found.display());
    }
    Ok(found)
}

/// Sets one variable of an instance to a value of its type.
pub(crate) fn write(instance: &mut Instance, vr: u32, value: &Value) -> Result<()> {
    let r = [vr];
    match value {
        Value::Real(x) => instance.set_real(&r, &[*x])?,
        Value::Integer(i) => instance.set_integer(&r, &[*i])?,
        Value::Boolean(b) => instance.set_boolean(&r, &[*b])?,
        Value::String(s) => instance.set_string(&r, &[s])?,
    }
    Ok(())
}

impl System {
    /// The system as it stands (components, connections, every parameter bound, the time
    /// settings) as an SSP 1.0 description whose components take their FMUs from `resources/`
    /// under their file names; [`System::write_ssp`] packs it with the FMUs.
    pub fn to_ssd(&self, step: f64) -> String {
        use std::fmt::Write as _;
        let esc = |t: &str| quick_xml::escape::escape(t).into_owned();
        let variable_name =
            |v: &Variable| self.name_of(v).split_once('.').map(|(_, n)| n.to_string()).unwrap_or_default();
        let connector_type = |v: &Variable| -> String {
            match v.base_type {
                BaseType::Enumeration => {
                    let name = variable_name(v);
                    let declared = self.components[v.component]
                        .fmu
                        .variable(&name)
                        .ok()
                        .and_then(|s| s.enumeration.as_ref().and_then(|e| e.declared_type.clone()))
                        .unwrap_or_default();
                    format!("<ssc:Enumeration name=\"{}\"/>", esc(&declared))
                }
                t => format!("<ssc:{}/>", base_type_name(t)),
            }
        };
        let mut x = String::new();
        let _ = writeln!(
            x,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription \
             xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
             xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
             xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
             xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" name=\"{0}\" version=\"1.0\">\n  \
             <ssd:System name=\"{0}\">\n    <ssd:Elements>",
            esc(&self.name)
        );
        for (ci, c) in self.components.iter().enumerate() {
            let file = c.fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let _ = writeln!(
                x,
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\">\n        \
                 <ssd:Connectors>",
                esc(&c.name),
                esc(&file)
            );
            let ends = self.connections.iter().flat_map(|k| [(k.from, "output"), (k.to, "input")]);
            let mut declared = Vec::new();
            for (v, kind) in ends.filter(|(v, _)| v.component == ci) {
                if !declared.contains(&v) {
                    declared.push(v);
                    let _ = writeln!(
                        x,
                        "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{}</ssd:Connector>",
                        esc(&variable_name(&v)),
                        connector_type(&v)
                    );
                }
            }
            let _ = writeln!(x, "        </ssd:Connectors>");
            if !c.parameters.is_empty() {
                let _ = writeln!(
                    x,
                    "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n          \
                     <ssv:ParameterSet version=\"1.0\" name=\"initialValues\"><ssv:Parameters>"
                );
                for (v, value) in &c.parameters {
                    let (kind, text) = match value {
                        Value::Real(r) => ("Real", r.to_string()),
                        Value::Integer(i) => ("Integer", i.to_string()),
                        Value::Boolean(b) => ("Boolean", b.to_string()),
                        Value::String(s) => ("String", s.clone()),
                    };
                    let _ = writeln!(
                        x,
                        "            <ssv:Parameter name=\"{}\"><ssv:{kind} value=\"{}\"/></ssv:Parameter>",
                        esc(&variable_name(v)),
                        esc(&text)
                    );
                }
                let _ = writeln!(
                    x,
                    "          </ssv:Parameters></ssv:ParameterSet>\n        \
                     </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
                );
            }
            let _ = writeln!(x, "      </ssd:Component>");
        }
        let _ = writeln!(x, "    </ssd:Elements>\n    <ssd:Connections>");
        for k in &self.connections {
            let _ = writeln!(
                x,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>",
                esc(&self.components[k.from.component].name),
                esc(&variable_name(&k.from)),
                esc(&self.components[k.to.component].name),
                esc(&variable_name(&k.to))
            );
        }
        let stop = self.stop_time.map_or(String::new(), |s| format!(" stopTime=\"{s}\""));
        let _ = write!(
            x,
            "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"{}\"{stop}>\n    \
             <ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm>\
             <osp:FixedStepAlgorithm baseStepSize=\"{step}\"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>\n  \
             </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
            self.start_time
        );
        x
    }

    /// Writes [`System::to_ssd`] and every FMU the system uses into an `.ssp` archive.
    pub fn write_ssp(&self, path: &Path, step: f64) -> Result<()> {
        use std::io::Write as _;
        // Packed in memory (the zip writer seeks) and written whole, as every output is.
        let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        let stored = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        zip.start_file("SystemStructure.ssd", zip::write::SimpleFileOptions::default())?;
        zip.write_all(self.to_ssd(step).as_bytes())?;
        let mut packed = Vec::new();
        for c in &self.components {
            let name = c.fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if !packed.contains(&name) {
                zip.start_file(format!("resources/{name}"), stored)?;
                zip.write_all(
                    &std::fs::read(&c.fmu.path).with_context(|| format!("cannot read {}", c.fmu.path.display()))?,
                )?;
                packed.push(name);
            }
        }
        Ok(output_files::write(path, zip.finish()?.into_inner())?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_identity_of_a_bare_ssd_covers_every_file_it_names() {
        let dir = tempfile::tempdir().unwrap();
        let ssd = dir.path().join("s.ssd");
        std::fs::write(
            &ssd,
            r#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="s" version="1.0">
  <ssd:System name="s"><ssd:Elements>
    <ssd:Component name="a" source="A.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="a.ssv"/></ssd:ParameterBindings></ssd:Component>
  </ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#,
        )
        .unwrap();
        std::fs::write(dir.path().join("A.fmu"), "one").unwrap();
        std::fs::write(dir.path().join("a.ssv"), "values").unwrap();
        let first = identity(&ssd, &[]).unwrap();
        assert!(first.starts_with("sha256:") && first.len() == 7 + 64, "{first}");
        assert_eq!(identity(&ssd, &[]).unwrap(), first);
        std::fs::write(dir.path().join("A.fmu"), "two").unwrap();
        let second = identity(&ssd, &[]).unwrap();
        assert_ne!(second, first);
        std::fs::write(dir.path().join("a.ssv"), "other values").unwrap();
        assert_ne!(identity(&ssd, &[]).unwrap(), second);
    }
}
