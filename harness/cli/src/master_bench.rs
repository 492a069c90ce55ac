//! `lisa-acq bench master`: what a master itself costs per FMU step. A chain of pass-through C
//! FMUs (y = u, so the FMUs cost next to nothing) in one `.ssp`, once of FMI 2.0 ones
//! (`tests/foreign/passthrough.c`) and once of FMI 3.0 ones (`passthrough3.c`), is stepped with
//! Jacobi by lisa-acq (in process, and as the whole `simulate` command), by libcosim (its own
//! `simulate_until`, through libcosimpy) and by the loop a Python user writes with fmpy, in
//! alternating rounds. libcosim times the FMI 2.0 chain only: libcosimpy 0.0.6 imports FMI 1.0
//! and 2.0, and crashes (SIGSEGV) adding an FMI 3.0 FMU. Only the whole command's time includes
//! loading; the medians are printed as nanoseconds per FMU step and as ratios to lisa-acq's in
//! process on the FMI 2.0 chain, one reference for the whole table.

use crate::bench::median;
use anyhow::{Context, Result, bail};
use master::{Jacobi, Master, System};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use zip::write::SimpleFileOptions;

const PASSTHROUGH_H: &str = include_str!("../../../tests/foreign/passthrough.h");
const LIBCOSIM_PEER: &str = include_str!("master_bench/libcosim_peer.py");
const FMPY_PEER: &str = include_str!("master_bench/fmpy_peer.py");

/// One standard's pass-through FMU: how it is built and packed, and which peers can run it.
struct Standard {
    name: &'static str,
    /// For the peer script, which picks fmpy's FMU2Slave or FMU3Slave by it.
    version: u8,
    /// The C source and the header of the refused functions it includes, by file name.
    c: (&'static str, &'static str),
    refused: (&'static str, &'static str),
    xml: &'static str,
    identifier: &'static str,
    /// The binaries/ folder of x86-64 Linux, which the standards name differently.
    platform: &'static str,
    fmpy_slave: &'static str,
    libcosim: bool,
}

const STANDARDS: [Standard; 2] = [
    Standard {
        name: "FMI 2.0",
        version: 2,
        c: ("passthrough.c", include_str!("../../../tests/foreign/passthrough.c")),
        refused: ("refused.h", include_str!("../../../tests/foreign/refused.h")),
        xml: include_str!("../../../tests/foreign/passthrough.xml"),
        identifier: "PassThrough",
        platform: "linux64",
        fmpy_slave: "FMU2Slave",
        libcosim: true,
    },
    Standard {
        name: "FMI 3.0",
        version: 3,
        c: ("passthrough3.c", include_str!("../../../tests/foreign/passthrough3.c")),
        refused: ("refused3.h", include_str!("../../../tests/foreign/refused3.h")),
        xml: include_str!("../../../tests/foreign/passthrough3.xml"),
        identifier: "PassThrough3",
        platform: "x86_64-linux",
        fmpy_slave: "FMU3Slave",
        libcosim: false,
    },
];
pub struct MasterBench {
    /// Pass-through FMUs in the chain.
    pub components: usize,
    /// Simulated time of lisa-acq's and libcosim's runs [s]; fmpy's loop runs a tenth of it.
    pub seconds: f64,
    /// Communication step [s].
    pub step: f64,
    pub rounds: usize,
    /// A Python with fmpy and libcosimpy.
    pub python: PathBuf,
    /// Time libcosim and fmpy too (otherwise only lisa-acq's two figures).
    pub peers: bool,
}

