//! `lisa-acq bench master`: what a master itself costs per FMU step. A chain of pass-through C
//! FMUs (`tests/foreign/passthrough.c`, y = u, so the FMUs cost next to nothing) in one `.ssp`
//! is stepped with Jacobi by lisa-acq (in process, and as the whole `simulate` command), by
//! libcosim (its own `simulate_until`, through libcosimpy) and by the loop a Python user writes
//! with fmpy, in alternating rounds. Only the whole command's time includes loading; the medians
//! are printed as nanoseconds per FMU step and as ratios to lisa-acq's.

use crate::bench::median;
use anyhow::{Context, Result, bail};
use master::{Jacobi, Master, System};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use zip::write::SimpleFileOptions;

const PASSTHROUGH_C: &str = include_str!("../../../tests/foreign/passthrough.c");
const REFUSED_H: &str = include_str!("../../../tests/foreign/refused.h");
const PASSTHROUGH_XML: &str = include_str!("../../../tests/foreign/passthrough.xml");
const LIBCOSIM_PEER: &str = include_str!("master_bench/libcosim_peer.py");
const FMPY_PEER: &str = include_str!("master_bench/fmpy_peer.py");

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
    let fmu = build_passthrough(dir.path(), &o.python)?;
    let ssp = chain(dir.path(), &fmu, o)?;
    let fmpy_seconds = o.seconds / 10.0;
    let per_fmu_step = |elapsed: f64, seconds: f64| elapsed / ((seconds / o.step).round() * o.components as f64) * 1e9;

    let (mut ours, mut process, mut cosim, mut fmpy) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..o.rounds {
        ours.push(per_fmu_step(lisa_acq(&ssp, o.seconds)?, o.seconds));
        process.push(per_fmu_step(lisa_acq_process(&ssp, o.seconds, dir.path())?, o.seconds));
        if !o.peers {
            continue;
        }
        let args = [ssp.display().to_string(), o.seconds.to_string()];
        cosim.push(per_fmu_step(python(&o.python, LIBCOSIM_PEER, &args)?, o.seconds));
        let args = [fmu.display().to_string(), o.components.to_string(), fmpy_seconds.to_string(), o.step.to_string()];
        fmpy.push(per_fmu_step(python(&o.python, FMPY_PEER, &args)?, fmpy_seconds));
    }
    let (ours, process) = (median(ours), median(process));
    println!(
        "Master overhead: a chain of {} pass-through C FMUs (tests/foreign/passthrough.c), Jacobi, {} ms steps, \
         median of {} rounds\n",
        o.components,
        o.step * 1e3,
        o.rounds
    );
    println!("| master | simulated | ns per FMU step | time / lisa-acq's |");
    println!("| --- | --- | --- | --- |");
    let mut rows = vec![
        ("lisa-acq (in process, Master::run_until)", o.seconds, ours),
        ("lisa-acq simulate (the whole command: start, unpack, load, trace)", o.seconds, process),
    ];
    if o.peers {
        rows.push(("libcosim (libcosimpy, simulate_until)", o.seconds, median(cosim)));
        rows.push(("fmpy (FMU2Slave, a Python loop)", fmpy_seconds, median(fmpy)));
    }
    for (who, seconds, ns) in rows {
        println!("| {who} | {seconds} s | {ns:.0} | {:.1} |", ns / ours);
    }
    Ok(())
}

/// Compiles the pass-through FMU against the FMI 2.0 headers fmpy ships and packs it.
fn build_passthrough(dir: &Path, python: &Path) -> Result<PathBuf> {
    let headers =
        python_output(python, "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))", &[])?;
    for (name, text) in [("passthrough.c", PASSTHROUGH_C), ("refused.h", REFUSED_H)] {
        std::fs::write(dir.join(name), text)?;
    }
    let so = dir.join("PassThrough.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2"])
        .arg(format!("-I{}", headers.trim()))
        .arg(dir.join("passthrough.c"))
        .arg("-o")
        .arg(&so)
        .output()
        .with_context(|| format!("cannot run the C compiler '{cc}' (set CC)"))?;
    if !built.status.success() {
        bail!("{cc} could not build passthrough.c: {}", String::from_utf8_lossy(&built.stderr));
    }
    let fmu = dir.join("PassThrough.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu)?);
    zip.start_file("modelDescription.xml", SimpleFileOptions::default())?;
    zip.write_all(PASSTHROUGH_XML.as_bytes())?;
    zip.start_file("binaries/linux64/PassThrough.so", SimpleFileOptions::default())?;
    zip.write_all(&std::fs::read(&so)?)?;
    zip.finish()?;
    Ok(fmu)
}

/// `chain.ssp`: p1.y -> p2.u -> ... -> pN, with the step as an OSP annotation libcosim reads.
fn chain(dir: &Path, fmu: &Path, o: &MasterBench) -> Result<PathBuf> {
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
            "      <ssd:Component name=\"p{i}\" source=\"resources/PassThrough.fmu\"><ssd:Connectors>{input}\
             <ssd:Connector name=\"y\" kind=\"output\"><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>\n"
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
    let ssp = dir.join("chain.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&ssp)?);
    zip.start_file("SystemStructure.ssd", SimpleFileOptions::default())?;
    zip.write_all(ssd.as_bytes())?;
    zip.start_file("resources/PassThrough.fmu", SimpleFileOptions::default())?;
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
