//! `lisa-acq reproduce`: the paper's Figs. 2 to 7 from the FMUs and the analytical models, with a
//! Markdown report in which every number the paper states stands beside ours.
//!
//! `--figure 8` stands for the constellation acquisition times. Monte Carlo points are
//! single-scan campaigns (`mc`) and full-sequence campaigns of the systems, their results kept under
//! `<out>/campaigns/` so that an interrupted reproduction resumes. `--quick` shrinks grids and
//! sample sizes so that the whole reproduction fits a CI run; the default uses the paper's sample
//! sizes.

use crate::{jitter_report, rd_report};
use acquisition::analytic::{multi_scan_time, single_scan_time};
use acquisition::hsm::frozen_p_fail;
use acquisition::{design_track_width, p_fail_two_track, p_tot, Configuration};
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use studies::radius::Sensor;
use studies::single_scan::{summarise, Exact, Hsm, HsmCamera, ScanSetup, Summary};

use units::URAD;
const DESIGN: f64 = acquisition::DESIGN_P_FAIL;
/// The wider scan region of Fig. 7's second curve, R_uc = 4.40 sigma_uc.
const WIDER_CONFIDENCE: f64 = 4.40;

pub struct Options {
    pub out: PathBuf,
    pub quick: bool,
    pub runs: Option<u64>,
    pub figures: Vec<u32>,
    pub threads: usize,
    pub seed: u64,
    pub fmu_dir: PathBuf,
}

use studies::design::{self, Controller, Jitter, Model};
use studies::paper::JITTER as PAPER_JITTER;

struct Reproduction<'a> {
    o: &'a Options,
    setup: Sensor,
    report: String,
    /// The paper's numbers beside ours, for the table at the top of the report.
    summary: Vec<Row>,
    /// Each controller's jitter as our AttitudeControl FMU produces it, measured once.
    jitter: [Option<studies::jitter::Statistics>; 2],
}

/// One number the paper states, and ours.
struct Row {
    quantity: String,
    paper: String,
    ours: String,
    deviation: String,
    why: &'static str,
}

impl Reproduction<'_> {
    /// The length of the jitter series every figure's statistics come from [s].
    fn jitter_duration(&self) -> f64 {
        if self.o.quick {
            4000.0
        } else {
            40_000.0
        }
    }

    fn jitter(&mut self, controller: Controller) -> Result<studies::jitter::Statistics> {
        let slot = controller.fmu_value() as usize;
        if self.jitter[slot].is_none() {
            let fmu = self.o.fmu_dir.join("AttitudeControl.fmu");
            self.jitter[slot] = Some(studies::jitter::measure(&fmu, controller, self.jitter_duration(), 1)?);
        }
        Ok(self.jitter[slot].clone().expect("measured above"))
    }

    /// A computed value against the paper's.
    fn compare(&mut self, quantity: impl Into<String>, paper: f64, ours: f64, digits: usize, why: &'static str) {
        self.summary.push(Row {
            quantity: quantity.into(),
            paper: format!("{paper}"),
            ours: format!("{ours:.digits$}"),
            deviation: format!("{:+.1} %", 100.0 * (ours - paper) / paper),
            why,
        });
    }

    /// A Monte Carlo estimate with its 95 % interval [low, high] against the paper's value.
    fn compare_estimate(
        &mut self,
        quantity: impl Into<String>,
        paper: f64,
        (ours, low, high): (f64, f64, f64),
        unit: Unit,
        why: &'static str,
    ) {
        let show = |x: f64| match unit {
            Unit::Percent => format!("{:.3} %", 100.0 * x),
            Unit::Seconds => format!("{x:.2} s"),
        };
        let deviation = if (low..=high).contains(&paper) {
            "within the 95 % interval".to_string()
        } else {
            format!("{:+.1} %, outside the 95 % interval", 100.0 * (ours - paper) / paper)
        };
        self.summary.push(Row {
            quantity: quantity.into(),
            paper: show(paper),
            ours: format!("{} [{}, {}]", show(ours), show(low), show(high)),
            deviation,
            why,
        });
    }
}

#[derive(Clone, Copy)]
enum Unit {
    Percent,
    Seconds,
}

fn estimate(s: &Summary) -> (f64, f64, f64) {
    (s.p_fail.value, s.p_fail.low, s.p_fail.high)
}

impl Reproduction<'_> {
    fn runs(&self, full: u64) -> u64 {
        self.o.runs.unwrap_or(if self.o.quick { (full / 150).max(200) } else { full })
    }

    fn scan(&self, controller: Controller, speed: f64, track_width: f64, rd: f64, confidence: f64) -> ScanSetup {
        ScanSetup {
            controller,
            speed,
            track_width,
            sigma_uc: design::sigma_uc(),
            confidence,
            rd,
            jitter: Jitter::Platform,
            sigma_n: controller.paper().rms,
        }
    }

    /// P_fail of one configuration by one model, resumable under campaigns/.
    fn campaign(&self, model: Model, s: ScanSetup, runs: u64) -> Result<Summary> {
        let name = format!(
            "{model}-c{}-g{:.4}-d{:.4}-f{}-j{}{:.4}-n{runs}-s{}.jsonl",
            s.controller,
            s.speed / URAD,
            s.track_width / URAD,
            s.confidence,
            s.jitter,
            s.sigma_n / URAD,
            self.o.seed
        );
        let path = self.o.out.join("campaigns").join(name);
        let records = match model {
            Model::Hsm => campaign::execute(&Hsm(s), runs, self.o.seed, &path, self.o.threads)?,
            Model::HsmCamera => campaign::execute(&HsmCamera(s), runs, self.o.seed, &path, self.o.threads)?,
            Model::Exact => {
                let e = Exact {
                    setup: s,
                    system: self.o.fmu_dir.join("single_scan.ssp"),
                    fmu_dirs: Vec::new(),
                    step: None,
                    coupling: studies::coupling::Coupling::default(),
                };
                campaign::execute(&e, runs, self.o.seed, &path, self.o.threads)?
            }
        };
        Ok(summarise(&records))
    }
}

