//! One FMU instance: the FMI 2.0 state machine, the logger, and the serializable core
//! (everything an FMU state snapshot holds).

use crate::ffi::*;
use crate::{BaseType, Causality, Model, Variables};
use serde::{Deserialize, Serialize};
use std::cell::UnsafeCell;
use std::collections::HashSet;
use std::ffi::{CStr, CString};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// States of the FMI 2.0 Co-Simulation state machine (standard, section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    const fn bit(self) -> u32 {
        1 << self as u32
    }
}

const INSTANTIATED: u32 = State::Instantiated.bit();
const INIT: u32 = State::InitializationMode.bit();
const COMPLETE: u32 = State::StepComplete.bit();
const IN_PROGRESS: u32 = State::StepInProgress.bit();
const FAILED: u32 = State::StepFailed.bit();
const CANCELED: u32 = State::StepCanceled.bit();
const TERMINATED: u32 = State::Terminated.bit();
const ERROR: u32 = State::Error.bit();
const FATAL: u32 = State::Fatal.bit();

/// An FMI function, with the states it may be called in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// fmi2SetDebugLogging.
    SetDebugLogging,
    /// fmi2FreeInstance.
    FreeInstance,
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean or fmi2GetString, by the type.
    Get(BaseType),
    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean or fmi2SetString, by the type.
    Set(BaseType),
    /// fmi2GetFMUstate.
    GetFmuState,
    /// fmi2SetFMUstate.
    SetFmuState,
    /// fmi2FreeFMUstate.
    FreeFmuState,
    /// fmi2SerializedFMUstateSize.
    SerializedFmuStateSize,
    /// fmi2SerializeFMUstate.
    SerializeFmuState,
    /// fmi2DeSerializeFMUstate.
    DeSerializeFmuState,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives.
    GetRealOutputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2CancelStep.
    CancelStep,
    /// fmi2GetRealStatus, fmi2GetIntegerStatus, fmi2GetBooleanStatus or fmi2GetStringStatus.
    GetStatus(BaseType),
    /// fmi2GetStatus.
    GetDoStepStatus,
}

impl Call {
    /// The function's name in the standard, for messages.
    pub fn name(self) -> &'static str {
        use BaseType as T;
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::Get(T::Real) => "fmi2GetReal",
            Call::Get(T::Integer | T::Enumeration) => "fmi2GetInteger",
            Call::Get(T::Boolean) => "fmi2GetBoolean",
            Call::Get(T::String) => "fmi2GetString",
            Call::Set(T::Real) => "fmi2SetReal",
            Call::Set(T::Integer | T::Enumeration) => "fmi2SetInteger",
            Call::Set(T::Boolean) => "fmi2SetBoolean",
            Call::Set(T::String) => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetDoStepStatus => "fmi2GetStatus",
            Call::GetStatus(T::Real) => "fmi2GetRealStatus",
            Call::GetStatus(T::Integer | T::Enumeration) => "fmi2GetIntegerStatus",
            Call::GetStatus(T::Boolean) => "fmi2GetBooleanStatus",
            Call::GetStatus(T::String) => "fmi2GetStringStatus",
        }
    }

    /// The states in which the standard allows this call (FMI 2.0 section 4.2.4).
    const fn allowed(self) -> u32 {
        let everywhere_but_fatal =
            INSTANTIATED | INIT | COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED | ERROR;
        match self {
            Call::SetDebugLogging => everywhere_but_fatal,
            Call::FreeInstance => everywhere_but_fatal | FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => COMPLETE | FAILED,
            Call::Reset => INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Call::Get(_) | Call::GetDirectionalDerivative => INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Call::Set(_) | Call::SetRealInputDerivatives => INSTANTIATED | INIT | COMPLETE,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Call::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Call::DoStep => COMPLETE,
            Call::CancelStep => IN_PROGRESS,
            Call::GetStatus(_) | Call::GetDoStepStatus => COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED,
        }
    }

    /// Whether the standard allows this call in `state`.
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}

/// Everything that makes up the simulation state of an instance: what fmi2GetFMUstate saves and
/// fmi2SerializeFMUstate writes out.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound(serialize = "", deserialize = ""))]
pub struct Core<M: Model> {
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub vars: M::Variables,
    pub model: Option<M>,
    /// A parameter changed since `model` was built.
    pub needs_initialize: bool,
    /// An input or parameter changed since the outputs were calculated.
    pub dirty: bool,
    pub terminated: bool,
    pub last_step_status: Fmi2Status,
}

