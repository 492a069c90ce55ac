//! The export layer through its C ABI, as an importer sees it: the state machine, the checks at
//! instantiation, of value references, values, steps and times, logging, the functions it does not
//! support, and the guard against a second thread. The model is the test's own (`common`).

mod common;

use common::{GUID, initialized, instance, library, logged, real, vr};
use fmi2_export::ffi::{self, Fmi2Component, status};
use fmi2_import::{LogBook, callbacks};
use std::ffi::CString;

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
    assert!(e.contains("value reference 999 is not a variable of MovingMean"), "{e}");
    let mut i = initialized("types", &[]);
    let e = i.get_integer(&[vr::Y], &mut [0]).unwrap_err().to_string();
    assert!(e.contains("is the Real variable 'y', not Integer"), "{e}");
}

#[test]
fn bad_values_are_refused_before_anything_changes() {
    let mut i = initialized("nan", &[]);
    let e = i.set_real(&[vr::BIAS, vr::U], &[0.5, f64::NAN]).unwrap_err().to_string();
    assert!(e.contains("value NaN for 'u' is not a finite number"), "{e}");
    // The valid value before it in the same call was not applied either.
    assert_eq!(real(&mut i, vr::BIAS), 0.0);
    let mut i = instance("range");
    let e = i.set_real(&[vr::GAIN], &[1.5]).unwrap_err().to_string();
    assert!(e.contains("'gain' lies outside [0, 1]"), "{e}");
    let mut i = initialized("output", &[]);
    let e = i.set_real(&[vr::Y], &[1.0]).unwrap_err().to_string();
    assert!(e.contains("'y' (Output, Continuous) cannot be set in state StepComplete"), "{e}");
    let mut i = initialized("fixed", &[]);
    let e = i.set_real(&[vr::GAIN], &[0.5]).unwrap_err().to_string();
    assert!(e.contains("cannot be set in state StepComplete"), "{e}");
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
    let s = unsafe {
        (f.get_directional_derivative)(c, [vr::Y].as_ptr(), 1, [vr::U].as_ptr(), 1, [1.0].as_ptr(), x.as_mut_ptr())
    };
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
    real(&mut quiet, vr::Y);
    assert!(quiet.take_log().is_empty());
    let mut chatty = initialized("chatty", &[]);
    let calls = CString::new("logCalls").unwrap();
    let s = unsafe { (chatty.functions().set_debug_logging)(chatty.component(), 1, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(s, status::OK);
    real(&mut chatty, vr::Y);
    let log = chatty.take_log();
    assert_eq!(log.last().map(|m| m.message.as_str()), Some("fmi2GetReal"));
    assert_eq!(log.last().map(|m| m.category.as_str()), Some("logCalls"));
}

#[test]
fn a_value_reference_count_beyond_the_variables_is_refused_before_anything_is_read() {
    let mut i = initialized("nvr", &[]);
    let f = *i.functions();
    let (vr, values) = ([vr::U], [1.0]);
    for n in [common::Vars::TABLE.len() + 1, 1 << 40, usize::MAX] {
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
    // instance (the model's history grows and shrinks) while the other reads it; a refused call
    // changes nothing, so both retry until done.
    let i = initialized("shared", &[]);
    let (c, f) = (i.component() as usize, *i.functions());
    let steps = 20_000;
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let done = &done;
        scope.spawn(move || {
            let c = c as Fmi2Component;
            let mut k = 0;
            while k < steps {
                let u = [(k as f64).sin()];
                let ok = unsafe { (f.set_real)(c, [vr::U].as_ptr(), 1, u.as_ptr()) } == status::OK
                    && unsafe { (f.do_step)(c, k as f64 * 0.01, 0.01, 1) } == status::OK;
                k += ok as usize;
            }
            done.store(true, std::sync::atomic::Ordering::Release);
        });
        scope.spawn(move || {
            let c = c as Fmi2Component;
            let mut out = [0.0];
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                unsafe { (f.get_real)(c, [vr::Y].as_ptr(), 1, out.as_mut_ptr()) };
            }
        });
    });
    let log = logged(&i);
    // The log book keeps the last messages and says how many it dropped.
    for line in log.lines().filter(|l| !l.contains("earlier messages not kept")) {
        assert!(line.contains("instance in use by another thread"), "{line}");
    }
    let mut time = 0.0;
    let s = unsafe { (f.get_real_status)(i.component(), ffi::status_kind::LAST_SUCCESSFUL_TIME, &mut time) };
    assert_eq!(s, status::OK);
    assert!((time - steps as f64 * 0.01).abs() < 1e-9, "{time}");
}

#[test]
fn one_nanosecond_steps_from_an_integer_clock_are_taken_at_any_time() {
    // A master counting whole nanoseconds hands over t_k = k / 1e9 s and h = t_(k+1) - t_k,
    // which is 1e-9 s only up to the rounding of the two times (9.999999999999999e-10 at the
    // third step from 0, further off at larger times).
    for start_ns in [0i64, 1_000_000_000, 1_000_000_000_000] {
        let mut i = instance("ns");
        i.setup_experiment(start_ns as f64 / 1e9, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        for k in start_ns..start_ns + 20 {
            let (t, next) = (k as f64 / 1e9, (k + 1) as f64 / 1e9);
            i.do_step(t, next - t).unwrap_or_else(|e| panic!("step {k} ns: {e}"));
        }
    }
}
