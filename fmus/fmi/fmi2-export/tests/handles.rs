//! Instance pointers an importer should never pass: one this library freed, one freed twice, one
//! of another model in the same library, and one freed while another thread is inside a call.
//! Each is refused with fmi2Error (or ignored, for fmi2FreeInstance) and never dereferenced; the
//! last is freed once that call has left. Valgrind's runs of these (tests/*.c) check that nothing
//! is read from freed memory; here the observable part: statuses, and what was dropped when.

mod common;

use fmi2_export::ffi::{FMI2_CO_SIMULATION, Fmi2Component, status};
use fmi2_export::{Model, ModelError, StepOutcome, abi};
use fmi2_import::{LogBook, callbacks};
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

#[path = "../../fmu-export-core/tests/support/one_output.rs"]
#[macro_use]
mod one_output;

/// A second model in the same library as `common`'s MovingMean.
mod other {
    use super::*;
    one_output_variables!("Other", "{other}", ["logStatusError", "logCalls"]);
    pub const GUID: &str = Vars::GUID;

    #[derive(Clone, Serialize, Deserialize)]
    pub(crate) struct Other;

    impl Model for Other {
        type Variables = Vars;
        fmi2_export::saved_as_copy!();
        fn initialize(_: &Vars, _: f64) -> Result<Self, ModelError> {
            Ok(Other)
        }
        fn calculate_values(&self, v: &mut Vars, time: f64) {
            v.y = time;
        }
        fn do_step(&mut self, _: &mut Vars, _: &[f64], _: f64, _: f64) -> Result<StepOutcome, ModelError> {
            Ok(StepOutcome::Continue)
        }
    }
}

/// A model whose step waits until told to go on, and which counts its drops: it holds a thread
/// inside fmi2DoStep while another frees the instance.
mod blocker {
    use super::*;
    one_output_variables!("Blocker", "{blocker}", ["logStatusError", "logCalls"]);
    pub const GUID: &str = Vars::GUID;
    pub static INSIDE: AtomicBool = AtomicBool::new(false);
    pub static GO_ON: AtomicBool = AtomicBool::new(false);
    pub static DROPPED: AtomicUsize = AtomicUsize::new(0);

    #[derive(Clone, Serialize, Deserialize)]
    pub(crate) struct Blocker;

    impl Drop for Blocker {
        fn drop(&mut self) {
            DROPPED.fetch_add(1, Ordering::SeqCst);
        }
    }

    impl Model for Blocker {
        type Variables = Vars;
        fmi2_export::saved_as_copy!();
        fn initialize(_: &Vars, _: f64) -> Result<Self, ModelError> {
            Ok(Blocker)
        }
        fn calculate_values(&self, v: &mut Vars, time: f64) {
            v.y = time;
        }
        fn do_step(&mut self, _: &mut Vars, _: &[f64], _: f64, _: f64) -> Result<StepOutcome, ModelError> {
            INSIDE.store(true, Ordering::SeqCst);
            while !GO_ON.load(Ordering::SeqCst) {
                std::thread::yield_now();
            }
            Ok(StepOutcome::Continue)
        }
    }
}

use blocker::Blocker;
use other::Other;

/// An initialized instance of model `M` through the generic bodies, which is what another
/// model's exported functions are.
unsafe fn initialized<M: Model>(book: &LogBook, guid: &str) -> Fmi2Component {
    let cb = callbacks(book);
    let (name, guid) = (CString::new("h").unwrap(), CString::new(guid).unwrap());
    unsafe {
        let c = abi::instantiate::<M>(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(abi::enter_initialization_mode::<M>(c), status::OK);
        assert_eq!(abi::exit_initialization_mode::<M>(c), status::OK);
        c
    }
}

#[test]
fn an_instance_of_another_model_is_refused_not_dereferenced() {
    // MovingMean's instance through Other's functions: both FMI 2.0, one library.
    let mut moving = common::initialized("moving", &[]);
    let c = moving.component();
    let mut y = [f64::NAN];
    unsafe {
        assert_eq!(abi::do_step::<Other>(c, 0.0, 1.0, 0), status::ERROR);
        assert_eq!(abi::get_real::<Other>(c, [0].as_ptr(), 1, y.as_mut_ptr()), status::ERROR);
        assert_eq!(abi::terminate::<Other>(c), status::ERROR);
        abi::free_instance::<Other>(c);
    }
    assert!(y[0].is_nan(), "nothing was written");
    // MovingMean's own instance is untouched by all that.
    moving.do_step(0.0, 1.0).unwrap();
    assert_eq!(common::real(&mut moving, common::vr::Y), 0.0);

    // And the other way round: Other's instance through MovingMean's exported functions.
    let book = LogBook::default();
    let o = unsafe { initialized::<Other>(&book, other::GUID) };
    let f = common::library().functions;
    unsafe {
        assert_eq!((f.do_step)(o, 0.0, 1.0, 0), status::ERROR);
        assert_eq!((f.get_real)(o, [0].as_ptr(), 1, y.as_mut_ptr()), status::ERROR);
        (f.free_instance)(o);
        assert_eq!(abi::do_step::<Other>(o, 0.0, 1.0, 0), status::OK, "still Other's, and live");
        abi::free_instance::<Other>(o);
    }
}

#[test]
fn a_freed_instance_and_a_second_free_are_refused() {
    let book = LogBook::default();
    unsafe {
        let c = initialized::<Other>(&book, other::GUID);
        abi::free_instance::<Other>(c);
        assert_eq!(abi::do_step::<Other>(c, 0.0, 1.0, 0), status::ERROR);
        assert_eq!(abi::reset::<Other>(c), status::ERROR);
        abi::free_instance::<Other>(c);
        // Pointers this library never handed out.
        let mut junk = [0u64; 64];
        for p in [0x10 as Fmi2Component, junk.as_mut_ptr() as Fmi2Component] {
            assert_eq!(abi::do_step::<Other>(p, 0.0, 1.0, 0), status::ERROR);
            abi::free_instance::<Other>(p);
        }
        assert_eq!(junk, [0u64; 64]);
    }
}

#[test]
fn an_instance_freed_while_another_thread_is_inside_goes_when_that_call_leaves() {
    let book = LogBook::default();
    let c = unsafe { initialized::<Blocker>(&book, blocker::GUID) } as usize;
    std::thread::scope(|scope| {
        let stepping = scope.spawn(move || unsafe { abi::do_step::<Blocker>(c as Fmi2Component, 0.0, 1.0, 0) });
        while !blocker::INSIDE.load(Ordering::SeqCst) {
            std::thread::yield_now();
        }
        unsafe { abi::free_instance::<Blocker>(c as Fmi2Component) };
        assert_eq!(blocker::DROPPED.load(Ordering::SeqCst), 0, "not freed under the call inside");
        // Freed for every call from now on, though its memory waits for the step.
        assert_eq!(unsafe { abi::terminate::<Blocker>(c as Fmi2Component) }, status::ERROR);
        blocker::GO_ON.store(true, Ordering::SeqCst);
        assert_eq!(stepping.join().unwrap(), status::OK);
    });
    assert_eq!(blocker::DROPPED.load(Ordering::SeqCst), 1, "freed once the step left, not leaked");
    assert_eq!(unsafe { abi::do_step::<Blocker>(c as Fmi2Component, 1.0, 1.0, 0) }, status::ERROR);
}