impl<M: Model> Core<M> {
    pub fn new() -> Self {
        Core {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            vars: M::Variables::default(),
            model: None,
            needs_initialize: true,
            dirty: true,
            terminated: false,
            last_step_status: status::OK,
        }
    }

    /// Builds the model from the current parameters if they changed since it was last built.
    pub fn ensure_model(&mut self) -> Result<(), String> {
        if self.model.is_none() || self.needs_initialize {
            self.model = Some(M::initialize(&self.vars, self.start_time).map_err(|e| e.to_string())?);
            self.needs_initialize = false;
            self.dirty = true;
        }
        Ok(())
    }

    /// Brings outputs and calculated parameters up to date before they are read.
    pub fn refresh(&mut self) -> Result<(), String> {
        match self.state {
            State::InitializationMode => self.ensure_model()?,
            State::StepComplete => {}
            _ => return Ok(()),
        }
        if self.dirty {
            if let Some(model) = &self.model {
                model.calculate_values(&mut self.vars, self.time);
                finite(&self.vars)?;
            }
            self.dirty = false;
        }
        Ok(())
    }
}

/// Every Real the model computes (outputs, locals, calculated parameters) is finite, or the
/// call is an error naming the first that is not: a value the description accepts for which the
/// physics cannot be computed (a sensor power of 1e300 W gives an infinite signal) must not pass
/// on as a NaN with fmi2OK. Inputs and parameters are checked finite when they are set.
pub fn finite<V: Variables>(v: &V) -> Result<(), String> {
    let computed = V::TABLE
        .iter()
        .filter(|i| i.base_type == BaseType::Real && !matches!(i.causality, Causality::Input | Causality::Parameter));
    for info in computed {
        let x = v.get_real(info.value_reference);
        if !x.is_finite() {
            return Err(format!(
                "{} came out {x} for the inputs and parameters given: the model cannot be computed there",
                info.name
            ));
        }
    }
    Ok(())
}

const MAGIC: u64 = 0x4c49_5341_2d41_4351; // "LISA-ACQ"

/// Categories the layer itself logs in; model descriptions must declare them.
pub const CATEGORY_ERROR: &str = "logStatusError";
pub const CATEGORY_CALLS: &str = "logCalls";
pub const CATEGORY_WARNING: &str = "logStatusWarning";

/// Where an instance's messages go: the importer's logger with its environment and the
/// instance name. Fixed at instantiation, so it can be used without entering the instance.
#[derive(Clone)]
pub struct Logger {
    pub name: CString,
    logger: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
}

impl Logger {
    pub fn new(name: CString, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment) -> Self {
        Logger { name, logger, environment }
    }

    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        emit(self.logger, self.environment, &self.name, status, category, message);
    }
}

/// What an fmi2Component points to. The instance itself is reached only through [`Handle::enter`],
/// which lets one thread in at a time: the standard forbids concurrent calls on one instance, and
/// a second thread gets fmi2Error instead of a data race.
pub struct Handle<M: Model> {
    magic: AtomicU64,
    busy: AtomicBool,
    pub logger: Logger,
    instance: UnsafeCell<Instance<M>>,
}

/// Exclusive access to an instance for the duration of one call.
pub struct Entered<'a, M: Model> {
    handle: &'a Handle<M>,
}

impl<M: Model> std::ops::Deref for Entered<'_, M> {
    type Target = Instance<M>;
    fn deref(&self) -> &Instance<M> {
        // SAFETY: `busy` is held by this value, so no other reference to the instance exists.
        unsafe { &*self.handle.instance.get() }
    }
}

impl<M: Model> std::ops::DerefMut for Entered<'_, M> {
    fn deref_mut(&mut self) -> &mut Instance<M> {
        // SAFETY: as for Deref; `&mut self` makes this the only live reference.
        unsafe { &mut *self.handle.instance.get() }
    }
}

impl<M: Model> Drop for Entered<'_, M> {
    fn drop(&mut self) {
        self.handle.busy.store(false, Ordering::Release);
    }
}

impl<M: Model> Handle<M> {
    pub fn new(logger: Logger, logging_on: bool) -> Self {
        Handle {
            magic: AtomicU64::new(MAGIC),
            busy: AtomicBool::new(false),
            instance: UnsafeCell::new(Instance::new(logger.clone(), logging_on)),
            logger,
        }
    }

