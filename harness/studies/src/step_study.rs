//! `lisa-acq steps`: how the acquisition depends on the communication step a user's system
//! simulator picks (docs/step-size.md). For steps from 1 ms to 200 ms, with Jacobi and
//! Gauss-Seidel, each with held inputs and with input derivatives: the full acquisition of the
//! arm and of the constellation (fraction of runs established within 300 s and the mean time of
//! the last arm), single-scan P_fail of the exact model at 6 and 200 urad/s (Jacobi, held and
//! with derivatives), and the containers of the arm, the constellation and the single scan in a
//! host at a system simulator's steps, against their systems. Campaigns are the usual resumable
//! ones (under `--campaigns`); compute, then a typed result, then the Markdown and the SVG.
//!
//! Angles on the edges (tables, plot) are in urad and steps in ms; inside, SI.

use crate::error::{Error, Result};
use crate::hosting::InHost;
use crate::sequence::{FullSequence, Timeline};
use crate::single_scan::{Exact, ScanRecord, ScanSetup, Tally};
use campaign::Proportion;
use master::Coupling;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use units::URAD;
/// The communication steps of the study [s].
pub const STEPS: [f64; 8] = [0.001, 0.0025, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2];
/// The step of the systems' files, which their containers step at inside [s].
pub const CONTAINER_INNER_STEP: f64 = crate::systems::STEP;
/// The scan speeds of the single-scan campaigns: Fig. 4's two design points' slow end and the
/// constellation's speed [rad/s].
pub const SPEEDS: [f64; 2] = [6.0 * URAD, 200.0 * URAD];

/// What the study runs and where it writes.
pub struct StepStudyOptions {
    /// The packaged FMUs and systems.
    pub fmu_dir: PathBuf,
    /// Where step-size.md, .svg and .json go.
    pub out: PathBuf,
    /// Where the resumable campaigns go.
    pub campaigns: PathBuf,
    /// Full arm acquisitions per step and coupling.
    pub arm_runs: u64,
    /// Acquisitions of the open arm in its host, and of the closed arm beside it.
    pub open_arm_runs: u64,
    /// Full constellation acquisitions per step and coupling.
    pub constellation_runs: u64,
    /// Single scans per speed, step and coupling.
    pub scan_runs: u64,
    /// The campaigns' seed.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
}

/// One system at one step with one coupling.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SequencePoint {
    /// "arm" or "constellation".
    pub system: &'static str,
    /// How the master coupled the FMUs.
    pub coupling: Coupling,
    /// The communication step [s].
    pub step: f64,
    /// The share of runs in which every arm was established within the stop time.
    pub established: Proportion,
    /// Mean over the established runs of the time the last arm was established [s].
    pub mean_time: f64,
}

/// Single-scan P_fail of the exact model at one speed and step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScanPoint {
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// The communication step [s].
    pub step: f64,
    /// Whether this is the camera's own step (half its window).
    pub camera_step: bool,
    /// Whether the master passed input derivatives.
    pub input_derivatives: bool,
    /// The exact model's P_fail.
    pub p_fail: Proportion,
}

/// The host steps at which the containers run [s]: a system simulator's.
pub const HOST_STEPS: [f64; 6] = [0.01, 0.05, 0.1, 0.2, 1.0, 10.0];

/// A system's container in a host stepping at one step, beside the system at its own.
#[derive(Debug, Clone, serde::Serialize)]
pub struct HostedPoint {
    /// "arm" or "constellation".
    pub system: &'static str,
    /// The host's communication step [s].
    pub host_step: f64,
    /// The share of runs in which every arm was established within the stop time.
    pub established: Proportion,
    /// Mean over the established runs of the time the last arm was established [s].
    pub mean_time: f64,
    /// Every event the FMUs time (the receiver's detection and re-pointing, the scanner's
    /// detection and re-pointing) of every arm of every run is the same, to the last bit, as
    /// the system's at its own step with Jacobi and held inputs. The link's establishment is
    /// seen by the host, at its next communication point.
    pub identical: bool,
}

/// The single scan's container (`SingleScan.fmu`) in a host stepping at one step, beside the
/// system at its camera's own step, which is the container's inner step, with held inputs and
/// Jacobi, on the same runs' configurations.
#[derive(Debug, Clone, serde::Serialize)]
pub struct HostedScanPoint {
    /// Scan speed gamma [rad/s].
    pub speed: f64,
    /// The host's communication step [s].
    pub host_step: f64,
    /// The container's P_fail.
    pub p_fail: Proportion,
    /// The system's at its own step.
    pub p_fail_system: Proportion,
    /// Every run's record (the receiver drawn, whether and when it was found) is the same, to
    /// the last bit, as the system's.
    pub identical: bool,
}

