//! Co-simulation algorithms: how one communication step of a [`System`] is taken.
//!
//! An algorithm is a pluggable unit, as in libcosim: the [`crate::Master`] keeps the time and calls
//! [`Algorithm::step`] once per communication step; what happens inside (which values are passed
//! when, which components step in what order) is the algorithm's alone. A new algorithm is a new
//! implementation of the trait, built from [`Transfer`] (or [`transfer`]) and [`step_component`],
//! with no change to the master or to the other algorithms.

use crate::error::{Error, Result, Within, fail};
use crate::instance::Step;
use crate::ssp::Value;
use crate::system::{Connection, System, Variable};
use crate::types::Type;

/// A simulation ended by a component (fmi2Discard, then fmi2Terminated true, FMI 2.0 section
/// 4.2.3; terminateSimulation from fmi3DoStep, FMI 3.0 section 4.2.2): which one, the time it
/// reached (its fmi2LastSuccessfulTime, lastSuccessfulTime), and how it said so.
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    /// The component's name.
    pub component: String,
    /// The time it reached [s].
    pub time: f64,
    /// How it asked ("fmi2Terminated", "terminateSimulation"), with what it logged then.
    pub how: String,
}

/// How one communication step of a system is taken; see the module documentation. `Send`, so
/// that a container can keep its master between the calls of its host.
pub trait Algorithm: Send {
    /// What the algorithm is called in reports.
    fn name(&self) -> &'static str;

    /// Prepares the steps of `system`, once, before initialization (connections and components
    /// do not change afterwards).
    fn plan(&mut self, system: &System) -> Result<()>;

    /// Advances every component of `system` from `t` to `t + h`. Outputs read afterwards are
    /// those the step produced. Returns the component that asked to end the simulation, if one
    /// did; components after it in the step are then not stepped.
    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>>;

    /// Sets, now, the inputs the next step would set at its beginning, if the algorithm can do
    /// so without changing what any component receives; returns whether it did.
    fn pass_ahead(&mut self, _system: &mut System) -> Result<bool> {
        Ok(false)
    }

    /// How many of the master's base steps h the next communication step from `t` spans (at
    /// least one; the master never steps beyond its stop time). One, unless the algorithm knows
    /// that nothing can happen for longer.
    fn span(&mut self, _system: &mut System, _t: f64, _h: f64) -> Result<u64> {
        Ok(1)
    }
}

/// Steps over what cannot matter: wraps another algorithm, which takes every step, and lets the
/// master take one long step whenever the components say, through ordinary outputs, that nothing
/// needs the base step until some later time (for example the IfpMirror's `reach_time`, when no
/// beam can come near a receiver). The long step ends on the latest base-step point not after the
/// earliest of those times and, given a boundary output (the AcquisitionCamera's `window_end`)
/// and its period, starts and ends on boundaries, so that every window near a pass is integrated
/// over the same base steps as without long steps. Components must accept variable
/// communication steps.
pub struct LongSteps {
    inner: Box<dyn Algorithm>,
    /// Outputs holding "no base step is needed before this time" [s].
    hints: Vec<Variable>,
    /// An output holding the next boundary [s], and the boundaries' period [s].
    boundary: Option<(Variable, f64)>,
}

impl LongSteps {
    /// `inner` stepping, long steps up to the earliest of `hints`, landing on `boundary`'s.
    pub fn boxed(
        inner: Box<dyn Algorithm>,
        hints: Vec<Variable>,
        boundary: Option<(Variable, f64)>,
    ) -> Box<dyn Algorithm> {
        Box::new(LongSteps { inner, hints, boundary })
    }
}

impl Algorithm for LongSteps {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn plan(&mut self, system: &System) -> Result<()> {
        for v in self.hints.iter().chain(self.boundary.as_ref().map(|(v, _)| v)) {
            if v.base_type != Type::Float64 || v.len != 1 || v.element.is_some() {
                fail!(Run, "a long-step hint must be a Real output");
            }
        }
        self.inner.plan(system)
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>> {
        self.inner.step(system, t, h)
    }

    fn pass_ahead(&mut self, system: &mut System) -> Result<bool> {
        self.inner.pass_ahead(system)
    }

