//! A complete two-way acquisition of every arm of a system, as `lisa-acq run` does it: the system
//! configured on the paper's LISA defaults (drawn positions and seeds, the designed track width),
//! stepped until every arm is established, with each arm's timeline, the scan path and what the
//! cameras saw, and the figure of it.
//!
//! Systems follow the naming of [`crate::naming`]: `a<i>` is SC i's AttitudeControl, `m<i><j>`,
//! `c<i><j>` the IfpMirror and AcquisitionCamera of its transceiver facing SC j, `l<i><j>` the
//! FarFieldLink of SC i's beam to SC j. An arm is a scanning mirror `m<i><j>` (role 0) with its
//! counterpart `m<j><i>`.

use crate::error::{Error, Result};
use crate::sequence::{Arm, Light, Timeline, acquire, arms, configure, delays, real};
use master::Coupling;
use master::{Setting, System};
use plotters::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use units::URAD;

/// What to run.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The system file (`.ssp` or `.ssd`).
    pub system: PathBuf,
    /// Where FMUs the system names but does not hold are taken from.
    pub fmu_dirs: Vec<PathBuf>,
    /// Values for parameters, applied last.
    pub settings: Vec<Setting>,
    /// The seed the positions and the components' seeds are drawn from.
    pub seed: u64,
    /// Run the system exactly as its file says: no drawn positions or seeds, no designed track
    /// width.
    pub as_written: bool,
    /// The sigma_n the track width is designed for [rad].
    pub sigma_n: f64,
    /// The master's algorithm and whether it passes input derivatives.
    pub coupling: Coupling,
    /// Communication step [s]; `None`: the system's.
    pub step: Option<f64>,
    /// Stop time [s]; `None`: the system's, or 300 s.
    pub stop: Option<f64>,
    /// How strictly the FMUs' descriptions are held to the standard.
    pub conformance: master::Conformance,
}

/// A system loaded and configured, not yet run.
pub struct Prepared {
    /// The system.
    pub system: System,
    /// Its arms.
    pub arms: Vec<Arm>,
    /// The track widths the design chose: (parameter, D_t [rad]).
    pub chosen: Vec<(String, f64)>,
    /// Communication step [s].
    pub step: f64,
    /// Stop time [s].
    pub stop: f64,
    /// One light time [s].
    pub light_time: f64,
    /// The mirrors' re-pointing time T_rd [s].
    pub reorient_time: f64,
    coupling: Coupling,
    seed: u64,
}

/// What `lisa-acq run --summary` writes: the geometry and timeline of every arm.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The system's name.
    pub system: String,
    /// The seed.
    pub seed: u64,
    /// One light time [s].
    pub light_time: f64,
    /// T_rd [s].
    pub reorient_time: f64,
    /// Per arm.
    pub arms: Vec<ArmSummary>,
    /// Every parameter bound in the system as the run configured it (the file's, the drawn
    /// directions and seeds, the designed track widths, `--set`), by `component.variable`: what
    /// another master, or the system's container, is given to run the same acquisition.
    pub parameters: std::collections::BTreeMap<String, serde_json::Value>,
}

/// One arm of a [`Summary`].
#[derive(Debug, Clone, Serialize)]
pub struct ArmSummary {
    /// The scanning spacecraft.
    pub scanner: u8,
    /// The waiting one.
    pub waiter: u8,
    /// Waiter seen from the scanner, relative to the scanner's nominal pointing [rad].
    pub receiver: [f64; 2],
    /// Scanner seen from the waiter, relative to the waiter's nominal pointing [rad].
    pub scanner_from_receiver: [f64; 2],
    /// Its events.
    pub timeline: Timeline,
}

/// A finished run.
pub struct Acquisition {
    /// The geometry and the timelines.
    pub summary: Summary,
    /// The arms.
    pub arms: Vec<Arm>,
    /// Per arm, the scanner's deflection (t, x, y) [s, rad, rad] while it scans.
    pub spirals: Vec<Vec<(f64, f64, f64)>>,
    /// Per arm, what its cameras saw at every communication point.
    pub light: Vec<Vec<Light>>,
    /// Per arm, the SNR threshold of the waiter's camera.
    pub thresholds: Vec<f64>,
    /// The time the run reached [s].
    pub end: f64,
}