/// What a campaign keeps, folded from every run's record.
fn fold<R, F: campaign::Fold<R>>(records: &BTreeMap<u64, R>) -> F {
    let mut folded = F::default();
    records.iter().for_each(|(&run, r)| folded.add(run, r));
    folded
}

/// Per run, per arm, the events the FMUs time themselves, which a host stepping slower than the
/// system does not move.
fn stamped(runs: &BTreeMap<u64, Vec<Timeline>>) -> Vec<(u64, Vec<[Option<f64>; 4]>)> {
    runs.iter()
        .map(|(&run, arms)| {
            (
                run,
                arms.iter()
                    .map(|t| [t.receiver_hit, t.receiver_pointed, t.scanner_detects, t.scanner_pointed])
                    .collect(),
            )
        })
        .collect()
}

/// The open arm (`ArmOpen.fmu`) in a host that steps its two AttitudeControl FMUs beside it
/// and passes their attitudes to its inputs, held over each host step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OpenArm {
    /// Its runs, and the closed arm's.
    pub runs: u64,
    /// The host's communication step [s].
    pub host_step: f64,
    /// The share of runs in which the link was not established within the stop time.
    pub p_fail: Proportion,
    /// The same of the closed system at its own step, on the same runs' configurations.
    pub p_fail_system: Proportion,
    /// Mean over the established runs of the time the host sees the link established [s].
    pub mean_time: f64,
    /// The same of the closed system at its own step [s].
    pub mean_time_system: f64,
}

/// The host step of the open arm's point [s].
pub const OPEN_ARM_HOST_STEP: f64 = 0.1;

/// The study's result: what docs/step-size.md and its plot show.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Study {
    /// The open arm in a host at [`OPEN_ARM_HOST_STEP`].
    pub open_arm: OpenArm,
    /// Full acquisitions at every step and coupling.
    pub sequences: Vec<SequencePoint>,
    /// The containers at every host step.
    pub hosted: Vec<HostedPoint>,
    /// The single scan's container at every host step.
    pub hosted_scans: Vec<HostedScanPoint>,
    /// Single scans at every speed, step and coupling.
    pub scans: Vec<ScanPoint>,
    /// Held inputs first, then input derivatives.
    pub advice: [Advice; 2],
}

/// What the study tells a user choosing a step, with or without input derivatives.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Advice {
    /// With input derivatives or with held inputs.
    pub input_derivatives: bool,
    /// The longest step at which every acquisition of both systems closed with both algorithms,
    /// its mean time within `TIME_TOLERANCE` of the 1 ms one with held inputs [s].
    pub sequence_step: f64,
    /// Per speed: the longest step whose P_fail interval overlaps that of the camera's own step
    /// with held inputs [s].
    pub scan_steps: Vec<(f64, f64)>,
}

/// How far a mean acquisition time may move from the 1 ms one and still count as the same [s].
pub const TIME_TOLERANCE: f64 = 0.5;

fn advise(sequences: &[SequencePoint], scans: &[ScanPoint], input_derivatives: bool) -> Advice {
    // The reference is the finest step with held inputs, the answer every master gives.
    let fine = |p: &SequencePoint| {
        sequences
            .iter()
            .find(|q| {
                q.system == p.system
                    && q.coupling == Coupling { input_derivatives: false, ..p.coupling }
                    && q.step == STEPS[0]
            })
            .map_or(f64::NAN, |q| q.mean_time)
    };
    let good = |step: f64| {
        sequences
            .iter()
            .filter(|p| p.step == step && p.coupling.input_derivatives == input_derivatives)
            .all(|p| p.established.successes == p.established.trials && (p.mean_time - fine(p)).abs() <= TIME_TOLERANCE)
    };
    let sequence_step = STEPS.iter().copied().take_while(|&h| good(h)).last().unwrap_or(STEPS[0]);
    let mut scan_steps = Vec::new();
    for speed in SPEEDS {
        let at: Vec<&ScanPoint> =
            scans.iter().filter(|p| p.speed == speed && p.input_derivatives == input_derivatives).collect();
        let Some(own) = scans.iter().find(|p| p.speed == speed && p.camera_step && !p.input_derivatives) else {
            continue;
        };
        let overlaps = |p: &&&ScanPoint| p.p_fail.low <= own.p_fail.high && p.p_fail.high >= own.p_fail.low;
        let longest = at.iter().take_while(|p| overlaps(p)).last().map_or(own.step, |p| p.step);
        scan_steps.push((speed, longest));
    }
    Advice { input_derivatives, sequence_step, scan_steps }
}

