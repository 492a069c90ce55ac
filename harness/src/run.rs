//! `lisa-acq run`: a complete two-way acquisition of every arm of a system (by default the
//! three-arm constellation) on the paper's LISA defaults, with its timeline, trace and plot.
//!
//! Systems follow the naming of `studies::naming` (which also writes `systems/`): a<i> is SC i's
//! AttitudeControl, m<i><j>, c<i><j> the IfpMirror and AcquisitionCamera of its transceiver
//! facing SC j, l<i><j> the FarFieldLink of SC i's beam to SC j. An arm is a scanning mirror
//! m<i><j> (role 0) with its counterpart m<j><i>.

use crate::rd_report::Setup;
use acquisition::design_track_width;
use anyhow::{bail, Context, Result};
use master::{Algorithm, Flow, Master, System, Value, Variable};
use plotters::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::path::{Path, PathBuf};

use studies::paper::CONSTELLATION_TIME as PAPER_T_CONST;
use units::URAD;

pub struct Options {
    pub system: PathBuf,
    pub fmu_dirs: Vec<PathBuf>,
    pub sets: Vec<String>,
    pub seed: u64,
    /// Run the system exactly as its file says: no drawn positions or seeds, no designed track
    /// width.
    pub as_written: bool,
    pub sigma_n: f64,
    pub algorithm: fn() -> Box<dyn Algorithm>,
    /// Pass input derivatives where both ends of a connection take them.
    pub input_derivatives: bool,
    pub step: Option<f64>,
    pub stop: Option<f64>,
    pub trace: Option<PathBuf>,
    pub trace_interval: f64,
    pub plot: Option<PathBuf>,
    pub summary: Option<PathBuf>,
    /// Where to write the configured system as an .ssp.
    pub write_system: Option<PathBuf>,
}

/// One arm: SC i scans, SC j waits.
pub struct Arm {
    pub scanner: u8,
    pub waiter: u8,
    names: ArmNames,
    vars: ArmVariables,
}

struct ArmNames {
    scanner_mirror: String,
    waiter_mirror: String,
    link_out: String,
}

struct ArmVariables {
    receiver_camera_detected: Variable,
    receiver_camera_time: Variable,
    receiver_camera_locked: Variable,
    receiver_mirror_pointed_time: Variable,
    scanner_camera_time: Variable,
    scanner_mirror_pointed_time: Variable,
    scanner_deflect: [Variable; 2],
    scanner_scanning: Variable,
}

/// Event times of one arm's acquisition [s].
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timeline {
    pub receiver_hit: Option<f64>,
    pub receiver_pointed: Option<f64>,
    pub scanner_detects: Option<f64>,
    pub scanner_pointed: Option<f64>,
    pub established: Option<f64>,
}

pub fn arms(system: &System) -> Result<Vec<Arm>> {
    use studies::naming::{camera, link, mirror, parse_mirror, variable};
    let mut arms = Vec::new();
    for c in &system.components {
        let Some((i, j)) = parse_mirror(&c.name) else { continue };
        if system.parameter(&variable(&c.name, "role"))? != Some(Value::Integer(0)) {
            continue;
        }
        let v = |component: String, name: &str| system.variable(&variable(&component, name));
        arms.push(Arm {
            scanner: i,
            waiter: j,
            names: ArmNames { scanner_mirror: mirror(i, j), waiter_mirror: mirror(j, i), link_out: link(i, j) },
            vars: ArmVariables {
                receiver_camera_detected: v(camera(j, i), "detected")?,
                receiver_camera_time: v(camera(j, i), "detection_time")?,
                receiver_camera_locked: v(camera(j, i), "locked")?,
                receiver_mirror_pointed_time: v(mirror(j, i), "pointed_time")?,
                scanner_camera_time: v(camera(i, j), "detection_time")?,
                scanner_mirror_pointed_time: v(mirror(i, j), "pointed_time")?,
                scanner_deflect: [v(mirror(i, j), "deflect_x")?, v(mirror(i, j), "deflect_y")?],
                scanner_scanning: v(mirror(i, j), "scanning")?,
            },
        });
    }
    if arms.is_empty() {
        bail!("system '{}' has no scanning mirror m<i><j> with role 0", system.name);
    }
    Ok(arms)
}

