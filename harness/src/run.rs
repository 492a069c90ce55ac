//! `lisa-acq run`: a complete two-way acquisition of every arm of a system (by default the
//! three-arm constellation) on the paper's LISA defaults, with its timeline, trace and plot.
//!
//! Systems follow the naming of `studies::naming` (which also writes `systems/`): `a<i>` is SC i's
//! AttitudeControl, `m<i><j>`, `c<i><j>` the IfpMirror and AcquisitionCamera of its transceiver
//! facing SC j, `l<i><j>` the FarFieldLink of SC i's beam to SC j. An arm is a scanning mirror
//! `m<i><j>` (role 0) with its counterpart `m<j><i>`.

use anyhow::{Context, Result};
use master::System;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use studies::sequence::{acquire, arms, configure, delays, real, Arm, Recording, Timeline};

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
    /// The master's algorithm and whether it passes input derivatives.
    pub coupling: studies::coupling::Coupling,
    pub step: Option<f64>,
    pub stop: Option<f64>,
    pub trace: Option<PathBuf>,
    pub trace_interval: f64,
    pub plot: Option<PathBuf>,
    pub summary: Option<PathBuf>,
    /// Where to write the configured system as an .ssp.
    pub write_system: Option<PathBuf>,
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

pub fn run(o: &Options) -> Result<Summary> {
    let mut system = System::load(&o.system, &o.fmu_dirs, &o.sets)?;
    o.coupling.apply(&mut system);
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
        o.coupling.name(),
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
    let (rec, end) = acquire(&mut system, &arms, o.coupling.algorithm(), step, stop, true, &mut watchers)?;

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
        let thresholds = arms
            .iter()
            .map(|a| real(&system, &format!("{}.snr_threshold", studies::naming::camera(a.waiter, a.scanner))))
            .collect::<Result<Vec<f64>>>()?;
        plot(&arms, &receivers, &rec, light_time, &thresholds, path)?;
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

/// The run's figure: per arm, the scan with the receiver and where the detected light left (top),
/// then the power on both acquisition sensors and their cameras' SNR against time with the
/// timeline's events (below).
fn plot(
    arms: &[Arm],
    receivers: &[[f64; 2]],
    rec: &Recording,
    light_time: f64,
    thresholds: &[f64],
    path: &Path,
) -> Result<()> {
    let width = 520 * arms.len() as u32;
    studies::plot::svg(path, (width, 560 + 2 * 240), |root| {
        let (top, bottom) = root.split_vertically(560);
        let (power_row, snr_row) = bottom.split_vertically(240);
        let (powers, snrs) = (power_row.split_evenly((1, arms.len())), snr_row.split_evenly((1, arms.len())));
        if let Some(light) = &rec.light {
            for k in 0..arms.len() {
                timeline_charts(&powers[k], &snrs[k], &light[k], &rec.timelines[k], thresholds[k])?;
            }
        }
        let panels = top.split_evenly((1, arms.len()));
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
                        .label("scan when the detected light left")
                        .legend(|(x, y)| Cross::new((x + 10, y), 5, RGBColor(30, 60, 200).stroke_width(2)));
                }
            }
            // The spiral is a disc: the square's corners stay free.
            studies::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    })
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
    light: &[studies::sequence::Light],
    t: &Timeline,
    threshold: f64,
) -> studies::plot::DrawResult {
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
        let pick = |l: &studies::sequence::Light, receiver: bool| {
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
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..end, (bottom..top * 2.0).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(if is_power { "sensor power [pW]" } else { "camera SNR" })
            .draw()?;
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
        studies::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    Ok(())
}
