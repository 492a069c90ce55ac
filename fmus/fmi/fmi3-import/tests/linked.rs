//! The importer driving a small model exported with `export_fmi3!` into this test binary, bound
//! through [`Library::linked`] exactly as a loaded binary's symbols are, only without dlopen; and
//! what the export layer never does (fmi3Discard, Binary values, fmi3Fatal) through functions
//! swapped into that table.
//!
//! Tally: `sum` integrates `gain * u` over the steps while `enabled`, `steps` counts them, and
//! the simulation ends at the step that makes `steps` reach `limit`.

use fmi3_export::{
    BaseType, Causality, Fmi3Role, Initial, Interface, Model, ModelError, Resources, StepOutcome, Variability,
    VariableInfo, Variables,
};
use fmi3_import::ffi::{Fmi3Binary, Fmi3Instance, Fmi3Status, Fmi3ValueReference, status};
use fmi3_import::{CallError, Functions, IMPORTER_CATEGORY, Instance, Library, Step};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

mod vr {
    pub const GAIN: u32 = 0;
    pub const U: u32 = 1;
    pub const SUM: u32 = 2;
    pub const STEPS: u32 = 3;
    pub const LIMIT: u32 = 4;
    pub const ENABLED: u32 = 5;
    pub const LABEL: u32 = 6;
    /// The independent variable the FMI 3.0 layer adds after the last one.
    pub const TIME: u32 = 7;
}

/// Tally's variables, a row each: value reference, name, type, causality, variability,
/// initial, bounds.
macro_rules! table {
    ($($vr:expr, $name:literal, $ty:ident, $c:ident, $v:ident, $initial:expr, $min:expr, $max:expr;)*) => {
        &[$(VariableInfo {
            name: ::std::borrow::Cow::Borrowed($name),
            value_reference: $vr,
            base_type: BaseType::$ty,
            causality: Causality::$c,
            variability: Variability::$v,
            initial: $initial,
            min: $min,
            max: $max,
            fmi3: Fmi3Role::Same,
        },)*]
    };
}

const INF: f64 = f64::INFINITY;

#[derive(Clone, Serialize, Deserialize)]
struct Vars {
    gain: f64,
    u: f64,
    sum: f64,
    steps: i32,
    limit: i32,
    enabled: bool,
    label: String,
}

impl Default for Vars {
    fn default() -> Self {
        Vars { gain: 1.0, u: 0.0, sum: 0.0, steps: 0, limit: 100, enabled: true, label: "tally".into() }
    }
}

impl Vars {
    /// The GUID (instantiation token).
    #[allow(dead_code)]
    pub const GUID: &'static str = "{3f6c2d1e-7a58-4b90-a1c3-5e8d2f4b6a70}";
    /// Every variable, by value reference.
    #[allow(dead_code)]
    pub const TABLE: &'static [VariableInfo] = table! {
        vr::GAIN, "gain", Real, Parameter, Fixed, Some(Initial::Exact), 0.0, 10.0;
        vr::U, "u", Real, Input, Continuous, None, -INF, INF;
        vr::SUM, "sum", Real, Output, Continuous, Some(Initial::Calculated), -INF, INF;
        vr::STEPS, "steps", Integer, Output, Discrete, Some(Initial::Calculated), -INF, INF;
        vr::LIMIT, "limit", Integer, Parameter, Fixed, Some(Initial::Exact), 1.0, 1000.0;
        vr::ENABLED, "enabled", Boolean, Input, Discrete, None, -INF, INF;
        vr::LABEL, "label", String, Parameter, Tunable, Some(Initial::Exact), -INF, INF;
    };
}

static INTERFACE: Interface = Interface {
    model_identifier: ::std::borrow::Cow::Borrowed("Tally"),
    guid: ::std::borrow::Cow::Borrowed(Vars::GUID),
    table: ::std::borrow::Cow::Borrowed(Vars::TABLE),
    log_categories: ::std::borrow::Cow::Borrowed(&[
        ::std::borrow::Cow::Borrowed("logStatusError"),
        ::std::borrow::Cow::Borrowed("logStatusWarning"),
        ::std::borrow::Cow::Borrowed("logCalls"),
    ]),
    can_interpolate_inputs: false,
    max_output_derivative_order: 1,
};