fn real(system: &System, path: &str) -> Result<f64> {
    match system.parameter(path)? {
        Some(Value::Real(x)) => Ok(x),
        other => bail!("{path} has no Real value ({other:?})"),
    }
}

/// Draws the true directions of every arm from the pointing uncertainty, N(0, sigma_uc^2) per
/// axis, and fresh seeds for every component with a `seed` parameter.
pub fn draw(system: &mut System, arms: &[Arm], seed: u64) -> Result<()> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for arm in arms {
        let sigma = real(system, &format!("{}.sigma_uc", arm.names.scanner_mirror))?;
        let normal = Normal::new(0.0, sigma)?;
        let (i, j) = (arm.scanner, arm.waiter);
        let j_from_i = [normal.sample(&mut rng), normal.sample(&mut rng)];
        let i_from_j = [normal.sample(&mut rng), normal.sample(&mut rng)];
        use studies::naming::link;
        for (link, rx, tx) in [(link(i, j), j_from_i, i_from_j), (link(j, i), i_from_j, j_from_i)] {
            system.set(&format!("{link}.rx_dir_x"), &rx[0].to_string())?;
            system.set(&format!("{link}.rx_dir_y"), &rx[1].to_string())?;
            system.set(&format!("{link}.tx_dir_x"), &tx[0].to_string())?;
            system.set(&format!("{link}.tx_dir_y"), &tx[1].to_string())?;
        }
    }
    let mut seeds = ChaCha8Rng::seed_from_u64(seed);
    seeds.set_stream(1);
    let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
    for name in names {
        let path = format!("{name}.seed");
        if system.variable(&path).is_ok() {
            system.set(&path, &seeds.random_range(0..i32::MAX).to_string())?;
        }
    }
    Ok(())
}

/// The paper's design rule for each scanner: the track width that gives an analytical P_fail
/// of 4.55 % (Eq. P_tot, N = 3) at the scan speed's R_d, and the window gamma t_int = 1 urad.
/// Values already given with --set are kept.
fn design(system: &mut System, arms: &[Arm], sigma_n: f64, sets: &[String]) -> Result<Vec<(String, f64)>> {
    let setup = Setup::defaults()?;
    let given = |path: &str| sets.iter().any(|s| s.split('=').next() == Some(path));
    let mut chosen = Vec::new();
    for arm in arms {
        let m = &arm.names.scanner_mirror;
        let speed = real(system, &format!("{m}.scan_speed"))?;
        let rd = setup.rd(speed, 1.0 * URAD)?;
        let width = design_track_width(rd, sigma_n).context("no track width gives 4.55 %")?;
        if !given(&format!("{m}.track_width")) {
            system.set(&format!("{m}.track_width"), &width.to_string())?;
            chosen.push((format!("{m}.track_width"), width));
        }
        use studies::naming::camera;
        for camera in [camera(arm.scanner, arm.waiter), camera(arm.waiter, arm.scanner)] {
            let path = format!("{camera}.integration_time");
            if !given(&path) {
                system.set(&path, &(1.0 * URAD / speed).to_string())?;
            }
        }
    }
    Ok(chosen)
}

/// Watches a run: the spiral of each scanner and the timeline of each arm; ends the run once
/// every arm is established.
struct Recording<'a> {
    arms: &'a [Arm],
    light_time: f64,
    spirals: Vec<Vec<(f64, f64, f64)>>,
    timelines: Vec<Timeline>,
}

