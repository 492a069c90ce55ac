//! The bodies of the functions both standards have, generic over the model and the ABI; each ABI
//! crate's `extern "C"` symbols are these with its own C types and function names.
//!
//! Every function goes through [`guarded`], which rejects instance pointers that are not live
//! instances of this model and ABI in this library's registry (never reading through them), checks the
//! call against the state machine, and turns a model error or a panic into a logged error, so no
//! panic ever unwinds into the importer.
//!
//! # Safety
//! Every pointer argument must be what the standard says it is: an instance returned by this
//! model's instantiation function through the same ABI (or NULL, which is refused), arrays of the
//! stated length, and NUL-terminated strings. That is the importer's side of the contract; this
//! layer checks all that can be checked (NULLs, the instance's identity, references, types,
//! counts, states).

use crate::instance::{
    Abi, CATEGORY_ERROR, CATEGORY_WARNING, CallKind, Core, Handle, Instance, Phase, Saved, StateMachine as _, Status,
    c_string, finite, status,
};
use crate::serialized_state::{decode, encode};
use crate::{
    BaseType, Causality, Fmi3Role, Initial, Interface, MAX_TIME, MIN_STEP, Model, StepOutcome, Variability,
    VariableInfo, Variables,
};
use std::ffi::{CStr, c_void};
use std::os::raw::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// An instance or FMU state as both standards pass it: `void*`.
pub type Ptr = *mut c_void;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".to_string())
}