    fn span(&mut self, system: &mut System, t: f64, h: f64) -> Result<u64> {
        let mut until = f64::INFINITY;
        for v in &self.hints {
            until = until.min(system.real(v)?);
        }
        if let Some((v, period)) = &self.boundary {
            let next = system.real(v)?;
            // Long steps run from boundary to boundary: from inside a window the base step, so
            // that a window begun near a pass ends as at the base step; then to the latest
            // boundary not after `until`.
            if next - t < period * (1.0 - 1e-9) || until < next {
                return Ok(1);
            }
            until = next + ((until - next) / period).floor() * period;
        }
        // Whole base steps, a nanosecond's tolerance for the rounding of `until`.
        let steps = ((until - t) / h + 1e-9).floor();
        Ok(if steps >= 1.0 { steps.min(u64::MAX as f64 / 2.0) as u64 } else { 1 })
    }
}

/// The convention of libcosim and fmpy: all outputs at t_k are passed to the inputs, then every
/// component steps to t_k + h.
#[derive(Default)]
pub struct Jacobi {
    /// Every connection, planned at [`Algorithm::plan`].
    transfer: Option<Transfer>,
    /// The inputs of the next step are set already (by [`Algorithm::pass_ahead`]). Passing
    /// them again would read outputs with direct feedthrough after those inputs changed.
    passed: bool,
}

impl Jacobi {
    /// A fresh Jacobi algorithm, as the master takes it.
    pub fn boxed() -> Box<dyn Algorithm> {
        Box::<Jacobi>::default()
    }
}

impl Algorithm for Jacobi {
    fn name(&self) -> &'static str {
        "Jacobi"
    }

    fn plan(&mut self, system: &System) -> Result<()> {
        let all: Vec<usize> = (0..system.connections.len()).collect();
        self.transfer = Some(Transfer::new(system, &all));
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>> {
        if !std::mem::take(&mut self.passed) {
            self.transfer
                .as_mut()
                .ok_or_else(|| Error::Run("Jacobi stepped before it was planned".into()))?
                .run(system)?;
        }
        for i in 0..system.components.len() {
            if let Some(e) = step_component(system, i, t, h)? {
                return Ok(Some(e));
            }
        }
        Ok(None)
    }

    fn pass_ahead(&mut self, system: &mut System) -> Result<bool> {
        if !self.passed {
            self.transfer
                .as_mut()
                .ok_or_else(|| Error::Run("Jacobi passed inputs before it was planned".into()))?
                .run(system)?;
            self.passed = true;
        }
        Ok(true)
    }
}

/// Components step one after the other in an order that follows the connections (cycles broken
/// in declaration order), each with the freshest outputs of those before it.
#[derive(Default)]
pub struct GaussSeidel {
    /// In stepping order: a component and the connections into it.
    stages: Vec<(usize, Transfer)>,
}

impl GaussSeidel {
    /// A fresh Gauss-Seidel algorithm, as the master takes it.
    pub fn boxed() -> Box<dyn Algorithm> {
        Box::<GaussSeidel>::default()
    }
}

impl Algorithm for GaussSeidel {
    fn name(&self) -> &'static str {
        "Gauss-Seidel"
    }

