//! The C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`, shared by the FMI 3.0 export
//! layer and the importer so both sides use the one declaration. Unlike FMI 2.0, FMI 3.0 fixes
//! every type's width (`stdint.h`, `stdbool.h`) and its logger is not variadic.

#![warn(missing_docs)]
#![forbid(unsafe_code)]
use std::os::raw::{c_char, c_void};

/// `fmi3Instance`: an instance, opaque to the importer.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, passed back to its callbacks.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: a saved state, opaque to the importer.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3Boolean` (C `bool`): fmi3True or fmi3False.
pub type Fmi3Boolean = bool;
/// `fmi3Char`.
pub type Fmi3Char = c_char;
/// `fmi3String`: a NUL-terminated UTF-8 string.
pub type Fmi3String = *const c_char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`: bytes whose length travels beside them.
pub type Fmi3Binary = *const u8;
/// `fmi3Clock` (C `bool`): fmi3ClockActive or fmi3ClockInactive.
pub type Fmi3Clock = bool;
/// `fmi3Status`.
pub type Fmi3Status = i32;
/// `fmi3DependencyKind`.
pub type Fmi3DependencyKind = i32;
/// `fmi3IntervalQualifier`.
pub type Fmi3IntervalQualifier = i32;

/// `fmi3Status` values.
pub mod status {
    use super::Fmi3Status;
    /// `fmi3OK`.
    pub const OK: Fmi3Status = 0;
    /// `fmi3Warning`.
    pub const WARNING: Fmi3Status = 1;
    /// `fmi3Discard`.
    pub const DISCARD: Fmi3Status = 2;
    /// `fmi3Error`.
    pub const ERROR: Fmi3Status = 3;
    /// `fmi3Fatal`.
    pub const FATAL: Fmi3Status = 4;
}

/// The name of an fmi3Status value.
pub fn status_name(s: Fmi3Status) -> &'static str {
    match s {
        status::OK => "fmi3OK",
        status::WARNING => "fmi3Warning",
        status::DISCARD => "fmi3Discard",
        status::ERROR => "fmi3Error",
        status::FATAL => "fmi3Fatal",
        _ => "an unknown fmi3Status",
    }
}

/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String)>;

/// `fmi3IntermediateUpdateCallback`.
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        f64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ),
>;

/// `fmi3ClockUpdateCallback`.
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback`.
pub type Fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback`.
pub type Fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// Every FMI 3.0 function, as the C function types of `fmi3FunctionTypes.h` (common, Model
/// Exchange, Co-Simulation and Scheduled Execution: an FMU exports them all, returning fmi3Error
/// from those of interfaces it does not offer).
pub mod functions {
    use super::*;
    /// The type of `fmi3GetVersion`.
    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    /// The type of `fmi3SetDebugLogging`.
    pub type SetDebugLogging = unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, usize, *const Fmi3String) -> Fmi3Status;
    /// The type of `fmi3InstantiateModelExchange`.
    pub type InstantiateModelExchange = unsafe extern "C" fn(
        Fmi3String,
        Fmi3String,
        Fmi3String,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3InstanceEnvironment,
        Fmi3LogMessageCallback,
    ) -> Fmi3Instance;
    /// The type of `fmi3InstantiateCoSimulation`.
    pub type InstantiateCoSimulation = unsafe extern "C" fn(
        Fmi3String,
        Fmi3String,
        Fmi3String,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *const Fmi3ValueReference,
        usize,
        Fmi3InstanceEnvironment,
        Fmi3LogMessageCallback,
        Fmi3IntermediateUpdateCallback,
    ) -> Fmi3Instance;
    /// The type of `fmi3InstantiateScheduledExecution`.
    pub type InstantiateScheduledExecution = unsafe extern "C" fn(
        Fmi3String,
        Fmi3String,
        Fmi3String,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3InstanceEnvironment,
        Fmi3LogMessageCallback,
        Fmi3ClockUpdateCallback,
        Fmi3LockPreemptionCallback,
        Fmi3UnlockPreemptionCallback,
    ) -> Fmi3Instance;
    /// The type of `fmi3FreeInstance`.
    pub type FreeInstance = unsafe extern "C" fn(Fmi3Instance);
    /// The type of `fmi3EnterInitializationMode`.
    pub type EnterInitializationMode =
        unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, f64, f64, Fmi3Boolean, f64) -> Fmi3Status;
    /// A function of the instance alone returning a status (fmi3ExitInitializationMode,
    /// fmi3EnterEventMode, fmi3Terminate, fmi3Reset, fmi3EnterStepMode, ...).
    pub type InstanceOnly = unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status;
    /// The type of `fmi3GetFloat32`.
    pub type GetFloat32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut f32, usize) -> Fmi3Status;
    /// The type of `fmi3GetFloat64`.
    pub type GetFloat64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut f64, usize) -> Fmi3Status;
    /// The type of `fmi3GetInt8`.
    pub type GetInt8 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut i8, usize) -> Fmi3Status;
    /// The type of `fmi3GetUInt8`.
    pub type GetUInt8 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut u8, usize) -> Fmi3Status;
    /// The type of `fmi3GetInt16`.
    pub type GetInt16 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut i16, usize) -> Fmi3Status;
    /// The type of `fmi3GetUInt16`.
    pub type GetUInt16 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut u16, usize) -> Fmi3Status;
    /// The type of `fmi3GetInt32`.
    pub type GetInt32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut i32, usize) -> Fmi3Status;
    /// The type of `fmi3GetUInt32`.
    pub type GetUInt32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut u32, usize) -> Fmi3Status;
    /// The type of `fmi3GetInt64`.
    pub type GetInt64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut i64, usize) -> Fmi3Status;
    /// The type of `fmi3GetUInt64`.
    pub type GetUInt64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut u64, usize) -> Fmi3Status;
    /// The type of `fmi3GetBoolean`.
    pub type GetBoolean =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut bool, usize) -> Fmi3Status;
    /// The type of `fmi3GetString`.
    pub type GetString =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut Fmi3String, usize) -> Fmi3Status;
    /// The type of `fmi3SetFloat32`.
    pub type SetFloat32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const f32, usize) -> Fmi3Status;
    /// The type of `fmi3SetFloat64`.
    pub type SetFloat64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const f64, usize) -> Fmi3Status;
    /// The type of `fmi3SetInt8`.
    pub type SetInt8 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const i8, usize) -> Fmi3Status;
    /// The type of `fmi3SetUInt8`.
    pub type SetUInt8 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const u8, usize) -> Fmi3Status;
    /// The type of `fmi3SetInt16`.
    pub type SetInt16 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const i16, usize) -> Fmi3Status;
    /// The type of `fmi3SetUInt16`.
    pub type SetUInt16 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const u16, usize) -> Fmi3Status;
    /// The type of `fmi3SetInt32`.
    pub type SetInt32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const i32, usize) -> Fmi3Status;
    /// The type of `fmi3SetUInt32`.
    pub type SetUInt32 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const u32, usize) -> Fmi3Status;
    /// The type of `fmi3SetInt64`.
    pub type SetInt64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const i64, usize) -> Fmi3Status;
    /// The type of `fmi3SetUInt64`.
    pub type SetUInt64 =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const u64, usize) -> Fmi3Status;
    /// The type of `fmi3SetBoolean`.
    pub type SetBoolean =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const bool, usize) -> Fmi3Status;
    /// The type of `fmi3SetString`.
    pub type SetString =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const Fmi3String, usize) -> Fmi3Status;
    /// The type of `fmi3GetBinary`.
    pub type GetBinary = unsafe extern "C" fn(
        Fmi3Instance,
        *const Fmi3ValueReference,
        usize,
        *mut usize,
        *mut Fmi3Binary,
        usize,
    ) -> Fmi3Status;
    /// The type of `fmi3SetBinary`.
    pub type SetBinary = unsafe extern "C" fn(
        Fmi3Instance,
        *const Fmi3ValueReference,
        usize,
        *const usize,
        *const Fmi3Binary,
        usize,
    ) -> Fmi3Status;
    /// The type of `fmi3GetClock`.
    pub type GetClock =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut Fmi3Clock) -> Fmi3Status;
    /// The type of `fmi3SetClock`.
    pub type SetClock =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const Fmi3Clock) -> Fmi3Status;
    /// The type of `fmi3GetNumberOfVariableDependencies`.
    pub type GetNumberOfVariableDependencies =
        unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, *mut usize) -> Fmi3Status;
    /// The type of `fmi3GetVariableDependencies`.
    pub type GetVariableDependencies = unsafe extern "C" fn(
        Fmi3Instance,
        Fmi3ValueReference,
        *mut usize,
        *mut Fmi3ValueReference,
        *mut usize,
        *mut Fmi3DependencyKind,
        usize,
    ) -> Fmi3Status;
    /// The type of `fmi3GetFMUState`.
    pub type GetFmuState = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
    /// The type of `fmi3SetFMUState`.
    pub type SetFmuState = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status;
    /// The type of `fmi3FreeFMUState`.
    pub type FreeFmuState = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
    /// The type of `fmi3SerializedFMUStateSize`.
    pub type SerializedFmuStateSize = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status;
    /// The type of `fmi3SerializeFMUState`.
    pub type SerializeFmuState = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut Fmi3Byte, usize) -> Fmi3Status;
    /// The type of `fmi3DeserializeFMUState`.
    pub type DeserializeFmuState =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3Byte, usize, *mut Fmi3FmuState) -> Fmi3Status;
    /// The type of `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`.
    pub type GetDerivative = unsafe extern "C" fn(
        Fmi3Instance,
        *const Fmi3ValueReference,
        usize,
        *const Fmi3ValueReference,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> Fmi3Status;
    /// The type of `fmi3GetIntervalDecimal`.
    pub type GetIntervalDecimal = unsafe extern "C" fn(
        Fmi3Instance,
        *const Fmi3ValueReference,
        usize,
        *mut f64,
        *mut Fmi3IntervalQualifier,
    ) -> Fmi3Status;
    /// The type of `fmi3GetIntervalFraction`.
    pub type GetIntervalFraction = unsafe extern "C" fn(
        Fmi3Instance,
        *const Fmi3ValueReference,
        usize,
        *mut u64,
        *mut u64,
        *mut Fmi3IntervalQualifier,
    ) -> Fmi3Status;
    /// The type of `fmi3GetShiftDecimal`.
    pub type GetShiftDecimal =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut f64) -> Fmi3Status;
    /// The type of `fmi3GetShiftFraction`.
    pub type GetShiftFraction =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut u64, *mut u64) -> Fmi3Status;
    /// The type of `fmi3SetIntervalDecimal` and `fmi3SetShiftDecimal`.
    pub type SetDecimal =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const f64) -> Fmi3Status;
    /// The type of `fmi3SetIntervalFraction` and `fmi3SetShiftFraction`.
    pub type SetFraction =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const u64, *const u64) -> Fmi3Status;
    /// The type of `fmi3UpdateDiscreteStates`.
    pub type UpdateDiscreteStates = unsafe extern "C" fn(
        Fmi3Instance,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ) -> Fmi3Status;
    /// The type of `fmi3CompletedIntegratorStep`.
    pub type CompletedIntegratorStep =
        unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean) -> Fmi3Status;
    /// The type of `fmi3SetTime`.
    pub type SetTime = unsafe extern "C" fn(Fmi3Instance, f64) -> Fmi3Status;
    /// The type of `fmi3SetContinuousStates`.
    pub type SetContinuousStates = unsafe extern "C" fn(Fmi3Instance, *const f64, usize) -> Fmi3Status;
    /// The type of `fmi3GetContinuousStateDerivatives`, `fmi3GetEventIndicators`,
    /// `fmi3GetContinuousStates` and `fmi3GetNominalsOfContinuousStates`.
    pub type GetReals = unsafe extern "C" fn(Fmi3Instance, *mut f64, usize) -> Fmi3Status;
    /// The type of `fmi3GetNumberOfEventIndicators` and `fmi3GetNumberOfContinuousStates`.
    pub type GetCount = unsafe extern "C" fn(Fmi3Instance, *mut usize) -> Fmi3Status;
    /// The type of `fmi3GetOutputDerivatives`.
    pub type GetOutputDerivatives =
        unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const i32, *mut f64, usize) -> Fmi3Status;
    /// The type of `fmi3DoStep`.
    pub type DoStep = unsafe extern "C" fn(
        Fmi3Instance,
        f64,
        f64,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ) -> Fmi3Status;
    /// The type of `fmi3ActivateModelPartition`.
    pub type ActivateModelPartition = unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, f64) -> Fmi3Status;
}
