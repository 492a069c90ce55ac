//! The acquisition of every arm of a system (the arm, the constellation): the arms found by
//! the naming of [`crate::naming`] (an arm is a scanning mirror `m<i><j>`, role 0, with its
//! counterpart `m<j><i>`), their configuration (drawn true directions and seeds, the design track
//! width), the run with its timeline, and the full-sequence Monte Carlo campaign.

use crate::error::{Error, Result, fail};
use crate::hosting::{Hosted, InHost};
use crate::radius::Sensor;
pub use acquisition_timeline::Timeline;
use acquisition_timeline::{Watch, light_time, scanners};
use master::Coupling;
use master::{Algorithm, Flow, Master, Setting, System, Value, Variable};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::path::PathBuf;
use units::URAD;

/// One arm: SC i scans, SC j waits.
pub struct Arm {
    /// The scanning spacecraft i.
    pub scanner: u8,
    /// The waiting spacecraft j.
    pub waiter: u8,
    /// Its components' names.
    pub names: ArmNames,
    vars: ArmVariables,
}

/// The components of an arm that its configuration addresses by name.
pub struct ArmNames {
    /// SC i's scanning IfpMirror `m<i><j>`.
    pub scanner_mirror: String,
    /// SC j's waiting IfpMirror `m<j><i>`.
    pub waiter_mirror: String,
    /// The FarFieldLink `l<i><j>` of SC i's beam to SC j.
    pub link_out: String,
}

struct ArmVariables {
    timeline: Watch,
    scanner_deflect: [Variable; 2],
    scanner_scanning: Variable,
    receiver_power: Variable,
    receiver_snr: Variable,
    scanner_power: Variable,
    scanner_snr: Variable,
}

/// What the two cameras of an arm see at one communication point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// The communication point [s].
    pub time: f64,
    /// Power on the receiver's acquisition sensor, from the scanner's beam [W].
    pub receiver_power: f64,
    /// SNR of the receiver camera's last window.
    pub receiver_snr: f64,
    /// Power on the scanner's acquisition sensor, from the receiver's beam [W].
    pub scanner_power: f64,
    /// SNR of the scanner camera's last window.
    pub scanner_snr: f64,
}

/// The arms of a system: every scanning mirror `m<i><j>` (role 0) with its counterpart.
pub fn arms(system: &System) -> Result<Vec<Arm>> {
    use crate::naming::{camera, link, mirror, variable};
    let mut arms = Vec::new();
    for (i, j) in scanners(system)? {
        let v = |component: String, name: &str| system.variable(&variable(&component, name));
        arms.push(Arm {
            scanner: i,
            waiter: j,
            names: ArmNames { scanner_mirror: mirror(i, j), waiter_mirror: mirror(j, i), link_out: link(i, j) },
            vars: ArmVariables {
                timeline: Watch::of(system, i, j)?,
                scanner_deflect: [v(mirror(i, j), "deflect_x")?, v(mirror(i, j), "deflect_y")?],
                scanner_scanning: v(mirror(i, j), "scanning")?,
                receiver_power: v(link(i, j), "sensor_power")?,
                receiver_snr: v(camera(j, i), "snr")?,
                scanner_power: v(link(j, i), "sensor_power")?,
                scanner_snr: v(camera(i, j), "snr")?,
            },
        });
    }
    if arms.is_empty() {
        fail!(Study, "system '{}' has no scanning mirror m<i><j> with role 0", system.name);
    }
    Ok(arms)
}

/// The Real value a system gives the variable `component.variable`.
pub fn real(system: &System, path: &str) -> Result<f64> {
    match system.parameter(path)? {
        Some(Value::Real(x)) => Ok(x),
        other => fail!(Study, "{path} has no Real value ({other:?})"),
    }
}

