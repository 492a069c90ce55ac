//! The scan design an architect should fly, found with the exact model (`lisa-acq design`): per
//! scan speed, the track width that minimises the mean search time T_ms (Eq. multi_scan) with the
//! exact model's P_fail, subject to its upper confidence bound staying at or below the target;
//! beside the paper's analytic design (the width of an analytical 4.55 % by Eq. P_tot), the
//! effective R_d that makes Eq. P_tot reproduce the exact P_fail, the sensitivity of every
//! speed's design and, for the design to fly, how far the three models of a scan disagree.
//!
//! Robustness. A design is only as good as the jitter model it leans on: tracks wider than
//! 2 R_d leave gaps between them that only the jitter fills. A robust design (the default)
//! allows a width only where the upper bound stays within the target at every point of an
//! uncertainty set ([`UncertaintySet`]: the corners of a box of sigma_n and correlation-time
//! factors, the nominal jitter, and the no-jitter limit); T_ms is still that of the nominal
//! jitter, the set only constrains. The nominal design (the set of the nominal jitter alone) is
//! found beside it.
//!
//! The search. Every width is evaluated on the same runs (common random numbers: run i draws the
//! same receiver and the same jitter noises whatever the width and whatever the point of the set,
//! the jitter scaled), so that neighbouring widths differ by what the width does, not by
//! sampling. Whether a width is allowed at a point is decided by sequential sampling: its runs are
//! doubled from `Sampling::first` until the Clopper-Pearson interval lies wholly below the target
//! (allowed) or wholly above it (not), or `Sampling::most` runs leave it undecided (not allowed:
//! its upper bound exceeds the target); a width is allowed when it is at every point, the point
//! that refused last asked first. The nominal design's largest allowed width is found by
//! bisection; T_ms is then minimised by golden-section search between 70 % of it and it (T_ms
//! grows as 1/D_t below its optimum). The robust design needs no search of its own for T_ms: it
//! minimises the same T_ms over fewer widths, so where the nominal optimum is allowed across the
//! set it is the robust one, and where it is not, the largest width the set allows is (T_ms, with
//! the one minimum the golden-section search assumes, falls all the way up to the nominal
//! optimum). The chosen width is then evaluated until its upper bound lies within
//! `Sampling::precision` of the estimate at every point of its set, and where one of them then
//! exceeds the target, stepped down by the bisection's resolution ([`Sampling::resolution`])
//! until none does: the bounds the report prints are the ones the design keeps. Peeking at the
//! interval at every doubling makes a decision's error a little larger than the interval's
//! nominal 2.5 %; the final evaluation, on more runs, is not a sequential one.
//!
//! What is only reported, not required (the nominal design at the jitters of the robust set and
//! without jitter, every change of the sensitivity), is evaluated at `Sampling::compare` runs: on
//! common random numbers its differences are finer than its interval. The analytic width is
//! evaluated to the precision, as the paper's design the exact one is held against.

use crate::design::{Choice as _, JitterMode, JitterScale, PaperController, ScanModel};
use crate::error::{Result, Within, fail};
use crate::radius::Sensor;
use crate::single_scan::{Campaign, Exact, InvalidOption, Scan, ScanSetup, ScanWorker, Tally};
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
    /// The set a robust design holds across; `None`: the nominal design only.
    pub robust: Option<UncertaintySet>,
    /// Whether the sensitivity of every speed's design and the model uncertainty of the design
    /// to fly are computed.
    pub sensitivity: bool,
}

/// What a robust design does not trust the jitter model to know: its amplitude sigma_n and its
/// correlation times within factors of the modelled ones, and whether the jitter may be
/// absent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UncertaintySet {
    /// The lowest and highest factor on sigma_n.
    pub sigma_n: [f64; 2],
    /// The lowest and highest factor on the correlation times.
    pub tau: [f64; 2],
    /// Whether the no-jitter limit belongs to the set.
    pub no_jitter: bool,
}

impl UncertaintySet {
    /// The set from the factors as given (`LOW,HIGH` each), checked: two factors in the range
    /// of [`crate::options::NUMBERS`], the first not above the second.
    pub fn new(sigma_n: &[f64], tau: &[f64], no_jitter: bool) -> Result<UncertaintySet, InvalidOption> {
        let range = |option, x: &[f64]| -> Result<[f64; 2], InvalidOption> {
            let invalid = |why: String| Err(InvalidOption { option, why });
            let &[lo, hi] = x else {
                return invalid(format!("{x:?}: expected two factors LOW,HIGH"));
            };
            crate::options::check(option, lo)?;
            crate::options::check(option, hi)?;
            if lo > hi {
                return invalid(format!("{lo},{hi}: expected LOW <= HIGH"));
            }
            Ok([lo, hi])
        };
        Ok(UncertaintySet { sigma_n: range("sigma_n_range", sigma_n)?, tau: range("tau_range", tau)?, no_jitter })
    }

