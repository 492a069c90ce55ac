//! `lisa_acq._native`: the studies library for Python. Arguments in (SI units), the library's
//! own functions, results out as dicts and NumPy arrays; `lisa_acq/` shapes the API around it.
//! Every call that steps FMUs or runs campaigns releases the GIL, so that a Dask worker's event
//! loop and heartbeats go on while a shard computes.

#![forbid(unsafe_code)]

use campaign::{Ledger as ResultsLedger, Proportion};
use master::trace::{Column, Table, Trace};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyString};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use studies::design::{Choice as _, JitterMode, PaperController, ScanModel};
use studies::single_scan::{Campaign, Scan, ScanRecord, ScanWorker, Tally};

/// The `lisa_acq` exception named after what failed (`lisa_acq/_errors.py` defines them): the
/// master's, a campaign's or a study's error, looked through to the failure at its bottom.
fn error(e: impl Into<studies::Error>) -> PyErr {
    let e = e.into();
    raise(class_of(&e), e.to_string())
}

/// An argument refused: `lisa_acq.OptionError`, also a `ValueError`.
fn option_error(message: impl std::fmt::Display) -> PyErr {
    raise("OptionError", message.to_string())
}

/// Checks the numbers of a call against `studies::options::NUMBERS`, the table `lisa-acq`'s
/// value parsers check with, before anything else of the call is done.
fn numbers(given: &[(&str, Option<f64>)]) -> PyResult<()> {
    for &(name, x) in given {
        studies::options::check_some(name, x).map_err(error)?;
    }
    Ok(())
}

/// Checks `x` (SI) as the option `name` of `studies::options::NUMBERS`; `OptionError` if it is
/// out of range: what every function taking the keyword does first.
#[pyfunction]
fn check_number(name: &str, x: f64) -> PyResult<f64> {
    if !studies::options::NUMBERS.iter().any(|n| n.name == name) {
        return Err(option_error(format!("{name} is no number option")));
    }
    studies::options::check(name, x).map_err(error)
}

fn raise(class: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let class = py.import("lisa_acq._errors").and_then(|m| m.getattr(class));
        match class.and_then(|c| Ok(c.cast_into::<pyo3::types::PyType>()?)) {
            Ok(class) => PyErr::from_type(class, message),
            Err(missing) => missing,
        }
    })
}

fn class_of(e: &studies::Error) -> &'static str {
    use studies::Error as S;
    match e {
        S::Master(m) => master_class(m),
        S::Campaign(c) => campaign_class(c),
        S::Option(_) | S::Model(_) => "OptionError",
        S::Output(_) | S::Io { .. } => "FileError",
        S::Study(_) => "Error",
        S::Within { error, .. } => class_of(error),
    }
}

fn master_class(e: &master::Error) -> &'static str {
    use master::Error as M;
    match e {
        M::Fmu(_) | M::Call { .. } => "FmuError",
        M::SystemFile(_) => "SystemFileError",
        M::Setting(_) => "OptionError",
        M::Run(_) => "SimulationError",
        M::Output(_) | M::Io { .. } => "FileError",
    }
}

/// A container refused or not written, named as the master's errors are.
fn packaging_error(e: packaging::Error) -> PyErr {
    use packaging::Error as P;
    let class = match &e {
        P::System(m) => master_class(m),
        P::Container(container_description::Error::Master(m)) => master_class(m),
        P::Container(_) => "SystemFileError",
        P::Output(_) | P::Io { .. } => "FileError",
        P::Missing(_) | P::Binary(_) | P::Tool(_) => "Error",
    };
    raise(class, e.to_string())
}

fn campaign_class(e: &campaign::Error) -> &'static str {
    use campaign::Error as C;
    match e {
        C::Results(_) | C::Locked(_) | C::Incomplete { .. } | C::Io { .. } => "ResultsError",
        C::Size(_) => "OptionError",
        C::Interrupted => "Error",
        C::Experiment(_) | C::Run { .. } => {
            e.experiment().and_then(|x| x.downcast_ref::<studies::Error>()).map_or("Error", class_of)
        }
    }
}

