//! AcquisitionCamera FMU: the acquisition sensor of one transceiver.
//!
//! The incident beam power is integrated over windows of `integration_time` laid on a fixed
//! grid from the start time, so the result does not depend on the communication steps. At the
//! end of each window the signal photons S = E / (h nu) give the SNR of the paper's Eq. SNR
//! (see `detector`), either of the expected counts or of a sampled frame (`noise_model`);
//! `detected` latches at the first window above `snr_threshold`. The centroid is the
//! energy-weighted mean spot direction over the window plus the measurement error the SNR
//! implies (expected mode) or the CoG of the sampled frame. Light from outside the field of
//! view is not seen. `centroid_time` says against which line of sight the centroid was measured
//! (the energy-weighted `spot_time` of the window), so that the mirror can apply it to its
//! pointing of that time whatever the communication step and the master's order.
//!
//! Through FMI 3.0 the camera also hands out `frame`, the last window's region of interest in
//! photo-electrons per pixel (`roi_size` x `roi_size`, background included), and `frame_x0`,
//! `frame_y0`, its place on the pixel grid ([`detector::Frame`]). The scalar outputs do not
//! change with it: in sampled mode the frame is the one drawn and the centroid is its
//! background-subtracted centre of gravity, c_x = sum (E_ij - B) (k_x + i + 1/2) p / sum (E_ij - B),
//! so the one a user computes from the frame in the same order is the FMU's exactly; in expected
//! mode (the paper's, Eq. SNR with the CoG error of `centroid_sigma`) the frame is the expected
//! electrons, whose centre of gravity is the spot to within the ROI's truncation of the PSF, while
//! the centroid stays the spot plus the drawn error. Making the centroid the frame's in expected
//! mode would have moved the FMI 2.0 numbers and the paper figures by up to 0.03 pixel of
//! truncation bias for no gain in the paper's model, so it was not done.
//!
//! The light is held over each step, or, when the master passes input derivatives
//! (`canInterpolateInputs`), follows them: P(t) = max(0, P_k + dP/dt (t - t_k)), the spot and its
//! time likewise, integrated exactly over each window's share of the step.

