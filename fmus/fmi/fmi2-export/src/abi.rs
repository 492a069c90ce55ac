//! The bodies of the FMI 2.0 functions, generic over the model; [`crate::export_fmi2!`] wraps
//! each in a `#[no_mangle] extern "C"` symbol.
//!
//! Every function goes through `guarded`, which rejects unknown component pointers, checks the
//! call against the state machine, and turns a model error or a panic into a logged fmi2Error,
//! so no panic ever unwinds into the importer.
//!
//! # Safety
//! Every pointer argument must be what the FMI 2.0 standard says it is: a component returned by
//! this model's `instantiate` (or NULL, which is refused), arrays of the stated length, and
//! NUL-terminated strings. That is the importer's side of the contract; this layer checks all
//! that can be checked (NULLs, the component's identity, references, types, states).

use crate::ffi::*;
pub use crate::instance::Call;
use crate::instance::{Core, Handle, Instance, Logger, State, c_string, emit};
use crate::serialized_state::{decode, encode};
use crate::{
    BaseType, Causality, Initial, MAX_TIME, MIN_STEP, Model, StepOutcome, Variability, VariableInfo, Variables,
};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The body of `fmi2GetTypesPlatform`.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// The body of `fmi2GetVersion`.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".to_string())
}

/// Runs `body` on the instance behind `handle` if `call` is legal in its state.
fn guarded<M: Model>(
    handle: Option<&Handle<M>>,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Fmi2Status, String>,
) -> Fmi2Status {
    // Without a valid instance there is no logger to report to.
    let Some(handle) = handle else {
        return status::ERROR;
    };
    let Some(mut inst) = handle.enter() else {
        handle.logger.log(
            status::ERROR,
            crate::instance::CATEGORY_ERROR,
            &format!(
                "{}: instance in use by another thread (FMI 2.0 allows one call at a time per instance)",
                call.name()
            ),
        );
        return status::ERROR;
    };
    let inst = &mut *inst;
    let state = inst.core.state;
    if !call.allowed_in(state) {
        return inst.fail(call, &format!("not allowed in state {state:?}"));
    }
    inst.debug(|| call.name().to_string());
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(s)) => s,
        Ok(Err(message)) => inst.fail(call, &message),
        Err(payload) => inst.fail(call, &format!("internal error (panic): {}", panic_message(&*payload))),
    }
}

/// A value-reference count, refused before anything is read or allocated when it exceeds the
/// number of variables: no call on this FMU can mean more.
fn count<V: Variables>(n: usize) -> Result<usize, String> {
    if n > V::TABLE.len() {
        return Err(format!("nvr = {n} is more than the {} variables of {}", V::TABLE.len(), V::MODEL_IDENTIFIER));
    }
    Ok(n)
}

/// A slice argument; NULL is accepted only for an empty array.
///
/// # Safety
/// A non-NULL `ptr` points to `n` initialised elements that nothing writes during the call.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(format!("{what} is NULL for {n} elements"))
    } else {
        // SAFETY: not NULL, and `n` elements there (this function's contract).
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// An array the call writes into; NULL is accepted only for an empty array.
///
/// # Safety
/// A non-NULL `ptr` points to `n` writable elements that nothing else reads or writes during the
/// call.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(format!("{what} is NULL for {n} elements"))
    } else {
        // SAFETY: not NULL, and `n` writable elements there, ours alone (this function's contract).
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// A string argument, or `None` for NULL.
///
/// # Safety
/// A non-NULL `s` points to a NUL-terminated string.
unsafe fn string_arg(s: Fmi2String) -> Option<String> {
    // SAFETY: not NULL, and NUL-terminated (this function's contract).
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The table entry for `vr`, checked to be of base type `ty`.
fn variable<V: Variables>(vr: u32, ty: BaseType) -> Result<&'static VariableInfo, String> {
    let info = V::TABLE.get(vr as usize).ok_or_else(|| {
        format!("value reference {vr} is not a variable of {} (0..{})", V::MODEL_IDENTIFIER, V::TABLE.len())
    })?;
    let same = info.base_type == ty || (ty == BaseType::Integer && info.base_type == BaseType::Enumeration);
    if !same {
        return Err(format!("value reference {vr} is the {} variable '{}', not {ty}", info.base_type, info.name));
    }
    Ok(info)
}

/// Whether a variable may be set in `state` (FMI 2.0 section 4.2.4, the table of fmi2SetXXX).
fn settable(info: &VariableInfo, state: State) -> Result<(), String> {
    let exact_or_approx = matches!(info.initial, Some(Initial::Exact | Initial::Approx));
    let ok = info.variability != Variability::Constant
        && match state {
            State::Instantiated => exact_or_approx || info.causality == Causality::Input,
            State::InitializationMode => info.initial == Some(Initial::Exact) || info.causality == Causality::Input,
            State::StepComplete => {
                info.causality == Causality::Input
                    || (info.causality == Causality::Parameter && info.variability == Variability::Tunable)
            }
            _ => false,
        };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "variable '{}' ({:?}, {:?}) cannot be set in state {state:?}",
            info.name, info.causality, info.variability
        ))
    }
}