/// Runs (or resumes) every campaign of the study.
pub fn compute(o: &StepStudyOptions) -> Result<Study> {
    let (mut sequences, mut hosted) = (Vec::new(), Vec::new());
    for ((system, runs), container) in
        [("arm", o.arm_runs), ("constellation", o.constellation_runs)].into_iter().zip(["Arm", "Constellation"])
    {
        let mut own = None;
        for coupling in Coupling::ALL {
            for step in STEPS {
                let e = FullSequence {
                    system: o.fmu_dir.join(format!("{system}.ssp")),
                    fmu_dirs: Vec::new(),
                    sigma_n: crate::paper::JITTER[0].rms,
                    step: Some(step),
                    coupling,
                    host: None,
                };
                let tag = coupling.tag();
                let path = o.campaigns.join(format!("{system}-{tag}-{}us-n{runs}-s{}.jsonl", step * 1e6, o.seed));
                let times: crate::sequence::EstablishedTimes = campaign::execute(&e, runs, o.seed, &path, o.threads)?;
                if coupling == Coupling::default() && step == CONTAINER_INNER_STEP {
                    // The same results file again, every run's record kept: nothing is recomputed.
                    let runs: BTreeMap<u64, Vec<Timeline>> = campaign::execute(&e, runs, o.seed, &path, o.threads)?;
                    own = Some(stamped(&runs));
                }
                sequences.push(SequencePoint {
                    system,
                    coupling,
                    step,
                    established: campaign::clopper_pearson(times.established, times.runs),
                    mean_time: times.mean(),
                });
            }
        }
        for host_step in HOST_STEPS {
            let e = FullSequence {
                system: o.fmu_dir.join(format!("{system}.ssp")),
                fmu_dirs: Vec::new(),
                sigma_n: crate::paper::JITTER[0].rms,
                step: None,
                coupling: Coupling::default(),
                host: Some(InHost { container: o.fmu_dir.join(format!("{container}.fmu")), step: host_step }),
            };
            let path = o.campaigns.join(format!("{container}-{}ms-n{runs}-s{}.jsonl", host_step * 1e3, o.seed));
            let records: BTreeMap<u64, Vec<Timeline>> = campaign::execute(&e, runs, o.seed, &path, o.threads)?;
            let times: crate::sequence::EstablishedTimes = fold(&records);
            hosted.push(HostedPoint {
                system,
                host_step,
                established: campaign::clopper_pearson(times.established, times.runs),
                mean_time: times.mean(),
                identical: own.as_ref() == Some(&stamped(&records)),
            });
        }
    }
    let (mut scans, mut hosted_scans) = (Vec::new(), Vec::new());
    for speed in SPEEDS {
        let setup = ScanSetup::design(crate::design::PaperController::Low, speed)?;
        let own = setup.camera_step();
        // Steps the scan can take in a reasonable time: at 6 urad/s a scan lasts minutes.
        let mut steps: Vec<f64> = STEPS.iter().copied().filter(|&h| h >= own / 10.0).chain([own]).collect();
        steps.sort_by(f64::total_cmp);
        steps.dedup();
        for input_derivatives in [false, true] {
            for &step in &steps {
                let coupling = Coupling { gauss_seidel: false, input_derivatives };
                // The step is what this study varies: no long steps.
                let e = Exact {
                    step: (step != own).then_some(step),
                    coupling,
                    ..Exact::new(setup, o.fmu_dir.join("single_scan.ssp"), false)
                };
                let path = o.campaigns.join(format!(
                    "scan-{}urad-{}us-{}-n{}-s{}.jsonl",
                    speed / URAD,
                    (step * 1e6).round(),
                    coupling.tag(),
                    o.scan_runs,
                    o.seed
                ));
                let tally: Tally = campaign::execute(&e, o.scan_runs, o.seed, &path, o.threads)?;
                let p_fail = tally.summary().p_fail;
                // Only where the camera's own step is the container's inner one does the
                // container run what the system runs.
                if step == own && coupling == Coupling::default() && own == CONTAINER_INNER_STEP {
                    // The same results file again, every run's record kept: nothing is recomputed.
                    let runs: BTreeMap<u64, ScanRecord> = campaign::execute(&e, o.scan_runs, o.seed, &path, o.threads)?;
                    hosted_scans = hosted_scan(o, &e, &runs)?;
                }
                scans.push(ScanPoint { speed, step, camera_step: step == own, input_derivatives, p_fail });
            }
        }
    }
    let open_arm = open_arm(o)?;
    let advice = [false, true].map(|d| advise(&sequences, &scans, d));
    Ok(Study { open_arm, sequences, hosted, hosted_scans, scans, advice })
}