fn coupling(gauss_seidel: bool, input_derivatives: bool) -> master::Coupling {
    master::Coupling { gauss_seidel, input_derivatives }
}

/// `set=` of the Python API as the master takes it: (`component.variable`, value) pairs, each
/// value a bool, int, float or str, typed as Python types it (numpy scalars arrive as Python's).
fn settings(py: Python<'_>, given: Vec<(String, Py<PyAny>)>) -> PyResult<Vec<master::Setting>> {
    given
        .into_iter()
        .map(|(path, value)| {
            let value = value.bind(py);
            let value = if value.is_instance_of::<PyBool>() {
                master::Value::Boolean(value.extract()?)
            } else if value.is_instance_of::<PyInt>() {
                // The narrowest of the master's integers that holds it; the variable's type decides the rest.
                let wide: i128 = value
                    .extract()
                    .map_err(|_| option_error(format!("set {path}: {value} is beyond a 64-bit integer")))?;
                i32::try_from(wide)
                    .map(master::Value::Integer)
                    .or_else(|_| i64::try_from(wide).map(master::Value::Int64))
                    .or_else(|_| u64::try_from(wide).map(master::Value::UInt64))
                    .map_err(|_| option_error(format!("set {path}: {value} is beyond a 64-bit integer")))?
            } else if value.is_instance_of::<PyFloat>() {
                master::Value::Real(value.extract()?)
            } else if value.is_instance_of::<PyString>() {
                master::Value::String(value.extract()?)
            } else if value.is_instance_of::<PyBytes>() {
                master::Value::Binary(value.extract()?)
            } else {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "set {path}: a {} value; give a bool, int, float, str or bytes",
                    value.get_type().name()?
                )));
            };
            master::Setting::at(&path, value).map_err(error)
        })
        .collect()
}

/// Steps `path` (a `.fmu`, `.ssp` or `.ssd`) with the fixed-step master; returns the trace, the
/// time and every output as a column, and what the run did.
#[pyfunction]
#[pyo3(signature = (path, stop=None, step=None, sets=Vec::new(), stop_when=Vec::new(), fmu_dirs=Vec::new(),
                    trace_interval=None, gauss_seidel=false, input_derivatives=false, strict=false))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    path: PathBuf,
    stop: Option<f64>,
    step: Option<f64>,
    sets: Vec<(String, Py<PyAny>)>,
    stop_when: Vec<String>,
    fmu_dirs: Vec<PathBuf>,
    trace_interval: Option<f64>,
    gauss_seidel: bool,
    input_derivatives: bool,
    strict: bool,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    numbers(&[("stop", stop), ("step", step), ("trace_interval", trace_interval)])?;
    let o = master::simulate::SimulationOptions {
        path,
        fmu_dirs,
        settings: settings(py, sets)?,
        coupling: coupling(gauss_seidel, input_derivatives),
        step,
        stop,
        trace_interval,
        trace_after_inputs: false,
        stop_when,
        conformance: master::Conformance::strict_if(strict),
    };
    let s =
        py.detach(|| master::simulate::simulate(&o, |system, every| Ok(Trace::table(system, every)))).map_err(error)?;
    let columns = table(py, s.trace)?;
    let info = PyDict::new(py);
    info.set_item("system", s.system)?;
    info.set_item("time", s.time)?;
    info.set_item("steps", s.steps)?;
    info.set_item("step", s.step)?;
    info.set_item("ended", s.why)?;
    info.set_item("warnings", s.warnings)?;
    Ok((columns, info))
}

/// Packs `system` as a container into `out` (`lisa-acq container`), its binary taken from the
/// container `binary_from` (one the package carries); returns the model identifier, the number
/// of variables and what was not exposed.
#[pyfunction]
#[pyo3(signature = (system, out, binary_from, fmi_version=2, model_identifier=None, step=None, sets=Vec::new(),
                    fmu_dirs=Vec::new(), gauss_seidel=false, input_derivatives=false, strict=false))]
