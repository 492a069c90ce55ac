//! Single-scan Monte Carlo campaigns of the acquisition failure probability, with the Hard
//! Sphere ScanModel, the HSM seen through the camera's windows, or exactly, through the FMUs stepped
//! by the master.
//!
//! Every run draws the receiver from the pointing uncertainty (N(0, sigma_uc^2) per axis) and
//! scans once. P_fail counts misses among receivers inside R_uc; the share outside is reported
//! separately.

use crate::design::Choice as _;
use crate::design::{JitterMode, JitterScale, PaperController, ScanModel};
use crate::error::{Error, Result, fail};
use crate::hosting::{Hosted, InHost};
use crate::naming::variable;
use crate::radius::Sensor;
use crate::systems::SingleScan;
use acquisition::hsm::{Detection, RadialJitter, scan_once};
use attitude::JitterConfig;
use attitude_control_variables as attitude_control;
use campaign::{Experiment, Proportion, clopper_pearson};
use master::{Master, Outcome, Setting, StopWhen, System, Variable};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use units::URAD;

/// What one run found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanRecord {
    /// The receiver's true direction seen from the scanner (x, y) [rad].
    pub receiver: [f64; 2],
    /// Whether it lies inside the scan region R_uc.
    pub inside: bool,
    /// Whether the scan found it.
    pub detected: bool,
    /// Time into the scan when the light that found the receiver left the scanner [s].
    pub time: Option<f64>,
}

/// The configuration of a single-scan campaign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScanSetup {
    /// The attitude controller whose jitter the platform has.
    pub controller: PaperController,
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// Track width D_t [rad].
    pub track_width: f64,
    /// Pointing uncertainty sigma_uc per axis [rad].
    pub sigma_uc: f64,
    /// Confidence factor F: the scan region is R_uc = F sigma_uc.
    pub confidence: f64,
    /// Radius of detection R_d of the HSM [rad].
    pub rd: f64,
    /// How the jitter enters.
    pub jitter: JitterMode,
    /// Jitter sigma_n of the frozen-per-pass HSM and the analytical model [rad].
    pub sigma_n: f64,
    /// The platform jitter as this scan assumes it against the modelled one; written into a
    /// campaign's description only where it is not the modelled jitter, so that campaigns made
    /// before it could be chosen still resume.
    #[serde(skip_serializing_if = "JitterScale::is_nominal")]
    pub jitter_scale: JitterScale,
}

impl ScanSetup {
    /// The paper's design at one speed: R_d from the camera, the paper's sigma_n of the
    /// controller, the track width for an analytical 4.55 % (Eq. P_tot, N = 3), sigma_uc 14.5
    /// urad, F = 3.44 and the platform jitter.
    pub fn design(controller: PaperController, speed: f64) -> Result<ScanSetup> {
        let rd = Sensor::defaults()?.rd(speed, 1.0 * URAD)?;
        let sigma_n = controller.paper().rms;
        let track_width = crate::design::designed_track_width(rd, sigma_n)?;
        Ok(ScanSetup {
            controller,
            speed,
            track_width,
            sigma_uc: crate::design::sigma_uc(),
            confidence: crate::design::confidence(),
            rd,
            jitter: JitterMode::Platform,
            sigma_n,
            jitter_scale: JitterScale::NOMINAL,
        })
    }

    /// The factor on the modelled jitter's amplitude: 0 without jitter.
    pub fn jitter_amplitude(&self) -> f64 {
        if self.jitter == JitterMode::Off { 0.0 } else { self.jitter_scale.sigma_n }
    }

    /// The scan region's radius R_uc = F sigma_uc [rad].
    pub fn scan_radius(&self) -> f64 {
        self.confidence * self.sigma_uc
    }