    fn plan(&mut self, system: &System) -> Result<()> {
        self.stages = connection_order(system)
            .into_iter()
            .map(|i| {
                let into: Vec<usize> =
                    (0..system.connections.len()).filter(|&j| system.connections[j].to.component == i).collect();
                (i, Transfer::new(system, &into))
            })
            .collect();
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>> {
        for (i, transfer) in &mut self.stages {
            transfer.run(system)?;
            if let Some(e) = step_component(system, *i, t, h)? {
                return Ok(Some(e));
            }
        }
        Ok(None)
    }
}

/// Passes the values of the given connections, and with [`System::input_derivatives`] the first
/// derivatives where both ends take them: every source is read before any target is set, so that
/// an output with direct feedthrough is never read with half-updated inputs. Plans a
/// [`Transfer`] for this one call; an algorithm that passes the same connections every step
/// keeps its `Transfer` instead.
pub fn transfer(system: &mut System, connections: &[usize]) -> Result<()> {
    Transfer::new(system, connections).run(system)
}

/// The FMI calls of one component in a batched transfer: its references
/// `refs[range.0..range.1]`, with the values in the same range of the value buffer.
struct Batch {
    component: usize,
    range: (usize, usize),
}

/// A planned [`transfer`] of a fixed set of connections, for algorithms that pass them every
/// step: Real values move with one fmi2GetReal per source component (each output read once,
/// however many inputs it feeds) and one fmi2SetReal per target component, through buffers
/// allocated here, once, so that a step allocates nothing and converts nothing. Connections of
/// other types, arrays and those converting a value (a Float32 into a Float64) go one by one
/// as [`Value`]s. All reads still come before any write.
pub struct Transfer {
    /// One fmi2GetReal per source component, into `got`.
    gets: Vec<Batch>,
    get_refs: Vec<u32>,
    got: Vec<f64>,
    /// One fmi2SetReal per target component, of `put`, gathered from `got` at `put_from`.
    sets: Vec<Batch>,
    set_refs: Vec<u32>,
    put_from: Vec<usize>,
    put: Vec<f64>,
    /// The connections of other types, and the values read from them, each connection's from
    /// `other_at`.
    others: Vec<Connection>,
    other_values: Vec<Value>,
    other_at: Vec<usize>,
    /// The Real connections that carry derivatives when [`System::input_derivatives`] is on
    /// (read at each run, since it can be switched between runs), and their rates.
    rated: Vec<Connection>,
    rates: Vec<f64>,
}

impl Transfer {
    /// Plans the transfer of `connections` (indices into `system.connections`), in their order
    /// within each component's batch.
    pub fn new(system: &System, connections: &[usize]) -> Transfer {
        let real = |v: &Variable| v.base_type == Type::Float64 && v.len == 1 && v.element.is_none();
        let (reals, others): (Vec<Connection>, Vec<Connection>) =
            connections.iter().map(|&i| system.connections[i]).partition(|c| real(&c.from) && real(&c.to));
        let (mut gets, mut get_refs) = (Vec::new(), Vec::new());
        // Each connection's place in `got`: an output feeding several inputs is read once.
        let mut slot = vec![0; reals.len()];
        for group in by_component(&reals, |c| c.from) {
            let first = get_refs.len();
            for &k in &group {
                let vr = reals[k].from.value_reference;
                slot[k] = match get_refs[first..].iter().position(|&r| r == vr) {
                    Some(at) => first + at,
                    None => {
                        get_refs.push(vr);
                        get_refs.len() - 1
                    }
                };
            }
            gets.push(Batch { component: reals[group[0]].from.component, range: (first, get_refs.len()) });
        }
        let (mut sets, mut set_refs, mut put_from) = (Vec::new(), Vec::new(), Vec::new());
        for group in by_component(&reals, |c| c.to) {
            let first = set_refs.len();
            set_refs.extend(group.iter().map(|&k| reals[k].to.value_reference));
            put_from.extend(group.iter().map(|&k| slot[k]));
            sets.push(Batch { component: reals[group[0]].to.component, range: (first, set_refs.len()) });
        }
        Transfer {
            got: vec![0.0; get_refs.len()],
            put: vec![0.0; set_refs.len()],
            gets,
            get_refs,
            sets,
            set_refs,
            put_from,
            rated: reals.iter().copied().filter(|c| c.derivatives).collect(),
            rates: Vec::new(),
            other_values: Vec::with_capacity(others.len()),
            other_at: Vec::with_capacity(others.len() + 1),
            others,
        }
    }

    /// Passes the values (and rates) of the planned connections.
    pub fn run(&mut self, system: &mut System) -> Result<()> {
        let derivatives = system.input_derivatives && !self.rated.is_empty();
        for b in &self.gets {
            let c = &mut system.components[b.component];
            let (from, to) = b.range;
            c.instance
                .get_float64(&self.get_refs[from..to], &mut self.got[from..to])
                .within(|| format!("component '{}'", c.name))?;
        }
        self.other_values.clear();
        self.other_at.clear();
        for c in &self.others {
            self.other_at.push(self.other_values.len());
            system.read_into(&c.from, &mut self.other_values)?;
        }
        self.other_at.push(self.other_values.len());
        self.rates.clear();
        if derivatives {
            for c in &self.rated {
                self.rates.push(system.read_rate(&c.from)?);
            }
        }
        for (x, &from) in self.put.iter_mut().zip(&self.put_from) {
            *x = self.got[from];
        }
        for b in &self.sets {
            let c = &mut system.components[b.component];
            let (from, to) = b.range;
            c.instance
                .set_float64(&self.set_refs[from..to], &self.put[from..to])
                .within(|| format!("component '{}'", c.name))?;
        }
        for (k, c) in self.others.iter().enumerate() {
            let values = &mut self.other_values[self.other_at[k]..self.other_at[k + 1]];
            if c.from.base_type != c.to.base_type {
                for x in values.iter_mut() {
                    *x = c.to.base_type.widen(x);
                }
            }
            system.write_values(&c.to, values)?;
        }
        for (c, &rate) in self.rated.iter().zip(&self.rates) {
            system.write_rate(&c.to, rate)?;
        }
        Ok(())
    }
}

/// The indices of `connections` grouped by the component at their `end`, components in index
/// order, connections in their order within each group (the sort is stable).
fn by_component(connections: &[Connection], end: fn(&Connection) -> Variable) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..connections.len()).collect();
    order.sort_by_key(|&k| end(&connections[k]).component);
    let component = |k: &usize| end(&connections[*k]).component;
    order.chunk_by(|a, b| component(a) == component(b)).map(<[usize]>::to_vec).collect()
}