/// `SingleScan.fmu` at every host step, its runs configured as those of `system` (the exact
/// scan at its camera's own step, held inputs, Jacobi, no long steps), whose records are `own`.
fn hosted_scan(o: &StepStudyOptions, system: &Exact, own: &BTreeMap<u64, ScanRecord>) -> Result<Vec<HostedScanPoint>> {
    let p_fail_system = fold::<_, Tally>(own).summary().p_fail;
    HOST_STEPS
        .into_iter()
        .map(|host_step| {
            let e = Exact {
                host: Some(InHost { container: o.fmu_dir.join("SingleScan.fmu"), step: host_step }),
                ..system.clone()
            };
            let path = o.campaigns.join(format!("SingleScan-{}ms-n{}-s{}.jsonl", host_step * 1e3, o.scan_runs, o.seed));
            let records: BTreeMap<u64, ScanRecord> = campaign::execute(&e, o.scan_runs, o.seed, &path, o.threads)?;
            Ok(HostedScanPoint {
                speed: system.setup.speed,
                host_step,
                p_fail: fold::<_, Tally>(&records).summary().p_fail,
                p_fail_system,
                identical: records == *own,
            })
        })
        .collect()
}

/// The host system of the open arm: `ArmOpen.fmu` as its component `container` and an
/// AttitudeControl per spacecraft, `a<i>.att_x`, `a<i>.att_y` into the container's inputs of
/// those names, written with copies of both FMUs into `dir`.
fn open_arm_host(o: &StepStudyOptions, dir: &Path) -> Result<PathBuf> {
    let io = |what: &Path| {
        let what = what.display().to_string();
        move |e: std::io::Error| Error::Study(format!("cannot write {what}: {e}"))
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    for fmu in ["ArmOpen.fmu", "AttitudeControl.fmu"] {
        std::fs::copy(o.fmu_dir.join(fmu), dir.join(fmu)).map_err(io(&dir.join(fmu)))?;
    }
    let mut ssd = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" name=\"arm_open_host\" version=\"1.0\">\n  \
         <ssd:System name=\"arm_open_host\">\n    <ssd:Elements>\n",
    );
    let real =
        |name: &str, kind: &str| format!("<ssd:Connector name=\"{name}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>");
    let inputs: String =
        [1, 2].iter().flat_map(|i| ["x", "y"].map(|a| real(&format!("a{i}.att_{a}"), "input"))).collect();
    ssd += &format!(
        "      <ssd:Component name=\"{}\" source=\"ArmOpen.fmu\"><ssd:Connectors>{inputs}</ssd:Connectors></ssd:Component>\n",
        crate::hosting::CONTAINER
    );
    for i in [1, 2] {
        ssd += &format!(
            "      <ssd:Component name=\"a{i}\" source=\"AttitudeControl.fmu\"><ssd:Connectors>{}{}</ssd:Connectors></ssd:Component>\n",
            real("att_x", "output"),
            real("att_y", "output")
        );
    }
    ssd += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for i in [1, 2] {
        for a in ["x", "y"] {
            ssd += &format!(
                "      <ssd:Connection startElement=\"a{i}\" startConnector=\"att_{a}\" endElement=\"{}\" endConnector=\"a{i}.att_{a}\"/>\n",
                crate::hosting::CONTAINER
            );
        }
    }
    ssd += &format!(
        "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{:?}\"/>\n</ssd:SystemStructureDescription>\n",
        crate::systems::STOP
    );
    let path = dir.join("host.ssd");
    std::fs::write(&path, ssd).map_err(io(&path))?;
    Ok(path)
}

