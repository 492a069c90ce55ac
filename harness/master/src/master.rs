//! The fixed-step master: keeps the time of a [`System`], initializes it, and runs the one step
//! loop, [`Master::run_until`], with a pluggable [`Algorithm`] and any number of [`Observer`]s.
//!
//! Time is kept in integer nanoseconds, t_k = (t_0 + k h) with t_0 and h whole nanoseconds, as
//! libcosim keeps it, so that long scans accumulate no floating-point drift and both masters hand
//! the FMUs the very same communication points. A run to a point off that grid
//! ([`Master::run_to`], as a container stepped by its host makes) ends with one shorter step
//! there, and goes on from it by whole steps. Before the first step, initial values are
//! propagated through the connections in initialization mode, one pass per component as
//! libcosim does.

use crate::algorithm::{Algorithm, Ended, Transfer};
use crate::error::{Result, Within, fail};
use crate::observer::{Flow, Observed, Observer};
use crate::ssp::Value;
use crate::system::{System, Variable};

/// Step loops running in this process now (campaigns run several at once).
static RUNNING: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Whether a step loop ([`Master::run_until`], [`Master::run_to`]) is running in this process.
/// A process that ends while one is (an FMU calling `exit()` inside a step) did not complete its
/// run, whatever status it ends with: the binary's exit handler asks this to say so.
pub fn run_in_progress() -> bool {
    RUNNING.load(std::sync::atomic::Ordering::SeqCst) > 0
}

/// Counts one step loop for [`run_in_progress`] while it lives, however the loop ends (an error,
/// a panic).
struct Running;

impl Running {
    fn start() -> Running {
        RUNNING.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        Running
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        RUNNING.fetch_sub(1, std::sync::atomic::Ordering::SeqCst);
    }
}

/// The step loop over one system: integer time, one algorithm, observers.
pub struct Master<'s> {
    /// The system it steps.
    pub system: &'s mut System,
    clock: Clock,
}

/// Everything of a [`Master`] but the system it steps: its algorithm and its time. A container,
/// which owns its system and steps it across many calls of its host, keeps this between them
/// ([`Master::pause`], [`Master::resume`]).
pub struct Clock {
    algorithm: Box<dyn Algorithm>,
    start_ns: i64,
    step_ns: i64,
    /// The time of the current communication point [ns].
    now_ns: i64,
    /// The steps taken so far, in base steps (a shorter last step counts as one).
    steps: u64,
    /// The latest time a step may reach [ns]: the stop time's point while `run_until` runs, the
    /// point `run_to` was given while it runs.
    limit_ns: i64,
    /// Set when a component asked to end the simulation: who, and the time the system ended at.
    ended: Option<Ended>,
}

/// Where a [`Clock`] is: what an FMU state of a container keeps of its master.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClockState {
    /// The time of the current communication point [ns].
    pub now_ns: i64,
    /// The steps taken so far.
    pub steps: u64,
    /// The component that ended the simulation, the time it reached and how it said so.
    pub ended: Option<(String, f64, String)>,
}

/// Why [`Master::run_until`] returned.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The last communication point not beyond the stop time was reached.
    StopTime,
    /// The observer with this index (in the slice given) ended the run.
    Observer(usize),
    /// A component asked to end the simulation.
    Ended(Ended),
}

/// Where a communication step came from, for the message that refuses it.
#[derive(Debug, Clone, Copy)]
pub enum StepSource<'a> {
    /// Given with the run: `--step`, or `step=` in Python.
    Given,
    /// The step size the file states (an FMU's DefaultExperiment, a system's
    /// FixedStepAlgorithm annotation).
    File(&'a std::path::Path),
    /// Chosen by the program (a study's base step), described.
    Program(&'a str),
}

impl std::fmt::Display for StepSource<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepSource::Given => write!(f, "given with --step (step= in Python)"),
            StepSource::File(path) => write!(f, "the step size {} states", path.display()),
            StepSource::Program(what) => write!(f, "{what}"),
        }
    }
}

/// `x` [s] as whole nanoseconds, the master's time quantum, if it is one up to the rounding of
/// its decimal form (a millionth of a nanosecond up to 1 s, relative beyond) and fits the clock.
fn whole_ns(x: f64) -> Option<i64> {
    let ns = (x * 1e9).round();
    (ns.is_finite() && ns.abs() <= 9e18 && (ns * 1e-9 - x).abs() <= 1e-15 * x.abs().max(1.0)).then_some(ns as i64)
}