    /// The receiver run `seed` draws: N(0, sigma_uc^2) per axis, from its own stream.
    pub fn receiver(&self, seed: u64) -> Result<[f64; 2]> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(7);
        let n = Normal::new(0.0, self.sigma_uc).map_err(|e| Error::Model(format!("sigma_uc: {e}")))?;
        Ok([n.sample(&mut rng), n.sample(&mut rng)])
    }

    /// The scan's spiral.
    pub fn spiral(&self) -> scan::Spiral {
        scan::Spiral { track_width: self.track_width, speed: self.speed, radius: self.scan_radius() }
    }

    /// The exact model's master step: half the camera window gamma t_int = 1 urad, on whole
    /// nanoseconds.
    pub fn camera_step(&self) -> f64 {
        (0.5e-6 / self.speed * 1e9).round() / 1e9
    }

    /// The camera window gamma t_int = 1 urad: two master steps.
    pub fn camera_window(&self) -> f64 {
        2.0 * self.camera_step()
    }

    fn scan(&self, detection: Detection, receiver: [f64; 2], jitter: &RadialJitter, seed: u64) -> Result<ScanRecord> {
        let pass = scan_once(&self.spiral(), detection, receiver, jitter, seed)?;
        Ok(self.record(receiver, pass.time))
    }

    /// Whether `r` is what a run with `seed` can have produced: the record of the receiver that
    /// seed draws, found at a time within the scan and its last window (or not found).
    pub fn check_record(&self, seed: u64, r: &ScanRecord) -> Result<(), String> {
        let receiver = self.receiver(seed).map_err(|e| e.to_string())?;
        if *r != self.record(receiver, r.time) {
            return Err(format!("{r:?} is not the record of the receiver seed {seed} draws, {receiver:?}"));
        }
        match r.time {
            Some(t) if !(t >= 0.0 && t <= self.spiral().duration() + self.camera_window()) => {
                Err(format!("detection time {t} s lies outside the scan"))
            }
            _ => Ok(()),
        }
    }

    /// What a run found: the receiver, whether it lies inside R_uc, and when it was found.
    fn record(&self, receiver: [f64; 2], time: Option<f64>) -> ScanRecord {
        let inside = receiver[0].hypot(receiver[1]) <= self.scan_radius();
        ScanRecord { receiver, inside, detected: time.is_some(), time }
    }

    /// The AttitudeControl jitter of the controller with the attitude parameters `v` (the FMU's
    /// or a system's), scaled as the setup assumes.
    fn jitter_config(&self, v: &attitude_control::Variables) -> Result<JitterConfig> {
        let v = attitude_control::Variables { controller: self.controller.fmu_value(), ..v.clone() };
        Ok(v.jitter_config()?.scaled(self.jitter_amplitude(), self.jitter_scale.tau))
    }
}

/// The Hard Sphere Model with the AttitudeControl jitter generator (or frozen / no jitter).
pub struct Hsm(pub ScanSetup);

impl Experiment for Hsm {
    type Error = Error;
    type Worker = ();
    type Record = ScanRecord;

    fn check(&self, seed: u64, record: &ScanRecord) -> Result<(), String> {
        self.0.check_record(seed, record)
    }

    fn describe(&self) -> Result<serde_json::Value> {
        Ok(serde_json::json!({"model": ScanModel::Hsm.key(), "setup": self.0, "jitter": attitude::REALISATION}))
    }

    fn worker(&self) -> Result<()> {
        Ok(())
    }

    fn run(&self, _: &mut (), seed: u64) -> Result<ScanRecord> {
        let s = &self.0;
        let receiver = s.receiver(seed)?;
        let jitter = match s.jitter {
            _ if s.jitter_amplitude() == 0.0 => RadialJitter::None,
            JitterMode::Platform => RadialJitter::Platform(s.jitter_config(&Default::default())?),
            JitterMode::Frozen => RadialJitter::FrozenPerPass { sigma: s.sigma_n * s.jitter_amplitude() },
            JitterMode::Off => RadialJitter::None,
        };
        // Ten samples while the beam crosses the detection radius.
        let detection = Detection::Sphere { rd: s.rd, dt: s.rd / s.speed / 10.0 };
        s.scan(detection, receiver, &jitter, seed)
    }
}

/// The HSM with the exact model's detection instead of the hard sphere: the receiver sees the
/// far field's power, held over each master step, and detects when one camera window collects
/// the energy of the SNR threshold. It separates what the camera's integration does from what
/// the FMUs and the master do.
pub struct HsmCamera(pub ScanSetup);

impl Experiment for HsmCamera {
    type Error = Error;
    type Worker = (Sensor, f64);
    type Record = ScanRecord;

    fn check(&self, seed: u64, record: &ScanRecord) -> Result<(), String> {
        self.0.check_record(seed, record)
    }

    fn describe(&self) -> Result<serde_json::Value> {
        Ok(serde_json::json!({"model": ScanModel::HsmCamera.key(), "setup": self.0, "jitter": attitude::REALISATION}))
    }

    /// The camera and the distance beyond which its windows cannot fill.
    fn worker(&self) -> Result<(Sensor, f64)> {
        let camera = Sensor::defaults()?;
        let reach = camera.window_reach(self.0.camera_window());
        Ok((camera, reach))
    }