/// The open arm in its host at [`OPEN_ARM_HOST_STEP`], beside the closed arm at its own step
/// with Jacobi, on the same runs' configurations.
fn open_arm(o: &StepStudyOptions) -> Result<OpenArm> {
    let host = open_arm_host(o, &o.campaigns.join("arm-open-host"))?;
    let arm = |step, host| FullSequence {
        system: o.fmu_dir.join("arm.ssp"),
        fmu_dirs: Vec::new(),
        sigma_n: crate::paper::JITTER[0].rms,
        step,
        coupling: Coupling::default(),
        host,
    };
    let (runs, seed) = (o.open_arm_runs, o.seed);
    let closed = arm(Some(CONTAINER_INNER_STEP), None);
    // The name of the step table's campaigns, so that with as many runs it is the same file.
    let path = o.campaigns.join(format!(
        "arm-{}-{}us-n{runs}-s{seed}.jsonl",
        Coupling::default().tag(),
        CONTAINER_INNER_STEP * 1e6
    ));
    let system: crate::sequence::EstablishedTimes = campaign::execute(&closed, runs, seed, &path, o.threads)?;
    let open = arm(None, Some(InHost { container: host, step: OPEN_ARM_HOST_STEP }));
    let path = o.campaigns.join(format!("ArmOpen-{}ms-n{runs}-s{seed}.jsonl", OPEN_ARM_HOST_STEP * 1e3));
    let times: crate::sequence::EstablishedTimes = campaign::execute(&open, runs, seed, &path, o.threads)?;
    let failed = |t: &crate::sequence::EstablishedTimes| campaign::clopper_pearson(t.runs - t.established, t.runs);
    Ok(OpenArm {
        runs,
        host_step: OPEN_ARM_HOST_STEP,
        p_fail: failed(&times),
        p_fail_system: failed(&system),
        mean_time: times.mean(),
        mean_time_system: system.mean(),
    })
}

