//! Fixed-step master algorithms over a [`System`].
//!
//! Time is kept as an integer step count, t_k = t_0 + k h, so that long scans accumulate no
//! floating-point drift. Before the first step, initial values are propagated through the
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
    algorithm: Algorithm,
    step: f64,
    start: f64,
    tick: u64,
    order: Vec<usize>,
}

impl<'s> Master<'s> {
    pub fn new(system: &'s mut System, algorithm: Algorithm, step: f64) -> Result<Master<'s>> {
        if !(step > 0.0 && step.is_finite()) {
            bail!("step size must be positive, got {step}");
        }
        let order = match algorithm {
            Algorithm::Jacobi => (0..system.components.len()).collect(),
            Algorithm::GaussSeidel => gauss_seidel_order(system),
        };
        let start = system.start_time;
        Ok(Master {
            system,
            algorithm,
            step,
            start,
            tick: 0,
            order,
        })
    }

    pub fn time(&self) -> f64 {
        self.start + self.tick as f64 * self.step
    }

    pub fn steps(&self) -> u64 {
        self.tick
    }

    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// Resets every instance (fmi2Reset) and initializes again, for another run with the same
    /// instances.
    pub fn reset(&mut self) -> Result<()> {
        for c in &mut self.system.components {
            c.instance
                .reset()
                .with_context(|| format!("component '{}'", c.name))?;
        }
        self.tick = 0;
        Ok(())
    }

    /// Sets up the experiment, applies the parameters, propagates initial values and leaves
    /// initialization mode.
    pub fn initialize(&mut self) -> Result<()> {
        let stop = self.system.stop_time;
        for c in &mut self.system.components {
            c.instance
                .setup_experiment(self.start, stop)
                .with_context(|| format!("component '{}'", c.name))?;
            for (v, value) in c.parameters.clone() {
                write(&mut c.instance, v.value_reference, &value)
                    .with_context(|| format!("component '{}'", c.name))?;
            }
            c.instance
                .enter_initialization_mode()
                .with_context(|| format!("component '{}'", c.name))?;
        }
        for _ in 0..self.system.components.len() {
            self.transfer_all()?;
        }
        for c in &mut self.system.components {
            c.instance
                .exit_initialization_mode()
                .with_context(|| format!("component '{}'", c.name))?;
        }
        self.transfer_all()
    }

    fn transfer(&mut self, connection: usize) -> Result<()> {
        let c = self.system.connections[connection];
        let value = self.read(&c.from)?;
        let target = &mut self.system.components[c.to.component];
        write(&mut target.instance, c.to.value_reference, &value)
            .with_context(|| format!("component '{}'", target.name))
    }

    fn transfer_all(&mut self) -> Result<()> {
        for i in 0..self.system.connections.len() {
            self.transfer(i)?;
        }
        Ok(())
    }

    fn step_component(&mut self, i: usize, t: f64) -> Result<()> {
        let c = &mut self.system.components[i];
        let s = c
            .instance
            .do_step(t, self.step)
            .with_context(|| format!("component '{}' at t = {t}", c.name))?;
        if s != fmi2_import::ffi::status::OK {
            bail!(
                "component '{}' ended the simulation at t = {t} (fmi2DoStep returned fmi2Discard)",
                c.name
            );
        }
        Ok(())
    }

    /// Advances the whole system by one step.
    pub fn step(&mut self) -> Result<()> {
        let t = self.time();
        match self.algorithm {
            Algorithm::Jacobi => {
                for i in 0..self.system.components.len() {
                    self.step_component(i, t)?;
                }
                self.transfer_all()?;
            }
            Algorithm::GaussSeidel => {
                for k in 0..self.order.len() {
                    let i = self.order[k];
                    self.step_component(i, t)?;
                    for j in 0..self.system.connections.len() {
                        if self.system.connections[j].from.component == i {
                            self.transfer(j)?;
                        }
                    }
                }
            }
        }
        self.tick += 1;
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
                c.instance
                    .get_integer(&r, &mut x)
                    .map(|_| Value::Integer(x[0]))
            }
            BaseType::Boolean => {
                let mut x = [false];
                c.instance
                    .get_boolean(&r, &mut x)
                    .map(|_| Value::Boolean(x[0]))
            }
            BaseType::String => bail!("String variables are not transferred by this master"),
        };
        value.with_context(|| format!("component '{}'", c.name))
    }

    pub fn real(&mut self, v: &Variable) -> Result<f64> {
        match self.read(v)? {
            Value::Real(x) => Ok(x),
            Value::Integer(i) => Ok(i as f64),
            Value::Boolean(b) => Ok(b as i32 as f64),
            Value::String(_) => bail!("not a number"),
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
    Ok(match value {
        Value::Real(x) => instance.set_real(&r, &[*x])?,
        Value::Integer(i) => instance.set_integer(&r, &[*i])?,
        Value::Boolean(b) => instance.set_boolean(&r, &[*b])?,
        Value::String(_) => bail!("String variables are not transferred by this master"),
    })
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
        let next = (0..n)
            .find(|&i| !done[i] && pending[i] == 0)
            .or_else(|| (0..n).find(|&i| !done[i]))
            .expect("one left");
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