/// The body of the fmi2GetXXX functions but fmi2GetString.
///
/// # Safety
/// `vr` and `out` are arrays of `n` elements as [`slice`] and [`slice_mut`] say.
unsafe fn get<M: Model, C>(
    handle: Option<&Handle<M>>,
    ty: BaseType,
    vr: *const Fmi2ValueReference,
    n: usize,
    out: *mut C,
    read: impl Fn(&M::Variables, u32) -> C,
) -> Fmi2Status {
    guarded(handle, Call::Get(ty), |inst| {
        let n = count::<M::Variables>(n)?;
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: `out` has room for `n` values (this function's contract).
        let out = unsafe { slice_mut(out, n, "value") }?;
        for &r in vrs {
            variable::<M::Variables>(r, ty)?;
        }
        inst.core.refresh()?;
        for (o, &r) in out.iter_mut().zip(vrs) {
            *o = read(&inst.core.vars, r);
        }
        Ok(status::OK)
    })
}

/// The body of the fmi2SetXXX functions.
///
/// # Safety
/// `vr` and `values` are arrays of `n` elements as [`slice`] says.
unsafe fn set<M: Model, C: Copy, T>(
    handle: Option<&Handle<M>>,
    ty: BaseType,
    vr: *const Fmi2ValueReference,
    n: usize,
    values: *const C,
    convert: impl Fn(&VariableInfo, C) -> Result<T, String>,
    write: impl Fn(&mut M::Variables, u32, T),
) -> Fmi2Status {
    guarded(handle, Call::Set(ty), |inst| {
        let n = count::<M::Variables>(n)?;
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: `values` holds `n` values (this function's contract).
        let values = unsafe { slice(values, n, "value") }?;
        let state = inst.core.state;
        // Check all before changing any, so a refused call leaves the variables as they were.
        let mut converted = Vec::with_capacity(n);
        for (&r, &x) in vrs.iter().zip(values) {
            let info = variable::<M::Variables>(r, ty)?;
            settable(info, state)?;
            converted.push((info, convert(info, x)?));
        }
        for (info, x) in converted {
            write(&mut inst.core.vars, info.value_reference, x);
            if matches!(info.causality, Causality::Parameter) && state != State::StepComplete {
                inst.core.needs_initialize = true;
            }
        }
        inst.core.dirty = true;
        Ok(status::OK)
    })
}

pub(crate) fn in_range(info: &VariableInfo, x: f64) -> Result<(), String> {
    if x.is_nan() || x.is_infinite() {
        return Err(format!("value {x} for '{}' is not a finite number", info.name));
    }
    if x < info.min || x > info.max {
        return Err(format!("value {x} for '{}' lies outside [{}, {}]", info.name, info.min, info.max));
    }
    Ok(())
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe { get::<M, _>(handle, BaseType::Real, vr, n, v, |vars, r| vars.get_real(r)) }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe { get::<M, _>(handle, BaseType::Integer, vr, n, v, |vars, r| vars.get_integer(r)) }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe { get::<M, _>(handle, BaseType::Boolean, vr, n, v, |vars, r| vars.get_boolean(r) as Fmi2Boolean) }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::Get(BaseType::String), |inst| {
        let n = count::<M::Variables>(n)?;
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: `v` has room for `n` strings (this function's contract).
        let out = unsafe { slice_mut(v, n, "value") }?;
        for &r in vrs {
            variable::<M::Variables>(r, BaseType::String)?;
        }
        inst.core.refresh()?;
        inst.returned_strings = vrs.iter().map(|&r| c_string(inst.core.vars.get_string(r))).collect();
        for (o, s) in out.iter_mut().zip(&inst.returned_strings) {
            *o = s.as_ptr();
        }
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe {
        set::<M, _, _>(
            handle,
            BaseType::Real,
            vr,
            n,
            v,
            |info, x| in_range(info, x).map(|_| x),
            |vars, r, x| vars.set_real(r, x),
        )
    }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe {
        set::<M, _, _>(
            handle,
            BaseType::Integer,
            vr,
            n,
            v,
            |info, x| in_range(info, x as f64).map(|_| x),
            |vars, r, x| vars.set_integer(r, x),
        )
    }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe {
        set::<M, _, _>(
            handle,
            BaseType::Boolean,
            vr,
            n,
            v,
            |info, x| match x {
                FMI2_TRUE => Ok(true),
                FMI2_FALSE => Ok(false),
                other => Err(format!("value {other} for '{}' is neither fmi2True (1) nor fmi2False (0)", info.name)),
            },
            |vars, r, x| vars.set_boolean(r, x),
        )
    }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    let convert = |info: &VariableInfo, x| {
        // SAFETY: each of the `n` strings is NULL or NUL-terminated (the module's contract).
        unsafe { string_arg(x) }.ok_or_else(|| format!("string value for '{}' is NULL", info.name))
    };
    // SAFETY: `vr` and `v` hold `n` elements (the module's contract).
    unsafe { set::<M, _, _>(handle, BaseType::String, vr, n, v, convert, |vars, r, x| vars.set_string(r, x)) }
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
    _resources: Fmi2String,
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
        let display = c_string(instance_name.as_deref().unwrap_or(""));
        let refuse = |why: String| {
            emit(
                logger,
                env,
                &display,
                status::ERROR,
                crate::instance::CATEGORY_ERROR,
                &format!("fmi2Instantiate: {why}"),
            );
            None
        };
        let Some(instance_name) = instance_name else {
            return refuse("instanceName is NULL".into());
        };
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "{} supports only Co-Simulation (fmuType {FMI2_CO_SIMULATION}), not fmuType {fmu_type}",
                M::Variables::MODEL_IDENTIFIER
            ));
        }
        // SAFETY: `guid` is NULL or NUL-terminated (the module's contract).
        match unsafe { string_arg(guid) } {
            Some(g) if g == M::Variables::GUID => {}
            None => return refuse("fmuGUID is NULL".into()),
            Some(g) => {
                // The importer's text, shown cut short: it may be anything.
                let shown: String = g.chars().take(64).collect();
                return refuse(format!(
                    "fmuGUID \"{shown}\" does not match this binary's {} (modelDescription.xml and binary differ)",
                    M::Variables::GUID
                ));
            }
        }
        let handle = Handle::<M>::new(Logger::new(c_string(&instance_name), logger, env), logging_on != FMI2_FALSE);
        handle.enter().expect("a new instance is free").debug(|| "fmi2Instantiate".to_string());
        Some(Box::into_raw(Box::new(handle)) as Fmi2Component)
    });
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// The body of `fmi2FreeInstance`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    let mut free = false;
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::FreeInstance, |inst| {
        // States not freed by the importer go with their instance.
        for s in inst.states.drain() {
            // SAFETY: every recorded state came from Box::into_raw in `store` and is freed once,
            // here or in fmi2FreeFMUstate, which removes it from the record.
            drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
        }
        // Retired while this call still holds the instance: a call arriving from now on is
        // refused without entering.
        // SAFETY: `c` was just found live by `guarded`.
        if let Some(handle) = unsafe { Handle::<M>::from_ptr(c) } {
            handle.retire();
        }
        free = true;
        Ok(status::OK)
    });
    if free {
        // SAFETY: `c` came from Box::into_raw in instantiate and was just checked to be live.
        let handle = unsafe { &*(c as *const Handle<M>) };
        // A call that found the instance live before it was retired may have entered since: the
        // memory goes only once no call is inside, and the flag is then kept, so none enters.
        let entered = loop {
            match handle.enter() {
                Some(e) => break e,
                None => std::hint::spin_loop(),
            }
        };
        std::mem::forget(entered);
        // SAFETY: as above; no other call is inside or can enter, and this is the last use.
        let handle = unsafe { Box::from_raw(c as *mut Handle<M>) };
        let _ = catch_unwind(AssertUnwindSafe(|| drop(handle)));
    }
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SetDebugLogging, |inst| {
        // SAFETY: `categories` holds `n` strings, each NULL or NUL-terminated (the module's
        // contract).
        let names = unsafe { slice(categories, n, "categories") }?
            .iter()
            .map(|&s| unsafe { string_arg(s) }.ok_or_else(|| "a category name is NULL".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        inst.set_debug_logging(on != FMI2_FALSE, &names)?;
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SetupExperiment, |inst| {
        if !(start_time.abs() <= MAX_TIME) {
            return Err(format!("startTime {start_time} lies outside [-{MAX_TIME:e}, {MAX_TIME:e}] s"));
        }
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        if let Some(s) = stop
            && !(s >= start_time && s <= MAX_TIME)
        {
            return Err(format!("stopTime {s} is not between startTime {start_time} and {MAX_TIME:e} s"));
        }
        let core = &mut inst.core;
        core.start_time = start_time;
        core.time = start_time;
        core.stop_time = stop;
        core.needs_initialize = true;
        Ok(status::OK)
    })
}

/// The body of `fmi2EnterInitializationMode`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::EnterInitializationMode, |inst| {
        inst.core.state = State::InitializationMode;
        Ok(status::OK)
    })
}

