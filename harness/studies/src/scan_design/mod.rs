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
use crate::error::{Result, Within, fail};
use crate::radius::Sensor;
use crate::single_scan::{Campaign, Exact, ScanSetup, Tally};
use crate::systems::SingleScan;
use acquisition::analytic::{DESIGN_PAIRS, multi_scan_time, p_tot, single_scan_time};
use campaign::clopper_pearson_at;
use master::Setting;
use serde::Serialize;
use std::cell::Cell;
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
                    fail!(Study, "every width up to {} urad is allowed", hi / URAD);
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
                    fail!(Study, "no width down to {} urad is allowed", lo / URAD);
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
    settings: Vec<Setting>,
    tag: String,
    workers: Vec<crate::single_scan::ExactWorker>,
}

impl Trials for ExactTrials<'_> {
    fn count(&mut self, track_width: f64, runs: u64) -> Result<(u64, u64)> {
        let setup = ScanSetup { track_width, ..self.setup };
        let e = Exact { settings: self.settings.clone(), ..Exact::new(setup, self.o.system.clone(), true) };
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
    let mut trials =
        ExactTrials { o, computed, setup: s, settings: Vec::new(), tag: String::new(), workers: Vec::new() };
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
        other => fail!(Study, "{path} is {other:?}, not a Real parameter"),
    };
    let mut out = Vec::new();
    for knob in knobs() {
        for factor in [0.9, 1.1] {
            let mut s = setup(o, controller, best.speed)?;
            let (parameter, settings, tag) = match &knob {
                Knob::SigmaUc => {
                    s.sigma_uc *= factor;
                    ("sigma_uc".to_string(), Vec::new(), String::new())
                }
                Knob::Fmu(name, paths) => {
                    let settings =
                        paths.iter().map(|p| Ok(Setting::at(p, value(p)? * factor)?)).collect::<Result<Vec<_>>>()?;
                    let variable = paths[0].split_once('.').map_or(paths[0].as_str(), |(_, v)| v);
                    (name.to_string(), settings, format!("-{variable}{factor}"))
                }
            };
            let sc = scan(o, best.speed, s.sigma_uc);
            let mut trials = ExactTrials { o, computed, setup: s, settings, tag, workers: Vec::new() };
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
        fail!(Study, "the target P_fail ({}) and the confidence level ({}) lie between 0 and 1", o.target, o.level);
    }
    if o.speeds.is_empty() {
        fail!(Study, "no scan speed to design for");
    }
    let computed = Cell::new(0);
    let mut controllers = Vec::new();
    for &controller in &o.controllers {
        let speeds = o
            .speeds
            .iter()
            .map(|&g| design_at(o, &computed, controller, g).within(|| format!("at {} urad/s", g / URAD)))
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

mod plots;
mod report;

/// A probability in percent, as the report and the plots print it.
fn pct(p: f64) -> String {
    format!("{:.2}", 100.0 * p)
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