#[allow(clippy::too_many_arguments)]
fn container(
    py: Python<'_>,
    system: PathBuf,
    out: PathBuf,
    binary_from: PathBuf,
    fmi_version: u8,
    model_identifier: Option<String>,
    step: Option<f64>,
    sets: Vec<(String, Py<PyAny>)>,
    fmu_dirs: Vec<PathBuf>,
    gauss_seidel: bool,
    input_derivatives: bool,
    strict: bool,
) -> PyResult<(String, usize, Vec<String>)> {
    let standard = match fmi_version {
        2 => master::Standard::Fmi2,
        3 => master::Standard::Fmi3,
        v => return Err(option_error(format!("fmi_version {v}: a container is FMI 2 or 3"))),
    };
    let o = packaging::container::ContainerOptions {
        system,
        fmu_dirs,
        settings: settings(py, sets)?,
        coupling: coupling(gauss_seidel, input_derivatives),
        step,
        standard,
        model_identifier,
        conformance: master::Conformance::strict_if(strict),
    };
    let packed = py
        .detach(|| {
            let binary = packaging::container::binary_of(&binary_from)?;
            packaging::container::write_with(&o, binary, &binary_from.display().to_string(), &out)
        })
        .map_err(packaging_error)?;
    Ok((packed.model_identifier, packed.variables, packed.left_out))
}

/// A trace's columns by name, "time" first: NumPy arrays, Strings as lists of str, integers
/// wider than 32 bits as lists of int, Binary as lists of bytes.
fn table(py: Python<'_>, t: Table) -> PyResult<Bound<'_, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("time", t.time.into_pyarray(py))?;
    for (name, column) in t.columns {
        match column {
            Column::Real(v) => out.set_item(name, v.into_pyarray(py))?,
            Column::Integer(v) => out.set_item(name, v.into_pyarray(py))?,
            Column::Boolean(v) => out.set_item(name, v.into_pyarray(py))?,
            Column::String(v) => out.set_item(name, v)?,
            // Python ints hold every width; bytes are Python's Binary.
            Column::WideInteger(v) => out.set_item(name, v)?,
            Column::Binary(v) => out.set_item(name, v.into_iter().map(|b| PyBytes::new(py, &b)).collect::<Vec<_>>())?,
        }
    }
    Ok(out)
}

/// The complete acquisition of every arm of `system` (`lisa-acq run`); returns the summary as
/// JSON: the geometry and timeline of every arm, the chosen track widths, when it ended.
#[pyfunction]
#[pyo3(signature = (system, seed=1, sets=Vec::new(), fmu_dirs=Vec::new(), as_written=false, sigma_n=None,
                    step=None, stop=None, gauss_seidel=false, input_derivatives=false, trace=None,
                    trace_interval=0.01, plot=None, strict=false))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    system: PathBuf,
    seed: u64,
    sets: Vec<(String, Py<PyAny>)>,
    fmu_dirs: Vec<PathBuf>,
    as_written: bool,
    sigma_n: Option<f64>,
    step: Option<f64>,
    stop: Option<f64>,
    gauss_seidel: bool,
    input_derivatives: bool,
    trace: Option<PathBuf>,
    trace_interval: f64,
    plot: Option<PathBuf>,
    strict: bool,
) -> PyResult<String> {
    numbers(&[("sigma_n", sigma_n), ("step", step), ("stop", stop), ("trace_interval", Some(trace_interval))])?;
    let setup = studies::run::Setup {
        system,
        fmu_dirs,
        settings: settings(py, sets)?,
        seed,
        as_written,
        sigma_n: sigma_n.unwrap_or(PaperController::Low.paper().rms),
        coupling: coupling(gauss_seidel, input_derivatives),
        step,
        stop,
        conformance: master::Conformance::strict_if(strict),
    };
    py.detach(|| -> studies::Result<String> {
        let prepared = studies::run::Prepared::new(&setup)?;
        let (step, stop) = (prepared.step, prepared.stop);
        let chosen: BTreeMap<String, f64> = prepared.chosen.iter().cloned().collect();
        let run = prepared.run(trace.as_deref().map(|p| (p, trace_interval)))?;
        if let Some(path) = &plot {
            run.svg(path)?;
        }
        Ok(serde_json::json!({
            "summary": run.summary,
            "track_widths": chosen,
            "step": step,
            "stop": stop,
            "end": run.end,
            "established": run.established(),
        })
        .to_string())
    })
    .map_err(error)
}