    fn run(&self, (camera, reach): &mut (Sensor, f64), seed: u64) -> Result<ScanRecord> {
        let s = &self.0;
        let receiver = s.receiver(seed)?;
        let jitter = RadialJitter::Platform(s.jitter_config(&Default::default())?);
        let window = s.camera_window();
        let energy = camera.window_energy(window);
        let power = |d: f64| camera.peak_power * camera.far_field.intensity(d);
        s.scan(Detection::Window { power: &power, energy, window, samples: 2, reach: *reach }, receiver, &jitter, seed)
    }
}

/// The exact model: AttitudeControl, IfpMirror (one scan), FarFieldLink and the receiver's
/// AcquisitionCamera from `systems/single_scan.ssd`, stepped by the master.
#[derive(Debug, Clone)]
pub struct Exact {
    /// The scan.
    pub setup: ScanSetup,
    /// The single-scan system file.
    pub system: PathBuf,
    /// Where FMUs the system names but does not hold are taken from.
    pub fmu_dirs: Vec<PathBuf>,
    /// Communication step [s]; `None`: half the camera window (`ScanSetup::camera_step`), the
    /// longest step the camera's result does not depend on.
    pub step: Option<f64>,
    /// How the master couples the FMUs.
    pub coupling: master::Coupling,
    /// Long steps wherever the beam cannot come near the receiver (`master::LongSteps`, on the
    /// IfpMirror's `reach_time` and the camera's `window_end`), the base step near it; `false`:
    /// the base step throughout, as any master would take it.
    pub long_steps: bool,
    /// Values over the system's parameters (a laser power, a read noise, the attitude noise),
    /// applied when the system is loaded.
    pub settings: Vec<Setting>,
    /// Run the system as its container (SingleScan.fmu) in a host at the host's step, held
    /// inputs and Jacobi, instead of stepping the system itself: the camera then integrates at
    /// the container's inner step, the system file's, whatever the camera's own step. The
    /// container steps and couples its system as it was made, so a `step`, a coupling other
    /// than the default and long steps are refused with it.
    pub host: Option<InHost>,
}

impl Exact {
    /// The exact model of `setup` on `system` as campaigns run it: FMUs from the system, the
    /// camera's step, Jacobi with held inputs; long steps or the base step throughout.
    pub fn new(setup: ScanSetup, system: PathBuf, long_steps: bool) -> Exact {
        Exact {
            setup,
            system,
            fmu_dirs: Vec::new(),
            step: None,
            coupling: Default::default(),
            long_steps,
            settings: Vec::new(),
            host: None,
        }
    }
}

/// What the reach of a long step is made of: the camera's window reach (`Sensor::window_reach`,
/// from the system's own link and camera parameters) and the mirror's own jitter.
fn long_step_parts(system: &System, setup: &ScanSetup) -> Result<(f64, f64)> {
    let n = SingleScan::names();
    let sensor =
        Sensor::new(&set_in(system, &n.link, "FarFieldLink")?, &set_in(system, &n.camera, "AcquisitionCamera")?)?;
    let mirror: ifp_mirror_variables::Variables = set_in(system, &n.mirror, "IfpMirror")?;
    Ok((sensor.window_reach(setup.camera_window()), mirror.mirror_jitter_rms))
}

/// The long steps' name in a campaign's description: the reach with one base step's travel
/// (before it, "long": held power of the deflection one step before could fill windows).
const LONG_STEPS: &str = "long, reach with a step's travel";

/// How far from the receiver the beam's deflection must stay for a long step of base step
/// `step`: the window reach, plus the deflection's travel in one base step (gamma `step`: the
/// link's power at a step's start is that of the deflection one step before, whose value it
/// held over its step, and a long step holds the power it starts with over all its windows),
/// plus six times the pointing's jitter, the attitude's sigma_n per axis as the setup scales it
/// and the mirror's own, as a two-axis magnitude (exceeded with probability exp(-18) at any one
/// time).
fn long_step_reach(setup: &ScanSetup, (window_reach, mirror_jitter): (f64, f64), step: f64) -> f64 {
    window_reach + setup.speed * step + 6.0 * (setup.sigma_n * setup.jitter_amplitude()).hypot(mirror_jitter)
}