/// The body of `fmi2ExitInitializationMode`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::ExitInitializationMode, |inst| {
        inst.core.refresh()?;
        inst.core.state = State::StepComplete;
        Ok(status::OK)
    })
}

/// The body of `fmi2Terminate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::Terminate, |inst| {
        inst.core.state = State::Terminated;
        Ok(status::OK)
    })
}

/// The body of `fmi2Reset`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::Reset, |inst| {
        inst.core = Core::new();
        Ok(status::OK)
    })
}

/// Relative tolerance for matching the master's communication point with the model time: masters
/// that count time in integer ticks and convert differ from a running sum by a few ulps.
const TIME_MATCH: f64 = 1e-9;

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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::DoStep, |inst| {
        let core = &mut inst.core;
        if !(step >= MIN_STEP && current + step <= MAX_TIME && current + step > current) {
            return Err(format!(
                "communicationStepSize {step} is not at least {MIN_STEP:e} s or ends beyond {MAX_TIME:e} s"
            ));
        }
        if !((current - core.time).abs() <= TIME_MATCH * core.time.abs().max(1.0)) {
            return Err(format!("currentCommunicationPoint {current} does not match the model time {}", core.time));
        }
        if let Some(stop) = core.stop_time
            && current + step > stop + TIME_MATCH * stop.abs().max(1.0)
        {
            return Err(format!("step to {} goes beyond stopTime {stop}", current + step));
        }
        let model = core.model.as_mut().ok_or("model not initialized")?;
        let outcome = model.do_step(&mut core.vars, &inst.input_rates, current, step);
        // Only a model that interpolates can have been given rates: the others' steps stay as
        // cheap as before.
        if M::Variables::CAN_INTERPOLATE_INPUTS {
            inst.input_rates.fill(0.0);
        }
        let outcome = outcome.map_err(|e| e.to_string())?;
        core.time = current + step;
        model.calculate_values(&mut core.vars, core.time);
        crate::instance::finite(&core.vars)?;
        core.dirty = false;
        let beyond = model.max_step().filter(|(max, _)| step > max * (1.0 + TIME_MATCH));
        match outcome {
            StepOutcome::Continue => {
                core.last_step_status = status::OK;
                match beyond {
                    Some((max, approximation)) if !inst.step_warned => {
                        inst.step_warned = true;
                        let message = format!(
                            "fmi2DoStep: communication step {step} s is longer than max_step {max} s: {approximation} \
                             (said once per instance)"
                        );
                        inst.log(status::WARNING, crate::instance::CATEGORY_WARNING, &message);
                        Ok(status::WARNING)
                    }
                    _ => Ok(status::OK),
                }
            }
            StepOutcome::Terminate(why) => {
                core.terminated = true;
                core.state = State::StepFailed;
                core.last_step_status = status::DISCARD;
                inst.log(
                    status::DISCARD,
                    crate::instance::CATEGORY_ERROR,
                    &format!("fmi2DoStep: simulation ends: {why}"),
                );
                Ok(status::DISCARD)
            }
        }
    })
}