/// Steps one component from t to t + h ([`Instance::step`](crate::instance::Instance::step)
/// says what the master accepts of a step), showing the user what a warning said.
pub fn step_component(system: &mut System, i: usize, t: f64, h: f64) -> Result<Option<Ended>> {
    let c = &mut system.components[i];
    let step = c.instance.step(&c.name, t, h).map_err(|e| match e {
        Error::Call { .. } => e.within(format!("component '{}' at t = {t}", c.name)),
        other => other,
    })?;
    match step {
        Step::Taken { warned: false } => Ok(None),
        Step::Taken { warned: true } => {
            // A warning does not stop the run, but the user must see it: once per process for each
            // component and message, since campaigns run the same system many times.
            // What is remembered is bounded too: an FMU warning with a new text every step would
            // otherwise grow it (and the time to search it) with the run.
            const MOST_SAID: usize = 256;
            static SAID: std::sync::Mutex<Vec<(String, String)>> = std::sync::Mutex::new(Vec::new());
            for m in c.instance.take_log() {
                let mut said = SAID.lock().unwrap_or_else(|e| e.into_inner());
                let key = (c.name.clone(), m);
                if said.len() > MOST_SAID {
                    break;
                }
                if !said.contains(&key) {
                    if said.len() == MOST_SAID {
                        eprintln!("warning: {MOST_SAID} different warnings said; no further ones are");
                    } else {
                        eprintln!("warning: component '{}' at t = {t} s: {}", crate::shown(&key.0), key.1);
                    }
                    said.push(key);
                }
            }
            Ok(None)
        }
        Step::Ended { at, signal } => {
            let said = c.instance.take_log();
            let how = if said.is_empty() { signal.to_string() } else { format!("{signal}: {}", said.join("; ")) };
            Ok(Some(Ended { component: c.name.clone(), time: at, how }))
        }
    }
}

/// Components in connection order: Kahn's algorithm, taking the first remaining component in
/// declaration order whenever a cycle leaves none without pending inputs.
fn connection_order(system: &System) -> Vec<usize> {
    let n = system.components.len();
    let mut pending = vec![0usize; n];
    for c in &system.connections {
        if c.from.component != c.to.component {
            pending[c.to.component] += 1;
        }
    }
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let next =
            (0..n).find(|&i| !done[i] && pending[i] == 0).or_else(|| (0..n).find(|&i| !done[i])).expect("one left");
        done[next] = true;
        order.push(next);
        for c in &system.connections {
            if c.from.component == next && c.to.component != next && !done[c.to.component] {
                pending[c.to.component] = pending[c.to.component].saturating_sub(1);
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transfer_reads_each_output_once_and_calls_each_component_once_per_direction() {
        let v = |component, value_reference, base_type| Variable {
            component,
            value_reference,
            base_type,
            len: 1,
            element: None,
        };
        let real = |component, value_reference| v(component, value_reference, Type::Float64);
        let connection = |from, to, derivatives| Connection { from, to, derivatives };
        let system = System {
            connections: vec![
                connection(real(0, 1), real(1, 10), false),
                connection(real(0, 1), real(2, 10), false),
                connection(real(2, 2), real(1, 11), true),
                connection(v(0, 3, Type::Int32), v(1, 12, Type::Int32), false),
                connection(real(0, 4), real(1, 13), false),
            ],
            ..crate::master::tests::empty(0.0)
        };
        let t = Transfer::new(&system, &[0, 1, 2, 3, 4]);
        let batches = |b: &[Batch]| b.iter().map(|b| (b.component, b.range)).collect::<Vec<_>>();
        assert_eq!(batches(&t.gets), [(0, (0, 2)), (2, (2, 3))]);
        assert_eq!(t.get_refs, [1, 4, 2], "p0's output 1 feeds two inputs and is read once");
        assert_eq!(batches(&t.sets), [(1, (0, 3)), (2, (3, 4))]);
        assert_eq!(t.set_refs, [10, 11, 13, 10]);
        assert_eq!(t.put_from, [0, 2, 1, 0]);
        assert_eq!(t.others, [system.connections[3]], "an Integer connection goes as a Value");
        assert_eq!(t.rated, [system.connections[2]]);
    }
}
