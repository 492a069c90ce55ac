//! The scan design an architect should fly, found with the exact model (`lisa-acq design`): per
//! scan speed, the track width that minimises the mean search time T_ms (Eq. multi_scan) with the
//! exact model's P_fail, subject to its upper confidence bound staying at or below the target;
//! beside the paper's analytic design (the width of an analytical 4.55 % by Eq. P_tot), the
//! effective R_d that makes Eq. P_tot reproduce the exact P_fail, and the sensitivity of the
//! chosen design to +-10 % in the parameters that set it.
//!
//! The search. Every width is evaluated on the same runs (common random numbers: run i draws the
//! same receiver and the same jitter whatever the width), so that neighbouring widths differ by
//! what the width does, not by sampling. Whether a width is allowed is decided by sequential
//! sampling: its runs are doubled from `Sampling::first` until the Clopper-Pearson interval lies
//! wholly below the target (allowed) or wholly above it (not), or `Sampling::most` runs leave it
//! undecided (not allowed: its upper bound exceeds the target). The largest allowed width is found
//! by bisection; T_ms is then minimised by golden-section search between 70 % of it and it (T_ms
//! grows as 1/D_t below its optimum); the chosen width and the analytic one are evaluated until
//! their upper bound lies within `Sampling::precision` of the estimate. Peeking at the interval
//! at every doubling makes a decision's error a little larger than the interval's nominal 2.5 %.

use crate::design::{JitterMode, PaperController, ScanModel};
use crate::plot::Pattern;
use crate::radius::Sensor;
use crate::single_scan::{Campaign, Exact, ScanSetup, Tally};
use crate::systems::SingleScan;
use acquisition::analytic::{multi_scan_time, p_tot, single_scan_time, DESIGN_PAIRS};
use anyhow::{bail, Context, Result};
use campaign::clopper_pearson_at;
use plotters::prelude::*;
use serde::Serialize;
use std::cell::Cell;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use units::URAD;

/// What to design.
#[derive(Debug, Clone)]
pub struct DesignOptions {
    /// The controllers to design for.
    pub controllers: Vec<PaperController>,
    /// The allowed P_fail.
    pub target: f64,
    /// The two-sided level of the Clopper-Pearson interval whose upper bound must stay at or
    /// below the target.
    pub level: f64,
    /// Objective speeds gamma [rad/s].
    pub speeds: Vec<f64>,
    /// sigma_uc [rad].
    pub sigma_uc: f64,
    /// F of the scan region.
    pub confidence: f64,
    /// The sample sizes.
    pub sampling: Sampling,
    /// The campaigns' seed.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
    /// The single-scan system.
    pub system: PathBuf,
    /// Where the campaigns are kept (resumable).
    pub campaigns: PathBuf,
    /// How the jitter enters (the platform's; off for the check against 2 R_d).
    pub jitter: JitterMode,
    /// Whether the sensitivity of the best design is computed.
    pub sensitivity: bool,
}

/// The sample sizes of a search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sampling {
    /// The runs a width's decision starts with.
    pub first: u64,
    /// The most runs a decision takes.
    pub most: u64,
    /// The runs of each width the golden-section search compares.
    pub compare: u64,
    /// How far a reported upper bound may lie above its estimate.
    pub precision: f64,
    /// The most runs a reported width takes.
    pub report_most: u64,
    /// Bisection steps for the largest allowed width.
    pub bisections: u32,
    /// Golden-section steps for the minimum of T_ms.
    pub golden: u32,
}

impl Sampling {
    /// Enough that every reported bound lies within 0.2 percentage points of its estimate.
    pub fn full() -> Sampling {
        Sampling {
            first: 1000,
            most: 64_000,
            compare: 16_000,
            precision: 0.002,
            report_most: 400_000,
            bisections: 7,
            golden: 7,
        }
    }

    /// Sized for CI.
    pub fn quick() -> Sampling {
        Sampling { first: 100, most: 400, compare: 200, precision: 0.03, report_most: 800, bisections: 2, golden: 2 }
    }
}

/// One width evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Evaluation {
    /// D_t [rad].
    pub track_width: f64,
    /// The runs.
    pub runs: u64,
    /// Misses among the receivers inside R_uc.
    pub misses: u64,
    /// The receivers inside R_uc.
    pub inside: u64,
    /// The estimate misses / inside.
    pub p_fail: f64,
    /// The interval's lower bound.
    pub low: f64,
    /// The interval's upper bound.
    pub high: f64,
    /// T_ms with the estimate [s].
    pub t_ms: f64,
}

/// The paper's analytic design at one speed, and what the exact model finds of it.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Analytic {
    /// The width of an analytical P_fail of `DESIGN_P_FAIL` (Eq. P_tot) [rad].
    pub track_width: f64,
    /// Eq. P_tot there.
    pub p_fail: f64,
    /// T_ms with Eq. P_tot's P_fail [s].
    pub t_ms: f64,
    /// The exact model at that width.
    pub exact: Evaluation,
}

/// The effective R_d: the R_d with which Eq. P_tot gives the exact P_fail at the analytic
/// design width, with the interval of the exact P_fail's interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct EffectiveRd {
    /// R_d [rad] (None where the exact P_fail lies beyond what Eq. P_tot reaches).
    pub value: Option<f64>,
    /// From the upper bound of P_fail (a smaller R_d).
    pub low: Option<f64>,
    /// From the lower bound.
    pub high: Option<f64>,
}