#![warn(missing_docs)]
use acquisition_camera_variables::{Variables, vr};
use detector::{Detector, Frame, Measurement};
use fmi2_export::{Model, ModelError, StepOutcome, input_rate as rate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use units::InvalidParameter;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum NoiseModel {
    Expected,
    Sampled,
}

/// Below this expected SNR a sampled frame cannot reach any sensible threshold (a 35-sigma
/// excursion at the default of 40), so the frame is not drawn and the expected values stand.
const NEGLIGIBLE_SNR: f64 = 5.0;

/// The light on the sensor over one step, as a value and a rate from the step's start: power
/// [W], spot direction [rad] and the time of the line of sight the spot is seen against [s].
struct Light {
    power: (f64, f64),
    spot: ([f64; 2], [f64; 2]),
    spot_time: (f64, f64),
}

/// The integral over [a, b] of (p0 + p1 (t - t0)) (q0 + q1 (t - t0)); with both rates zero it is
/// exactly p0 (b - a) q0, the held value's.
fn integral_of_product((p0, p1): (f64, f64), (q0, q1): (f64, f64), t0: f64, a: f64, b: f64) -> f64 {
    let (ta, tb) = (a - t0, b - t0);
    p0 * (b - a) * q0 + (p0 * q1 + p1 * q0) * (tb * tb - ta * ta) / 2.0 + p1 * q1 * (tb * tb * tb - ta * ta * ta) / 3.0
}

/// The model's state between steps: the detector, the window being integrated, the last
/// measurement and the latched detection.
#[derive(Clone, Serialize, Deserialize)]
pub struct AcquisitionCamera {
    detector: Detector,
    integration_time: f64,
    snr_threshold: f64,
    noise_model: NoiseModel,
    start: f64,
    /// Index of the window being integrated: [start + k t_int, start + (k + 1) t_int).
    window: u64,
    /// Energy [J], energy-weighted spot direction [J rad] and energy-weighted time of the line of
    /// sight the spot was seen against [J s] of the current window; whether that time is known
    /// for all of it.
    energy: f64,
    moment: [f64; 2],
    time_moment: f64,
    time_known: bool,
    /// The last window's measurement and the time of its line of sight (-1: unknown).
    last: Option<(Measurement, f64)>,
    /// The last window's frame: the one its measurement was computed from (sampled), or the
    /// expected electrons of its light (expected mode, and sampled windows too faint to draw).
    frame: Option<Frame>,
    /// The signal electrons and spot of the last window whose frame is the expected one, until
    /// the step ends: a long step over a dark stretch finishes thousands of windows, and only
    /// the last one's frame can be read. Always `None` between steps, so not part of the state.
    #[serde(skip)]
    expected_frame_of: Option<(f64, [f64; 2])>,
    /// The window that detected: its end, measurement and line-of-sight time.
    detection: Option<(f64, Measurement, f64)>,
    rng: ChaCha8Rng,
    /// The signal photons a window needs for the SNR threshold, fixed with the parameters.
    photons_for_detection: f64,
    /// The last step's light was too faint to detect: no window could collect a detection's
    /// energy from it, so no detection depended on the step.
    faint: bool,
}

impl AcquisitionCamera {
    fn finish_window(&mut self, end: f64) {
        let photons = self.detector.photons(self.energy);
        let spot =
            if self.energy > 0.0 { [self.moment[0] / self.energy, self.moment[1] / self.energy] } else { [0.0, 0.0] };
        let t = self.integration_time;
        let expected_snr = self.detector.snr(photons, t);
        let m = match self.noise_model {
            NoiseModel::Sampled if expected_snr >= NEGLIGIBLE_SNR => {
                let (m, frame) = self.detector.sampled(&mut self.rng, photons, spot, t);
                (self.frame, self.expected_frame_of) = (Some(frame), None);
                m
            }
            _ => {
                let m = self.detector.expected(&mut self.rng, photons, spot, t);
                self.expected_frame_of = Some((m.signal_e, spot));
                m
            }
        };
        let seen_at = if self.energy > 0.0 && self.time_known { self.time_moment / self.energy } else { -1.0 };
        if self.detection.is_none() && m.snr > self.snr_threshold {
            self.detection = Some((end, m, seen_at));
        }
        self.last = Some((m, seen_at));
        self.window += 1;
        self.energy = 0.0;
        self.moment = [0.0; 2];
        self.time_moment = 0.0;
        self.time_known = true;
    }

    /// Adds the light of the step that began at `t0` between the times `a` and `b`: the energy
    /// where the power is positive and the spot in the field of view, and its moments. A spot
    /// time below zero means unknown.
    fn accumulate(&mut self, light: &Light, t0: f64, a: f64, b: f64) {
        let (p0, p1) = light.power;
        // The part of [a, b] where the (linear) power is positive.
        let (a, b) = if p1 > 0.0 {
            (a.max(t0 - p0 / p1), b)
        } else if p1 < 0.0 {
            (a, b.min(t0 - p0 / p1))
        } else {
            (a, if p0 > 0.0 { b } else { a })
        };
        let mid = (a + b) / 2.0 - t0;
        let (s, ds) = light.spot;
        if b <= a || !self.detector.in_field([s[0] + ds[0] * mid, s[1] + ds[1] * mid]) {
            return;
        }
        let integral = |q: (f64, f64)| integral_of_product(light.power, q, t0, a, b);
        let e = integral((1.0, 0.0));
        self.energy += e;
        self.moment[0] += integral((s[0], ds[0]));
        self.moment[1] += integral((s[1], ds[1]));
        self.time_moment += integral(light.spot_time);
        self.time_known &= e == 0.0 || light.spot_time.0 >= 0.0;
    }
}

impl Model for AcquisitionCamera {
    type Variables = Variables;
    fmi2_export::saved_as_copy!();

    fn initialize(v: &Variables, start_time: f64) -> Result<Self, ModelError> {
        let detector = v.detector()?;
        detector.check()?;
        if !(v.integration_time > 0.0 && v.integration_time.is_finite()) {
            return Err(InvalidParameter::new("integration_time", "be positive", v.integration_time).into());
        }
        if !(v.snr_threshold > 0.0) {
            return Err(InvalidParameter::new("snr_threshold", "be positive", v.snr_threshold).into());
        }
        let noise_model = match v.noise_model {
            0 => NoiseModel::Expected,
            1 => NoiseModel::Sampled,
            other => return Err(InvalidParameter::new("noise_model", "be 0 (expected) or 1 (sampled)", other).into()),
        };
        let seed = u64::try_from(v.seed).map_err(|_| InvalidParameter::new("seed", "be non-negative", v.seed))?;
        let photons_for_detection = detector.photons_for_snr(v.snr_threshold, v.integration_time);
        Ok(AcquisitionCamera {
            detector,
            photons_for_detection,
            integration_time: v.integration_time,
            snr_threshold: v.snr_threshold,
            noise_model,
            start: start_time,
            window: 0,
            energy: 0.0,
            moment: [0.0; 2],
            time_moment: 0.0,
            time_known: true,
            last: None,
            frame: None,
            expected_frame_of: None,
            detection: None,
            rng: ChaCha8Rng::seed_from_u64(seed),
            faint: false,
        })
    }

    fn calculate_values(&self, v: &mut Variables, _time: f64) {
        let d = &self.detector;
        v.pixel_solid_angle = d.pixel_solid_angle();
        v.stray_power_per_pixel = d.stray_power_per_pixel();
        v.stray_rate = d.stray_rate();
        v.photons_for_detection = self.photons_for_detection;
        v.max_step = self.integration_time / 2.0;
        let (last, last_seen_at) =
            self.last.unwrap_or((Measurement { signal_e: 0.0, snr: 0.0, centroid: [0.0; 2] }, -1.0));
        v.snr = last.snr;
        v.signal_e = last.signal_e;
        v.windows = i32::try_from(self.window).unwrap_or(i32::MAX);
        v.window_end = self.start + (self.window + 1) as f64 * self.integration_time;
        v.detected = self.detection.is_some();
        v.locked = last.snr > self.snr_threshold;
        v.detection_time = self.detection.map_or(-1.0, |(t, _, _)| t);
        let (centroid, seen_at) = self.detection.map_or((last.centroid, last_seen_at), |(_, m, at)| (m.centroid, at));
        (v.centroid_x, v.centroid_y) = (centroid[0], centroid[1]);
        v.centroid_time = seen_at;
        let pixels = self.detector.roi_size as usize * self.detector.roi_size as usize;
        v.frame.clear();
        match &self.frame {
            Some(f) => {
                v.frame.extend_from_slice(&f.electrons);
                let index = |k: i64| i32::try_from(k).unwrap_or(if k < 0 { i32::MIN } else { i32::MAX });
                (v.frame_x0, v.frame_y0) = (index(f.origin[0]), index(f.origin[1]));
            }
            None => {
                v.frame.resize(pixels, 0.0);
                (v.frame_x0, v.frame_y0) = (0, 0);
            }
        }
    }

    fn do_step(&mut self, v: &mut Variables, rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        let light = Light {
            power: (v.sensor_power, rate(rates, vr::SENSOR_POWER)),
            spot: ([v.spot_x, v.spot_y], [rate(rates, vr::SPOT_X), rate(rates, vr::SPOT_Y)]),
            spot_time: (v.spot_time, rate(rates, vr::SPOT_TIME)),
        };
        let end = time + step;
        let brightest = light.power.0.max(light.power.0 + light.power.1 * step);
        let detection = self.photons_for_detection * self.detector.photon_energy();
        self.faint = self.energy + brightest * self.integration_time < detection;
        let mut at = time;
        loop {
            let boundary = self.start + (self.window + 1) as f64 * self.integration_time;
            if boundary > end + 1e-9 * self.integration_time {
                self.accumulate(&light, time, at, end);
                break;
            }
            self.accumulate(&light, time, at, boundary);
            self.finish_window(boundary);
            at = boundary;
        }
        if let Some((signal_e, spot)) = self.expected_frame_of.take() {
            self.frame = Some(self.detector.expected_frame(signal_e, spot, self.integration_time));
        }
        Ok(StepOutcome::Continue)
    }

    /// Half a window: the inputs are held (or, with derivatives, extrapolated on a straight
    /// line) over each step, so a longer step sees one power and spot, or one straight piece of
    /// them, for a whole window or more. Unless the light held was too faint for any window to
    /// detect (a master stepping over the time the beam is far away).
    fn max_step(&self) -> Option<(f64, &'static str)> {
        if self.faint {
            return None;
        }
        Some((
            self.integration_time / 2.0,
            "the sensor power and spot are held (or, with input derivatives, extrapolated on a straight line) \
             over each step, so every window inside it sees the same light (or one straight piece of it) \
             and detections, centroids and their times depend on the step",
        ))
    }
}

fmi2_export::export_fmi2!(AcquisitionCamera);
fmi3_export::export_fmi3!(AcquisitionCamera);

#[cfg(test)]
mod tests {
    use super::*;

    /// The camera stepped by `step` from 0 to `until` with the power `power` held and the spot on
    /// axis, and its outputs at the end.
    fn run(power: f64, step: f64, until: f64) -> Variables {
        let mut v = Variables { sensor_power: power, ..Variables::default() };
        let mut camera = AcquisitionCamera::initialize(&v, 0.0).unwrap();
        let steps = (until / step).round() as usize;
        for k in 0..steps {
            camera.do_step(&mut v, &[], k as f64 * step, step).unwrap();
        }
        camera.calculate_values(&mut v, until);
        v
    }

    /// A power that gives `times` the photons the threshold needs in one window.
    fn power_for(times: f64) -> f64 {
        let v = Variables::default();
        let mut probe = v.clone();
        AcquisitionCamera::initialize(&v, 0.0).unwrap().calculate_values(&mut probe, 0.0);
        times * probe.photons_for_detection * v.detector().unwrap().photon_energy() / v.integration_time
    }

    #[test]
    fn windows_do_not_depend_on_the_communication_step() {
        let t_int = Variables::default().integration_time;
        let power = power_for(2.0);
        let (long, short) = (run(power, t_int / 2.0, 4.0 * t_int), run(power, t_int / 8.0, 4.0 * t_int));
        assert_eq!(long.windows, 4);
        assert_eq!(
            (long.windows, long.detected, long.detection_time),
            (short.windows, short.detected, short.detection_time)
        );
        assert!(long.detected && long.detection_time == t_int, "detected at the end of the first window");
        assert!((long.snr - short.snr).abs() <= 1e-12 * long.snr, "{} against {}", long.snr, short.snr);
    }

    #[test]
    fn below_the_threshold_nothing_is_detected_and_without_light_the_snr_is_zero() {
        let t_int = Variables::default().integration_time;
        let faint = run(power_for(0.5), t_int / 2.0, 4.0 * t_int);
        assert!(!faint.detected && faint.detection_time == -1.0 && faint.snr > 0.0 && faint.snr < faint.snr_threshold);
        let dark = run(0.0, t_int / 2.0, 4.0 * t_int);
        assert!(!dark.detected && dark.snr == 0.0 && dark.signal_e == 0.0, "{} {}", dark.snr, dark.signal_e);
    }

    #[test]
    fn the_integral_of_a_held_product_is_the_product_of_the_held_values() {
        assert_eq!(integral_of_product((3.0, 0.0), (5.0, 0.0), 1.0, 1.5, 2.0), 3.0 * 0.5 * 5.0);
        // (1 + 2 t)(3 + 4 t) over [0, 1] = 3 + 5 + 8/3.
        let exact = 3.0 + 5.0 + 8.0 / 3.0;
        assert!((integral_of_product((1.0, 2.0), (3.0, 4.0), 0.0, 0.0, 1.0) - exact).abs() < 1e-15);
    }

    /// The FMI 3.0 ABI of this binary, as an importer calls it (the symbols `export_fmi3!` wrote
    /// into this crate), with what it logged.
    mod fmi3 {
        use super::super::fmi3_exports::*;
        use super::*;
        use fmi3_export::ffi::{Fmi3Instance, Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, status};
        use std::ffi::{CStr, CString, c_void};
        use std::ptr::null;
        use std::sync::Mutex;

        #[derive(Default)]
        struct Log(Mutex<Vec<String>>);

        impl Log {
            fn take(&self) -> String {
                std::mem::take(&mut *self.0.lock().unwrap()).join("\n")
            }
        }

        unsafe extern "C" fn log_message(env: Fmi3InstanceEnvironment, _: Fmi3Status, _: Fmi3String, m: Fmi3String) {
            // SAFETY: the environment is the test's `Log`, the message a NUL-terminated string.
            let (log, m) = unsafe { (&*(env as *const Log), CStr::from_ptr(m)) };
            log.0.lock().unwrap().push(m.to_string_lossy().into_owned());
        }

        fn instantiate(log: &Log) -> Fmi3Instance {
            let (name, token) =
                (CString::new("camera").unwrap(), CString::new(acquisition_camera_variables::GUID).unwrap());
            let env = log as *const Log as *mut c_void;
            // SAFETY: valid strings, no intermediate variables, the logger and its environment.
            let c = unsafe {
                fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    false,
                    false,
                    false,
                    null(),
                    0,
                    env,
                    Some(log_message),
                    None,
                )
            };
            assert!(!c.is_null(), "{}", log.take());
            c
        }

        /// Initializes `c` with `power` on the sensor and steps it over one window, at `max_step`.
        fn one_window(c: Fmi3Instance, power: f64) {
            let t_int = Variables::default().integration_time;
            let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
            // SAFETY: a live instance and arrays of the lengths given.
            unsafe {
                assert_eq!(fmi3SetFloat64(c, [vr::SENSOR_POWER].as_ptr(), 1, [power].as_ptr(), 1), status::OK);
                assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), status::OK);
                assert_eq!(fmi3ExitInitializationMode(c), status::OK);
                for k in 0..2 {
                    let s = fmi3DoStep(
                        c,
                        k as f64 * t_int / 2.0,
                        t_int / 2.0,
                        false,
                        &mut e,
                        &mut term,
                        &mut early,
                        &mut last,
                    );
                    assert_eq!(s, status::OK);
                }
                assert_eq!(last, t_int);
            }
        }

        #[test]
        fn a_wrong_count_of_frame_values_is_refused_naming_the_frame_before_any_is_written() {
            let log = Log::default();
            let c = instantiate(&log);
            one_window(c, 5e-12);
            let mut out = [f64::NAN; 82];
            // SAFETY: a live instance; `out` holds more than any count passed.
            unsafe {
                for wrong in [80, 82, 1, 0] {
                    assert_eq!(fmi3GetFloat64(c, [vr::FRAME].as_ptr(), 1, out.as_mut_ptr(), wrong), status::ERROR);
                    let said = log.take();
                    assert!(
                        said.contains(&format!(
                            "fmi3GetFloat64: nValues = {wrong} for 1 value references, which hold 81 values: 'frame' holds 81 (9 x 9)"
                        )),
                        "{said}"
                    );
                    assert!(out.iter().all(|x| x.is_nan()), "nothing written");
                    fmi3Reset(c);
                    one_window(c, 5e-12);
                }
                // The time counts one value, the frame 81: together with the SNR, 83.
                let refs = [vr::SNR, vr::FRAME, acquisition_camera_variables::TIME_VALUE_REFERENCE_3];
                assert_eq!(fmi3GetFloat64(c, refs.as_ptr(), 3, out.as_mut_ptr(), 82), status::ERROR);
                assert!(log.take().contains("nValues = 82 for 3 value references, which hold 83 values: 'frame'"));
                fmi3Reset(c);
                one_window(c, 5e-12);
                let mut all = [f64::NAN; 83];
                assert_eq!(fmi3GetFloat64(c, refs.as_ptr(), 3, all.as_mut_ptr(), 83), status::OK);
                assert!(all[0] > 0.0 && all[1..82].iter().all(|&e| e > 0.0), "SNR and frame read: {all:?}");
                assert_eq!(all[82], Variables::default().integration_time, "then the time");
                assert_eq!(fmi3GetInt32(c, [vr::FRAME].as_ptr(), 1, [0].as_mut_ptr(), 1), status::ERROR);
                assert!(log.take().contains("value reference 34 is the Real variable 'frame', not Integer"));
                fmi3FreeInstance(c);
            }
        }

        #[test]
        fn a_nan_input_is_refused_through_fmi_3() {
            let log = Log::default();
            let c = instantiate(&log);
            one_window(c, 5e-12);
            // SAFETY: a live instance and arrays of the lengths given.
            unsafe {
                let s = fmi3SetFloat64(c, [vr::SPOT_X].as_ptr(), 1, [f64::NAN].as_ptr(), 1);
                assert_eq!(s, status::ERROR);
                assert!(log.take().contains("fmi3SetFloat64: value NaN for 'spot_x' is not a finite number"));
                fmi3FreeInstance(c);
            }
        }

        #[test]
        fn roi_size_is_a_structural_parameter_set_in_configuration_mode_only_and_sizes_the_frame() {
            let log = Log::default();
            let c = instantiate(&log);
            let mut size = [0u64];
            // SAFETY: a live instance and arrays of the lengths given.
            unsafe {
                let roi = [vr::ROI_SIZE];
                assert_eq!(fmi3SetUInt64(c, roi.as_ptr(), 1, [5].as_ptr(), 1), status::ERROR);
                assert!(
                    log.take()
                        .contains("'roi_size' is a structural parameter: it can be set in Configuration Mode only")
                );
                fmi3Reset(c);
                assert_eq!(fmi3SetInt32(c, roi.as_ptr(), 1, [5].as_ptr(), 1), status::ERROR);
                assert!(log.take().contains("'roi_size' is a structural parameter, a UInt64 in FMI 3.0"));
                fmi3Reset(c);
                assert_eq!(fmi3EnterConfigurationMode(c), status::OK);
                for refused in [0, 33, 1 << 40] {
                    assert_eq!(fmi3SetUInt64(c, roi.as_ptr(), 1, [refused].as_ptr(), 1), status::ERROR);
                    assert!(log.take().contains(&format!("value {refused} for 'roi_size' lies outside [1, 32]")));
                    fmi3Reset(c);
                    assert_eq!(fmi3EnterConfigurationMode(c), status::OK);
                }
                let power = [vr::SENSOR_POWER];
                assert_eq!(fmi3SetFloat64(c, power.as_ptr(), 1, [1e-12].as_ptr(), 1), status::ERROR);
                assert!(log.take().contains("fmi3SetFloat64: not allowed in state ConfigurationMode"));
                fmi3Reset(c);
                assert_eq!(fmi3EnterConfigurationMode(c), status::OK);
                assert_eq!(fmi3SetUInt64(c, roi.as_ptr(), 1, [5].as_ptr(), 1), status::OK);
                assert_eq!(fmi3ExitConfigurationMode(c), status::OK);
                one_window(c, 5e-12);
                assert_eq!(fmi3GetUInt64(c, roi.as_ptr(), 1, size.as_mut_ptr(), 1), status::OK);
                assert_eq!(size, [5]);
                let mut frame = [0.0; 25];
                assert_eq!(fmi3GetFloat64(c, [vr::FRAME].as_ptr(), 1, frame.as_mut_ptr(), 25), status::OK);
                assert!(frame.iter().all(|&e| e > 0.0), "{frame:?}");
                assert_eq!(fmi3GetFloat64(c, [vr::FRAME].as_ptr(), 1, frame.as_mut_ptr(), 81), status::ERROR);
                assert!(log.take().contains("'frame' holds 25 (5 x 5)"));
                // A reset brings back the start value, and the frame's default size with it.
                assert_eq!(fmi3Reset(c), status::OK);
                one_window(c, 5e-12);
                assert_eq!(fmi3GetUInt64(c, roi.as_ptr(), 1, size.as_mut_ptr(), 1), status::OK);
                assert_eq!(size, [9]);
                fmi3FreeInstance(c);
            }
        }
    }
}
