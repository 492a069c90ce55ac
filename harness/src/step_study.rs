//! `lisa-acq steps`: how the acquisition depends on the communication step a user's system
//! simulator picks (docs/step-size.md). For steps from 1 ms to 200 ms, with Jacobi and
//! Gauss-Seidel: the full acquisition of the arm and of the constellation (fraction of runs
//! established within 300 s and the mean time of the last arm), and single-scan P_fail of the
//! exact model at 6 and 200 urad/s. Campaigns are the usual resumable ones (under
//! `--campaigns`); compute, then a typed result, then the Markdown and the SVG.
//!
//! Angles on the edges (tables, plot) are in urad and steps in ms; inside, SI.

use crate::mc::{summarise, Exact, ScanSetup};
use crate::run::FullSequence;
use anyhow::Result;
use campaign::Proportion;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const URAD: f64 = 1e-6;
/// The communication steps of the study [s].
pub const STEPS: [f64; 8] = [0.001, 0.0025, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2];
/// The scan speeds of the single-scan campaigns: Fig. 4's two design points' slow end and the
/// constellation's speed [rad/s].
pub const SPEEDS: [f64; 2] = [6.0 * URAD, 200.0 * URAD];

pub struct Options {
    pub fmu_dir: PathBuf,
    pub out: PathBuf,
    pub campaigns: PathBuf,
    pub arm_runs: u64,
    pub constellation_runs: u64,
    pub scan_runs: u64,
    pub seed: u64,
    pub threads: usize,
}

/// One system at one step with one algorithm.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SequencePoint {
    pub system: &'static str,
    pub gauss_seidel: bool,
    pub step: f64,
    pub established: Proportion,
    /// Mean over the established runs of the time the last arm was established [s].
    pub mean_time: f64,
}

/// Single-scan P_fail of the exact model at one speed and step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScanPoint {
    pub speed: f64,
    pub step: f64,
    /// Whether this is the camera's own step (half its window).
    pub camera_step: bool,
    pub p_fail: Proportion,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Study {
    pub sequences: Vec<SequencePoint>,
    pub scans: Vec<ScanPoint>,
    pub advice: Advice,
}

/// What the study tells a user choosing a step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Advice {
    /// The longest step at which every acquisition of both systems closed with both algorithms,
    /// its mean time within `TIME_TOLERANCE` of the 1 ms one [s].
    pub sequence_step: f64,
    /// Per speed: the longest step whose P_fail interval overlaps the camera's own step's [s].
    pub scan_steps: Vec<(f64, f64)>,
}

/// How far a mean acquisition time may move from the 1 ms one and still count as the same [s].
pub const TIME_TOLERANCE: f64 = 0.5;

fn advise(sequences: &[SequencePoint], scans: &[ScanPoint]) -> Advice {
    let fine = |p: &SequencePoint| {
        sequences
            .iter()
            .find(|q| q.system == p.system && q.gauss_seidel == p.gauss_seidel && q.step == STEPS[0])
            .map_or(f64::NAN, |q| q.mean_time)
    };
    let good = |step: f64| {
        sequences
            .iter()
            .filter(|p| p.step == step)
            .all(|p| p.established.successes == p.established.trials && (p.mean_time - fine(p)).abs() <= TIME_TOLERANCE)
    };
    let sequence_step = STEPS.iter().copied().take_while(|&h| good(h)).last().unwrap_or(STEPS[0]);
    let mut scan_steps = Vec::new();
    for speed in SPEEDS {
        let at: Vec<&ScanPoint> = scans.iter().filter(|p| p.speed == speed).collect();
        let Some(own) = at.iter().find(|p| p.camera_step) else { continue };
        let overlaps = |p: &&&ScanPoint| p.p_fail.low <= own.p_fail.high && p.p_fail.high >= own.p_fail.low;
        let longest = at.iter().take_while(|p| overlaps(p)).last().map_or(own.step, |p| p.step);
        scan_steps.push((speed, longest));
    }
    Advice { sequence_step, scan_steps }
}

