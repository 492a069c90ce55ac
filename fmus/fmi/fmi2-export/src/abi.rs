//! The bodies of the FMI 2.0 functions, generic over the model; [`crate::export_fmi2!`] wraps
//! each in a `#[no_mangle] extern "C"` symbol. Each is the export core's shared body
//! ([`fmu_export_core::calls`]) with FMI 2.0's C types, names and states; what only FMI 2.0 has
//! (fmi2SetupExperiment, input derivatives, the status functions) is here.
//!
//! # Safety
//! Every pointer argument must be what the FMI 2.0 standard says it is: a component returned by
//! this model's `instantiate` (or NULL, which is refused), arrays of the stated length, and
//! NUL-terminated strings. That is the importer's side of the contract; this layer checks all
//! that can be checked (NULLs, the component's identity, references, types, states).

use crate::ffi::*;
pub use crate::instance::Call;
use crate::instance::{Fmi2, Logger, State, emit};
use crate::{BaseType, Causality, Model, Variables};
use fmu_export_core::calls::{self, Access, Stepped, derivative_of, slice, string_arg};
use fmu_export_core::instance::{CATEGORY_ERROR, Instance};
use fmu_export_core::resource_directory;
use std::os::raw::c_char;
use std::panic::catch_unwind;

// The core numbers statuses as FMI 2.0 does.
const _: () = {
    use fmu_export_core::instance::status as core;
    assert!(status::OK == core::OK && status::WARNING == core::WARNING && status::DISCARD == core::DISCARD);
    assert!(status::ERROR == core::ERROR && status::FATAL == core::FATAL);
};

/// The body of `fmi2GetTypesPlatform`.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// The body of `fmi2GetVersion`.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// A get or set of scalars of type `ty`: FMI 2.0 has no separate value count.
fn access(call: Call, ty: BaseType, n: usize) -> Access<Fmi2> {
    Access { call, ty, n_values: n, time: false, structural: false }
}

/// The FMI 2.0 body of a function on one instance.
///
/// # Safety
/// `c` as the [module's contract](self) says.
unsafe fn on<M: Model>(
    c: Fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M, Fmi2>) -> Result<Fmi2Status, String>,
) -> Fmi2Status {
    // SAFETY: `c` as this function's contract says.
    unsafe { calls::with_instance::<M, Fmi2>(c, call, body) }
}

/// The body of `fmi2GetReal`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *mut Fmi2Real,
) -> Fmi2Status {
    let access = access(Call::Get(BaseType::Real), BaseType::Real, n);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi2, _>(c, access, vr, n, v, |vars, r| vars.get_real(r), calls::no_arrays, |t| t) }
}

/// The body of `fmi2GetInteger`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *mut Fmi2Integer,
) -> Fmi2Status {
    let access = access(Call::Get(BaseType::Integer), BaseType::Integer, n);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi2, _>(c, access, vr, n, v, |vars, r| vars.get_integer(r), calls::no_arrays, |_| 0) }
}

/// The body of `fmi2GetBoolean`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *mut Fmi2Boolean,
) -> Fmi2Status {
    let access = access(Call::Get(BaseType::Boolean), BaseType::Boolean, n);
    let read = |vars: &M::Variables, r| vars.get_boolean(r) as Fmi2Boolean;
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get::<M, Fmi2, _>(c, access, vr, n, v, read, calls::no_arrays, |_| FMI2_FALSE) }
}

/// The body of `fmi2GetString`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *mut Fmi2String,
) -> Fmi2Status {
    let access = access(Call::Get(BaseType::String), BaseType::String, n);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::get_string::<M, Fmi2>(c, access, vr, n, v) }
}

/// The body of `fmi2SetReal`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *const Fmi2Real,
) -> Fmi2Status {
    let access = access(Call::Set(BaseType::Real), BaseType::Real, n);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi2, _, _>(c, access, vr, n, v, calls::real, |vars, r, x| vars.set_real(r, x)) }
}

/// The body of `fmi2SetInteger`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *const Fmi2Integer,
) -> Fmi2Status {
    let access = access(Call::Set(BaseType::Integer), BaseType::Integer, n);
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi2, _, _>(c, access, vr, n, v, calls::integer, |vars, r, x| vars.set_integer(r, x)) }
}

/// The body of `fmi2SetBoolean`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *const Fmi2Boolean,
) -> Fmi2Status {
    let access = access(Call::Set(BaseType::Boolean), BaseType::Boolean, n);
    let convert = |info: &crate::VariableInfo, x| match x {
        FMI2_TRUE => Ok(true),
        FMI2_FALSE => Ok(false),
        other => Err(format!("value {other} for '{}' is neither fmi2True (1) nor fmi2False (0)", info.name)),
    };
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi2, _, _>(c, access, vr, n, v, convert, |vars, r, x| vars.set_boolean(r, x)) }
}

