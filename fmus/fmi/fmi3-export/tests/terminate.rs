//! A model that ends the simulation, and one step later would panic: fmi3DoStep reports the end
//! through its out-arguments with fmi3OK, refuses a further step, and a panic never unwinds into
//! the importer. The bodies are called directly (`abi::*::<Ender>`), as a binary's symbols would.

use fmi3_export::abi;
use fmi3_export::ffi::{Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, status};
use fmi3_export::{Model, ModelError, StepOutcome};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

#[path = "../../fmu-export-core/tests/support/one_output.rs"]
#[macro_use]
mod one_output;
one_output_variables!("Ender", "{ender}", ["logStatusError", "logStatusWarning", "logCalls"]);

/// Ends the simulation at the step reaching 1 s unless `panic_at` is earlier, where it panics.
#[derive(Clone, Serialize, Deserialize)]
struct Ender;

impl Model for Ender {
    type Variables = Vars;
    fmi3_export::saved_as_copy!();
    fn initialize(_: &Vars, _: f64) -> Result<Self, ModelError> {
        Ok(Ender)
    }
    fn calculate_values(&self, v: &mut Vars, time: f64) {
        v.y = time;
    }
    fn do_step(&mut self, _: &mut Vars, rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        assert!(rates.iter().all(|&r| r == 0.0), "FMI 3.0 holds the inputs");
        if time < 0.0 {
            panic!("model bug at t = {time}");
        }
        Ok(if time + step >= 1.0 {
            StepOutcome::Terminate("the far end is reached".into())
        } else {
            StepOutcome::Continue
        })
    }
}

static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());

unsafe extern "C" fn log_message(_: Fmi3InstanceEnvironment, _: Fmi3Status, _: Fmi3String, message: Fmi3String) {
    LOG.lock().unwrap().push(unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned());
}

fn last_log() -> String {
    LOG.lock().unwrap().last().cloned().unwrap_or_default()
}

#[test]
fn termination_is_reported_through_the_out_arguments_and_a_panic_is_contained() {
    let token = CString::new(Vars::GUID).unwrap();
    unsafe {
        let instantiate = || {
            abi::instantiate_co_simulation::<Ender>(
                c"e".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                false,
                false,
                null(),
                0,
                null_mut(),
                Some(log_message),
                None,
            )
        };
        let c = instantiate();
        assert!(!c.is_null());
        assert_eq!(abi::enter_initialization_mode::<Ender>(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(abi::exit_initialization_mode::<Ender>(c), status::OK);
        let (mut e, mut term, mut early, mut last) = (true, true, true, 0.0);
        let mut step = |t, h, term: &mut bool, last: &mut f64| {
            abi::do_step::<Ender>(c, t, h, false, &mut e, term, &mut early, last)
        };
        assert_eq!(step(0.0, 0.5, &mut term, &mut last), status::OK);
        assert_eq!((term, last), (false, 0.5));
        assert_eq!(step(0.5, 0.5, &mut term, &mut last), status::OK);
        assert_eq!((term, last), (true, 1.0));
        assert_eq!(last_log(), "fmi3DoStep: simulation ends: the far end is reached");
        assert_eq!(step(1.0, 0.5, &mut term, &mut last), status::ERROR);
        assert!(last_log().contains("the model ended the simulation at 1 s: call fmi3Terminate"));
        assert_eq!(abi::reset::<Ender>(c), status::OK);
        assert_eq!(abi::enter_initialization_mode::<Ender>(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(abi::exit_initialization_mode::<Ender>(c), status::OK);
        assert_eq!(step(0.0, 1.0, &mut term, &mut last), status::OK);
        assert_eq!(abi::terminate::<Ender>(c), status::OK);
        abi::free_instance::<Ender>(c);

        // A panic: fmi3Error, the message logged, and the instance still resets and frees.
        let c = instantiate();
        assert_eq!(abi::enter_initialization_mode::<Ender>(c, false, 0.0, -1.0, false, 0.0), status::OK);
        assert_eq!(abi::exit_initialization_mode::<Ender>(c), status::OK);
        let s = abi::do_step::<Ender>(c, -1.0, 0.5, false, &mut e, &mut term, &mut early, &mut last);
        assert_eq!(s, status::ERROR);
        assert!(last_log().contains("fmi3DoStep: internal error (panic): model bug at t = -1"), "{}", last_log());
        assert_eq!(abi::reset::<Ender>(c), status::OK);
        abi::free_instance::<Ender>(c);
    }
}