/// The analytical model for one configuration (`lisa-acq analytic`), as JSON.
#[pyfunction]
#[pyo3(signature = (controller, speed, attitude_fmu, sigma_n=None, track_width=None, rd=None, sigma_uc=None,
                    confidence=None, arms=3))]
#[allow(clippy::too_many_arguments)]
fn analyse(
    py: Python<'_>,
    controller: &str,
    speed: f64,
    attitude_fmu: PathBuf,
    sigma_n: Option<f64>,
    track_width: Option<f64>,
    rd: Option<f64>,
    sigma_uc: Option<f64>,
    confidence: Option<f64>,
    arms: u32,
) -> PyResult<String> {
    numbers(&[
        ("speed", Some(speed)),
        ("sigma_n", sigma_n),
        ("track_width", track_width),
        ("rd", rd),
        ("sigma_uc", sigma_uc),
        ("confidence", confidence),
    ])?;
    let inputs = studies::analytic::Inputs {
        controller: controller.parse::<PaperController>().map_err(option_error)?,
        speed,
        sigma_n,
        track_width,
        rd,
        sigma_uc: sigma_uc.unwrap_or_else(studies::design::sigma_uc),
        confidence: confidence.unwrap_or_else(studies::design::confidence),
        arms,
        attitude_fmu,
    };
    py.detach(|| studies::analytic::analyse(&inputs).and_then(|a| Ok(serde_json::to_string(&a)?))).map_err(error)
}

/// R_d of the camera and link defaults at scan speed `speed`, a window's path being
/// `window_path` [rad] (Fig. 3).
#[pyfunction]
#[pyo3(signature = (speed, window_path=1e-6))]
fn radius_of_detection(speed: f64, window_path: f64) -> PyResult<f64> {
    numbers(&[("speed", Some(speed)), ("window_path", Some(window_path))])?;
    studies::radius::Sensor::defaults().and_then(|s| s.rd(speed, window_path)).map_err(error)
}

#[pyfunction]
fn p_fail_two_track(track_width: f64, rd: f64, sigma_n: f64) -> f64 {
    acquisition::analytic::p_fail_two_track(track_width, rd, sigma_n)
}

#[pyfunction]
fn p_fail(track_width: f64, rd: f64, sigma_n: f64, pairs: i32) -> f64 {
    acquisition::analytic::p_tot(track_width, rd, sigma_n, pairs)
}

#[pyfunction]
fn track_width_for(p_fail: f64, rd: f64, sigma_n: f64, pairs: i32) -> Option<f64> {
    acquisition::analytic::track_width_for(p_fail, rd, sigma_n, pairs)
}

#[pyfunction]
fn single_scan_time(sigma_uc: f64, track_width: f64, speed: f64) -> f64 {
    acquisition::analytic::single_scan_time(sigma_uc, track_width, speed)
}

#[pyfunction]
fn scan_region_time(scan_radius: f64, track_width: f64, speed: f64) -> f64 {
    acquisition::analytic::scan_region_time(scan_radius, track_width, speed)
}

#[pyfunction]
fn multi_scan_time(single_scan_time: f64, confidence: f64, p_fail: f64) -> f64 {
    acquisition::analytic::multi_scan_time(single_scan_time, confidence, p_fail)
}

#[pyfunction]
fn optimum(rd: f64, sigma_n: f64, sigma_uc: f64, speed: f64, confidence: f64, pairs: i32) -> (f64, f64, f64) {
    acquisition::Configuration { rd, sigma_n, sigma_uc, speed, confidence, pairs }.optimum()
}