/// A speed in urad/s as printed in the paper (no floating-point residue).
fn speed_text(speed: f64) -> String {
    format!("{}", (speed / URAD * 1e3).round() / 1e3)
}

fn pct(p: f64) -> String {
    format!("{:.3} %", 100.0 * p)
}

fn interval(s: &Summary) -> String {
    format!(
        "{} [{:.3}, {:.3}] ({} / {})",
        pct(s.p_fail.value),
        100.0 * s.p_fail.low,
        100.0 * s.p_fail.high,
        s.p_fail.successes,
        s.p_fail.trials
    )
}

pub fn run(o: &Options) -> Result<()> {
    let started = std::time::Instant::now();
    std::fs::create_dir_all(&o.out).with_context(|| format!("cannot create {}", o.out.display()))?;
    let mut c = Reproduction {
        o,
        setup: Sensor::defaults()?,
        report: String::new(),
        summary: Vec::new(),
        jitter: [None, None],
    };
    let want = |n: u32| o.figures.is_empty() || o.figures.contains(&n);
    let mut header = String::new();
    writeln!(
        header,
        "# lisa-acq reproduction of the paper's results\n\nCommand: `lisa-acq reproduce{}`; seed {}; {} threads. \
         Angles in urad, P_fail with its 95 % Clopper-Pearson interval (misses / receivers inside R_uc).\n",
        if o.quick { " --quick" } else { "" },
        o.seed,
        o.threads
    )?;
    if want(2) {
        let all = [(Controller::Low, c.jitter(Controller::Low)?), (Controller::Mid, c.jitter(Controller::Mid)?)];
        jitter_report::show(&all, &o.fmu_dir.join("AttitudeControl.fmu"), c.jitter_duration(), 1, &o.out)?;
        writeln!(c.report, "## Fig. 2: platform jitter\n")?;
        writeln!(
            c.report,
            "| controller | sigma_n | paper | tau_0 s | paper | tau_1/2 s | paper |\n|---|---|---|---|---|---|---|"
        )?;
        for (k, s) in all {
            let p = &PAPER_JITTER[k as usize];
            const JITTER: &str = "the paper's time series are unpublished; ours match the physics notes' \
                                  independent evaluation of the printed controllers";
            c.compare(
                format!("Fig. 2, {}: sigma_n [urad]", p.controller),
                p.rms / URAD,
                0.5 * (s.rms[0] + s.rms[1]) / URAD,
                3,
                JITTER,
            );
            c.compare(format!("Fig. 2, {}: tau_0 [s]", p.controller), p.tau_0, s.tau_0, 2, JITTER);
            c.compare(format!("Fig. 2, {}: tau_1/2 [s]", p.controller), p.tau_half, s.tau_half, 2, JITTER);
            writeln!(
                c.report,
                "| {} | {:.3} | {} | {:.2} | {} | {:.2} | {} |",
                p.controller,
                0.5 * (s.rms[0] + s.rms[1]) / URAD,
                p.rms / URAD,
                s.tau_0,
                p.tau_0,
                s.tau_half,
                p.tau_half
            )?;
        }
        writeln!(c.report, "\nPlot: `fig2_jitter.svg`.\n")?;
    }
    if want(3) {
        rd_report::run(&[0.7, 1.4], 1.0 * URAD, &[], &o.out)?;
        writeln!(c.report, "## Fig. 3: radius of detection\n\n| gamma | R_d | paper |\n|---|---|---|")?;
        for (g, paper) in studies::paper::RADIUS_OF_DETECTION {
            let rd = c.setup.rd(g, 1.0 * URAD)? / URAD;
            let (g, paper) = (speed_text(g), paper / URAD);
            writeln!(c.report, "| {g} | {rd:.3} | {paper} |")?;
            c.compare(
                format!("Fig. 3: R_d at {g} urad/s [urad]"),
                paper,
                rd,
                3,
                "the paper reads R_d off its curve; the camera's datasheet is not public (our defaults in \
                 AcquisitionCamera's documentation)",
            );
        }
        writeln!(c.report, "\nPlot: `fig3_rd_track_width.svg`.\n")?;
    }
    let mut fig4_low = Vec::new();
    if want(4) || want(7) {
        fig4_low = fig4(&mut c, want(4))?;
    }
    let fig5 = if want(5) || want(6) { fig5(&mut c)? } else { Vec::new() };
    if want(6) {
        fig6(&mut c, &fig5)?;
    }
    if want(7) {
        fig7(&mut c, &fig4_low)?;
    }
    if want(8) {
        constellation(&mut c)?;
    }
    writeln!(c.report, "Total time: {:.0} s.", started.elapsed().as_secs_f64())?;
    writeln!(
        header,
        "## The paper's numbers beside ours\n\n\
         | quantity | paper | ours | deviation | why |\n|---|---|---|---|---|"
    )?;
    for r in &c.summary {
        writeln!(header, "| {} | {} | {} | {} | {} |", r.quantity, r.paper, r.ours, r.deviation, r.why)?;
    }
    writeln!(header)?;
    let markdown = header + &c.report;
    let path = o.out.join("report.md");
    std::fs::write(&path, &markdown)?;
    println!("wrote {}", path.display());
    let page = o.out.join("report.html");
    std::fs::write(&page, studies::report_html::render(&markdown, "lisa-acq reproduction", &o.out)?)?;
    println!("wrote {}", page.display());
    Ok(())
}

