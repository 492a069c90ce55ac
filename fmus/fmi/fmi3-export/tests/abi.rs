//! The FMI 3.0 ABI as an importer sees it, through the `extern "C"` functions `export_fmi3!`
//! writes into this test binary (there is no FMI 3.0 importer yet): the state machine, the checks
//! at instantiation, of value references, counts, types and values, fmi3DoStep's out-arguments,
//! the independent variable, the FMU state, logging and the guard against a second thread. The
//! model is fmi2-export's test model, exported through both ABIs here.

#[path = "../../fmi2-export/tests/common/mod.rs"]
mod common;

use common::{MovingMean, Vars, vr};
use fmi3_export::Variables as _;
use fmi3_export::ffi::{Fmi3FmuState, Fmi3Instance, Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, status};
use fmi3_exports::*;
use std::ffi::{CStr, CString, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

fmi3_export::export_fmi3!(MovingMean);

const TIME: u32 = 5;

/// What the instance logged, one message a line.
#[derive(Default)]
struct Log(Mutex<Vec<String>>);

impl Log {
    fn take(&self) -> String {
        std::mem::take(&mut *self.0.lock().unwrap()).join("\n")
    }
}

unsafe extern "C" fn log_message(
    env: Fmi3InstanceEnvironment,
    s: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    let log = unsafe { &*(env as *const Log) };
    let (category, message) = unsafe { (CStr::from_ptr(category), CStr::from_ptr(message)) };
    log.0.lock().unwrap().push(format!("[{s} {}] {}", category.to_string_lossy(), message.to_string_lossy()));
}

fn instantiate(log: &Log, token: &str, event_mode: bool, intermediate: &[u32]) -> Fmi3Instance {
    let (name, token) = (CString::new("i").unwrap(), CString::new(token).unwrap());
    let env = log as *const Log as *mut c_void;
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            event_mode,
            true,
            intermediate.as_ptr(),
            intermediate.len(),
            env,
            Some(log_message),
            None,
        )
    }
}

/// An instance in Step Mode at time 0, the Reals `start` set before initialization.
fn initialized(log: &Log, start: &[(u32, f64)]) -> Fmi3Instance {
    let c = instantiate(log, Vars::GUID, false, &[]);
    assert!(!c.is_null(), "{}", log.take());
    let (refs, values): (Vec<u32>, Vec<f64>) = start.iter().copied().unzip();
    unsafe {
        assert_eq!(fmi3SetFloat64(c, refs.as_ptr(), refs.len(), values.as_ptr(), values.len()), status::OK);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(fmi3ExitInitializationMode(c), status::OK);
    }
    c
}

/// Back to Step Mode at time 0 after an error.
fn again(c: Fmi3Instance) {
    unsafe {
        assert_eq!(fmi3Reset(c), status::OK);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(fmi3ExitInitializationMode(c), status::OK);
    }
}

fn get(c: Fmi3Instance, r: u32) -> f64 {
    let mut out = [f64::NAN];
    assert_eq!(unsafe { fmi3GetFloat64(c, [r].as_ptr(), 1, out.as_mut_ptr(), 1) }, status::OK);
    out[0]
}

/// One step; the status and the out-arguments (eventHandlingNeeded, terminateSimulation,
/// earlyReturn, lastSuccessfulTime).
fn step(c: Fmi3Instance, t: f64, h: f64) -> (Fmi3Status, [bool; 3], f64) {
    let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
    let s = unsafe { fmi3DoStep(c, t, h, false, &mut e, &mut term, &mut early, &mut last) };
    (s, [e, term, early], last)
}

#[test]
fn version_and_a_step_before_initialization_is_an_error_not_a_crash() {
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
    let log = Log::default();
    let c = instantiate(&log, Vars::GUID, false, &[]);
    assert_eq!(step(c, 0.0, 0.1).0, status::ERROR);
    assert!(log.take().contains("fmi3DoStep: not allowed in state Instantiated"));
    // After an error only reset (or free) brings the instance back.
    assert_eq!(unsafe { fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) }, status::ERROR);
    assert_eq!(unsafe { fmi3Reset(c) }, status::OK);
    assert_eq!(unsafe { fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) }, status::OK);
    assert_eq!(unsafe { fmi3Terminate(c) }, status::ERROR, "not from Initialization Mode");
    unsafe { fmi3FreeInstance(c) };
    assert_eq!(unsafe { fmi3Terminate(null_mut()) }, status::ERROR);
}