/// The design at one speed.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedDesign {
    /// gamma [rad/s].
    pub speed: f64,
    /// The camera's R_d at gamma [rad].
    pub rd: f64,
    /// The paper's sigma_n of the controller [rad].
    pub sigma_n: f64,
    /// The analytic design.
    pub analytic: Analytic,
    /// The largest width whose exact P_fail is allowed [rad].
    pub largest_allowed: f64,
    /// The exact design: the width of least T_ms among the allowed, evaluated to the precision.
    pub exact: Evaluation,
    /// Every width the search evaluated, in order.
    pub evaluations: Vec<Evaluation>,
    /// The effective R_d.
    pub effective_rd: EffectiveRd,
}

impl SpeedDesign {
    /// T_ms of the analytic design with its exact P_fail, less the exact design's: the search
    /// time the exact design saves [s].
    pub fn saving(&self) -> f64 {
        self.analytic.exact.t_ms - self.exact.t_ms
    }
}

/// The chosen design with one parameter changed.
#[derive(Debug, Clone, Serialize)]
pub struct Sensitivity {
    /// The parameter, as the report names it.
    pub parameter: String,
    /// Its factor (0.9 or 1.1).
    pub factor: f64,
    /// The exact P_fail at the chosen design's width, evaluated to the reported precision.
    pub at_design: Evaluation,
    /// The design found again with the change.
    pub redesigned: Evaluation,
}

/// The designs of one controller.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerDesign {
    /// The controller.
    pub controller: PaperController,
    /// Per speed.
    pub speeds: Vec<SpeedDesign>,
    /// The speed of least exact T_ms: the design to fly.
    pub best: usize,
    /// The best design's sensitivity.
    pub sensitivity: Vec<Sensitivity>,
}

/// A whole design, as data.
#[derive(Debug, Clone, Serialize)]
pub struct Design {
    /// The allowed P_fail.
    pub target: f64,
    /// The interval's level.
    pub level: f64,
    /// sigma_uc [rad].
    pub sigma_uc: f64,
    /// F.
    pub confidence: f64,
    /// The sample sizes.
    pub sampling: Sampling,
    /// The seed.
    pub seed: u64,
    /// Per controller.
    pub controllers: Vec<ControllerDesign>,
    /// The exact runs this design computed; the others its campaigns held already.
    pub computed: u64,
}

/// The misses among the receivers inside R_uc of the first `runs` runs at a width: what the
/// search asks of a model. Run i must be the same whatever the width (common random numbers).
pub trait Trials {
    /// (misses, inside) of runs 0..`runs` at `track_width` [rad].
    fn count(&mut self, track_width: f64, runs: u64) -> Result<(u64, u64)>;
}

impl<F: FnMut(f64, u64) -> Result<(u64, u64)>> Trials for F {
    fn count(&mut self, track_width: f64, runs: u64) -> Result<(u64, u64)> {
        self(track_width, runs)
    }
}

/// What the search minimises and the constraint it keeps: T_ms at the scan's speed and region,
/// and the allowed P_fail at the interval's level.
#[derive(Debug, Clone, Copy)]
pub struct Objective {
    /// gamma [rad/s].
    pub speed: f64,
    /// sigma_uc [rad].
    pub sigma_uc: f64,
    /// F.
    pub confidence: f64,
    /// The allowed P_fail.
    pub target: f64,
    /// The interval's level.
    pub level: f64,
}

impl Objective {
    /// Eq. multi_scan at a width with a P_fail [s].
    pub fn t_ms(&self, track_width: f64, p_fail: f64) -> f64 {
        multi_scan_time(single_scan_time(self.sigma_uc, track_width, self.speed), self.confidence, p_fail)
    }

    fn evaluate(&self, trials: &mut dyn Trials, track_width: f64, runs: u64) -> Result<Evaluation> {
        let (misses, inside) = trials.count(track_width, runs)?;
        let p = clopper_pearson_at(misses, inside, self.level);
        Ok(Evaluation {
            track_width,
            runs,
            misses,
            inside,
            p_fail: p.value,
            low: p.low,
            high: p.high,
            t_ms: self.t_ms(track_width, p.value),
        })
    }
}

/// A search's trials and what it evaluated.
struct Search<'a> {
    objective: Objective,
    sampling: Sampling,
    trials: &'a mut dyn Trials,
    evaluations: Vec<Evaluation>,
}