#[pyfunction]
fn gamma_minus(rd: f64, tau_half: f64) -> f64 {
    acquisition::analytic::gamma_minus(rd, tau_half)
}

#[pyfunction]
fn gamma_plus(sigma_uc: f64, tau_0: f64) -> f64 {
    acquisition::analytic::gamma_plus(sigma_uc, tau_0)
}

#[pyfunction]
fn regime(speed: f64, gamma_minus: f64, gamma_plus: f64) -> u8 {
    acquisition::analytic::regime(speed, gamma_minus, gamma_plus)
}

#[pyfunction]
fn parallel_search_time(arms: u32, single_scan_time: f64) -> f64 {
    acquisition::analytic::parallel_search_time(arms, single_scan_time)
}

/// A single-scan campaign as Python states it (`lisa_acq.campaign`'s arguments, a dict).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct Spec {
    model: String,
    controller: String,
    speed: f64,
    track_width: Option<f64>,
    sigma_uc: f64,
    confidence: f64,
    jitter: String,
    system: PathBuf,
    long_steps: bool,
}

impl Spec {
    fn campaign(&self) -> PyResult<Campaign> {
        let bad = option_error;
        Ok(Campaign {
            model: self.model.parse::<ScanModel>().map_err(bad)?,
            controller: self.controller.parse::<PaperController>().map_err(bad)?,
            speed: self.speed,
            track_width: self.track_width,
            sigma_uc: self.sigma_uc,
            confidence: self.confidence,
            jitter: self.jitter.parse::<JitterMode>().map_err(bad)?,
            system: self.system.clone(),
            long_steps: self.long_steps,
        })
    }
}

/// Every record, by run.
type Records = BTreeMap<u64, ScanRecord>;

/// A finished campaign: its statistics and its records in run order, as a dict.
fn outcome<'py>(py: Python<'py>, records: Records, computed: u64) -> PyResult<Bound<'py, PyDict>> {
    let mut tally = Tally::default();
    for (run, r) in &records {
        campaign::Fold::add(&mut tally, *run, r);
    }
    let s = tally.summary();
    let proportion = |p: Proportion| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("successes", p.successes)?;
        d.set_item("trials", p.trials)?;
        d.set_item("value", p.value)?;
        d.set_item("low", p.low)?;
        d.set_item("high", p.high)?;
        Ok(d)
    };
    let out = PyDict::new(py);
    out.set_item("p_fail", proportion(s.p_fail)?)?;
    out.set_item("outside", proportion(s.outside)?)?;
    out.set_item("mean_time", s.mean_time)?;
    out.set_item("computed", computed)?;
    let columns = PyDict::new(py);
    let pick = |f: fn(&ScanRecord) -> f64| records.values().map(f).collect::<Vec<f64>>();
    columns.set_item("run", records.keys().copied().collect::<Vec<u64>>().into_pyarray(py))?;
    columns.set_item("receiver_x", pick(|r| r.receiver[0]).into_pyarray(py))?;
    columns.set_item("receiver_y", pick(|r| r.receiver[1]).into_pyarray(py))?;
    columns.set_item("inside", records.values().map(|r| r.inside).collect::<Vec<bool>>().into_pyarray(py))?;
    columns.set_item("detected", records.values().map(|r| r.detected).collect::<Vec<bool>>().into_pyarray(py))?;
    columns.set_item("time", pick(|r| r.time.unwrap_or(f64::NAN)).into_pyarray(py))?;
    out.set_item("records", columns)?;
    Ok(out)
}