/// Runs `body` on the instance behind `handle` if `call` is legal in its state, one thread at a
/// time, with a model error or a panic logged and returned as an error.
pub fn guarded<M: Model, A: Abi>(
    handle: Option<&Handle<M, A>>,
    call: A::Call,
    body: impl FnOnce(&mut Instance<M, A>) -> Result<Status, String>,
) -> Status {
    use crate::instance::Log as _;
    // Without a valid instance there is no logger to report to.
    let Some(handle) = handle else {
        return status::ERROR;
    };
    let Some(mut inst) = handle.enter() else {
        handle.logger.log(
            status::ERROR,
            CATEGORY_ERROR,
            &format!(
                "{}: instance in use by another thread ({} allows one call at a time per instance)",
                call.name(),
                A::STANDARD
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

/// [`guarded`] on the instance behind the pointer `c`, if it is a live one of this model and ABI.
///
/// # Safety
/// None on `c`, which the registry checks; the body's own pointer arguments as the
/// [module's contract](self) says.
pub unsafe fn with_instance<M: Model, A: Abi>(
    c: Ptr,
    call: A::Call,
    body: impl FnOnce(&mut Instance<M, A>) -> Result<Status, String>,
) -> Status {
    let lease = Handle::<M, A>::lease(c);
    guarded(lease.as_deref(), call, body)
}

/// A value-reference count, refused before anything is read or allocated when it exceeds the
/// number of variables: no call on this FMU can mean more.
fn count(interface: &Interface, n: usize, extra: usize) -> Result<usize, String> {
    let most = interface.table.len() + extra;
    if n > most {
        return Err(format!("nvr = {n} is more than the {most} variables of {}", interface.model_identifier));
    }
    Ok(n)
}

/// The `nValues` (FMI 3.0) of a call whose variables are all scalars (no array has its type, or
/// the call sets values, which no array takes), which must equal the number of value references.
/// FMI 2.0 passes `n` itself.
fn scalars(n_values: usize, n: usize) -> Result<(), String> {
    if n_values != n {
        return Err(format!(
            "nValues = {n_values} for {n} value references: the variables this call addresses are scalars, so they must be equal"
        ));
    }
    Ok(())
}

/// A get's `nValues` against the values its variables hold, `arrays` the arrays among them with
/// their counts: the message names each array and its dimensions.
fn values_match<V: Variables>(
    vars: &V,
    n_values: usize,
    n: usize,
    total: usize,
    arrays: &[(&VariableInfo, usize)],
) -> Result<(), String> {
    if n_values == total {
        return Ok(());
    }
    let named: Vec<String> = arrays
        .iter()
        .map(|(info, k)| {
            let sizes: Vec<String> = info.dimensions().iter().map(|&d| vars.get_integer(d).to_string()).collect();
            format!("'{}' holds {k} ({})", info.name, sizes.join(" x "))
        })
        .collect();
    let arrays = if named.is_empty() { String::new() } else { format!(": {}", named.join(", ")) };
    Err(format!("nValues = {n_values} for {n} value references, which hold {total} values{arrays}"))
}

/// A slice argument; NULL is accepted only for an empty array.
///
/// # Safety
/// A non-NULL `ptr` points to `n` initialised elements that nothing writes during the call.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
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
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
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
pub unsafe fn string_arg(s: *const c_char) -> Option<String> {
    // SAFETY: not NULL, and NUL-terminated (this function's contract).
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Checks the GUID or instantiation token the importer passed (`what` names the argument).
///
/// # Safety
/// `token` is NULL or NUL-terminated.
pub unsafe fn check_token(interface: &Interface, token: *const c_char, what: &str) -> Result<(), String> {
    // SAFETY: `token` is NULL or NUL-terminated (this function's contract).
    match unsafe { string_arg(token) } {
        Some(g) if g == interface.guid => Ok(()),
        None => Err(format!("{what} is NULL")),
        Some(g) => {
            // The importer's text, shown cut short: it may be anything.
            let shown: String = g.chars().take(64).collect();
            Err(format!(
                "{what} \"{shown}\" does not match this binary's {} (modelDescription.xml and binary differ)",
                interface.guid
            ))
        }
    }
}

/// The variables of a new instance from the resources the importer gave, or why there are none.
pub fn instantiate_variables<V: Variables>(resources: Option<&std::path::Path>) -> Result<V, String> {
    V::instantiate(resources).map_err(|e| e.to_string())
}

/// A new instance with these variables and resources behind a pointer for the importer, its
/// creation traced as `call`.
pub fn new_instance<M: Model, A: Abi>(
    logger: A::Logger,
    logging_on: bool,
    vars: M::Variables,
    resources: Option<std::path::PathBuf>,
    call: A::Call,
) -> Ptr {
    let handle = Handle::<M, A>::new(logger, logging_on, vars, resources);
    handle.enter().expect("a new instance is free").debug(|| call.name().to_string());
    handle.register()
}

/// Whether ABI `A` has the variable: the variables of FMI 3.0 alone are not FMI 2.0's.
fn of_abi<A: Abi>(info: &VariableInfo) -> bool {
    A::ARRAYS || !matches!(info.fmi3, Fmi3Role::Only { .. })
}

/// Whether ABI `A` sets the variable only in Configuration Mode, with the UInt64 functions.
fn structural<A: Abi>(info: &VariableInfo) -> bool {
    A::ARRAYS && info.fmi3 == Fmi3Role::StructuralParameter
}

/// The table entry for `vr`, checked to be a variable of ABI `A` of type `ty`, and a structural
/// parameter if and only if the call addresses those (`structural`, FMI 3.0's UInt64 functions).
fn variable<A: Abi>(
    interface: &Interface,
    vr: u32,
    ty: BaseType,
    structural_call: bool,
) -> Result<&VariableInfo, String> {
    let info = interface.table.get(vr as usize).filter(|i| of_abi::<A>(i)).ok_or_else(|| {
        let known = interface.table.iter().filter(|i| of_abi::<A>(i)).count();
        format!("value reference {vr} is not a variable of {} (0..{known})", interface.model_identifier)
    })?;
    let same = info.base_type == ty || (ty == BaseType::Integer && info.base_type == BaseType::Enumeration);
    if structural_call && !structural::<A>(info) {
        return Err(format!(
            "value reference {vr} is the {} variable '{}', not a structural parameter (the UInt64 variables of {} are its structural parameters)",
            info.base_type, info.name, interface.model_identifier
        ));
    }
    if !same {
        return Err(format!("value reference {vr} is the {} variable '{}', not {ty}", info.base_type, info.name));
    }
    if structural::<A>(info) && !structural_call {
        return Err(format!(
            "'{}' is a structural parameter, a UInt64 in {}: only the UInt64 get and set functions address it",
            info.name,
            A::STANDARD
        ));
    }
    Ok(info)
}

/// Whether a variable may be set in `state` (FMI 2.0 section 4.2.4, the table of fmi2SetXXX; FMI
/// 3.0 sections 2.3 and 4.2, the same for a Co-Simulation FMU without event mode, and its
/// structural parameters in Configuration Mode only).
fn settable<A: Abi>(info: &VariableInfo, state: A::State) -> Result<(), String> {
    if structural::<A>(info) && state.phase() != Phase::Configuration {
        return Err(format!(
            "'{}' is a structural parameter: it can be set in Configuration Mode only (state {state:?})",
            info.name
        ));
    }
    let exact_or_approx = matches!(info.initial, Some(Initial::Exact | Initial::Approx));
    let ok = info.variability != Variability::Constant
        && match state.phase() {
            Phase::Configuration => structural::<A>(info),
            Phase::Instantiated => exact_or_approx || info.causality == Causality::Input,
            Phase::Initialization => info.initial == Some(Initial::Exact) || info.causality == Causality::Input,
            Phase::Step => {
                info.causality == Causality::Input
                    || (info.causality == Causality::Parameter && info.variability == Variability::Tunable)
            }
            Phase::Other => false,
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

/// A value the model's variable `info` accepts: finite and within its declared bounds.
pub fn in_range(info: &VariableInfo, x: f64) -> Result<(), String> {
    if x.is_nan() || x.is_infinite() {
        return Err(format!("value {x} for '{}' is not a finite number", info.name));
    }
    if x < info.min || x > info.max {
        return Err(format!("value {x} for '{}' lies outside [{}, {}]", info.name, info.min, info.max));
    }
    Ok(())
}

/// How a get or set call addresses the variables.
#[derive(Debug, Clone, Copy)]
pub struct Access<A: Abi> {
    /// The function.
    pub call: A::Call,
    /// The variables' type.
    pub ty: BaseType,
    /// The number of values the importer's array holds (FMI 3.0's `nValues`; FMI 2.0 passes the
    /// number of value references).
    pub n_values: usize,
    /// The independent variable is addressed too, as the value reference after the last
    /// variable (FMI 3.0's `time`, read through fmi3GetFloat64 and refused by fmi3SetFloat64).
    pub time: bool,
    /// The call is FMI 3.0's UInt64 get or set, which addresses the structural parameters (kept
    /// as Integers, as FMI 2.0 declares them); no other call does.
    pub structural: bool,
}

/// The values of an array variable of the get's type, row-major; the arrays are Reals, so the
/// other types' gets pass [`no_arrays`].
pub type ArrayReader<V, C> = for<'a> fn(&'a V, u32) -> &'a [C];

/// The [`ArrayReader`] of a type no array has.
pub fn no_arrays<V, C>(_: &V, _: u32) -> &'static [C] {
    &[]
}

/// The body of the get functions but of strings: checks every reference and that `nValues` is
/// the number of values they hold (an array's the product of its dimensions), brings the outputs
/// up to date, then reads.
///
/// # Safety
/// `c` as the [module's contract](self) says; `vr` holds `n` elements, `out` `access.n_values`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get<M: Model, A: Abi, C: Copy>(
    c: Ptr,
    access: Access<A>,
    vr: *const u32,
    n: usize,
    out: *mut C,
    read: impl Fn(&M::Variables, u32) -> C,
    read_array: ArrayReader<M::Variables, C>,
    time: impl Fn(f64) -> C,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let vars = &inst.core.vars;
        let interface = vars.interface();
        let n = count(interface, n, access.time as usize)?;
        let time_vr = access.time.then_some(interface.table.len() as u32);
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        let (mut total, mut arrays) = (0usize, Vec::new());
        for &r in vrs {
            if Some(r) == time_vr {
                total += 1;
                continue;
            }
            let info = variable::<A>(interface, r, access.ty, access.structural)?;
            let k = vars.values_of(info);
            if !info.dimensions().is_empty() {
                arrays.push((info, k));
            }
            total = total.saturating_add(k);
        }
        values_match(vars, access.n_values, n, total, &arrays)?;
        // SAFETY: `out` has room for `access.n_values` values (this function's contract), which
        // is `total`.
        let out = unsafe { slice_mut(out, total, "value") }?;
        inst.core.refresh()?;
        let (vars, mut at) = (&inst.core.vars, 0);
        for &r in vrs {
            if Some(r) == time_vr {
                out[at] = time(inst.core.time);
                at += 1;
                continue;
            }
            let info = &vars.interface().table[r as usize];
            if info.dimensions().is_empty() {
                out[at] = read(vars, r);
                at += 1;
            } else {
                let values = read_array(vars, r);
                let k = vars.values_of(info);
                if values.len() != k {
                    return Err(format!(
                        "'{}' holds {} values, not the {k} of its dimensions: it is computed at initialization",
                        info.name,
                        values.len()
                    ));
                }
                out[at..at + k].copy_from_slice(values);
                at += k;
            }
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, access.call, body) }
}

/// The body of the get functions of strings; the strings stay valid until the next call.
///
/// # Safety
/// `c` as the [module's contract](self) says; `vr` and `out` are arrays of `n` elements.
pub unsafe fn get_string<M: Model, A: Abi>(
    c: Ptr,
    access: Access<A>,
    vr: *const u32,
    n: usize,
    out: *mut *const c_char,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let interface = inst.core.vars.interface();
        let n = count(interface, n, 0)?;
        scalars(access.n_values, n)?;
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: `out` has room for `n` strings (this function's contract).
        let out = unsafe { slice_mut(out, n, "value") }?;
        for &r in vrs {
            variable::<A>(interface, r, access.ty, access.structural)?;
        }
        inst.core.refresh()?;
        inst.returned_strings = vrs.iter().map(|&r| c_string(inst.core.vars.get_string(r))).collect();
        for (o, s) in out.iter_mut().zip(&inst.returned_strings) {
            *o = s.as_ptr();
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, access.call, body) }
}

/// The body of the set functions: every reference, state and value is checked before any is
/// written, so a refused call leaves the variables as they were.
///
/// # Safety
/// `c` as the [module's contract](self) says; `vr` and `values` are arrays of `n` elements.
pub unsafe fn set<M: Model, A: Abi, C: Copy, T>(
    c: Ptr,
    access: Access<A>,
    vr: *const u32,
    n: usize,
    values: *const C,
    convert: impl Fn(&VariableInfo, C) -> Result<T, String>,
    write: impl Fn(&mut M::Variables, u32, T),
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let interface = inst.core.vars.interface();
        let n = count(interface, n, access.time as usize)?;
        let time_vr = access.time.then_some(interface.table.len() as u32);
        scalars(access.n_values, n)?;
        // SAFETY: `vr` holds `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: `values` holds `nValues` values (this function's contract), which is `n`.
        let values = unsafe { slice(values, n, "value") }?;
        let state = inst.core.state;
        let mut converted = Vec::with_capacity(n);
        for (&r, &x) in vrs.iter().zip(values) {
            if Some(r) == time_vr {
                return Err(format!(
                    "value reference {r} is the independent variable 'time', which only the steps advance"
                ));
            }
            let info = variable::<A>(interface, r, access.ty, access.structural)?;
            settable::<A>(info, state)?;
            converted.push((r, info.causality == Causality::Parameter, convert(info, x)?));
        }
        for (r, parameter, x) in converted {
            write(&mut inst.core.vars, r, x);
            if parameter && state.phase() != Phase::Step {
                inst.core.needs_initialize = true;
            }
        }
        inst.core.dirty = true;
        Ok(status::OK)
    };
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, access.call, body) }
}