#[test]
fn instantiation_checks_token_event_mode_and_intermediate_variables() {
    let log = Log::default();
    assert!(instantiate(&log, "{00000000-0000-0000-0000-000000000000}", false, &[]).is_null());
    assert!(log.take().contains(
        "fmi3InstantiateCoSimulation: instantiationToken \"{00000000-0000-0000-0000-000000000000}\" does not match"
    ));
    assert!(instantiate(&log, Vars::GUID, true, &[]).is_null());
    assert!(log.take().contains("eventModeUsed is true, but MovingMean has no event mode (hasEventMode=\"false\")"));
    assert!(instantiate(&log, Vars::GUID, false, &[vr::Y]).is_null());
    assert!(log.take().contains("1 requiredIntermediateVariables"));
    let env = &log as *const Log as *mut c_void;
    let me = fmi3InstantiateModelExchange(c"i".as_ptr(), c"t".as_ptr(), null(), false, false, env, Some(log_message));
    assert!(me.is_null());
    assert!(log.take().contains("fmi3InstantiateModelExchange: this FMU supports only Co-Simulation"));
    // No logger at all is allowed in FMI 3.0: errors are then only returned.
    let name = c"quiet";
    let token = CString::new(Vars::GUID).unwrap();
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            false,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    assert_eq!(step(c, 0.0, 1.0).0, status::ERROR);
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn references_counts_and_types_are_checked_and_named() {
    let log = Log::default();
    let c = initialized(&log, &[]);
    let mut out = [0.0; 2];
    unsafe {
        assert_eq!(fmi3GetFloat64(c, [999].as_ptr(), 1, out.as_mut_ptr(), 1), status::ERROR);
        assert!(log.take().contains("value reference 999 is not a variable of MovingMean"));
        again(c);
        let mut i = [0];
        assert_eq!(fmi3GetInt32(c, [vr::Y].as_ptr(), 1, i.as_mut_ptr(), 1), status::ERROR);
        assert!(log.take().contains("fmi3GetInt32: value reference 3 is the Real variable 'y', not Integer"));
        again(c);
        assert_eq!(fmi3GetFloat64(c, [vr::Y].as_ptr(), 1, out.as_mut_ptr(), 2), status::ERROR);
        assert!(log.take().contains("nValues = 2 for 1 value references"));
        again(c);
        let mut f = [0f32];
        assert_eq!(fmi3GetFloat32(c, [vr::Y].as_ptr(), 1, f.as_mut_ptr(), 1), status::ERROR);
        assert!(log.take().contains("fmi3GetFloat32: no variable of MovingMean has type Float32"));
        again(c);
        assert_eq!(fmi3GetUInt64(c, [vr::Y].as_ptr(), 1, [0u64].as_mut_ptr(), 1), status::ERROR);
        assert!(log.take().contains("fmi3GetUInt64: no variable of MovingMean has type UInt64"));
        again(c);
        assert_eq!(fmi3EnterEventMode(c), status::ERROR);
        assert!(log.take().contains("fmi3EnterEventMode: not supported: MovingMean has no event mode"));
        again(c);
        assert_eq!(fmi3GetNumberOfContinuousStates(c, &mut 0), status::ERROR);
        assert!(
            log.take()
                .contains("fmi3GetNumberOfContinuousStates: not supported: MovingMean is a Co-Simulation FMU only")
        );
        again(c);
        assert_eq!(fmi3GetOutputDerivatives(c, [vr::Y].as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr(), 1), status::ERROR);
        assert!(log.take().contains("maxOutputDerivativeOrder=\"0\""));
        fmi3FreeInstance(c);
    }
}

#[test]
fn the_independent_variable_is_the_time_and_cannot_be_set() {
    assert_eq!(fmi3_export::abi::time_value_reference(Vars::default().interface()), TIME);
    let log = Log::default();
    let c = initialized(&log, &[]);
    assert_eq!(get(c, TIME), 0.0);
    assert_eq!(step(c, 0.0, 0.25), (status::OK, [false; 3], 0.25));
    assert_eq!(step(c, 0.25, 0.25), (status::OK, [false; 3], 0.5));
    let mut out = [0.0; 2];
    let s = unsafe { fmi3GetFloat64(c, [TIME, vr::Y].as_ptr(), 2, out.as_mut_ptr(), 2) };
    assert_eq!((s, out[0]), (status::OK, 0.5));
    assert_eq!(unsafe { fmi3SetFloat64(c, [TIME].as_ptr(), 1, [1.0].as_ptr(), 1) }, status::ERROR);
    assert!(log.take().contains("the independent variable 'time'"));
    assert_eq!(unsafe { fmi3GetInt32(c, [TIME].as_ptr(), 1, [0].as_mut_ptr(), 1) }, status::ERROR);
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn bad_values_are_refused_before_anything_changes() {
    let log = Log::default();
    let c = initialized(&log, &[]);
    unsafe {
        assert_eq!(fmi3SetFloat64(c, [vr::BIAS, vr::U].as_ptr(), 2, [0.5, f64::NAN].as_ptr(), 2), status::ERROR);
        assert!(log.take().contains("value NaN for 'u' is not a finite number"));
        fmi3Reset(c);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(get(c, vr::BIAS), 0.0, "the valid value before it was not applied either");
        assert_eq!(fmi3SetInt32(c, [vr::WINDOW].as_ptr(), 1, [65].as_ptr(), 1), status::ERROR);
        assert!(log.take().contains("'window' lies outside [2, 64]"));
        fmi3Reset(c);
        assert_eq!(fmi3SetFloat64(c, [vr::U].as_ptr(), 1, [1.0].as_ptr(), 0), status::ERROR);
        assert!(log.take().contains("nValues = 0 for 1 value references"));
        fmi3FreeInstance(c);
    }
    let c = initialized(&log, &[]);
    assert_eq!(unsafe { fmi3SetFloat64(c, [vr::GAIN].as_ptr(), 1, [0.5].as_ptr(), 1) }, status::ERROR);
    assert!(log.take().contains("'gain' (Parameter, Fixed) cannot be set in state StepMode"));
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn steps_check_time_size_and_stop_time() {
    let log = Log::default();
    let c = initialized(&log, &[]);
    assert_eq!(step(c, 1.0, 0.1).0, status::ERROR);
    assert!(log.take().contains("currentCommunicationPoint 1 does not match the model time 0"));
    unsafe { fmi3Reset(c) };
    unsafe { assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 1.0), status::OK) };
    unsafe { assert_eq!(fmi3ExitInitializationMode(c), status::OK) };
    assert_eq!(step(c, 0.0, 1.0).0, status::OK);
    let (s, _, last) = step(c, 1.0, 0.5);
    assert_eq!((s, last), (status::ERROR, 1.0), "lastSuccessfulTime is written on an error too");
    assert!(log.take().contains("beyond stopTime 1"));
    unsafe { fmi3Reset(c) };
    assert_eq!(unsafe { fmi3EnterInitializationMode(c, false, 0.0, 1e25, false, 0.0) }, status::ERROR);
    assert!(log.take().contains("fmi3EnterInitializationMode: startTime 10000000000000000000000000 lies outside"));
    unsafe { fmi3FreeInstance(c) };
}

/// Steps with an input that changes every step and records the output's bits.
fn run(c: Fmi3Instance, from: usize, steps: usize) -> Vec<u64> {
    (from..from + steps)
        .map(|k| {
            let t = k as f64 * 0.25;
            let u = [(0.05 * t).sin() + 2.0 * (0.03 * t).cos()];
            assert_eq!(unsafe { fmi3SetFloat64(c, [vr::U].as_ptr(), 1, u.as_ptr(), 1) }, status::OK);
            assert_eq!(step(c, t, 0.25).0, status::OK);
            get(c, vr::Y).to_bits()
        })
        .collect()
}

fn serialize(c: Fmi3Instance, s: Fmi3FmuState) -> Vec<u8> {
    let mut size = 0;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(c, s, &mut size) }, status::OK);
    let mut bytes = vec![0u8; size];
    assert_eq!(unsafe { fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size) }, status::OK);
    bytes
}