/// The communication step `step` [s] in the master's quantum, or why it cannot be one, naming it
/// and where it came from: the one rule for every step a run is given. A step must be a whole
/// positive number of nanoseconds: one that rounds to 0 ns would make the clock stand still, and
/// one between two would make every point drift from the step asked for.
pub fn step_ns(step: f64, source: StepSource<'_>) -> Result<i64> {
    match whole_ns(step) {
        Some(ns) if ns > 0 && step > 0.0 => Ok(ns),
        _ if !(step > 0.0 && step.is_finite()) => {
            fail!(Run, "step size {step} s ({source}) is not a finite time greater than 0")
        }
        _ => fail!(
            Run,
            "step size {step:e} s ({source}) is not a whole positive number of nanoseconds, the master's time \
             quantum (nearest: {} ns)",
            (step * 1e9).round().min(9e18)
        ),
    }
}

impl<'s> Master<'s> {
    /// A master stepping `system` by `step` [s] with `algorithm` (planned here, once). A caller
    /// that knows where the step came from checks it with [`step_ns`] first, so that the
    /// message names it; here it is checked again, as chosen by the program.
    pub fn new(system: &'s mut System, mut algorithm: Box<dyn Algorithm>, step: f64) -> Result<Master<'s>> {
        let step_ns = step_ns(step, StepSource::Program("given to the master"))?;
        let start = system.start_time;
        let Some(start_ns) = whole_ns(start) else {
            fail!(Run, "start time {start} s is not a whole number of nanoseconds");
        };
        algorithm.plan(system)?;
        let clock = Clock { algorithm, start_ns, step_ns, now_ns: start_ns, steps: 0, limit_ns: i64::MAX, ended: None };
        Ok(Master { system, clock })
    }

    /// The master of `system` with the algorithm and time of a paused one.
    pub fn resume(system: &'s mut System, clock: Clock) -> Master<'s> {
        Master { system, clock }
    }

    /// Its algorithm and time, for [`Master::resume`] on the same system.
    pub fn pause(self) -> Clock {
        self.clock
    }

    /// Where the clock is, for an FMU state.
    pub fn clock_state(&self) -> ClockState {
        let c = &self.clock;
        let ended = c.ended.as_ref().map(|e| (e.component.clone(), e.time, e.how.clone()));
        ClockState { now_ns: c.now_ns, steps: c.steps, ended }
    }

    /// Puts the clock where `state` says, refused if it is before the start.
    pub fn set_clock_state(&mut self, state: &ClockState) -> Result<()> {
        if state.now_ns < self.clock.start_ns {
            fail!(Run, "a saved time of {} ns lies before the start time", state.now_ns);
        }
        self.clock.now_ns = state.now_ns;
        self.clock.steps = state.steps;
        self.clock.ended = state.ended.clone().map(|(component, time, how)| Ended { component, time, how });
        Ok(())
    }

    /// The time of the last communication point, or, once a component ended the simulation, the
    /// time that component reached.
    pub fn time(&self) -> f64 {
        self.clock.ended.as_ref().map_or_else(|| ns_to_s(self.clock.now_ns), |e| e.time)
    }

    /// Whether, and by whom, the simulation was ended before its stop time.
    pub fn ended(&self) -> Option<&Ended> {
        self.clock.ended.as_ref()
    }

    /// The communication steps taken so far.
    pub fn steps(&self) -> u64 {
        self.clock.steps
    }

    /// The time of the grid point `k` steps after the start [ns].
    fn grid_ns(&self, k: u64) -> i64 {
        self.clock.start_ns.saturating_add((k as i64).saturating_mul(self.clock.step_ns))
    }

    /// The number of steps from the start to the last communication point not beyond `stop`
    /// (allowing for 1 ns of rounding in `stop`, but for a step of 1 ns, where that would be a
    /// step beyond it).
    pub fn steps_to(&self, stop: f64) -> u64 {
        let ns = (stop * 1e9).round() - self.clock.start_ns as f64;
        if ns.is_nan() || ns < 0.0 {
            return 0;
        }
        let slack = (self.clock.step_ns - 1).min(1) as f64;
        ((ns + slack) / self.clock.step_ns as f64).floor().min(u64::MAX as f64) as u64
    }

    /// Sets the time the run ends at, which [`Master::initialize`] gives every FMU in
    /// fmi2SetupExperiment, and returns the number of steps to it from the start time: at
    /// least one, or an error naming what is wrong with it or the step.
    pub fn stop_at(&mut self, stop: f64) -> Result<u64> {
        let (start, step) = (ns_to_s(self.clock.start_ns), self.clock.step_ns as f64 / 1e9);
        if !(stop.is_finite() && stop > start) {
            fail!(Run, "stop time {stop} s is not a finite time after the start time {start} s");
        }
        let steps = self.steps_to(stop);
        if steps < 1 {
            fail!(Run, "step size {step} s is longer than the simulated interval from {start} s to {stop} s");
        }
        self.system.stop_time = Some(stop);
        Ok(steps)
    }

    /// Sets up the experiment, applies the parameters, propagates initial values and leaves
    /// initialization mode.
    pub fn initialize(&mut self) -> Result<()> {
        let stop = self.system.stop_time;
        for c in &mut self.system.components {
            c.instance.setup_experiment(self.system.start_time, stop).within(|| format!("component '{}'", c.name))?;
            for (v, value) in &c.parameters {
                c.instance.write(v, std::slice::from_ref(value)).within(|| format!("component '{}'", c.name))?;
            }
            c.instance.enter_initialization_mode().within(|| format!("component '{}'", c.name))?;
        }
        let all: Vec<usize> = (0..self.system.connections.len()).collect();
        let mut all = Transfer::new(self.system, &all);
        // Output derivatives exist only once a step can be taken (FMI 2.0 section 4.2.4): the
        // initial values pass alone.
        let derivatives = std::mem::replace(&mut self.system.input_derivatives, false);
        for _ in 0..self.system.components.len() {
            all.run(self.system)?;
        }
        self.system.input_derivatives = derivatives;
        for c in &mut self.system.components {
            c.instance.exit_initialization_mode().within(|| format!("component '{}'", c.name))?;
        }
        Ok(())
    }

    /// Ends the simulation of every component (fmi2Terminate, fmi3Terminate) once a run is over,
    /// at the stop time or where a component ended it. An error is the run's, naming the
    /// component: a run whose FMUs did not terminate cleanly did not complete.
    pub fn terminate(&mut self) -> Result<()> {
        for c in &mut self.system.components {
            c.instance.terminate().within(|| format!("component '{}': at the end of the run", c.name))?;
        }
        Ok(())
    }

    /// Sets, now, the inputs the next step would set, for observers that want outputs with
    /// direct feedthrough consistent with the inputs of the current point. What the components
    /// receive does not change; an algorithm that cannot promise that refuses.
    pub fn pass_inputs_ahead(&mut self) -> Result<()> {
        if !self.clock.algorithm.pass_ahead(self.system)? {
            fail!(Run, "the {} algorithm cannot set a step's inputs before the step", self.clock.algorithm.name());
        }
        Ok(())
    }

    /// Advances the whole system by one communication step with the algorithm: one base step,
    /// or the whole base steps the algorithm's [`Algorithm::span`] asks for, never beyond the
    /// limit of [`Master::run_until`] or [`Master::run_to`] (a step to the limit of `run_to` may
    /// be shorter than the base step). When a component asks to end the simulation the step
    /// stops there, [`Master::ended`] says so, and no further step is taken.
    pub fn step(&mut self) -> Result<()> {
        if let Some(e) = &self.clock.ended {
            fail!(Run, "the simulation was ended by component '{}' at t = {} s", e.component, e.time);
        }
        let (now, step_ns, limit) = (self.clock.now_ns, self.clock.step_ns, self.clock.limit_ns);
        let t = ns_to_s(now);
        let base = ns_to_s(now.saturating_add(step_ns)) - t;
        let whole_steps_left = (limit.saturating_sub(now) / step_ns).max(1) as u64;
        let span = self.clock.algorithm.span(self.system, t, base)?.clamp(1, whole_steps_left);
        // h from the integer grid, so that t + h lands exactly on a communication point of the
        // fixed-step run (libcosim does the same), or on the limit.
        let next = now.saturating_add((span as i64).saturating_mul(step_ns)).min(limit.max(now + 1));
        let h = ns_to_s(next) - t;
        match self.clock.algorithm.step(self.system, t, h)? {
            Some(e) => self.clock.ended = Some(e),
            None => {
                self.clock.now_ns = next;
                self.clock.steps += span;
            }
        }
        Ok(())
    }

    /// The step loop: shows the current point to every observer, then steps until the last
    /// communication point not beyond `stop` (`None`: no limit), an observer stops the run, or
    /// a component ends the simulation, showing every point reached to every observer in
    /// order. Each observer's `finish` then sees the last point.
    pub fn run_until(&mut self, stop: Option<f64>, observers: &mut [&mut dyn Observer]) -> Result<Outcome> {
        let limit = stop.map_or(i64::MAX, |s| self.grid_ns(self.steps_to(s)));
        self.run_to_ns(limit, observers)
    }

    /// The step loop of [`Master::run_until`] to the time `t` exactly: whole steps while they
    /// end at or before it, then, if `t` lies off the grid, one shorter step to it. This is what
    /// a container does in each step of its host. `t` is taken to the nearest nanosecond (a
    /// host's times are sums of floating-point steps, off whole nanoseconds by their rounding)
    /// and must not lie before the current point.
    pub fn run_to(&mut self, t: f64, observers: &mut [&mut dyn Observer]) -> Result<Outcome> {
        let ns = (t * 1e9).round();
        if !(ns.is_finite() && ns.abs() <= 9e18) {
            fail!(Run, "time {t} s lies beyond the master's clock");
        }
        let ns = ns as i64;
        if ns < self.clock.now_ns {
            fail!(Run, "time {t} s lies before the current point {} s", self.time());
        }
        self.run_to_ns(ns, observers)
    }

    fn run_to_ns(&mut self, limit: i64, observers: &mut [&mut dyn Observer]) -> Result<Outcome> {
        let _running = Running::start();
        self.clock.limit_ns = limit;
        let outcome = loop {
            if let Some(i) = self.observe(observers)? {
                break Outcome::Observer(i);
            }
            if let Some(e) = &self.clock.ended {
                break Outcome::Ended(e.clone());
            }
            if self.clock.now_ns >= limit {
                break Outcome::StopTime;
            }
            self.step()?;
        };
        self.clock.limit_ns = i64::MAX;
        for o in observers.iter_mut() {
            o.finish(&mut Observed::new(self))?;
        }
        Ok(outcome)
    }

    /// Shows the current point to every observer; the first that asked to stop, if any.
    fn observe(&mut self, observers: &mut [&mut dyn Observer]) -> Result<Option<usize>> {
        let mut stop = None;
        for (i, o) in observers.iter_mut().enumerate() {
            if o.observe(&mut Observed::new(self))? == Flow::Stop && stop.is_none() {
                stop = Some(i);
            }
        }
        Ok(stop)
    }

    /// The value of `v` now.
    pub fn read(&mut self, v: &Variable) -> Result<Value> {
        self.system.read(v)
    }

    /// The value of `v` now as a number (Booleans as 0 or 1); a String is refused.
    pub fn real(&mut self, v: &Variable) -> Result<f64> {
        let value = self.read(v)?;
        match value.number() {
            Some(x) => Ok(x),
            None => fail!(Setting, "{} is a {}, not a number", self.system.name_of(v), value.natural_type().name()),
        }
    }

    /// The value of the Boolean `v` now.
    pub fn boolean(&mut self, v: &Variable) -> Result<bool> {
        match self.read(v)? {
            Value::Boolean(b) => Ok(b),
            other => fail!(Setting, "{} is not Boolean: {other:?}", self.system.name_of(v)),
        }
    }
}

/// Nanoseconds as seconds.
fn ns_to_s(ns: i64) -> f64 {
    ns as f64 / 1e9
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::algorithm::{GaussSeidel, Jacobi};

    /// A system of no components starting at `start_time`, for the tests of the master and its
    /// algorithms.
    pub(crate) fn empty(start_time: f64) -> System {
        System {
            name: "empty".into(),
            components: Vec::new(),
            connections: Vec::new(),
            boundary: Vec::new(),
            start_time,
            stop_time: None,
            step_size: None,
            input_derivatives: false,
            warnings: Vec::new(),
            inputs: Vec::new(),
            _archive: None,
        }
    }

    /// Counts the points it sees and stops at the `stop_after`-th.
    struct Count {
        seen: Vec<f64>,
        stop_after: usize,
        finished: bool,
    }

    impl Observer for Count {
        fn observe(&mut self, m: &mut Observed) -> Result<Flow> {
            self.seen.push(m.time());
            Ok(if self.seen.len() == self.stop_after { Flow::Stop } else { Flow::Continue })
        }
        fn finish(&mut self, _m: &mut Observed) -> Result<()> {
            self.finished = true;
            Ok(())
        }
    }

    #[test]
    fn a_step_that_is_not_a_whole_positive_number_of_nanoseconds_is_refused_naming_it() {
        for step in [1e-300, 1e-16, 4e-10, 1.5e-9, 0.0, -1e-3, f64::NAN, f64::INFINITY] {
            let mut s = empty(0.0);
            let e = Master::new(&mut s, Jacobi::boxed(), step).err().unwrap_or_else(|| panic!("{step} accepted"));
            assert!(e.to_string().starts_with("step size "), "{e}");
        }
        let e = step_ns(1e-16, StepSource::Given).unwrap_err().to_string();
        assert!(e.contains("1e-16 s (given with --step (step= in Python))"), "{e}");
        assert!(e.contains("nearest: 0 ns"), "{e}");
        let e = step_ns(1e-300, StepSource::File(std::path::Path::new("x.fmu"))).unwrap_err().to_string();
        assert!(e.contains("the step size x.fmu states"), "{e}");
        assert_eq!(step_ns(0.0025, StepSource::Given).unwrap(), 2_500_000);
        assert_eq!(step_ns(1e-9, StepSource::Given).unwrap(), 1);
        assert_eq!(step_ns(7.0, StepSource::Given).unwrap(), 7_000_000_000);
    }

    #[test]
    fn a_one_nanosecond_step_lands_on_the_integer_grid_without_drift() {
        let mut s = empty(0.0);
        let mut m = Master::new(&mut s, Jacobi::boxed(), 1e-9).unwrap();
        let mut a = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
        assert_eq!(m.run_until(Some(1e-8), &mut [&mut a]).unwrap(), Outcome::StopTime);
        let expected: Vec<f64> = (0..=10).map(|k| k as f64 / 1e9).collect();
        assert_eq!(a.seen, expected);
        assert_eq!(m.steps(), 10);
    }

    #[test]
    fn steps_never_go_beyond_the_stop_time() {
        let mut s = empty(0.5);
        let mut m = Master::new(&mut s, Jacobi::boxed(), 0.4).unwrap();
        assert_eq!(m.steps_to(1.5), 2);
        assert_eq!(m.steps_to(1.3), 2);
        assert_eq!(m.steps_to(1.3 - 1e-10), 2, "1 ns of rounding is allowed");
        assert_eq!(m.steps_to(1.29), 1);
        assert_eq!(m.steps_to(0.0), 0);
        assert!(m.stop_at(0.8).is_err(), "shorter than one step");
        assert_eq!(m.stop_at(1.7).unwrap(), 3);
    }

    #[test]
    fn a_run_to_a_point_off_the_grid_ends_with_one_shorter_step_and_goes_on_by_whole_steps() {
        let mut s = empty(0.0);
        let mut m = Master::new(&mut s, Jacobi::boxed(), 0.25).unwrap();
        let mut a = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
        assert_eq!(m.run_to(0.6, &mut [&mut a]).unwrap(), Outcome::StopTime);
        assert_eq!(a.seen, [0.0, 0.25, 0.5, 0.6], "the last step is the shorter one");
        let mut b = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
        m.run_to(1.2, &mut [&mut b]).unwrap();
        assert_eq!(b.seen, [0.6, 0.85, 1.1, 1.2]);
        assert_eq!(m.steps(), 6);
        m.run_to(1.2, &mut []).unwrap();
        assert_eq!((m.time(), m.steps()), (1.2, 6), "a run to where it is takes no step");
        assert!(m.run_to(1.0, &mut []).is_err(), "a point before the current one is refused");
        let clock = m.pause();
        let m = Master::resume(&mut s, clock);
        assert_eq!(m.clock_state(), ClockState { now_ns: 1_200_000_000, steps: 6, ended: None });
    }

    #[test]
    fn every_observer_sees_every_point_and_the_first_to_stop_is_named() {
        for algorithm in [Jacobi::boxed(), GaussSeidel::boxed()] {
            let mut s = empty(0.0);
            let mut m = Master::new(&mut s, algorithm, 0.25).unwrap();
            let mut a = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
            let mut b = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
            assert_eq!(m.run_until(Some(1.0), &mut [&mut a, &mut b]).unwrap(), Outcome::StopTime);
            assert_eq!(a.seen, [0.0, 0.25, 0.5, 0.75, 1.0]);
            assert_eq!(a.seen, b.seen);
            assert!(a.finished && b.finished);
        }
        let mut s = empty(0.0);
        let mut m = Master::new(&mut s, Jacobi::boxed(), 0.25).unwrap();
        let mut a = Count { seen: Vec::new(), stop_after: usize::MAX, finished: false };
        let mut b = Count { seen: Vec::new(), stop_after: 3, finished: false };
        assert_eq!(m.run_until(None, &mut [&mut a, &mut b]).unwrap(), Outcome::Observer(1));
        assert_eq!(a.seen, [0.0, 0.25, 0.5], "all observers see the point a run stops at");
        assert_eq!(m.steps(), 2);
    }
}