pub fn compute(o: &Options) -> Result<Study> {
    let mut sequences = Vec::new();
    for (system, runs) in [("arm", o.arm_runs), ("constellation", o.constellation_runs)] {
        for gauss_seidel in [false, true] {
            for step in STEPS {
                let e = FullSequence {
                    system: o.fmu_dir.join(format!("{system}.ssp")),
                    fmu_dirs: Vec::new(),
                    sigma_n: 0.7 * URAD,
                    step: Some(step),
                    gauss_seidel,
                };
                let algorithm = if gauss_seidel { "gs" } else { "jacobi" };
                let path = o.campaigns.join(format!("{system}-{algorithm}-{}us-n{runs}-s{}.jsonl", step * 1e6, o.seed));
                let records = campaign::execute(&e, runs, o.seed, &path, o.threads)?;
                let times = crate::run::established_times(&records);
                sequences.push(SequencePoint {
                    system,
                    gauss_seidel,
                    step,
                    established: campaign::clopper_pearson(times.len() as u64, records.len() as u64),
                    mean_time: times.iter().sum::<f64>() / times.len().max(1) as f64,
                });
            }
        }
    }
    let mut scans = Vec::new();
    for speed in SPEEDS {
        let setup = ScanSetup::design(0, speed)?;
        let own = setup.camera_step();
        // Steps the scan can take in a reasonable time: at 6 urad/s a scan lasts minutes.
        let mut steps: Vec<f64> = STEPS.iter().copied().filter(|&h| h >= own / 10.0).chain([own]).collect();
        steps.sort_by(f64::total_cmp);
        steps.dedup();
        for step in steps {
            let e = Exact {
                setup,
                system: o.fmu_dir.join("single_scan.ssp"),
                fmu_dirs: Vec::new(),
                step: (step != own).then_some(step),
            };
            let path = o.campaigns.join(format!(
                "scan-{}urad-{}us-n{}-s{}.jsonl",
                speed / URAD,
                (step * 1e6).round(),
                o.scan_runs,
                o.seed
            ));
            let records = campaign::execute(&e, o.scan_runs, o.seed, &path, o.threads)?;
            scans.push(ScanPoint { speed, step, camera_step: step == own, p_fail: summarise(&records).p_fail });
        }
    }
    let advice = advise(&sequences, &scans);
    Ok(Study { sequences, scans, advice })
}

/// docs/step-size.md: the tables and what they tell a user choosing a step.
pub fn markdown(study: &Study, o: &Options, command: &str) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# Communication step and the acquisition\n\n\
         What a system simulator's fixed communication step does to the acquisition with the four FMUs, \
         made by `{command}` ({} arm and {} constellation acquisitions, {} single scans per point, seed {}). \
         The FMUs hold their inputs over a step (zero-order hold; no input derivatives are passed). \
         The re-pointing uses the time tags of `systems/README.md`, so it does not depend on the step; \
         what does is the camera: beyond its `max_step`, half its integration window (2.5 ms at the \
         systems' 200 urad/s), it sees one held power and spot for a whole window or more, and it \
         says so with an fmi2Warning.\n",
        o.arm_runs, o.constellation_runs, o.scan_runs, o.seed
    );
    let _ = writeln!(m, "![step study](step-size.svg)\n");
    let a = &study.advice;
    let _ = writeln!(
        m,
        "## Which step to choose\n\n\
         - Full acquisitions: up to **{} ms** every run of both systems closed, with Jacobi and \
         Gauss-Seidel, its mean time within {TIME_TOLERANCE} s of the 1 ms one.",
        a.sequence_step * 1e3
    );
    for (speed, step) in &a.scan_steps {
        let _ = writeln!(
            m,
            "- Single scans at {} urad/s: up to **{} ms** P_fail stays within the statistics of the camera's own \
             step (the 95 % intervals overlap).",
            speed / URAD,
            step * 1e3
        );
    }
    let _ = writeln!(
        m,
        "- Beyond that the camera, not the master, sets the limit: a scanning beam crosses the \
         receiver in a few milliseconds, and a held input sees it at one instant per step or not at all.\n"
    );
    let _ = writeln!(
        m,
        "## Full acquisitions (drawn positions and seeds, designed track width, 300 s)\n\n\
         | system | step [ms] | Jacobi: established | Jacobi: mean time [s] | Gauss-Seidel: established | Gauss-Seidel: mean time [s] |\n\
         |---|---|---|---|---|---|"
    );
    for system in ["arm", "constellation"] {
        for step in STEPS {
            let at = |gs: bool| {
                study.sequences.iter().find(|p| p.system == system && p.step == step && p.gauss_seidel == gs)
            };
            let (Some(j), Some(g)) = (at(false), at(true)) else { continue };
            let cell = |p: &SequencePoint| {
                (
                    format!("{}/{}", p.established.successes, p.established.trials),
                    if p.established.successes > 0 { format!("{:.3}", p.mean_time) } else { "-".into() },
                )
            };
            let ((je, jt), (ge, gt)) = (cell(j), cell(g));
            let _ = writeln!(m, "| {system} | {} | {je} | {jt} | {ge} | {gt} |", step * 1e3);
        }
    }
    let _ = writeln!(
        m,
        "\n## Single-scan P_fail of the exact model (design track width, 50 mHz controller)\n\n\
         The camera integrates while the scan moves 1 urad (gamma t_int, as the paper's R_d): 167 ms at \
         6 urad/s, 5 ms at 200 urad/s; its own step is half that.\n\n\
         | speed [urad/s] | step [ms] | P_fail | 95 % interval |\n|---|---|---|---|"
    );
    for p in &study.scans {
        let own = if p.camera_step { " (the camera's own)" } else { "" };
        let _ = writeln!(
            m,
            "| {} | {:.3}{own} | {:.2} % | [{:.2}, {:.2}] % |",
            p.speed / URAD,
            p.step * 1e3,
            100.0 * p.p_fail.value,
            100.0 * p.p_fail.low,
            100.0 * p.p_fail.high
        );
    }
    m
}