    /// The points a width must be allowed at: the nominal jitter, the corners of the box, and
    /// the no-jitter limit if it belongs to the set; each once.
    pub fn points(&self) -> Vec<JitterScale> {
        let mut points = vec![JitterScale::NOMINAL];
        for sigma_n in self.sigma_n {
            for tau in self.tau {
                points.push(JitterScale { sigma_n, tau });
            }
        }
        if self.no_jitter {
            points.push(JitterScale::NONE);
        }
        let mut unique: Vec<JitterScale> = Vec::new();
        for p in points {
            if !unique.contains(&p) {
                unique.push(p);
            }
        }
        unique
    }
}

/// The sample sizes of a search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sampling {
    /// The runs a width's decision starts with.
    pub first: u64,
    /// The most runs a decision takes.
    pub most: u64,
    /// The runs of each width the golden-section search compares, and of each change the
    /// sensitivity makes (on common random numbers, its differences are finer than its interval).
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
    /// Enough that every bound of a design lies within 0.3 percentage points of its estimate,
    /// sized so that the robust design of both controllers at the seven default speeds takes
    /// under 30 minutes on two cores. A decision undecided at 16 000 runs is a refusal: near the
    /// target the upper bound lies 0.3 pp above the estimate there, so the allowed widths end
    /// where P_fail is about 4.2 %, not 4.55 %.
    pub fn full() -> Sampling {
        Sampling {
            first: 1000,
            most: 16_000,
            compare: 4000,
            precision: 0.003,
            report_most: 128_000,
            bisections: 5,
            golden: 5,
        }
    }

    /// The relative width of the bisection's last bracket, 25 % halved `bisections` times: what a
    /// chosen width is stepped down by where its final evaluation puts an upper bound above the
    /// target.
    pub fn resolution(&self) -> f64 {
        0.25 * 0.5f64.powi(self.bisections as i32)
    }

    /// Sized for CI.
    pub fn quick() -> Sampling {
        Sampling { first: 100, most: 400, compare: 200, precision: 0.03, report_most: 800, bisections: 2, golden: 2 }
    }
}

/// One width evaluated at one jitter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Evaluation {
    /// D_t [rad].
    pub track_width: f64,
    /// The jitter it was evaluated with.
    pub jitter: JitterScale,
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

/// An exact design at one speed, for one set of jitters.
#[derive(Debug, Clone, Serialize)]
pub struct Found {
    /// The jitters a width had to be allowed at, the nominal first.
    pub set: Vec<JitterScale>,
    /// The largest width allowed at every jitter of the set [rad]; `None` where the search did
    /// not need it (a robust design whose nominal optimum the set allows).
    pub largest_allowed: Option<f64>,
    /// The design: the width of least T_ms (at the nominal jitter) among the allowed,
    /// evaluated to the precision at the nominal jitter.
    pub exact: Evaluation,
    /// The design at every other jitter of the set (to the precision), of the jitters only
    /// reported and without jitter (at `Sampling::compare` runs, unless in the set).
    pub across: Vec<Evaluation>,
    /// The steps of [`Sampling::resolution`] the width was stepped down by from the one the search
    /// chose, because its final evaluation put an upper bound of the set above the target.
    pub backed_off: u32,
    /// Whether D_t exceeds 2 R_d: the tracks leave gaps that only the jitter fills.
    pub gap_filling: bool,
    /// Every width the search evaluated, in order.
    pub evaluations: Vec<Evaluation>,
}

impl Found {
    /// The design without jitter (`None` where the nominal is already without).
    pub fn no_jitter(&self) -> Option<&Evaluation> {
        self.across.iter().find(|e| e.jitter == JitterScale::NONE)
    }

    /// The design at the jitter of the set where its upper bound is highest.
    pub fn worst(&self) -> &Evaluation {
        std::iter::once(&self.exact)
            .chain(self.across.iter().filter(|e| self.set.contains(&e.jitter)))
            .max_by(|a, b| a.high.total_cmp(&b.high))
            .expect("the nominal")
    }
}

/// One change of the sensitivity at a speed's design.
#[derive(Debug, Clone, Serialize)]
pub struct Sensitivity {
    /// The parameter, as the report names it.
    pub parameter: String,
    /// Its factor (0.9 or 1.1); `None` for a change of model.
    pub factor: Option<f64>,
    /// The exact P_fail at the design's width with the change, at `Sampling::compare` runs (the
    /// same runs as the design's `Tornado::reference`).
    pub at_design: Evaluation,
}

/// A speed's design changed one parameter at a time.
#[derive(Debug, Clone, Serialize)]
pub struct Tornado {
    /// The design's width at the nominal jitter, at `Sampling::compare` runs.
    pub reference: Evaluation,
    /// Each change.
    pub changes: Vec<Sensitivity>,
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
    /// The design at the nominal jitter alone.
    pub nominal: Found,
    /// The design across the uncertainty set (`None`: a nominal design).
    pub robust: Option<Found>,
    /// The effective R_d.
    pub effective_rd: EffectiveRd,
    /// The sensitivity of the design flown at this speed (empty if not asked for).
    pub tornado: Option<Tornado>,
}

