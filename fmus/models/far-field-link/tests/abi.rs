//! FarFieldLink through its C ABI, exactly as an importer sees it: the built
//! `libfar_field_link.so` is loaded with dlopen and driven through its FMI 2.0 functions. What the
//! export layer does for every model (state machine, checks, logging, FMU state) is tested with
//! the layer, in `fmus/fmi/fmi2-export/tests`; here is what is FarFieldLink's.

use far_field_link_variables::{GUID, vr};
use fmi2_import::{Instance, Library};
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

fn library() -> &'static Arc<Library> {
    static LIB: OnceLock<Arc<Library>> = OnceLock::new();
    LIB.get_or_init(|| {
        // Tests run from target/<profile>/deps, where `cargo test` builds the cdylib too (only
        // `cargo build` copies it one level up).
        let exe = std::env::current_exe().unwrap();
        let path: PathBuf = exe.parent().unwrap().join("libfar_field_link.so");
        Arc::new(Library::open(&path).unwrap_or_else(|e| panic!("{e}")))
    })
}

fn instance(name: &str) -> Instance {
    Instance::new(library().clone(), name, GUID, "file:///nonexistent", false).unwrap()
}

#[test]
fn platform_and_version() {
    assert_eq!(library().types_platform(), "default");
    assert_eq!(library().version(), "2.0");
}

#[test]
fn unphysical_parameters_are_refused_naming_them() {
    let mut i = instance("zero");
    i.setup_experiment(0.0, None).unwrap();
    let e = i.set_real(&[vr::TRUNCATION_RATIO], &[0.0]).unwrap_err().to_string();
    assert!(e.contains("'truncation_ratio' lies outside [0.2, 3]"), "{e}");
}

#[test]
fn the_delay_line_and_the_far_field_continue_bit_identically_from_a_serialized_state() {
    // The pointing history in flight and the far field (not serialized, rebuilt on first use)
    // come back in another instance: it goes on with the very sensor powers of the first.
    let start = |name: &str, values: &[f64]| {
        let mut i = instance(name);
        i.setup_experiment(0.0, None).unwrap();
        i.set_real(&[vr::RX_DIR_X, vr::DISTANCE][..values.len()], values).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    };
    let powers = |i: &mut Instance, steps: std::ops::Range<u32>| -> Vec<u64> {
        let mut out = [0.0];
        steps
            .map(|k| {
                let t = f64::from(k) * 0.25;
                let p = [1e-6 * (0.05 * t).sin(), 2e-6 * (0.03 * t).cos()];
                i.set_real(&[vr::TX_POINT_X, vr::TX_POINT_Y], &p).unwrap();
                i.do_step(t, 0.25).unwrap();
                i.get_real(&[vr::SENSOR_POWER], &mut out).unwrap();
                out[0].to_bits()
            })
            .collect()
    };
    let mut a = start("a", &[1.5e-6, 1e9]);
    powers(&mut a, 0..40);
    let saved = a.get_state().unwrap();
    let bytes = a.serialize_state(&saved).unwrap();
    a.free_state(saved).unwrap();
    let first = powers(&mut a, 40..100);
    assert!(first.iter().any(|&p| f64::from_bits(p) > 0.0), "light arrives within the steps compared");

    let mut b = start("b", &[]);
    let restored = b.deserialize_state(&bytes).unwrap();
    b.set_state(&restored).unwrap();
    b.free_state(restored).unwrap();
    assert_eq!(powers(&mut b, 40..100), first);
}

#[test]
fn the_same_binary_runs_through_fmi_3() {
    // dlopen the one .so again and drive its fmi3* symbols, with the token of MODEL_DESCRIPTION_3.
    use fmi3_ffi::{functions as f, status};
    use std::ffi::CString;
    let md = far_field_link_variables::MODEL_DESCRIPTION_3;
    let token = md.split("instantiationToken=\"").nth(1).and_then(|s| s.split('"').next()).unwrap();
    assert_eq!(token, GUID);
    let path = CString::new(std::env::current_exe().unwrap().with_file_name("libfar_field_link.so").to_str().unwrap())
        .unwrap();
    // SAFETY: a NUL-terminated path; the library stays loaded for the process.
    let lib = unsafe { libc::dlopen(path.as_ptr(), libc::RTLD_NOW) };
    assert!(!lib.is_null());
    let sym = |name: &std::ffi::CStr| {
        // SAFETY: `lib` is a live handle and `name` NUL-terminated.
        let p = unsafe { libc::dlsym(lib, name.as_ptr()) };
        assert!(!p.is_null(), "{name:?}");
        p
    };
    // SAFETY: each symbol is the FMI 3.0 function of that name, of the standard's type.
    let (instantiate, enter, exit, do_step, get, free) = unsafe {
        (
            std::mem::transmute::<*mut libc::c_void, f::InstantiateCoSimulation>(sym(c"fmi3InstantiateCoSimulation")),
            std::mem::transmute::<*mut libc::c_void, f::EnterInitializationMode>(sym(c"fmi3EnterInitializationMode")),
            std::mem::transmute::<*mut libc::c_void, f::InstanceOnly>(sym(c"fmi3ExitInitializationMode")),
            std::mem::transmute::<*mut libc::c_void, f::DoStep>(sym(c"fmi3DoStep")),
            std::mem::transmute::<*mut libc::c_void, f::GetFloat64>(sym(c"fmi3GetFloat64")),
            std::mem::transmute::<*mut libc::c_void, f::FreeInstance>(sym(c"fmi3FreeInstance")),
        )
    };
    let token = CString::new(token).unwrap();
    // SAFETY: the arguments are what FMI 3.0 asks for: strings NUL-terminated, arrays of the lengths given.
    unsafe {
        let c = instantiate(
            c"ffl".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        );
        assert!(!c.is_null());
        assert_eq!(enter(c, false, 0.0, 0.0, false, 0.0), status::OK);
        assert_eq!(exit(c), status::OK);
        let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
        for k in 0..4 {
            assert_eq!(do_step(c, f64::from(k) * 0.25, 0.25, false, &mut e, &mut t, &mut r, &mut last), status::OK);
        }
        let time_vr = far_field_link_variables::TIME_VALUE_REFERENCE_3;
        let mut out = [f64::NAN; 2];
        assert_eq!(get(c, [time_vr, vr::SENSOR_POWER].as_ptr(), 2, out.as_mut_ptr(), 2), status::OK);
        assert_eq!(last, 1.0);
        assert_eq!(out[0], 1.0);
        assert!(out[1].is_finite() && out[1] >= 0.0, "{}", out[1]);
        free(c);
    }
}
