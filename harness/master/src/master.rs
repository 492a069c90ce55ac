//! Fixed-step master algorithms over a [`System`].
//!
//! Time is kept in integer nanoseconds, t_k = (t_0 + k h) with t_0 and h whole nanoseconds, as
//! libcosim keeps it, so that long scans accumulate no floating-point drift and both masters hand
//! the FMUs the very same communication points. Before the first step, initial values are propagated through the
//! connections in initialization mode, one pass per component as libcosim does.
//!
//! - Jacobi (the convention of libcosim and fmpy): all outputs at t_k are passed to the inputs,
//!   then every component steps to t_k + h.
//! - Gauss-Seidel: components step one after the other in an order that follows the connections
//!   (cycles broken in declaration order), each with the freshest outputs of those before it.

use crate::ssp::Value;
use crate::system::{System, Variable};
use anyhow::{bail, Context, Result};
use model_description::BaseType;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    Jacobi,
    GaussSeidel,
}

pub struct Master<'s> {
    pub system: &'s mut System,
    start_ns: i64,
    step_ns: i64,
    tick: u64,
    /// What one step does, in order: pass these connections, then step these components.
    /// Jacobi is one stage of everything; Gauss-Seidel one stage per component with its inputs.
    stages: Vec<(Vec<usize>, Vec<usize>)>,
    /// Set when a component asked to end the simulation: who, and the time the system ended at.
    ended: Option<Ended>,
}

/// A simulation ended by a component (fmi2Discard, then fmi2Terminated true, FMI 2.0 section
/// 4.2.3): which one, and the time it reached, its fmi2LastSuccessfulTime.
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    pub component: String,
    pub time: f64,
}

