//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` ("default" platform), shared
//! by the export layer and the importer so both sides use the one declaration.

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;
pub type Fmi2Status = c_int;
pub type Fmi2Type = c_int;
pub type Fmi2StatusKind = c_int;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status` values.
pub mod status {
    use super::Fmi2Status;
    pub const OK: Fmi2Status = 0;
    pub const WARNING: Fmi2Status = 1;
    pub const DISCARD: Fmi2Status = 2;
    pub const ERROR: Fmi2Status = 3;
    pub const FATAL: Fmi2Status = 4;
    pub const PENDING: Fmi2Status = 5;
}

pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind` values.
pub mod status_kind {
    use super::Fmi2StatusKind;
    pub const DO_STEP_STATUS: Fmi2StatusKind = 0;
    pub const PENDING_STATUS: Fmi2StatusKind = 1;
    pub const LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
    pub const TERMINATED: Fmi2StatusKind = 3;
}

/// `fmi2CallbackLogger`: variadic, so the message is always passed through a `"%s"` format.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// Every FMI 2.0 common and Co-Simulation function, as the C function-pointer types of
/// `fmi2FunctionTypes.h`, listed once for the importer's symbol table.
pub mod functions {
    use super::*;
    pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    pub type SetDebugLogging = unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status;
    pub type Instantiate = unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component;
    pub type FreeInstance = unsafe extern "C" fn(Fmi2Component);
    pub type SetupExperiment =
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, Fmi2Real, Fmi2Real, Fmi2Boolean, Fmi2Real) -> Fmi2Status;
    pub type ComponentOnly = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
    pub type GetReal =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Real) -> Fmi2Status;
    pub type GetInteger =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Integer) -> Fmi2Status;
    pub type GetBoolean =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Boolean) -> Fmi2Status;
    pub type GetString =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2String) -> Fmi2Status;
    pub type SetReal =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Real) -> Fmi2Status;
    pub type SetInteger =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Integer) -> Fmi2Status;
    pub type SetBoolean =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Boolean) -> Fmi2Status;
    pub type SetString =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2String) -> Fmi2Status;
    pub type GetFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    pub type SetFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status;
    pub type FreeFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    pub type SerializedFmuStateSize = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status;
    pub type SerializeFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status;
    pub type DeSerializeFmuState =
        unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Fmi2Status;
    pub type GetDirectionalDerivative = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Real,
        *mut Fmi2Real,
    ) -> Fmi2Status;
    pub type SetRealInputDerivatives = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Integer,
        *const Fmi2Real,
    ) -> Fmi2Status;
    pub type GetRealOutputDerivatives = unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2ValueReference,
        usize,
        *const Fmi2Integer,
        *mut Fmi2Real,
    ) -> Fmi2Status;
    pub type DoStep = unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> Fmi2Status;
    pub type GetStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Status) -> Fmi2Status;
    pub type GetRealStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Real) -> Fmi2Status;
    pub type GetIntegerStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Integer) -> Fmi2Status;
    pub type GetBooleanStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Fmi2Status;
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