impl master::Observer for Recording<'_> {
    /// Reads the event outputs. The link counts as established once the receiver sees the beam
    /// the scanner sent after re-pointing, one light time after it.
    fn observe(&mut self, m: &mut Master) -> Result<Flow> {
        let t = m.time();
        for (k, arm) in self.arms.iter().enumerate() {
            let v = &arm.vars;
            if m.boolean(&v.scanner_scanning)? {
                let (x, y) = (m.real(&v.scanner_deflect[0])?, m.real(&v.scanner_deflect[1])?);
                self.spirals[k].push((t, x, y));
            }
            let tl = &mut self.timelines[k];
            let when = |x: f64| (x >= 0.0).then_some(x);
            if tl.receiver_hit.is_none() && m.boolean(&v.receiver_camera_detected)? {
                tl.receiver_hit = when(m.real(&v.receiver_camera_time)?);
            }
            tl.receiver_pointed = tl.receiver_pointed.or(when(m.real(&v.receiver_mirror_pointed_time)?));
            tl.scanner_detects = tl.scanner_detects.or(when(m.real(&v.scanner_camera_time)?));
            tl.scanner_pointed = tl.scanner_pointed.or(when(m.real(&v.scanner_mirror_pointed_time)?));
            let arrived = tl.scanner_pointed.is_some_and(|p| t >= p + self.light_time);
            if tl.established.is_none() && arrived && m.boolean(&v.receiver_camera_locked)? {
                tl.established = Some(t);
            }
        }
        let done = self.timelines.iter().all(|t| t.established.is_some());
        Ok(if done { Flow::Stop } else { Flow::Continue })
    }
}

/// What `--summary` writes: the geometry and timeline of every arm.
#[derive(serde::Serialize)]
pub struct Summary {
    pub system: String,
    pub seed: u64,
    pub light_time: f64,
    pub reorient_time: f64,
    pub arms: Vec<ArmSummary>,
}

#[derive(serde::Serialize)]
pub struct ArmSummary {
    pub scanner: u8,
    pub waiter: u8,
    /// Waiter seen from the scanner, relative to the scanner's nominal pointing [rad].
    pub receiver: [f64; 2],
    /// Scanner seen from the waiter, relative to the waiter's nominal pointing [rad].
    pub scanner_from_receiver: [f64; 2],
    pub timeline: Timeline,
}

/// Draws positions and seeds, designs the track width (both unless `as_written`), then applies
/// the `--set` overrides; returns the track widths it chose.
pub fn configure(
    system: &mut System,
    arms: &[Arm],
    seed: u64,
    as_written: bool,
    sigma_n: f64,
    sets: &[String],
) -> Result<Vec<(String, f64)>> {
    let chosen = if as_written {
        Vec::new()
    } else {
        draw(system, arms, seed)?;
        design(system, arms, sigma_n, sets)?
    };
    for s in sets {
        let (path, value) =
            s.split_once('=').with_context(|| format!("--set {s}: expected component.variable=value"))?;
        system.set(path, value)?;
    }
    Ok(chosen)
}

/// One light time of the system's arms and the mirrors' reorientation time [s].
pub fn delays(system: &System, arms: &[Arm]) -> Result<(f64, f64)> {
    let light_time = real(system, &format!("{}.distance", arms[0].names.link_out))? / far_field::SPEED_OF_LIGHT;
    let reorient_time = real(system, &format!("{}.reorient_time", arms[0].names.waiter_mirror))?;
    Ok((light_time, reorient_time))
}

/// Steps the system until every arm is established or `stop`, shown to `watchers` too; returns
/// what was recorded and the time reached.
fn acquire<'a>(
    system: &mut System,
    arms: &'a [Arm],
    algorithm: Box<dyn Algorithm>,
    step: f64,
    stop: f64,
    watchers: &mut [&mut dyn master::Observer],
) -> Result<(Recording<'a>, f64)> {
    let (light_time, _) = delays(system, arms)?;
    let mut rec = Recording {
        arms,
        light_time,
        spirals: vec![Vec::new(); arms.len()],
        timelines: vec![Timeline::default(); arms.len()],
    };
    let mut master = Master::new(system, algorithm, step)?;
    master.stop_at(stop)?;
    master.initialize()?;
    let mut observers: Vec<&mut dyn master::Observer> = vec![&mut rec];
    observers.extend(watchers.iter_mut().map(|w| &mut **w as &mut dyn master::Observer));
    master.run_until(Some(stop), &mut observers)?;
    let end = master.time();
    drop(observers);
    Ok((rec, end))
}

