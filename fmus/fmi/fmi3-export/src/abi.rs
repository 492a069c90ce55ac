//! The bodies of the FMI 3.0 functions, generic over the model; [`crate::export_fmi3!`] wraps
//! each in a `#[no_mangle] extern "C"` symbol. Each is the export core's shared body
//! ([`fmu_export_core::calls`]) with FMI 3.0's C types, names and states.
//!
//! # Safety
//! Every pointer argument must be what the FMI 3.0 standard says it is: an instance returned by
//! this model's `fmi3InstantiateCoSimulation` (or NULL, which is refused), arrays of the stated
//! lengths, and NUL-terminated strings. That is the importer's side of the contract; this layer
//! checks all that can be checked (NULLs, the instance's identity, references, types, counts,
//! states).

use crate::Fmi3Role;
use crate::ffi::*;
pub use crate::instance::Call;
use crate::instance::{Fmi3, Logger, State};
use crate::{BaseType, Model, Variables};
use fmu_export_core::Interface;
use fmu_export_core::calls::{self, Access, Stepped, string_arg};
use fmu_export_core::instance::{CATEGORY_ERROR, CATEGORY_WARNING, Instance, Log};
use std::os::raw::c_char;
use std::panic::catch_unwind;

// The core numbers statuses as FMI 3.0 does.
const _: () = {
    use fmu_export_core::instance::status as core;
    assert!(status::OK == core::OK && status::WARNING == core::WARNING && status::DISCARD == core::DISCARD);
    assert!(status::ERROR == core::ERROR && status::FATAL == core::FATAL);
};

/// The body of `fmi3GetVersion`.
pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The value reference of the independent variable `time` that the FMI 3.0 description adds
/// (`TIME_VALUE_REFERENCE_3` of the variables crate): the one after the last variable.
pub fn time_value_reference(interface: &Interface) -> u32 {
    interface.table.len() as u32
}

/// A get or set of `ty`; fmi3GetFloat64 and fmi3SetFloat64 address `time` too (at
/// [`time_value_reference`]).
fn access(call: Call, ty: BaseType, n_values: usize) -> Access<Fmi3> {
    let time = matches!(call, Call::Get(BaseType::Real) | Call::Set(BaseType::Real));
    let structural = matches!(call, Call::GetStructural | Call::SetStructural);
    Access { call, ty, n_values, time, structural }
}

/// Whether the model has structural parameters, which Configuration Mode and the UInt64
/// functions are for.
fn has_structural_parameters(interface: &Interface) -> bool {
    interface.table.iter().any(|i| i.fmi3 == Fmi3Role::StructuralParameter)
}

/// The FMI 3.0 body of a function on one instance.
///
/// # Safety
/// `c` as the [module's contract](self) says.
unsafe fn on<M: Model>(
    c: Fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M, Fmi3>) -> Result<Fmi3Status, String>,
) -> Fmi3Status {
    // SAFETY: `c` as this function's contract says.
    unsafe { calls::with_instance::<M, Fmi3>(c, call, body) }
}

/// The body of `fmi3InstantiateCoSimulation`. Refused, with the reason logged (if there is a
/// logger): a NULL instance name, an instantiation token that is not this binary's, event mode
/// (hasEventMode is false) and intermediate variables (providesIntermediateUpdate is false).
/// `earlyReturnAllowed` only permits an early return, which this FMU never makes, so it is
/// accepted either way.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: Fmi3String,
    token: Fmi3String,
    resources: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance {
    let logger = Logger::new(log_message, environment);
    let result = catch_unwind(|| {
        let refuse = |why: String| {
            logger.log(status::ERROR, CATEGORY_ERROR, &format!("fmi3InstantiateCoSimulation: {why}"));
            None
        };
        // SAFETY: `name` is NULL or NUL-terminated (the module's contract).
        if unsafe { string_arg(name) }.is_none() {
            return refuse("instanceName is NULL".into());
        }
        // SAFETY: `resources` is NULL or NUL-terminated (the module's contract).
        let resources = unsafe { string_arg(resources) }.filter(|p| p.starts_with('/')).map(std::path::PathBuf::from);
        let vars = match calls::instantiate_variables::<M::Variables>(resources.as_deref()) {
            Ok(vars) => vars,
            Err(why) => return refuse(why),
        };
        let interface = vars.interface();
        // SAFETY: `token` is NULL or NUL-terminated (the module's contract).
        if let Err(why) = unsafe { calls::check_token(interface, token, "instantiationToken") } {
            return refuse(why);
        }
        if event_mode_used {
            return refuse(format!(
                "eventModeUsed is true, but {} has no event mode (hasEventMode=\"false\")",
                interface.model_identifier
            ));
        }
        if n_required_intermediate > 0 {
            return refuse(format!(
                "{n_required_intermediate} requiredIntermediateVariables, but {} has no intermediate update \
                 (providesIntermediateUpdate=\"false\")",
                interface.model_identifier
            ));
        }
        Some(calls::new_instance::<M, Fmi3>(logger.clone(), logging_on, vars, resources, Call::Instantiate))
    });
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// The body of `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: refused,
/// as this FMU is Co-Simulation only.
pub fn instantiate_other<M: Model>(
    function: &str,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let message = format!("{function}: this FMU supports only Co-Simulation (fmi3InstantiateCoSimulation)");
    let _ = catch_unwind(|| Logger::new(log_message, environment).log(status::ERROR, CATEGORY_ERROR, &message));
    std::ptr::null_mut()
}

/// The body of `fmi3FreeInstance`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_instance<M: Model>(c: Fmi3Instance) {
    // SAFETY: `c` as the module's contract says.
    unsafe { calls::free_instance::<M, Fmi3>(c, Call::FreeInstance) }
}