impl Prepared {
    /// Loads and configures `s.system`.
    pub fn new(s: &Setup) -> Result<Prepared> {
        // The step given is refused before any FMU is loaded, the file's once it is read.
        if let Some(step) = s.step {
            master::step_ns(step, master::StepSource::Given)?;
        }
        let mut system = System::load(&s.system, &s.fmu_dirs, &s.settings, s.conformance)?;
        s.coupling.apply(&mut system);
        let arms = arms(&system)?;
        let chosen = configure(&mut system, &arms, s.seed, s.as_written, s.sigma_n, &s.settings)?;
        let step = match s.step {
            Some(step) => step,
            None => {
                let step = system.step_size.ok_or_else(|| {
                    Error::Study("no step size: give --step or an OSP FixedStepAlgorithm annotation".into())
                })?;
                master::step_ns(step, master::StepSource::File(&s.system))?;
                step
            }
        };
        let stop = s.stop.or(system.stop_time).unwrap_or(300.0);
        let (light_time, reorient_time) = delays(&system, &arms)?;
        Ok(Prepared { system, arms, chosen, step, stop, light_time, reorient_time, coupling: s.coupling, seed: s.seed })
    }

    /// Writes the system as configured, with its step and stop time, as an `.ssp`.
    pub fn write_ssp(&mut self, path: &Path) -> Result<()> {
        self.system.stop_time = Some(self.stop);
        Ok(self.system.write_ssp(path, self.step)?)
    }

    /// Runs until every arm is established or the stop time, the progress shown on a terminal;
    /// with `trace`, every `interval` seconds of every output go to a CSV file.
    pub fn run(mut self, trace: Option<(&Path, f64)>) -> Result<Acquisition> {
        let system = &mut self.system;
        let seen_from = |link: &str| -> Result<[f64; 2]> {
            Ok([real(system, &format!("{link}.rx_dir_x"))?, real(system, &format!("{link}.rx_dir_y"))?])
        };
        let scanners_from_receivers: Vec<[f64; 2]> =
            self.arms.iter().map(|a| seen_from(&crate::naming::link(a.waiter, a.scanner))).collect::<Result<_>>()?;
        let receivers: Vec<[f64; 2]> = self.arms.iter().map(|a| seen_from(&a.names.link_out)).collect::<Result<_>>()?;
        let thresholds = self
            .arms
            .iter()
            .map(|a| real(system, &format!("{}.snr_threshold", crate::naming::camera(a.waiter, a.scanner))))
            .collect::<Result<Vec<f64>>>()?;

        let step = self.step;
        let mut trace = trace
            .map(|(p, interval)| master::Trace::create(p, system, (interval / step).round() as u64))
            .transpose()?;
        let mut progress = master::Progress::new(system.start_time, self.stop, step);
        let mut watchers: Vec<&mut dyn master::Observer> = vec![&mut progress];
        if let Some(t) = trace.as_mut() {
            watchers.push(t);
        }
        let (rec, end) = acquire(system, &self.arms, self.coupling.algorithm(), step, self.stop, true, &mut watchers)?;
        drop(watchers);
        let (spirals, timelines, light) = (rec.spirals, rec.timelines, rec.light.unwrap_or_default());
        let summary = Summary {
            parameters: bound(system),
            system: system.name.clone(),
            seed: self.seed,
            light_time: self.light_time,
            reorient_time: self.reorient_time,
            arms: self
                .arms
                .iter()
                .enumerate()
                .map(|(k, a)| ArmSummary {
                    scanner: a.scanner,
                    waiter: a.waiter,
                    receiver: receivers[k],
                    scanner_from_receiver: scanners_from_receivers[k],
                    timeline: timelines[k],
                })
                .collect(),
        };
        Ok(Acquisition { summary, arms: self.arms, spirals, light, thresholds, end })
    }
}