/// Adds how the master couples the FMUs, where it is not the default, to a campaign's
/// description: campaigns with the default coupling still resume from results written before it
/// could be chosen.
pub(crate) fn describe_coupling(coupling: master::Coupling, d: &mut serde_json::Value) {
    if coupling.gauss_seidel {
        d["algorithm"] = "gauss-seidel".into();
    }
    if coupling.input_derivatives {
        d["input_derivatives"] = true.into();
    }
}

/// The parameters of `component` (an FMU of model `model`) as the system sets them, over the
/// FMU's defaults.
fn set_in<V: fmi2_export::Variables + Default>(system: &System, component: &str, model: &str) -> Result<V> {
    let c = system
        .components
        .iter()
        .find(|c| c.name == component)
        .ok_or_else(|| Error::Study(format!("the system has no component '{component}'")))?;
    if c.fmu.model_identifier != model {
        fail!(Study, "component '{component}' is a {}, not lisa-acq's {model}", c.fmu.model_identifier);
    }
    let mut v = V::default();
    for (variable, value) in &c.parameters {
        let vr = variable.value_reference;
        match value {
            master::Value::Real(x) => v.set_real(vr, *x),
            master::Value::Integer(i) => v.set_integer(vr, *i),
            master::Value::Boolean(b) => v.set_boolean(vr, *b),
            master::Value::String(s) => v.set_string(vr, s.clone()),
            other => {
                fail!(Study, "component '{component}': our models have no {} variables", other.natural_type().name())
            }
        }
    }
    Ok(v)
}

/// The loaded system of an exact campaign's worker, reset between runs.
pub struct ExactWorker {
    /// The system, for a caller that changes what all its runs share.
    pub system: System,
    fresh: bool,
    detected: Variable,
    detection_time: Variable,
    light_time: Variable,
    /// For long steps: the mirror's and the camera's hints, and what the reach they are asked
    /// for is made of (`long_step_parts`).
    hints: Option<(Variable, Variable, (f64, f64))>,
    /// The attitude's parameters as the system sets them, which a run's jitter scales.
    attitude: attitude_control::Variables,
    /// With a host: the container, and its variables that stand for `detected` and
    /// `detection_time`.
    hosted: Option<(Hosted, [Variable; 2])>,
}

impl Experiment for Exact {
    type Error = Error;
    type Worker = ExactWorker;
    type Record = ScanRecord;

    fn check(&self, seed: u64, record: &ScanRecord) -> Result<(), String> {
        self.setup.check_record(seed, record)
    }

    fn describe(&self) -> Result<serde_json::Value> {
        let mut d = serde_json::json!({
            "model": ScanModel::Exact.key(),
            "setup": self.setup,
            "jitter": attitude::REALISATION,
            "system": self.system.file_name().map(|f| f.to_string_lossy().to_string()),
            "system_identity": master::identity(&self.system, &self.fmu_dirs)?,
        });
        // Only a step other than the camera's own is named, so that earlier results still resume.
        if let Some(step) = self.step {
            d["step"] = step.into();
        }
        describe_coupling(self.coupling, &mut d);
        if self.long_steps {
            // Named anew when the reach of a long step changes: results of another reach are
            // not the same campaign.
            d["steps"] = LONG_STEPS.into();
        }
        if !self.settings.is_empty() {
            d["sets"] = self.settings.iter().map(Setting::to_string).collect::<Vec<_>>().into();
        }
        if let Some(host) = &self.host {
            host.describe(&mut d)?;
        }
        Ok(d)
    }

    fn system(&self) -> Option<&Path> {
        Some(&self.system)
    }

    fn worker(&self) -> Result<ExactWorker> {
        let system = System::load(&self.system, &self.fmu_dirs, &self.settings, master::Conformance::default())?;
        let n = SingleScan::names();
        let attitude: attitude_control::Variables = set_in(&system, &n.attitude, "AttitudeControl")?;
        let detected = system.variable(&variable(&n.camera, "detected"))?;
        let detection_time = system.variable(&variable(&n.camera, "detection_time"))?;
        let light_time = system.variable(&variable(&n.link, "light_time"))?;
        let hints = if self.long_steps {
            let reach_time = system.variable(&variable(&n.mirror, "reach_time"))?;
            let window_end = system.variable(&variable(&n.camera, "window_end"))?;
            Some((reach_time, window_end, long_step_parts(&system, &self.setup)?))
        } else {
            None
        };
        let hosted = match &self.host {
            None => None,
            Some(host) if self.long_steps => {
                fail!(Study, "{}: a hosted scan steps at its host's step, not in long steps", host.container.display())
            }
            Some(host) => {
                let h = Hosted::load(host, &system, self.step, self.coupling)?;
                let watched = [h.variable(&system, &detected)?, h.variable(&system, &detection_time)?];
                Some((h, watched))
            }
        };
        Ok(ExactWorker { system, fresh: true, detected, detection_time, light_time, hints, attitude, hosted })
    }