/// Draws the true directions of every arm from the pointing uncertainty, N(0, sigma_uc^2) per
/// axis, and fresh seeds for every component with a `seed` parameter.
pub fn draw(system: &mut System, arms: &[Arm], seed: u64) -> Result<()> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for arm in arms {
        let sigma = real(system, &format!("{}.sigma_uc", arm.names.scanner_mirror))?;
        let normal = Normal::new(0.0, sigma)
            .map_err(|e| Error::Model(format!("sigma_uc of {}: {e}", arm.names.scanner_mirror)))?;
        let (i, j) = (arm.scanner, arm.waiter);
        let j_from_i = [normal.sample(&mut rng), normal.sample(&mut rng)];
        let i_from_j = [normal.sample(&mut rng), normal.sample(&mut rng)];
        use crate::naming::link;
        for (link, rx, tx) in [(link(i, j), j_from_i, i_from_j), (link(j, i), i_from_j, j_from_i)] {
            system.set(&format!("{link}.rx_dir_x"), rx[0])?;
            system.set(&format!("{link}.rx_dir_y"), rx[1])?;
            system.set(&format!("{link}.tx_dir_x"), tx[0])?;
            system.set(&format!("{link}.tx_dir_y"), tx[1])?;
        }
    }
    let mut seeds = ChaCha8Rng::seed_from_u64(seed);
    seeds.set_stream(1);
    let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
    for name in names {
        let path = format!("{name}.seed");
        if system.variable(&path).is_ok() {
            system.set(&path, seeds.random_range(0..i32::MAX))?;
        }
    }
    Ok(())
}

/// The paper's design rule for each scanner: the track width that gives an analytical P_fail
/// of 4.55 % (Eq. P_tot, N = 3) at the scan speed's R_d, and the window gamma t_int = 1 urad.
/// Values already given with --set are kept.
fn design(system: &mut System, arms: &[Arm], sigma_n: f64, settings: &[Setting]) -> Result<Vec<(String, f64)>> {
    let setup = Sensor::defaults()?;
    let given = |path: &str| settings.iter().any(|s| s.path() == path);
    let mut chosen = Vec::new();
    for arm in arms {
        let m = &arm.names.scanner_mirror;
        let speed = real(system, &format!("{m}.scan_speed"))?;
        let rd = setup.rd(speed, 1.0 * URAD)?;
        let width = crate::design::designed_track_width(rd, sigma_n)?;
        if !given(&format!("{m}.track_width")) {
            system.set(&format!("{m}.track_width"), width)?;
            chosen.push((format!("{m}.track_width"), width));
        }
        use crate::naming::camera;
        for camera in [camera(arm.scanner, arm.waiter), camera(arm.waiter, arm.scanner)] {
            let path = format!("{camera}.integration_time");
            if !given(&path) {
                system.set(&path, 1.0 * URAD / speed)?;
            }
        }
    }
    Ok(chosen)
}

/// Watches a run: the spiral of each scanner and the timeline of each arm; ends the run once
/// every arm is established.
pub struct Recording<'a> {
    arms: &'a [Arm],
    light_time: f64,
    /// Per arm, the scanner's deflection (t, x, y) [s, rad, rad] while it scans.
    pub spirals: Vec<Vec<(f64, f64, f64)>>,
    /// Per arm, its timeline.
    pub timelines: Vec<Timeline>,
    /// Per arm, what its cameras saw at every communication point, when asked for.
    pub light: Option<Vec<Vec<Light>>>,
}

impl master::Observer for Recording<'_> {
    /// Reads the event outputs ([`Timeline::observe`]).
    fn observe(&mut self, m: &mut master::Observed) -> master::Result<Flow> {
        let t = m.time();
        for (k, arm) in self.arms.iter().enumerate() {
            let v = &arm.vars;
            if let Some(light) = &mut self.light {
                light[k].push(Light {
                    time: t,
                    receiver_power: m.real(&v.receiver_power)?,
                    receiver_snr: m.real(&v.receiver_snr)?,
                    scanner_power: m.real(&v.scanner_power)?,
                    scanner_snr: m.real(&v.scanner_snr)?,
                });
            }
            if m.boolean(&v.scanner_scanning)? {
                let (x, y) = (m.real(&v.scanner_deflect[0])?, m.real(&v.scanner_deflect[1])?);
                self.spirals[k].push((t, x, y));
            }
            self.timelines[k].observe(&v.timeline, m, self.light_time)?;
        }
        let done = self.timelines.iter().all(|t| t.established.is_some());
        Ok(if done { Flow::Stop } else { Flow::Continue })
    }
}

/// Draws positions and seeds, designs the track width (both unless `as_written`), then applies
/// the `--set` overrides; returns the track widths it chose.
pub fn configure(
    system: &mut System,
    arms: &[Arm],
    seed: u64,
    as_written: bool,
    sigma_n: f64,
    settings: &[Setting],
) -> Result<Vec<(String, f64)>> {
    let chosen = if as_written {
        Vec::new()
    } else {
        draw(system, arms, seed)?;
        design(system, arms, sigma_n, settings)?
    };
    for s in settings {
        system.set(&s.path(), s.value.clone())?;
    }
    Ok(chosen)
}