/// Runs, or resumes from `results`, a campaign on `threads` local threads (`lisa-acq mc`).
#[pyfunction]
fn campaign_local<'py>(
    py: Python<'py>,
    spec: Spec,
    runs: u64,
    seed: u64,
    results: PathBuf,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let campaign = spec.campaign()?;
    campaign.check(runs, threads).map_err(error)?;
    let experiment = campaign.experiment().map_err(error)?;
    let mut ledger =
        py.detach(|| ResultsLedger::<ScanRecord, Records>::open(&experiment, runs, seed, &results)).map_err(error)?;
    // The campaign runs beside this thread, which looks for signals (a notebook's interrupt, Ctrl-C)
    // between short waits without the GIL: an interrupt stops it after the chunks under way.
    let interrupt = AtomicBool::new(false);
    let done = std::thread::scope(|scope| -> PyResult<Result<(), campaign::Error>> {
        let worker =
            scope.spawn(|| campaign::complete_with(&experiment, &mut ledger, threads, &mut Vec::new(), &interrupt));
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(20)));
            if let Err(signal) = py.check_signals() {
                interrupt.store(true, Ordering::Relaxed);
                let _ = worker.join();
                return Err(signal);
            }
        }
        Ok(worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    })?;
    done.map_err(error)?;
    let computed = ledger.computed();
    outcome(py, ledger.finish().map_err(error)?, computed)
}

/// A campaign's results file, held open (and locked) by the process that hands out shards and
/// merges what comes back.
#[pyclass]
struct Ledger {
    experiment: Scan,
    ledger: Option<ResultsLedger<ScanRecord, Records>>,
}

impl Ledger {
    fn open(&mut self) -> PyResult<&mut ResultsLedger<ScanRecord, Records>> {
        self.ledger.as_mut().ok_or_else(|| raise("ResultsError", "the ledger is closed".into()))
    }
}

#[pymethods]
impl Ledger {
    #[new]
    fn new(py: Python<'_>, spec: Spec, runs: u64, seed: u64, results: PathBuf) -> PyResult<Ledger> {
        let campaign = spec.campaign()?;
        // The threads are the cluster's, not this process's.
        campaign.check(runs, 1).map_err(error)?;
        let experiment = campaign.experiment().map_err(error)?;
        let ledger = py.detach(|| ResultsLedger::open(&experiment, runs, seed, &results)).map_err(error)?;
        Ok(Ledger { experiment, ledger: Some(ledger) })
    }

    /// The runs not done yet, ascending.
    fn missing<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<u64>>> {
        Ok(self.open()?.missing().into_pyarray(py))
    }

    /// Adds a shard's lines (`compute_shard`'s text), each checked before it counts; appended
    /// to the file and flushed.
    fn add(&mut self, lines: &str) -> PyResult<()> {
        let experiment = &self.experiment;
        let ledger = self.ledger.as_mut().ok_or_else(|| raise("ResultsError", "the ledger is closed".into()))?;
        ledger
            .add_json_lines(experiment, lines)
            .map_err(|e| error(studies::Error::from(e).within("a shard's lines refused")))
    }

    /// The runs added since the ledger was opened.
    #[getter]
    fn computed(&mut self) -> PyResult<u64> {
        Ok(self.open()?.computed())
    }

    /// The finished campaign; the file is unlocked.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ledger = self.ledger.take().ok_or_else(|| raise("ResultsError", "the ledger is closed".into()))?;
        let computed = ledger.computed();
        outcome(py, ledger.finish().map_err(error)?, computed)
    }

    /// Unlocks the file without finishing: what was added stays in it.
    fn close(&mut self) {
        self.ledger = None;
    }
}

thread_local! {
    /// The experiment and worker of the last shard this thread computed: a worker's loaded FMUs
    /// serve every shard of its campaign.
    static WORKER: RefCell<Option<(Campaign, Scan, ScanWorker)>> = const { RefCell::new(None) };
}

/// Computes runs `runs` of the campaign `spec` seeded `seed`, in this process; returns them as a
/// results file's lines.
#[pyfunction]
fn compute_shard(py: Python<'_>, spec: Spec, seed: u64, runs: Vec<u64>) -> PyResult<String> {
    let campaign = spec.campaign()?;
    py.detach(|| {
        WORKER.with(|cell| -> studies::Result<String> {
            let mut cell = cell.borrow_mut();
            if cell.as_ref().is_none_or(|(c, _, _)| *c != campaign) {
                *cell = None;
                let experiment = campaign.experiment()?;
                let worker = campaign::Experiment::worker(&experiment)?;
                *cell = Some((campaign, experiment, worker));
            }
            let (_, experiment, worker) = cell.as_mut().expect("set above");
            Ok(campaign::to_json_lines(&campaign::compute(experiment, worker, seed, runs)?)?)
        })
    })
    .map_err(error)
}

