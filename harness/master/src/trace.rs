//! CSV traces of a running system: the time and every output of every component (Booleans as
//! 0/1, Strings as text), numbers written with full round-trip precision so traces of two
//! masters can be compared exactly.

use crate::master::Master;
use crate::observer::{Flow, Observer};
use crate::ssp::Value;
use crate::system::{System, Variable};
use anyhow::{Context, Result};
use model_description::Causality;
use std::path::Path;

/// A CSV trace of every output, an observer.
pub struct Trace {
    writer: csv::Writer<std::fs::File>,
    variables: Vec<Variable>,
    every: u64,
    /// The time of the last row written.
    written: Option<f64>,
    /// Whether each row is read after the inputs of its point are set.
    after_inputs: bool,
}

/// Every output of every component, in component and description order.
pub fn outputs(system: &System) -> Vec<Variable> {
    let mut out = Vec::new();
    for (ci, c) in system.components.iter().enumerate() {
        for v in c.fmu.description.variables() {
            if let (Causality::Output, Ok(t)) = (v.causality, v.base_type()) {
                out.push(Variable { component: ci, value_reference: v.value_reference, base_type: t })
            }
        }
    }
    out
}

impl Trace {
    /// A trace that records one row every `every` steps.
    pub fn create(path: &Path, system: &System, every: u64) -> Result<Trace> {
        let mut writer = csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
        let variables = outputs(system);
        let mut header = vec!["time".to_string()];
        header.extend(variables.iter().map(|v| system.name_of(v)));
        writer.write_record(&header)?;
        Ok(Trace { writer, variables, every: every.max(1), written: None, after_inputs: false })
    }

    /// Reads each row after the inputs of its point are set (without changing what the
    /// components receive; Jacobi only), as Ecos traces: an output with direct feedthrough then
    /// shows its value for the inputs at that point. By default rows are read as the step left
    /// them (libcosim's and fmpy's traces), so such an output still reflects the inputs of the
    /// point before.
    pub fn after_inputs(self) -> Trace {
        Trace { after_inputs: true, ..self }
    }

    fn write_row(&mut self, master: &mut Master) -> Result<()> {
        if self.after_inputs {
            master.pass_inputs_ahead()?;
        }
        self.written = Some(master.time());
        let mut row = Vec::with_capacity(self.variables.len() + 1);
        row.push(master.time().to_string());
        for v in &self.variables {
            row.push(match master.read(v)? {
                Value::Real(x) => x.to_string(),
                Value::Integer(i) => i.to_string(),
                Value::Boolean(b) => (b as i32).to_string(),
                Value::String(s) => s,
            });
        }
        self.writer.write_record(&row)?;
        Ok(())
    }
}

impl Observer for Trace {
    /// Writes a row at every `every`-th step.
    fn observe(&mut self, master: &mut Master) -> Result<Flow> {
        if master.steps().is_multiple_of(self.every) {
            self.write_row(master)?;
        }
        Ok(Flow::Continue)
    }

    /// Writes the row of the last point unless it was just written, and flushes the file.
    fn finish(&mut self, master: &mut Master) -> Result<()> {
        if self.written != Some(master.time()) {
            self.write_row(master)?;
        }
        Ok(self.writer.flush()?)
    }
}