/// docs/step-size.md: the tables and what they tell a user choosing a step.
pub fn markdown(study: &Study, o: &StepStudyOptions, command: &str) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# Communication step and the acquisition\n\n\
         What a system simulator's fixed communication step does to the acquisition with the four FMUs, \
         made by `{command}` ({} arm and {} constellation acquisitions, {} single scans per point, seed {}). \
         By default the FMUs hold their inputs over a step (zero-order hold), as every master does that \
         passes no input derivatives; with `--input-derivatives` our master passes the first derivatives \
         FMI 2.0 offers (IfpMirror's pointing into FarFieldLink, FarFieldLink's sensor power and spot \
         into AcquisitionCamera), and the inputs follow a straight line over each step. \
         The re-pointing uses the time tags of `systems/README.md`, so it does not depend on the step; \
         what does is the camera: beyond its `max_step`, half its integration window (2.5 ms at the \
         systems' 200 urad/s), it sees one held power and spot (or one straight piece of them) for a \
         whole window or more, and it says so with an fmi2Warning.\n",
        o.arm_runs, o.constellation_runs, o.scan_runs, o.seed
    );
    let _ = writeln!(m, "![step study](step-size.svg)\n");
    let _ = writeln!(m, "## Which step to choose\n");
    for a in &study.advice {
        let how = if a.input_derivatives { "With input derivatives" } else { "With held inputs (any master)" };
        let _ = writeln!(
            m,
            "- {how}, full acquisitions: up to **{} ms** every run of both systems closed, with Jacobi and \
             Gauss-Seidel, its mean time within {TIME_TOLERANCE} s of the 1 ms one.",
            a.sequence_step * 1e3
        );
        for (speed, step) in &a.scan_steps {
            let _ = writeln!(
                m,
                "- {how}, single scans at {} urad/s: up to **{} ms** P_fail stays within the statistics of the \
                 camera's own step (the 95 % intervals overlap).",
                speed / URAD,
                step * 1e3
            );
        }
    }
    let _ = writeln!(
        m,
        "- Beyond that the camera, not the master, sets the limit: a beam scanning at 200 urad/s crosses \
         the receiver in a few tens of milliseconds, and a held input sees it at one instant per step or \
         not at all. Input derivatives let the camera follow the power on a straight line through its \
         value and slope at the start of each step: that follows the pass while the step is shorter than \
         the pass (compare the columns below), and misses it, overshooting on its rising flank and cut \
         to zero on its falling one, when the step is longer. They move the limit out; they cannot \
         replace a step shorter than the pass.\n"
    );
    let _ = writeln!(
        m,
        "## Full acquisitions (drawn positions and seeds, designed track width, 300 s)\n\n\
         Each cell: runs established / runs, mean time of the last arm [s].\n"
    );
    let header: Vec<String> = Coupling::ALL.iter().map(|c| c.name()).collect();
    let _ = writeln!(m, "| system | step [ms] | {} |\n|---|---|{}", header.join(" | "), "---|".repeat(header.len()));
    for system in ["arm", "constellation"] {
        for step in STEPS {
            let cells: Vec<String> = Coupling::ALL
                .iter()
                .filter_map(|&c| {
                    study.sequences.iter().find(|p| p.system == system && p.step == step && p.coupling == c)
                })
                .map(|p| {
                    let time = if p.established.successes > 0 { format!("{:.3}", p.mean_time) } else { "-".into() };
                    format!("{}/{}, {time}", p.established.successes, p.established.trials)
                })
                .collect();
            if cells.len() == Coupling::ALL.len() {
                let _ = writeln!(m, "| {system} | {} | {} |", step * 1e3, cells.join(" | "));
            }
        }
    }
    let _ = writeln!(
        m,
        "\n## The containers at a system simulator's step\n\n\
         `target/fmu/Arm.fmu` and `Constellation.fmu` (`lisa-acq container`) run their system at its \
         {} ms inside each step of their host, here lisa-acq's master holding the inputs, with the same \
         runs' configurations (every parameter of the container set to the configured system's value). \
         Each cell: runs established / runs, the mean time at which the host sees the last arm \
         established [s], and whether every event the FMUs time (each arm's detections and re-pointings) \
         is identical, run by run, to the system's at {} ms with Jacobi. The establishment itself \
         happens inside at the system's time; the host sees it at its next communication point, so its \
         mean time rounds up to the host step. A host step that is not a multiple of the inner one \
         ends each host step with a shorter inner step. The same containers stepped by fmpy and by \
         libcosim: [step-size-peers.md](step-size-peers.md) (`tests/peer_steps.py`).\n",
        CONTAINER_INNER_STEP * 1e3,
        CONTAINER_INNER_STEP * 1e3
    );
    let steps: Vec<String> = HOST_STEPS.iter().map(|h| format!("{} ms", h * 1e3)).collect();
    let _ = writeln!(m, "| system | {} |\n|---|{}", steps.join(" | "), "---|".repeat(steps.len()));
    for system in ["arm", "constellation"] {
        let cells: Vec<String> = study
            .hosted
            .iter()
            .filter(|p| p.system == system)
            .map(|p| {
                let time = if p.established.successes > 0 { format!("{:.3}", p.mean_time) } else { "-".into() };
                let same = if p.identical { "identical" } else { "differs" };
                format!("{}/{}, {time}, {same}", p.established.successes, p.established.trials)
            })
            .collect();
        let _ = writeln!(m, "| {system} | {} |", cells.join(" | "));
    }
    hosted_scan_table(&mut m, &study.hosted_scans, &study.scans);
    let a = &study.open_arm;
    let interval = |p: &Proportion| format!("{:.1} % [{:.1}, {:.1}] %", 100.0 * p.value, 100.0 * p.low, 100.0 * p.high);
    let _ = writeln!(
        m,
        "\n## The open arm in a host that simulates its own platform\n\n\
         `ArmOpen.fmu` has no AttitudeControl: here the host steps one AttitudeControl FMU per \
         spacecraft beside it at {} ms and sets their attitudes on its inputs `a<i>.att_x`, `a<i>.att_y` \
         before each step, with the runs' configurations (seeds included). P_fail, the share of {} runs \
         not established within 300 s, with its 95 % interval: **{}** in the host, against {} for the arm at \
         its own {} ms; the host sees the last arm established at {:.3} s on average, the system at {:.3} s.\n\n\
         Holding the attitude over a host step costs the mirrors the attitude's motion within it: the \
         platform turns at a few tenths of a urad/s (the traces' `a<i>.rate_x`), so a held attitude lags \
         by some tens of nrad, far below the receiver's size and the centroid error, while the spiral, \
         the far field and the camera run inside the container at its own step. The same seeds draw the \
         same jitter, so the runs differ from the closed arm's only by the attitude the mirrors see being \
         the AttitudeControl's at the host's points, held between them, and by the host seeing the link \
         at its next point.\n",
        a.host_step * 1e3,
        a.runs,
        interval(&a.p_fail),
        interval(&a.p_fail_system),
        CONTAINER_INNER_STEP * 1e3,
        a.mean_time,
        a.mean_time_system
    );
    let _ = writeln!(
        m,
        "\n## Single-scan P_fail of the exact model (design track width, 50 mHz controller, Jacobi)\n\n\
         The camera integrates while the scan moves 1 urad (gamma t_int, as the paper's R_d): 167 ms at \
         6 urad/s, 5 ms at 200 urad/s; its own step is half that.\n\n\
         | speed [urad/s] | step [ms] | held: P_fail | held: 95 % interval | derivatives: P_fail | derivatives: 95 % interval |\n\
         |---|---|---|---|---|---|"
    );
    for held in study.scans.iter().filter(|p| !p.input_derivatives) {
        let Some(derived) =
            study.scans.iter().find(|p| p.input_derivatives && p.speed == held.speed && p.step == held.step)
        else {
            continue;
        };
        let own = if held.camera_step { " (the camera's own)" } else { "" };
        let ((hp, hi), (dp, di)) = (percent(&held.p_fail), percent(&derived.p_fail));
        let _ = writeln!(m, "| {} | {:.3}{own} | {hp} | {hi} | {dp} | {di} |", held.speed / URAD, held.step * 1e3);
    }
    m
}