/// docs/step-size.svg: mean establishment time and single-scan P_fail against the step.
pub fn plot(study: &Study, path: &Path) -> Result<()> {
    crate::plot::svg(path, (1100, 480), |root| {
        let (left, right) = root.split_horizontally(550);
        let times: Vec<f64> =
            study.sequences.iter().filter(|p| p.established.successes > 0).map(|p| p.mean_time).collect();
        let (lo, hi) = times.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &t| (l.min(t), h.max(t)));
        let mut chart = ChartBuilder::on(&left)
            .caption("Full acquisition: mean time of the last arm", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((0.0008f64..0.25f64).log_scale(), (lo - 1.0)..(hi + 1.0))?;
        chart.configure_mesh().x_desc("communication step [s]").y_desc("time [s]").draw()?;
        let styles = [
            ("arm", false, BLUE),
            ("arm", true, CYAN),
            ("constellation", false, RED),
            ("constellation", true, MAGENTA),
        ];
        for (system, gs, colour) in styles {
            let points: Vec<(f64, f64)> = study
                .sequences
                .iter()
                .filter(|p| p.system == system && p.gauss_seidel == gs && p.established.successes > 0)
                .map(|p| (p.step, p.mean_time))
                .collect();
            let label = format!("{system}, {}", if gs { "Gauss-Seidel" } else { "Jacobi" });
            chart
                .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        }
        chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;

        let mut chart = ChartBuilder::on(&right)
            .caption("Single scan, exact model: P_fail", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((0.0008f64..0.25f64).log_scale(), (1e-4f64..1.0f64).log_scale())?;
        chart.configure_mesh().x_desc("communication step [s]").y_desc("P_fail").draw()?;
        for (speed, colour) in SPEEDS.into_iter().zip([BLUE, RED]) {
            let points: Vec<(f64, Proportion)> =
                study.scans.iter().filter(|p| p.speed == speed).map(|p| (p.step, p.p_fail)).collect();
            crate::plot::proportions(&mut chart, &points, colour, &format!("{} urad/s", speed / URAD))?;
        }
        chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
        Ok(())
    })
}

/// Computes the study and writes docs/step-size.md and its plot into `o.out`.
pub fn run(o: &Options, command: &str) -> Result<()> {
    let study = compute(o)?;
    std::fs::create_dir_all(&o.out)?;
    let md = o.out.join("step-size.md");
    std::fs::write(&md, markdown(&study, o, command))?;
    plot(&study, &o.out.join("step-size.svg"))?;
    std::fs::write(o.out.join("step-size.json"), serde_json::to_string_pretty(&study)?)?;
    println!("wrote {}", md.display());
    Ok(())
}