/// What fmi2GetFMUstate hands out: a copy of the instance's core, tagged with the GUID of the
/// model that made it.
struct Snapshot<M: Model> {
    guid: &'static str,
    core: Core<M>,
}

/// The snapshot behind a state pointer the importer passed back, used only if this instance
/// handed it out and has not freed it, so a foreign, stale or made-up pointer is never read.
fn snapshot<'a, M: Model>(inst: &Instance<M>, s: Fmi2FmuState) -> Result<&'a mut Snapshot<M>, String> {
    if s.is_null() {
        return Err("FMUstate is NULL".to_string());
    }
    if !inst.states.contains(&(s as usize)) {
        return Err(format!(
            "FMUstate {s:p} is not a live state of this {} instance (foreign, freed, or never handed out)",
            M::Variables::MODEL_IDENTIFIER
        ));
    }
    // SAFETY: `s` is a live state of this instance: made by Box::into_raw in `store` and not freed
    // (freeing removes it from `states`); calls on an instance are serialised, so nothing else
    // holds it now.
    let snap = unsafe { &mut *(s as *mut Snapshot<M>) };
    if snap.guid != M::Variables::GUID {
        return Err(format!("FMUstate {s:p} carries the GUID {}, not this FMU's", snap.guid));
    }
    Ok(snap)
}