/// A Monte Carlo point: x, P_fail summary.
type Point = (f64, Summary);

/// Fig. 4: P_fail against D_t at the two operating points; returns the 50 mHz exact points.
fn fig4(c: &mut Reproduction, report: bool) -> Result<Vec<Point>> {
    let runs = c.runs(60_000);
    let mut low = Vec::new();
    let mut panels = Vec::new();
    if report {
        writeln!(c.report, "## Fig. 4: P_fail against track width ({runs} runs per point)\n")?;
    }
    for point in studies::paper::FIG4 {
        let (controller, speed) = (point.controller, point.speed);
        let (paper_rd, paper_dt) = (point.rd / URAD, point.track_width / URAD);
        let rd = c.setup.rd(speed, 1.0 * URAD)?;
        let sigma = controller.paper().rms;
        let design = design_track_width(rd, sigma).context("design width")?;
        let grid: Vec<f64> = if c.o.quick {
            vec![design - 0.8 * URAD, design]
        } else {
            (0..6).map(|k| design - 1.5 * URAD + 0.5 * URAD * k as f64).collect()
        };
        // The controlled experiment: the analytic model and the HSM with the jitter frozen during
        // each pass, both at the RMS our AttitudeControl FMU actually produces, separate the
        // effect of sigma_n from that of the jitter's correlations.
        let ours = c.jitter(controller)?;
        let our_sigma = 0.5 * (ours.rms[0] + ours.rms[1]);
        let mut hsm = Vec::new();
        let mut frozen = Vec::new();
        let mut exact = Vec::new();
        let mut camera = Vec::new();
        for &d in &grid {
            let setup = c.scan(controller, speed, d, rd, design::confidence());
            hsm.push((d, c.campaign(Model::Hsm, setup, runs)?));
            frozen.push((
                d,
                c.campaign(Model::Hsm, ScanSetup { jitter: Jitter::Frozen, sigma_n: our_sigma, ..setup }, runs)?,
            ));
            exact.push((d, c.campaign(Model::Exact, setup, runs)?));
            camera.push((d, c.campaign(Model::HsmCamera, setup, runs)?));
        }
        if report {
            let name = controller.name();
            writeln!(
                c.report,
                "### {name}, gamma {} urad/s, R_d {:.3} (paper {paper_rd}), sigma_n {}\n\n\
                 D_t for an analytical 4.55 %: {:.3} (paper {paper_dt}; {:.3} with the paper's R_d). \
                 Our AttitudeControl's sigma_n: {:.3}.\n\n\
                 | D_t | analytic N=3 | two-track | analytic, our sigma_n | frozen per pass, spiral geometry, our sigma_n | HSM, frozen per pass, our sigma_n | HSM | HSM, camera windows | exact |\n|---|---|---|---|---|---|---|---|---|",
                speed / URAD,
                rd / URAD,
                sigma / URAD,
                design / URAD,
                design_track_width(point.rd, sigma).unwrap_or(f64::NAN) / URAD,
                our_sigma / URAD
            )?;
            for (i, &d) in grid.iter().enumerate() {
                let spiral = c.scan(controller, speed, d, rd, design::confidence()).spiral();
                writeln!(
                    c.report,
                    "| {:.3} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    d / URAD,
                    pct(p_tot(d, rd, sigma, 3)),
                    pct(p_fail_two_track(d, rd, sigma)),
                    pct(p_tot(d, rd, our_sigma, 3)),
                    pct(frozen_p_fail(&spiral, rd, our_sigma, design::sigma_uc(), 200, 64)),
                    interval(&frozen[i].1),
                    interval(&hsm[i].1),
                    interval(&camera[i].1),
                    interval(&exact[i].1)
                )?;
            }
            // Every point draws the same receivers (the run seeds depend on the run index only).
            let first = &exact[0].1.outside;
            writeln!(
                c.report,
                "\nEvery D_t scans the same {} receivers, so the points share their random numbers. {} of them lie \
                 outside R_uc and do not count in P_fail ({}; exp(-F^2/2) = {}).\n",
                first.trials,
                first.successes,
                pct(first.value),
                pct((-0.5 * design::confidence().powi(2)).exp())
            )?;
        }
        if report {
            let name = controller.name();
            c.compare(
                format!("Fig. 4, {name}: D_t for an analytical 4.55 % [urad]"),
                paper_dt,
                design / URAD,
                3,
                "with our R_d (Fig. 3); the paper's own R_d gives 3.57 and 5.69, and its 3.5 is a slip (4.27 %)",
            );
            // The design width is the grid point nearest it.
            if let Some(i) = grid.iter().position(|&d| (d - design).abs() < 1e-12) {
                const LOWER: &str = "below: our smaller sigma_n, the spiral's first turn and the jitter's \
                                     correlation between passes; exact above HSM: the camera integrates a \
                                     moving beam over its window (see the Fig. 4 columns)";
                c.compare_estimate(
                    format!("Fig. 4, {name}: HSM P_fail at that D_t"),
                    DESIGN,
                    estimate(&hsm[i].1),
                    Unit::Percent,
                    LOWER,
                );
                c.compare_estimate(
                    format!("Fig. 4, {name}: HSM with camera windows, P_fail at that D_t"),
                    DESIGN,
                    estimate(&camera[i].1),
                    Unit::Percent,
                    LOWER,
                );
                c.compare_estimate(
                    format!("Fig. 4, {name}: exact P_fail at that D_t"),
                    DESIGN,
                    estimate(&exact[i].1),
                    Unit::Percent,
                    LOWER,
                );
            }
        }
        if controller == Controller::Low {
            low = exact.clone();
        }
        panels.push((controller, speed, rd, sigma, our_sigma, hsm, camera, exact));
    }
    if report {
        plot_fig4(&panels, &c.o.out.join("fig4_p_fail_track_width.svg"))?;
        writeln!(
            c.report,
            "The paper reports agreement of analytic, HSM and exact. Read the columns left to right: Eq. P_tot at \
             our smaller sigma_n; then the same assumption (a fresh offset for every pass, constant during it) \
             on the true spiral instead of Eq. P_tot's straight, equally spaced tracks, first integrated over the \
             offsets (`acquisition::hsm::frozen_p_fail`), then sampled by the HSM, which tests the geometry and \
             the counting; then the HSM and the exact model with the real jitter, whose correlation between \
             passes is what the analytic model leaves out. Away from the centre and the edge the spiral \
             reproduces Eq. P_tot; receivers within its first turn, which passes them from several sides, are \
             missed far less often, and that lowers the geometric value below Eq. P_tot (the last turn, with no \
             outer neighbour, raises it a little).\n\n\
             Where the exact model lies above the HSM (at 50 mHz and 6 urad/s), the column `HSM, camera windows` \
             tells why: the same HSM scan and jitter, but detected as the exact model's camera detects, by the \
             energy one window collects from the far field held over each master step, instead of the hard \
             sphere R_d (`lisa-acq mc hsm-camera`). R_d is defined for a straight, steady sweep with the window \
             centred on the closest approach; the beam's jitter during a 1/6 s window and the window's random \
             phase leave less energy in it, so the camera needs a closer pass. At 30 urad/s the window lasts \
             1/30 s and the difference vanishes.\n\n\
             Plot: `fig4_p_fail_track_width.svg`.\n"
        )?;
    }
    Ok(low)
}