/// The single scan's container against its system, in the containers' section; `scans` give
/// the camera's own step at the speeds not hosted.
fn hosted_scan_table(m: &mut String, hosted: &[HostedScanPoint], scans: &[ScanPoint]) {
    let Some(first) = hosted.first() else { return };
    let inner = CONTAINER_INNER_STEP * 1e3;
    let others: Vec<String> = scans
        .iter()
        .filter(|p| p.camera_step && !p.input_derivatives && p.speed != first.speed)
        .map(|p| format!("{:.3} ms at {} urad/s", p.step * 1e3, p.speed / URAD))
        .collect();
    let _ = writeln!(
        m,
        "\n`target/fmu/SingleScan.fmu`, the single scan's system (`single_scan.ssp`) packed as one FMU, \
         in the same host at {} urad/s, where the camera's own step, half its window, is the container's \
         inner {inner} ms: P_fail with its 95 % interval at each host step, against the system's at {inner} ms \
         with Jacobi and held inputs on the same seeds, and whether every run's record (the receiver drawn, \
         whether and when it was found) is identical to the system's. Elsewhere the camera's own step \
         ({}) is not the container's inner step, which the camera's integration time does not change: \
         there the container would integrate at {inner} ms what the system integrates at its own step, not \
         a like-for-like comparison, so it is not made.\n\n\
         | host step [ms] | SingleScan.fmu: P_fail | 95 % interval | system at {inner} ms: P_fail | 95 % interval | run by run |\n\
         |---|---|---|---|---|---|",
        first.speed / URAD,
        others.join(", ")
    );
    for p in hosted {
        let same = if p.identical { "identical" } else { "differs" };
        let ((hp, hi), (sp, si)) = (percent(&p.p_fail), percent(&p.p_fail_system));
        let _ = writeln!(m, "| {} | {hp} | {hi} | {sp} | {si} | {same} |", p.host_step * 1e3);
    }
}

/// A proportion as the single-scan tables show it: its value and its 95 % interval, in %.
fn percent(p: &Proportion) -> (String, String) {
    (format!("{:.2} %", 100.0 * p.value), format!("[{:.2}, {:.2}] %", 100.0 * p.low, 100.0 * p.high))
}