    fn run(&self, w: &mut ExactWorker, seed: u64) -> Result<ScanRecord> {
        let s = &self.setup;
        let receiver = s.receiver(seed)?;
        if !w.fresh {
            w.system.reset()?;
            if let Some((h, _)) = &mut w.hosted {
                h.system.reset()?;
            }
        }
        w.fresh = false;
        let step = self.step.unwrap_or_else(|| s.camera_step());
        let seeds = [seed as u32 as i32 & i32::MAX, (seed >> 32) as u32 as i32 & i32::MAX];
        // The controller is set as a custom one, so that a scaled jitter slows its loop; the
        // printed coefficients unscaled give the printed controller's jitter bit for bit.
        let j = s.jitter_config(&w.attitude)?;
        let n = SingleScan::names();
        let values: [(&str, &str, master::Value); 22] = [
            (&n.attitude, "controller", 2.into()),
            (&n.attitude, "k_num_3", j.controller.num[0].into()),
            (&n.attitude, "k_num_2", j.controller.num[1].into()),
            (&n.attitude, "k_num_1", j.controller.num[2].into()),
            (&n.attitude, "k_num_0", j.controller.num[3].into()),
            (&n.attitude, "k_den_3", j.controller.den[0].into()),
            (&n.attitude, "k_den_2", j.controller.den[1].into()),
            (&n.attitude, "k_den_1", j.controller.den[2].into()),
            (&n.attitude, "k_den_0", j.controller.den[3].into()),
            (&n.attitude, "seed", seeds[0].into()),
            (&n.attitude, "str_noise", j.str_noise.into()),
            (&n.attitude, "str_rate", j.str_rate.into()),
            (&n.attitude, "torque_noise_asd", j.torque_noise_asd.into()),
            (&n.attitude, "internal_rate", j.internal_rate.into()),
            (&n.mirror, "scan_speed", s.speed.into()),
            (&n.mirror, "track_width", s.track_width.into()),
            (&n.mirror, "sigma_uc", s.sigma_uc.into()),
            (&n.mirror, "scan_confidence", s.confidence.into()),
            (&n.camera, "integration_time", s.camera_window().into()),
            (&n.camera, "seed", seeds[1].into()),
            (&n.link, "rx_dir_x", receiver[0].into()),
            (&n.link, "rx_dir_y", receiver[1].into()),
        ];
        for (component, name, value) in values {
            w.system.set(&variable(component, name), value)?;
        }
        // single_scan.ssd turns the light-time delay off (open loop); a system that keeps it
        // makes each run wait one light time longer and gives the same answer.
        let delayed = !matches!(
            w.system.parameter(&variable(&n.link, "propagation_delay"))?,
            Some(master::Value::Boolean(false))
        );
        // The scan decides how long a run lasts, not the system file's stop time.
        w.system.stop_time = None;
        let (mut m, [detected, detection_time], beyond) = match &mut w.hosted {
            Some((h, watched)) => {
                if delayed {
                    fail!(
                        Study,
                        "{}: a hosted scan needs {} false: its container gives the host no light time",
                        self.system.display(),
                        variable(&n.link, "propagation_delay")
                    );
                }
                h.configure(&w.system)?;
                h.system.stop_time = None;
                // One host step more: the host sees the scan's end at its first point at or
                // after the system's.
                (Master::new(&mut h.system, master::Jacobi::boxed(), h.step)?, *watched, h.step)
            }
            None => {
                self.coupling.apply(&mut w.system);
                // Long steps watch the receiver's direction at the mirror; with a light-time delay
                // the link would see the beam of a long step's time later, so the base step is
                // kept then.
                let algorithm = match w.hints {
                    Some((reach_time, window_end, parts)) if !delayed => {
                        let reach = long_step_reach(s, parts, step);
                        for (name, value) in
                            [("watch_x", receiver[0]), ("watch_y", receiver[1]), ("watch_reach", reach)]
                        {
                            w.system.set(&variable(&n.mirror, name), value)?;
                        }
                        master::LongSteps::boxed(
                            self.coupling.algorithm(),
                            vec![reach_time],
                            Some((window_end, s.camera_window())),
                        )
                    }
                    _ => self.coupling.algorithm(),
                };
                (Master::new(&mut w.system, algorithm, step)?, [w.detected, w.detection_time], 0.0)
            }
        };
        m.initialize()?;
        let delay = if delayed { m.real(&w.light_time)? } else { 0.0 };
        // Past the spiral's end (and the light time) by the last window, which may straddle the
        // end, and the steps its detection takes to be seen (at the camera's own step, five).
        let (duration, window) = (s.spiral().duration(), s.camera_window());
        let until = duration + delay + window + 3.0 * step + beyond;
        let detected = m.run_until(Some(until), &mut [&mut StopWhen(vec![detected])])? == Outcome::Observer(0);
        let time = if detected { Some(m.real(&detection_time)? - delay) } else { None };
        // A window that ends later saw only light sent after the scan, from the mirror at rest.
        Ok(s.record(receiver, time.filter(|&t| t <= duration + window)))
    }
}