impl<'s> Master<'s> {
    pub fn new(system: &'s mut System, algorithm: Algorithm, step: f64) -> Result<Master<'s>> {
        if !(step > 0.0 && step.is_finite()) {
            bail!("step size must be positive, got {step}");
        }
        let stages = match algorithm {
            Algorithm::Jacobi => {
                vec![((0..system.connections.len()).collect(), (0..system.components.len()).collect())]
            }
            Algorithm::GaussSeidel => gauss_seidel_order(system)
                .into_iter()
                .map(|i| {
                    (
                        (0..system.connections.len()).filter(|&j| system.connections[j].to.component == i).collect(),
                        vec![i],
                    )
                })
                .collect(),
        };
        let whole_ns = |x: f64, what: &str| -> Result<i64> {
            let ns = (x * 1e9).round();
            if (ns * 1e-9 - x).abs() > 1e-15 * x.abs().max(1.0) || ns.abs() > 9e18 {
                bail!("{what} {x} s is not a whole number of nanoseconds");
            }
            Ok(ns as i64)
        };
        let start_ns = whole_ns(system.start_time, "start time")?;
        let step_ns = whole_ns(step, "step size")?;
        Ok(Master { system, start_ns, step_ns, tick: 0, stages, ended: None })
    }

    /// The time of the last communication point, or, once a component ended the simulation, the
    /// time that component reached.
    pub fn time(&self) -> f64 {
        self.ended.as_ref().map_or_else(|| self.time_at(self.tick), |e| e.time)
    }

    /// Whether, and by whom, the simulation was ended before its stop time.
    pub fn ended(&self) -> Option<&Ended> {
        self.ended.as_ref()
    }

    fn time_at(&self, tick: u64) -> f64 {
        (self.start_ns + tick as i64 * self.step_ns) as f64 / 1e9
    }

    pub fn steps(&self) -> u64 {
        self.tick
    }

    /// Sets the time the run ends at, which [`Master::initialize`] gives every FMU in
    /// fmi2SetupExperiment, and returns the number of steps to it from the start time (rounded to
    /// the nearest step): at least one, or an error naming what is wrong with it or the step.
    pub fn stop_at(&mut self, stop: f64) -> Result<u64> {
        let (start, step) = (self.time_at(0), self.step_ns as f64 / 1e9);
        if !(stop.is_finite() && stop > start) {
            bail!("stop time {stop} s is not a finite time after the start time {start} s");
        }
        let steps = ((stop - start) / step).round();
        if steps < 1.0 {
            bail!("step size {step} s is longer than the simulated interval from {start} s to {stop} s");
        }
        self.system.stop_time = Some(stop);
        Ok(steps as u64)
    }

    /// Sets up the experiment, applies the parameters, propagates initial values and leaves
    /// initialization mode.
    pub fn initialize(&mut self) -> Result<()> {
        let stop = self.system.stop_time;
        for c in &mut self.system.components {
            c.instance
                .setup_experiment(self.system.start_time, stop)
                .with_context(|| format!("component '{}'", c.name))?;
            for (v, value) in c.parameters.clone() {
                write(&mut c.instance, v.value_reference, &value).with_context(|| format!("component '{}'", c.name))?;
            }
            c.instance.enter_initialization_mode().with_context(|| format!("component '{}'", c.name))?;
        }
        let all: Vec<usize> = (0..self.system.connections.len()).collect();
        for _ in 0..self.system.components.len() {
            self.transfer(&all)?;
        }
        for c in &mut self.system.components {
            c.instance.exit_initialization_mode().with_context(|| format!("component '{}'", c.name))?;
        }
        Ok(())
    }

    /// Passes the values of the given connections: every source is read before any target is
    /// set, so that an output with direct feedthrough is never read with half-updated inputs.
    fn transfer(&mut self, connections: &[usize]) -> Result<()> {
        let values = connections
            .iter()
            .map(|&i| {
                let from = self.system.connections[i].from;
                self.read(&from)
            })
            .collect::<Result<Vec<_>>>()?;
        for (&i, value) in connections.iter().zip(values) {
            let to = self.system.connections[i].to;
            let target = &mut self.system.components[to.component];
            write(&mut target.instance, to.value_reference, &value)
                .with_context(|| format!("component '{}'", target.name))?;
        }
        Ok(())
    }

    /// Steps one component from t to t + h, h = t_{k+1} - t_k in floating point so that
    /// t + h lands exactly on the next communication point (libcosim does the same). Returns
    /// whether the component asked to end the simulation.
    fn step_component(&mut self, i: usize, t: f64, h: f64) -> Result<bool> {
        use fmi2_import::ffi::{status, status_kind};
        let c = &mut self.system.components[i];
        let what = || format!("component '{}' at t = {t}", c.name);
        let s = c.instance.do_step(t, h).with_context(what)?;
        if s != status::DISCARD {
            return Ok(false);
        }
        if !c.instance.get_boolean_status(status_kind::TERMINATED).with_context(what)? {
            bail!(
                "component '{}' discarded the step from t = {t} without asking to terminate; this master cannot \
                 repeat a step with a smaller size",
                c.name
            );
        }
        let reached = c.instance.get_real_status(status_kind::LAST_SUCCESSFUL_TIME).with_context(what)?;
        self.ended = Some(Ended { component: c.name.clone(), time: reached.clamp(t, t + h) });
        Ok(true)
    }

    /// Advances the whole system by one step. Outputs read afterwards are those the step
    /// produced; the inputs for the next step are passed at its beginning. When a component asks
    /// to end the simulation the step stops there, [`Master::ended`] says so, and no further step
    /// is taken.
    pub fn step(&mut self) -> Result<()> {
        if let Some(e) = &self.ended {
            bail!("the simulation was ended by component '{}' at t = {} s", e.component, e.time);
        }
        let t = self.time();
        let h = self.time_at(self.tick + 1) - t;
        // The stage lists are taken out while self is borrowed mutably, and always put back.
        let stages = std::mem::take(&mut self.stages);
        let mut run = || -> Result<()> {
            for (connections, components) in &stages {
                self.transfer(connections)?;
                for &i in components {
                    if self.step_component(i, t, h)? {
                        return Ok(());
                    }
                }
            }
            Ok(())
        };
        let result = run();
        self.stages = stages;
        result?;
        if self.ended.is_none() {
            self.tick += 1;
        }
        Ok(())
    }

    pub fn read(&mut self, v: &Variable) -> Result<Value> {
        let c = &mut self.system.components[v.component];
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

    pub fn real(&mut self, v: &Variable) -> Result<f64> {
        match self.read(v)? {
            Value::Real(x) => Ok(x),
            Value::Integer(i) => Ok(i as f64),
            Value::Boolean(b) => Ok(b as i32 as f64),
            Value::String(_) => bail!("{} is a String, not a number", self.system.name_of(v)),
        }
    }

    pub fn boolean(&mut self, v: &Variable) -> Result<bool> {
        match self.read(v)? {
            Value::Boolean(b) => Ok(b),
            other => bail!("{} is not Boolean: {other:?}", self.system.name_of(v)),
        }
    }
}

fn write(instance: &mut fmi2_import::Instance, vr: u32, value: &Value) -> Result<()> {
    let r = [vr];
    match value {
        Value::Real(x) => instance.set_real(&r, &[*x])?,
        Value::Integer(i) => instance.set_integer(&r, &[*i])?,
        Value::Boolean(b) => instance.set_boolean(&r, &[*b])?,
        Value::String(s) => instance.set_string(&r, &[s])?,
    }
    Ok(())
}

/// Components in connection order: Kahn's algorithm, taking the first remaining component in
/// declaration order whenever a cycle leaves none without pending inputs.
fn gauss_seidel_order(system: &System) -> Vec<usize> {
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