/// Every scalar parameter bound in `system`, by `component.variable`, as JSON.
fn bound(system: &System) -> std::collections::BTreeMap<String, serde_json::Value> {
    use master::Value as V;
    let mut bound = std::collections::BTreeMap::new();
    for c in &system.components {
        for (v, value) in &c.parameters {
            let json = match value {
                V::Boolean(b) => serde_json::Value::from(*b),
                V::String(s) => serde_json::Value::from(s.as_str()),
                V::Real(x) => serde_json::Value::from(*x),
                V::Float32(x) => serde_json::Value::from(f64::from(*x)),
                integer => match integer.integer().and_then(|i| i64::try_from(i).ok()) {
                    Some(i) => serde_json::Value::from(i),
                    None => continue,
                },
            };
            bound.insert(system.name_of(v), json);
        }
    }
    bound
}

impl Acquisition {
    /// The time the last arm was established, if every arm was [s].
    pub fn established(&self) -> Option<f64> {
        self.summary.arms.iter().map(|a| a.timeline.established).try_fold(0.0, |t, e| Some(f64::max(t, e?)))
    }
}

impl Acquisition {
    /// The run's figure: per arm, the scan with the receiver and where the detected light left
    /// (top), then the power on both acquisition sensors and their cameras' SNR against time with
    /// the timeline's events (below).
    pub fn svg(&self, path: &Path) -> Result<()> {
        let a = self;
        let (arms, spirals, light, thresholds, light_time) =
            (&a.arms, &a.spirals, &a.light, &a.thresholds, a.summary.light_time);
        let receivers: Vec<[f64; 2]> = a.summary.arms.iter().map(|a| a.receiver).collect();
        let timelines: Vec<Timeline> = a.summary.arms.iter().map(|a| a.timeline).collect();
        let width = 520 * arms.len() as u32;
        crate::plot::svg(path, (width, 560 + 2 * 240), |root| {
            let (top, bottom) = root.split_vertically(560);
            let (power_row, snr_row) = bottom.split_vertically(240);
            let (powers, snrs) = (power_row.split_evenly((1, arms.len())), snr_row.split_evenly((1, arms.len())));
            for (k, light) in light.iter().enumerate() {
                timeline_charts(&powers[k], &snrs[k], light, &timelines[k], thresholds[k])?;
            }
            let panels = top.split_evenly((1, arms.len()));
            for (k, (arm, panel)) in arms.iter().zip(panels.iter()).enumerate() {
                let points: Vec<(f64, f64)> = spirals[k].iter().map(|&(_, x, y)| (x / URAD, y / URAD)).collect();
                let extent = points
                    .iter()
                    .map(|(x, y)| x.abs().max(y.abs()))
                    .chain([receivers[k][0].abs() / URAD + 3.0, receivers[k][1].abs() / URAD + 3.0])
                    .fold(5.0, f64::max);
                let mut chart = crate::plot::chart(
                    panel,
                    &format!("arm {}->{}: scan of SC{}", arm.scanner, arm.waiter, arm.scanner),
                )
                .build_cartesian_2d(-extent..extent, -extent..extent)?;
                crate::plot::axes(
                    &mut chart,
                    ("deflection x [urad]", crate::plot::plain),
                    ("deflection y [urad]", crate::plot::plain),
                )?;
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
                        series
                            .label("scan path")
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
                    }
                }
                let r = (receivers[k][0] / URAD, receivers[k][1] / URAD);
                chart
                    .draw_series(std::iter::once(Circle::new(r, 6, RGBColor(200, 30, 30).filled())))?
                    .label("receiver (true)")
                    .legend(|(x, y)| Circle::new((x + 10, y), 5, RGBColor(200, 30, 30).filled()));
                // Where the scan was when it emitted the light that the receiver detected.
                if let Some(hit) = timelines[k].receiver_hit {
                    let emitted = hit - light_time;
                    if let Some(&(_, x, y)) =
                        spirals[k].iter().min_by(|a, b| (a.0 - emitted).abs().total_cmp(&(b.0 - emitted).abs()))
                    {
                        chart
                            .draw_series(std::iter::once(Cross::new(
                                (x / URAD, y / URAD),
                                8,
                                RGBColor(30, 60, 200).stroke_width(3),
                            )))?
                            .label("scan when the detected light left")
                            .legend(|(x, y)| Cross::new((x + 10, y), 5, RGBColor(30, 60, 200).stroke_width(2)));
                    }
                }
                // The spiral is a disc: the square's corners stay free.
                crate::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
            Ok(())
        })
    }
}