impl Variables for Vars {
    fn interface(&self) -> &Interface {
        &INTERFACE
    }
    fn instantiate(_: Resources) -> Result<Self, ModelError> {
        Ok(Self::default())
    }
    fn get_real(&self, r: u32) -> f64 {
        match r {
            vr::GAIN => self.gain,
            vr::U => self.u,
            _ => self.sum,
        }
    }
    fn set_real(&mut self, r: u32, x: f64) {
        match r {
            vr::GAIN => self.gain = x,
            vr::U => self.u = x,
            _ => self.sum = x,
        }
    }
    fn get_integer(&self, r: u32) -> i32 {
        if r == vr::STEPS { self.steps } else { self.limit }
    }
    fn set_integer(&mut self, r: u32, x: i32) {
        if r == vr::STEPS { self.steps = x } else { self.limit = x }
    }
    fn get_boolean(&self, _: u32) -> bool {
        self.enabled
    }
    fn set_boolean(&mut self, _: u32, x: bool) {
        self.enabled = x
    }
    fn get_string(&self, _: u32) -> &str {
        &self.label
    }
    fn set_string(&mut self, _: u32, x: String) {
        self.label = x
    }
}

#[derive(Clone, Serialize, Deserialize)]
struct Tally {
    sum: f64,
    steps: i32,
}

impl Model for Tally {
    type Variables = Vars;
    fmi3_export::saved_as_copy!();
    fn initialize(_: &Vars, _: f64) -> Result<Self, ModelError> {
        Ok(Tally { sum: 0.0, steps: 0 })
    }
    fn calculate_values(&self, v: &mut Vars, _: f64) {
        (v.sum, v.steps) = (self.sum, self.steps);
    }
    fn do_step(&mut self, v: &mut Vars, _: &[f64], _: f64, step: f64) -> Result<StepOutcome, ModelError> {
        if v.enabled {
            self.sum += v.gain * v.u * step;
        }
        self.steps += 1;
        Ok(if self.steps >= v.limit {
            StepOutcome::Terminate("the limit is reached".into())
        } else {
            StepOutcome::Continue
        })
    }
    fn output_derivative(&self, v: &Vars, _: u32, order: i32, _: f64) -> Option<f64> {
        (order == 1).then_some(if v.enabled { v.gain * v.u } else { 0.0 })
    }
    fn max_step(&self) -> Option<(f64, &'static str)> {
        Some((1.0, "a longer step sums u as if it were held"))
    }
}

fmi3_export::export_fmi3!(Tally);

/// The functions `export_fmi3!` wrote into this binary.
fn functions() -> Functions {
    use fmi3_exports::*;
    fmi3_import::linked_functions!()
}

fn library() -> &'static Arc<Library> {
    static LIB: OnceLock<Arc<Library>> = OnceLock::new();
    // SAFETY: each is the export layer's function of that name, as an FMU binary exports it.
    LIB.get_or_init(|| Arc::new(unsafe { Library::linked(functions()) }))
}