/// A single-scan campaign as `lisa-acq mc` and the Python package state it: the model and the
/// scan's design, everything but the runs and where they go.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// The model of the scan.
    pub model: ScanModel,
    /// The attitude controller.
    pub controller: PaperController,
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// Track width D_t [rad]; `None`: the design width (an analytical 4.55 %).
    pub track_width: Option<f64>,
    /// Pointing uncertainty sigma_uc [rad].
    pub sigma_uc: f64,
    /// Confidence factor F of the scan region.
    pub confidence: f64,
    /// How the platform jitter enters.
    pub jitter: JitterMode,
    /// The single-scan system of the exact model.
    pub system: PathBuf,
    /// Exact model: long steps where the beam cannot come near the receiver.
    pub long_steps: bool,
}

/// A campaign option outside its range, named by its field (the CLI spells it `--track-width`,
/// Python `track_width`: see [`InvalidOption::cli`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option}: {why}")]
pub struct InvalidOption {
    /// The option's field name.
    pub option: &'static str,
    /// What is wrong with its value.
    pub why: String,
}

impl InvalidOption {
    /// The message as the command line spells the option.
    pub fn cli(&self) -> String {
        format!("--{}: {}", self.option.replace('_', "-"), self.why)
    }
}

/// The default name of a campaign's results file, the same for `lisa-acq mc` and
/// `python -m lisa_acq mc` (each puts it under `target/mc/`), so either finds the other's:
/// `MODEL-cCONTROLLER-gSPEED-dWIDTH-jJITTER-nRUNS-sSEED[-base].jsonl`, the speed in urad/s and the
/// width in urad as given ("auto" for the design width).
#[allow(clippy::too_many_arguments)]
pub fn results_name(
    model: ScanModel,
    controller: PaperController,
    speed_urad: f64,
    track_width_urad: Option<f64>,
    jitter: JitterMode,
    runs: u64,
    seed: u64,
    base_steps: bool,
) -> String {
    format!(
        "{model}-c{}-g{speed_urad}-d{}-j{jitter}-n{runs}-s{seed}{}.jsonl",
        controller.key(),
        track_width_urad.map_or("auto".into(), |d| d.to_string()),
        if base_steps && model == ScanModel::Exact { "-base" } else { "" }
    )
}

/// The most worker threads a campaign starts.
pub const MAX_THREADS: usize = 1024;

impl Campaign {
    /// Checks every option of a campaign of `runs` runs on `threads` threads against its range,
    /// before anything runs: the one check of the command line and of Python.
    pub fn check(&self, runs: u64, threads: usize) -> Result<(), InvalidOption> {
        let invalid = |option, why: String| Err(InvalidOption { option, why });
        crate::options::check("speed", self.speed)?;
        crate::options::check_some("track_width", self.track_width)?;
        crate::options::check("sigma_uc", self.sigma_uc)?;
        crate::options::check("confidence", self.confidence)?;
        if !(1..=campaign::MAX_RUNS).contains(&runs) {
            return invalid(
                "runs",
                format!("{runs} is not between 1 and {}, the most runs a campaign holds", campaign::MAX_RUNS),
            );
        }
        if !(1..=MAX_THREADS).contains(&threads) {
            return invalid("threads", format!("{threads} is not between 1 and {MAX_THREADS}"));
        }
        Ok(())
    }