impl SpeedDesign {
    /// The design flown at this speed: the robust one where there is one.
    pub fn flown(&self) -> &Found {
        self.robust.as_ref().unwrap_or(&self.nominal)
    }

    /// T_ms of the analytic design with its exact P_fail, less the flown design's: the search
    /// time the exact design saves [s].
    pub fn saving(&self) -> f64 {
        self.analytic.exact.t_ms - self.flown().exact.t_ms
    }
}

/// How far the three models of a scan disagree at the design to fly (nominal jitter).
#[derive(Debug, Clone, Serialize)]
pub struct ModelUncertainty {
    /// The exact model, the HSM through the camera's windows, the HSM (by their keys), at the
    /// design's width.
    pub models: Vec<(String, Evaluation)>,
    /// The largest estimate less the smallest: the model uncertainty.
    pub spread: f64,
}

/// The designs of one controller.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerDesign {
    /// The controller.
    pub controller: PaperController,
    /// Per speed.
    pub speeds: Vec<SpeedDesign>,
    /// The speed of least exact T_ms of the flown designs: the design to fly.
    pub best: usize,
    /// The speed of least exact T_ms of the nominal designs.
    pub best_nominal: usize,
    /// The model uncertainty of the design to fly (if the sensitivity is asked for).
    pub model_uncertainty: Option<ModelUncertainty>,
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
    /// The uncertainty set of the robust designs (`None`: nominal designs only).
    pub robust: Option<UncertaintySet>,
    /// Per controller.
    pub controllers: Vec<ControllerDesign>,
    /// The exact runs this design computed; the others its campaigns held already.
    pub computed: u64,
}

/// The misses among the receivers inside R_uc of the first `runs` runs at a width and a jitter:
/// what the search asks of a model. Run i must be the same whatever the width and the jitter
/// (common random numbers).
pub trait Trials {
    /// (misses, inside) of runs 0..`runs` at `track_width` [rad] with `jitter`.
    fn count(&mut self, jitter: JitterScale, track_width: f64, runs: u64) -> Result<(u64, u64)>;
}

