//! What is FMI 3.0's in an instance: the Co-Simulation state machine without event mode, its
//! functions, and the `fmi3LogMessageCallback` logger; the rest is the export core's.

use crate::BaseType;
use crate::ffi::*;
use fmu_export_core::instance::{Abi, CallKind, Log, Phase, StateMachine, c_string};
use serde::{Deserialize, Serialize};

/// The states of the FMI 3.0 Co-Simulation state machine (standard, sections 2.3 and 4.2) that an
/// FMU without event mode, reconfiguration (its structural parameters are fixed) or intermediate
/// update enters. The order is that of the serialized state's layout: it must not change, new
/// states go last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After fmi3InstantiateCoSimulation and fmi3Reset.
    Instantiated,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode,
    /// Between steps (without event mode, fmi3ExitInitializationMode goes here directly).
    StepMode,
    /// After fmi3Terminate.
    Terminated,
    /// After a call returned fmi3Error.
    Error,
    /// After fmi3Fatal.
    Fatal,
    /// Between fmi3EnterConfigurationMode and fmi3ExitConfigurationMode, from Instantiated: the
    /// structural parameters may be set.
    ConfigurationMode,
}

impl State {
    const fn bit(self) -> u32 {
        1 << self as u32
    }
}

const INSTANTIATED: u32 = State::Instantiated.bit();
const INIT: u32 = State::InitializationMode.bit();
const STEP: u32 = State::StepMode.bit();
const TERMINATED: u32 = State::Terminated.bit();
const ERROR: u32 = State::Error.bit();
const FATAL: u32 = State::Fatal.bit();
const CONFIGURATION: u32 = State::ConfigurationMode.bit();
const ALL_BUT_FATAL: u32 = INSTANTIATED | INIT | STEP | TERMINATED | ERROR;

impl StateMachine for State {
    const INSTANTIATED: Self = State::Instantiated;
    const ERROR: Self = State::Error;
    const FATAL: Self = State::Fatal;
    fn phase(self) -> Phase {
        match self {
            State::Instantiated => Phase::Instantiated,
            State::ConfigurationMode => Phase::Configuration,
            State::InitializationMode => Phase::Initialization,
            State::StepMode => Phase::Step,
            _ => Phase::Other,
        }
    }
    fn restorable(self) -> bool {
        true
    }
}

/// An FMI 3.0 function, with the states it may be called in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// fmi3InstantiateCoSimulation (for the trace of calls only).
    Instantiate,
    /// fmi3FreeInstance.
    FreeInstance,
    /// fmi3SetDebugLogging.
    SetDebugLogging,
    /// fmi3EnterInitializationMode.
    EnterInitializationMode,
    /// fmi3ExitInitializationMode.
    ExitInitializationMode,
    /// fmi3Terminate.
    Terminate,
    /// fmi3Reset.
    Reset,
    /// fmi3EnterConfigurationMode.
    EnterConfigurationMode,
    /// fmi3ExitConfigurationMode.
    ExitConfigurationMode,
    /// fmi3GetFloat64, fmi3GetInt32, fmi3GetBoolean or fmi3GetString, by the type.
    Get(BaseType),
    /// fmi3SetFloat64, fmi3SetInt32, fmi3SetBoolean or fmi3SetString, by the type.
    Set(BaseType),
    /// fmi3GetUInt64, of the structural parameters.
    GetStructural,
    /// fmi3SetUInt64, of the structural parameters.
    SetStructural,
    /// fmi3GetFMUState.
    GetFmuState,
    /// fmi3SetFMUState.
    SetFmuState,
    /// fmi3FreeFMUState.
    FreeFmuState,
    /// fmi3SerializedFMUStateSize.
    SerializedFmuStateSize,
    /// fmi3SerializeFMUState.
    SerializeFmuState,
    /// fmi3DeserializeFMUState.
    DeserializeFmuState,
    /// fmi3GetOutputDerivatives.
    GetOutputDerivatives,
    /// fmi3DoStep.
    DoStep,
    /// A function this FMU exports only to refuse, by its name.
    Unsupported(&'static str),
}

impl CallKind for Call {
    type State = State;