impl Search<'_> {
    fn evaluate(&mut self, track_width: f64, runs: u64) -> Result<Evaluation> {
        let e = self.objective.evaluate(self.trials, track_width, runs)?;
        self.evaluations.push(e);
        Ok(e)
    }

    /// Whether a width's P_fail is allowed, decided by sequential sampling.
    fn allowed(&mut self, track_width: f64) -> Result<bool> {
        let mut runs = self.sampling.first;
        loop {
            let e = self.evaluate(track_width, runs)?;
            if e.high <= self.objective.target {
                return Ok(true);
            }
            if e.low > self.objective.target || runs >= self.sampling.most {
                return Ok(false);
            }
            runs = (2 * runs).min(self.sampling.most);
        }
    }

    /// The largest allowed width, from a first guess: bracketed by steps of 25 %, then bisected.
    fn largest_allowed(&mut self, guess: f64) -> Result<f64> {
        let (mut lo, mut hi) = (guess, guess);
        if self.allowed(guess)? {
            loop {
                hi *= 1.25;
                if hi > 8.0 * guess {
                    bail!("every width up to {} urad is allowed", hi / URAD);
                }
                if !self.allowed(hi)? {
                    break;
                }
                lo = hi;
            }
        } else {
            loop {
                lo /= 1.25;
                if lo < guess / 8.0 {
                    bail!("no width down to {} urad is allowed", lo / URAD);
                }
                if self.allowed(lo)? {
                    break;
                }
                hi = lo;
            }
        }
        for _ in 0..self.sampling.bisections {
            let mid = 0.5 * (lo + hi);
            if self.allowed(mid)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(lo)
    }

    /// The width of least T_ms in [0.7, 1] of `largest`, by golden-section search on the
    /// estimates at `Sampling::compare` runs.
    fn least_time(&mut self, largest: f64) -> Result<f64> {
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let runs = self.sampling.compare;
        let (mut a, mut b) = (0.7 * largest, largest);
        let mut c = b - ratio * (b - a);
        let mut d = a + ratio * (b - a);
        let (mut fc, mut fd) = (self.evaluate(c, runs)?.t_ms, self.evaluate(d, runs)?.t_ms);
        for _ in 0..self.sampling.golden {
            if fc <= fd {
                (b, d, fd) = (d, c, fc);
                c = b - ratio * (b - a);
                fc = self.evaluate(c, runs)?.t_ms;
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + ratio * (b - a);
                fd = self.evaluate(d, runs)?.t_ms;
            }
        }
        // The ends count too: the constraint may bind (b = largest) or the optimum lie below.
        let end = self.evaluate(largest, runs)?.t_ms;
        let best = [(c, fc), (d, fd), (largest, end)].into_iter().min_by(|x, y| x.1.total_cmp(&y.1)).expect("three");
        Ok(best.0)
    }

    /// A width evaluated until its upper bound lies within the precision of its estimate.
    fn precise(&mut self, track_width: f64) -> Result<Evaluation> {
        let mut runs = self.sampling.compare.max(self.sampling.first);
        loop {
            let e = self.evaluate(track_width, runs)?;
            if e.high - e.p_fail <= self.sampling.precision || runs >= self.sampling.report_most {
                return Ok(e);
            }
            runs = (2 * runs).min(self.sampling.report_most);
        }
    }
}

/// The exact design at one scan: the largest allowed width from `guess`, the width of least
/// T_ms below it, evaluated precisely; and every evaluation made.
pub fn search(
    trials: &mut dyn Trials,
    objective: Objective,
    sampling: Sampling,
    guess: f64,
) -> Result<(f64, Evaluation, Vec<Evaluation>)> {
    let mut s = Search { objective, sampling, trials, evaluations: Vec::new() };
    let largest = s.largest_allowed(guess)?;
    let best = s.least_time(largest)?;
    let exact = s.precise(best)?;
    Ok((largest, exact, s.evaluations))
}

/// One width evaluated until its upper bound lies within the reported precision.
pub fn precise(
    trials: &mut dyn Trials,
    objective: Objective,
    sampling: Sampling,
    track_width: f64,
) -> Result<Evaluation> {
    Search { objective, sampling, trials, evaluations: Vec::new() }.precise(track_width)
}