pub fn run(o: &MasterBench) -> Result<()> {
    if o.components < 2 {
        bail!("a chain needs at least 2 components, got {}", o.components);
    }
    let dir = tempfile::tempdir()?;
    let headers = python_output(
        &o.python,
        "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))",
        &[],
    )?;
    let mut chains = Vec::new();
    for s in &STANDARDS {
        let fmu = build_passthrough(dir.path(), headers.trim(), s)?;
        chains.push((s, chain(dir.path(), &fmu, s, o)?, fmu));
    }
    let fmpy_seconds = o.seconds / 10.0;
    let per_fmu_step = |elapsed: f64, seconds: f64| elapsed / ((seconds / o.step).round() * o.components as f64) * 1e9;

    // Per standard: lisa-acq in process, the whole command, libcosim, fmpy.
    let mut times = vec![<[Vec<f64>; 4]>::default(); STANDARDS.len()];
    for _ in 0..o.rounds {
        for ((s, ssp, fmu), [ours, process, cosim, fmpy]) in chains.iter().zip(&mut times) {
            ours.push(per_fmu_step(lisa_acq(ssp, o.seconds)?, o.seconds));
            process.push(per_fmu_step(lisa_acq_process(ssp, o.seconds, dir.path())?, o.seconds));
            if !o.peers {
                continue;
            }
            if s.libcosim {
                let args = [ssp.display().to_string(), o.seconds.to_string()];
                cosim.push(per_fmu_step(python(&o.python, LIBCOSIM_PEER, &args)?, o.seconds));
            }
            let args = [
                fmu.display().to_string(),
                o.components.to_string(),
                fmpy_seconds.to_string(),
                o.step.to_string(),
                s.version.to_string(),
            ];
            fmpy.push(per_fmu_step(python(&o.python, FMPY_PEER, &args)?, fmpy_seconds));
        }
    }
    println!(
        "Master overhead: a chain of {} pass-through C FMUs (tests/foreign/passthrough.c, passthrough3.c), Jacobi, \
         {} ms steps, median of {} rounds\n",
        o.components,
        o.step * 1e3,
        o.rounds
    );
    println!("| master | simulated | ns per FMU step | time / lisa-acq FMI 2.0 in process |");
    println!("| --- | --- | --- | --- |");
    let mut rows = Vec::new();
    for (s, [ours, process, cosim, fmpy]) in STANDARDS.iter().zip(times) {
        let name = s.name;
        rows.push((format!("lisa-acq, {name} (in process, Master::run_until)"), o.seconds, median(ours)));
        rows.push((
            format!("lisa-acq simulate, {name} (the whole command: start, unpack, load, trace)"),
            o.seconds,
            median(process),
        ));
        if o.peers && s.libcosim {
            rows.push((format!("libcosim, {name} (libcosimpy, simulate_until)"), o.seconds, median(cosim)));
        }
        if o.peers {
            rows.push((format!("fmpy ({}, a Python loop)", s.fmpy_slave), fmpy_seconds, median(fmpy)));
        }
    }
    let reference = rows[0].2;
    for (who, seconds, ns) in rows {
        println!("| {who} | {seconds} s | {ns:.0} | {:.1} |", ns / reference);
    }
    Ok(())
}

/// What a run of an FMU that logs at every step costs in memory: tests/foreign's integrator built
/// to log one message (with terminal escapes) per step, simulated by whole `lisa-acq` processes
/// (`exe`) over 10^5 and 10^6 steps; the peak resident memory of each, which the log book keeps
/// bounded. `python` finds the FMI headers fmpy ships.
pub fn logging(python: &Path, exe: &Path) -> Result<()> {
    let dir = tempfile::tempdir()?;
    let headers =
        python_output(python, "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))", &[])?;
    std::fs::write(dir.path().join("integrator.c"), include_str!("../../../tests/foreign/integrator.c"))?;
    let so = dir.path().join("Integrator.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2", "-DLOG_EVERY_STEP"])
        .arg(format!("-I{}", headers.trim()))
        .arg(dir.path().join("integrator.c"))
        .arg("-o")
        .arg(&so)
        .output()
        .with_context(|| format!("cannot run the C compiler '{cc}' (set CC)"))?;
    if !built.status.success() {
        bail!("{cc} could not build integrator.c: {}", String::from_utf8_lossy(&built.stderr));
    }
    let fmu = dir.path().join("Integrator.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu)?);
    zip.start_file("modelDescription.xml", SimpleFileOptions::default())?;
    zip.write_all(include_str!("../../../tests/foreign/modelDescription.xml").as_bytes())?;
    zip.start_file("binaries/linux64/Integrator.so", SimpleFileOptions::default())?;
    zip.write_all(&std::fs::read(&so)?)?;
    zip.finish()?;
    println!("Peak memory of a whole `lisa-acq simulate` of an FMU that logs one message per step");
    for steps in [100_000u64, 1_000_000] {
        let child = Command::new(exe)
            .arg("simulate")
            .arg(&fmu)
            .args(["--step", "0.001", "--stop", &(steps / 1000).to_string(), "--trace-interval", "100", "--trace"])
            .arg(dir.path().join("t.csv"))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()?;
        let (ok, peak) = peak_of(child)?;
        anyhow::ensure!(ok, "lisa-acq simulate failed");
        println!("  {steps:>9} steps: {:.1} MiB", peak / 1048576.0);
    }
    Ok(())
}

/// Waits for `child`; whether it exited with 0, and its own peak resident memory [bytes] (the
/// kernel's accounting of that one process, not of every child so far).
fn peak_of(child: std::process::Child) -> Result<(bool, f64)> {
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid out-parameter.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is our child, not yet waited for (`child` is never waited on after this);
    // `status` and `usage` are writable.
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    anyhow::ensure!(reaped == pid, "cannot wait for process {pid}");
    Ok((libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0, usage.ru_maxrss as f64 * 1024.0))
}

