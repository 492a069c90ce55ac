//! Fig. 4: P_fail against the track width D_t at the paper's two operating points (the mid
//! controller at 30 urad/s, the low one at 6 urad/s), by the analytical model (Eq. P_tot), the
//! HSM, the HSM detected through the camera's windows and the exact model (the FMUs); with the
//! controlled experiment that separates sigma_n from the jitter's correlation between passes.

use super::{Comparison, Context, Figure, Point, interval, pct};
use crate::design::{self, DESIGN_P_FAIL, JitterMode, PaperController, ScanModel, design_track_width};
use crate::error::Result;
use crate::paper::FIG4;
use crate::plot::Pattern;
use crate::single_scan::{ScanSetup, Summary};
use acquisition::hsm::frozen_p_fail;
use acquisition::{p_fail_two_track, p_tot};
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig4_p_fail_track_width.svg";

/// One track width of a panel.
#[derive(Debug, Clone, Serialize)]
pub struct WidthPoint {
    /// D_t [rad].
    pub track_width: f64,
    /// Eq. P_tot, N = 3, the paper's sigma_n.
    pub p_tot: f64,
    /// Eq. P_fail, two tracks, the paper's sigma_n.
    pub two_track: f64,
    /// Eq. P_tot at our AttitudeControl's sigma_n.
    pub p_tot_ours: f64,
    /// A fresh offset per pass, constant during it, on the true spiral, integrated over the
    /// offsets (`acquisition::hsm::frozen_p_fail`), our sigma_n.
    pub frozen_geometric: f64,
    /// The HSM with the jitter frozen per pass at our sigma_n.
    pub frozen: Summary,
    /// The HSM with the platform jitter.
    pub hsm: Summary,
    /// The HSM detected through the camera's windows.
    pub camera: Summary,
    /// The exact model.
    pub exact: Summary,
}

/// One operating point.
#[derive(Debug, Clone, Serialize)]
pub struct Panel {
    /// The controller.
    pub controller: PaperController,
    /// gamma [rad/s].
    pub speed: f64,
    /// Our R_d at gamma [rad].
    pub rd: f64,
    /// The paper's sigma_n [rad].
    pub sigma_n: f64,
    /// Our AttitudeControl's sigma_n [rad].
    pub our_sigma_n: f64,
    /// D_t for an analytical 4.55 % with our R_d [rad].
    pub design: f64,
    /// The same with the paper's R_d [rad].
    pub design_papers_rd: Option<f64>,
    /// The paper's R_d [rad] and D_t [rad] at this point.
    pub paper: (f64, f64),
    /// The track widths, narrowest first.
    pub points: Vec<WidthPoint>,
    /// Eq. P_tot against D_t [rad] at the paper's sigma_n, then at ours, over the plotted range.
    pub curves: [Vec<(f64, f64)>; 2],
}

impl Panel {
    /// The exact model's points.
    pub fn exact(&self) -> Vec<Point> {
        self.points.iter().map(|p| (p.track_width, p.exact.clone())).collect()
    }
}

/// Fig. 4 as data.
#[derive(Debug, Clone, Serialize)]
pub struct Fig4 {
    /// Runs per point and model.
    pub runs: u64,
    /// The two operating points, in the paper's order.
    pub panels: Vec<Panel>,
}

