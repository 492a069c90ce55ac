//! A system of FMU instances built from an SSP description, every name, type and connection
//! checked against the FMUs' own model descriptions before anything is simulated.

use crate::error::{Error, Result, Within, fail};
use crate::fmu::{Conformance, Fmu};
use crate::instance::Instance;
use crate::ssp::{SystemFile, Value};
use crate::types::Type;
use model_description::Causality;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod load;
mod setting;
mod ssd;
use load::bind_given;
pub use load::identity;
pub use setting::{Setting, hex};

/// One variable of one component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variable {
    /// The component's index in the system.
    pub component: usize,
    /// The variable's value reference in its FMU.
    pub value_reference: u32,
    /// The type of its values.
    pub base_type: Type,
    /// How many values it holds: 1 for a scalar, the product of its dimensions for an array
    /// (and for an element of one: the array's, which is read whole).
    pub len: u32,
    /// For one element of an array: its place among the array's values.
    pub element: Option<u32>,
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

/// A connector of the system itself (SSD `Connectors` on the system element) and the component
/// variables it joins: every input or parameter a system input or parameter sets, or the one
/// output a system output reads. The master steps the components; what sets or reads the
/// system's connectors is whatever runs the system (a container's host).
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// The connector's name.
    pub name: String,
    /// Its kind: Input, Output or Parameter.
    pub causality: Causality,
    /// The component variables it joins.
    pub variables: Vec<Variable>,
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
    /// The system's own connectors, in declaration order.
    pub boundary: Vec<Boundary>,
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
        Ok(self.components[ci].fmu.variable(v)?.variable(ci))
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
        let declared = self.components[v.component].fmu.variable(name)?;
        Ok(match declared.start.as_slice() {
            [one] if !declared.is_array() => Some(one.clone()),
            _ => None,
        })
    }

    /// The current value of a Real (Float64) scalar, read from its instance.
    pub fn real(&mut self, v: &Variable) -> Result<f64> {
        let mut x = [0.0];
        let c = &mut self.components[v.component];
        c.instance.get_float64(&[v.value_reference], &mut x).within(|| format!("component '{}'", c.name))?;
        Ok(x[0])
    }

    /// Appends the current values of `v` (one for a scalar, every element of an array in
    /// row-major order) to `out`.
    pub fn read_into(&mut self, v: &Variable, out: &mut Vec<Value>) -> Result<()> {
        let c = &mut self.components[v.component];
        c.instance.read(v, out).within(|| format!("component '{}'", c.name))
    }

    /// The current value of the scalar `v`.
    pub fn read(&mut self, v: &Variable) -> Result<Value> {
        if v.len != 1 && v.element.is_none() {
            fail!(Setting, "{} is an array of {} values, not a scalar", self.name_of(v), v.len);
        }
        let mut out = Vec::with_capacity(1);
        self.read_into(v, &mut out)?;
        Ok(out.remove(0))
    }

    /// The first time derivative of a Real output now (fmi2GetRealOutputDerivatives).
    pub fn read_rate(&mut self, v: &Variable) -> Result<f64> {
        let c = &mut self.components[v.component];
        c.instance.output_rate(v.value_reference).within(|| format!("component '{}'", c.name))
    }

    /// Sets the first time derivative of a Real input for the next step.
    pub fn write_rate(&mut self, v: &Variable, rate: f64) -> Result<()> {
        let c = &mut self.components[v.component];
        c.instance.set_input_rate(v.value_reference, rate).within(|| format!("component '{}'", c.name))
    }

    /// Sets the scalar `v` to `value`.
    pub fn write(&mut self, v: &Variable, value: &Value) -> Result<()> {
        self.write_values(v, std::slice::from_ref(value))
    }

    /// Sets `v` to `values`, one per value it holds.
    pub fn write_values(&mut self, v: &Variable, values: &[Value]) -> Result<()> {
        let c = &mut self.components[v.component];
        c.instance.write(v, values).within(|| format!("component '{}'", c.name))
    }

    /// `component.variable` of `v`, for messages.
    pub fn name_of(&self, v: &Variable) -> String {
        let c = &self.components[v.component];
        let name = c
            .fmu
            .name_of(v.value_reference, v.base_type)
            .map_or_else(|| format!("vr{}", v.value_reference), str::to_string);
        format!("{}.{name}", c.name)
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