#[test]
fn state_save_and_restore_continue_bit_identically_and_tampering_is_refused() {
    let log = Log::default();
    let a = initialized(&log, &[(vr::GAIN, 0.25), (vr::BIAS, 0.5)]);
    run(a, 0, 40);
    let mut saved: Fmi3FmuState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(a, &mut saved) }, status::OK);
    let bytes = serialize(a, saved);
    let first = run(a, 40, 60);
    assert_eq!(unsafe { fmi3SetFMUState(a, saved) }, status::OK);
    assert_eq!(run(a, 40, 60), first);
    assert_eq!(unsafe { fmi3FreeFMUState(a, &mut saved) }, status::OK);

    // Into another instance, through the byte form.
    let b = initialized(&log, &[]);
    let mut restored: Fmi3FmuState = null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(b, bytes.as_ptr(), bytes.len(), &mut restored) }, status::OK);
    assert_eq!(unsafe { fmi3SetFMUState(b, restored) }, status::OK);
    assert_eq!(run(b, 40, 60), first);
    assert_eq!(get(b, TIME), 25.0);

    // Any byte changed is refused.
    for k in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[k] ^= 0x5a;
        let mut s: Fmi3FmuState = null_mut();
        assert_eq!(unsafe { fmi3DeserializeFMUState(b, bad.as_ptr(), bad.len(), &mut s) }, status::ERROR, "byte {k}");
        assert!(log.take().contains("fmi3DeserializeFMUState"));
        unsafe { fmi3Reset(b) };
    }
    unsafe { (fmi3FreeInstance(a), fmi3FreeInstance(b)) };
}