/// controller, speed, R_d, the paper's sigma_n, ours, HSM, HSM with camera windows and exact points.
type Panel = (Controller, f64, f64, f64, f64, Vec<Point>, Vec<Point>, Vec<Point>);

fn plot_fig4(panels: &[Panel], path: &Path) -> Result<()> {
    studies::plot::svg(path, (1100, 500), |root| {
        for ((controller, speed, rd, sigma, our_sigma, hsm, camera, exact), area) in
            panels.iter().zip(root.split_evenly((1, 2)).iter())
        {
            let (lo, hi) =
                (hsm.first().map_or(2.0, |p| p.0 / URAD) - 0.3, hsm.last().map_or(6.0, |p| p.0 / URAD) + 0.3);
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{}, {} urad/s", controller.name(), speed / URAD), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(lo..hi, (1e-5f64..0.3f64).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("track width D_t [urad]")
                .y_desc("P_fail [%]")
                .y_label_formatter(&studies::plot::percent)
                .draw()?;
            let curve: Vec<(f64, f64)> = (0..=100)
                .map(|k| lo + (hi - lo) * k as f64 / 100.0)
                .map(|d| (d, p_tot(d * URAD, *rd, *sigma, 3).max(1e-6)))
                .collect();
            chart
                .draw_series(LineSeries::new(curve, BLACK.stroke_width(2)))?
                .label("analytic (Eq. P_tot, N = 3)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
            let ours: Vec<(f64, f64)> = (0..=100)
                .map(|k| lo + (hi - lo) * k as f64 / 100.0)
                .map(|d| (d, p_tot(d * URAD, *rd, *our_sigma, 3).max(1e-6)))
                .collect();
            chart
                .draw_series(DashedLineSeries::new(ours, 6, 4, BLACK.stroke_width(1)))?
                .label(format!("analytic at our sigma_n {:.2} urad", our_sigma / URAD))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
            for (points, colour, label, dx) in [
                (hsm, RGBColor(30, 60, 200), "HSM", -0.04),
                (camera, RGBColor(20, 150, 60), "HSM, camera windows", 0.0),
                (exact, RGBColor(200, 30, 30), "exact (FMUs)", 0.04),
            ] {
                let shifted: Vec<_> = points.iter().map(|(d, s)| (d / URAD + dx, s.p_fail)).collect();
                studies::plot::proportions(&mut chart, &shifted, colour, label)?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .border_style(BLACK)
                .background_style(WHITE)
                .draw()?;
        }
        Ok(())
    })
}

/// One Fig. 5 point.
struct SpeedPoint {
    controller: Controller,
    speed: f64,
    track_width: f64,
    summary: Summary,
    hsm: Summary,
    /// The HSM detected through the camera's windows.
    camera: Summary,
    /// The correlated-jitter approximation (the paper's dashed lines).
    correlated: f64,
}

/// The jitter measured on our AttitudeControl FMU: its normalised auto-correlation as a function
/// of the lag [s] (zero beyond the measured lags), tau_0 and tau_1/2 [s].
fn measured_acf(c: &mut Reproduction, controller: Controller) -> Result<(impl Fn(f64) -> f64, f64, f64)> {
    let stats = c.jitter(controller)?;
    let acf: Vec<f64> = stats.acf.into_iter().map(|(_, r)| r).collect();
    let at = move |lag: f64| {
        let x = lag * studies::jitter::SAMPLE_RATE;
        let i = x.floor() as usize;
        match (acf.get(i), acf.get(i + 1)) {
            (Some(a), Some(b)) => a + (b - a) * (x - i as f64),
            _ => 0.0,
        }
    };
    Ok((at, stats.tau_0, stats.tau_half))
}

fn fig5(c: &mut Reproduction) -> Result<Vec<SpeedPoint>> {
    let runs = c.runs(40_000);
    let speeds: Vec<f64> = if c.o.quick {
        vec![0.5, 6.0, 60.0, 500.0]
    } else {
        vec![0.2, 0.5, 1.0, 2.0, 4.0, 6.0, 10.0, 20.0, 30.0, 60.0, 100.0, 200.0, 500.0]
    };
    writeln!(
        c.report,
        "## Fig. 5: P_fail against scan speed, D_t for an analytical 4.55 % ({runs} runs per point and model)\n\n\
         | controller | gamma | R_d | D_t | correlated passes (dashed) | HSM | HSM, camera windows | exact |\n|---|---|---|---|---|---|---|---|"
    )?;
    let mut out = Vec::new();
    let mut curves = Vec::new();
    let mut regimes = Vec::new();
    for controller in Controller::ALL {
        let sigma = controller.paper().rms;
        let (acf, tau_0, tau_half) = measured_acf(c, controller)?;
        // gamma_- = 2 R_d / tau_1/2 with R_d at gamma_- itself (R_d falls with the speed).
        let mut g_minus = 2.0 * 3.0 * URAD / tau_half;
        for _ in 0..8 {
            g_minus = acquisition::analytic::gamma_minus(c.setup.rd(g_minus, 1.0 * URAD)?, tau_half);
        }
        let g_plus = acquisition::analytic::gamma_plus(design::sigma_uc(), tau_0);
        let name = controller.name();
        let (paper_minus, paper_plus) = studies::paper::REGIME_LIMITS[controller as usize];
        let (paper_minus, paper_plus) = (paper_minus / URAD, paper_plus / URAD);
        regimes.push(format!(
            "{name}: gamma_- {:.2} urad/s (paper {paper_minus}), gamma_+ {:.2} urad/s (paper {paper_plus}), \
             from our tau_1/2 {tau_half:.2} s and tau_0 {tau_0:.2} s",
            g_minus / URAD,
            g_plus / URAD
        ));
        const REGIME: &str = "from our jitter's tau_1/2 and tau_0 (Fig. 2)";
        c.compare(format!("Fig. 5, {name}: gamma_- [urad/s]"), paper_minus, g_minus / URAD, 2, REGIME);
        c.compare(format!("Fig. 5, {name}: gamma_+ [urad/s]"), paper_plus, g_plus / URAD, 2, REGIME);
        let correlated = |speed: f64| acquisition::analytic::correlated_p_fail(DESIGN, &acf, design::sigma_uc(), speed);
        curves.push((0..=60).map(|k| 0.2 * 2500f64.powf(k as f64 / 60.0)).map(|g| (g, correlated(g * URAD))).collect());
        for &g in &speeds {
            let speed = g * URAD;
            let rd = c.setup.rd(speed, 1.0 * URAD)?;
            let track_width = design_track_width(rd, sigma).context("design width")?;
            let setup = c.scan(controller, speed, track_width, rd, design::confidence());
            let summary = c.campaign(Model::Exact, setup, runs)?;
            let hsm = c.campaign(Model::Hsm, setup, runs)?;
            let camera = c.campaign(Model::HsmCamera, setup, runs)?;
            let point =
                SpeedPoint { controller, speed, track_width, summary, hsm, camera, correlated: correlated(speed) };
            writeln!(
                c.report,
                "| {} | {g} | {:.3} | {:.3} | {} | {} | {} | {} |",
                controller.name(),
                rd / URAD,
                track_width / URAD,
                pct(point.correlated),
                interval(&point.hsm),
                interval(&point.camera),
                interval(&point.summary)
            )?;
            out.push(point);
        }
    }
    for controller in Controller::ALL {
        let name = controller.name();
        let mine: Vec<&SpeedPoint> = out.iter().filter(|p| p.controller == controller).collect();
        let Some(peak) = mine.iter().max_by(|a, b| a.summary.p_fail.value.total_cmp(&b.summary.p_fail.value)) else {
            continue;
        };
        c.compare_estimate(
            format!("Fig. 5, {name}: peak exact P_fail (at {} urad/s)", speed_text(peak.speed)),
            DESIGN,
            estimate(&peak.summary),
            Unit::Percent,
            "the peak lies below P_lim for the reasons of Fig. 4",
        );
        for (end, p) in [("slowest", mine[0]), ("fastest", mine[mine.len() - 1])] {
            // With no miss, the fall is at least the ratio to the interval's upper limit.
            let (value, bound) = match p.summary.p_fail.successes {
                0 => (p.summary.p_fail.high, "at least "),
                _ => (p.summary.p_fail.value, ""),
            };
            let fall = peak.summary.p_fail.value / value;
            c.summary.push(Row {
                quantity: format!(
                    "Fig. 5, {name}: fall from the peak to the {end} speed ({} urad/s)",
                    speed_text(p.speed)
                ),
                paper: "10 or more".into(),
                ours: format!("{bound}{fall:.1}"),
                deviation: if fall >= 10.0 { "as the paper".into() } else { "a smaller fall".into() },
                why: if fall >= 10.0 {
                    ""
                } else {
                    "the correlated-passes line (Fig. 5, dashed) predicts as small a fall: our jitter decorrelates \
                     faster than the paper's (tau_1/2, Fig. 2), so revolutions stay less correlated"
                },
            });
        }
    }
    writeln!(
        c.report,
        "\nThe paper: the peak close to 4.55 % inside [gamma_-, gamma_+], falling by an order of magnitude or more \
         towards both ends. The dashed lines are the paper's approximation P_fail = P_lim E_r[1 - r_xx(2 pi r/gamma)] \
         with the auto-correlation r_xx of our AttitudeControl's jitter. Below some 10 urad/s the exact model \
         misses more than the HSM, by a factor that grows as the speed falls: the camera window gamma t_int = \
         1 urad then lasts seconds, during which the jitter moves the beam, and the column `HSM, camera \
         windows` (the HSM detected through the camera's windows, as in Fig. 4) follows the exact model.\n\n\
         Plot: `fig5_p_fail_speed.svg`.\n"
    )?;
    for r in regimes {
        writeln!(c.report, "- {r}")?;
    }
    writeln!(c.report)?;
    plot_fig5(&out, &curves, &c.o.out.join("fig5_p_fail_speed.svg"))?;
    Ok(out)
}

fn plot_fig5(points: &[SpeedPoint], curves: &[Vec<(f64, f64)>], path: &Path) -> Result<()> {
    studies::plot::svg(path, (900, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((0.1f64..1000.0f64).log_scale(), (1e-5f64..0.2f64).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("scan speed gamma [urad/s]")
            .y_desc("P_fail [%]")
            .x_label_formatter(&studies::plot::plain)
            .y_label_formatter(&studies::plot::percent)
            .draw()?;
        chart
            .draw_series(DashedLineSeries::new([(0.1, DESIGN), (1000.0, DESIGN)], 3, 3, BLACK.stroke_width(1)))?
            .label("P_lim = 4.55 %")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
        for (controller, curve) in curves.iter().enumerate() {
            let name = Controller::ALL[controller].name();
            chart
                .draw_series(DashedLineSeries::new(
                    curve.iter().map(|&(g, p)| (g, p.max(1e-6))),
                    8,
                    4,
                    BLACK.stroke_width(2),
                ))?
                .label(format!("correlated passes, {name}"))
                // Dashed in the legend as in the plot.
                .legend(|(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], BLACK.stroke_width(2))
                        + PathElement::new(vec![(12, 0), (20, 0)], BLACK.stroke_width(2))
                });
            let palette =
                [[RGBColor(30, 60, 200), RGBColor(200, 30, 30)], [RGBColor(0, 150, 200), RGBColor(230, 120, 0)]];
            let [hsm_colour, exact_colour] = palette[controller];
            let of = |f: fn(&SpeedPoint) -> &Summary| -> Vec<(f64, campaign::Proportion)> {
                points
                    .iter()
                    .filter(|p| p.controller == Controller::ALL[controller])
                    .map(|p| (p.speed / URAD, f(p).p_fail))
                    .collect()
            };
            studies::plot::proportions(&mut chart, &of(|p| &p.hsm), hsm_colour, &format!("HSM, {name}"))?;
            studies::plot::proportions(
                &mut chart,
                &of(|p| &p.summary),
                exact_colour,
                &format!("exact (FMUs), {name}"),
            )?;
        }
        // Below 1 urad/s and P_fail 0.01 % no point is drawn.
        studies::plot::legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    })
}

fn t_ms(p: &SpeedPoint, confidence: f64) -> f64 {
    multi_scan_time(single_scan_time(design::sigma_uc(), p.track_width, p.speed), confidence, p.summary.p_fail.value)
}

fn fig6(c: &mut Reproduction, points: &[SpeedPoint]) -> Result<()> {
    writeln!(c.report, "## Fig. 6: mean search time T_ms against scan speed (Eq. multi_scan with the exact P_fail)\n\n| controller | gamma | T_ms [s] | analytic (4.55 %) [s] |\n|---|---|---|---|")?;
    for p in points {
        let analytic =
            multi_scan_time(single_scan_time(design::sigma_uc(), p.track_width, p.speed), design::confidence(), DESIGN);
        writeln!(
            c.report,
            "| {} | {} | {:.2} | {:.2} |",
            p.controller.name(),
            speed_text(p.speed),
            t_ms(p, design::confidence()),
            analytic
        )?;
    }
    writeln!(c.report, "\nThe paper (50 mHz): about 240 s at 1 urad/s down to about 1.8 s at 200 urad/s.\n\nPlot: `fig6_search_time_speed.svg`.\n")?;
    for (speed, paper) in studies::paper::SEARCH_TIMES {
        let g = speed_text(speed);
        if let Some(p) =
            points.iter().find(|p| p.controller == Controller::Low && (p.speed - speed).abs() < 1e-9 * URAD)
        {
            c.compare(
                format!("Fig. 6, low: T_ms at {g} urad/s [s]"),
                paper,
                t_ms(p, design::confidence()),
                2,
                "read off the paper's plot; our P_fail and D_t as in Fig. 5",
            );
        }
    }
    plot_fig6(points, &c.o.out.join("fig6_search_time_speed.svg"))
}

fn fig7(c: &mut Reproduction, low: &[Point]) -> Result<()> {
    let speed = 6.0 * URAD;
    let rd = c.setup.rd(speed, 1.0 * URAD)?;
    writeln!(c.report, "## Fig. 7: T_ms against track width (50 mHz, 6 urad/s)\n")?;
    let (paper, f_design) = (studies::paper::FIG7, design::confidence());
    let paper_rd = studies::paper::FIG4[1].rd;
    let base = Configuration {
        rd,
        sigma_n: PAPER_JITTER[0].rms,
        sigma_uc: design::sigma_uc(),
        speed,
        confidence: f_design,
        pairs: design::DESIGN_PAIRS,
    };
    for (f, r, whose) in [(f_design, rd, "our"), (WIDER_CONFIDENCE, rd, "our"), (f_design, paper_rd, "the paper's")] {
        let cfg = Configuration { rd: r, confidence: f, ..base };
        let (d, p, t) = cfg.optimum();
        if f == f_design {
            let why = if whose == "our" { "our R_d at 6 urad/s is larger (Fig. 3)" } else { "" };
            let at_design = cfg.at(paper.design_track_width).1;
            c.compare(format!("Fig. 7: optimum T_ms, {whose} R_d [s]"), paper.optimum_time, t, 2, why);
            let paper_d = paper.optimum_track_width / URAD;
            c.compare(format!("Fig. 7: optimum D_t, {whose} R_d [urad]"), paper_d, d / URAD, 3, why);
            let paper_p = 100.0 * paper.optimum_p_fail;
            c.compare(format!("Fig. 7: P_fail at the optimum, {whose} R_d [%]"), paper_p, 100.0 * p, 3, why);
            c.compare(format!("Fig. 7: T_ms at D_t 5.7, {whose} R_d [s]"), paper.design_time, at_design, 2, why);
        }
        writeln!(
            c.report,
            "- F = {f}, {whose} R_d {:.3}: analytic optimum T_ms {t:.2} s at D_t {:.3} (P_fail {}); T_ms(5.7) {:.2} s",
            r / URAD,
            d / URAD,
            pct(p),
            cfg.at(5.7 * URAD).1
        )?;
    }
    writeln!(
        c.report,
        "- paper: optimum {:.1} s at D_t {} (P_fail {} %), {} s at D_t {} (F = {f_design})\n",
        paper.optimum_time,
        paper.optimum_track_width / URAD,
        100.0 * paper.optimum_p_fail,
        paper.design_time,
        paper.design_track_width / URAD
    )?;
    writeln!(
        c.report,
        "| D_t | T_ms, Eq. P_tot, F = {f_design} [s] | from exact P_fail [s] | F = {WIDER_CONFIDENCE:.2} [s] | from exact P_fail [s] |\n|---|---|---|---|---|"
    )?;
    let cfg = base;
    for (d, s) in low {
        let exact = |f: f64| multi_scan_time(single_scan_time(cfg.sigma_uc, *d, speed), f, s.p_fail.value);
        let analytic = |f: f64| Configuration { confidence: f, ..cfg }.at(*d).1;
        writeln!(
            c.report,
            "| {:.3} | {:.2} | {:.2} | {:.2} | {:.2} |",
            d / URAD,
            analytic(f_design),
            exact(f_design),
            analytic(WIDER_CONFIDENCE),
            exact(WIDER_CONFIDENCE)
        )?;
    }
    writeln!(c.report, "\nPlot: `fig7_search_time_track_width.svg`.\n")?;
    plot_fig7(&cfg, low, &c.o.out.join("fig7_search_time_track_width.svg"))
}

/// Fig. 6: T_ms from the exact P_fail (markers) and at the design's 4.55 % (dashed), per controller.
fn plot_fig6(points: &[SpeedPoint], path: &Path) -> Result<()> {
    let analytic = |p: &SpeedPoint| {
        multi_scan_time(single_scan_time(design::sigma_uc(), p.track_width, p.speed), design::confidence(), DESIGN)
    };
    studies::plot::svg(path, (800, 520), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((0.1f64..1000.0f64).log_scale(), (0.5f64..3000.0f64).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("scan speed gamma [urad/s]")
            .y_desc("T_ms [s]")
            .x_label_formatter(&studies::plot::plain)
            .y_label_formatter(&studies::plot::plain)
            .draw()?;
        for controller in Controller::ALL {
            let colour = [RGBColor(30, 60, 200), RGBColor(200, 30, 30)][controller as usize];
            let name = controller.name();
            let mine: Vec<&SpeedPoint> = points.iter().filter(|p| p.controller == controller).collect();
            let series: Vec<(f64, f64)> =
                mine.iter().map(|p| (p.speed / URAD, t_ms(p, design::confidence()))).collect();
            chart
                .draw_series(LineSeries::new(series.clone(), colour.stroke_width(2)))?
                .label(format!("exact P_fail, {name}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            chart.draw_series(series.into_iter().map(|p| TriangleMarker::new(p, 5, colour.filled())))?;
            chart
                .draw_series(DashedLineSeries::new(
                    mine.iter().map(|p| (p.speed / URAD, analytic(p))),
                    6,
                    4,
                    colour.stroke_width(1),
                ))?
                .label(format!("P_fail = 4.55 %, {name}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1)));
        }
        chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw()?;
        Ok(())
    })
}

/// Fig. 7: T_ms against D_t from Eq. P_tot (lines) and from the exact P_fail (markers), F = 3.44
/// and 4.40.
fn plot_fig7(cfg: &Configuration, low: &[Point], path: &Path) -> Result<()> {
    studies::plot::svg(path, (800, 520), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(3.0f64..8.0f64, 40.0f64..120.0f64)?;
        chart.configure_mesh().x_desc("track width D_t [urad]").y_desc("T_ms [s]").draw()?;
        for (f, colour) in [(design::confidence(), RGBColor(200, 30, 30)), (WIDER_CONFIDENCE, RGBColor(30, 60, 200))] {
            let c = Configuration { confidence: f, ..*cfg };
            let curve = (0..=100).map(|k| 3.0 + 5.0 * k as f64 / 100.0).map(|d| (d, c.at(d * URAD).1));
            chart
                .draw_series(LineSeries::new(curve, colour.stroke_width(2)))?
                .label(format!("Eq. P_tot, F = {f}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            let exact = low.iter().map(|(d, s)| {
                let t = multi_scan_time(single_scan_time(c.sigma_uc, *d, c.speed), f, s.p_fail.value);
                TriangleMarker::new((d / URAD, t), 5, colour.filled())
            });
            chart
                .draw_series(exact)?
                .label(format!("exact P_fail, F = {f}"))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, colour.filled()));
        }
        chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw()?;
        Ok(())
    })
}

/// The acquisition time of one arm and of the constellation, by full-sequence Monte Carlo of
/// `arm.ssp` and `constellation.ssp` (paper section "Acquiring the constellation").
fn constellation(c: &mut Reproduction) -> Result<()> {
    let arm_runs = c.o.runs.unwrap_or(if c.o.quick { 40 } else { 1000 });
    let constellation_runs = c.o.runs.unwrap_or(if c.o.quick { 20 } else { 300 });
    writeln!(c.report, "## Constellation acquisition time (full-sequence Monte Carlo, 200 urad/s, 50 mHz)\n")?;
    writeln!(
        c.report,
        "| system | runs | established | mean time [s] | standard error [s] | paper [s] |\n|---|---|---|---|---|---|"
    )?;
    for (name, runs, paper) in [("arm", arm_runs, 53.9), ("constellation", constellation_runs, 55.4)] {
        let e = studies::sequence::FullSequence {
            system: c.o.fmu_dir.join(format!("{name}.ssp")),
            fmu_dirs: Vec::new(),
            sigma_n: PAPER_JITTER[0].rms,
            step: None,
            coupling: studies::coupling::Coupling::default(),
        };
        let path = c.o.out.join("campaigns").join(format!("sequence-{name}-n{runs}-s{}.jsonl", c.o.seed));
        let records = campaign::execute(&e, runs, c.o.seed, &path, c.o.threads)?;
        let times = studies::sequence::established_times(&records);
        let n = times.len() as f64;
        let mean = times.iter().sum::<f64>() / n;
        let sd = (times.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        writeln!(c.report, "| {name} | {runs} | {} | {mean:.2} | {:.2} | {paper} |", times.len(), sd / n.sqrt())?;
        let half = 1.96 * sd / n.sqrt();
        c.compare_estimate(
            format!("{name}: mean acquisition time, full-sequence Monte Carlo"),
            paper,
            (mean, mean - half, mean + half),
            Unit::Seconds,
            "the paper adds formulas (T_const + T_ms, T_const + H(3) T_1s) with T_light rounded to 16.7 s; \
             ours is every run's measured time",
        );
    }
    writeln!(
        c.report,
        "\nThe paper's values are T_const + T_ms (one arm) and T_const + H(3) T_1s (three arms in parallel), \
         with T_const = 3 T_light + 2 T_rd = 52.1 s (it rounds T_light to 16.7 s; ours is 16.678 s, T_const 52.035 s).\n"
    )?;
    Ok(())
}
