//! Long-run statistics of the jitter against the paper (sigma_n) and against the physics notes'
//! independent continuous-time evaluation of the same loops (tau_0, tau_1/2).

use attitude::Jitter;
use attitude_control_variables as attitude_control;

/// RMS, tau_0 and tau_1/2 of axis x over 40 000 s with the AttitudeControl FMU's defaults.
fn stats(controller: i32, seed: i32) -> (f64, f64, f64) {
    let config = attitude_control::Variables { controller, seed, ..Default::default() }.jitter_config().unwrap();
    let mut j = Jitter::new(&config, 0.0).unwrap();
    let fs = 20.0;
    let x: Vec<f64> = (1..=(40_000.0 * fs) as usize)
        .map(|k| {
            let t = k as f64 / fs;
            j.advance_to(t);
            j.at(t)[0].0
        })
        .collect();
    let acf = spectral::autocorrelation(&x, 1200);
    (
        spectral::rms(&x),
        spectral::first_fall_to(&acf, fs, 0.0).unwrap(),
        spectral::first_fall_to(&acf, fs, 0.5).unwrap(),
    )
}

#[test]
fn low_controller() {
    let (rms, tau_0, tau_half) = stats(0, 1);
    assert!((rms / 0.7e-6 - 1.0).abs() < 0.10, "sigma_n {rms}");
    assert!((tau_0 / 10.8 - 1.0).abs() < 0.15, "tau_0 {tau_0}");
    assert!((tau_half / 4.5 - 1.0).abs() < 0.15, "tau_1/2 {tau_half}");
}

#[test]
fn mid_controller() {
    let (rms, tau_0, tau_half) = stats(1, 1);
    assert!((rms / 1.4e-6 - 1.0).abs() < 0.10, "sigma_n {rms}");
    assert!((tau_0 / 3.0 - 1.0).abs() < 0.15, "tau_0 {tau_0}");
    assert!((tau_half / 0.62 - 1.0).abs() < 0.15, "tau_1/2 {tau_half}");
}