/// An instance of `lib` in Step Mode at time 0, with `limit` and `label` set before.
fn initialized(lib: &Arc<Library>, name: &str, limit: i32) -> Instance {
    let mut i = Instance::new(lib.clone(), name, Vars::GUID, "", false).unwrap();
    i.set_int32(&[vr::LIMIT], &[limit]).unwrap();
    i.set_float64(&[vr::GAIN], &[2.0]).unwrap();
    i.enter_initialization_mode(None, 0.0, Some(10.0)).unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn step(i: &mut Instance, t: f64, h: f64) -> Step {
    i.do_step(t, h).unwrap_or_else(|e| panic!("{e}"))
}

fn float64(i: &mut Instance, r: u32) -> f64 {
    let mut out = [f64::NAN];
    i.get_float64(&[r], &mut out).unwrap();
    out[0]
}

#[test]
fn float64_int32_boolean_and_string_values_go_both_ways_and_steps_use_them() {
    assert_eq!(library().version(), "3.0");
    let mut i = initialized(library(), "values", 100);
    assert_eq!(i.name(), "values");
    i.set_float64(&[vr::U], &[1.5]).unwrap();
    let done = Step {
        status: status::OK,
        event_handling_needed: false,
        terminate_simulation: false,
        early_return: false,
        last_successful_time: 0.5,
    };
    assert_eq!(step(&mut i, 0.0, 0.5), done);
    let mut out = [0.0; 2];
    i.get_float64(&[vr::SUM, vr::TIME], &mut out).unwrap();
    assert_eq!(out, [1.5, 0.5]);
    let mut d = [f64::NAN];
    i.get_output_derivatives(&[vr::SUM], &[1], &mut d).unwrap();
    assert_eq!(d, [3.0]);

    i.set_boolean(&[vr::ENABLED], &[false]).unwrap();
    let mut enabled = [true];
    i.get_boolean(&[vr::ENABLED], &mut enabled).unwrap();
    assert_eq!(enabled, [false]);
    step(&mut i, 0.5, 0.5);
    let mut steps = [0];
    i.get_int32(&[vr::STEPS], &mut steps).unwrap();
    assert_eq!((float64(&mut i, vr::SUM), steps[0]), (1.5, 2), "disabled: counted, not summed");

    assert_eq!(i.get_string(&[vr::LABEL], 1).unwrap(), ["tally"]);
    i.set_string(&[vr::LABEL], &["zwei\0te"]).unwrap();
    assert_eq!(i.get_string(&[vr::LABEL], 1).unwrap(), ["zwei\u{FFFD}te"], "a NUL cannot cross, it is replaced");
    i.terminate().unwrap();
    assert!(i.take_log().is_empty(), "logging is off");
}

#[test]
fn the_model_ending_the_simulation_is_a_flag_and_a_further_step_an_error_naming_it() {
    let mut i = initialized(library(), "ender", 2);
    assert!(!step(&mut i, 0.0, 0.25).terminate_simulation);
    let last = step(&mut i, 0.25, 0.25);
    assert_eq!((last.status, last.terminate_simulation, last.last_successful_time), (status::OK, true, 0.5));
    let why: Vec<String> = i.take_log().into_iter().map(|m| m.message).collect();
    assert_eq!(why, ["fmi3DoStep: simulation ends: the limit is reached"], "logged with logging off");
    let e = i.do_step(0.5, 0.25).unwrap_err();
    assert_eq!((e.instance.as_str(), e.function, e.status), ("ender", "fmi3DoStep", status::ERROR));
    assert!(
        e.to_string().starts_with(
            "instance 'ender': fmi3DoStep returned fmi3Error: fmi3DoStep: the model ended the simulation at 0.5 s"
        ),
        "{e}"
    );
    // Back to Instantiated: the same instance runs again.
    i.reset().unwrap();
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(!step(&mut i, 0.0, 0.25).terminate_simulation);
}

#[test]
fn a_state_set_again_or_serialized_into_another_instance_continues_identically() {
    let run = |i: &mut Instance, from: u32| -> Vec<u64> {
        (from..from + 8)
            .map(|k| {
                let t = f64::from(k) * 0.25;
                i.set_float64(&[vr::U], &[t.sin()]).unwrap();
                step(i, t, 0.25);
                float64(i, vr::SUM).to_bits()
            })
            .collect()
    };
    let mut a = initialized(library(), "a", 100);
    run(&mut a, 0);
    let saved = a.get_state().unwrap();
    let bytes = a.serialize_state(&saved).unwrap();
    let first = run(&mut a, 8);
    a.set_state(&saved).unwrap();
    a.free_state(saved).unwrap();
    assert_eq!(run(&mut a, 8), first, "set back in the same instance");

    let mut b = initialized(library(), "b", 100);
    let restored = b.deserialize_state(&bytes).unwrap();
    b.set_state(&restored).unwrap();
    b.free_state(restored).unwrap();
    assert_eq!(run(&mut b, 8), first, "deserialized in another");
    assert!(b.deserialize_state(&bytes[..bytes.len() - 1]).is_err(), "a truncated state is refused");
}

#[test]
fn a_refused_call_is_an_error_naming_the_instance_the_function_and_what_was_logged() {
    let mut i = initialized(library(), "refused", 100);
    let e = i.get_float64(&[999], &mut [0.0]).unwrap_err();
    assert_eq!((e.function, e.status, e.log.len()), ("fmi3GetFloat64", status::ERROR, 1));
    assert_eq!((e.log[0].instance.as_str(), e.log[0].status), ("refused", status::ERROR));
    assert_eq!(e.to_string(), format!("instance 'refused': fmi3GetFloat64 returned fmi3Error: {}", e.log[0].message));
    assert!(e.log[0].message.contains("value reference 999 is not a variable of Tally"), "{e}");
    assert!(i.take_log().is_empty(), "the error took the log");
    i.reset().unwrap();
    let e = i.get_binary(&[vr::LABEL], 1).unwrap_err();
    assert!(e.function == "fmi3GetBinary" && e.to_string().contains("no variable of Tally has type Binary"), "{e}");

    let e = Instance::new(library().clone(), "stranger", "{not-the-token}", "", true).err().expect("refused");
    assert_eq!((e.function, e.status), ("fmi3InstantiateCoSimulation", status::ERROR));
    assert!(e.to_string().contains("instantiationToken \"{not-the-token}\" does not match"), "{e}");
}

#[test]
fn a_step_longer_than_the_model_resolves_warns_and_the_warning_is_logged() {
    let mut i = Instance::new(library().clone(), "long", Vars::GUID, "/nonexistent/resources/", true).unwrap();
    i.enter_initialization_mode(Some(1e-6), 0.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    let s = step(&mut i, 0.0, 2.0);
    assert_eq!((s.status, s.last_successful_time), (status::WARNING, 2.0));
    let log = i.take_log();
    assert!(log.iter().any(|m| m.status == status::WARNING && m.message.contains("sums u as if")), "{log:?}");
}

/// A library whose functions are this binary's but for the ones `edit` swaps in.
fn library_with(edit: impl FnOnce(&mut Functions)) -> Arc<Library> {
    let mut f = functions();
    edit(&mut f);
    // SAFETY: the swapped-in functions below keep the FMI 3.0 contract of their names.
    Arc::new(unsafe { Library::linked(f) })
}

/// fmi3DoStep that does not step: fmi3Discard, having set the end flag and half the step, as an
/// FMU may (the standard leaves the out-arguments undefined then).
unsafe extern "C" fn discarding_step(
    _: Fmi3Instance,
    time: f64,
    step: f64,
    _: bool,
    _: *mut bool,
    terminate: *mut bool,
    _: *mut bool,
    last: *mut f64,
) -> Fmi3Status {
    // SAFETY: the importer passes valid out pointers.
    unsafe { (*terminate, *last) = (true, time + step / 2.0) };
    status::DISCARD
}

#[test]
fn a_discarded_step_is_a_step_whose_flags_the_master_reads() {
    let lib = library_with(|f| f.do_step = discarding_step);
    let mut i = initialized(&lib, "discard", 100);
    let s = i.do_step(1.0, 0.5).unwrap();
    assert_eq!((s.status, s.terminate_simulation, s.last_successful_time), (status::DISCARD, true, 1.25));
}

/// Every value the binary fakes hand back or were handed, by value reference.
static BINARIES: Mutex<Vec<Vec<u8>>> = Mutex::new(Vec::new());

/// fmi3SetBinary that keeps the values, one per reference, in [`BINARIES`].
unsafe extern "C" fn keeping_set_binary(
    _: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    sizes: *const usize,
    values: *const Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    assert_eq!(n, n_values);
    // SAFETY: the importer passes arrays of the lengths given, each value of its size.
    let (vr, sizes, values) = unsafe {
        (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(sizes, n), std::slice::from_raw_parts(values, n))
    };
    let mut kept = BINARIES.lock().unwrap();
    for k in 0..n {
        // SAFETY: as above.
        let value = unsafe { std::slice::from_raw_parts(values[k], sizes[k]) };
        kept[vr[k] as usize] = value.to_vec();
    }
    status::OK
}

/// fmi3GetBinary that returns [`BINARIES`], but for reference 100 a size of 2 GiB and for 101 a
/// NULL value of one byte.
unsafe extern "C" fn faking_get_binary(
    _: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    n: usize,
    sizes: *mut usize,
    values: *mut Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    assert_eq!(n, n_values);
    let kept = BINARIES.lock().unwrap();
    for k in 0..n {
        // SAFETY: the importer passes arrays of the lengths given.
        let (r, size, value) = unsafe { (*vr.add(k), &mut *sizes.add(k), &mut *values.add(k)) };
        (*size, *value) = match r {
            100 => (2 << 30, kept[0].as_ptr()),
            101 => (1, std::ptr::null()),
            _ => (kept[r as usize].len(), kept[r as usize].as_ptr()),
        };
    }
    // The pointers stay valid after the lock: the test does not set values while it gets them.
    status::OK
}

#[test]
fn binary_values_are_copied_with_their_sizes_and_absurd_ones_refused() {
    *BINARIES.lock().unwrap() = vec![Vec::new(); 3];
    let lib = library_with(|f| (f.get_binary, f.set_binary) = (faking_get_binary, keeping_set_binary));
    let mut i = initialized(&lib, "binary", 100);
    i.set_binary(&[0, 2], &[b"\x00\xffbytes", b""]).unwrap();
    assert_eq!(i.get_binary(&[2, 0, 1], 3).unwrap(), [b"".to_vec(), b"\x00\xffbytes".to_vec(), b"".to_vec()]);

    let refused = |e: CallError, why: &str| {
        assert_eq!((e.function, e.status), ("fmi3GetBinary", status::ERROR));
        let m = e.log.last().unwrap();
        assert_eq!((m.category.as_str(), m.message.as_str()), (IMPORTER_CATEGORY, why));
    };
    refused(i.get_binary(&[0, 100], 2).unwrap_err(), "fmi3GetBinary: value 1 has 2147483648 bytes, more than 1 GiB");
    refused(i.get_binary(&[101], 1).unwrap_err(), "fmi3GetBinary: value 0 of 1 bytes is NULL");
}

static FREED: AtomicUsize = AtomicUsize::new(0);

/// fmi3FreeInstance that counts, then frees.
unsafe extern "C" fn counting_free(instance: Fmi3Instance) {
    FREED.fetch_add(1, Ordering::SeqCst);
    // SAFETY: the importer frees each of its instances once.
    unsafe { fmi3_exports::fmi3FreeInstance(instance) }
}

unsafe extern "C" fn fatal_terminate(_: Fmi3Instance) -> Fmi3Status {
    status::FATAL
}

#[test]
fn after_fmi3_fatal_no_instance_of_the_fmu_is_freed() {
    let lib = library_with(|f| (f.free_instance, f.terminate) = (counting_free, fatal_terminate));
    let (mut doomed, bystander) = (initialized(&lib, "doomed", 100), initialized(&lib, "bystander", 100));
    drop(initialized(&lib, "before", 100));
    assert_eq!(FREED.load(Ordering::SeqCst), 1, "freed while all is well");
    assert_eq!(doomed.terminate().unwrap_err().status, status::FATAL);
    drop((doomed, bystander));
    assert_eq!(FREED.load(Ordering::SeqCst), 1, "the standard allows no call after fmi3Fatal");
}
