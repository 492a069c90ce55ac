//! The export layer through its C ABI, exactly as an importer sees it: the built
//! `libfar_field_link.so` is loaded with dlopen and driven through its FMI 2.0 functions.

use fmi2_export::ffi::{self, status, Fmi2Component};
use fmi2_export::Variables as _;
use fmi2_import::{callbacks, Instance, Library, LogBook};
use fmu_variables::far_field_link::{vr, Variables};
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
        assert!(log[0].message.contains("does not match"), "{:?}", log);
        assert!((f.instantiate)(
            name.as_ptr(),
            ffi::FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let mut no_logger = cb;
        no_logger.logger = None;
        assert!((f.instantiate)(
            name.as_ptr(),
            ffi::FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &no_logger,
            0,
            0
        )
        .is_null());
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
fn unphysical_parameters_fail_initialization_naming_them() {
    let mut i = instance("zero");
    i.setup_experiment(0.0, None).unwrap();
    i.set_real(&[vr::TRUNCATION_RATIO], &[0.0]).unwrap();
    i.enter_initialization_mode().unwrap();
    let e = i.exit_initialization_mode().unwrap_err().to_string();
    assert!(e.contains("truncation_ratio must be positive"), "{e}");
}

#[test]
fn step_checks_time_and_size() {
    let mut i = initialized("time", &[]);
    let e = i.do_step(1.0, 0.1).unwrap_err().to_string();
    assert!(e.contains("currentCommunicationPoint 1 does not match the model time 0"), "{e}");
    let mut i = initialized("size", &[]);
    let e = i.do_step(0.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("communicationStepSize 0 is not a positive finite number"), "{e}");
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
    assert!(e.contains("not a serialized state of this FMU"), "{e}");
}

#[test]
fn two_instances_step_on_two_threads() {
    let start = [(vr::RX_DIR_X, 1e-6), (vr::DISTANCE, 3e8)];
    let sequential = run(&mut initialized("seq", &start), 0, 2000, 0.01);
    let handles: Vec<_> = (0..2)
        .map(|k| std::thread::spawn(move || run(&mut initialized(&format!("thread{k}"), &start), 0, 2000, 0.01)))
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), sequential);
    }
}

#[test]
fn light_arrives_one_light_time_after_it_left() {
    for h in [0.1, 0.37] {
        let mut i = initialized("delay", &[(vr::RX_DIR_X, 0.0)]);
        let light_time = real(&mut i, vr::LIGHT_TIME);
        let peak = real(&mut i, vr::SENSOR_PEAK_POWER);
        assert_eq!(real(&mut i, vr::SENSOR_POWER), 0.0, "nothing arrives before the first light time");
        let switch = 2.0;
        let (mut t, mut first_light, mut switch_seen) = (0.0, None, None);
        while t < 60.0 && switch_seen.is_none() {
            let p = if t >= switch { 3e-6 } else { 0.0 };
            i.set_real(&[vr::TX_POINT_X], &[p]).unwrap();
            i.do_step(t, h).unwrap();
            t += h;
            let power = real(&mut i, vr::SENSOR_POWER);
            if first_light.is_none() && power > 0.5 * peak {
                first_light = Some(t);
            } else if first_light.is_some() && power < 0.5 * peak {
                switch_seen = Some(t);
            }
        }
        let within =
            |x: Option<f64>, sent: f64| x.is_some_and(|x| x >= sent + light_time - 1e-9 && x < sent + light_time + h);
        assert!(within(first_light, 0.0), "h={h}: {first_light:?}");
        // The switch happens at the first communication point at or after 2 s.
        let switched = (switch / h).ceil() * h;
        assert!(within(switch_seen, switched), "h={h}: {switch_seen:?}");
    }
}