/// One light time of the system's arms and the mirrors' reorientation time [s].
pub fn delays(system: &System, arms: &[Arm]) -> Result<(f64, f64)> {
    let light_time = light_time(system, &arms[0].names.link_out)?;
    let reorient_time = real(system, &format!("{}.reorient_time", arms[0].names.waiter_mirror))?;
    Ok((light_time, reorient_time))
}

/// Steps the system until every arm is established or `stop`, shown to `watchers` too; returns
/// what was recorded (with what the cameras saw when `record_light`) and the time reached.
pub fn acquire<'a>(
    system: &mut System,
    arms: &'a [Arm],
    algorithm: Box<dyn Algorithm>,
    step: f64,
    stop: f64,
    record_light: bool,
    watchers: &mut [&mut dyn master::Observer],
) -> Result<(Recording<'a>, f64)> {
    let (light_time, _) = delays(system, arms)?;
    let mut rec = Recording {
        arms,
        light_time,
        spirals: vec![Vec::new(); arms.len()],
        timelines: vec![Timeline::default(); arms.len()],
        light: record_light.then(|| vec![Vec::new(); arms.len()]),
    };
    let mut master = Master::new(system, algorithm, step)?;
    master.stop_at(stop)?;
    master.initialize()?;
    let mut observers: Vec<&mut dyn master::Observer> = vec![&mut rec];
    observers.extend(watchers.iter_mut().map(|w| &mut **w as &mut dyn master::Observer));
    master.run_until(Some(stop), &mut observers)?;
    master.terminate()?;
    let end = master.time();
    drop(observers);
    Ok((rec, end))
}

/// What a full-sequence campaign keeps: per run, whether every arm was established, and the time
/// the last one was, summed (and squared) in whole nanoseconds, exact in any order.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EstablishedTimes {
    /// The runs.
    pub runs: u64,
    /// Those in which every arm was established.
    pub established: u64,
    sum_ns: i128,
    sum_sq_ns: i128,
}

impl campaign::Fold<Vec<Timeline>> for EstablishedTimes {
    fn add(&mut self, _run: u64, arms: &Vec<Timeline>) {
        self.runs += 1;
        if let Some(last) = arms.iter().map(|t| t.established).try_fold(0.0, |a, e| Some(f64::max(a, e?))) {
            let ns = (last * 1e9).round() as i128;
            self.established += 1;
            self.sum_ns += ns;
            self.sum_sq_ns += ns * ns;
        }
    }
}

impl EstablishedTimes {
    /// The mean time of the last arm over the established runs [s].
    pub fn mean(&self) -> f64 {
        self.sum_ns as f64 / 1e9 / self.established.max(1) as f64
    }

    /// The standard error of that mean [s].
    pub fn standard_error(&self) -> f64 {
        let n = self.established as i128;
        // n sum(t^2) - (sum t)^2 = n (n - 1) s^2, exact in integers.
        let spread = (n * self.sum_sq_ns - self.sum_ns * self.sum_ns).max(0) as f64;
        let variance = spread / (n * (n - 1)).max(1) as f64;
        variance.sqrt() / 1e9 / (n.max(1) as f64).sqrt()
    }
}

/// Full-sequence Monte Carlo: each run draws the geometry and every seed from its own seed and
/// acquires every arm of the system, instances reused with fmi2Reset.
pub struct FullSequence {
    /// The system file.
    pub system: PathBuf,
    /// Where FMUs the system names but does not hold are taken from.
    pub fmu_dirs: Vec<PathBuf>,
    /// The jitter sigma_n the track widths are designed for [rad].
    pub sigma_n: f64,
    /// Communication step [s] other than the file's.
    pub step: Option<f64>,
    /// How the master couples the FMUs.
    pub coupling: Coupling,
    /// Run the system as its container in a host that steps at its own step, instead of
    /// stepping the system itself.
    pub host: Option<InHost>,
}

/// A loaded system and its arms, reset between runs; with a host, the system is only configured
/// and its container is run, with the arms' variables found in it.
pub struct SequenceWorker {
    system: System,
    arms: Vec<Arm>,
    fresh: bool,
    hosted: Option<(Hosted, Vec<Arm>)>,
}