    /// The scan: the paper's design at the speed, with what the campaign changes.
    pub fn setup(&self) -> Result<ScanSetup> {
        let design = ScanSetup::design(self.controller, self.speed)?;
        Ok(ScanSetup {
            track_width: self.track_width.unwrap_or(design.track_width),
            sigma_uc: self.sigma_uc,
            confidence: self.confidence,
            jitter: self.jitter,
            ..design
        })
    }

    /// The experiment whose runs the campaign makes.
    pub fn experiment(&self) -> Result<Scan> {
        Scan::new(self.model, Exact::new(self.setup()?, self.system.clone(), self.long_steps))
    }
}

/// Any of the three single-scan models, one experiment: what a campaign of a model chosen at run
/// time runs, with the results file of that model's own experiment.
pub enum Scan {
    /// The Hard Sphere Model.
    Hsm(Hsm),
    /// The HSM through the camera's windows.
    HsmCamera(HsmCamera),
    /// The FMUs stepped by the master.
    Exact(Exact),
}

/// The worker of a [`Scan`].
pub enum ScanWorker {
    /// The HSM keeps nothing.
    Hsm,
    /// The camera and its window reach.
    HsmCamera((Sensor, f64)),
    /// The loaded system.
    Exact(Box<ExactWorker>),
}

impl Scan {
    /// `model` on `exact.setup`, the exact model stepping `exact`'s system; refused where the
    /// model cannot run the setup's jitter.
    pub fn new(model: ScanModel, exact: Exact) -> Result<Scan> {
        let jitter = exact.setup.jitter;
        Ok(match model {
            ScanModel::Hsm => Scan::Hsm(Hsm(exact.setup)),
            ScanModel::HsmCamera if jitter != JitterMode::Platform => {
                fail!(Study, "hsm-camera runs the platform jitter only")
            }
            ScanModel::HsmCamera => Scan::HsmCamera(HsmCamera(exact.setup)),
            ScanModel::Exact if jitter == JitterMode::Frozen => {
                fail!(Study, "the exact model runs the AttitudeControl FMU: jitter platform or none")
            }
            ScanModel::Exact => Scan::Exact(exact),
        })
    }

    /// The scan's setup.
    pub fn setup(&self) -> &ScanSetup {
        match self {
            Scan::Hsm(e) => &e.0,
            Scan::HsmCamera(e) => &e.0,
            Scan::Exact(e) => &e.setup,
        }
    }
}

impl Experiment for Scan {
    type Error = Error;
    type Worker = ScanWorker;
    type Record = ScanRecord;

    fn describe(&self) -> Result<serde_json::Value> {
        match self {
            Scan::Hsm(e) => e.describe(),
            Scan::HsmCamera(e) => e.describe(),
            Scan::Exact(e) => e.describe(),
        }
    }

    fn system(&self) -> Option<&Path> {
        match self {
            Scan::Exact(e) => e.system(),
            _ => None,
        }
    }

    fn worker(&self) -> Result<ScanWorker> {
        Ok(match self {
            Scan::Hsm(e) => {
                e.worker()?;
                ScanWorker::Hsm
            }
            Scan::HsmCamera(e) => ScanWorker::HsmCamera(e.worker()?),
            Scan::Exact(e) => ScanWorker::Exact(Box::new(e.worker()?)),
        })
    }

    fn run(&self, worker: &mut ScanWorker, seed: u64) -> Result<ScanRecord> {
        match (self, worker) {
            (Scan::Hsm(e), ScanWorker::Hsm) => e.run(&mut (), seed),
            (Scan::HsmCamera(e), ScanWorker::HsmCamera(w)) => e.run(w, seed),
            (Scan::Exact(e), ScanWorker::Exact(w)) => e.run(w, seed),
            _ => fail!(Study, "a worker of another model"),
        }
    }

    fn check(&self, seed: u64, record: &ScanRecord) -> Result<(), String> {
        self.setup().check_record(seed, record)
    }
}

/// Runs, or resumes from `results`, a campaign of `runs` scans of `model` on `exact.setup`, the
/// run seeds derived from `seed`, and returns its statistics; the exact model steps `exact`'s
/// system, the HSMs read only its setup.
pub fn execute(
    model: ScanModel,
    exact: Exact,
    runs: u64,
    seed: u64,
    results: &Path,
    threads: usize,
) -> Result<Summary> {
    Ok(campaign::execute::<_, Tally>(&Scan::new(model, exact)?, runs, seed, results, threads)?.summary())
}

