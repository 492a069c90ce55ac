//! What is FMI 2.0's in an instance: the state machine and its functions, and the variadic
//! logger; the rest of the instance is the export core's ([`fmu_export_core::instance`]).

use crate::BaseType;
use crate::ffi::*;
use fmu_export_core::instance::{Abi, CallKind, Log, Phase, StateMachine, c_string};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};

/// States of the FMI 2.0 Co-Simulation state machine (standard, section 4.2.4). The order is
/// that of the serialized state's layout: it must not change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After fmi2Instantiate and fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Between steps.
    StepComplete,
    /// An asynchronous step is running (never: canRunAsynchronuously is false).
    StepInProgress,
    /// The model ended the simulation (fmi2DoStep returned fmi2Discard).
    StepFailed,
    /// An asynchronous step was canceled (never).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After a call returned fmi2Error.
    Error,
    /// After fmi2Fatal.
    Fatal,
}

impl StateMachine for State {
    const INSTANTIATED: Self = State::Instantiated;
    const ERROR: Self = State::Error;
    const FATAL: Self = State::Fatal;
    fn phase(self) -> Phase {
        match self {
            State::Instantiated => Phase::Instantiated,
            State::InitializationMode => Phase::Initialization,
            State::StepComplete => Phase::Step,
            _ => Phase::Other,
        }
    }
    fn restorable(self) -> bool {
        !matches!(self, State::StepInProgress | State::StepCanceled)
    }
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
    /// fmi2Instantiate (for the trace of calls only: no instance exists before it).
    Instantiate,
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
            Call::Instantiate => "fmi2Instantiate",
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
    const fn allowed_mask(self) -> u32 {
        let everywhere_but_fatal =
            INSTANTIATED | INIT | COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED | ERROR;
        match self {
            Call::Instantiate => 0,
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
}

impl CallKind for Call {
    type State = State;
    fn name(self) -> &'static str {
        Call::name(self)
    }
    fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }
}

/// The FMI 2.0 ABI of the export core: its states, functions and logger.
#[derive(Debug, Clone, Copy)]
pub enum Fmi2 {}

impl Abi for Fmi2 {
    const STANDARD: &'static str = "FMI 2.0";
    const STATE_MAGIC: &'static [u8; 8] = b"LISAACQS";
    const STATE_FORMAT: u32 = 1;
    const ARRAYS: bool = false;
    const FOREIGN_STATES: &'static [(&'static [u8; 8], &'static str)] = &[(b"LISAACQ3", "FMI 3.0")];
    type State = State;
    type Call = Call;
    type Logger = Logger;
}

/// Where an instance's messages go: the importer's variadic logger with its environment and the
/// instance name. Fixed at instantiation, so it can be used without entering the instance.
#[derive(Clone)]
pub struct Logger {
    /// The instance name the importer gave.
    pub name: CString,
    logger: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
}

impl Logger {
    /// The logger of an instance called `name`.
    pub fn new(name: CString, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment) -> Self {
        Logger { name, logger, environment }
    }
}

impl Log for Logger {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        emit(self.logger, self.environment, &self.name, status, category, message);
    }
}

/// Calls the importer's variadic logger with a `"%s"` format, so that a `%` in a message is
/// never taken as a conversion.
pub(crate) fn emit(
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