    /// The handle behind a component pointer, or `None` for NULL or a pointer that is not a live
    /// instance of this model.
    ///
    /// # Safety
    /// `c` must be NULL or a pointer returned by this model's fmi2Instantiate.
    pub unsafe fn from_ptr<'a>(c: Fmi2Component) -> Option<&'a Self> {
        // SAFETY: `c` is NULL or a Handle this model made (this function's contract); the tag is
        // then read to refuse one that was retired.
        let handle = unsafe { (c as *const Self).as_ref() }?;
        (handle.magic.load(Ordering::Acquire) == MAGIC).then_some(handle)
    }

    /// The instance, if no other thread is inside a call on it.
    pub fn enter(&self) -> Option<Entered<'_, M>> {
        // The guard is made only once the flag is ours: a guard made and dropped on a failed
        // attempt would clear the flag of the thread inside (an eager `bool::then_some` did, and
        // two threads then shared the instance).
        if self.busy.compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed).is_ok() {
            Some(Entered { handle: self })
        } else {
            None
        }
    }

    /// Marks the handle dead so a later call through a dangling pointer is more likely refused.
    pub fn retire(&self) {
        self.magic.store(0, Ordering::Release);
    }
}

pub struct Instance<M: Model> {
    pub logger: Logger,
    /// Debug logging switched on, per entry of `LOG_CATEGORIES`.
    categories: Vec<bool>,
    pub core: Core<M>,
    /// Strings handed out by the last fmi2GetString, alive until the next call.
    pub returned_strings: Vec<CString>,
    /// The FMU states this instance handed out and has not freed: a pointer the importer passes
    /// back is used only if it is one of these.
    pub states: HashSet<usize>,
    /// A step longer than the model's `max_step` was warned about (once per instance).
    pub step_warned: bool,
    /// First time derivatives of the Real inputs at the current communication point, by value
    /// reference, as fmi2SetRealInputDerivatives set them for the next step (zero elsewhere).
    /// They are consumed by that step, so a master that stops setting them gets the zero-order
    /// hold, and are not part of the FMU state, which is taken at a communication point.
    pub input_rates: Vec<f64>,
}

impl<M: Model> Instance<M> {
    fn new(logger: Logger, logging_on: bool) -> Self {
        Instance {
            logger,
            categories: vec![logging_on; M::Variables::LOG_CATEGORIES.len()],
            core: Core::new(),
            returned_strings: Vec::new(),
            states: HashSet::new(),
            step_warned: false,
            input_rates: vec![0.0; M::Variables::TABLE.len()],
        }
    }

    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        self.logger.log(status, category, message);
    }

    /// Debug messages go out only for categories the importer switched on.
    pub fn debug(&self, message: impl FnOnce() -> String) {
        let on = M::Variables::LOG_CATEGORIES.iter().zip(&self.categories).any(|(c, on)| *on && *c == CATEGORY_CALLS);
        if on {
            self.log(status::OK, CATEGORY_CALLS, &message());
        }
    }

    /// Logs an error of `call` and moves to the Error state, as fmi2Error demands.
    pub fn fail(&mut self, call: Call, message: &str) -> Fmi2Status {
        self.log(status::ERROR, CATEGORY_ERROR, &format!("{}: {message}", call.name()));
        if self.core.state != State::Fatal {
            self.core.state = State::Error;
        }
        status::ERROR
    }

    pub fn set_debug_logging(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        let known = M::Variables::LOG_CATEGORIES;
        if names.is_empty() {
            self.categories.iter_mut().for_each(|c| *c = on);
            return Ok(());
        }
        for n in names {
            if !known.contains(&n.as_str()) {
                return Err(format!("unknown log category '{n}'; this FMU has {known:?}"));
            }
        }
        for (flag, c) in self.categories.iter_mut().zip(known) {
            if names.iter().any(|n| n == c) {
                *flag = on;
            }
        }
        Ok(())
    }
}

/// Calls the importer's variadic logger with a `"%s"` format, so that a `%` in a message is
/// never taken as a conversion.
pub fn emit(
    logger: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    name: &CStr,
    status: Fmi2Status,
    category: &str,
    message: &str,
) {
    let category = c_string(category);
    let message = c_string(message);
    // SAFETY: the logger was supplied by the importer for exactly this use; every string passed
    // is NUL-terminated and outlives the call.
    unsafe { logger(environment, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) };
}

/// A C string of `s`, with interior NULs (which C cannot carry) replaced.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NULs were replaced")
}
