//! `lisa-acq bench`: speed comparisons run side by side, reported as ratios.
//!
//! Each comparison times two ways of doing the same work in alternating rounds on one thread
//! (after one unmeasured round each), so that whatever else the machine does affects both alike;
//! it reports the median time of each and the median, lowest and highest ratio over the rounds.

use anyhow::Result;
use attitude::{AxisDynamics, Jitter};
use attitude_control_variables as attitude_control;
use campaign::Experiment;
use nalgebra::SVector;
use std::path::Path;
use std::time::Instant;
use studies::single_scan::{Exact, Hsm, HsmCamera, ScanSetup};

use studies::design::PaperController;
use units::URAD;

struct Way<'a> {
    label: &'a str,
    work: Box<dyn FnMut() -> Result<()> + 'a>,
}

/// The median of `x` (the upper one of an even count).
pub(crate) fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

/// Times `a` and `b` over `rounds` alternating rounds and prints the comparison.
fn compare<'a>(what: &str, mut a: Way<'a>, mut b: Way<'a>, rounds: usize) -> Result<()> {
    // A first round unmeasured: tables and propagators are built on first use.
    (a.work)()?;
    (b.work)()?;
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        for (way, times) in [(&mut a, &mut ta), (&mut b, &mut tb)] {
            let started = Instant::now();
            (way.work)()?;
            times.push(started.elapsed().as_secs_f64());
        }
    }
    let ratios: Vec<f64> = ta.iter().zip(&tb).map(|(x, y)| x / y).collect();
    let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    let ratio = median(ratios);
    println!("{what}");
    println!("  {:<58} {:>10.3} ms per round", a.label, 1e3 * median(ta));
    println!("  {:<58} {:>10.3} ms per round", b.label, 1e3 * median(tb));
    println!("  ratio {ratio:.2} (rounds {rounds}: {lo:.2} to {hi:.2})\n");
    Ok(())
}

pub fn run(fmu_dir: &Path, rounds: usize) -> Result<()> {
    println!("Side-by-side timings on one thread; the ratio is the first way's time over the second's.\n");

    // 1. The attitude between grid points, as AttitudeControl and the HSM output it.
    let config = attitude_control::Variables::default().jitter_config()?;
    let dynamics = AxisDynamics::new(&config.controller)?;
    let jitter = Jitter::new(&config, 0.0)?;
    let offsets: Vec<f64> = (1..=1000).map(|k| k as f64 * 0.999e-5).collect();
    let x = SVector::<f64, 5>::from_element(1e-6);
    let u = SVector::<f64, 2>::from_element(1e-7);
    compare(
        "attitude at 1000 times between two 10 ms grid points",
        Way {
            label: "a matrix exponential per time (the former way)",
            work: Box::new(|| {
                for &t in &offsets {
                    let (phi, gamma) = dynamics.discretize(t);
                    std::hint::black_box(phi * x + gamma * u);
                }
                Ok(())
            }),
        },
        Way {
            label: "binary powers of the propagator (Jitter::at)",
            work: Box::new(|| {
                for &t in &offsets {
                    std::hint::black_box(jitter.at(t));
                }
                Ok(())
            }),
        },
        rounds,
    )?;

    // 2. An exact single-scan run with and without the light-time wait, at the constellation's
    //    200 urad/s, where the wait is longest in steps.
    let exact = |s: ScanSetup| Exact::new(s, fmu_dir.join("single_scan.ssp"), false);
    let runs = 20u64;
    let fast = exact(ScanSetup::design(PaperController::Low, 200.0 * URAD)?);
    let (mut open, mut delayed) = (fast.worker()?, fast.worker()?);
    delayed
        .system
        .set(&studies::naming::variable(&studies::systems::SingleScan::names().link, "propagation_delay"), true)?;
    compare(
        &format!("{runs} exact single scans through the FMUs, 200 urad/s"),
        Way {
            label: "FarFieldLink with propagation_delay: one light time more",
            work: Box::new(|| {
                (0..runs).try_for_each(|seed| fast.run(&mut delayed, seed).map(drop)).map_err(Into::into)
            }),
        },
        Way {
            label: "open loop, propagation_delay false (single_scan.ssp)",
            work: Box::new(|| (0..runs).try_for_each(|seed| fast.run(&mut open, seed).map(drop)).map_err(Into::into)),
        },
        rounds,
    )?;

    // 3. The exact model against the HSM on the same receivers, at Fig. 4's 50 mHz point.
    let s = ScanSetup::design(PaperController::Low, 6.0 * URAD)?;
    let (e, h) = (exact(s), Hsm(s));
    let mut worker = e.worker()?;
    compare(
        &format!("{runs} single scans at 6 urad/s, 50 mHz"),
        Way {
            label: "exact: four FMUs stepped by the master",
            work: Box::new(|| (0..runs).try_for_each(|seed| e.run(&mut worker, seed).map(drop)).map_err(Into::into)),
        },
        Way {
            label: "Hard Sphere Model",
            work: Box::new(|| (0..runs).try_for_each(|seed| h.run(&mut (), seed).map(drop)).map_err(Into::into)),
        },
        rounds,
    )?;
    Ok(())
}

/// Runs `path` (a system, or a container as a one-component system) with the master at `step`
/// to the system's stop time, with nothing watching.
fn simulate_untraced(path: &Path, step: f64) -> Result<()> {
    let mut system = master::simulate::load(path, &[], &[], master::Conformance::Lenient)?;
    let stop = system.stop_time.ok_or_else(|| anyhow::anyhow!("{} states no stop time", path.display()))?;
    let mut m = master::Master::new(&mut system, master::Jacobi::boxed(), step)?;
    m.stop_at(stop)?;
    m.initialize()?;
    m.run_until(Some(stop), &mut [])?;
    Ok(())
}