/// The body of `fmi3SetDebugLogging`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi3Instance,
    on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    // SAFETY: `c` and `categories` as the module's contract says.
    unsafe { calls::set_debug_logging::<M, Fmi3>(c, Call::SetDebugLogging, on, n, categories) }
}

/// The body of `fmi3EnterInitializationMode`: FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode in one (the tolerance is unused: the models are not integrated
/// with one).
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    let stop = stop_time_defined.then_some(stop_time);
    let body = |inst: &mut Instance<M, Fmi3>| {
        calls::start_experiment(&mut inst.core, start_time, stop)?;
        inst.core.state = State::InitializationMode;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::EnterInitializationMode, body) }
}

/// The body of `fmi3ExitInitializationMode`: without event mode, a Co-Simulation FMU goes to
/// Step Mode.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        inst.core.refresh()?;
        inst.core.state = State::StepMode;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::ExitInitializationMode, body) }
}

/// The body of `fmi3EnterConfigurationMode`, from Instantiated: the structural parameters may be
/// set until fmi3ExitConfigurationMode. Refused for a model without structural parameters, as
/// the standard forbids the call there. There is no Reconfiguration Mode from Step Mode: the
/// structural parameters are fixed.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn enter_configuration_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        let interface = inst.core.vars.interface();
        if !has_structural_parameters(interface) {
            return Err(Unsupported::Configuration.reason(interface));
        }
        inst.core.state = State::ConfigurationMode;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::EnterConfigurationMode, body) }
}

/// The body of `fmi3ExitConfigurationMode`: back to Instantiated. A structural parameter set
/// there has marked the model for rebuilding, which sizes its arrays at initialization.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn exit_configuration_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        inst.core.state = State::Instantiated;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::ExitConfigurationMode, body) }
}

/// The body of `fmi3Terminate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn terminate<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        inst.core.state = State::Terminated;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::Terminate, body) }
}

/// The body of `fmi3Reset`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn reset<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        inst.reset()?;
        inst.step_warned = false;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::Reset, body) }
}

/// The body of `fmi3DoStep`. The inputs are held over the step (FMI 3.0 Co-Simulation has no
/// input derivatives, so the model's `rates` are zero). When the model ends the simulation, the
/// step is still taken: fmi3OK with `terminateSimulation` true, and the importer calls
/// fmi3Terminate (a further step is refused). `eventHandlingNeeded` and `earlyReturn` are always
/// false; `lastSuccessfulTime` is the time reached, written whenever the step was attempted.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: Fmi3Instance,
    current: f64,
    step: f64,
    _no_set_fmu_state_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M, Fmi3>| {
        // SAFETY: each is NULL or points to the importer's variable (the module's contract).
        let event = unsafe { event_handling_needed.as_mut() }.ok_or("eventHandlingNeeded is NULL")?;
        // SAFETY: as above.
        let terminate = unsafe { terminate_simulation.as_mut() }.ok_or("terminateSimulation is NULL")?;
        // SAFETY: as above.
        let early = unsafe { early_return.as_mut() }.ok_or("earlyReturn is NULL")?;
        // SAFETY: as above.
        let last = unsafe { last_successful_time.as_mut() }.ok_or("lastSuccessfulTime is NULL")?;
        (*event, *early) = (false, false);
        let stepped = if inst.core.terminated {
            Err(format!("the model ended the simulation at {} s: call fmi3Terminate", inst.core.time))
        } else {
            calls::advance(inst, Call::DoStep, current, step)
        };
        *terminate = inst.core.terminated;
        *last = inst.core.time;
        match stepped? {
            Stepped::Continue { warned } => Ok(if warned { status::WARNING } else { status::OK }),
            Stepped::Terminate(why) => {
                inst.log(status::OK, CATEGORY_WARNING, &format!("fmi3DoStep: simulation ends: {why}"));
                Ok(status::OK)
            }
        }
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::DoStep, body) }
}

