//! A system of FMU instances built from an SSP description, every name, type and connection
//! checked against the FMUs' own model descriptions before anything is simulated.

use crate::error::{Error, Result, Within, fail};
use crate::fmu::{Conformance, Fmu};
use crate::ssp::{SystemFile, Value};
use fmi2_import::Instance;
use model_description::{BaseType, Causality, ScalarVariable, reference_space};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod load;
mod setting;
mod ssd;
use load::bind_given;
pub use load::identity;
pub use setting::Setting;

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

impl System {
    /// Resets every instance (fmi2Reset) for another run; bound parameters stay and are applied
    /// again at the next initialization.
    pub fn reset(&mut self) -> Result<()> {
        for c in &mut self.components {
            c.instance.reset().within(|| format!("component '{}'", c.name))?;
        }
        Ok(())
    }

    /// The index of the component called `name`.
    pub fn component_index(&self, name: &str) -> Result<usize> {
        self.components
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| Error::Setting(format!("system '{}' has no component '{name}'", self.name)))
    }

    /// `component.variable`.
    pub fn variable(&self, path: &str) -> Result<Variable> {
        let Some((c, v)) = path.split_once('.') else { fail!(Setting, "'{path}' is not component.variable") };
        let ci = self.component_index(c)?;
        let sv = self.components[ci].fmu.variable(v)?;
        Ok(Variable { component: ci, value_reference: sv.value_reference, base_type: sv.base_type()? })
    }

    /// Sets a parameter (or input start value) at `component.variable`, checked as the file's
    /// values are (the value converted to the variable's type where that is exact).
    pub fn set(&mut self, path: &str, value: impl Into<Value>) -> Result<()> {
        let s = Setting::at(path, value)?;
        let ci = self.component_index(&s.component)?;
        let c = &mut self.components[ci];
        bind_given(&mut c.parameters, ci, &c.name, &c.fmu, &s.variable, &s.value)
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
        value.within(|| format!("component '{}'", c.name))
    }

    /// Sets a variable of its instance.
    /// The first time derivative of a Real output now (fmi2GetRealOutputDerivatives).
    pub fn read_rate(&mut self, v: &Variable) -> Result<f64> {
        let c = &mut self.components[v.component];
        let mut x = [0.0];
        c.instance
            .get_real_output_derivatives(&[v.value_reference], &[1], &mut x)
            .within(|| format!("component '{}'", c.name))?;
        Ok(x[0])
    }

    /// Sets the first time derivative of a Real input for the next step.
    pub fn write_rate(&mut self, v: &Variable, rate: f64) -> Result<()> {
        let c = &mut self.components[v.component];
        c.instance
            .set_real_input_derivatives(&[v.value_reference], &[1], &[rate])
            .within(|| format!("component '{}'", c.name))
    }

    /// Sets `v` to `value`.
    pub fn write(&mut self, v: &Variable, value: &Value) -> Result<()> {
        let c = &mut self.components[v.component];
        write(&mut c.instance, v.value_reference, value).within(|| format!("component '{}'", c.name))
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