pub fn run(o: &Options) -> Result<Summary> {
    let mut system = System::load(&o.system, &o.fmu_dirs, &o.sets)?;
    system.input_derivatives = o.input_derivatives;
    let arms = arms(&system)?;
    let chosen = configure(&mut system, &arms, o.seed, o.as_written, o.sigma_n, &o.sets)?;
    let step =
        o.step.or(system.step_size).context("no step size: give --step or an OSP FixedStepAlgorithm annotation")?;
    let stop = o.stop.or(system.stop_time).unwrap_or(300.0);
    let (light_time, reorient_time) = delays(&system, &arms)?;
    if let Some(path) = &o.write_system {
        system.stop_time = Some(stop);
        system.write_ssp(path, step)?;
        println!("wrote {} (the system as this run configures it)", path.display());
    }

    println!(
        "system '{}' ({} components), {} step {} ms, seed {}",
        system.name,
        system.components.len(),
        (o.algorithm)().name(),
        step * 1e3,
        o.seed
    );
    for (path, width) in &chosen {
        println!(
            "  {path} = {:.3} urad (analytical P_fail 4.55 % for sigma_n {} urad)",
            width / URAD,
            o.sigma_n / URAD
        );
    }
    let seen_from = |link: &str| -> Result<[f64; 2]> {
        Ok([real(&system, &format!("{link}.rx_dir_x"))?, real(&system, &format!("{link}.rx_dir_y"))?])
    };
    let scanners_from_receivers: Vec<[f64; 2]> =
        arms.iter().map(|a| seen_from(&studies::naming::link(a.waiter, a.scanner))).collect::<Result<_>>()?;
    let receivers: Vec<[f64; 2]> = arms.iter().map(|a| seen_from(&a.names.link_out)).collect::<Result<_>>()?;

    let every = (o.trace_interval / step).round() as u64;
    let mut trace = o.trace.as_ref().map(|p| master::Trace::create(p, &system, every)).transpose()?;
    let mut progress = master::Progress::new(system.start_time, stop, step);
    let mut watchers: Vec<&mut dyn master::Observer> = vec![&mut progress];
    if let Some(t) = trace.as_mut() {
        watchers.push(t);
    }
    let (rec, end) = acquire(&mut system, &arms, (o.algorithm)(), step, stop, &mut watchers)?;

    for (k, arm) in arms.iter().enumerate() {
        print_timeline(arm, &receivers[k], &rec.timelines[k], light_time, reorient_time);
    }
    let established: Vec<f64> = rec.timelines.iter().filter_map(|t| t.established).collect();
    if established.len() == arms.len() {
        let slowest = established.iter().copied().fold(0.0, f64::max);
        println!("all {} arms established after {:.3} s", arms.len(), slowest);
    } else {
        println!("{} of {} arms established by t = {end:.3} s", established.len(), arms.len());
    }
    if let Some(path) = &o.plot {
        plot(&arms, &receivers, &rec, light_time, path)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &o.trace {
        println!("wrote {}", path.display());
    }
    let summary = Summary {
        system: system.name.clone(),
        seed: o.seed,
        light_time,
        reorient_time,
        arms: arms
            .iter()
            .enumerate()
            .map(|(k, a)| ArmSummary {
                scanner: a.scanner,
                waiter: a.waiter,
                receiver: receivers[k],
                scanner_from_receiver: scanners_from_receivers[k],
                timeline: rec.timelines[k],
            })
            .collect(),
    };
    if let Some(path) = &o.summary {
        std::fs::write(path, serde_json::to_string_pretty(&summary)?)
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(summary)
}

fn print_timeline(arm: &Arm, receiver: &[f64; 2], t: &Timeline, light_time: f64, reorient_time: f64) {
    let show = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:9.3} s"));
    println!(
        "\narm {}->{} (SC{} scans, SC{} waits): receiver at ({:.2}, {:.2}) urad, r = {:.2} urad",
        arm.scanner,
        arm.waiter,
        arm.scanner,
        arm.waiter,
        receiver[0] / URAD,
        receiver[1] / URAD,
        receiver[0].hypot(receiver[1]) / URAD
    );
    println!("  receiver hit by the scan      {}", show(t.receiver_hit));
    println!("  receiver re-pointed           {}", show(t.receiver_pointed));
    println!("  scanner detects return beam   {}", show(t.scanner_detects));
    println!("  scanner re-pointed            {}", show(t.scanner_pointed));
    println!("  link established              {}", show(t.established));
    if let (Some(detects), Some(pointed)) = (t.scanner_detects, t.receiver_pointed) {
        if detects < pointed {
            println!(
                "  (the scanner lies within the waiter's beam at its nominal pointing: it saw the waiter before the scan found the waiter)"
            );
        }
    }
    if let (Some(hit), Some(done)) = (t.receiver_hit, t.established) {
        let search = hit - light_time;
        let constant = 3.0 * light_time + 2.0 * reorient_time;
        println!(
            "  T_search {:.3} + 3 T_light {:.3} + 2 T_rd {:.3} = {:.3} s (measured {:.3} s); T_const {:.3} s, paper {PAPER_T_CONST} s",
            search,
            3.0 * light_time,
            2.0 * reorient_time,
            search + constant,
            done,
            constant
        );
    }
}

fn plot(arms: &[Arm], receivers: &[[f64; 2]], rec: &Recording, light_time: f64, path: &Path) -> Result<()> {
    let width = 520 * arms.len() as u32;
    crate::plot::svg(path, (width, 560), |root| {
        let panels = root.split_evenly((1, arms.len()));
        for (k, (arm, panel)) in arms.iter().zip(panels.iter()).enumerate() {
            let points: Vec<(f64, f64)> = rec.spirals[k].iter().map(|&(_, x, y)| (x / URAD, y / URAD)).collect();
            let extent = points
                .iter()
                .map(|(x, y)| x.abs().max(y.abs()))
                .chain([receivers[k][0].abs() / URAD + 3.0, receivers[k][1].abs() / URAD + 3.0])
                .fold(5.0, f64::max);
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("arm {}->{}: scan of SC{}", arm.scanner, arm.waiter, arm.scanner), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(-extent..extent, -extent..extent)?;
            chart.configure_mesh().x_desc("deflection x [urad]").y_desc("deflection y [urad]").draw()?;
            // One line per scan: a new scan starts where the radius falls back to the centre.
            let mut scans: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for (i, &p) in points.iter().enumerate() {
                let r = |q: (f64, f64)| q.0.hypot(q.1);
                if i > 0 && r(p) < 0.5 * r(points[i - 1]) {
                    scans.push(Vec::new());
                }
                scans.last_mut().expect("one scan").push(p);
            }
            let grey = RGBColor(120, 120, 120);
            for (n, scan) in scans.into_iter().enumerate() {
                let series = chart.draw_series(LineSeries::new(scan, grey.stroke_width(1)))?;
                if n == 0 {
                    series.label("scan path").legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
                }
            }
            let r = (receivers[k][0] / URAD, receivers[k][1] / URAD);
            chart
                .draw_series(std::iter::once(Circle::new(r, 6, RGBColor(200, 30, 30).filled())))?
                .label("receiver (true)")
                .legend(|(x, y)| Circle::new((x + 10, y), 5, RGBColor(200, 30, 30).filled()));
            // Where the scan was when it emitted the light that the receiver detected.
            if let Some(hit) = rec.timelines[k].receiver_hit {
                let emitted = hit - light_time;
                if let Some(&(_, x, y)) =
                    rec.spirals[k].iter().min_by(|a, b| (a.0 - emitted).abs().total_cmp(&(b.0 - emitted).abs()))
                {
                    chart
                        .draw_series(std::iter::once(Cross::new(
                            (x / URAD, y / URAD),
                            8,
                            RGBColor(30, 60, 200).stroke_width(3),
                        )))?
                        .label("scan position when the detected light left")
                        .legend(|(x, y)| Cross::new((x + 10, y), 5, RGBColor(30, 60, 200).stroke_width(2)));
                }
            }
            chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
        }
        Ok(())
    })
}

/// For the runs of a full-sequence campaign in which every arm was established, the time the
/// last one was.
pub fn established_times(records: &[Vec<Timeline>]) -> Vec<f64> {
    records
        .iter()
        .filter_map(|arms| arms.iter().map(|t| t.established).collect::<Option<Vec<f64>>>())
        .map(|t| t.into_iter().fold(0.0, f64::max))
        .collect()
}

/// How the master couples the FMUs of a campaign: its algorithm and whether it passes input
/// derivatives. The default, Jacobi with held inputs, is what libcosim, Ecos and fmpy do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Coupling {
    pub gauss_seidel: bool,
    pub input_derivatives: bool,
}

