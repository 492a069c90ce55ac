//! The FMU state through the C ABI: saved and restored (in the same instance and, serialized,
//! in another), a serialized state with any byte changed, and state pointers the instance never
//! handed out or has freed. The model is the test's own (`common`).

mod common;

use common::{initialized, logged, real, vr};
use fmi2_export::ffi::{self, status};
use fmi2_import::Instance;

/// Steps with an input that changes every step and records the output.
fn run(i: &mut Instance, from: usize, steps: usize, h: f64) -> Vec<f64> {
    (from..from + steps)
        .map(|k| {
            let t = k as f64 * h;
            i.set_real(&[vr::U], &[(0.05 * t).sin() + 2.0 * (0.03 * t).cos()]).unwrap();
            i.do_step(t, h).unwrap();
            real(i, vr::Y)
        })
        .collect()
}

#[test]
fn state_save_and_restore_continue_bit_identically() {
    let start = [(vr::GAIN, 0.25), (vr::BIAS, 0.5)];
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
    let mut a = initialized("flip", &[(vr::GAIN, 0.5)]);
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
        assert!(logged(&i).contains("is not a live state of this MovingMean instance"));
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
