//! The container FMU: an SSP system run by lisa-acq's master inside each step of its host.
//!
//! A system simulator that steps at 10 Hz cannot run the acquisition's fast loop, whose camera
//! needs a step of 2.5 ms; a container can. Its binary is built once, for every system: it learns
//! its variables and its system when it is instantiated, from the `resources/` of its archive
//! (`container-description`). In each of its host's steps it sets the components' inputs from
//! its own, runs the system with the master's one step loop, algorithm and step, as
//! `lisa-acq simulate` would, to the host's communication point (the last inner step shorter
//! where the host's step is not a multiple of the inner one), and reads the components' outputs
//! into its own. The timeline of each arm of an acquisition system is followed at every inner
//! step, as `lisa-acq run` follows it, so a host stepping at 1 s sees each phase at the time it
//! happened. Each instance loads its own copy of the system and its FMUs, which go, with the
//! files they were unpacked into, when it is freed; no state is kept per process.
//!
//! The FMI glue is the export layers' (`fmi2-export`, `fmi3-export`), as for every lisa-acq FMU:
//! this crate is a [`Model`] whose [`Values`] come from the description instead of a generated
//! struct.

#![warn(missing_docs)]
#![forbid(unsafe_code)]
use acquisition_timeline::{Timeline, Watch};
use container_description::{Description, SYSTEM, Shows, Start};
use fmi2_export::{BaseType, Causality, Interface, Model, ModelError, Resources, StepOutcome, Variability, Variables};
use master::master::{Clock, ClockState};
use master::{Conformance, Flow, Master, Observed, Outcome, Setting, System, Value, Variable};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::path::PathBuf;
use std::sync::Arc;

/// What an instance knows of its container beyond its values: the description, the interface
/// it implies, and where the system is.
#[derive(Debug)]
struct Setup {
    description: Description,
    interface: Interface,
    resources: PathBuf,
}

/// The interface of variables that belong to no container yet (a state being deserialized):
/// no variable, so nothing can be read or set through it.
static NO_INTERFACE: Interface = Interface {
    model_identifier: Cow::Borrowed(""),
    guid: Cow::Borrowed(""),
    table: Cow::Borrowed(&[]),
    log_categories: Cow::Borrowed(&[]),
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
};

/// The container's variables: one value per variable of its description, of its type.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Values {
    /// Not part of a serialized state: the instance restoring one lends it ([`Variables::adopt`]).
    #[serde(skip)]
    setup: Option<Arc<Setup>>,
    values: Vec<Start>,
}

impl Values {
    fn real(&self, vr: u32) -> Option<f64> {
        match self.values.get(vr as usize) {
            Some(Start::Real(x)) => Some(*x),
            _ => None,
        }
    }
}

/// The value a variable of type `t` has before anything is computed.
fn zero(t: BaseType) -> Start {
    match t {
        BaseType::Real => Start::Real(0.0),
        BaseType::Integer | BaseType::Enumeration => Start::Integer(0),
        BaseType::Boolean => Start::Boolean(false),
        BaseType::String => Start::String(String::new()),
    }
}

impl Variables for Values {
    fn interface(&self) -> &Interface {
        self.setup.as_ref().map_or(&NO_INTERFACE, |s| &s.interface)
    }

    fn instantiate(resources: Resources) -> Result<Self, ModelError> {
        let resources = resources.ok_or(
            "no resource location a container can read (fmuResourceLocation must be a file: URI, resourcePath a \
             directory): the container's system and description are there",
        )?;
        // The master's temporary directories reach std::thread::current on the host's threads.
        fmi2_export::keep_loaded();
        let description = Description::read(resources)?;
        let values =
            description.variables.iter().map(|v| v.start.clone().unwrap_or_else(|| zero(v.info.base_type))).collect();
        let interface = description.interface();
        let setup = Setup { description, interface, resources: resources.to_path_buf() };
        Ok(Values { setup: Some(Arc::new(setup)), values })
    }

    fn adopt(&mut self, current: &Self) {
        self.setup = current.setup.clone();
    }

    fn consistent(&self) -> bool {
        let table = &self.interface().table;
        table.len() == self.values.len()
            && table.iter().zip(&self.values).all(|(i, v)| same_type(&zero(i.base_type), v))
    }

    fn get_real(&self, vr: u32) -> f64 {
        self.real(vr).unwrap_or(f64::NAN)
    }
    fn set_real(&mut self, vr: u32, value: f64) {
        self.values[vr as usize] = Start::Real(value);
    }
    fn get_integer(&self, vr: u32) -> i32 {
        match self.values.get(vr as usize) {
            Some(Start::Integer(x)) => *x,
            _ => 0,
        }
    }
    fn set_integer(&mut self, vr: u32, value: i32) {
        self.values[vr as usize] = Start::Integer(value);
    }
    fn get_boolean(&self, vr: u32) -> bool {
        matches!(self.values.get(vr as usize), Some(Start::Boolean(true)))
    }
    fn set_boolean(&mut self, vr: u32, value: bool) {
        self.values[vr as usize] = Start::Boolean(value);
    }
    fn get_string(&self, vr: u32) -> &str {
        match self.values.get(vr as usize) {
            Some(Start::String(s)) => s,
            _ => "",
        }
    }
    fn set_string(&mut self, vr: u32, value: String) {
        self.values[vr as usize] = Start::String(value);
    }
}