/// The body of `fmi2SetString`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    v: *const Fmi2String,
) -> Fmi2Status {
    let access = access(Call::Set(BaseType::String), BaseType::String, n);
    // SAFETY: each of the `n` strings is NULL or NUL-terminated (the module's contract).
    let convert = |info: &crate::VariableInfo, x| unsafe { calls::string(info, x) };
    // SAFETY: `c`, `vr` and `v` as the module's contract says.
    unsafe { calls::set::<M, Fmi2, _, _>(c, access, vr, n, v, convert, |vars, r, x| vars.set_string(r, x)) }
}

/// The body of `fmi2Instantiate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    resources: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(|| {
        // SAFETY: `functions` is NULL or points to the callbacks struct (the module's contract).
        let functions = unsafe { functions.as_ref() }?;
        let logger = functions.logger?;
        let env = functions.component_environment;
        // SAFETY: `name` is NULL or NUL-terminated (the module's contract).
        let instance_name = unsafe { string_arg(name) };
        let display = fmu_export_core::instance::c_string(instance_name.as_deref().unwrap_or(""));
        let refuse = |why: String| {
            emit(logger, env, &display, status::ERROR, CATEGORY_ERROR, &format!("fmi2Instantiate: {why}"));
            None
        };
        let Some(instance_name) = instance_name else {
            return refuse("instanceName is NULL".into());
        };
        // SAFETY: `resources` is NULL or NUL-terminated (the module's contract).
        let resources = unsafe { string_arg(resources) }.and_then(|uri| resource_directory(&uri));
        let vars = match calls::instantiate_variables::<M::Variables>(resources.as_deref()) {
            Ok(vars) => vars,
            Err(why) => return refuse(why),
        };
        let interface = vars.interface();
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "{} supports only Co-Simulation (fmuType {FMI2_CO_SIMULATION}), not fmuType {fmu_type}",
                interface.model_identifier
            ));
        }
        // SAFETY: `guid` is NULL or NUL-terminated (the module's contract).
        if let Err(why) = unsafe { calls::check_token(interface, guid, "fmuGUID") } {
            return refuse(why);
        }
        let logger = Logger::new(fmu_export_core::instance::c_string(&instance_name), logger, env);
        Some(calls::new_instance::<M, Fmi2>(logger, logging_on != FMI2_FALSE, vars, resources, Call::Instantiate))
    });
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// The body of `fmi2FreeInstance`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    // SAFETY: `c` as the module's contract says.
    unsafe { calls::free_instance::<M, Fmi2>(c, Call::FreeInstance) }
}

/// The body of `fmi2SetDebugLogging`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: `c` and `categories` as the module's contract says.
    unsafe { calls::set_debug_logging::<M, Fmi2>(c, Call::SetDebugLogging, on != FMI2_FALSE, n, categories) }
}

/// The body of `fmi2SetupExperiment`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: `c` as the module's contract says.
    unsafe {
        on::<M>(c, Call::SetupExperiment, |inst| {
            calls::start_experiment(&mut inst.core, start_time, stop).map(|_| status::OK)
        })
    }
}

/// The body of `fmi2EnterInitializationMode`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe { enter::<M>(c, Call::EnterInitializationMode, State::InitializationMode) }
}

/// The body of `fmi2ExitInitializationMode`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe {
        on::<M>(c, Call::ExitInitializationMode, |inst| {
            inst.core.refresh()?;
            inst.core.state = State::StepComplete;
            Ok(status::OK)
        })
    }
}

/// Moves to `state`, which `call` may always do where it is allowed.
///
/// # Safety
/// `c` as the [module's contract](self) says.
unsafe fn enter<M: Model>(c: Fmi2Component, call: Call, state: State) -> Fmi2Status {
    // SAFETY: `c` as this function's contract says.
    unsafe {
        on::<M>(c, call, |inst| {
            inst.core.state = state;
            Ok(status::OK)
        })
    }
}

/// The body of `fmi2Terminate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe { enter::<M>(c, Call::Terminate, State::Terminated) }
}

/// The body of `fmi2Reset`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe {
        on::<M>(c, Call::Reset, |inst| {
            inst.reset()?;
            Ok(status::OK)
        })
    }
}

/// The body of `fmi2DoStep`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    current: Fmi2Real,
    step: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M, Fmi2>| match calls::advance(inst, Call::DoStep, current, step)? {
        Stepped::Continue { warned } => {
            inst.core.last_step_status = status::OK;
            Ok(if warned { status::WARNING } else { status::OK })
        }
        Stepped::Terminate(why) => {
            inst.core.state = State::StepFailed;
            inst.core.last_step_status = status::DISCARD;
            inst.log(status::DISCARD, CATEGORY_ERROR, &format!("fmi2DoStep: simulation ends: {why}"));
            Ok(status::DISCARD)
        }
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::DoStep, body) }
}

/// The body of `fmi2GetFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` and `state` as the module's contract says.
    unsafe { calls::get_fmu_state::<M, Fmi2>(c, Call::GetFmuState, state) }
}