/// What a container costs its host beyond the system it runs: the arm's container stepped at
/// 100 ms by the master, as a system simulator would, against the master's own step loop over
/// the arm's system at its 2.5 ms, the container's inner step; both loaded anew each round.
pub fn containers(fmu_dir: &Path, rounds: usize) -> Result<()> {
    let (container, system) = (fmu_dir.join("Arm.fmu"), fmu_dir.join("arm.ssp"));
    let inner = master::System::load(&system, &[], &[], master::Conformance::Lenient)?
        .step_size
        .ok_or_else(|| anyhow::anyhow!("{} states no step", system.display()))?;
    compare(
        "the arm's acquisition, 300 s: its container in a host stepping at 100 ms, and its system",
        Way {
            label: "Arm.fmu stepped at 100 ms (its system at 2.5 ms inside)",
            work: Box::new(|| simulate_untraced(&container, 0.1)),
        },
        Way { label: "arm.ssp stepped by the master at 2.5 ms", work: Box::new(|| simulate_untraced(&system, inner)) },
        rounds,
    )
}

/// Runs of `e` per second on one thread, with one worker, timed on a second pass over the same
/// seeds: the worker is built, and the far field's table entries the runs look at computed
/// (each on first use, once per process), once per campaign, not per run.
fn runs_per_second<E: Experiment>(e: &E, runs: u64) -> Result<f64> {
    let mut worker = e.worker()?;
    let mut pass = || (0..runs).try_for_each(|seed| e.run(&mut worker, seed).map(drop));
    pass()?;
    let started = Instant::now();
    pass()?;
    Ok(runs as f64 / started.elapsed().as_secs_f64())
}

/// Campaign throughput: runs per second per core of every single-scan model at the speeds of
/// Fig. 5, the exact model with long steps against the base step; the speed-up from one to two
/// threads; the peak memory of campaigns of 1e4 and 1e5 runs.
pub fn campaigns(fmu_dir: &Path, exe: &Path, scale: f64) -> Result<()> {
    println!("Single-scan campaigns, 50 mHz controller at its design track width: runs/s on one thread");
    println!(
        "{:>14} {:>10} {:>14} {:>14} {:>14} {:>9}",
        "gamma urad/s", "HSM", "HSM camera", "exact long", "exact base", "long/base"
    );
    let n = |runs: f64| ((runs * scale).round() as u64).max(5);
    for g in [0.2, 6.0, 30.0, 200.0] {
        let s = ScanSetup::design(PaperController::Low, g * URAD)?;
        let exact = |long_steps| Exact::new(s, fmu_dir.join("single_scan.ssp"), long_steps);
        let hsm = runs_per_second(&Hsm(s), n(2000.0))?;
        let camera = runs_per_second(&HsmCamera(s), n(2000.0))?;
        let long = runs_per_second(&exact(true), n(1000.0))?;
        // The base step costs in proportion to the scan's duration, the longest at 0.2 urad/s.
        let base = runs_per_second(&exact(false), n(if g < 1.0 { 20.0 } else { 200.0 }))?;
        println!("{g:>14} {hsm:>10.0} {camera:>14.0} {long:>14.0} {base:>14.0} {:>9.1}", long / base);
    }

    let s = ScanSetup::design(PaperController::Low, 6.0 * URAD)?;
    let e = Exact::new(s, fmu_dir.join("single_scan.ssp"), true);
    let dir = tempfile::tempdir()?;
    let runs = n(4000.0);
    let mut took = [0.0; 2];
    for (k, threads) in [1, 2].into_iter().enumerate() {
        let started = Instant::now();
        campaign::execute::<_, studies::single_scan::Tally>(
            &e,
            runs,
            1,
            &dir.path().join(format!("t{threads}.jsonl")),
            threads,
        )?;
        took[k] = started.elapsed().as_secs_f64();
    }
    println!(
        "\nExact campaign of {runs} runs at 6 urad/s with long steps: {:.2} s on 1 thread, {:.2} s on 2: speed-up {:.2}",
        took[0],
        took[1],
        took[0] / took[1]
    );

    // The peak resident memory of whole `lisa-acq mc` processes, read from the kernel's
    // accounting of each finished child.
    println!("\nPeak memory of a whole `lisa-acq mc hsm --speed 200` process (2 threads)");
    for runs in [10_000u64, 100_000] {
        let results = dir.path().join(format!("m{runs}.jsonl"));
        let status = std::process::Command::new(exe)
            .args(["mc", "hsm", "--speed", "200", "--threads", "2", "--runs", &runs.to_string()])
            .arg("--results")
            .arg(&results)
            .stdout(std::process::Stdio::null())
            .status()?;
        anyhow::ensure!(status.success(), "lisa-acq mc failed: {status}");
        println!("  {runs:>7} runs: {:.1} MiB", peak_child_memory() / 1048576.0);
    }
    Ok(())
}

/// The largest peak resident set of the children waited for so far [bytes]: with one child
/// waited for at a time, each in turn larger, it is the last one's.
fn peak_child_memory() -> f64 {
    // SAFETY: getrusage writes into the struct it is given, here a zeroed one of the right type.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    usage.ru_maxrss as f64 * 1024.0
}
