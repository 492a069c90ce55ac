//! Radius of detection (paper Fig. 1d, Eq. Signal): the largest closest-approach distance at
//! which a beam sweeping past the receiver at speed gamma still gives SNR above threshold in one
//! integration window,
//!
//!   S_sig = P_max / (h nu gamma) * integral F(sqrt(R_d^2 + y^2)) dy over the window's path,
//!
//! with the window centred on the closest approach and spanning gamma t_int.

use detector::Detector;
use far_field::FarField;

/// One sweep of the beam past the receiver.
#[derive(Debug, Clone, Copy)]
pub struct Sweep<'a> {
    /// The beam's far field.
    pub far_field: &'a FarField,
    /// The receiver's acquisition sensor.
    pub detector: &'a Detector,
    /// Power on the acquisition sensor with the receiver on the beam axis, P_max [W].
    pub peak_power: f64,
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// Integration time t_int [s].
    pub integration_time: f64,
}

/// S_sig: photons collected in a window centred on the closest approach at distance `r` [rad].
pub fn swept_signal(sweep: &Sweep, r: f64) -> f64 {
    let half = 0.5 * sweep.speed * sweep.integration_time;
    let n = 128;
    let h = 2.0 * half / n as f64;
    let f = |y: f64| sweep.far_field.intensity(r.hypot(y));
    let inner: f64 = (1..n).map(|i| if i % 2 == 1 { 4.0 } else { 2.0 } * f(-half + i as f64 * h)).sum();
    let path_integral = (f(-half) + inner + f(half)) * h / 3.0;
    sweep.peak_power / sweep.detector.photon_energy() / sweep.speed * path_integral
}

/// R_d [rad]: the distance at which the SNR of [`swept_signal`] equals `snr_threshold`;
/// `None` if even a sweep through the centre stays below it.
pub fn radius_of_detection(sweep: &Sweep, snr_threshold: f64) -> Option<f64> {
    let t = sweep.integration_time;
    let snr = |r: f64| sweep.detector.snr(swept_signal(sweep, r), t);
    if snr(0.0) < snr_threshold {
        return None;
    }
    // The central lobe ends at the first null; beyond it the sidelobes are far too weak.
    let (mut lo, mut hi) = (0.0, sweep.far_field.first_null());
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if snr(mid) > snr_threshold {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}
