//! The FMI 3.0 Co-Simulation export layer, on the same export core as FMI 2.0's
//! (`fmu-export-core`): a model crate that invokes [`export_fmi3!`] beside `export_fmi2!` has one
//! binary with both symbol sets (the standards prefix every function with their version, so they
//! never collide).
//!
//! What this crate adds to the core is FMI 3.0's alone: its state machine (Co-Simulation without
//! event mode: Instantiated, Initialization Mode, Step Mode, Terminated), the function names, the
//! `fmi3LogMessageCallback` logger (which may be NULL), the instantiation checks (the
//! instantiationToken, no event mode, no intermediate variables), `nValues` checked against the
//! value references (an array counts the product of its dimensions), the independent variable
//! `time` read through fmi3GetFloat64, the structural parameters (UInt64, set in Configuration
//! Mode only), fmi3DoStep's out-arguments, and every function of the other interfaces and types
//! exported to return fmi3Error with the reason logged.
//!
//! Inputs are held over each step: FMI 2.0's `canInterpolateInputs` has no FMI 3.0 Co-Simulation
//! counterpart (intermediate update takes its place, which these FMUs do not provide), so the
//! rates a model's `do_step` gets are zero here. Arrays are Float64 outputs, declared for FMI 3.0
//! alone (FMI 2.0 has none) and sized by structural parameters, which are fixed: Configuration
//! Mode sets them, there is no Reconfiguration Mode. Binary and intermediate update are not
//! supported.

#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]
pub mod abi;
pub use fmi3_ffi as ffi;
pub mod instance;

pub use fmu_export_core::{
    BaseType, Causality, Fmi3Role, Initial, Interface, Model, ModelError, Resources, StepOutcome, Variability,
    VariableInfo, Variables, keep_loaded, saved_as_copy, serde,
};