/// Whether two values are of one type.
fn same_type(a: &Start, b: &Start) -> bool {
    std::mem::discriminant(a) == std::mem::discriminant(b)
}

/// A container variable and the component variable it stands for.
#[derive(Debug, Clone, Copy)]
struct Bound {
    /// The container's value reference.
    vr: u32,
    /// The component's variable.
    inner: Variable,
}

/// An arm of the system followed inside, at every inner step.
struct Followed {
    watch: Watch,
    light_time: f64,
    timeline: Timeline,
    /// The container's outputs that show it: value reference and what.
    shown: Vec<(u32, Shows)>,
}

/// Follows the arms' timelines at every communication point of the system.
struct Following<'a>(&'a mut [Followed]);

impl master::Observer for Following<'_> {
    fn observe(&mut self, m: &mut Observed) -> master::Result<Flow> {
        for arm in self.0.iter_mut() {
            arm.timeline.observe(&arm.watch, m, arm.light_time)?;
        }
        Ok(Flow::Continue)
    }
}

/// A running container: its system, the master's clock between the host's steps, and which of
/// its variables pass into the system and out of it.
pub struct Container {
    setup: Arc<Setup>,
    system: System,
    /// Taken while a step runs.
    clock: Option<Clock>,
    /// The inputs and tunable parameters, set on the components when they change.
    into: Vec<Bound>,
    /// The outputs, read from the components after every step.
    out_of: Vec<Bound>,
    /// What each of `into` was last set to on its component (`None`: not yet, or not since a
    /// state was restored).
    written: Vec<Option<Start>>,
    /// The arms of the description, as far as their timelines have come.
    arms: Vec<Followed>,
}

/// What an FMU state holds of a container: where its master is, every component's own
/// serialized FMU state and the arms' timelines.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Saved {
    clock: ClockState,
    components: Vec<Vec<u8>>,
    timelines: Vec<Timeline>,
}

/// A component's value as the container's variable of type `t` holds it; `None` where it does
/// not fit (a component answering outside its declared type).
fn as_start(t: BaseType, value: Value) -> Option<Start> {
    Some(match (t, value) {
        (BaseType::Real, Value::Real(x)) => Start::Real(x),
        (BaseType::Real, Value::Float32(x)) => Start::Real(x as f64),
        (BaseType::Integer | BaseType::Enumeration, v) => match v {
            Value::Integer(x) => Start::Integer(x),
            Value::Int8(x) => Start::Integer(x.into()),
            Value::UInt8(x) => Start::Integer(x.into()),
            Value::Int16(x) => Start::Integer(x.into()),
            Value::UInt16(x) => Start::Integer(x.into()),
            _ => return None,
        },
        (BaseType::Boolean, Value::Boolean(b)) => Start::Boolean(b),
        (BaseType::String, Value::String(s)) => Start::String(s),
        _ => return None,
    })
}

impl Container {
    /// Sets on the components every input and tunable parameter that changed since it was
    /// last set there.
    fn pass_in(&mut self, v: &Values) -> Result<(), ModelError> {
        for (b, written) in self.into.iter().zip(&mut self.written) {
            let value = &v.values[b.vr as usize];
            if written.as_ref() != Some(value) {
                let converted = value.value().to_type(b.inner.base_type)?;
                self.system.write(&b.inner, &converted)?;
                *written = Some(value.clone());
            }
        }
        Ok(())
    }

    /// Runs `f` on the master of the system, with its clock, and the arms followed.
    fn with_master<T>(
        &mut self,
        f: impl FnOnce(&mut Master, &mut [Followed]) -> master::Result<T>,
    ) -> Result<T, ModelError> {
        let clock = self.clock.take().ok_or("the container's master was lost in a failed step")?;
        let mut m = Master::resume(&mut self.system, clock);
        let result = f(&mut m, &mut self.arms);
        self.clock = Some(m.pause());
        Ok(result?)
    }
}

impl Model for Container {
    type Variables = Values;
    type Saved = Saved;