impl Coupling {
    /// Every combination, the default first.
    pub const ALL: [Coupling; 4] = [
        Coupling { gauss_seidel: false, input_derivatives: false },
        Coupling { gauss_seidel: true, input_derivatives: false },
        Coupling { gauss_seidel: false, input_derivatives: true },
        Coupling { gauss_seidel: true, input_derivatives: true },
    ];

    pub fn algorithm(self) -> Box<dyn Algorithm> {
        if self.gauss_seidel {
            master::GaussSeidel::boxed()
        } else {
            master::Jacobi::boxed()
        }
    }

    /// For reports: "Jacobi", "Gauss-Seidel + derivatives".
    pub fn name(self) -> String {
        let algorithm = if self.gauss_seidel { "Gauss-Seidel" } else { "Jacobi" };
        if self.input_derivatives {
            format!("{algorithm} + derivatives")
        } else {
            algorithm.to_string()
        }
    }

    /// For file names: "jacobi", "gs-d".
    pub fn tag(self) -> String {
        format!("{}{}", if self.gauss_seidel { "gs" } else { "jacobi" }, if self.input_derivatives { "-d" } else { "" })
    }

    /// Adds what differs from the default to a campaign's description, so that campaigns with
    /// the default coupling still resume from results written before it could be chosen.
    pub fn describe_into(self, d: &mut serde_json::Value) {
        if self.gauss_seidel {
            d["algorithm"] = "gauss-seidel".into();
        }
        if self.input_derivatives {
            d["input_derivatives"] = true.into();
        }
    }