/// Runs every campaign of the figure.
pub fn compute(c: &mut Context) -> Result<Fig4> {
    let runs = c.options.runs(60_000);
    let mut panels = Vec::new();
    for point in FIG4 {
        let (controller, speed) = (point.controller, point.speed);
        let rd = c.rd(speed)?;
        let sigma = controller.paper().rms;
        let design = crate::design::designed_track_width(rd, sigma)?;
        let grid: Vec<f64> = if c.options.quick {
            vec![design - 0.8 * URAD, design]
        } else {
            (0..6).map(|k| design - 1.5 * URAD + 0.5 * URAD * k as f64).collect()
        };
        // The controlled experiment: the analytic model and the HSM with the jitter frozen during
        // each pass, both at the RMS our AttitudeControl FMU actually produces, separate the
        // effect of sigma_n from that of the jitter's correlations.
        let our_sigma = c.jitter(controller)?.sigma_n();
        let mut points = Vec::new();
        for &d in &grid {
            let setup = c.scan(controller, speed, d, rd);
            let hsm = c.campaign(ScanModel::Hsm, setup, runs)?;
            let frozen = c.campaign(
                ScanModel::Hsm,
                ScanSetup { jitter: JitterMode::Frozen, sigma_n: our_sigma, ..setup },
                runs,
            )?;
            let exact = c.campaign(ScanModel::Exact, setup, runs)?;
            let camera = c.campaign(ScanModel::HsmCamera, setup, runs)?;
            points.push(WidthPoint {
                track_width: d,
                p_tot: p_tot(d, rd, sigma, 3),
                two_track: p_fail_two_track(d, rd, sigma),
                p_tot_ours: p_tot(d, rd, our_sigma, 3),
                frozen_geometric: frozen_p_fail(&setup.spiral(), rd, our_sigma, design::sigma_uc(), 200, 64),
                frozen,
                hsm,
                camera,
                exact,
            });
        }
        let (lo, hi) = (grid[0] - 0.3 * URAD, grid[grid.len() - 1] + 0.3 * URAD);
        let curve = |s: f64| -> Vec<(f64, f64)> {
            (0..=100).map(|k| lo + (hi - lo) * k as f64 / 100.0).map(|d| (d, p_tot(d, rd, s, 3))).collect()
        };
        panels.push(Panel {
            controller,
            speed,
            rd,
            sigma_n: sigma,
            our_sigma_n: our_sigma,
            design,
            design_papers_rd: design_track_width(point.rd, sigma),
            paper: (point.rd, point.track_width),
            curves: [curve(sigma), curve(our_sigma)],
            points,
        });
    }
    Ok(Fig4 { runs, panels })
}

impl Fig4 {
    /// The panel of `controller`.
    pub fn panel(&self, controller: PaperController) -> Option<&Panel> {
        self.panels.iter().find(|p| p.controller == controller)
    }
}