/// The statistics of a finished campaign.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// P_fail: the misses among the receivers inside R_uc, with its 95 % interval.
    pub p_fail: Proportion,
    /// The share of receivers outside R_uc.
    pub outside: Proportion,
    /// The mean time into the scan at which the receivers found were found [s].
    pub mean_time: f64,
}

/// A campaign's records as it keeps them: counts, and the detection times summed in whole
/// nanoseconds, so that the sum is exact whatever order the runs finish in.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    runs: u64,
    inside: u64,
    misses: u64,
    found: u64,
    time_ns: i128,
}

impl campaign::Fold<ScanRecord> for Tally {
    fn add(&mut self, _run: u64, r: &ScanRecord) {
        self.runs += 1;
        self.inside += r.inside as u64;
        self.misses += (r.inside && !r.detected) as u64;
        if let Some(t) = r.time {
            self.found += 1;
            self.time_ns += (t * 1e9).round() as i128;
        }
    }
}

impl Tally {
    /// The statistics.
    pub fn summary(&self) -> Summary {
        Summary {
            p_fail: clopper_pearson(self.misses, self.inside),
            outside: clopper_pearson(self.runs - self.inside, self.runs),
            mean_time: self.time_ns as f64 / 1e9 / self.found.max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use acquisition::hsm::frozen_p_fail;
    use acquisition::p_tot;

    fn setup(jitter: JitterMode) -> ScanSetup {
        let rd = 2.7 * URAD;
        ScanSetup {
            controller: PaperController::Mid,
            speed: 30.0 * URAD,
            track_width: crate::design::design_track_width(rd, 1.4 * URAD).unwrap(),
            sigma_uc: crate::design::sigma_uc(),
            confidence: crate::design::confidence(),
            rd,
            jitter,
            sigma_n: 1.4 * URAD,
            jitter_scale: JitterScale::NOMINAL,
        }
    }

    #[test]
    fn hsm_with_frozen_jitter_reproduces_the_analytical_model() {
        let dir = tempfile::tempdir().unwrap();
        let s = setup(JitterMode::Frozen);
        let summary =
            campaign::execute::<_, Tally>(&Hsm(s), 4000, 3, &dir.path().join("r.jsonl"), 2).unwrap().summary();
        // Eq. P_tot, and the same assumption on the true spiral.
        let geometric = frozen_p_fail(&s.spiral(), s.rd, s.sigma_n, s.sigma_uc, 100, 32);
        for expected in [p_tot(s.track_width, s.rd, s.sigma_n, 3), geometric] {
            let n = summary.p_fail.trials as f64;
            let sigma = (expected * (1.0 - expected) / n).sqrt();
            assert!(
                (summary.p_fail.value - expected).abs() < 3.0 * sigma,
                "{} vs {expected} (sigma {sigma})",
                summary.p_fail.value
            );
        }
    }

    #[test]
    fn an_exact_campaign_names_a_host_only_when_hosted() {
        let dir = tempfile::tempdir().unwrap();
        let (system, container) = (dir.path().join("single_scan.ssp"), dir.path().join("SingleScan.fmu"));
        std::fs::write(&system, "a system").unwrap();
        std::fs::write(&container, "its container").unwrap();
        let own = Exact::new(setup(JitterMode::Platform), system.clone(), false);
        // What campaigns wrote before a scan could be hosted, so that theirs resume.
        let before = serde_json::json!({
            "model": "exact",
            "setup": own.setup,
            "jitter": attitude::REALISATION,
            "system": "single_scan.ssp",
            "system_identity": master::identity(&system, &[]).unwrap(),
        });
        assert_eq!(own.describe().unwrap().to_string(), before.to_string());
        let hosted = Exact { host: Some(InHost { container: container.clone(), step: 0.1 }), ..own };
        let mut expected = before;
        expected["container"] = "SingleScan.fmu".into();
        expected["container_identity"] = master::identity(&container, &[]).unwrap().into();
        expected["host_step"] = 0.1.into();
        assert_eq!(hosted.describe().unwrap().to_string(), expected.to_string());
    }

    #[test]
    fn hsm_without_jitter_finds_every_receiver_inside_when_tracks_overlap() {
        let dir = tempfile::tempdir().unwrap();
        let s = campaign::execute::<_, Tally>(&Hsm(setup(JitterMode::Off)), 300, 5, &dir.path().join("r.jsonl"), 2)
            .unwrap()
            .summary();
        assert_eq!(s.p_fail.successes, 0);
        assert!(s.p_fail.trials > 290);
    }
}