/// docs/step-size.svg: mean establishment time and single-scan P_fail against the step.
pub fn plot(study: &Study, path: &Path) -> Result<()> {
    crate::plot::svg(path, (1100, 480), |root| {
        let (left, right) = root.split_horizontally(550);
        let times: Vec<f64> =
            study.sequences.iter().filter(|p| p.established.successes > 0).map(|p| p.mean_time).collect();
        let (lo, hi) = times.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &t| (l.min(t), h.max(t)));
        let mut chart = crate::plot::chart(&left, "Full acquisition: mean time of the last arm")
            .build_cartesian_2d((0.0008f64..0.25f64).log_scale(), (lo - 1.0)..(hi + 1.0))?;
        crate::plot::axes(
            &mut chart,
            ("communication step [s]", crate::plot::plain),
            ("time [s]", crate::plot::plain),
        )?;
        let palette = [[BLUE, CYAN, GREEN, BLACK], [RED, MAGENTA, RGBColor(230, 140, 0), RGBColor(120, 60, 0)]];
        let styles = ["arm", "constellation"].into_iter().zip(palette).flat_map(|(system, colours)| {
            Coupling::ALL.into_iter().zip(colours).map(move |(c, colour)| (system, c, colour))
        });
        for (system, coupling, colour) in styles {
            let points: Vec<(f64, f64)> = study
                .sequences
                .iter()
                .filter(|p| p.system == system && p.coupling == coupling && p.established.successes > 0)
                .map(|p| (p.step, p.mean_time))
                .collect();
            let label = format!("{system}, {}", coupling.name());
            chart
                .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        }
        crate::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;

        let mut chart = crate::plot::chart(&right, "Single scan, exact model: P_fail")
            .build_cartesian_2d((0.0008f64..0.25f64).log_scale(), (1e-4f64..1.0f64).log_scale())?;
        crate::plot::axes(
            &mut chart,
            ("communication step [s]", crate::plot::plain),
            ("P_fail [%]", crate::plot::percent),
        )?;
        for (speed, colours) in SPEEDS.into_iter().zip([[BLUE, CYAN], [RED, MAGENTA]]) {
            for (input_derivatives, colour) in [false, true].into_iter().zip(colours) {
                let points: Vec<(f64, Proportion)> = study
                    .scans
                    .iter()
                    .filter(|p| p.speed == speed && p.input_derivatives == input_derivatives)
                    .map(|p| (p.step, p.p_fail))
                    .collect();
                let how = if input_derivatives { "derivatives" } else { "held" };
                crate::plot::proportions(&mut chart, &points, colour, &format!("{} urad/s, {how}", speed / URAD))?;
            }
        }
        crate::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })
}

/// Computes the study and writes docs/step-size.md, its plot and data into `o.out`; returns the
/// report's path.
pub fn run(o: &StepStudyOptions, command: &str) -> Result<PathBuf> {
    let study = compute(o)?;
    std::fs::create_dir_all(&o.out).map_err(Error::io(format!("cannot create {}", o.out.display())))?;
    let md = o.out.join("step-size.md");
    output_files::write(&md, markdown(&study, o, command))?;
    plot(&study, &o.out.join("step-size.svg"))?;
    output_files::write(&o.out.join("step-size.json"), serde_json::to_string_pretty(&study)?)?;
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn proportion(successes: u64, trials: u64) -> Proportion {
        campaign::clopper_pearson(successes, trials)
    }

    #[test]
    fn the_hosted_scan_table_shows_every_host_step_against_the_system_and_names_a_difference() {
        let (own, other) = (proportion(5, 2000), proportion(6, 2000));
        let hosted: Vec<HostedScanPoint> = HOST_STEPS
            .into_iter()
            .map(|host_step| HostedScanPoint {
                speed: SPEEDS[1],
                host_step,
                p_fail: if host_step == 1.0 { other } else { own },
                p_fail_system: own,
                identical: host_step != 1.0,
            })
            .collect();
        let scan =
            |speed: f64, step: f64| ScanPoint { speed, step, camera_step: true, input_derivatives: false, p_fail: own };
        let slow = ScanSetup::design(crate::design::PaperController::Low, SPEEDS[0]).unwrap().camera_step();
        let scans = [scan(SPEEDS[0], slow), scan(SPEEDS[1], CONTAINER_INNER_STEP)];
        let mut m = String::new();
        hosted_scan_table(&mut m, &hosted, &scans);
        let rows: Vec<&str> = m.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| host")).collect();
        assert_eq!(rows.len(), HOST_STEPS.len(), "{m}");
        assert_eq!(rows[0], "| 10 | 0.25 % | [0.08, 0.58] % | 0.25 % | [0.08, 0.58] % | identical |");
        assert!(rows[4].starts_with("| 1000 | 0.30 % |") && rows[4].ends_with("| differs |"), "{}", rows[4]);
        // The speed hosted and the camera's own step at the other, which is not compared.
        assert!(m.contains("at 200 urad/s") && m.contains("(83.333 ms at 6 urad/s)"), "{m}");
        let mut none = String::new();
        hosted_scan_table(&mut none, &[], &scans);
        assert!(none.is_empty());
    }
}