/// Compiles standard `s`'s pass-through FMU against the FMI headers fmpy ships (in `headers`)
/// and packs it.
fn build_passthrough(dir: &Path, headers: &str, s: &Standard) -> Result<PathBuf> {
    for (name, text) in [s.c, s.refused, ("passthrough.h", PASSTHROUGH_H)] {
        std::fs::write(dir.join(name), text)?;
    }
    let so = dir.join(format!("{}.so", s.identifier));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2"])
        .arg(format!("-I{headers}"))
        .arg(dir.join(s.c.0))
        .arg("-o")
        .arg(&so)
        .output()
        .with_context(|| format!("cannot run the C compiler '{cc}' (set CC)"))?;
    if !built.status.success() {
        bail!("{cc} could not build {}: {}", s.c.0, String::from_utf8_lossy(&built.stderr));
    }
    let fmu = dir.join(format!("{}.fmu", s.identifier));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu)?);
    zip.start_file("modelDescription.xml", SimpleFileOptions::default())?;
    zip.write_all(s.xml.as_bytes())?;
    zip.start_file(format!("binaries/{}/{}.so", s.platform, s.identifier), SimpleFileOptions::default())?;
    zip.write_all(&std::fs::read(&so)?)?;
    zip.finish()?;
    Ok(fmu)
}

/// `<identifier>.ssp`: p1.y -> p2.u -> ... -> pN, with the step as an OSP annotation libcosim reads.
fn chain(dir: &Path, fmu: &Path, s: &Standard, o: &MasterBench) -> Result<PathBuf> {
    let mut ssd = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" name=\"chain\" version=\"1.0\">\n  \
         <ssd:System name=\"chain\">\n    <ssd:Elements>\n",
    );
    for i in 1..=o.components {
        // The first one's input is not connected, so it is not declared.
        let input = if i > 1 { "<ssd:Connector name=\"u\" kind=\"input\"><ssc:Real/></ssd:Connector>" } else { "" };
        ssd += &format!(
            "      <ssd:Component name=\"p{i}\" source=\"resources/{}.fmu\"><ssd:Connectors>{input}\
             <ssd:Connector name=\"y\" kind=\"output\"><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>\n",
            s.identifier
        );
    }
    ssd += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for i in 1..o.components {
        ssd += &format!(
            "      <ssd:Connection startElement=\"p{i}\" startConnector=\"y\" endElement=\"p{}\" endConnector=\"u\"/>\n",
            i + 1
        );
    }
    ssd += &format!(
        "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{}\">\
         <ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm>\
         <osp:FixedStepAlgorithm baseStepSize=\"{}\"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>\
         </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
        o.seconds, o.step
    );
    let ssp = dir.join(format!("{}.ssp", s.identifier));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&ssp)?);
    zip.start_file("SystemStructure.ssd", SimpleFileOptions::default())?;
    zip.write_all(ssd.as_bytes())?;
    zip.start_file(format!("resources/{}.fmu", s.identifier), SimpleFileOptions::default())?;
    zip.write_all(&std::fs::read(fmu)?)?;
    zip.finish()?;
    Ok(ssp)
}

/// Seconds lisa-acq's step loop takes over the chain, loading and initialization not counted.
fn lisa_acq(ssp: &Path, seconds: f64) -> Result<f64> {
    let mut system = System::load(ssp, &[], &[], master::Conformance::Strict)?;
    let step = system.step_size.context("the chain gives its step")?;
    let mut m = Master::new(&mut system, Jacobi::boxed(), step)?;
    m.stop_at(seconds)?;
    m.initialize()?;
    let started = Instant::now();
    m.run_until(Some(seconds), &mut [])?;
    Ok(started.elapsed().as_secs_f64())
}

/// Seconds the whole `lisa-acq simulate` command takes over the chain, with a trace of its
/// first and last point.
fn lisa_acq_process(ssp: &Path, seconds: f64, dir: &Path) -> Result<f64> {
    let started = Instant::now();
    let out = Command::new(std::env::current_exe()?)
        .arg("simulate")
        .arg(ssp)
        .arg("--trace")
        .arg(dir.join("trace.csv"))
        .args(["--trace-interval", &seconds.to_string()])
        .output()?;
    if !out.status.success() {
        bail!("lisa-acq simulate failed on the chain: {}", String::from_utf8_lossy(&out.stderr).trim());
    }
    Ok(started.elapsed().as_secs_f64())
}

/// Runs a peer's script and reads the seconds it prints.
fn python(python: &Path, script: &str, args: &[String]) -> Result<f64> {
    let out = python_output(python, script, args)?;
    let last = out.lines().last().unwrap_or("").trim();
    last.parse().with_context(|| format!("the peer's last line is '{last}', not its time"))
}

fn python_output(python: &Path, script: &str, args: &[String]) -> Result<String> {
    let out = Command::new(python).arg("-c").arg(script).args(args).output().with_context(|| {
        format!("cannot run {} (a Python with fmpy and libcosimpy; tests/run makes target/test-venv)", python.display())
    })?;
    if !out.status.success() {
        bail!(
            "{} failed (it needs fmpy and libcosimpy; tests/run makes target/test-venv): {}",
            python.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}
