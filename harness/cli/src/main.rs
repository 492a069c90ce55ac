//! `lisa-acq`: the command line of the project.

mod analytic_report;
mod args;
mod bench;
mod design_report;
mod jitter_report;
mod link_report;
mod master_bench;
mod mc;
mod rd_report;
mod reproduce;
mod run;
mod simulate;

use studies::design::{JitterMode, PaperController};
use studies::single_scan::Campaign;

use anyhow::{Context, Result};
use args::*;
use clap::Parser;
use std::path::{Path, PathBuf};

/// Where cargo put this executable, and with it the FMU libraries (target/release).
fn exe_dir() -> Result<PathBuf> {
    Ok(std::env::current_exe()
        .context("cannot locate the lisa-acq executable")?
        .parent()
        .context("executable has no directory")?
        .to_path_buf())
}

/// The container's binary: the newer of the portable build's (where `lisa-acq package` made it)
/// and the native one next to this executable, so that a stale build is never packed beside a
/// description it would refuse.
fn container_library() -> Result<PathBuf> {
    let exe = exe_dir()?;
    let portable = exe.parent().and_then(|t| t.parent()).map(packaging::portable::built_dir);
    let modified = |p: &PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let candidates = portable.into_iter().chain([exe.clone()]).map(|d| d.join(packaging::container::LIBRARY));
    Ok(candidates
        .filter_map(|l| modified(&l).map(|m| (m, l)))
        .max_by_key(|(m, _)| *m)
        .map_or_else(|| exe.join(packaging::container::LIBRARY), |(_, l)| l))
}

/// A directory beside target/release: `target/<name>`.
fn target_dir(name: &str) -> Result<PathBuf> {
    let exe = exe_dir()?;
    Ok(exe.parent().map(|t| t.join(name)).unwrap_or_else(|| name.into()))
}

/// Default directory for plots: target/figures.
fn figures_dir() -> Result<PathBuf> {
    target_dir("figures")
}

/// Prints each line as a warning on stderr.
fn warn_all(lines: &[String]) {
    for line in lines {
        eprintln!("warning: {line}");
    }
}

fn main() -> std::process::ExitCode {
    // Backtraces only when asked for here, never because RUST_BACKTRACE, which other Rust
    // programs read, happens to be set: anyhow reads RUST_LIB_BACKTRACE first.
    let verbose = std::env::args_os().skip(1).take_while(|a| a != "--").any(|a| a == "-v" || a == "--verbose")
        || std::env::var_os("LISA_ACQ_BACKTRACE").is_some_and(|v| v == "1");
    // SAFETY: the first statement of main that touches the environment, before any thread starts,
    // so no other thread reads or writes it meanwhile.
    unsafe { std::env::set_var("RUST_LIB_BACKTRACE", if verbose { "1" } else { "0" }) };
    // A bug must still end with a message and a plain failure status, never a raw panic.
    std::panic::set_hook(Box::new(|info| eprintln!("lisa-acq: internal error (a bug; please report it): {info}")));
    match std::panic::catch_unwind(cli) {
        Ok(Ok(())) => std::process::ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("Error: {e:?}");
            std::process::ExitCode::FAILURE
        }
        Err(_) => std::process::ExitCode::from(2),
    }
}

/// Set when lisa-acq itself ends the process (an interrupt), so that [`at_exit`] does not take
/// that for a component's exit.
static ENDING_OURSELVES: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Runs at every `exit()` of the process, ours or an FMU's. A component that calls `exit()`
/// inside a step would otherwise end lisa-acq with the status it chose (0 too), no trace and no
/// word: here the run in progress is said not to have completed, and the unpacked FMUs and
/// unfinished outputs are removed, whatever the status. (abort() and signals that kill bypass
/// exit handlers: their leftovers stay.)
extern "C" fn at_exit() {
    master::archive::remove_all();
    output_files::remove_all();
    if master::run_in_progress() && !ENDING_OURSELVES.load(std::sync::atomic::Ordering::SeqCst) {
        let said = b"lisa-acq: a component ended the process during the run (exit() called from an FMU); \
                     the run did not complete\n";
        // SAFETY: writes a static buffer to the standard error descriptor, then ends the process
        // at once: the exit handlers already run and the FMU's own state are not touched again.
        unsafe {
            libc::write(libc::STDERR_FILENO, said.as_ptr().cast(), said.len());
            libc::_exit(1);
        }
    }
}