/// At most this many points per trace: enough for the eye, few enough for an SVG of minutes.
const TRACE_POINTS: usize = 2000;

/// Keeps, of every run of consecutive samples, the largest value: a pass lasting one sample is
/// still drawn.
fn peaks(samples: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let bin = samples.len().div_ceil(TRACE_POINTS).max(1);
    samples.chunks(bin).filter_map(|c| c.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1))).collect()
}

/// Sensor power [pW] and SNR of both cameras of one arm against time, log scales, with the SNR
/// threshold and the timeline's events.
fn timeline_charts<'a>(
    power_area: &DrawingArea<SVGBackend<'a>, plotters::coord::Shift>,
    snr_area: &DrawingArea<SVGBackend<'a>, plotters::coord::Shift>,
    light: &[Light],
    t: &Timeline,
    threshold: f64,
) -> crate::plot::DrawResult {
    let end = light.last().map_or(1.0, |l| l.time).max(1.0);
    let (red, blue) = (RGBColor(200, 30, 30), RGBColor(30, 60, 200));
    let events = [
        (t.receiver_hit, "receiver hit"),
        (t.receiver_pointed, "receiver re-pointed"),
        (t.scanner_detects, "scanner detects"),
        (t.scanner_pointed, "scanner re-pointed"),
        (t.established, "established"),
    ];
    let floor_pw = 1e-6;
    for (area, is_power) in [(power_area, true), (snr_area, false)] {
        let pick = |l: &Light, receiver: bool| {
            let x = match (is_power, receiver) {
                (true, true) => l.receiver_power * 1e12,
                (true, false) => l.scanner_power * 1e12,
                (false, true) => l.receiver_snr,
                (false, false) => l.scanner_snr,
            };
            x.max(if is_power { floor_pw } else { 0.1 })
        };
        let top = light
            .iter()
            .map(|l| pick(l, true).max(pick(l, false)))
            .fold(if is_power { 1.0 } else { 10.0 * threshold }, f64::max);
        let bottom = if is_power { floor_pw } else { 0.1 };
        let mut chart = crate::plot::chart(area, "").build_cartesian_2d(0.0..end, (bottom..top * 2.0).log_scale())?;
        crate::plot::axes(
            &mut chart,
            ("time [s]", crate::plot::plain),
            (if is_power { "sensor power [pW]" } else { "camera SNR" }, crate::plot::plain),
        )?;
        for (receiver, colour, name) in [(true, red, "receiver (SC j)"), (false, blue, "scanner (SC i)")] {
            let series: Vec<(f64, f64)> = light.iter().map(|l| (l.time, pick(l, receiver))).collect();
            chart
                .draw_series(LineSeries::new(peaks(&series), colour.stroke_width(1)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        if !is_power {
            let grey = RGBColor(90, 90, 90);
            chart
                .draw_series(LineSeries::new([(0.0, threshold), (end, threshold)], grey.stroke_width(1)))?
                .label("SNR threshold")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }
        for (k, (at, label)) in events.iter().enumerate() {
            if let Some(at) = at {
                let green = RGBColor(20, 140, 60);
                chart.draw_series(LineSeries::new([(*at, bottom), (*at, top * 2.0)], green.stroke_width(1)))?;
                if is_power {
                    // Labels stacked so that events a second apart stay readable, and written
                    // to the left of their line near the end of the run.
                    let y = top * 2.0 / 3f64.powi(k as i32 + 1);
                    let dx = if *at > 0.8 * end { -6 * (label.len() as i32 + 1) } else { 3 };
                    let text = EmptyElement::at((*at, y)) + Text::new(label.to_string(), (dx, 0), ("sans-serif", 11));
                    chart.draw_series(std::iter::once(text))?;
                }
            }
        }
        // Nothing arrives during the first light time: the upper left stays free.
        crate::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    Ok(())
}
