//! CSV traces of a running system: the time and every output of every component (Booleans as
//! 0/1, Strings as text), numbers written with full round-trip precision so traces of two
//! masters can be compared exactly.

use crate::error::{Error, Result, fail};
use crate::observer::{Flow, Observed, Observer};
use crate::ssp::Value;
use crate::system::{System, Variable};
use model_description::{BaseType, Causality};
use std::path::Path;

/// A trace of every output, an observer: rows written to a CSV file ([`Trace::create`]) or kept
/// as columns in memory ([`Trace::table`]).
pub struct Trace<S = Csv> {
    sink: S,
    variables: Vec<Variable>,
    every: u64,
    /// The time of the last row written.
    written: Option<f64>,
    /// Whether each row is read after the inputs of its point are set.
    after_inputs: bool,
}

/// Where a trace's rows go.
pub trait Sink {
    /// Takes one row: the time and every traced output, in the trace's order.
    fn row(&mut self, time: f64, values: Vec<Value>) -> Result<()>;
    /// Called once, at the run's end.
    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}

/// A CSV file, numbers with full round-trip precision, written whole: it replaces the file at
/// its path only once the run has finished.
pub struct Csv(Option<csv::Writer<output_files::Output>>);

impl Sink for Csv {
    fn row(&mut self, time: f64, values: Vec<Value>) -> Result<()> {
        let Some(writer) = &mut self.0 else { fail!(Run, "the trace is already complete") };
        let mut row = Vec::with_capacity(values.len() + 1);
        row.push(time.to_string());
        row.extend(values.into_iter().map(|v| match v {
            Value::Real(x) => x.to_string(),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => (b as i32).to_string(),
            Value::String(s) => s,
        }));
        writer.write_record(&row).map_err(|e| Error::io("cannot write the trace")(e.into()))
    }

    fn flush(&mut self) -> Result<()> {
        if let Some(writer) = self.0.take() {
            let output = writer.into_inner().map_err(|e| {
                Error::io("cannot write the trace")(std::io::Error::new(e.error().kind(), e.error().to_string()))
            })?;
            output.commit()?;
        }
        Ok(())
    }
}

/// A trace in memory: the times and one column per output.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The time of each row [s].
    pub time: Vec<f64>,
    /// Each output's name (`component.variable`) and values, one per row.
    pub columns: Vec<(String, Column)>,
}

/// One output's values, of its type.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// A Real output.
    Real(Vec<f64>),
    /// An Integer output.
    Integer(Vec<i32>),
    /// A Boolean output.
    Boolean(Vec<bool>),
    /// A String output.
    String(Vec<String>),
}

impl Sink for Table {
    fn row(&mut self, time: f64, values: Vec<Value>) -> Result<()> {
        self.time.push(time);
        for ((name, column), value) in self.columns.iter_mut().zip(values) {
            match (column, value) {
                (Column::Real(c), Value::Real(x)) => c.push(x),
                (Column::Integer(c), Value::Integer(i)) => c.push(i),
                (Column::Boolean(c), Value::Boolean(b)) => c.push(b),
                (Column::String(c), Value::String(s)) => c.push(s),
                (_, v) => fail!(Run, "{name} changed type: {v:?}"),
            }
        }
        Ok(())
    }
}

/// Every output of every component by its name (`component.variable`), in component and
/// description order: every name of an alias set that is an output has its column.
pub fn outputs(system: &System) -> Vec<(String, Variable)> {
    let mut out = Vec::new();
    for (ci, c) in system.components.iter().enumerate() {
        for v in c.fmu.description.variables() {
            if let (Causality::Output, Ok(t)) = (v.causality, v.base_type()) {
                let variable = Variable { component: ci, value_reference: v.value_reference, base_type: t };
                out.push((format!("{}.{}", c.name, v.name), variable))
            }
        }
    }
    out
}

impl Trace<Csv> {
    /// A trace to a CSV file that records one row every `every` steps.
    pub fn create(path: &Path, system: &System, every: u64) -> Result<Trace<Csv>> {
        let mut writer = csv::Writer::from_writer(output_files::Output::create(path)?);
        let (names, variables): (Vec<String>, Vec<Variable>) = outputs(system).into_iter().unzip();
        let mut header = vec!["time".to_string()];
        header.extend(names);
        writer.write_record(&header).map_err(|e| Error::io(format!("cannot write {}", path.display()))(e.into()))?;
        Ok(Trace::new(Csv(Some(writer)), variables, every))
    }
}

impl Trace<Table> {
    /// A trace in memory that records one row every `every` steps.
    pub fn table(system: &System, every: u64) -> Trace<Table> {
        let (names, variables): (Vec<String>, Vec<Variable>) = outputs(system).into_iter().unzip();
        let columns = names
            .into_iter()
            .zip(&variables)
            .map(|(name, v)| {
                let column = match v.base_type {
                    BaseType::Real => Column::Real(Vec::new()),
                    BaseType::Integer | BaseType::Enumeration => Column::Integer(Vec::new()),
                    BaseType::Boolean => Column::Boolean(Vec::new()),
                    BaseType::String => Column::String(Vec::new()),
                };
                (name, column)
            })
            .collect();
        Trace::new(Table { time: Vec::new(), columns }, variables, every)
    }
}

impl<S: Sink> Trace<S> {
    fn new(sink: S, variables: Vec<Variable>, every: u64) -> Trace<S> {
        Trace { sink, variables, every: every.max(1), written: None, after_inputs: false }
    }

    /// Reads each row after the inputs of its point are set (without changing what the
    /// components receive; Jacobi only), as Ecos traces: an output with direct feedthrough then
    /// shows its value for the inputs at that point. By default rows are read as the step left
    /// them (libcosim's and fmpy's traces), so such an output still reflects the inputs of the
    /// point before.
    pub fn after_inputs(self) -> Trace<S> {
        Trace { after_inputs: true, ..self }
    }

    /// Where the rows went.
    pub fn into_sink(self) -> S {
        self.sink
    }

    fn write_row(&mut self, master: &mut Observed) -> Result<()> {
        if self.after_inputs {
            master.pass_inputs_ahead()?;
        }
        self.written = Some(master.time());
        let values = self.variables.iter().map(|v| master.read(v)).collect::<Result<Vec<_>>>()?;
        self.sink.row(master.time(), values)
    }
}

impl<S: Sink> Observer for Trace<S> {
    /// Writes a row at every `every`-th step.
    fn observe(&mut self, master: &mut Observed) -> Result<Flow> {
        if master.steps().is_multiple_of(self.every) {
            self.write_row(master)?;
        }
        Ok(Flow::Continue)
    }

    /// Writes the row of the last point unless it was just written, and flushes the file.
    fn finish(&mut self, master: &mut Observed) -> Result<()> {
        if self.written != Some(master.time()) {
            self.write_row(master)?;
        }
        self.sink.flush()
    }
}