/// Drops the experiment this thread keeps for its shards (its loaded FMUs).
#[pyfunction]
fn forget_worker() {
    WORKER.with(|cell| *cell.borrow_mut() = None);
}

/// Checks a campaign's options as `lisa-acq mc` does (`Campaign::check`), naming the first out of
/// its range as Python spells it; nothing runs.
#[pyfunction]
fn check_campaign(spec: Spec, runs: u64, threads: usize) -> PyResult<()> {
    spec.campaign()?.check(runs, threads).map_err(error)
}

/// The default name of a campaign's results file, as `lisa-acq mc` names it (speed in urad/s,
/// track width in urad).
#[pyfunction]
#[pyo3(signature = (model, controller, speed_urad, track_width_urad, jitter, runs, seed, base_steps))]
#[allow(clippy::too_many_arguments)]
fn results_name(
    model: &str,
    controller: &str,
    speed_urad: f64,
    track_width_urad: Option<f64>,
    jitter: &str,
    runs: u64,
    seed: u64,
    base_steps: bool,
) -> PyResult<String> {
    let bad = option_error;
    Ok(studies::single_scan::results_name(
        model.parse::<ScanModel>().map_err(bad)?,
        controller.parse::<PaperController>().map_err(bad)?,
        speed_urad,
        track_width_urad,
        jitter.parse::<JitterMode>().map_err(bad)?,
        runs,
        seed,
        base_steps,
    ))
}

/// The seed of run `index` of a campaign seeded `seed`.
#[pyfunction]
fn run_seed(seed: u64, index: u64) -> u64 {
    campaign::run_seed(seed, index)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("URAD", units::URAD)?;
    m.add("SCAN_MODELS", ScanModel::ALL.iter().map(|m| m.key()).collect::<Vec<_>>())?;
    m.add("DESIGN_P_FAIL", acquisition::analytic::DESIGN_P_FAIL)?;
    m.add("DESIGN_PAIRS", acquisition::analytic::DESIGN_PAIRS)?;
    m.add("SIGMA_UC", studies::design::sigma_uc())?;
    m.add("CONFIDENCE", studies::design::confidence())?;
    m.add("PAPER_SIGMA_N", (PaperController::Low.paper().rms, PaperController::Mid.paper().rms))?;
    // The number options of the table and the functions taking each, for the tests that
    // enumerate them.
    let table: Vec<(&str, Vec<&str>)> = studies::options::NUMBERS.iter().map(|n| (n.name, n.python.to_vec())).collect();
    m.add("NUMBER_OPTIONS", table)?;
    m.add_class::<Ledger>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(container, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(analyse, m)?)?;
    m.add_function(wrap_pyfunction!(radius_of_detection, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_local, m)?)?;
    m.add_function(wrap_pyfunction!(compute_shard, m)?)?;
    m.add_function(wrap_pyfunction!(run_seed, m)?)?;
    m.add_function(wrap_pyfunction!(check_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(check_number, m)?)?;
    m.add_function(wrap_pyfunction!(results_name, m)?)?;
    m.add_function(wrap_pyfunction!(forget_worker, m)?)?;
    for f in [
        wrap_pyfunction!(p_fail_two_track, m)?,
        wrap_pyfunction!(p_fail, m)?,
        wrap_pyfunction!(track_width_for, m)?,
        wrap_pyfunction!(single_scan_time, m)?,
        wrap_pyfunction!(scan_region_time, m)?,
        wrap_pyfunction!(multi_scan_time, m)?,
        wrap_pyfunction!(optimum, m)?,
        wrap_pyfunction!(gamma_minus, m)?,
        wrap_pyfunction!(gamma_plus, m)?,
        wrap_pyfunction!(regime, m)?,
        wrap_pyfunction!(parallel_search_time, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
