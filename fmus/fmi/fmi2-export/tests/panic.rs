//! A model that panics must never unwind into the importer: the call returns fmi2Error, the
//! panic message reaches the logger, and the instance can still be reset and freed.

use fmi2_export::ffi::{FMI2_CO_SIMULATION, status};
use fmi2_export::{Model, ModelError, StepOutcome, abi};
use fmi2_import::{LogBook, callbacks};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

#[path = "../../fmu-export-core/tests/support/one_output.rs"]
#[macro_use]
mod one_output;
one_output_variables!("Panicky", "{panicky}", ["logStatusError", "logCalls"]);

#[derive(Clone, Serialize, Deserialize)]
struct Panicky;

impl Model for Panicky {
    type Variables = Vars;
    fmi2_export::saved_as_copy!();
    fn initialize(_: &Vars, _: f64) -> Result<Self, ModelError> {
        Ok(Panicky)
    }
    fn calculate_values(&self, v: &mut Vars, time: f64) {
        v.y = time;
    }
    fn do_step(&mut self, _: &mut Vars, _: &[f64], time: f64, _: f64) -> Result<StepOutcome, ModelError> {
        if time >= 1.0 {
            panic!("model bug at t = {time}");
        }
        Ok(StepOutcome::Continue)
    }
}

#[test]
fn a_panic_in_the_model_becomes_a_logged_error() {
    let book = LogBook::default();
    let cb = callbacks(&book);
    let name = CString::new("p").unwrap();
    let guid = CString::new(Vars::GUID).unwrap();
    unsafe {
        let c =
            abi::instantiate::<Panicky>(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(abi::enter_initialization_mode::<Panicky>(c), status::OK);
        assert_eq!(abi::exit_initialization_mode::<Panicky>(c), status::OK);
        assert_eq!(abi::do_step::<Panicky>(c, 0.0, 1.0, 0), status::OK);
        assert_eq!(abi::do_step::<Panicky>(c, 1.0, 1.0, 0), status::ERROR);
        let log = book.take();
        let m = &log.last().unwrap().message;
        assert!(m.contains("fmi2DoStep: internal error (panic): model bug at t = 1"), "{m}");
        let mut y = [f64::NAN];
        assert_eq!(abi::get_real::<Panicky>(c, [0].as_ptr(), 1, y.as_mut_ptr()), status::OK);
        assert_eq!(y[0], 1.0);
        assert_eq!(abi::reset::<Panicky>(c), status::OK);
        abi::free_instance::<Panicky>(c);
    }
}
