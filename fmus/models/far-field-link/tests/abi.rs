//! The export layer through its C ABI, exactly as an importer sees it: the built
//! `libfar_field_link.so` is loaded with dlopen and driven through its FMI 2.0 functions.

use far_field_link_variables::{Variables, vr};
use fmi2_export::Variables as _;
use fmi2_export::ffi::{self, Fmi2Component, status};
use fmi2_import::{Instance, Library, LogBook, callbacks};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

const GUID: &str = Variables::GUID;

fn library() -> &'static Arc<Library> {
    static LIB: OnceLock<Arc<Library>> = OnceLock::new();
    LIB.get_or_init(|| {
        // tests run from target/<profile>/deps; cargo puts the cdylib one level up.
        let exe = std::env::current_exe().unwrap();
        let path: PathBuf = exe.parent().unwrap().parent().unwrap().join("libfar_field_link.so");
        Arc::new(Library::open(&path).unwrap_or_else(|e| panic!("{e}")))
    })
}

fn instance(name: &str) -> Instance {
    Instance::new(library().clone(), name, GUID, "file:///nonexistent", false).unwrap()
}

fn initialized(name: &str, start: &[(u32, f64)]) -> Instance {
    let mut i = instance(name);
    i.setup_experiment(0.0, None).unwrap();
    let (refs, values): (Vec<u32>, Vec<f64>) = start.iter().copied().unzip();
    i.set_real(&refs, &values).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn logged(i: &Instance) -> String {
    i.take_log().iter().map(|m| m.to_string()).collect::<Vec<_>>().join("\n")
}

fn real(i: &mut Instance, r: u32) -> f64 {
    let mut out = [0.0];
    i.get_real(&[r], &mut out).unwrap();
    out[0]
}

#[test]
fn platform_and_version() {
    assert_eq!(library().types_platform(), "default");
    assert_eq!(library().version(), "2.0");
}

#[test]
fn do_step_before_initialization_is_an_error_not_a_crash() {
    let mut i = instance("early");
    let e = i.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(e.status, status::ERROR);
    let text = e.to_string();
    assert!(text.contains("fmi2DoStep: not allowed in state Instantiated"), "{text}");
    // After an error only reset (or free) brings the instance back.
    assert!(i.enter_initialization_mode().is_err());
    i.reset().unwrap();
    i.enter_initialization_mode().unwrap();
}

#[test]
fn instantiation_checks_guid_and_callbacks() {
    let lib = library();
    let book = LogBook::default();
    let cb = callbacks(&book);
    let name = CString::new("x").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let guid = CString::new(GUID).unwrap();
    let f = lib.functions;
    unsafe {
        let c = (f.instantiate)(name.as_ptr(), ffi::FMI2_CO_SIMULATION, wrong.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(c.is_null());
        let log = book.take();
        assert!(
            log[0].message.starts_with(
                "fmi2Instantiate: fmuGUID \"{00000000-0000-0000-0000-000000000000}\" does not match this binary's"
            ),
            "{:?}",
            log
        );
        assert!(
            (f.instantiate)(name.as_ptr(), ffi::FMI2_CO_SIMULATION, std::ptr::null(), std::ptr::null(), &cb, 0, 0)
                .is_null()
        );
        assert_eq!(book.take()[0].message, "fmi2Instantiate: fmuGUID is NULL");
        assert!(
            (f.instantiate)(
                name.as_ptr(),
                ffi::FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
        let mut no_logger = cb;
        no_logger.logger = None;
        assert!(
            (f.instantiate)(name.as_ptr(), ffi::FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), &no_logger, 0, 0)
                .is_null()
        );
        let me = (f.instantiate)(name.as_ptr(), ffi::FMI2_MODEL_EXCHANGE, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(me.is_null());
        assert!(book.take()[0].message.contains("only Co-Simulation"));
        // A NULL component is refused without touching anything.
        assert_eq!((f.do_step)(std::ptr::null_mut(), 0.0, 1.0, 0), status::ERROR);
        assert_eq!((f.terminate)(std::ptr::null_mut()), status::ERROR);
    }
}

#[test]
fn unknown_references_and_wrong_types_are_named() {
    let mut i = initialized("refs", &[]);
    let e = i.get_real(&[999], &mut [0.0]).unwrap_err().to_string();
    assert!(e.contains("value reference 999 is not a variable of FarFieldLink"), "{e}");
    let mut i = initialized("types", &[]);
    let e = i.get_integer(&[vr::SENSOR_POWER], &mut [0]).unwrap_err().to_string();
    assert!(e.contains("is the Real variable 'sensor_power', not Integer"), "{e}");
}

#[test]
fn bad_values_are_refused_before_anything_changes() {
    let mut i = initialized("nan", &[]);
    let e = i.set_real(&[vr::TX_POINT_Y, vr::TX_POINT_X], &[1e-6, f64::NAN]).unwrap_err().to_string();
    assert!(e.contains("value NaN for 'tx_point_x' is not a finite number"), "{e}");
    // The valid value before it in the same call was not applied either.
    assert_eq!(real(&mut i, vr::TX_POINT_Y), 0.0);
    let mut i = instance("range");
    let e = i.set_real(&[vr::DELIVERY_EFFICIENCY], &[1.5]).unwrap_err().to_string();
    assert!(e.contains("'delivery_efficiency' lies outside [0, 1]"), "{e}");
    let mut i = initialized("output", &[]);
    let e = i.set_real(&[vr::SENSOR_POWER], &[1.0]).unwrap_err().to_string();
    assert!(e.contains("'sensor_power' (Output, Continuous) cannot be set in state StepComplete"), "{e}");
    let mut i = initialized("fixed", &[]);
    let e = i.set_real(&[vr::DISTANCE], &[1e9]).unwrap_err().to_string();
    assert!(e.contains("cannot be set in state StepComplete"), "{e}");
}

#[test]
fn unphysical_parameters_are_refused_naming_them() {
    let mut i = instance("zero");
    i.setup_experiment(0.0, None).unwrap();
    let e = i.set_real(&[vr::TRUNCATION_RATIO], &[0.0]).unwrap_err().to_string();
    assert!(e.contains("'truncation_ratio' lies outside [0.2, 3]"), "{e}");
}

#[test]
fn step_checks_time_and_size() {
    let mut i = initialized("time", &[]);
    let e = i.do_step(1.0, 0.1).unwrap_err().to_string();
    assert!(e.contains("currentCommunicationPoint 1 does not match the model time 0"), "{e}");
    let mut i = initialized("size", &[]);
    let e = i.do_step(0.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("communicationStepSize 0 is not at least 1e-9 s"), "{e}");
    let mut i = instance("stop");
    i.setup_experiment(0.0, Some(1.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.5).unwrap();
    i.do_step(0.5, 0.5).unwrap();
    let e = i.do_step(1.0, 0.5).unwrap_err().to_string();
    assert!(e.contains("beyond stopTime 1"), "{e}");
}

#[test]
fn unsupported_functions_say_why() {
    let i = initialized("unsupported", &[]);
    let f = i.functions();
    let c: Fmi2Component = i.component();
    let mut x = [0.0];
    let s =
        unsafe { (f.get_directional_derivative)(c, [0].as_ptr(), 1, [15].as_ptr(), 1, [1.0].as_ptr(), x.as_mut_ptr()) };
    assert_eq!(s, status::ERROR);
    assert!(logged(&i).contains("providesDirectionalDerivative=\"false\""));
}

#[test]
fn log_messages_pass_through_percent_signs_and_honour_categories() {
    let i = initialized("log", &[]);
    let f = i.functions();
    let odd = CString::new("100%s%d").unwrap();
    let s = unsafe { (f.set_debug_logging)(i.component(), 1, 1, [odd.as_ptr()].as_ptr()) };
    assert_eq!(s, status::ERROR);
    let text = logged(&i);
    assert!(text.contains("unknown log category '100%s%d'"), "{text}");

    let mut quiet = initialized("quiet", &[]);
    real(&mut quiet, vr::OFFSET);
    assert!(quiet.take_log().is_empty());
    let mut chatty = initialized("chatty", &[]);
    let calls = CString::new("logCalls").unwrap();
    let s = unsafe { (chatty.functions().set_debug_logging)(chatty.component(), 1, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(s, status::OK);
    real(&mut chatty, vr::OFFSET);
    let log = chatty.take_log();
    assert_eq!(log.last().map(|m| m.message.as_str()), Some("fmi2GetReal"));
    assert_eq!(log.last().map(|m| m.category.as_str()), Some("logCalls"));
}

/// Steps with a pointing that changes every step and records the sensor power.
fn run(i: &mut Instance, from: usize, steps: usize, h: f64) -> Vec<f64> {
    (from..from + steps)
        .map(|k| {
            let t = k as f64 * h;
            let p = [1e-6 * (0.05 * t).sin(), 2e-6 * (0.03 * t).cos()];
            i.set_real(&[vr::TX_POINT_X, vr::TX_POINT_Y], &p).unwrap();
            i.do_step(t, h).unwrap();
            real(i, vr::SENSOR_POWER)
        })
        .collect()
}

#[test]
fn state_save_and_restore_continue_bit_identically() {
    let start = [(vr::RX_DIR_X, 1.5e-6), (vr::DISTANCE, 1e9)];
    let mut a = initialized("a", &start);
    run(&mut a, 0, 40, 0.25);
    let saved = a.get_state().unwrap();
    let bytes = a.serialize_state(&saved).unwrap();
    let first = run(&mut a, 40, 60, 0.25);
    a.set_state(&saved).unwrap();
    assert_eq!(run(&mut a, 40, 60, 0.25), first);
    a.free_state(saved).unwrap();

    // Into another instance, through the byte form.
    let mut b = initialized("b", &[]);
    let restored = b.deserialize_state(&bytes).unwrap();
    b.set_state(&restored).unwrap();
    let again = run(&mut b, 40, 60, 0.25);
    assert_eq!(
        again.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        first.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    b.free_state(restored).unwrap();

    let e = b.deserialize_state(&bytes[..bytes.len() / 2]).err().unwrap().to_string();
    assert!(e.contains("serialized state is damaged"), "{e}");
}

#[test]
fn a_serialized_state_with_any_byte_changed_is_refused() {
    let mut a = initialized("flip", &[(vr::DISTANCE, 1e9)]);
    run(&mut a, 0, 10, 0.25);
    let saved = a.get_state().unwrap();
    let bytes = a.serialize_state(&saved).unwrap();
    let mut b = initialized("target", &[]);
    for k in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[k] ^= 0x5a;
        let e = b.deserialize_state(&bad).err().unwrap_or_else(|| panic!("byte {k} changed was accepted"));
        assert!(e.to_string().contains("fmi2DeSerializeFMUstate"), "{e}");
        b.reset().unwrap();
    }
    assert!(b.deserialize_state(b"").is_err());
}

#[test]
fn unknown_stale_and_forged_state_pointers_are_refused_not_dereferenced() {
    let mut i = initialized("states", &[]);
    let f = *i.functions();
    let c = i.component();
    // A made-up pointer, a pointer to memory that is not a state, and a freed state.
    let mut junk = [0u64; 64];
    let bogus = [0x10 as ffi::Fmi2FmuState, junk.as_mut_ptr() as ffi::Fmi2FmuState];
    for s in bogus {
        assert_eq!(unsafe { (f.set_fmu_state)(c, s) }, status::ERROR);
        assert!(logged(&i).contains("is not a live state of this FarFieldLink instance"));
        i.reset().unwrap();
        let mut slot = s;
        assert_eq!(unsafe { (f.get_fmu_state)(c, &mut slot) }, status::ERROR);
        i.reset().unwrap();
        assert_eq!(unsafe { (f.free_fmu_state)(c, &mut slot) }, status::ERROR);
        i.reset().unwrap();
        let mut size = 0usize;
        assert_eq!(unsafe { (f.serialized_fmu_state_size)(c, s, &mut size) }, status::ERROR);
        i.reset().unwrap();
    }
    let mut state: ffi::Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { (f.get_fmu_state)(c, &mut state) }, status::OK);
    let mut stale = state;
    assert_eq!(unsafe { (f.free_fmu_state)(c, &mut state) }, status::OK);
    assert!(state.is_null());
    assert_eq!(unsafe { (f.free_fmu_state)(c, &mut stale) }, status::ERROR, "a double free is refused");
    assert_eq!(junk, [0u64; 64], "nothing was written through a foreign pointer");
    // A state of another instance of the same FMU is that instance's, not this one's.
    i.reset().unwrap();
    let mut other = initialized("other", &[]);
    let theirs = other.get_state().unwrap();
    assert_eq!(unsafe { (f.set_fmu_state)(c, theirs.as_ptr()) }, status::ERROR);
    other.free_state(theirs).unwrap();
}

#[test]
fn a_value_reference_count_beyond_the_variables_is_refused_before_anything_is_read() {
    let mut i = initialized("nvr", &[]);
    let f = *i.functions();
    let (vr, values) = ([vr::DISTANCE], [1e9]);
    for n in [Variables::TABLE.len() + 1, 1 << 40, usize::MAX] {
        assert_eq!(unsafe { (f.set_real)(i.component(), vr.as_ptr(), n, values.as_ptr()) }, status::ERROR);
        assert!(logged(&i).contains(&format!("nvr = {n} is more than the")));
        i.reset().unwrap();
        let mut out = [0.0];
        assert_eq!(unsafe { (f.get_real)(i.component(), vr.as_ptr(), n, out.as_mut_ptr()) }, status::ERROR);
        i.reset().unwrap();
    }
}

#[test]
fn times_the_clock_cannot_resolve_are_refused() {
    for (start, stop) in [(1e25, None), (-1e300, None), (1e14, None), (0.0, Some(1e12)), (f64::NAN, None)] {
        let mut i = instance("far");
        let e = i.setup_experiment(start, stop).unwrap_err().to_string();
        assert!(e.contains("fmi2SetupExperiment"), "{e}");
    }
    let mut i = initialized("tiny", &[]);
    let e = i.do_step(0.0, 1e-300).unwrap_err().to_string();
    assert!(e.contains("is not at least 1e-9 s"), "{e}");
}

#[test]
fn a_second_thread_in_the_same_instance_gets_an_error_not_a_crash() {
    // The standard forbids it; the layer must still not corrupt memory. One thread steps the
    // instance (its delay line grows and shrinks) while the other reads it; a refused call
    // changes nothing, so both retry until done.
    let i = initialized("shared", &[(vr::DISTANCE, 1e9)]);
    let (c, f) = (i.component() as usize, *i.functions());
    let steps = 20_000;
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let done = &done;
        scope.spawn(move || {
            let c = c as Fmi2Component;
            let mut k = 0;
            while k < steps {
                let p = [1e-6 * (k as f64).sin()];
                let ok = unsafe { (f.set_real)(c, [vr::TX_POINT_X].as_ptr(), 1, p.as_ptr()) } == status::OK
                    && unsafe { (f.do_step)(c, k as f64 * 0.01, 0.01, 1) } == status::OK;
                k += ok as usize;
            }
            done.store(true, std::sync::atomic::Ordering::Release);
        });
        scope.spawn(move || {
            let c = c as Fmi2Component;
            let mut out = [0.0];
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                unsafe { (f.get_real)(c, [vr::SENSOR_POWER].as_ptr(), 1, out.as_mut_ptr()) };
            }
        });
    });
    let log = logged(&i);
    for line in log.lines() {
        assert!(line.contains("instance in use by another thread"), "{line}");
    }
    let mut time = 0.0;
    let s = unsafe { (f.get_real_status)(i.component(), ffi::status_kind::LAST_SUCCESSFUL_TIME, &mut time) };
    assert_eq!(s, status::OK);
    assert!((time - steps as f64 * 0.01).abs() < 1e-9, "{time}");
}
