//! Co-simulation algorithms: how one communication step of a [`System`] is taken.
//!
//! An algorithm is a pluggable unit, as in libcosim: the [`crate::Master`] keeps the time and calls
//! [`Algorithm::step`] once per communication step; what happens inside (which values are passed
//! when, which components step in what order) is the algorithm's alone. A new algorithm is a new
//! implementation of the trait, built from [`transfer`] and [`step_component`], with no change to
//! the master or to the other algorithms.

use crate::error::{Result, Within, fail};
use crate::system::{System, Variable};

/// A simulation ended by a component (fmi2Discard, then fmi2Terminated true, FMI 2.0 section
/// 4.2.3): which one, and the time it reached, its fmi2LastSuccessfulTime.
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    /// The component's name.
    pub component: String,
    /// Its fmi2LastSuccessfulTime [s].
    pub time: f64,
}

/// How one communication step of a system is taken; see the module documentation.
pub trait Algorithm {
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
            if v.base_type != model_description::BaseType::Real {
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
    connections: Vec<usize>,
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
        self.connections = (0..system.connections.len()).collect();
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>> {
        if !std::mem::take(&mut self.passed) {
            transfer(system, &self.connections)?;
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
            transfer(system, &self.connections)?;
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
    stages: Vec<(usize, Vec<usize>)>,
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
            .map(|i| (i, (0..system.connections.len()).filter(|&j| system.connections[j].to.component == i).collect()))
            .collect();
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<Option<Ended>> {
        for (i, connections) in &self.stages {
            transfer(system, connections)?;
            if let Some(e) = step_component(system, *i, t, h)? {
                return Ok(Some(e));
            }
        }
        Ok(None)
    }
}

/// Passes the values of the given connections, and with [`System::input_derivatives`] the first
/// derivatives where both ends take them: every source is read before any target is set, so that
/// an output with direct feedthrough is never read with half-updated inputs.
pub fn transfer(system: &mut System, connections: &[usize]) -> Result<()> {
    let values = connections
        .iter()
        .map(|&i| {
            let c = system.connections[i];
            let rate = if system.input_derivatives && c.derivatives { Some(system.read_rate(&c.from)?) } else { None };
            Ok((system.read(&c.from)?, rate))
        })
        .collect::<Result<Vec<_>>>()?;
    for (&i, (value, rate)) in connections.iter().zip(values) {
        let to = system.connections[i].to;
        system.write(&to, &value)?;
        if let Some(rate) = rate {
            system.write_rate(&to, rate)?;
        }
    }
    Ok(())
}

/// Steps one component from t to t + h. A component that discards the step must ask to
/// terminate (this master cannot repeat a step with a smaller size); its
/// fmi2LastSuccessfulTime is then the time the simulation ended at. fmi2Pending is refused:
/// the master passes no stepFinished callback, which tells an FMU to step synchronously.
pub fn step_component(system: &mut System, i: usize, t: f64, h: f64) -> Result<Option<Ended>> {
    use fmi2_import::ffi::{status, status_kind};
    let c = &mut system.components[i];
    let what = || format!("component '{}' at t = {t}", c.name);
    let s = match c.instance.do_step(t, h) {
        Err(e) if e.status == status::PENDING => fail!(
            Fmu,
            "component '{}' answered fmi2DoStep from t = {t} with fmi2Pending (an asynchronous step); this master \
             steps synchronously and gives no stepFinished callback, so it cannot wait for the step to finish",
            c.name
        ),
        other => other.within(what)?,
    };
    if s == status::WARNING {
        // A warning does not stop the run, but the user must see it: once per process for each
        // component and message, since campaigns run the same system many times.
        static SAID: std::sync::Mutex<Vec<(String, String)>> = std::sync::Mutex::new(Vec::new());
        for m in c.instance.take_log() {
            let mut said = SAID.lock().unwrap_or_else(|e| e.into_inner());
            let key = (c.name.clone(), m.message);
            if !said.contains(&key) {
                eprintln!("warning: component '{}' at t = {t} s: {}", key.0, key.1);
                said.push(key);
            }
        }
    }
    if s != status::DISCARD {
        return Ok(None);
    }
    if !c.instance.get_boolean_status(status_kind::TERMINATED).within(what)? {
        fail!(
            Fmu,
            "component '{}' discarded the step from t = {t} without asking to terminate; this master cannot \
             repeat a step with a smaller size",
            c.name
        );
    }
    let reached = c.instance.get_real_status(status_kind::LAST_SUCCESSFUL_TIME).within(what)?;
    Ok(Some(Ended { component: c.name.clone(), time: reached.clamp(t, t + h) }))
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