#[test]
fn forged_stale_and_foreign_state_pointers_are_refused_not_dereferenced() {
    let log = Log::default();
    let c = initialized(&log, &[]);
    let mut junk = [0u64; 64];
    for s in [0x10 as Fmi3FmuState, junk.as_mut_ptr() as Fmi3FmuState] {
        assert_eq!(unsafe { fmi3SetFMUState(c, s) }, status::ERROR);
        assert!(log.take().contains("is not a live state of this MovingMean instance"));
        unsafe { fmi3Reset(c) };
        let mut slot = s;
        assert_eq!(unsafe { fmi3FreeFMUState(c, &mut slot) }, status::ERROR);
        unsafe { fmi3Reset(c) };
    }
    let mut state: Fmi3FmuState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(c, &mut state) }, status::OK);
    let mut stale = state;
    assert_eq!(unsafe { fmi3FreeFMUState(c, &mut state) }, status::OK);
    assert_eq!(unsafe { fmi3FreeFMUState(c, &mut stale) }, status::ERROR, "a double free is refused");
    assert_eq!(junk, [0u64; 64], "nothing was written through a foreign pointer");
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn the_two_interfaces_refuse_each_others_instances_and_states() {
    // A state the FMI 2.0 interface serialized is refused, saying so (their state machines
    // differ), and so is a state of the FMI 3.0 interface given to FMI 2.0; an FMI 2.0 instance
    // passed to an FMI 3.0 function is not an instance.
    let mut two = common::initialized("two", &[]);
    let s2 = two.get_state().unwrap();
    let bytes2 = two.serialize_state(&s2).unwrap();
    let log = Log::default();
    let c = initialized(&log, &[]);
    let mut s: Fmi3FmuState = null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(c, bytes2.as_ptr(), bytes2.len(), &mut s) }, status::ERROR);
    let text = log.take();
    assert!(
        text.contains("serialized through the FMI 2.0 interface; the FMI 3.0 interface restores only its own"),
        "{text}"
    );
    unsafe { fmi3Reset(c) };
    assert_eq!(unsafe { fmi3GetFMUState(c, &mut s) }, status::OK);
    let bytes3 = serialize(c, s);
    let e = two.deserialize_state(&bytes3).err().unwrap().to_string();
    assert!(e.contains("serialized through the FMI 3.0 interface"), "{e}");
    assert_eq!(step(two.component(), 0.0, 1.0).0, status::ERROR);
    two.free_state(s2).ok();
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn a_second_thread_in_the_same_instance_gets_an_error_not_a_crash() {
    let log = Log::default();
    let c = initialized(&log, &[]) as usize;
    let steps = 5_000;
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let done = &done;
        scope.spawn(move || {
            let mut k = 0;
            while k < steps {
                let u = [(k as f64).sin()];
                let c = c as Fmi3Instance;
                let ok = unsafe { fmi3SetFloat64(c, [vr::U].as_ptr(), 1, u.as_ptr(), 1) } == status::OK
                    && step(c, k as f64 * 0.01, 0.01).0 == status::OK;
                k += ok as usize;
            }
            done.store(true, std::sync::atomic::Ordering::Release);
        });
        scope.spawn(move || {
            let mut out = [0.0];
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                unsafe { fmi3GetFloat64(c as Fmi3Instance, [vr::Y].as_ptr(), 1, out.as_mut_ptr(), 1) };
            }
        });
    });
    for line in log.take().lines() {
        assert!(line.contains("instance in use by another thread (FMI 3.0 allows one call at a time"), "{line}");
    }
    assert!((get(c as Fmi3Instance, TIME) - steps as f64 * 0.01).abs() < 1e-9);
    unsafe { fmi3FreeInstance(c as Fmi3Instance) };
}

#[test]
fn freed_twice_freed_and_other_interface_instances_are_refused_unread() {
    let log = Log::default();
    let c = initialized(&log, &[]);
    // An FMI 3.0 instance through the FMI 2.0 functions of the same library, freeing included.
    let f = common::library().functions;
    unsafe {
        assert_eq!((f.do_step)(c, 0.0, 1.0, 0), fmi2_export::ffi::status::ERROR);
        (f.free_instance)(c);
    }
    assert_eq!(step(c, 0.0, 1.0).0, status::OK, "still a live FMI 3.0 instance");
    unsafe { fmi3FreeInstance(c) };
    assert_eq!(step(c, 1.0, 1.0).0, status::ERROR);
    assert_eq!(unsafe { fmi3Reset(c) }, status::ERROR);
    unsafe { fmi3FreeInstance(c) };
    // Pointers never handed out.
    let mut junk = [0u64; 64];
    for p in [0x10 as Fmi3Instance, junk.as_mut_ptr() as Fmi3Instance] {
        assert_eq!(step(p, 0.0, 1.0).0, status::ERROR);
        unsafe { fmi3FreeInstance(p) };
    }
    assert_eq!(junk, [0u64; 64]);
}