/// Stores `core` in the slot: into the state already there (which must be one of ours), or in a
/// new state the instance records as handed out.
fn store<M: Model>(inst: &mut Instance<M>, slot: &mut Fmi2FmuState, core: Core<M>) -> Result<(), String> {
    if slot.is_null() {
        let p = Box::into_raw(Box::new(Snapshot { guid: M::Variables::GUID, core }));
        inst.states.insert(p as usize);
        *slot = p as Fmi2FmuState;
    } else {
        snapshot::<M>(inst, *slot)?.core = core;
    }
    Ok(())
}

/// The body of `fmi2GetFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetFmuState, |inst| {
        // SAFETY: `state` is NULL or points to the importer's FMUstate variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        let core = inst.core.clone();
        store(inst, slot, core)?;
        Ok(status::OK)
    })
}

/// The body of `fmi2SetFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SetFmuState, |inst| {
        inst.core = snapshot::<M>(inst, state)?.core.clone();
        Ok(status::OK)
    })
}

/// The body of `fmi2FreeFMUstate`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::FreeFmuState, |inst| {
        // SAFETY: `state` is NULL or points to the importer's FMUstate variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        if !slot.is_null() {
            snapshot::<M>(inst, *slot)?;
            inst.states.remove(&(*slot as usize));
            // SAFETY: `snapshot` found it a live state of this instance, made by Box::into_raw; it
            // is no longer recorded, so this is its only release.
            drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
            *slot = std::ptr::null_mut();
        }
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SerializedFmuStateSize, |inst| {
        // SAFETY: `size` is NULL or points to the importer's size_t (the module's contract).
        let size = unsafe { size.as_mut() }.ok_or("size is NULL")?;
        *size = encode(&snapshot::<M>(inst, state)?.core)?.len();
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SerializeFmuState, |inst| {
        let encoded = encode(&snapshot::<M>(inst, state)?.core)?;
        if encoded.len() != size {
            return Err(format!("buffer holds {size} bytes, the state needs {}", encoded.len()));
        }
        // SAFETY: `bytes` has room for `size` bytes (the module's contract).
        unsafe { slice_mut(bytes as *mut u8, size, "serializedState") }?.copy_from_slice(&encoded);
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::DeSerializeFmuState, |inst| {
        // SAFETY: `bytes` holds `size` bytes (the module's contract).
        let bytes = unsafe { slice(bytes as *const u8, size, "serializedState") }?;
        // SAFETY: `state` is NULL or points to the importer's FMUstate variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        let core = decode::<M>(bytes)?;
        store(inst, slot, core)?;
        Ok(status::OK)
    })
}

