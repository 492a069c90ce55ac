//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` ("default" platform), shared
//! by the export layer and the importer so both sides use the one declaration.

#![warn(missing_docs)]
use std::os::raw::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: an instance, opaque to the importer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, passed back to its callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved state, opaque to the importer.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`: fmi2True or fmi2False.
pub type Fmi2Boolean = c_int;
/// `fmi2String`: a NUL-terminated string.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;
/// `fmi2Status`.
pub type Fmi2Status = c_int;
/// `fmi2Type`: Model Exchange or Co-Simulation.
pub type Fmi2Type = c_int;
/// `fmi2StatusKind`: what fmi2Get*Status reports.
pub type Fmi2StatusKind = c_int;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status` values.
pub mod status {
    use super::Fmi2Status;
    /// `fmi2OK`.
    pub const OK: Fmi2Status = 0;
    /// `fmi2Warning`.
    pub const WARNING: Fmi2Status = 1;
    /// `fmi2Discard`.
    pub const DISCARD: Fmi2Status = 2;
    /// `fmi2Error`.
    pub const ERROR: Fmi2Status = 3;
    /// `fmi2Fatal`.
    pub const FATAL: Fmi2Status = 4;
    /// `fmi2Pending`.
    pub const PENDING: Fmi2Status = 5;
}

/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind` values.
pub mod status_kind {
    use super::Fmi2StatusKind;
    /// `fmi2DoStepStatus`.
    pub const DO_STEP_STATUS: Fmi2StatusKind = 0;
    /// `fmi2PendingStatus`.
    pub const PENDING_STATUS: Fmi2StatusKind = 1;
    /// `fmi2LastSuccessfulTime`.
    pub const LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
    /// `fmi2Terminated`.
    pub const TERMINATED: Fmi2StatusKind = 3;
}

/// `fmi2CallbackLogger`: variadic, so the message is always passed through a `"%s"` format.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

/// `fmi2CallbackFunctions`: what the importer gives fmi2Instantiate.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// The logger (variadic, printf-style).
    pub logger: Option<Fmi2CallbackLogger>,
    /// `allocateMemory`, calloc-like.
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished`, for asynchronous steps.
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    /// Passed back to every callback.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// Every FMI 2.0 common and Co-Simulation function, as the C function-pointer types of
/// `fmi2FunctionTypes.h`, listed once for the importer's symbol table.
pub mod functions {
    use super::*;
    /// The type of `fmi2GetTypesPlatform`.
    pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
    /// The type of `fmi2GetVersion`.
    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    /// The type of `fmi2SetDebugLogging`.
    pub type SetDebugLogging = unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status;
    /// The type of `fmi2Instantiate`.
    pub type Instantiate = unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component;
    /// The type of `fmi2FreeInstance`.
    pub type FreeInstance = unsafe extern "C" fn(Fmi2Component);
    /// The type of `fmi2SetupExperiment`.
    pub type SetupExperiment =
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, Fmi2Real, Fmi2Real, Fmi2Boolean, Fmi2Real) -> Fmi2Status;
    /// A function of the component alone returning a status (fmi2Terminate, fmi2Reset, ...).
    pub type ComponentOnly = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
    /// The type of `fmi2GetReal`.
    pub type GetReal =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Real) -> Fmi2Status;
    /// The type of `fmi2GetInteger`.
    pub type GetInteger =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Integer) -> Fmi2Status;
    /// The type of `fmi2GetBoolean`.
    pub type GetBoolean =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Boolean) -> Fmi2Status;
    /// The type of `fmi2GetString`.
    pub type GetString =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2String) -> Fmi2Status;
    /// The type of `fmi2SetReal`.
    pub type SetReal =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Real) -> Fmi2Status;
    /// The type of `fmi2SetInteger`.
    pub type SetInteger =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Integer) -> Fmi2Status;
    /// The type of `fmi2SetBoolean`.
    pub type SetBoolean =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Boolean) -> Fmi2Status;
    /// The type of `fmi2SetString`.
    pub type SetString =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2String) -> Fmi2Status;
    /// The type of `fmi2GetFMUstate`.
    pub type GetFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    /// The type of `fmi2SetFMUstate`.
    pub type SetFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status;
    /// The type of `fmi2FreeFMUstate`.
    pub type FreeFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    /// The type of `fmi2SerializedFMUstateSize`.
    pub type SerializedFmuStateSize = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status;
    /// The type of `fmi2SerializeFMUstate`.
    pub type SerializeFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status;
    /// The type of `fmi2DeSerializeFMUstate`.
    pub type DeSerializeFmuState =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Fmi2Status;
    /// The type of `fmi2GetDirectionalDerivative`.
    pub type GetDirectionalDerivative = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Real,
        *mut Fmi2Real,
    ) -> Fmi2Status;
    /// The type of `fmi2SetRealInputDerivatives`.
    pub type SetRealInputDerivatives = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Integer,
        *const Fmi2Real,
    ) -> Fmi2Status;
    /// The type of `fmi2GetRealOutputDerivatives`.
    pub type GetRealOutputDerivatives = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Integer,
        *mut Fmi2Real,
    ) -> Fmi2Status;
    /// The type of `fmi2DoStep`.
    pub type DoStep = unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> Fmi2Status;
    /// The type of `fmi2GetStatus`.
    pub type GetStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Status) -> Fmi2Status;
    /// The type of `fmi2GetRealStatus`.
    pub type GetRealStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Real) -> Fmi2Status;
    /// The type of `fmi2GetIntegerStatus`.
    pub type GetIntegerStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Integer) -> Fmi2Status;
    /// The type of `fmi2GetBooleanStatus`.
    pub type GetBooleanStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Fmi2Status;
    /// The type of `fmi2GetStringStatus`.
    pub type GetStringStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2String) -> Fmi2Status;
}

/// The name of an fmi2Status value.
pub fn status_name(s: Fmi2Status) -> &'static str {
    match s {
        status::OK => "fmi2OK",
        status::WARNING => "fmi2Warning",
        status::DISCARD => "fmi2Discard",
        status::ERROR => "fmi2Error",
        status::FATAL => "fmi2Fatal",
        status::PENDING => "fmi2Pending",
        _ => "an unknown fmi2Status",
    }
}