fn cli() -> Result<()> {
    // Like any Unix tool, end quietly when the reader of our output (`| head`) goes away.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    // SAFETY: registers a function of this program that lives as long as the process.
    if unsafe { libc::atexit(at_exit) } != 0 {
        anyhow::bail!("cannot install the exit handler");
    }
    // Interrupted (SIGINT, SIGTERM, SIGHUP): leave no unpacked FMUs behind. Campaign results are
    // flushed line by line, so nothing finished is lost.
    ctrlc::set_handler(|| {
        ENDING_OURSELVES.store(true, std::sync::atomic::Ordering::SeqCst);
        master::archive::remove_all();
        output_files::remove_all();
        eprintln!("lisa-acq: interrupted");
        std::process::exit(130);
    })
    .context("cannot install the signal handler")?;
    match Cli::parse().command {
        Command::Package { out, out3, lib_dir, native } => {
            let exe_dir = exe_dir()?;
            // target/release/lisa-acq -> target/fmu
            let target = exe_dir.parent().context("the executable is not inside a cargo target directory")?;
            let out3 = out3.unwrap_or_else(|| out.as_ref().map_or_else(|| target.join("fmu3"), |o| o.join("fmi3")));
            let out = out.unwrap_or_else(|| target.join("fmu"));
            let lib_dir = match lib_dir {
                Some(dir) => dir,
                None if native => exe_dir.clone(),
                None => {
                    match target
                        .parent()
                        .context("no workspace above the target directory")
                        .and_then(|w| Ok(packaging::portable::build(w)?))
                    {
                        Ok(dir) => dir,
                        Err(e) => {
                            eprintln!(
                                "warning: the portable build failed: {e:#}\nwarning: packing the native libraries of {} instead; \
                             each FMU's line below says which glibc it needs",
                                exe_dir.display()
                            );
                            exe_dir.clone()
                        }
                    }
                }
            };
            for packed in packaging::package_all(&lib_dir, &out, &out3)? {
                match packed.needs {
                    None => println!("wrote {}", packed.path.display()),
                    Some(needs) => {
                        let beyond = needs.beyond_floor();
                        println!("wrote {}: {}", packed.path.display(), needs.summary());
                        if !beyond.is_empty() {
                            eprintln!("warning: {} is not portable: {}", packed.path.display(), beyond.join(", "));
                        }
                    }
                }
            }
        }
        Command::Jitter { controller, duration, seed, out } => {
            let controllers: Vec<PaperController> = match controller {
                None => PaperController::ALL.to_vec(),
                Some(c) => vec![c],
            };
            let fmu = target_dir("fmu")?.join("AttitudeControl.fmu");
            jitter_report::run(&fmu, &controllers, duration, seed, &out.map_or_else(figures_dir, Ok)?)?;
        }
        Command::Run {
            system,
            settings,
            seed,
            as_written,
            sigma_n,
            master,
            trace,
            trace_interval,
            plot,
            summary,
            write_system,
        } => {
            let fmu_dir = master.fmu_dir.clone().map_or_else(|| target_dir("fmu"), Ok)?;
            let trace = trace.map_or_else(|| target_dir("run").map(|d| d.join("trace.csv")), Ok)?;
            let plot = plot.map_or_else(|| figures_dir().map(|d| d.join("run.svg")), Ok)?;
            let system = system.unwrap_or_else(|| fmu_dir.join("constellation.ssp"));
            run::run(&run::RunCommand {
                setup: studies::run::Setup {
                    system,
                    coupling: master.coupling(),
                    fmu_dirs: master.fmu_dir.into_iter().collect(),
                    settings,
                    seed,
                    as_written,
                    sigma_n: urad(sigma_n),
                    step: master.step,
                    stop: master.stop,
                    conformance: master::Conformance::strict_if(master.strict),
                },
                trace: Some((trace, trace_interval)),
                plot: Some(plot),
                summary,
                write_system,
            })?;
        }
        Command::Container {
            system,
            out,
            fmi_version,
            model_identifier,
            settings,
            algorithm,
            input_derivatives,
            step,
            fmu_dir,
            strict,
            lib_dir,
        } => {
            let library = match lib_dir {
                Some(dir) => dir.join(packaging::container::LIBRARY),
                None => container_library()?,
            };
            let options = packaging::container::ContainerOptions {
                system,
                fmu_dirs: fmu_dir.into_iter().collect(),
                settings,
                coupling: master::Coupling {
                    gauss_seidel: matches!(algorithm, args::AlgorithmChoice::GaussSeidel),
                    input_derivatives,
                },
                step,
                standard: if fmi_version == "3" { master::Standard::Fmi3 } else { master::Standard::Fmi2 },
                model_identifier,
                conformance: master::Conformance::strict_if(strict),
            };
            let packed = packaging::container::write(&options, &library, &out)?;
            println!(
                "wrote {}: container {} of {} variables, {}",
                packed.path.display(),
                packed.model_identifier,
                packed.variables,
                packed.needs.summary()
            );
            if !packed.left_out.is_empty() {
                eprintln!("note: not exposed ({}):", packed.left_out.len());
                for why in &packed.left_out {
                    eprintln!("  {why}");
                }
            }
        }
        Command::Simulate { path, settings, master, trace, trace_interval, trace_after_inputs, stop_when } => {
            simulate::simulate(&simulate::SimulateCommand {
                simulation: master::simulate::SimulationOptions {
                    path,
                    coupling: master.coupling(),
                    fmu_dirs: master.fmu_dir.into_iter().collect(),
                    settings,
                    step: master.step,
                    stop: master.stop,
                    trace_interval,
                    trace_after_inputs,
                    stop_when,
                    conformance: master::Conformance::strict_if(master.strict),
                },
                trace,
            })?
        }
        Command::Design {
            controller,
            p_fail,
            confidence_level,
            speeds,
            region,
            jitter,
            quick,
            no_sensitivity,
            robust: _,
            nominal,
            sigma_n_range,
            tau_range,
            exclude_no_jitter,
            seed,
            threads,
            out,
            system,
        } => {
            // Every option is checked before --out is made.
            let set = studies::scan_design::UncertaintySet::new(&sigma_n_range, &tau_range, !exclude_no_jitter)
                .map_err(|e| anyhow::anyhow!(e.cli()))?;
            if jitter == JitterMode::Frozen {
                anyhow::bail!("--jitter frozen: the exact model runs the platform jitter or none");
            }
            let out = out.map_or_else(|| target_dir("design"), Ok)?;
            output_files::check_dir("--out", &out)?;
            let default_speeds: &[f64] =
                if quick { &[30.0, 200.0] } else { &[1.0, 3.0, 6.0, 10.0, 30.0, 100.0, 200.0] };
            design_report::run(
                &studies::scan_design::DesignOptions {
                    controllers: controller.map_or(PaperController::ALL.to_vec(), |c| vec![c]),
                    target: p_fail,
                    level: confidence_level,
                    speeds: if speeds.is_empty() { default_speeds.to_vec() } else { speeds }
                        .into_iter()
                        .map(urad)
                        .collect(),
                    sigma_uc: urad(region.sigma_uc),
                    confidence: region.confidence,
                    sampling: if quick {
                        studies::scan_design::Sampling::quick()
                    } else {
                        studies::scan_design::Sampling::full()
                    },
                    seed,
                    threads: threads.map_or_else(all_cores, |t| t as usize),
                    system: system
                        .unwrap_or_else(|| target_dir("fmu").map(|d| d.join("single_scan.ssp")).unwrap_or_default()),
                    campaigns: out.join("campaigns"),
                    jitter,
                    robust: (!nominal).then_some(set),
                    sensitivity: !no_sensitivity,
                },
                &out,
            )?
        }
        Command::Analytic { controller, speed, sigma_n, track_width, rd, region, arms } => {
            analytic_report::run(&studies::analytic::Inputs {
                controller,
                speed: urad(speed),
                sigma_n: sigma_n.map(urad),
                track_width: track_width.map(urad),
                rd: rd.map(urad),
                sigma_uc: urad(region.sigma_uc),
                confidence: region.confidence,
                arms,
                attitude_fmu: target_dir("fmu")?.join("AttitudeControl.fmu"),
            })?
        }
        Command::Mc {
            model,
            controller,
            speed,
            track_width,
            region,
            jitter,
            runs,
            seed,
            threads,
            results,
            system,
            base_steps,
        } => {
            let fmu_dir = target_dir("fmu")?;
            let results = match results {
                Some(r) => r,
                None => target_dir("mc")?.join(studies::single_scan::results_name(
                    model,
                    controller,
                    speed,
                    track_width,
                    jitter,
                    runs,
                    seed,
                    base_steps,
                )),
            };
            // Before the results file is read for its system: a FIFO would block that read.
            campaign::check_results("--results", &results)?;
            // The system a results file was started with (in Python, say), if it is still there;
            // else the packaged one.
            let system = match system {
                Some(s) => s,
                None => match campaign::recorded_system(&results).filter(|s| s.is_file()) {
                    Some(recorded) => {
                        eprintln!("note: system {} (the one {} names)", recorded.display(), results.display());
                        recorded
                    }
                    None => fmu_dir.join("single_scan.ssp"),
                },
            };
            output_files::check(&[("--results", &results)], std::slice::from_ref(&system))?;
            mc::run(&mc::McCommand {
                campaign: Campaign {
                    model,
                    controller,
                    speed: urad(speed),
                    track_width: track_width.map(urad),
                    sigma_uc: urad(region.sigma_uc),
                    confidence: region.confidence,
                    jitter,
                    system,
                    long_steps: !base_steps,
                },
                runs,
                seed,
                threads: threads.map_or_else(all_cores, |t| t as usize),
                results,
            })?;
        }
        Command::Reproduce { figures, runs, quick, out, seed, threads } => {
            let out = out.map_or_else(|| target_dir("reproduce"), Ok)?;
            output_files::check_dir("--out", &out)?;
            reproduce::run(&studies::figures::ReproduceOptions {
                out,
                quick,
                runs,
                figures,
                threads: threads.map_or_else(all_cores, |t| t as usize),
                seed,
                fmu_dir: target_dir("fmu")?,
            })?
        }
        Command::Rd { sigma, window_path, at, out } => {
            let (sigma, at): (Vec<f64>, Vec<f64>) =
                (sigma.into_iter().map(urad).collect(), at.into_iter().map(urad).collect());
            rd_report::run(&sigma, urad(window_path), &at, &out.map_or_else(figures_dir, Ok)?)?
        }
        Command::Bench { what, rounds, master_rounds, components, seconds, step, python, no_peers, scale } => {
            if matches!(what, BenchChoice::All | BenchChoice::Models) {
                bench::run(&target_dir("fmu")?, rounds as usize)?;
            }
            if matches!(what, BenchChoice::All | BenchChoice::Logging) {
                master_bench::logging(&python, &std::env::current_exe()?)?;
            }
            if matches!(what, BenchChoice::All | BenchChoice::Containers) {
                bench::containers(&target_dir("fmu")?, master_rounds as usize)?;
            }
            if matches!(what, BenchChoice::All | BenchChoice::Campaigns) {
                bench::campaigns(&target_dir("fmu")?, &std::env::current_exe()?, scale)?;
            }
            if matches!(what, BenchChoice::All | BenchChoice::Master) {
                master_bench::run(&master_bench::MasterBench {
                    components: components as usize,
                    seconds,
                    step,
                    rounds: master_rounds as usize,
                    python,
                    peers: !no_peers,
                })?;
            }
        }
        Command::Steps { out, campaigns, arm_runs, open_arm_runs, constellation_runs, scan_runs, seed, threads } => {
            output_files::check_dir("--out", &out)?;
            output_files::check_dir("--campaigns", &campaigns)?;
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let report = studies::step_study::run(
                &studies::step_study::StepStudyOptions {
                    fmu_dir: target_dir("fmu")?,
                    out,
                    campaigns,
                    arm_runs,
                    open_arm_runs,
                    constellation_runs,
                    scan_runs,
                    seed,
                    threads: threads.map_or_else(all_cores, |t| t as usize),
                },
                &command,
            )?;
            println!("wrote {}", report.display());
        }
        Command::Html { report, out } => {
            let out = out.unwrap_or_else(|| report.with_extension("html"));
            output_files::check(&[("--out", &out)], std::slice::from_ref(&report))?;
            let markdown =
                std::fs::read_to_string(&report).with_context(|| format!("cannot read {}", report.display()))?;
            let dir = report.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let page = studies::report_html::render(&markdown, "lisa-acq reproduction", dir)?;
            output_files::write(&out, page)?;
            println!("wrote {}", out.display());
        }
        Command::Systems { out } => {
            output_files::check_dir("--out", &out)?;
            for (file, text) in studies::systems::all() {
                let path = out.join(file);
                output_files::write(&path, text)?;
                println!("wrote {}", path.display());
            }
        }
        Command::Link { lib_dir } => link_report::print(&lib_dir.map_or_else(exe_dir, Ok)?)?,
    }
    Ok(())
}