/// A continuous Real variable of the given causality, and a derivative order the call accepts.
fn derivative_of<V: Variables>(
    vr: u32,
    order: i32,
    causality: Causality,
    max_order: i32,
) -> Result<&'static VariableInfo, String> {
    let info = variable::<V>(vr, BaseType::Real)?;
    if info.causality != causality || info.variability != Variability::Continuous {
        return Err(format!(
            "'{}' is not a continuous Real {}: only those have time derivatives here",
            info.name,
            if causality == Causality::Input { "input" } else { "output" }
        ));
    }
    if !(1..=max_order).contains(&order) {
        return Err(format!("derivative order {order} for '{}' is not between 1 and {max_order}", info.name));
    }
    Ok(info)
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
    if !M::Variables::CAN_INTERPOLATE_INPUTS {
        // SAFETY: as for this function.
        return unsafe { unsupported::<M>(c, Call::SetRealInputDerivatives) };
    }
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::SetRealInputDerivatives, |inst| {
        let n = count::<M::Variables>(n)?;
        // SAFETY: `vr`, `order` and `value` hold `n` elements each (the module's contract).
        let (vrs, orders, values) =
            unsafe { (slice(vr, n, "vr")?, slice(order, n, "order")?, slice(value, n, "value")?) };
        // Check all before changing any.
        for ((&r, &k), &x) in vrs.iter().zip(orders).zip(values) {
            let info = derivative_of::<M::Variables>(r, k, Causality::Input, i32::MAX)?;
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
    })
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
    if M::Variables::MAX_OUTPUT_DERIVATIVE_ORDER < 1 {
        // SAFETY: as for this function.
        return unsafe { unsupported::<M>(c, Call::GetRealOutputDerivatives) };
    }
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetRealOutputDerivatives, |inst| {
        let n = count::<M::Variables>(n)?;
        // SAFETY: `vr` and `order` hold `n` elements each, `value` has room for `n` (the module's
        // contract).
        let (vrs, orders, out) =
            unsafe { (slice(vr, n, "vr")?, slice(order, n, "order")?, slice_mut(value, n, "value")?) };
        for (&r, &k) in vrs.iter().zip(orders) {
            derivative_of::<M::Variables>(r, k, Causality::Output, M::Variables::MAX_OUTPUT_DERIVATIVE_ORDER)?;
        }
        inst.core.refresh()?;
        let core = &inst.core;
        let model = core.model.as_ref().ok_or("model not initialized")?;
        for ((o, &r), &k) in out.iter_mut().zip(vrs).zip(orders) {
            *o = model.output_derivative(&core.vars, r, k, core.time).ok_or_else(|| {
                format!("the derivative of order {k} of '{}' is not known", M::Variables::TABLE[r as usize].name)
            })?;
        }
        Ok(status::OK)
    })
}

/// The functions whose capability flags are false in every lisa-acq model description (or, for
/// the derivative functions, in this one).
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, call: Call) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, call, |_| {
        Err(match call {
            Call::GetDirectionalDerivative => "not supported (providesDirectionalDerivative=\"false\")",
            Call::SetRealInputDerivatives => "not supported (canInterpolateInputs=\"false\")",
            Call::GetRealOutputDerivatives => "not supported (maxOutputDerivativeOrder=\"0\")",
            _ => "not supported (canRunAsynchronuously=\"false\": no step is ever in progress)",
        }
        .to_string())
    })
}

fn unknown_kind(kind: Fmi2StatusKind) -> String {
    format!("status kind {kind} is not answered by this function")
}

/// The body of `fmi2GetStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Status) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetDoStepStatus, |inst| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::DO_STEP_STATUS => *value = inst.core.last_step_status,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    })
}

/// The body of `fmi2GetRealStatus`.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Real) -> Fmi2Status {
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetStatus(BaseType::Real), |inst| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::LAST_SUCCESSFUL_TIME => *value = inst.core.time,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetStatus(BaseType::Integer), |_| Err(unknown_kind(kind)))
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetStatus(BaseType::Boolean), |inst| {
        // SAFETY: `value` is NULL or points to the importer's variable (the module's contract).
        let value = unsafe { value.as_mut() }.ok_or("value is NULL")?;
        match kind {
            status_kind::TERMINATED => *value = inst.core.terminated as Fmi2Boolean,
            _ => return Err(unknown_kind(kind)),
        }
        Ok(status::OK)
    })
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
    // SAFETY: `c` is NULL or an instance of this model (the module's contract); `from_ptr`
    // refuses a pointer whose tag is not this model's.
    let handle = unsafe { Handle::<M>::from_ptr(c) };
    guarded(handle, Call::GetStatus(BaseType::String), |_| {
        Err(match kind {
            status_kind::PENDING_STATUS => {
                "no asynchronous step is pending (canRunAsynchronuously=\"false\")".to_string()
            }
            _ => unknown_kind(kind),
        })
    })
}