    /// Prepares `system` for a run: derivatives passed or not.
    pub fn apply(self, system: &mut System) {
        system.input_derivatives = self.input_derivatives;
    }
}

/// Full-sequence Monte Carlo: each run draws the geometry and every seed from its own seed and
/// acquires every arm of the system, instances reused with fmi2Reset.
pub struct FullSequence {
    pub system: PathBuf,
    pub fmu_dirs: Vec<PathBuf>,
    pub sigma_n: f64,
    /// Communication step [s] other than the file's.
    pub step: Option<f64>,
    pub coupling: Coupling,
}

pub struct SequenceWorker {
    system: System,
    arms: Vec<Arm>,
    fresh: bool,
}

impl campaign::Experiment for FullSequence {
    type Worker = SequenceWorker;
    type Record = Vec<Timeline>;

    fn describe(&self) -> serde_json::Value {
        let mut d = serde_json::json!({
            "model": "full-sequence",
            "system": self.system.file_name().map(|f| f.to_string_lossy().to_string()),
            "sigma_n": self.sigma_n,
        });
        // Named only when not the defaults, so that earlier results still resume.
        if let Some(step) = self.step {
            d["step"] = step.into();
        }
        self.coupling.describe_into(&mut d);
        d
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

    fn worker(&self) -> Result<SequenceWorker> {
        let system = System::load(&self.system, &self.fmu_dirs, &[])?;
        let arms = arms(&system)?;
        Ok(SequenceWorker { system, arms, fresh: true })
    }

    fn run(&self, w: &mut SequenceWorker, seed: u64) -> Result<Vec<Timeline>> {
        if !w.fresh {
            w.system.reset()?;
        }
        w.fresh = false;
        configure(&mut w.system, &w.arms, seed, false, self.sigma_n, &[])?;
        let step = self.step.or(w.system.step_size).context("the system file gives no step size")?;
        let stop = w.system.stop_time.unwrap_or(300.0);
        self.coupling.apply(&mut w.system);
        let (rec, _) = acquire(&mut w.system, &w.arms, self.coupling.algorithm(), step, stop, &mut [])?;
        Ok(rec.timelines)
    }
}
