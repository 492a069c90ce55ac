//! CSV traces of a running system: the time and every output of every component (Booleans as
//! 0/1, Strings as text, Binary in lowercase hexadecimal, an array as one column per element,
//! `name[i]` or `name[i,j]` from 1 in row-major order), numbers written with full round-trip
//! precision (a Float32 as the shortest text that reads back to the same f32) so traces of two
//! masters can be compared exactly.

use crate::error::{Error, Result, fail};
use crate::observer::{Flow, Observed, Observer};
use crate::ssp::Value;
use crate::system::{System, Variable, hex};
use crate::types::Type;
use model_description::Causality;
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
            Value::Float32(x) => x.to_string(),
            Value::Boolean(b) => (b as i32).to_string(),
            Value::String(s) => s,
            Value::Binary(b) => hex(&b),
            integer => integer.integer().unwrap_or_default().to_string(),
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
    /// A Real (Float64) or Float32 output.
    Real(Vec<f64>),
    /// An Integer (Int32) or FMI 2.0 Enumeration output.
    Integer(Vec<i32>),
    /// An integer output of another width (Int8 to UInt64, an FMI 3.0 Enumeration).
    WideInteger(Vec<i128>),
    /// A Boolean output.
    Boolean(Vec<bool>),
    /// A String output.
    String(Vec<String>),
    /// A Binary output.
    Binary(Vec<Vec<u8>>),
}

impl Sink for Table {
    fn row(&mut self, time: f64, values: Vec<Value>) -> Result<()> {
        self.time.push(time);
        for ((name, column), value) in self.columns.iter_mut().zip(values) {
            match (column, value) {
                (Column::Real(c), Value::Real(x)) => c.push(x),
                (Column::Real(c), Value::Float32(x)) => c.push(f64::from(x)),
                (Column::Integer(c), Value::Integer(i)) => c.push(i),
                (Column::Boolean(c), Value::Boolean(b)) => c.push(b),
                (Column::String(c), Value::String(s)) => c.push(s),
                (Column::Binary(c), Value::Binary(b)) => c.push(b),
                (Column::WideInteger(c), v) if v.integer().is_some() => c.push(v.integer().unwrap_or_default()),
                (_, v) => fail!(Run, "{name} changed type: {v:?}"),
            }
        }
        Ok(())
    }
}

/// Every output of every component with the names of its columns (`component.variable`, or
/// `component.variable[i,j]` for each element of an array), in component and description order:
/// every name of an alias set that is an output has its column.
pub fn outputs(system: &System) -> Vec<(Vec<String>, Variable)> {
    let mut out = Vec::new();
    for (ci, c) in system.components.iter().enumerate() {
        for v in c.fmu.variables.iter().filter(|v| v.causality == Causality::Output) {
            out.push((element_names(&format!("{}.{}", c.name, v.name), &v.shape), v.variable(ci)));
        }
    }
    out
}

/// `name` for a scalar, else `name[i,j,...]` for every element, indices from 1, the last
/// running fastest (row-major, the order FMI 3.0 passes an array's values in).
fn element_names(name: &str, shape: &[u64]) -> Vec<String> {
    if shape.is_empty() {
        return vec![name.to_string()];
    }
    let mut names = Vec::new();
    let mut index = vec![1u64; shape.len()];
    if shape.contains(&0) {
        return names;
    }
    loop {
        let i: Vec<String> = index.iter().map(u64::to_string).collect();
        names.push(format!("{name}[{}]", i.join(",")));
        let Some(d) = (0..shape.len()).rev().find(|&d| index[d] < shape[d]) else { return names };
        index[d] += 1;
        index[d + 1..].fill(1);
    }
}

impl Trace<Csv> {
    /// A trace to a CSV file that records one row every `every` steps.
    pub fn create(path: &Path, system: &System, every: u64) -> Result<Trace<Csv>> {
        let mut writer = csv::Writer::from_writer(output_files::Output::create(path)?);
        let (names, variables): (Vec<Vec<String>>, Vec<Variable>) = outputs(system).into_iter().unzip();
        let mut header = vec!["time".to_string()];
        // A name may hold what XML allows and a terminal acts on (&#13;, &#10;): shown escaped,
        // so that `head trace.csv` shows the columns and nothing else.
        header.extend(names.into_iter().flatten().map(|n| crate::shown(&n).into_owned()));
        writer.write_record(&header).map_err(|e| Error::io(format!("cannot write {}", path.display()))(e.into()))?;
        Ok(Trace::new(Csv(Some(writer)), variables, every))
    }
}

impl Trace<Table> {
    /// A trace in memory that records one row every `every` steps.
    pub fn table(system: &System, every: u64) -> Trace<Table> {
        let (names, variables): (Vec<Vec<String>>, Vec<Variable>) = outputs(system).into_iter().unzip();
        let columns = names
            .into_iter()
            .zip(&variables)
            .flat_map(|(names, v)| {
                let column = || match v.base_type {
                    Type::Float64 | Type::Float32 => Column::Real(Vec::new()),
                    Type::Int32 | Type::Enumeration32 => Column::Integer(Vec::new()),
                    Type::Boolean => Column::Boolean(Vec::new()),
                    Type::String => Column::String(Vec::new()),
                    Type::Binary => Column::Binary(Vec::new()),
                    _ => Column::WideInteger(Vec::new()),
                };
                names.into_iter().map(move |name| (name, column()))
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
        let mut values = Vec::with_capacity(self.variables.len());
        for v in &self.variables {
            master.read_into(v, &mut values)?;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_array_has_a_column_per_element_in_row_major_order_from_one() {
        assert_eq!(element_names("c.x", &[]), ["c.x"]);
        assert_eq!(element_names("c.x", &[3]), ["c.x[1]", "c.x[2]", "c.x[3]"]);
        assert_eq!(element_names("c.m", &[2, 2]), ["c.m[1,1]", "c.m[1,2]", "c.m[2,1]", "c.m[2,2]"]);
        assert!(element_names("c.e", &[2, 0]).is_empty());
    }
}