/// A Real value checked against its variable's bounds.
pub fn real(info: &VariableInfo, x: f64) -> Result<f64, String> {
    in_range(info, x).map(|_| x)
}

/// An Integer value checked against its variable's bounds.
pub fn integer(info: &VariableInfo, x: i32) -> Result<i32, String> {
    in_range(info, x as f64).map(|_| x)
}

/// A string value, refused if NULL.
///
/// # Safety
/// `x` is NULL or NUL-terminated.
pub unsafe fn string(info: &VariableInfo, x: *const c_char) -> Result<String, String> {
    // SAFETY: `x` is NULL or NUL-terminated (this function's contract).
    unsafe { string_arg(x) }.ok_or_else(|| format!("string value for '{}' is NULL", info.name))
}

/// The body of the functions that free an instance (fmi2FreeInstance, fmi3FreeInstance), with the
/// FMU states it still holds. A pointer that is not a live instance (freed already, another
/// model's, made up) is ignored: the function returns nothing to refuse with. An instance another
/// thread is inside a call on is freed for every later call at once, and its memory goes when
/// that call leaves.
///
/// # Safety
/// None on `c`, which the registry checks.
pub unsafe fn free_instance<M: Model, A: Abi>(c: Ptr, call: A::Call) {
    let Some(lease) = Handle::<M, A>::lease(c) else {
        return;
    };
    if lease.free()
        && let Some(inst) = lease.enter()
    {
        inst.debug(|| call.name().to_string());
    }
    // The memory (the instance, its model, its FMU states) goes with the last lease: this one,
    // or that of the call inside.
    drop(lease);
}