impl Figure for Fig4 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// The design widths and the P_fail there against the paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        let mut rows = Vec::new();
        for p in &self.panels {
            let name = p.controller.name();
            rows.push(Comparison::value(
                format!("Fig. 4, {name}: D_t for an analytical 4.55 % [urad]"),
                p.paper.1 / URAD,
                p.design / URAD,
                3,
                "with our R_d (Fig. 3); the paper's own R_d gives 3.57 and 5.69, and its 3.5 is a slip (4.27 %)",
            ));
            // The design width is one of the grid's points.
            if let Some(at) = p.points.iter().find(|w| (w.track_width - p.design).abs() < 1e-12) {
                const LOWER: &str = "below: our smaller sigma_n, the spiral's first turn and the jitter's \
                                     correlation between passes; exact above HSM: the camera integrates a \
                                     moving beam over its window (see the Fig. 4 columns)";
                for (model, s) in [("HSM", &at.hsm), ("HSM with camera windows,", &at.camera), ("exact", &at.exact)] {
                    rows.push(Comparison::p_fail(
                        format!("Fig. 4, {name}: {model} P_fail at that D_t"),
                        DESIGN_P_FAIL,
                        s,
                        LOWER,
                    ));
                }
            }
        }
        rows
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(w, "## Fig. 4: P_fail against track width ({} runs per point)\n", self.runs);
        for p in &self.panels {
            let _ = writeln!(
                w,
                "### {}, gamma {} urad/s, R_d {:.3} (paper {}), sigma_n {}\n\n\
                 D_t for an analytical 4.55 %: {:.3} (paper {}; {:.3} with the paper's R_d). \
                 Our AttitudeControl's sigma_n: {:.3}.\n\n\
                 | D_t | analytic N=3 | two-track | analytic, our sigma_n | frozen per pass, spiral geometry, our sigma_n | HSM, frozen per pass, our sigma_n | HSM | HSM, camera windows | exact |\n|---|---|---|---|---|---|---|---|---|",
                p.controller.name(),
                p.speed / URAD,
                p.rd / URAD,
                p.paper.0 / URAD,
                p.sigma_n / URAD,
                p.design / URAD,
                p.paper.1 / URAD,
                p.design_papers_rd.unwrap_or(f64::NAN) / URAD,
                p.our_sigma_n / URAD
            );
            for x in &p.points {
                let _ = writeln!(
                    w,
                    "| {:.3} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    x.track_width / URAD,
                    pct(x.p_tot),
                    pct(x.two_track),
                    pct(x.p_tot_ours),
                    pct(x.frozen_geometric),
                    interval(&x.frozen),
                    interval(&x.hsm),
                    interval(&x.camera),
                    interval(&x.exact)
                );
            }
            // Every point draws the same receivers (the run seeds depend on the run index only).
            let first = &p.points[0].exact.outside;
            let _ = writeln!(
                w,
                "\nEvery D_t scans the same {} receivers, so the points share their random numbers. {} of them lie \
                 outside R_uc and do not count in P_fail ({}; exp(-F^2/2) = {}).\n",
                first.trials,
                first.successes,
                pct(first.value),
                pct((-0.5 * design::confidence().powi(2)).exp())
            );
        }
        let _ = writeln!(
            w,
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
             Plot: `{FILE}`.\n"
        );
    }

    /// One panel per operating point: the analytic curves and the three Monte Carlo models,
    /// slightly apart in D_t so that their error bars do not hide each other.
    fn svg(&self, path: &Path) -> Result<()> {
        crate::plot::svg(path, (1100, 500), |root| {
            for (p, area) in self.panels.iter().zip(root.split_evenly((1, 2)).iter()) {
                let x = |curve: &[(f64, f64)]| curve.iter().map(|&(d, _)| d / URAD).collect::<Vec<_>>();
                let range = x(&p.curves[0]);
                let (lo, hi) = (range[0], range[range.len() - 1]);
                let mut chart =
                    crate::plot::chart(area, &format!("{}, {} urad/s", p.controller.name(), p.speed / URAD))
                        .build_cartesian_2d(lo..hi, (1e-5f64..0.3f64).log_scale())?;
                crate::plot::axes(
                    &mut chart,
                    ("track width D_t [urad]", crate::plot::plain),
                    ("P_fail [%]", crate::plot::percent),
                )?;
                let line = |curve: &[(f64, f64)]| -> Vec<(f64, f64)> {
                    curve.iter().map(|&(d, q)| (d / URAD, q.max(1e-6))).collect()
                };
                chart
                    .draw_series(Pattern::Solid.series(line(&p.curves[0]), BLACK, 2))?
                    .label("analytic (Eq. P_tot, N = 3)")
                    .legend(Pattern::Solid.legend(BLACK, 2));
                chart
                    .draw_series(Pattern::Dashed.series(line(&p.curves[1]), BLACK, 1))?
                    .label(format!("analytic at our sigma_n {:.2} urad", p.our_sigma_n / URAD))
                    .legend(Pattern::Dashed.legend(BLACK, 1));
                type Of = fn(&WidthPoint) -> &Summary;
                let series: [(Of, RGBColor, &str, f64); 3] = [
                    (|w| &w.hsm, RGBColor(30, 60, 200), "HSM", -0.04),
                    (|w| &w.camera, RGBColor(20, 150, 60), "HSM, camera windows", 0.0),
                    (|w| &w.exact, RGBColor(200, 30, 30), "exact (FMUs)", 0.04),
                ];
                for (of, colour, label, dx) in series {
                    let shifted: Vec<_> = p.points.iter().map(|w| (w.track_width / URAD + dx, of(w).p_fail)).collect();
                    crate::plot::proportions(&mut chart, &shifted, colour, label)?;
                }
                crate::plot::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
            }
            Ok(())
        })
    }
}