/// The body of `fmi2SetFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says; `state` is only compared, never read unchecked.
    unsafe { calls::set_fmu_state::<M, Fmi2>(c, Call::SetFmuState, state) }
}

/// The body of `fmi2FreeFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` and `state` as the module's contract says.
    unsafe { calls::free_fmu_state::<M, Fmi2>(c, Call::FreeFmuState, state) }
}

/// The body of `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: `c` and `size` as the module's contract says.
    unsafe { calls::serialized_fmu_state_size::<M, Fmi2>(c, Call::SerializedFmuStateSize, state, size) }
}

/// The body of `fmi2SerializeFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: `c` and `bytes` (`size` bytes, as u8 or c_char alike) as the module's contract says.
    unsafe { calls::serialize_fmu_state::<M, Fmi2>(c, Call::SerializeFmuState, state, bytes as *mut u8, size) }
}

/// The body of `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let bytes = bytes as *const u8;
    // SAFETY: `c`, `bytes` and `state` as the module's contract says.
    unsafe { calls::deserialize_fmu_state::<M, Fmi2>(c, Call::DeSerializeFmuState, bytes, size, state) }
}

/// Input derivatives for the next step. First derivatives are used; higher orders, which a
/// master may pass when the connected output provides them, are checked and left unused
/// (linear interpolation), as the standard allows.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M, Fmi2>| {
        let interface = inst.core.vars.interface();
        if !interface.can_interpolate_inputs {
            return Err(why_unsupported(Call::SetRealInputDerivatives).to_string());
        }
        if n > interface.table.len() {
            return Err(format!(
                "nvr = {n} is more than the {} variables of {}",
                interface.table.len(),
                interface.model_identifier
            ));
        }
        // SAFETY: `vr`, `order` and `value` hold `n` elements each (the module's contract).
        let (vrs, orders, values) =
            unsafe { (slice(vr, n, "vr")?, slice(order, n, "order")?, slice(value, n, "value")?) };
        // Check all before changing any.
        for ((&r, &k), &x) in vrs.iter().zip(orders).zip(values) {
            let info = derivative_of::<Fmi2>(interface, r, k, Causality::Input, i32::MAX)?;
            if !x.is_finite() {
                return Err(format!("derivative {x} for '{}' is not a finite number", info.name));
            }
        }
        for ((&r, &k), &x) in vrs.iter().zip(orders).zip(values) {
            if k == 1 {
                inst.input_rates[r as usize] = x;
            }
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::SetRealInputDerivatives, body) }
}

/// The body of `fmi2GetRealOutputDerivatives`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    order: *const Fmi2Integer,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let access = access(Call::GetRealOutputDerivatives, BaseType::Real, n);
    // SAFETY: `c`, `vr`, `order` and `value` as the module's contract says.
    unsafe { calls::get_output_derivatives::<M, Fmi2>(c, access, vr, n, order, value) }
}

/// The functions whose capability flags are false in every lisa-acq model description (or, for
/// the derivative functions, in this one).
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, call: Call) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe { calls::unsupported::<M, Fmi2>(c, call, |_| why_unsupported(call).to_string()) }
}

/// Why `call` is refused by an FMU whose description says it lacks the capability.
fn why_unsupported(call: Call) -> &'static str {
    match call {
        Call::GetDirectionalDerivative => "not supported (providesDirectionalDerivative=\"false\")",
        Call::SetRealInputDerivatives => "not supported (canInterpolateInputs=\"false\")",
        _ => "not supported (canRunAsynchronuously=\"false\": no step is ever in progress)",
    }
}

fn unknown_kind(kind: Fmi2StatusKind) -> String {
    format!("status kind {kind} is not answered by this function")
}

/// The body of `fmi2GetStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Status) -> Fmi2Status {
    let body = |inst: &mut Instance<M, Fmi2>| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::DO_STEP_STATUS => *value = inst.core.last_step_status,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::GetDoStepStatus, body) }
}

/// The body of `fmi2GetRealStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Real) -> Fmi2Status {
    let body = |inst: &mut Instance<M, Fmi2>| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::LAST_SUCCESSFUL_TIME => *value = inst.core.time,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::GetStatus(BaseType::Real), body) }
}

/// The body of `fmi2GetIntegerStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::GetStatus(BaseType::Integer), |_| Err(unknown_kind(kind))) }
}

/// The body of `fmi2GetBooleanStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M, Fmi2>| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::TERMINATED => *value = inst.core.terminated as Fmi2Boolean,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::GetStatus(BaseType::Boolean), body) }
}

/// The body of `fmi2GetStringStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    let why = match kind {
        status_kind::PENDING_STATUS => "no asynchronous step is pending (canRunAsynchronuously=\"false\")".to_string(),
        _ => unknown_kind(kind),
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { on::<M>(c, Call::GetStatus(BaseType::String), |_| Err(why)) }
}