    fn name(self) -> &'static str {
        use BaseType as T;
        match self {
            Call::Instantiate => "fmi3InstantiateCoSimulation",
            Call::FreeInstance => "fmi3FreeInstance",
            Call::SetDebugLogging => "fmi3SetDebugLogging",
            Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            Call::Reset => "fmi3Reset",
            Call::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Call::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Call::Get(T::Real) => "fmi3GetFloat64",
            Call::Get(T::Integer | T::Enumeration) => "fmi3GetInt32",
            Call::Get(T::Boolean) => "fmi3GetBoolean",
            Call::Get(T::String) => "fmi3GetString",
            Call::Set(T::Real) => "fmi3SetFloat64",
            Call::Set(T::Integer | T::Enumeration) => "fmi3SetInt32",
            Call::Set(T::Boolean) => "fmi3SetBoolean",
            Call::Set(T::String) => "fmi3SetString",
            Call::GetStructural => "fmi3GetUInt64",
            Call::SetStructural => "fmi3SetUInt64",
            Call::GetFmuState => "fmi3GetFMUState",
            Call::SetFmuState => "fmi3SetFMUState",
            Call::FreeFmuState => "fmi3FreeFMUState",
            Call::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            Call::SerializeFmuState => "fmi3SerializeFMUState",
            Call::DeserializeFmuState => "fmi3DeserializeFMUState",
            Call::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::DoStep => "fmi3DoStep",
            Call::Unsupported(name) => name,
        }
    }

    /// The states in which the standard allows this call (FMI 3.0 sections 2.3 and 4.2.5, for a
    /// Co-Simulation FMU without event mode; Configuration Mode allows only setting structural
    /// parameters and leaving it, beside the functions of every state).
    fn allowed_in(self, state: State) -> bool {
        let allowed = match self {
            Call::Instantiate => 0,
            Call::FreeInstance => ALL_BUT_FATAL | CONFIGURATION | FATAL,
            Call::SetDebugLogging | Call::Reset => ALL_BUT_FATAL | CONFIGURATION,
            Call::Unsupported(_) => ALL_BUT_FATAL,
            Call::EnterInitializationMode | Call::EnterConfigurationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::ExitConfigurationMode => CONFIGURATION,
            Call::Terminate => STEP,
            Call::Get(_) | Call::GetStructural => INIT | STEP | TERMINATED | ERROR,
            Call::Set(_) => INSTANTIATED | INIT | STEP,
            Call::SetStructural => INSTANTIATED | INIT | STEP | CONFIGURATION,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeserializeFmuState => ALL_BUT_FATAL,
            Call::GetOutputDerivatives => STEP | TERMINATED | ERROR,
            Call::DoStep => STEP,
        };
        allowed & state.bit() != 0
    }
}

/// The FMI 3.0 ABI of the export core: its states, functions and logger.
#[derive(Debug, Clone, Copy)]
pub enum Fmi3 {}

impl Abi for Fmi3 {
    const STANDARD: &'static str = "FMI 3.0";
    const STATE_MAGIC: &'static [u8; 8] = b"LISAACQ3";
    const STATE_FORMAT: u32 = 1;
    const ARRAYS: bool = true;
    const FOREIGN_STATES: &'static [(&'static [u8; 8], &'static str)] = &[(b"LISAACQS", "FMI 2.0")];
    type State = State;
    type Call = Call;
    type Logger = Logger;
}

/// Where an instance's messages go: the importer's `logMessage` with its environment, or
/// nowhere if the importer passed NULL (which FMI 3.0 allows). FMI 3.0's callback takes no
/// instance name: the environment tells the importer which instance it is.
#[derive(Clone)]
pub struct Logger {
    callback: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
}

impl Logger {
    /// The logger of an instance.
    pub fn new(callback: Fmi3LogMessageCallback, environment: Fmi3InstanceEnvironment) -> Self {
        Logger { callback, environment }
    }
}

impl Log for Logger {
    fn log(&self, status: Fmi3Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: the callback was supplied by the importer for exactly this use; both strings
        // are NUL-terminated and outlive the call (FMI 3.0's logger is not variadic: no format).
        unsafe { callback(self.environment, status, category.as_ptr(), message.as_ptr()) };
    }
}