impl Arm {
    /// The same arm with its variables those of the container `h` of `inner`, whose variable
    /// `<component>.<variable>` stands for each of the inner system's, and its components named
    /// as the container's component addresses them.
    fn within(&self, inner: &System, h: &Hosted) -> Result<Arm> {
        let mapped = |v: &Variable| h.variable(inner, v);
        let v = &self.vars;
        let named = |n: &str| h.named(n);
        Ok(Arm {
            scanner: self.scanner,
            waiter: self.waiter,
            names: ArmNames {
                scanner_mirror: named(&self.names.scanner_mirror),
                waiter_mirror: named(&self.names.waiter_mirror),
                link_out: named(&self.names.link_out),
            },
            vars: ArmVariables {
                timeline: v.timeline.map(mapped)?,
                scanner_deflect: [mapped(&v.scanner_deflect[0])?, mapped(&v.scanner_deflect[1])?],
                scanner_scanning: mapped(&v.scanner_scanning)?,
                receiver_power: mapped(&v.receiver_power)?,
                receiver_snr: mapped(&v.receiver_snr)?,
                scanner_power: mapped(&v.scanner_power)?,
                scanner_snr: mapped(&v.scanner_snr)?,
            },
        })
    }
}

impl campaign::Experiment for FullSequence {
    type Error = Error;
    type Worker = SequenceWorker;
    type Record = Vec<Timeline>;

    fn describe(&self) -> Result<serde_json::Value> {
        let mut d = serde_json::json!({
            "model": "full-sequence",
            "system": self.system.file_name().map(|f| f.to_string_lossy().to_string()),
            "system_identity": master::identity(&self.system, &self.fmu_dirs)?,
            "sigma_n": self.sigma_n,
            "jitter": attitude::REALISATION,
        });
        // Named only when not the defaults, so that earlier results still resume.
        if let Some(step) = self.step {
            d["step"] = step.into();
        }
        if let Some(host) = &self.host {
            host.describe(&mut d)?;
        }
        crate::single_scan::describe_coupling(self.coupling, &mut d);
        Ok(d)
    }

    fn check(&self, _seed: u64, record: &Vec<Timeline>) -> Result<(), String> {
        let times = record
            .iter()
            .flat_map(|t| [t.receiver_hit, t.receiver_pointed, t.scanner_detects, t.scanner_pointed, t.established]);
        if record.is_empty() {
            return Err("no arm recorded".to_string());
        }
        match times.flatten().find(|t| !(t.is_finite() && *t >= 0.0)) {
            Some(t) => Err(format!("time {t} s is not a finite time after the start")),
            None => Ok(()),
        }
    }

    fn system(&self) -> Option<&std::path::Path> {
        Some(&self.system)
    }

    fn worker(&self) -> Result<SequenceWorker> {
        let system = System::load(&self.system, &self.fmu_dirs, &[], master::Conformance::default())?;
        let arms = arms(&system)?;
        let hosted = match &self.host {
            None => None,
            Some(host) => {
                let h = Hosted::load(host, &system, self.step, self.coupling)?;
                let arms = arms.iter().map(|a| a.within(&system, &h)).collect::<Result<_>>()?;
                Some((h, arms))
            }
        };
        Ok(SequenceWorker { system, arms, fresh: true, hosted })
    }

    fn run(&self, w: &mut SequenceWorker, seed: u64) -> Result<Vec<Timeline>> {
        if !w.fresh {
            w.system.reset()?;
        }
        w.fresh = false;
        configure(&mut w.system, &w.arms, seed, false, self.sigma_n, &[])?;
        let step = match self.step {
            Some(step) => step,
            None => {
                let step =
                    w.system.step_size.ok_or_else(|| Error::Study("the system file gives no step size".into()))?;
                master::step_ns(step, master::StepSource::File(&self.system))?;
                step
            }
        };
        let stop = w.system.stop_time.unwrap_or(300.0);
        if let Some((h, arms)) = &mut w.hosted {
            h.configure(&w.system)?;
            let (rec, _) = acquire(&mut h.system, arms, master::Jacobi::boxed(), h.step, stop, false, &mut [])?;
            h.system.reset()?;
            return Ok(rec.timelines);
        }
        self.coupling.apply(&mut w.system);
        let (rec, _) = acquire(&mut w.system, &w.arms, self.coupling.algorithm(), step, stop, false, &mut [])?;
        Ok(rec.timelines)
    }
}
