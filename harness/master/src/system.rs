//! A system of FMU instances built from an SSP description, every name, type and connection
//! checked against the FMUs' own model descriptions before anything is simulated.

use crate::fmu::Fmu;
use crate::ssp::{SystemFile, Value};
use anyhow::{bail, Context, Result};
use fmi2_import::Instance;
use model_description::{BaseType, Causality, ScalarVariable};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One variable of one component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variable {
    pub component: usize,
    pub value_reference: u32,
    pub base_type: BaseType,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection {
    pub from: Variable,
    pub to: Variable,
}

pub struct Component {
    pub name: String,
    pub fmu: Arc<Fmu>,
    pub instance: Instance,
    /// Values applied before initialization: the system file's bindings, then overrides.
    pub parameters: Vec<(Variable, Value)>,
}

pub struct System {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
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

impl System {
    /// Loads a `.ssd` or `.ssp`. Component sources are resolved against the description's
    /// directory first, then by file name in each of `fmu_dirs`.
    pub fn load(path: &Path, fmu_dirs: &[PathBuf]) -> Result<System> {
        let file = SystemFile::open(path)?;
        let d = &file.description;
        let mut fmus: HashMap<PathBuf, Arc<Fmu>> = HashMap::new();
        let mut components = Vec::new();
        let mut index = HashMap::new();
        for c in &d.system.elements.components {
            if index.insert(c.name.clone(), components.len()).is_some() {
                bail!("{}: component name '{}' is used twice", path.display(), c.name);
            }
            if c.kind.as_deref().is_some_and(|k| k != "application/x-fmu-sharedlibrary") {
                bail!("component '{}': type '{}' is not an FMU", c.name, c.kind.as_deref().unwrap_or(""));
            }
            let source = resolve(&file.base, &c.source, fmu_dirs)
                .with_context(|| format!("component '{}': FMU '{}' not found", c.name, c.source))?;
            let fmu = match fmus.get(&source) {
                Some(f) => f.clone(),
                None => {
                    let f = Arc::new(Fmu::open(&source).with_context(|| format!("component '{}'", c.name))?);
                    fmus.insert(source.clone(), f.clone());
                    f
                }
            };
            let instance = fmu.instantiate(&c.name, false).with_context(|| format!("component '{}'", c.name))?;
            components.push(Component { name: c.name.clone(), fmu, instance, parameters: Vec::new() });
        }
        let mut system = System {
            name: d.system.name.clone(),
            components,
            connections: Vec::new(),
            start_time: d.default_experiment.as_ref().and_then(|e| e.start_time).unwrap_or(0.0),
            stop_time: d.default_experiment.as_ref().and_then(|e| e.stop_time),
            step_size: d.default_experiment.as_ref().and_then(|e| e.step_size()),
        };

        // Connectors: each must be a variable of the FMU with that causality and type.
        let mut inputs: HashMap<(usize, String), usize> = HashMap::new();
        for (ci, c) in d.system.elements.components.iter().enumerate() {
            for k in &c.connectors.connectors {
                let v = system.components[ci]
                    .fmu
                    .variable(&k.name)
                    .with_context(|| format!("connector {}.{}", c.name, k.name))?;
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
                    if declared != base_type_name(t) {
                        bail!(
                            "connector {}.{} is declared {declared}, but the FMU's variable is {}",
                            c.name,
                            k.name,
                            base_type_name(t)
                        );
                    }
                }
                if causality == Causality::Input {
                    inputs.insert((ci, k.name.clone()), 0);
                }
            }
        }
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
                Ok((ci, system.components[ci].fmu.variable(connector)?))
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
            let count = inputs.get_mut(&(ti, conn.end_connector.clone())).context("input connector is declared")?;
            *count += 1;
            if *count > 1 {
                bail!("{what}: input {}.{} is connected twice", conn.end_element, conn.end_connector);
            }
            system.connections.push(Connection {
                from: Variable { component: fi, value_reference: fv.value_reference, base_type: ft },
                to: Variable { component: ti, value_reference: tv.value_reference, base_type: tt },
            });
        }
        let mut unconnected: Vec<String> = inputs
            .iter()
            .filter(|(_, &n)| n == 0)
            .map(|((ci, name), _)| format!("{}.{name}", system.components[*ci].name))
            .collect();
        if !unconnected.is_empty() {
            unconnected.sort();
            bail!("{}: input connectors without a connection: {}", path.display(), unconnected.join(", "));
        }

        for (ci, c) in d.system.elements.components.iter().enumerate() {
            for (name, value) in file.parameters(c)? {
                system.bind(ci, &name, value)?;
            }
        }
        Ok(system)
    }

    /// A system of one FMU, named after its model identifier, with the FMU's default experiment.
    pub fn single(path: &Path) -> Result<System> {
        let fmu = Arc::new(Fmu::open(path)?);
        let name = fmu.model_identifier.clone();
        let instance = fmu.instantiate(&name, false)?;
        let experiment = fmu.description.default_experiment.clone().unwrap_or_default();
        Ok(System {
            name: name.clone(),
            components: vec![Component { name, fmu, instance, parameters: Vec::new() }],
            connections: Vec::new(),
            start_time: experiment.start_time.unwrap_or(0.0),
            stop_time: experiment.stop_time,
            step_size: experiment.step_size,
        })
    }

    fn bind(&mut self, component: usize, name: &str, value: Value) -> Result<()> {
        let c = &self.components[component];
        let v = c.fmu.variable(name).with_context(|| format!("parameter {}.{name}", c.name))?;
        let t = v.base_type().map_err(anyhow::Error::msg)?;
        if base_type_name(t) != value_type(&value) {
            bail!("parameter {}.{name}: a {} value for a {} variable", c.name, value_type(&value), base_type_name(t));
        }
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            bail!("parameter {}.{name}: a {:?} variable cannot be given a value", c.name, v.causality);
        }
        let var = Variable { component, value_reference: v.value_reference, base_type: t };
        let c = &mut self.components[component];
        c.parameters.retain(|(p, _)| *p != var);
        c.parameters.push((var, value));
        Ok(())
    }

    /// Resets every instance (fmi2Reset) for another run; bound parameters stay and are applied
    /// again at the next initialization.
    pub fn reset(&mut self) -> Result<()> {
        for c in &mut self.components {
            c.instance.reset().with_context(|| format!("component '{}'", c.name))?;
        }
        Ok(())
    }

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
        let v = self.variable(path)?;
        let value = parse_value(text, v.base_type).with_context(|| format!("--set {path}"))?;
        let name = path.split_once('.').map(|(_, n)| n).unwrap_or(path).to_string();
        self.bind(v.component, &name, value)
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

fn resolve(base: &Path, source: &str, fmu_dirs: &[PathBuf]) -> Option<PathBuf> {
    let direct = base.join(source);
    if direct.is_file() {
        return Some(direct);
    }
    let file = Path::new(source).file_name()?;
    fmu_dirs.iter().map(|d| d.join(file)).find(|p| p.is_file())
}