/// The body of `fmi3GetFloat64`: the Float64 variables, arrays among them (`nValues` then counts
/// each array's values, row-major), and the independent variable `time`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Get(BaseType::Real), BaseType::Real, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe {
        calls::get::<M, Fmi3, _>(
            c,
            access,
            vr,
            n,
            v,
            |vars, r| vars.get_real(r),
            |vars, r| vars.get_real_array(r),
            |t| t,
        )
    }
}

/// The body of `fmi3GetInt32`: the Int32 and Enumeration variables.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut i32,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Get(BaseType::Integer), BaseType::Integer, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi3, _>(c, access, vr, n, v, |vars, r| vars.get_integer(r), calls::no_arrays, |_| 0) }
}

/// The body of `fmi3GetUInt64`: the structural parameters (FMI 2.0 Integers, never negative:
/// their lower bound is at least 1). Refused, naming the type, for a model without any.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_uint64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut u64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: as for this function.
    if !unsafe { calls::interface_has::<M, Fmi3>(c, has_structural_parameters) } {
        // SAFETY: as for this function.
        return unsafe { unsupported::<M>(c, ("fmi3GetUInt64", Unsupported::Type("UInt64"))) };
    }
    let access = access(Call::GetStructural, BaseType::Integer, n_values);
    let read = |vars: &M::Variables, r| u64::try_from(vars.get_integer(r)).unwrap_or(0);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi3, _>(c, access, vr, n, v, read, calls::no_arrays, |_| 0) }
}

/// The body of `fmi3SetUInt64`: the structural parameters, in Configuration Mode (refused, naming
/// the mode, in any other), within their bounds. Refused, naming the type, for a model without
/// any.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_uint64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const u64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: as for this function.
    if !unsafe { calls::interface_has::<M, Fmi3>(c, has_structural_parameters) } {
        // SAFETY: as for this function.
        return unsafe { unsupported::<M>(c, ("fmi3SetUInt64", Unsupported::Type("UInt64"))) };
    }
    let access = access(Call::SetStructural, BaseType::Integer, n_values);
    let convert = |info: &crate::VariableInfo, x: u64| {
        let x = i32::try_from(x)
            .map_err(|_| format!("value {x} for '{}' lies outside [{}, {}]", info.name, info.min, info.max))?;
        calls::integer(info, x)
    };
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi3, _, _>(c, access, vr, n, v, convert, |vars, r, x| vars.set_integer(r, x)) }
}

/// The body of `fmi3GetBoolean`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Get(BaseType::Boolean), BaseType::Boolean, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi3, _>(c, access, vr, n, v, |vars, r| vars.get_boolean(r), calls::no_arrays, |_| false) }
}

/// The body of `fmi3GetString`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Get(BaseType::String), BaseType::String, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get_string::<M, Fmi3>(c, access, vr, n, v) }
}

/// The body of `fmi3SetFloat64` (the independent variable `time` is refused: the steps advance it).
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const f64,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Set(BaseType::Real), BaseType::Real, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi3, _, _>(c, access, vr, n, v, calls::real, |vars, r, x| vars.set_real(r, x)) }
}

/// The body of `fmi3SetInt32`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const i32,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Set(BaseType::Integer), BaseType::Integer, n_values);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi3, _, _>(c, access, vr, n, v, calls::integer, |vars, r, x| vars.set_integer(r, x)) }
}

/// The body of `fmi3SetBoolean`. The values are read as bytes, so a C `bool` holding neither 0
/// nor 1 is refused instead of being taken into a Rust `bool`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Set(BaseType::Boolean), BaseType::Boolean, n_values);
    let convert = |info: &crate::VariableInfo, x: u8| match x {
        1 => Ok(true),
        0 => Ok(false),
        other => Err(format!("value {other} for '{}' is neither fmi3True (1) nor fmi3False (0)", info.name)),
    };
    let bytes = v as *const u8;
    // SAFETY: `c`, `vr` and `v` (a bool is one byte) as the module's contract says.
    unsafe { calls::set::<M, Fmi3, _, _>(c, access, vr, n, bytes, convert, |vars, r, x| vars.set_boolean(r, x)) }
}

/// The body of `fmi3SetString`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::Set(BaseType::String), BaseType::String, n_values);
    // SAFETY: each of the `n` strings is NULL or NUL-terminated (the module's contract).
    let convert = |info: &crate::VariableInfo, x| unsafe { calls::string(info, x) };
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi3, _, _>(c, access, vr, n, v, convert, |vars, r, x| vars.set_string(r, x)) }
}