/// The R_d with which Eq. P_tot (N = 3) gives `p` at width `track_width` and jitter `sigma_n`;
/// P_tot falls as R_d grows.
pub fn rd_for(p: f64, track_width: f64, sigma_n: f64) -> Option<f64> {
    let f = |rd: f64| p_tot(track_width, rd, sigma_n, DESIGN_PAIRS) - p;
    let (mut lo, mut hi) = (0.05 * track_width, 2.0 * track_width);
    if !(f(lo) >= 0.0 && f(hi) <= 0.0) {
        return None;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The parameters whose +-10 % the sensitivity shows: its name and how it is changed.
enum Knob {
    /// Parameters of the system's FMUs, `component.variable` each, scaled together.
    Fmu(&'static str, Vec<String>),
    /// The pointing uncertainty, which the receivers are drawn from as well.
    SigmaUc,
}

fn knobs() -> Vec<Knob> {
    let n = SingleScan::names();
    let at = |component: &str, name: &str| crate::naming::variable(component, name);
    vec![
        // The attitude loop is linear: both noise inputs scaled scale sigma_n.
        Knob::Fmu(
            "sigma_n (star tracker and torque noise)",
            vec![at(&n.attitude, "str_noise"), at(&n.attitude, "torque_noise_asd")],
        ),
        Knob::SigmaUc,
        Knob::Fmu("laser power", vec![at(&n.link, "laser_power")]),
        Knob::Fmu("read noise", vec![at(&n.camera, "read_noise")]),
        Knob::Fmu("quantum efficiency", vec![at(&n.camera, "quantum_efficiency")]),
        Knob::Fmu("SNR threshold", vec![at(&n.camera, "snr_threshold")]),
    ]
}

/// The exact model's trials at one speed: campaigns of `Exact` on the single-scan system, one
/// results file per width (so that more runs of a width only add runs). The workers serve every
/// width: a worker holds the loaded system, its overrides and the long steps' reach (which
/// depend on the speed, not on the width); a run sets the width.
struct ExactTrials<'a> {
    o: &'a DesignOptions,
    computed: &'a Cell<u64>,
    setup: ScanSetup,
    sets: Vec<String>,
    tag: String,
    workers: Vec<crate::single_scan::ExactWorker>,
}

impl Trials for ExactTrials<'_> {
    fn count(&mut self, track_width: f64, runs: u64) -> Result<(u64, u64)> {
        let setup = ScanSetup { track_width, ..self.setup };
        let e = Exact { sets: self.sets.clone(), ..Exact::new(setup, self.o.system.clone(), true) };
        let name = format!(
            "design-c{}-g{:.4}-d{:.6}-u{:.4}-f{}-j{}{}-s{}.jsonl",
            setup.controller.fmu_value(),
            setup.speed / URAD,
            track_width / URAD,
            setup.sigma_uc / URAD,
            setup.confidence,
            setup.jitter,
            self.tag,
            self.o.seed
        );
        let mut ledger = campaign::Ledger::<_, Tally>::open(&e, runs, self.o.seed, &self.o.campaigns.join(name))?;
        campaign::complete_with(&e, &mut ledger, self.o.threads, &mut self.workers, &Default::default())?;
        self.computed.set(self.computed.get() + ledger.computed());
        let p = ledger.finish()?.summary().p_fail;
        Ok((p.successes, p.trials))
    }
}

/// The scan of a speed: the paper's design there, with the options' sigma_uc, F and jitter.
fn setup(o: &DesignOptions, controller: PaperController, speed: f64) -> Result<ScanSetup> {
    Campaign {
        model: ScanModel::Exact,
        controller,
        speed,
        track_width: None,
        sigma_uc: o.sigma_uc,
        confidence: o.confidence,
        jitter: o.jitter,
        system: o.system.clone(),
        long_steps: true,
    }
    .setup()
}

fn scan(o: &DesignOptions, speed: f64, sigma_uc: f64) -> Objective {
    Objective { speed, sigma_uc, confidence: o.confidence, target: o.target, level: o.level }
}

/// The design at one speed.
fn design_at(o: &DesignOptions, computed: &Cell<u64>, controller: PaperController, speed: f64) -> Result<SpeedDesign> {
    let s = setup(o, controller, speed)?;
    let sc = scan(o, speed, s.sigma_uc);
    let sigma_n = if o.jitter == JitterMode::Off { 0.0 } else { s.sigma_n };
    let analytic_width = if sigma_n > 0.0 { s.track_width } else { 2.0 * s.rd };
    let mut trials = ExactTrials { o, computed, setup: s, sets: Vec::new(), tag: String::new(), workers: Vec::new() };
    let (largest_allowed, exact, mut evaluations) = search(&mut trials, sc, o.sampling, analytic_width)?;
    let at_analytic = precise(&mut trials, sc, o.sampling, analytic_width)?;
    evaluations.push(at_analytic);
    // Without jitter the design's tracks just touch (D_t = 2 R_d): Eq. P_tot's limit, nothing missed.
    let p_analytic = if sigma_n > 0.0 { p_tot(analytic_width, s.rd, sigma_n, DESIGN_PAIRS) } else { 0.0 };
    let rd = |p: f64| if sigma_n > 0.0 { rd_for(p, analytic_width, sigma_n) } else { None };
    Ok(SpeedDesign {
        speed,
        rd: s.rd,
        sigma_n,
        analytic: Analytic {
            track_width: analytic_width,
            p_fail: p_analytic,
            t_ms: sc.t_ms(analytic_width, p_analytic),
            exact: at_analytic,
        },
        largest_allowed,
        exact,
        evaluations,
        effective_rd: EffectiveRd {
            value: rd(at_analytic.p_fail),
            low: rd(at_analytic.high),
            high: rd(at_analytic.low),
        },
    })
}

/// The chosen design's sensitivity: each knob at 0.9 and 1.1.
fn sensitivity(
    o: &DesignOptions,
    computed: &Cell<u64>,
    controller: PaperController,
    best: &SpeedDesign,
) -> Result<Vec<Sensitivity>> {
    // The values the knobs scale are the system's (its parameters, or its FMUs' start values).
    let system = master::System::load(&o.system, &[], &[], master::Conformance::default())?;
    let value = |path: &str| match system.parameter(path)? {
        Some(master::Value::Real(x)) => Ok(x),
        other => bail!("{path} is {other:?}, not a Real parameter"),
    };
    let mut out = Vec::new();
    for knob in knobs() {
        for factor in [0.9, 1.1] {
            let mut s = setup(o, controller, best.speed)?;
            let (parameter, sets, tag) = match &knob {
                Knob::SigmaUc => {
                    s.sigma_uc *= factor;
                    ("sigma_uc".to_string(), Vec::new(), String::new())
                }
                Knob::Fmu(name, paths) => {
                    let sets = paths
                        .iter()
                        .map(|p| Ok(format!("{p}={:e}", value(p)? * factor)))
                        .collect::<Result<Vec<_>>>()?;
                    let variable = paths[0].split_once('.').map_or(paths[0].as_str(), |(_, v)| v);
                    (name.to_string(), sets, format!("-{variable}{factor}"))
                }
            };
            let sc = scan(o, best.speed, s.sigma_uc);
            let mut trials = ExactTrials { o, computed, setup: s, sets, tag, workers: Vec::new() };
            let at_design = precise(&mut trials, sc, o.sampling, best.exact.track_width)?;
            let (_, redesigned, _) = search(&mut trials, sc, o.sampling, best.exact.track_width)?;
            out.push(Sensitivity { parameter, factor, at_design, redesigned });
        }
    }
    Ok(out)
}

/// Designs every controller at every speed.
pub fn compute(o: &DesignOptions) -> Result<Design> {
    let fraction = |x: f64| x > 0.0 && x < 1.0;
    if !fraction(o.target) || !fraction(o.level) {
        bail!("the target P_fail ({}) and the confidence level ({}) lie between 0 and 1", o.target, o.level);
    }
    if o.speeds.is_empty() {
        bail!("no scan speed to design for");
    }
    let computed = Cell::new(0);
    let mut controllers = Vec::new();
    for &controller in &o.controllers {
        let speeds = o
            .speeds
            .iter()
            .map(|&g| design_at(o, &computed, controller, g).with_context(|| format!("at {} urad/s", g / URAD)))
            .collect::<Result<Vec<_>>>()?;
        let best =
            (0..speeds.len()).min_by(|&a, &b| speeds[a].exact.t_ms.total_cmp(&speeds[b].exact.t_ms)).expect("speeds");
        let sensitivity =
            if o.sensitivity { sensitivity(o, &computed, controller, &speeds[best])? } else { Vec::new() };
        controllers.push(ControllerDesign { controller, speeds, best, sensitivity });
    }
    Ok(Design {
        target: o.target,
        level: o.level,
        sigma_uc: o.sigma_uc,
        confidence: o.confidence,
        sampling: o.sampling,
        seed: o.seed,
        controllers,
        computed: computed.get(),
    })
}

fn pct(p: f64) -> String {
    format!("{:.2}", 100.0 * p)
}

fn rd_text(r: Option<f64>) -> String {
    r.map_or_else(|| "-".into(), |r| format!("{:.3}", r / URAD))
}

impl Design {
    /// The report: per controller, the designs beside the paper's, the best, the effective R_d
    /// and the sensitivity. Angles in urad, speeds in urad/s, probabilities in percent.
    pub fn markdown(&self) -> String {
        let mut m = String::new();
        let level = 100.0 * self.level;
        let _ = writeln!(
            m,
            "Target P_fail {} %: the upper bound of the exact model's {level} % Clopper-Pearson interval at or below it. \
             sigma_uc {} urad, F {}; seed {}; sampling {:?}; {} exact runs computed by this run (the others read \
             back from campaigns already done).\n",
            pct(self.target),
            self.sigma_uc / URAD,
            self.confidence,
            self.seed,
            self.sampling,
            self.computed
        );
        for c in &self.controllers {
            let _ = writeln!(m, "## PaperController {}\n", c.controller.name());
            let _ = writeln!(
                m,
                "| gamma | R_d | analytic D_t | P_tot | exact P_fail there [{level} %] | within target | T_ms analytic | T_ms with exact P_fail | exact D_t | exact P_fail [{level} %] | exact T_ms | saved | effective R_d [interval] |"
            );
            let _ = writeln!(m, "|{}", " --- |".repeat(13));
            for s in &c.speeds {
                let (a, e) = (&s.analytic, &s.exact);
                let _ = writeln!(
                    m,
                    "| {} | {:.3} | {:.3} | {} | {} [{}, {}] | {} | {:.2} | {:.2} | {:.3} | {} [{}, {}] | {:.2} | {:.2} | {} [{}, {}] |",
                    s.speed / URAD,
                    s.rd / URAD,
                    a.track_width / URAD,
                    pct(a.p_fail),
                    pct(a.exact.p_fail),
                    pct(a.exact.low),
                    pct(a.exact.high),
                    if a.exact.high <= self.target { "yes" } else { "no: overshoots" },
                    a.t_ms,
                    a.exact.t_ms,
                    e.track_width / URAD,
                    pct(e.p_fail),
                    pct(e.low),
                    pct(e.high),
                    e.t_ms,
                    s.saving(),
                    rd_text(s.effective_rd.value),
                    rd_text(s.effective_rd.low),
                    rd_text(s.effective_rd.high),
                );
            }
            let b = &c.speeds[c.best];
            let over = if b.analytic.exact.high > self.target {
                format!(
                    "; the analytic design there overshoots: its exact P_fail is {} % [{}, {}], above the allowed {} %",
                    pct(b.analytic.exact.p_fail),
                    pct(b.analytic.exact.low),
                    pct(b.analytic.exact.high),
                    pct(self.target)
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                m,
                "\nThe design to fly: gamma {} urad/s, D_t {:.3} urad, exact P_fail {} % [{}, {}], T_ms {:.2} s; \
                 the analytic design at that speed (D_t {:.3} urad) takes {:.2} s with its exact P_fail ({:.2} s saved){over}.\n",
                b.speed / URAD,
                b.exact.track_width / URAD,
                pct(b.exact.p_fail),
                pct(b.exact.low),
                pct(b.exact.high),
                b.exact.t_ms,
                b.analytic.track_width / URAD,
                b.analytic.exact.t_ms,
                b.saving()
            );
            if !c.sensitivity.is_empty() {
                let _ = writeln!(
                    m,
                    "Sensitivity of that design to +-10 % (exact P_fail at its width, and T_ms of the design found again):\n"
                );
                let _ = writeln!(
                    m,
                    "| parameter | factor | exact P_fail at D_t {:.3} | its change | redesigned D_t | its T_ms | change of T_ms |",
                    b.exact.track_width / URAD
                );
                let _ = writeln!(m, "| --- | --- | --- | --- | --- | --- | --- |");
                for s in &c.sensitivity {
                    let _ = writeln!(
                        m,
                        "| {} | {} | {} [{}, {}] | {:+.2} pp | {:.3} | {:.2} | {:+.2} s |",
                        s.parameter,
                        s.factor,
                        pct(s.at_design.p_fail),
                        pct(s.at_design.low),
                        pct(s.at_design.high),
                        100.0 * (s.at_design.p_fail - b.exact.p_fail),
                        s.redesigned.track_width / URAD,
                        s.redesigned.t_ms,
                        s.redesigned.t_ms - b.exact.t_ms
                    );
                }
                m.push('\n');
            }
        }
        m
    }

    /// The figures: per controller, the upper bound of P_fail against the width per speed with
    /// the target; T_ms against speed for both designs; the effective R_d against the camera's;
    /// the tornado of the sensitivity. Returns the files written.
    pub fn svgs(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        for c in &self.controllers {
            let tag = c.controller.fmu_value();
            let path = dir.join(format!("design_c{tag}_bounds.svg"));
            self.bounds(c, &path)?;
            files.push(path);
            let path = dir.join(format!("design_c{tag}_search_time.svg"));
            times(c, &path)?;
            files.push(path);
            let path = dir.join(format!("design_c{tag}_effective_rd.svg"));
            effective_rd(c, &path)?;
            files.push(path);
            if !c.sensitivity.is_empty() {
                let path = dir.join(format!("design_c{tag}_tornado.svg"));
                tornado(c, &path)?;
                files.push(path);
            }
        }
        Ok(files)
    }

    fn bounds(&self, c: &ControllerDesign, path: &Path) -> Result<()> {
        let points: Vec<&Evaluation> = c.speeds.iter().flat_map(|s| &s.evaluations).collect();
        let x_max = points.iter().map(|e| e.track_width / URAD).fold(0.0, f64::max) * 1.05;
        let y_max = points.iter().map(|e| e.high).fold(self.target, f64::max).min(0.3) * 1.1;
        crate::plot::svg(path, (900, 560), |root| {
            let caption = format!(
                "{}: upper {} % bound of the exact P_fail against D_t",
                c.controller.name(),
                100.0 * self.level
            );
            let mut chart = crate::plot::chart(root, &caption).build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
            crate::plot::axes(
                &mut chart,
                ("track width D_t [urad]", crate::plot::plain),
                ("P_fail [%]", crate::plot::percent),
            )?;
            chart
                .draw_series(Pattern::Dotted.series([(0.0, self.target), (x_max, self.target)], BLACK, 1))?
                .label(format!("target {} %", pct(self.target)))
                .legend(Pattern::Dotted.legend(BLACK, 1));
            for (k, s) in c.speeds.iter().enumerate() {
                let colour = Palette99::pick(k).to_rgba();
                let colour = RGBColor(colour.0, colour.1, colour.2);
                // The most runs each width had.
                let mut widths: Vec<Evaluation> = Vec::new();
                for e in &s.evaluations {
                    match widths.iter_mut().find(|w| w.track_width == e.track_width) {
                        Some(w) if w.inside < e.inside => *w = *e,
                        Some(_) => {}
                        None => widths.push(*e),
                    }
                }
                widths.sort_by(|a, b| a.track_width.total_cmp(&b.track_width));
                chart
                    .draw_series(
                        widths
                            .iter()
                            .map(|e| Circle::new((e.track_width / URAD, e.high.min(y_max)), 3, colour.filled())),
                    )?
                    .label(format!("{} urad/s", s.speed / URAD))
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
                chart.draw_series(Pattern::Solid.series(
                    widths.iter().map(|e| (e.track_width / URAD, e.high.min(y_max))),
                    colour,
                    1,
                ))?;
            }
            crate::plot::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            Ok(())
        })
    }
}

fn log_range(values: impl Iterator<Item = f64> + Clone) -> std::ops::Range<f64> {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(0.0, f64::max);
    (lo / 1.5)..(hi * 1.5)
}

fn times(c: &ControllerDesign, path: &Path) -> Result<()> {
    let speeds = log_range(c.speeds.iter().map(|s| s.speed / URAD));
    let t = log_range(c.speeds.iter().flat_map(|s| [s.analytic.t_ms, s.analytic.exact.t_ms, s.exact.t_ms]));
    crate::plot::svg(path, (900, 560), |root| {
        let caption = format!("{}: mean search time T_ms of the analytic and the exact design", c.controller.name());
        let mut chart = crate::plot::chart(root, &caption).build_cartesian_2d(speeds.log_scale(), t.log_scale())?;
        crate::plot::axes(
            &mut chart,
            ("scan speed gamma [urad/s]", crate::plot::plain),
            ("T_ms [s]", crate::plot::plain),
        )?;
        let series = [
            ("analytic design, Eq. P_tot's P_fail", Pattern::Dashed, RGBColor(30, 60, 200), 0),
            ("analytic design, its exact P_fail", Pattern::Dotted, RGBColor(30, 60, 200), 1),
            ("exact design", Pattern::Solid, RGBColor(200, 30, 30), 2),
        ];
        for (label, pattern, colour, k) in series {
            let points: Vec<(f64, f64)> = c
                .speeds
                .iter()
                .map(|s| (s.speed / URAD, [s.analytic.t_ms, s.analytic.exact.t_ms, s.exact.t_ms][k]))
                .collect();
            chart
                .draw_series(pattern.series(points.clone(), colour, 2))?
                .label(label)
                .legend(pattern.legend(colour, 2));
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        }
        crate::plot::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    })
}

fn effective_rd(c: &ControllerDesign, path: &Path) -> Result<()> {
    let speeds = log_range(c.speeds.iter().map(|s| s.speed / URAD));
    let sensor = Sensor::defaults()?;
    let curve: Vec<(f64, f64)> = (0..=60)
        .map(|k| speeds.start * (speeds.end / speeds.start).powf(k as f64 / 60.0))
        .filter_map(|g| sensor.rd(g * URAD, 1.0 * URAD).ok().map(|r| (g, r / URAD)))
        .collect();
    let y_max = c
        .speeds
        .iter()
        .filter_map(|s| s.effective_rd.high.or(s.effective_rd.value))
        .map(|r| r / URAD)
        .chain(curve.iter().map(|p| p.1))
        .fold(0.0, f64::max)
        * 1.15;
    crate::plot::svg(path, (900, 560), |root| {
        let caption = format!("{}: effective R_d of the camera against the camera's R_d (Fig. 3)", c.controller.name());
        let mut chart =
            crate::plot::chart(root, &caption).build_cartesian_2d(speeds.clone().log_scale(), 0.0..y_max)?;
        crate::plot::axes(
            &mut chart,
            ("scan speed gamma [urad/s]", crate::plot::plain),
            ("R_d [urad]", crate::plot::plain),
        )?;
        let blue = RGBColor(30, 60, 200);
        chart
            .draw_series(Pattern::Solid.series(curve.clone(), blue, 2))?
            .label("R_d of the camera (Eqs. Signal to SNR), gamma t_int = 1 urad")
            .legend(Pattern::Solid.legend(blue, 2));
        let red = RGBColor(200, 30, 30);
        let bars = c.speeds.iter().filter_map(|s| {
            let e = s.effective_rd;
            Some(ErrorBar::new_vertical(
                s.speed / URAD,
                e.low.unwrap_or(0.0) / URAD,
                e.value? / URAD,
                e.high.unwrap_or(y_max * URAD) / URAD,
                red.filled(),
                6,
            ))
        });
        chart.draw_series(bars)?.label("effective R_d: Eq. P_tot = exact P_fail, with its interval").legend(
            move |(x, y)| {
                EmptyElement::at((x + 10, y))
                    + Circle::new((0, 0), 3, red.filled())
                    + PathElement::new(vec![(0, -6), (0, 6)], red.stroke_width(1))
            },
        );
        let paper: Vec<(f64, f64)> = crate::paper::RADIUS_OF_DETECTION
            .iter()
            .map(|&(g, r)| (g / URAD, r / URAD))
            .filter(|(g, _)| speeds.contains(g))
            .collect();
        chart
            .draw_series(paper.iter().map(|&p| TriangleMarker::new(p, 5, BLACK.filled())))?
            .label("R_d the paper reads off its Fig. 3")
            .legend(crate::plot::triangle(BLACK));
        crate::plot::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
}

fn tornado(c: &ControllerDesign, path: &Path) -> Result<()> {
    let base = c.speeds[c.best].exact.t_ms;
    // The widest bar on top, as tornado plots are read.
    let mut rows: Vec<(String, f64, f64)> = c
        .sensitivity
        .chunks(2)
        .map(|pair| (pair[0].parameter.clone(), pair[0].redesigned.t_ms - base, pair[1].redesigned.t_ms - base))
        .collect();
    rows.sort_by(|a, b| a.1.abs().max(a.2.abs()).total_cmp(&b.1.abs().max(b.2.abs())));
    let reach = rows.iter().flat_map(|r| [r.1.abs(), r.2.abs()]).fold(0.1, f64::max) * 1.2;
    let n = rows.len();
    crate::plot::svg(path, (900, 80 + 60 * n as u32), |root| {
        let caption = format!(
            "{}: change of the optimum T_ms ({:.2} s at {} urad/s) for -10 % and +10 %",
            c.controller.name(),
            base,
            c.speeds[c.best].speed / URAD
        );
        let mut chart = ChartBuilder::on(root)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(260)
            .caption(caption, ("sans-serif", 18))
            .build_cartesian_2d(-reach..reach, 0.0..n as f64)?;
        let labels: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
        chart
            .configure_mesh()
            .x_desc("change of T_ms [s]")
            .x_label_formatter(&crate::plot::plain)
            .y_labels(n * 2 + 1)
            .y_label_formatter(&|y: &f64| {
                let k = (y - 0.5).round();
                if (y - 0.5 - k).abs() < 1e-9 && k >= 0.0 && (k as usize) < labels.len() {
                    labels[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .disable_y_mesh()
            .draw()?;
        let (minus, plus) = (RGBColor(30, 60, 200), RGBColor(200, 30, 30));
        for (k, r) in rows.iter().enumerate() {
            let y = k as f64;
            chart.draw_series([Rectangle::new([(0.0, y + 0.2), (r.1, y + 0.8)], minus.filled())])?;
            chart.draw_series([Rectangle::new([(0.0, y + 0.2), (r.2, y + 0.8)], plus.mix(0.7).filled())])?;
        }
        chart.draw_series(Pattern::Solid.series([(0.0, 0.0), (0.0, n as f64)], BLACK, 1))?;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("-10 %")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], minus.filled()));
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("+10 %")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], plus.mix(0.7).filled()));
        crate::plot::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A synthetic model whose P_fail at a width is known: a logistic curve in D_t, run i's miss
    /// decided by one uniform number per run, the same at every width (common random numbers).
    fn synthetic(p: impl Fn(f64) -> f64) -> impl FnMut(f64, u64) -> Result<(u64, u64)> {
        let u: Vec<f64> = {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
            (0..400_000).map(|_| rng.random::<f64>()).collect()
        };
        move |d, n| Ok((u[..n as usize].iter().filter(|&&x| x < p(d)).count() as u64, n))
    }

    fn scan() -> Objective {
        Objective { speed: 6.0 * URAD, sigma_uc: 14.5 * URAD, confidence: 3.44, target: 0.0455, level: 0.95 }
    }

    #[test]
    fn the_search_finds_the_known_root_of_a_synthetic_p_fail() {
        // P_fail rises through the target at 5 urad; below 5 urad the upper bound reaches the
        // target a little before the curve does.
        let curve = |d: f64| 0.0455 * (((d / URAD - 5.0) / 0.3).exp() + 1e-12).min(20.0);
        let mut trials = synthetic(curve);
        let sampling = Sampling { bisections: 10, ..Sampling::full() };
        let (largest, exact, evaluations) = search(&mut trials, scan(), sampling, 4.0 * URAD).unwrap();
        // Where the upper bound at 64 000 runs meets the target: about 0.2 pp below, 5 - 0.3 * ln(1.1).
        assert!((largest / URAD - 4.97).abs() < 0.03, "largest allowed {} urad", largest / URAD);
        assert!(exact.track_width <= largest && exact.high <= 0.0455 + 0.002, "{exact:?}");
        assert!(exact.high - exact.p_fail <= 0.002, "{exact:?}");
        // The least T_ms of the true curve lies below the constraint (where P_fail is about
        // 1.1 %: d ln T_ms / d D_t = 0 at P_fail = 0.3 urad / (F^2/2 D_t)); the search finds it.
        assert!((exact.track_width - least_time(curve, largest)).abs() < 0.02 * largest, "{exact:?}");
        assert!(evaluations.len() > 10);
    }

    #[test]
    fn the_search_finds_an_unconstrained_optimum_below_the_constraint() {
        // A P_fail that rises slowly: T_ms has its minimum where P_fail is about 1 %, well
        // inside the allowed widths; the search must stop there, not at the constraint.
        let curve = |d: f64| (0.002 * (d / URAD - 3.0).max(0.0).powi(4)).min(1.0);
        let (largest, exact, _) = search(&mut synthetic(curve), scan(), Sampling::full(), 5.0 * URAD).unwrap();
        let best = least_time(curve, largest);
        assert!(exact.track_width < 0.97 * largest, "{} vs {largest}", exact.track_width);
        assert!((exact.track_width - best).abs() < 0.03 * best, "{} vs {best}", exact.track_width);
    }

    /// The width of least T_ms of a known P_fail curve up to `largest`, on a fine grid.
    fn least_time(curve: impl Fn(f64) -> f64, largest: f64) -> f64 {
        let s = scan();
        (0..=1000)
            .map(|k| largest * (0.5 + 0.5 * k as f64 / 1000.0))
            .min_by(|&a, &b| s.t_ms(a, curve(a)).total_cmp(&s.t_ms(b, curve(b))))
            .unwrap()
    }

    #[test]
    fn the_effective_rd_inverts_eq_p_tot() {
        let (d, sigma) = (5.8 * URAD, 0.7 * URAD);
        for rd in [2.5 * URAD, 3.04 * URAD, 3.5 * URAD] {
            let p = p_tot(d, rd, sigma, DESIGN_PAIRS);
            assert!((rd_for(p, d, sigma).unwrap() - rd).abs() < 1e-6 * rd);
        }
        assert_eq!(rd_for(0.999, d, sigma), None);
    }
}