/// Emits every FMI 3.0 function for one [`Model`] type; use it once in the model's `cdylib`
/// crate, beside `export_fmi2!`. Each function's type is checked at compile time against its
/// `fmi3FunctionTypes.h` typedef in [`ffi::functions`].
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            use super::*;
            use std::os::raw::c_char;
            use $crate::abi::{self, Unsupported as U};
            use $crate::ffi::*;
            type M = $model;

            // SAFETY: the names are the standard's, exported once per binary (one model a cdylib).
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                abi::version()
            }
            const _: functions::GetVersion = fmi3GetVersion;
            // SAFETY: as above.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateModelExchange(
                _name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
            ) -> Fmi3Instance {
                abi::instantiate_other::<M>("fmi3InstantiateModelExchange", environment, log_message)
            }
            const _: functions::InstantiateModelExchange = fmi3InstantiateModelExchange;
            // SAFETY: as above.
            #[unsafe(no_mangle)]
            #[allow(clippy::too_many_arguments)]
            pub extern "C" fn fmi3InstantiateScheduledExecution(
                _name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
                _clock_update: Fmi3ClockUpdateCallback,
                _lock_preemption: Fmi3LockPreemptionCallback,
                _unlock_preemption: Fmi3UnlockPreemptionCallback,
            ) -> Fmi3Instance {
                abi::instantiate_other::<M>("fmi3InstantiateScheduledExecution", environment, log_message)
            }
            const _: functions::InstantiateScheduledExecution = fmi3InstantiateScheduledExecution;

            $crate::__export_fmi3_functions! {
                fmi3SetDebugLogging: SetDebugLogging = set_debug_logging(
                    c: Fmi3Instance, on: Fmi3Boolean, n: usize, categories: *const Fmi3String) -> Fmi3Status;
                fmi3InstantiateCoSimulation: InstantiateCoSimulation = instantiate_co_simulation(
                    name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3Boolean, logging_on: Fmi3Boolean,
                    event_mode_used: Fmi3Boolean, early_return_allowed: Fmi3Boolean, required: *const Fmi3ValueReference,
                    n_required: usize, environment: Fmi3InstanceEnvironment, log_message: Fmi3LogMessageCallback,
                    intermediate_update: Fmi3IntermediateUpdateCallback) -> Fmi3Instance;
                fmi3FreeInstance: FreeInstance = free_instance(
                    c: Fmi3Instance) -> ();
                fmi3EnterInitializationMode: EnterInitializationMode = enter_initialization_mode(
                    c: Fmi3Instance, tolerance_defined: Fmi3Boolean, tolerance: f64, start_time: f64, stop_time_defined: Fmi3Boolean,
                    stop_time: f64) -> Fmi3Status;
                fmi3ExitInitializationMode: InstanceOnly = exit_initialization_mode(
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3Terminate: InstanceOnly = terminate(
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3Reset: InstanceOnly = reset(
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3GetFloat64: GetFloat64 = get_float64(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut f64, n_values: usize) -> Fmi3Status;
                fmi3SetFloat64: SetFloat64 = set_float64(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const f64, n_values: usize) -> Fmi3Status;
                fmi3GetInt32: GetInt32 = get_int32(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut i32, n_values: usize) -> Fmi3Status;
                fmi3SetInt32: SetInt32 = set_int32(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const i32, n_values: usize) -> Fmi3Status;
                fmi3GetUInt64: GetUInt64 = get_uint64(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut u64, n_values: usize) -> Fmi3Status;
                fmi3SetUInt64: SetUInt64 = set_uint64(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const u64, n_values: usize) -> Fmi3Status;
                fmi3EnterConfigurationMode: InstanceOnly = enter_configuration_mode(
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3ExitConfigurationMode: InstanceOnly = exit_configuration_mode(
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3GetBoolean: GetBoolean = get_boolean(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut Fmi3Boolean, n_values: usize) -> Fmi3Status;
                fmi3SetBoolean: SetBoolean = set_boolean(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const Fmi3Boolean, n_values: usize) -> Fmi3Status;
                fmi3GetString: GetString = get_string(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut Fmi3String, n_values: usize) -> Fmi3Status;
                fmi3SetString: SetString = set_string(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const Fmi3String, n_values: usize) -> Fmi3Status;
                fmi3GetFMUState: GetFmuState = get_fmu_state(
                    c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status;
                fmi3SetFMUState: SetFmuState = set_fmu_state(
                    c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status;
                fmi3FreeFMUState: FreeFmuState = free_fmu_state(
                    c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status;
                fmi3SerializedFMUStateSize: SerializedFmuStateSize = serialized_fmu_state_size(
                    c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status;
                fmi3SerializeFMUState: SerializeFmuState = serialize_fmu_state(
                    c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut Fmi3Byte, size: usize) -> Fmi3Status;
                fmi3DeserializeFMUState: DeserializeFmuState = deserialize_fmu_state(
                    c: Fmi3Instance, bytes: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState) -> Fmi3Status;
                fmi3GetOutputDerivatives: GetOutputDerivatives = get_output_derivatives(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, order: *const i32, value: *mut f64, n_values: usize) -> Fmi3Status;
                fmi3DoStep: DoStep = do_step(
                    c: Fmi3Instance, current: f64, step: f64, no_set_prior: Fmi3Boolean, event_handling_needed: *mut Fmi3Boolean,
                    terminate_simulation: *mut Fmi3Boolean, early_return: *mut Fmi3Boolean, last_successful_time: *mut f64) -> Fmi3Status;
            }
            // Exported to refuse, naming the function and why.
            $crate::__export_fmi3_functions! {
                fmi3GetFloat32: GetFloat32 = unsupported[("fmi3GetFloat32", U::Type("Float32"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut f32, n_values: usize) -> Fmi3Status;
                fmi3SetFloat32: SetFloat32 = unsupported[("fmi3SetFloat32", U::Type("Float32"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const f32, n_values: usize) -> Fmi3Status;
                fmi3GetInt8: GetInt8 = unsupported[("fmi3GetInt8", U::Type("Int8"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut i8, n_values: usize) -> Fmi3Status;
                fmi3SetInt8: SetInt8 = unsupported[("fmi3SetInt8", U::Type("Int8"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const i8, n_values: usize) -> Fmi3Status;
                fmi3GetUInt8: GetUInt8 = unsupported[("fmi3GetUInt8", U::Type("UInt8"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut u8, n_values: usize) -> Fmi3Status;
                fmi3SetUInt8: SetUInt8 = unsupported[("fmi3SetUInt8", U::Type("UInt8"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const u8, n_values: usize) -> Fmi3Status;
                fmi3GetInt16: GetInt16 = unsupported[("fmi3GetInt16", U::Type("Int16"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut i16, n_values: usize) -> Fmi3Status;
                fmi3SetInt16: SetInt16 = unsupported[("fmi3SetInt16", U::Type("Int16"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const i16, n_values: usize) -> Fmi3Status;
                fmi3GetUInt16: GetUInt16 = unsupported[("fmi3GetUInt16", U::Type("UInt16"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut u16, n_values: usize) -> Fmi3Status;
                fmi3SetUInt16: SetUInt16 = unsupported[("fmi3SetUInt16", U::Type("UInt16"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const u16, n_values: usize) -> Fmi3Status;
                fmi3GetUInt32: GetUInt32 = unsupported[("fmi3GetUInt32", U::Type("UInt32"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut u32, n_values: usize) -> Fmi3Status;
                fmi3SetUInt32: SetUInt32 = unsupported[("fmi3SetUInt32", U::Type("UInt32"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const u32, n_values: usize) -> Fmi3Status;
                fmi3GetInt64: GetInt64 = unsupported[("fmi3GetInt64", U::Type("Int64"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut i64, n_values: usize) -> Fmi3Status;
                fmi3SetInt64: SetInt64 = unsupported[("fmi3SetInt64", U::Type("Int64"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const i64, n_values: usize) -> Fmi3Status;
                fmi3GetBinary: GetBinary = unsupported[("fmi3GetBinary", U::Type("Binary"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, sizes: *mut usize, v: *mut Fmi3Binary, n_values: usize) -> Fmi3Status;
                fmi3SetBinary: SetBinary = unsupported[("fmi3SetBinary", U::Type("Binary"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, sizes: *const usize, v: *const Fmi3Binary, n_values: usize) -> Fmi3Status;
                fmi3GetClock: GetClock = unsupported[("fmi3GetClock", U::Type("Clock"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *mut Fmi3Clock) -> Fmi3Status;
                fmi3SetClock: SetClock = unsupported[("fmi3SetClock", U::Type("Clock"))](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, v: *const Fmi3Clock) -> Fmi3Status;
                fmi3GetNumberOfVariableDependencies: GetNumberOfVariableDependencies = unsupported[("fmi3GetNumberOfVariableDependencies", U::Dependencies)](
                    c: Fmi3Instance, vr: Fmi3ValueReference, n: *mut usize) -> Fmi3Status;
                fmi3GetVariableDependencies: GetVariableDependencies = unsupported[("fmi3GetVariableDependencies", U::Dependencies)](
                    c: Fmi3Instance, dependent: Fmi3ValueReference, element_of_dependent: *mut usize,
                    independents: *mut Fmi3ValueReference, element_of_independents: *mut usize, kinds: *mut Fmi3DependencyKind,
                    n: usize) -> Fmi3Status;
                fmi3GetDirectionalDerivative: GetDerivative = unsupported[("fmi3GetDirectionalDerivative", U::Directional)](
                    c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference,
                    n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status;
                fmi3GetAdjointDerivative: GetDerivative = unsupported[("fmi3GetAdjointDerivative", U::Adjoint)](
                    c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference,
                    n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status;
                fmi3GetIntervalDecimal: GetIntervalDecimal = unsupported[("fmi3GetIntervalDecimal", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, intervals: *mut f64, qualifiers: *mut Fmi3IntervalQualifier) -> Fmi3Status;
                fmi3GetIntervalFraction: GetIntervalFraction = unsupported[("fmi3GetIntervalFraction", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, counters: *mut u64, resolutions: *mut u64,
                    qualifiers: *mut Fmi3IntervalQualifier) -> Fmi3Status;
                fmi3GetShiftDecimal: GetShiftDecimal = unsupported[("fmi3GetShiftDecimal", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, shifts: *mut f64) -> Fmi3Status;
                fmi3GetShiftFraction: GetShiftFraction = unsupported[("fmi3GetShiftFraction", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, counters: *mut u64, resolutions: *mut u64) -> Fmi3Status;
                fmi3SetIntervalDecimal: SetDecimal = unsupported[("fmi3SetIntervalDecimal", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, intervals: *const f64) -> Fmi3Status;
                fmi3SetIntervalFraction: SetFraction = unsupported[("fmi3SetIntervalFraction", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, counters: *const u64, resolutions: *const u64) -> Fmi3Status;
                fmi3SetShiftDecimal: SetDecimal = unsupported[("fmi3SetShiftDecimal", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, shifts: *const f64) -> Fmi3Status;
                fmi3SetShiftFraction: SetFraction = unsupported[("fmi3SetShiftFraction", U::Clocks)](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, counters: *const u64, resolutions: *const u64) -> Fmi3Status;
                fmi3EvaluateDiscreteStates: InstanceOnly = unsupported[("fmi3EvaluateDiscreteStates", U::EventMode)](
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3EnterEventMode: InstanceOnly = unsupported[("fmi3EnterEventMode", U::EventMode)](
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3EnterStepMode: InstanceOnly = unsupported[("fmi3EnterStepMode", U::EventMode)](
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3UpdateDiscreteStates: UpdateDiscreteStates = unsupported[("fmi3UpdateDiscreteStates", U::EventMode)](
                    c: Fmi3Instance, discrete_states_need_update: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
                    nominals_changed: *mut Fmi3Boolean, values_changed: *mut Fmi3Boolean, next_event_time_defined: *mut Fmi3Boolean, next_event_time: *mut f64) -> Fmi3Status;
                fmi3EnterContinuousTimeMode: InstanceOnly = unsupported[("fmi3EnterContinuousTimeMode", U::ModelExchange)](
                    c: Fmi3Instance) -> Fmi3Status;
                fmi3CompletedIntegratorStep: CompletedIntegratorStep = unsupported[("fmi3CompletedIntegratorStep", U::ModelExchange)](
                    c: Fmi3Instance, no_set_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean) -> Fmi3Status;
                fmi3SetTime: SetTime = unsupported[("fmi3SetTime", U::ModelExchange)](
                    c: Fmi3Instance, time: f64) -> Fmi3Status;
                fmi3SetContinuousStates: SetContinuousStates = unsupported[("fmi3SetContinuousStates", U::ModelExchange)](
                    c: Fmi3Instance, states: *const f64, n: usize) -> Fmi3Status;
                fmi3GetContinuousStateDerivatives: GetReals = unsupported[("fmi3GetContinuousStateDerivatives", U::ModelExchange)](
                    c: Fmi3Instance, values: *mut f64, n: usize) -> Fmi3Status;
                fmi3GetEventIndicators: GetReals = unsupported[("fmi3GetEventIndicators", U::ModelExchange)](
                    c: Fmi3Instance, values: *mut f64, n: usize) -> Fmi3Status;
                fmi3GetContinuousStates: GetReals = unsupported[("fmi3GetContinuousStates", U::ModelExchange)](
                    c: Fmi3Instance, values: *mut f64, n: usize) -> Fmi3Status;
                fmi3GetNominalsOfContinuousStates: GetReals = unsupported[("fmi3GetNominalsOfContinuousStates", U::ModelExchange)](
                    c: Fmi3Instance, values: *mut f64, n: usize) -> Fmi3Status;
                fmi3GetNumberOfEventIndicators: GetCount = unsupported[("fmi3GetNumberOfEventIndicators", U::ModelExchange)](
                    c: Fmi3Instance, n: *mut usize) -> Fmi3Status;
                fmi3GetNumberOfContinuousStates: GetCount = unsupported[("fmi3GetNumberOfContinuousStates", U::ModelExchange)](
                    c: Fmi3Instance, n: *mut usize) -> Fmi3Status;
                fmi3ActivateModelPartition: ActivateModelPartition = unsupported[("fmi3ActivateModelPartition", U::ScheduledExecution)](
                    c: Fmi3Instance, clock: Fmi3ValueReference, time: f64) -> Fmi3Status;
            }
        }
    };
}

/// One exported C function per entry, its body the [`abi`] function of the same arguments (an
/// entry with `[extra]` passes only the instance and `extra`), its type checked against its
/// typedef.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($($name:ident: $typedef:ident = $body:ident $([$extra:expr])? ($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {$(
        // SAFETY: the names are the standard's, exported once per binary (one model a cdylib).
        #[unsafe(no_mangle)]
        #[allow(unused_variables, clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: the importer keeps its side of FMI 3.0 for every argument: the instance NULL
            // or from fmi3InstantiateCoSimulation, arrays of the stated lengths, strings
            // NUL-terminated (the abi module's contract); the body checks all that can be checked.
            unsafe { $crate::__export_fmi3_call!($body $([$extra])? ($($arg),*)) }
        }
        const _: functions::$typedef = $name;
    )*};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_call {
    ($body:ident [$extra:expr] ($c:ident $(, $rest:ident)*)) => {
        abi::$body::<M>($c, $extra)
    };
    ($body:ident ($($arg:ident),*)) => {
        abi::$body::<M>($($arg),*)
    };
}