/// The body of `fmi3GetFMUState`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: `c` and `state` as the module's contract says.
    unsafe { calls::get_fmu_state::<M, Fmi3>(c, Call::GetFmuState, state) }
}

/// The body of `fmi3SetFMUState`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    // SAFETY: `c` as the module's contract says; `state` is only compared, never read unchecked.
    unsafe { calls::set_fmu_state::<M, Fmi3>(c, Call::SetFmuState, state) }
}

/// The body of `fmi3FreeFMUState`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: `c` and `state` as the module's contract says.
    unsafe { calls::free_fmu_state::<M, Fmi3>(c, Call::FreeFmuState, state) }
}

/// The body of `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    // SAFETY: `c` and `size` as the module's contract says.
    unsafe { calls::serialized_fmu_state_size::<M, Fmi3>(c, Call::SerializedFmuStateSize, state, size) }
}

/// The body of `fmi3SerializeFMUState`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    // SAFETY: `c` and `bytes` as the module's contract says.
    unsafe { calls::serialize_fmu_state::<M, Fmi3>(c, Call::SerializeFmuState, state, bytes, size) }
}

/// The body of `fmi3DeserializeFMUState`. A state serialized through the FMI 2.0 interface of
/// the same FMU is refused, saying so: the two interfaces' states have different state machines.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    bytes: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    // SAFETY: `c`, `bytes` and `state` as the module's contract says.
    unsafe { calls::deserialize_fmu_state::<M, Fmi3>(c, Call::DeserializeFmuState, bytes, size, state) }
}

/// The body of `fmi3GetOutputDerivatives`, for models whose `maxOutputDerivativeOrder` is at
/// least 1 (refused naming the capability for the others).
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_output_derivatives<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    order: *const i32,
    value: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    let access = access(Call::GetOutputDerivatives, BaseType::Real, n_values);
    // SAFETY: `c`, `vr`, `order` and `value` as the module's contract says.
    unsafe { calls::get_output_derivatives::<M, Fmi3>(c, access, vr, n, order, value) }
}

/// Why a function is exported only to return fmi3Error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unsupported {
    /// A get or set of a type no variable has (Float32, the 8 to 64 bit integers but Int32,
    /// Binary, Clock).
    Type(&'static str),
    /// Event mode, its updates and discrete-state evaluation.
    EventMode,
    /// A Model Exchange function.
    ModelExchange,
    /// A Scheduled Execution function.
    ScheduledExecution,
    /// Clock intervals and shifts.
    Clocks,
    /// Configuration mode.
    Configuration,
    /// Directional derivatives.
    Directional,
    /// Adjoint derivatives.
    Adjoint,
    /// The variable dependencies.
    Dependencies,
    /// Output derivatives of a model with maxOutputDerivativeOrder 0.
    OutputDerivatives,
}

impl Unsupported {
    /// The reason logged.
    pub fn reason(self, interface: &Interface) -> String {
        let id = &interface.model_identifier;
        match self {
            Unsupported::Type(t) => format!(
                "no variable of {id} has type {t} (its variables are Float64, Int32, Boolean, String, Enumeration and, \
                 for structural parameters, UInt64)"
            ),
            Unsupported::EventMode => format!("not supported: {id} has no event mode (hasEventMode=\"false\")"),
            Unsupported::ModelExchange => format!("not supported: {id} is a Co-Simulation FMU only"),
            Unsupported::ScheduledExecution => format!("not supported: {id} has no Scheduled Execution interface"),
            Unsupported::Clocks => format!("not supported: {id} has no clocks"),
            Unsupported::Configuration => {
                format!("not supported: {id} has no structural parameters, so no Configuration Mode")
            }
            Unsupported::Directional => "not supported (providesDirectionalDerivatives=\"false\")".to_string(),
            Unsupported::Adjoint => "not supported (providesAdjointDerivatives=\"false\")".to_string(),
            Unsupported::Dependencies => {
                "not supported: the dependencies are those of ModelStructure in modelDescription.xml".to_string()
            }
            Unsupported::OutputDerivatives => "not supported (maxOutputDerivativeOrder=\"0\")".to_string(),
        }
    }
}

/// The body of every function this FMU refuses: fmi3Error with the function and the reason
/// logged, after the state check.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn unsupported<M: Model>(c: Fmi3Instance, (name, why): (&'static str, Unsupported)) -> Fmi3Status {
    // SAFETY: `c` as the module's contract says.
    unsafe { calls::unsupported::<M, Fmi3>(c, Call::Unsupported(name), |interface| why.reason(interface)) }
}