/// Releases the FMU states an instance still holds, when it goes.
pub(crate) fn free_states<M: Model, A: Abi>(states: &mut std::collections::HashSet<usize>) {
    for s in states.drain() {
        // SAFETY: every recorded state came from Box::into_raw in `store` and is freed once,
        // here or in `free_fmu_state`, which removes it from the record.
        drop(unsafe { Box::from_raw(s as *mut Snapshot<M, A>) });
    }
}

/// The body of fmi2SetDebugLogging and fmi3SetDebugLogging.
///
/// # Safety
/// `c` as the [module's contract](self) says; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<M: Model, A: Abi>(
    c: Ptr,
    call: A::Call,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        // SAFETY: `categories` holds `n` strings, each NULL or NUL-terminated (this function's
        // contract).
        let names = unsafe { slice(categories, n, "categories") }?
            .iter()
            .map(|&s| unsafe { string_arg(s) }.ok_or_else(|| "a category name is NULL".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        inst.set_debug_logging(on, &names)?;
        Ok(status::OK)
    };
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The experiment's start and stop time, checked (fmi2SetupExperiment, fmi3EnterInitializationMode).
pub fn start_experiment<M: Model, S: crate::instance::StateMachine>(
    core: &mut Core<M, M::Variables, S>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Result<(), String> {
    if !(start_time.abs() <= MAX_TIME) {
        return Err(format!("startTime {start_time} lies outside [-{MAX_TIME:e}, {MAX_TIME:e}] s"));
    }
    if let Some(s) = stop_time
        && !(s >= start_time && s <= MAX_TIME)
    {
        return Err(format!("stopTime {s} is not between startTime {start_time} and {MAX_TIME:e} s"));
    }
    core.start_time = start_time;
    core.time = start_time;
    core.stop_time = stop_time;
    core.needs_initialize = true;
    Ok(())
}

/// Relative tolerance for matching the master's communication point with the model time: masters
/// that count time in integer ticks and convert differ from a running sum by a few ulps.
const TIME_MATCH: f64 = 1e-9;

/// A step the model took.
#[derive(Debug, Clone, PartialEq)]
pub enum Stepped {
    /// The simulation goes on; `warned` if the step was longer than the model's `max_step` and
    /// that was logged (once per instance) as a warning.
    Continue {
        /// A warning was logged.
        warned: bool,
    },
    /// The model ended the simulation at the end of the step, for the reason given.
    Terminate(String),
}

/// The shared part of a communication step: checks the step and the time, runs the model,
/// computes and checks the outputs, and warns once of a step beyond `max_step`.
pub fn advance<M: Model, A: Abi>(
    inst: &mut Instance<M, A>,
    call: A::Call,
    current: f64,
    step: f64,
) -> Result<Stepped, String> {
    let core = &mut inst.core;
    // A master on an integer-nanosecond clock hands over a step of one nanosecond as the
    // difference of two times, off from MIN_STEP by their rounding (a few ulps of the time).
    let rounding = 4.0 * f64::EPSILON * (current.abs() + step.abs());
    if !(step >= MIN_STEP - rounding && current + step <= MAX_TIME && current + step > current) {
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
    let interpolates = core.vars.interface().can_interpolate_inputs;
    let model = core.model.as_mut().ok_or("model not initialized")?;
    let outcome = model.do_step(&mut core.vars, &inst.input_rates, current, step);
    // Only a model that interpolates can have been given rates: the others' steps stay as
    // cheap as before.
    if interpolates {
        inst.input_rates.fill(0.0);
    }
    let outcome = outcome.map_err(|e| e.to_string())?;
    core.time = current + step;
    model.update(&mut core.vars, core.time).map_err(|e| e.to_string())?;
    finite(&core.vars)?;
    core.dirty = false;
    let beyond = model.max_step().filter(|(max, _)| step > max * (1.0 + TIME_MATCH));
    Ok(match outcome {
        StepOutcome::Continue => match beyond {
            Some((max, approximation)) if !inst.step_warned => {
                inst.step_warned = true;
                let message = format!(
                    "{}: communication step {step} s is longer than max_step {max} s: {approximation} \
                     (said once per instance)",
                    call.name()
                );
                inst.log(status::WARNING, CATEGORY_WARNING, &message);
                Stepped::Continue { warned: true }
            }
            _ => Stepped::Continue { warned: false },
        },
        StepOutcome::Terminate(why) => {
            core.terminated = true;
            Stepped::Terminate(why)
        }
    })
}

/// What a get-FMU-state function hands out: what the instance's core saved, tagged with the GUID
/// of the model that made it.
struct Snapshot<M: Model, A: Abi> {
    guid: String,
    core: Saved<M, A::State>,
}

/// The snapshot behind a state pointer the importer passed back, used only if this instance
/// handed it out and has not freed it, so a foreign, stale or made-up pointer is never read.
fn snapshot<'a, M: Model, A: Abi>(inst: &Instance<M, A>, s: Ptr) -> Result<&'a mut Snapshot<M, A>, String> {
    if s.is_null() {
        return Err("FMUstate is NULL".to_string());
    }
    let interface = inst.core.vars.interface();
    if !inst.states.contains(&(s as usize)) {
        return Err(format!(
            "FMUstate {s:p} is not a live state of this {} instance (foreign, freed, or never handed out)",
            interface.model_identifier
        ));
    }
    // SAFETY: `s` is a live state of this instance: made by Box::into_raw in `store` and not freed
    // (freeing removes it from `states`); calls on an instance are serialised, so nothing else
    // holds it now.
    let snap = unsafe { &mut *(s as *mut Snapshot<M, A>) };
    if snap.guid != interface.guid {
        return Err(format!("FMUstate {s:p} carries the GUID {}, not this FMU's", snap.guid));
    }
    Ok(snap)
}

/// Stores `core` in the slot: into the state already there (which must be one of ours), or in a
/// new state the instance records as handed out.
fn store<M: Model, A: Abi>(inst: &mut Instance<M, A>, slot: &mut Ptr, core: Saved<M, A::State>) -> Result<(), String> {
    if slot.is_null() {
        let guid = inst.core.vars.interface().guid.to_string();
        let p = Box::into_raw(Box::new(Snapshot::<M, A> { guid, core }));
        inst.states.insert(p as usize);
        *slot = p as Ptr;
    } else {
        snapshot::<M, A>(inst, *slot)?.core = core;
    }
    Ok(())
}

/// The body of fmi2GetFMUstate and fmi3GetFMUState.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn get_fmu_state<M: Model, A: Abi>(c: Ptr, call: A::Call, state: *mut Ptr) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        // SAFETY: `state` is NULL or points to the importer's FMU state variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        let core = inst.core.save()?;
        store(inst, slot, core)?;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The body of fmi2SetFMUstate and fmi3SetFMUState.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn set_fmu_state<M: Model, A: Abi>(c: Ptr, call: A::Call, state: Ptr) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let saved = &snapshot::<M, A>(inst, state)?.core;
        inst.core.restore(saved)?;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The body of fmi2FreeFMUstate and fmi3FreeFMUState.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn free_fmu_state<M: Model, A: Abi>(c: Ptr, call: A::Call, state: *mut Ptr) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        // SAFETY: `state` is NULL or points to the importer's FMU state variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        if !slot.is_null() {
            snapshot::<M, A>(inst, *slot)?;
            inst.states.remove(&(*slot as usize));
            // SAFETY: `snapshot` found it a live state of this instance, made by Box::into_raw;
            // it is no longer recorded, so this is its only release.
            drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M, A>) });
            *slot = std::ptr::null_mut();
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The body of fmi2SerializedFMUstateSize and fmi3SerializedFMUStateSize.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialized_fmu_state_size<M: Model, A: Abi>(
    c: Ptr,
    call: A::Call,
    state: Ptr,
    size: *mut usize,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        // SAFETY: `size` is NULL or points to the importer's size_t (the module's contract).
        let size = unsafe { size.as_mut() }.ok_or("size is NULL")?;
        *size = encode::<M, A>(&snapshot::<M, A>(inst, state)?.core)?.len();
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The body of fmi2SerializeFMUstate and fmi3SerializeFMUState.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn serialize_fmu_state<M: Model, A: Abi>(
    c: Ptr,
    call: A::Call,
    state: Ptr,
    bytes: *mut u8,
    size: usize,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let encoded = encode::<M, A>(&snapshot::<M, A>(inst, state)?.core)?;
        if encoded.len() != size {
            return Err(format!("buffer holds {size} bytes, the state needs {}", encoded.len()));
        }
        // SAFETY: `bytes` has room for `size` bytes (the module's contract).
        unsafe { slice_mut(bytes, size, "serializedState") }?.copy_from_slice(&encoded);
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// The body of fmi2DeSerializeFMUstate and fmi3DeserializeFMUState.
///
/// # Safety
/// Every pointer argument as the [module's contract](self) says.
pub unsafe fn deserialize_fmu_state<M: Model, A: Abi>(
    c: Ptr,
    call: A::Call,
    bytes: *const u8,
    size: usize,
    state: *mut Ptr,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        // SAFETY: `bytes` holds `size` bytes (the module's contract).
        let bytes = unsafe { slice(bytes, size, "serializedState") }?;
        // SAFETY: `state` is NULL or points to the importer's FMU state variable (the module's
        // contract).
        let slot = unsafe { state.as_mut() }.ok_or("FMUstate pointer is NULL")?;
        let core = decode::<M, A>(bytes, &inst.core.vars)?;
        store(inst, slot, core)?;
        Ok(status::OK)
    };
    // SAFETY: `c` as the module's contract says.
    unsafe { with_instance::<M, A>(c, call, body) }
}

/// A continuous Real variable of the given causality, and a derivative order the call accepts.
pub fn derivative_of<A: Abi>(
    interface: &Interface,
    vr: u32,
    order: i32,
    causality: Causality,
    max_order: i32,
) -> Result<&VariableInfo, String> {
    let info = variable::<A>(interface, vr, BaseType::Real, false)?;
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

/// The body of fmi2GetRealOutputDerivatives and fmi3GetOutputDerivatives, for a model whose
/// `maxOutputDerivativeOrder` is at least 1.
///
/// # Safety
/// `c` as the [module's contract](self) says; `vr` and `order` hold `n` elements, `value` has
/// room for `n`.
pub unsafe fn get_output_derivatives<M: Model, A: Abi>(
    c: Ptr,
    access: Access<A>,
    vr: *const u32,
    n: usize,
    order: *const i32,
    value: *mut f64,
) -> Status {
    let body = |inst: &mut Instance<M, A>| {
        let interface = inst.core.vars.interface();
        if interface.max_output_derivative_order < 1 {
            return Err("not supported (maxOutputDerivativeOrder=\"0\")".to_string());
        }
        let n = count(interface, n, 0)?;
        scalars(access.n_values, n)?;
        // SAFETY: `vr` and `order` hold `n` elements each, `value` has room for `n` (this
        // function's contract).
        let (vrs, orders, out) =
            unsafe { (slice(vr, n, "vr")?, slice(order, n, "order")?, slice_mut(value, n, "value")?) };
        for (&r, &k) in vrs.iter().zip(orders) {
            derivative_of::<A>(interface, r, k, Causality::Output, interface.max_output_derivative_order)?;
        }
        inst.core.refresh()?;
        let core = &inst.core;
        let model = core.model.as_ref().ok_or("model not initialized")?;
        for ((o, &r), &k) in out.iter_mut().zip(vrs).zip(orders) {
            *o = model.output_derivative(&core.vars, r, k, core.time).ok_or_else(|| {
                format!(
                    "the derivative of order {k} of '{}' is not known",
                    core.vars.interface().table[r as usize].name
                )
            })?;
        }
        Ok(status::OK)
    };
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, access.call, body) }
}

/// The body of a function this FMU does not support: an error naming the function (the guard
/// adds its name) and `why`, after the state check.
///
/// # Safety
/// `c` as the [module's contract](self) says.
pub unsafe fn unsupported<M: Model, A: Abi>(c: Ptr, call: A::Call, why: impl FnOnce(&Interface) -> String) -> Status {
    // SAFETY: `c` as this function's contract says.
    unsafe { with_instance::<M, A>(c, call, |inst| Err(why(inst.core.vars.interface()))) }
}

/// Whether the interface of the instance behind `c` satisfies `test`: false for a pointer that
/// is no live instance or one in use by another thread (the call that follows then says so).
///
/// # Safety
/// `c` as the [module's contract](self) says.
pub unsafe fn interface_has<M: Model, A: Abi>(c: Ptr, test: impl FnOnce(&Interface) -> bool) -> bool {
    let lease = Handle::<M, A>::lease(c);
    lease.as_deref().and_then(|h| h.enter()).is_some_and(|inst| test(inst.core.vars.interface()))
}