    fn initialize(v: &Values, start_time: f64) -> Result<Self, ModelError> {
        let setup = v.setup.clone().ok_or("the container has no description")?;
        let d = &setup.description;
        let settings: Vec<Setting> = d
            .variables
            .iter()
            .filter(|x| x.info.causality != Causality::Output)
            .flat_map(|x| {
                let value = v.values[x.info.value_reference as usize].value();
                x.targets.iter().map(move |t| Setting::new(&t.component, &t.variable, value.clone()))
            })
            .collect();
        let mut system = System::load(&setup.resources.join(SYSTEM), &[], &settings, Conformance::Lenient)?;
        d.coupling.apply(&mut system);
        system.start_time = start_time;
        // The host holds the container to its stop time; the components, stepped to the host's
        // points, need none of their own.
        system.stop_time = None;
        let (mut into, mut out_of) = (Vec::new(), Vec::new());
        for x in &d.variables {
            for t in &x.targets {
                let bound = Bound { vr: x.info.value_reference, inner: system.variable(&t.path())? };
                match x.info.causality {
                    Causality::Output => out_of.push(bound),
                    Causality::Input => into.push(bound),
                    Causality::Parameter if x.info.variability == Variability::Tunable => into.push(bound),
                    _ => {}
                }
            }
        }
        let mut arms = d
            .arms
            .iter()
            .map(|a| {
                Ok(Followed {
                    watch: Watch::of(&system, a.scanner, a.waiter)?,
                    light_time: acquisition_timeline::light_time(
                        &system,
                        &acquisition_timeline::naming::link(a.scanner, a.waiter),
                    )?,
                    timeline: Timeline::default(),
                    shown: Vec::new(),
                })
            })
            .collect::<master::Result<Vec<_>>>()?;
        for x in &d.variables {
            if let Some(derived) = x.derived {
                arms[derived.arm as usize].shown.push((x.info.value_reference, derived.shows));
            }
        }
        let mut m = Master::new(&mut system, d.coupling.algorithm(), d.step)?;
        m.initialize()?;
        let clock = Some(m.pause());
        // The settings put every input and parameter on its component at initialization.
        let written = into.iter().map(|b| Some(v.values[b.vr as usize].clone())).collect();
        Ok(Container { setup, system, clock, into, out_of, written, arms })
    }

    fn calculate_values(&self, _: &mut Values, _: f64) {}

    fn update(&mut self, v: &mut Values, _time: f64) -> Result<(), ModelError> {
        self.pass_in(v)?;
        for b in &self.out_of {
            let t = self.setup.interface.table[b.vr as usize].base_type;
            let value = self.system.read(&b.inner)?;
            v.values[b.vr as usize] = as_start(t, value).ok_or_else(|| {
                format!("{} answered a value that is not of its type", self.setup.interface.table[b.vr as usize].name)
            })?;
        }
        for arm in &self.arms {
            for &(vr, shows) in &arm.shown {
                v.values[vr as usize] = match shows {
                    Shows::Time(phase) => Start::Real(arm.timeline.at(phase).unwrap_or(-1.0)),
                    Shows::LinkState => Start::Integer(arm.timeline.link_state()),
                };
            }
        }
        Ok(())
    }

    fn do_step(&mut self, v: &mut Values, _rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        self.pass_in(v)?;
        let outcome = self.with_master(|m, arms| m.run_to(time + step, &mut [&mut Following(arms)]))?;
        Ok(match outcome {
            Outcome::Ended(e) => StepOutcome::Terminate(format!(
                "component '{}' of the system ended the simulation at t = {} s ({})",
                e.component, e.time, e.how
            )),
            Outcome::StopTime | Outcome::Observer(_) => StepOutcome::Continue,
        })
    }

    fn save(&mut self, _: &Values) -> Result<Saved, ModelError> {
        if !self.setup.description.can_serialize_state {
            return Err("a component of the system cannot serialize its FMU state, so the container cannot".into());
        }
        let clock = self.with_master(|m, _| Ok(m.clock_state()))?;
        let components =
            self.system.components.iter_mut().map(|c| c.instance.save_state()).collect::<Result<_, _>>()?;
        let timelines = self.arms.iter().map(|a| a.timeline).collect();
        Ok(Saved { clock, components, timelines })
    }

    fn restore(live: Option<Self>, saved: &Saved, v: &Values, start_time: f64) -> Result<Self, ModelError> {
        let mut c = match live {
            Some(c) => c,
            None => Container::initialize(v, start_time)?,
        };
        if saved.components.len() != c.system.components.len() || saved.timelines.len() != c.arms.len() {
            return Err("the FMU state holds another number of components or arms than the system".into());
        }
        for (component, bytes) in c.system.components.iter_mut().zip(&saved.components) {
            component.instance.restore_state(bytes)?;
        }
        c.with_master(|m, _| m.set_clock_state(&saved.clock))?;
        c.arms.iter_mut().zip(&saved.timelines).for_each(|(a, t)| a.timeline = *t);
        // The components' inputs are now the state's: each is set again at the next step.
        c.written.iter_mut().for_each(|w| *w = None);
        Ok(c)
    }
}

fmi2_export::export_fmi2!(Container);
fmi3_export::export_fmi3!(Container);