impl<F: FnMut(JitterScale, f64, u64) -> Result<(u64, u64)>> Trials for F {
    fn count(&mut self, jitter: JitterScale, track_width: f64, runs: u64) -> Result<(u64, u64)> {
        self(jitter, track_width, runs)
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

    fn evaluate(
        &self,
        trials: &mut dyn Trials,
        jitter: JitterScale,
        track_width: f64,
        runs: u64,
    ) -> Result<Evaluation> {
        let (misses, inside) = trials.count(jitter, track_width, runs)?;
        let p = clopper_pearson_at(misses, inside, self.level);
        Ok(Evaluation {
            track_width,
            jitter,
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

/// A search's trials, the jitters it must hold across and what it evaluated.
struct Search<'a> {
    objective: Objective,
    sampling: Sampling,
    trials: &'a mut dyn Trials,
    /// The jitters a width must be allowed at, the one that refused last first.
    order: Vec<JitterScale>,
    evaluations: Vec<Evaluation>,
}

impl Search<'_> {
    fn evaluate(&mut self, jitter: JitterScale, track_width: f64, runs: u64) -> Result<Evaluation> {
        let e = self.objective.evaluate(self.trials, jitter, track_width, runs)?;
        self.evaluations.push(e);
        Ok(e)
    }

    /// Whether a width's P_fail at one jitter is allowed, decided by sequential sampling.
    fn allowed_at(&mut self, jitter: JitterScale, track_width: f64) -> Result<bool> {
        let mut runs = self.sampling.first;
        loop {
            let e = self.evaluate(jitter, track_width, runs)?;
            if e.high <= self.objective.target {
                return Ok(true);
            }
            if e.low > self.objective.target || runs >= self.sampling.most {
                return Ok(false);
            }
            runs = (2 * runs).min(self.sampling.most);
        }
    }

    /// Whether a width is allowed at every jitter. The jitter that refused a width is asked
    /// first next time: neighbouring widths tend to be refused by the same one, and a refusal
    /// ends the question.
    fn allowed(&mut self, track_width: f64) -> Result<bool> {
        for k in 0..self.order.len() {
            if !self.allowed_at(self.order[k], track_width)? {
                self.order[..=k].rotate_right(1);
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The largest allowed width, from a first guess (whether it is allowed, if known already):
    /// bracketed by steps of 25 %, then bisected.
    fn largest_allowed(&mut self, guess: f64, guess_allowed: Option<bool>) -> Result<f64> {
        let (mut lo, mut hi) = (guess, guess);
        if guess_allowed.map_or_else(|| self.allowed(guess), Ok)? {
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

    /// The width of least T_ms at the nominal jitter in [0.7, 1] of `largest`, by golden-section
    /// search on the estimates at `Sampling::compare` runs.
    fn least_time(&mut self, largest: f64) -> Result<f64> {
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let (runs, nominal) = (self.sampling.compare, JitterScale::NOMINAL);
        let (mut a, mut b) = (0.7 * largest, largest);
        let mut c = b - ratio * (b - a);
        let mut d = a + ratio * (b - a);
        let (mut fc, mut fd) = (self.evaluate(nominal, c, runs)?.t_ms, self.evaluate(nominal, d, runs)?.t_ms);
        for _ in 0..self.sampling.golden {
            if fc <= fd {
                (b, d, fd) = (d, c, fc);
                c = b - ratio * (b - a);
                fc = self.evaluate(nominal, c, runs)?.t_ms;
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + ratio * (b - a);
                fd = self.evaluate(nominal, d, runs)?.t_ms;
            }
        }
        // The ends count too: the constraint may bind (b = largest) or the optimum lie below.
        let end = self.evaluate(nominal, largest, runs)?.t_ms;
        let best = [(c, fc), (d, fd), (largest, end)].into_iter().min_by(|x, y| x.1.total_cmp(&y.1)).expect("three");
        Ok(best.0)
    }

    /// A width evaluated until its upper bound lies within the precision of its estimate.
    fn precise(&mut self, jitter: JitterScale, track_width: f64) -> Result<Evaluation> {
        let mut runs = self.sampling.compare.max(self.sampling.first);
        loop {
            let e = self.evaluate(jitter, track_width, runs)?;
            if e.high - e.p_fail <= self.sampling.precision || runs >= self.sampling.report_most {
                return Ok(e);
            }
            runs = (2 * runs).min(self.sampling.report_most);
        }
    }
}

/// Where a search starts.
#[derive(Debug, Clone, Copy)]
pub enum Start {
    /// A first guess of the largest allowed width [rad]: the search brackets and bisects it, then
    /// minimises T_ms below it.
    Guess(f64),
    /// The width of least T_ms among more widths than this search allows (the nominal design's,
    /// for a robust one) [rad]: it is the design where allowed, the largest allowed width below
    /// it otherwise.
    Optimum(f64),
}

/// The exact design at one scan across the jitters `set` (the nominal first, the one T_ms is
/// minimised at), from `start`: evaluated precisely at every jitter of the set, stepped down
/// while one of them puts the upper bound above the target, then at the jitters of `report` and
/// without jitter (`rd`: the camera's R_d, for the gap-filling flag).
pub fn search(
    trials: &mut dyn Trials,
    objective: Objective,
    sampling: Sampling,
    (set, report): (&[JitterScale], &[JitterScale]),
    start: Start,
    rd: f64,
) -> Result<Found> {
    if set.first() != Some(&JitterScale::NOMINAL) {
        fail!(Study, "a design's set of jitters starts with the nominal one, not {set:?}");
    }
    let mut s = Search { objective, sampling, trials, order: set.to_vec(), evaluations: Vec::new() };
    let (largest, chosen) = match start {
        Start::Guess(guess) => {
            let largest = s.largest_allowed(guess, None)?;
            (Some(largest), s.least_time(largest)?)
        }
        Start::Optimum(optimum) => {
            if s.allowed(optimum)? {
                (None, optimum)
            } else {
                let largest = s.largest_allowed(optimum, Some(false))?;
                (Some(largest), largest)
            }
        }
    };
    let (mut best, mut backed_off) = (chosen, 0);
    let (exact, mut across) = loop {
        // The jitter of the set with the highest bound last time is evaluated first.
        let mut at: Vec<Evaluation> = Vec::with_capacity(set.len());
        for &j in &s.order.clone() {
            let e = s.precise(j, best)?;
            at.push(e);
            if e.high > objective.target {
                break;
            }
        }
        if let Some(k) = at.iter().position(|e| e.high > objective.target) {
            s.order[..=k].rotate_right(1);
            backed_off += 1;
            best = chosen * (1.0 - sampling.resolution() * f64::from(backed_off));
            if best < 0.5 * chosen {
                fail!(Study, "no width down to half of {} urad keeps the upper bound within the target", chosen / URAD);
            }
            continue;
        }
        at.sort_by_key(|e| set.iter().position(|&j| j == e.jitter));
        break (at[0], at.split_off(1));
    };
    let mut others: Vec<JitterScale> = Vec::new();
    for &j in report.iter().chain([&JitterScale::NONE]) {
        if !set.contains(&j) && !others.contains(&j) {
            others.push(j);
        }
    }
    for j in others {
        across.push(s.evaluate(j, best, sampling.compare)?);
    }
    Ok(Found {
        set: set.to_vec(),
        largest_allowed: largest,
        exact,
        across,
        backed_off,
        gap_filling: best > 2.0 * rd,
        evaluations: s.evaluations,
    })
}

/// One width evaluated at one jitter until its upper bound lies within the reported precision.
pub fn precise(
    trials: &mut dyn Trials,
    objective: Objective,
    sampling: Sampling,
    jitter: JitterScale,
    track_width: f64,
) -> Result<Evaluation> {
    Search { objective, sampling, trials, order: Vec::new(), evaluations: Vec::new() }.precise(jitter, track_width)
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

/// The changes the sensitivity makes: its name and how it is changed.
enum Knob {
    /// Parameters of the system's FMUs, `component.variable` each, scaled together, at -10 %
    /// and +10 %.
    Fmu(&'static str, Vec<String>),
    /// The pointing uncertainty, which the receivers are drawn from as well, at -10 % and +10 %.
    SigmaUc,
    /// The platform jitter scaled by a factor of -10 % and +10 %.
    Jitter(&'static str, fn(f64) -> JitterScale),
    /// Another model of the scan in place of the exact one.
    Model(&'static str, ScanModel),
}

impl Knob {
    /// The factors it is changed by; none for a change of model.
    fn factors(&self) -> Vec<Option<f64>> {
        match self {
            Knob::Model(..) => vec![None],
            _ => vec![Some(0.9), Some(1.1)],
        }
    }
}

fn knobs() -> Vec<Knob> {
    let n = SingleScan::names();
    let at = |component: &str, name: &str| crate::naming::variable(component, name);
    vec![
        Knob::Jitter("sigma_n (jitter amplitude)", |f| JitterScale { sigma_n: f, tau: 1.0 }),
        Knob::Jitter("tau (jitter correlation times)", |f| JitterScale { sigma_n: 1.0, tau: f }),
        Knob::SigmaUc,
        Knob::Fmu("laser power", vec![at(&n.link, "laser_power")]),
        Knob::Fmu("read noise", vec![at(&n.camera, "read_noise")]),
        Knob::Fmu("quantum efficiency", vec![at(&n.camera, "quantum_efficiency")]),
        Knob::Fmu("SNR threshold", vec![at(&n.camera, "snr_threshold")]),
        // The paper's camera model: detection within R_d, against the energy the camera's
        // windows integrate.
        Knob::Model("camera model: the paper's hard sphere (HSM)", ScanModel::Hsm),
    ]
}

/// The trials of one model at one speed: campaigns of it on the single-scan system, one results
/// file per width and jitter (so that more runs only add runs). The workers serve every width
/// and jitter: a worker holds the loaded system and its overrides (which depend on neither); a
/// run sets the width and the jitter.
struct ModelTrials<'a> {
    o: &'a DesignOptions,
    computed: &'a Cell<u64>,
    model: ScanModel,
    setup: ScanSetup,
    settings: Vec<Setting>,
    tag: String,
    workers: Vec<ScanWorker>,
}

impl<'a> ModelTrials<'a> {
    /// The exact model's trials of `setup`.
    fn exact(o: &'a DesignOptions, computed: &'a Cell<u64>, setup: ScanSetup) -> ModelTrials<'a> {
        ModelTrials {
            o,
            computed,
            model: ScanModel::Exact,
            setup,
            settings: Vec::new(),
            tag: String::new(),
            workers: Vec::new(),
        }
    }
}

impl Trials for ModelTrials<'_> {
    fn count(&mut self, jitter: JitterScale, track_width: f64, runs: u64) -> Result<(u64, u64)> {
        let setup = ScanSetup { track_width, jitter_scale: jitter, ..self.setup };
        let exact = Exact { settings: self.settings.clone(), ..Exact::new(setup, self.o.system.clone(), true) };
        let e = Scan::new(self.model, exact)?;
        let scaled = if jitter.is_nominal() { String::new() } else { format!("-n{}-t{}", jitter.sigma_n, jitter.tau) };
        let name = format!(
            "design-{}-c{}-g{:.4}-d{:.6}-u{:.4}-f{}-j{}{scaled}{}-s{}.jsonl",
            self.model,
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
        if self.model == ScanModel::Exact {
            self.computed.set(self.computed.get() + ledger.computed());
        }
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

/// The design at one speed: the nominal one and, if asked for, the robust one.
fn design_at(o: &DesignOptions, computed: &Cell<u64>, controller: PaperController, speed: f64) -> Result<SpeedDesign> {
    let s = setup(o, controller, speed)?;
    let sc = scan(o, speed, s.sigma_uc);
    let sigma_n = if o.jitter == JitterMode::Off { 0.0 } else { s.sigma_n };
    let analytic_width = if sigma_n > 0.0 { s.track_width } else { 2.0 * s.rd };
    let mut trials = ModelTrials::exact(o, computed, s);
    // Without jitter the set's jitters are all the same, none: the nominal design is robust.
    let set = match o.robust.map(|r| r.points()) {
        Some(set) if set.len() > 1 && o.jitter != JitterMode::Off => Some(set),
        _ => None,
    };
    let report = set.as_deref().unwrap_or_default();
    let nominal =
        search(&mut trials, sc, o.sampling, (&[JitterScale::NOMINAL], report), Start::Guess(analytic_width), s.rd)?;
    let robust = match &set {
        Some(set) => {
            Some(search(&mut trials, sc, o.sampling, (set, &[]), Start::Optimum(nominal.exact.track_width), s.rd)?)
        }
        None => None,
    };
    let at_analytic = precise(&mut trials, sc, o.sampling, JitterScale::NOMINAL, analytic_width)?;
    // Without jitter the design's tracks just touch (D_t = 2 R_d): Eq. P_tot's limit, nothing missed.
    let p_analytic = if sigma_n > 0.0 { p_tot(analytic_width, s.rd, sigma_n, DESIGN_PAIRS) } else { 0.0 };
    let rd = |p: f64| if sigma_n > 0.0 { rd_for(p, analytic_width, sigma_n) } else { None };
    let mut design = SpeedDesign {
        speed,
        rd: s.rd,
        sigma_n,
        analytic: Analytic {
            track_width: analytic_width,
            p_fail: p_analytic,
            t_ms: sc.t_ms(analytic_width, p_analytic),
            exact: at_analytic,
        },
        nominal,
        robust,
        effective_rd: EffectiveRd {
            value: rd(at_analytic.p_fail),
            low: rd(at_analytic.high),
            high: rd(at_analytic.low),
        },
        tornado: None,
    };
    if o.sensitivity {
        design.tornado = Some(tornado(o, computed, controller, &design)?);
    }
    Ok(design)
}

/// The sensitivity of a speed's flown design: each knob changed alone, at the design's width,
/// on the runs of the design's own evaluation at `Sampling::compare` runs.
fn tornado(o: &DesignOptions, computed: &Cell<u64>, controller: PaperController, d: &SpeedDesign) -> Result<Tornado> {
    // The values the knobs scale are the system's (its parameters, or its FMUs' start values).
    let system = master::System::load(&o.system, &[], &[], master::Conformance::default())?;
    let value = |path: &str| match system.parameter(path)? {
        Some(master::Value::Real(x)) => Ok(x),
        other => fail!(Study, "{path} is {other:?}, not a Real parameter"),
    };
    let width = d.flown().exact.track_width;
    let runs = o.sampling.compare;
    let base = setup(o, controller, d.speed)?;
    let reference = scan(o, d.speed, base.sigma_uc).evaluate(
        &mut ModelTrials::exact(o, computed, base),
        JitterScale::NOMINAL,
        width,
        runs,
    )?;
    let mut changes = Vec::new();
    for knob in knobs() {
        for factor in knob.factors() {
            let f = factor.unwrap_or(1.0);
            let mut trials = ModelTrials::exact(o, computed, base);
            let mut jitter = JitterScale::NOMINAL;
            let parameter = match &knob {
                Knob::SigmaUc => {
                    trials.setup.sigma_uc *= f;
                    "sigma_uc".to_string()
                }
                Knob::Fmu(name, paths) => {
                    trials.settings =
                        paths.iter().map(|p| Ok(Setting::at(p, value(p)? * f)?)).collect::<Result<Vec<_>>>()?;
                    let variable = paths[0].split_once('.').map_or(paths[0].as_str(), |(_, v)| v);
                    trials.tag = format!("-{variable}{f}");
                    name.to_string()
                }
                Knob::Jitter(name, scale) => {
                    jitter = scale(f);
                    name.to_string()
                }
                Knob::Model(name, model) => {
                    trials.model = *model;
                    name.to_string()
                }
            };
            let sc = scan(o, d.speed, trials.setup.sigma_uc);
            let at_design = sc.evaluate(&mut trials, jitter, width, runs)?;
            changes.push(Sensitivity { parameter, factor, at_design });
        }
    }
    Ok(Tornado { reference, changes })
}

/// The exact model, the HSM through the camera's windows and the HSM at the design to fly, with
/// the modelled jitter, each to the reported precision.
fn model_uncertainty(
    o: &DesignOptions,
    computed: &Cell<u64>,
    controller: PaperController,
    d: &SpeedDesign,
) -> Result<ModelUncertainty> {
    let base = setup(o, controller, d.speed)?;
    let sc = scan(o, d.speed, base.sigma_uc);
    let models = [ScanModel::Exact, ScanModel::HsmCamera, ScanModel::Hsm]
        .into_iter()
        .map(|model| {
            let mut trials = ModelTrials { model, ..ModelTrials::exact(o, computed, base) };
            let e = precise(&mut trials, sc, o.sampling, JitterScale::NOMINAL, d.flown().exact.track_width)?;
            Ok((model.key().to_string(), e))
        })
        .collect::<Result<Vec<_>>>()?;
    let p = models.iter().map(|m| m.1.p_fail);
    let spread = p.clone().fold(f64::NEG_INFINITY, f64::max) - p.fold(f64::INFINITY, f64::min);
    Ok(ModelUncertainty { models, spread })
}

/// The speed of least T_ms among designs.
fn least_t_ms(speeds: &[SpeedDesign], design: impl Fn(&SpeedDesign) -> &Found) -> usize {
    (0..speeds.len())
        .min_by(|&a, &b| design(&speeds[a]).exact.t_ms.total_cmp(&design(&speeds[b]).exact.t_ms))
        .expect("speeds")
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
        let best = least_t_ms(&speeds, SpeedDesign::flown);
        let best_nominal = least_t_ms(&speeds, |s| &s.nominal);
        let model_uncertainty = if o.sensitivity && o.jitter == JitterMode::Platform {
            Some(model_uncertainty(o, &computed, controller, &speeds[best])?)
        } else {
            None
        };
        controllers.push(ControllerDesign { controller, speeds, best, best_nominal, model_uncertainty });
    }
    Ok(Design {
        target: o.target,
        level: o.level,
        sigma_uc: o.sigma_uc,
        confidence: o.confidence,
        sampling: o.sampling,
        seed: o.seed,
        robust: o.robust,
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

    /// A synthetic model whose P_fail at a width and a jitter is known, run i's miss decided by
    /// one uniform number per run, the same at every width and jitter (common random numbers).
    fn jittered(p: impl Fn(JitterScale, f64) -> f64) -> impl FnMut(JitterScale, f64, u64) -> Result<(u64, u64)> {
        let u: Vec<f64> = {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
            (0..400_000).map(|_| rng.random::<f64>()).collect()
        };
        move |j, d, n| Ok((u[..n as usize].iter().filter(|&&x| x < p(j, d)).count() as u64, n))
    }

    /// The same at every jitter.
    fn synthetic(p: impl Fn(f64) -> f64) -> impl FnMut(JitterScale, f64, u64) -> Result<(u64, u64)> {
        jittered(move |_, d| p(d))
    }

    const NOMINAL: &[JitterScale] = &[JitterScale::NOMINAL];
    /// Far from any width the tests search, so that none is flagged.
    const RD: f64 = 1.0;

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
        let Found { largest_allowed: largest, exact, evaluations, .. } =
            search(&mut trials, scan(), sampling, (NOMINAL, &[]), Start::Guess(4.0 * URAD), RD).unwrap();
        let largest = largest.unwrap();
        // Where the upper bound at 16 000 runs meets the target: about 0.3 pp below, 5 - 0.3 * ln(1.07).
        assert!((largest / URAD - 4.98).abs() < 0.03, "largest allowed {} urad", largest / URAD);
        assert!(exact.track_width <= largest && exact.high <= 0.0455, "{exact:?}");
        assert!(exact.high - exact.p_fail <= 0.003, "{exact:?}");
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
        let Found { largest_allowed: largest, exact, .. } =
            search(&mut synthetic(curve), scan(), Sampling::full(), (NOMINAL, &[]), Start::Guess(5.0 * URAD), RD)
                .unwrap();
        let largest = largest.unwrap();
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

    /// A gap-filling model: tracks wider than 2 R_d = 6.6 urad leave gaps; without jitter every
    /// receiver in them is missed, the nominal jitter fills them (P_fail grows slowly past
    /// 2 R_d), a larger one fills them a little worse.
    fn gap_filling(j: JitterScale, d: f64) -> f64 {
        let gap = (d / URAD - 6.6).max(0.0);
        if j.sigma_n == 0.0 { (gap / (d / URAD)).min(1.0) } else { (0.004 * gap * j.sigma_n.max(1.0)).min(1.0) }
    }

    #[test]
    fn a_width_that_relies_on_jitter_is_refused_when_the_no_jitter_limit_is_in_the_set() {
        let rd = 3.3 * URAD;
        let set = UncertaintySet::new(&[0.5, 1.5], &[0.5, 2.0], true).unwrap();
        let sampling = Sampling { bisections: 8, ..Sampling::full() };
        let nominal =
            search(&mut jittered(gap_filling), scan(), sampling, (NOMINAL, &[]), Start::Guess(6.0 * URAD), rd).unwrap();
        // The nominal jitter allows tracks far wider than 2 R_d: the design leans on the jitter,
        // and is flagged, its no-jitter P_fail beside it.
        assert!(nominal.exact.track_width > 2.2 * rd && nominal.gap_filling, "{:?}", nominal.exact);
        let alone = nominal.no_jitter().unwrap();
        assert!(alone.p_fail > 0.05 && alone.track_width == nominal.exact.track_width, "{alone:?}");
        // Across the set, the no-jitter limit refuses every width past 2 R_d.
        let robust = search(
            &mut jittered(gap_filling),
            scan(),
            sampling,
            (&set.points(), &[]),
            Start::Optimum(nominal.exact.track_width),
            rd,
        )
        .unwrap();
        // Past 2 R_d the uncovered share of the area, gap / D_t, is missed without jitter: the
        // widest allowed misses no more than the target there.
        let widest = 2.0 * rd / (1.0 - 0.0455);
        let largest = robust.largest_allowed.unwrap();
        assert!(largest <= widest, "{} urad", largest / URAD);
        assert!(robust.exact.track_width < 0.9 * nominal.exact.track_width, "{:?}", robust.exact);
        assert!(robust.no_jitter().unwrap().high <= 0.0455, "{:?}", robust.no_jitter());
        assert!(robust.worst().high <= 0.0455, "{:?}", robust.worst());
        // Every width up to the largest allowed was allowed at every point of the set: some
        // evaluation there puts its upper bound within the target.
        for w in robust.evaluations.iter().map(|e| e.track_width).filter(|&w| w <= largest) {
            for p in set.points() {
                let within = |e: &&Evaluation| e.track_width == w && e.jitter == p && e.high <= 0.0455;
                assert!(robust.evaluations.iter().any(|e| within(&e)), "{} urad at {p:?}", w / URAD);
            }
        }
        assert_eq!(robust.across.len(), set.points().len() - 1);
        // The set refuses the nominal optimum: the robust optimum is its largest allowed width.
        let stepped = largest * (1.0 - sampling.resolution() * f64::from(robust.backed_off));
        assert!((robust.exact.track_width - stepped).abs() < 1e-12 * largest, "{:?}", robust.exact);
        // Without the no-jitter limit in the set, the gap-filling width is allowed again.
        let without = UncertaintySet { no_jitter: false, ..set };
        let wide = search(
            &mut jittered(gap_filling),
            scan(),
            sampling,
            (&without.points(), &[]),
            Start::Guess(6.0 * URAD),
            rd,
        )
        .unwrap();
        assert!(wide.largest_allowed.unwrap() > 2.2 * rd, "{:?}", wide.largest_allowed);
    }

    #[test]
    fn a_robust_design_is_the_nominal_optimum_where_the_set_allows_it() {
        // Every jitter of the set fails less than the nominal one: the set allows what the
        // nominal jitter allows, and the robust search stops at the nominal optimum.
        let curve = |j: JitterScale, d: f64| (0.002 * (d / URAD - 3.0).max(0.0).powi(4) * j.sigma_n.min(1.0)).min(1.0);
        let set = UncertaintySet::new(&[0.5, 1.0], &[0.5, 2.0], true).unwrap().points();
        let sampling = Sampling::full();
        let nominal =
            search(&mut jittered(curve), scan(), sampling, (NOMINAL, &[]), Start::Guess(5.0 * URAD), RD).unwrap();
        let optimum = Start::Optimum(nominal.exact.track_width);
        let robust = search(&mut jittered(curve), scan(), sampling, (&set, &[]), optimum, RD).unwrap();
        assert_eq!((robust.exact, robust.largest_allowed, robust.backed_off), (nominal.exact, None, 0));
        // No golden-section search: the only evaluations at the nominal jitter are its decision's
        // and its final evaluation's, all at the optimum.
        assert!(robust.evaluations.iter().all(|e| e.track_width == nominal.exact.track_width));
    }

    #[test]
    fn a_width_whose_final_evaluation_exceeds_the_target_is_stepped_down_until_none_does() {
        // Runs past the decisions' 16 000 fail half as often again: a width allowed by its
        // decision has its upper bound above the target once evaluated on more runs.
        let u: Vec<f64> = {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
            (0..400_000).map(|_| rng.random::<f64>()).collect()
        };
        let curve = |d: f64| 0.0455 * ((d / URAD - 5.0) / 0.3).exp();
        let mut trials = |_: JitterScale, d: f64, n: u64| -> Result<(u64, u64)> {
            let later = |i: usize| if i < 16_000 { 1.0 } else { 1.5 };
            Ok(((0..n as usize).filter(|&i| u[i] < curve(d) * later(i)).count() as u64, n))
        };
        // An optimum beyond the constraint: the design is the largest allowed width.
        let start = Start::Optimum(5.5 * URAD);
        let sampling = Sampling::full();
        let found = search(&mut trials, scan(), sampling, (NOMINAL, &[]), start, RD).unwrap();
        let largest = found.largest_allowed.unwrap();
        assert!(found.backed_off > 0, "{found:?}");
        assert!(found.exact.high <= 0.0455, "{:?}", found.exact);
        // The step before the last was refused by its final evaluation.
        let before = found.exact.track_width / (1.0 - sampling.resolution() * f64::from(found.backed_off))
            * (1.0 - sampling.resolution() * f64::from(found.backed_off - 1));
        assert!(
            found.evaluations.iter().any(|e| (e.track_width - before).abs() < 1e-12 * largest && e.high > 0.0455),
            "{:?}",
            found.evaluations
        );
    }

    #[test]
    fn the_set_is_the_box_corners_the_nominal_and_the_no_jitter_limit() {
        let set = UncertaintySet::new(&[0.5, 1.5], &[0.5, 2.0], true).unwrap();
        let p = set.points();
        assert_eq!(p.len(), 6);
        assert_eq!((p[0], p[5]), (JitterScale::NOMINAL, JitterScale::NONE));
        assert!(p.contains(&JitterScale { sigma_n: 1.5, tau: 0.5 }));
        assert_eq!(UncertaintySet::new(&[1.0, 1.0], &[1.0, 1.0], false).unwrap().points(), NOMINAL);
        let e = UncertaintySet::new(&[1.5, 0.5], &[0.5, 2.0], true).unwrap_err();
        assert!(e.cli().starts_with("--sigma-n-range: 1.5,0.5"), "{}", e.cli());
        let e = UncertaintySet::new(&[0.5, 1.5], &[2.0], true).unwrap_err();
        assert!(e.cli().starts_with("--tau-range: [2.0]: expected two"), "{}", e.cli());
        assert!(UncertaintySet::new(&[0.0, 1.5], &[0.5, 2.0], true).is_err());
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
