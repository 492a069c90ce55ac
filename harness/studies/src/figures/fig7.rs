//! Fig. 7: the mean search time T_ms of the 50 mHz design at 6 urad/s against the track width,
//! by Eq. multi_scan with Eq. P_tot and with the exact model's P_fail of Fig. 4, for the design's
//! scan region (F = 3.44) and the paper's wider one (F = 4.40); the analytic optimum beside the
//! paper's.

use super::fig4::Fig4;
use super::{Comparison, Context, Figure, Point, pct};
use crate::design::{self, DESIGN_PAIRS, PaperController, WIDER_CONFIDENCE};
use crate::error::{Error, Result};
use crate::paper::FIG7;
use crate::plot::Pattern;
use acquisition::Configuration;
use acquisition::analytic::{multi_scan_time, single_scan_time};
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig7_search_time_track_width.svg";

/// The analytic optimum of one configuration.
#[derive(Debug, Clone, Serialize)]
pub struct Optimum {
    /// F.
    pub confidence: f64,
    /// The R_d used [rad].
    pub rd: f64,
    /// Whether that is the paper's R_d (Fig. 4's operating point) rather than ours.
    pub papers_rd: bool,
    /// The optimum D_t [rad] ...
    pub track_width: f64,
    /// ... its P_fail ...
    pub p_fail: f64,
    /// ... and T_ms [s].
    pub time: f64,
    /// T_ms at the paper's design width [s].
    pub at_design: f64,
}

/// T_ms at one of Fig. 4's track widths, for both scan regions.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// D_t [rad].
    pub track_width: f64,
    /// Eq. P_tot, F = 3.44 then 4.40 [s].
    pub analytic: [f64; 2],
    /// From the exact P_fail, F = 3.44 then 4.40 [s].
    pub exact: [f64; 2],
}

/// Fig. 7 as data.
#[derive(Debug, Clone, Serialize)]
pub struct Fig7 {
    /// gamma [rad/s].
    pub speed: f64,
    /// Our R_d at gamma [rad].
    pub rd: f64,
    /// Our R_d at F = 3.44 and 4.40, then the paper's R_d at F = 3.44.
    pub optima: Vec<Optimum>,
    /// At Fig. 4's widths.
    pub rows: Vec<Row>,
    /// Eq. P_tot's T_ms against D_t [rad] for F = 3.44 and 4.40, our R_d.
    pub curves: [Vec<(f64, f64)>; 2],
}

/// The two scan regions.
fn confidences() -> [f64; 2] {
    [design::confidence(), WIDER_CONFIDENCE]
}

/// The figure from the analytical model and the 50 mHz exact points of Fig. 4.
pub fn compute(c: &Context, fig4: &Fig4) -> Result<Fig7> {
    let low =
        fig4.panel(PaperController::Low).ok_or_else(|| Error::Study("Fig. 7 needs Fig. 4's 50 mHz panel".into()))?;
    let speed = low.speed;
    let rd = c.rd(speed)?;
    let base = Configuration {
        rd,
        sigma_n: PaperController::Low.paper().rms,
        sigma_uc: design::sigma_uc(),
        speed,
        confidence: design::confidence(),
        pairs: DESIGN_PAIRS,
    };
    let optima = [(confidences()[0], rd, false), (WIDER_CONFIDENCE, rd, false), (confidences()[0], low.paper.0, true)]
        .into_iter()
        .map(|(confidence, rd, papers_rd)| {
            let cfg = Configuration { rd, confidence, ..base };
            let (track_width, p_fail, time) = cfg.optimum();
            Optimum {
                confidence,
                rd,
                papers_rd,
                track_width,
                p_fail,
                time,
                at_design: cfg.at(FIG7.design_track_width).1,
            }
        })
        .collect();
    let at = |f: f64, d: f64| Configuration { confidence: f, ..base }.at(d).1;
    let exact = |f: f64, (d, s): &Point| multi_scan_time(single_scan_time(base.sigma_uc, *d, speed), f, s.p_fail.value);
    let [f, wide] = confidences();
    let rows = low
        .exact()
        .iter()
        .map(|p| Row { track_width: p.0, analytic: [at(f, p.0), at(wide, p.0)], exact: [exact(f, p), exact(wide, p)] })
        .collect();
    let curve = |f: f64| (0..=100).map(|k| (3.0 + 5.0 * k as f64 / 100.0) * URAD).map(|d| (d, at(f, d))).collect();
    Ok(Fig7 { speed, rd, optima, rows, curves: [curve(f), curve(wide)] })
}

impl Figure for Fig7 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// The optimum and the design point at F = 3.44, with our R_d and the paper's, against the
    /// paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        let mut rows = Vec::new();
        for o in self.optima.iter().filter(|o| o.confidence == design::confidence()) {
            let (whose, why) =
                if o.papers_rd { ("the paper's", "") } else { ("our", "our R_d at 6 urad/s is larger (Fig. 3)") };
            rows.push(Comparison::value(
                format!("Fig. 7: optimum T_ms, {whose} R_d [s]"),
                FIG7.optimum_time,
                o.time,
                2,
                why,
            ));
            rows.push(Comparison::value(
                format!("Fig. 7: optimum D_t, {whose} R_d [urad]"),
                FIG7.optimum_track_width / URAD,
                o.track_width / URAD,
                3,
                why,
            ));
            rows.push(Comparison::value(
                format!("Fig. 7: P_fail at the optimum, {whose} R_d [%]"),
                100.0 * FIG7.optimum_p_fail,
                100.0 * o.p_fail,
                3,
                why,
            ));
            rows.push(Comparison::value(
                format!("Fig. 7: T_ms at D_t {}, {whose} R_d [s]", FIG7.design_track_width / URAD),
                FIG7.design_time,
                o.at_design,
                2,
                why,
            ));
        }
        rows
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let design_width = FIG7.design_track_width / URAD;
        let _ = writeln!(w, "## Fig. 7: T_ms against track width (50 mHz, {} urad/s)\n", self.speed / URAD);
        for o in &self.optima {
            let _ = writeln!(
                w,
                "- F = {}, {} R_d {:.3}: analytic optimum T_ms {:.2} s at D_t {:.3} (P_fail {}); T_ms({design_width}) {:.2} s",
                o.confidence,
                if o.papers_rd { "the paper's" } else { "our" },
                o.rd / URAD,
                o.time,
                o.track_width / URAD,
                pct(o.p_fail),
                o.at_design
            );
        }
        let [f, wide] = confidences();
        let _ = writeln!(
            w,
            "- paper: optimum {:.1} s at D_t {} (P_fail {} %), {} s at D_t {design_width} (F = {f})\n",
            FIG7.optimum_time,
            FIG7.optimum_track_width / URAD,
            100.0 * FIG7.optimum_p_fail,
            FIG7.design_time,
        );
        let _ = writeln!(
            w,
            "| D_t | T_ms, Eq. P_tot, F = {f} [s] | from exact P_fail [s] | F = {wide:.2} [s] | from exact P_fail [s] |\n|---|---|---|---|---|"
        );
        for r in &self.rows {
            let _ = writeln!(
                w,
                "| {:.3} | {:.2} | {:.2} | {:.2} | {:.2} |",
                r.track_width / URAD,
                r.analytic[0],
                r.exact[0],
                r.analytic[1],
                r.exact[1]
            );
        }
        let _ = writeln!(w, "\nPlot: `{FILE}`.\n");
    }

    /// T_ms against D_t from Eq. P_tot (lines) and from the exact P_fail (triangles), both
    /// scan regions.
    fn svg(&self, path: &Path) -> Result<()> {
        crate::plot::svg(path, (800, 520), |root| {
            let mut chart = crate::plot::chart(root, "").build_cartesian_2d(3.0f64..8.0f64, 40.0f64..120.0f64)?;
            crate::plot::axes(
                &mut chart,
                ("track width D_t [urad]", crate::plot::plain),
                ("T_ms [s]", crate::plot::plain),
            )?;
            let colours = [RGBColor(200, 30, 30), RGBColor(30, 60, 200)];
            for (k, (f, colour)) in confidences().into_iter().zip(colours).enumerate() {
                let curve = self.curves[k].iter().map(|&(d, t)| (d / URAD, t));
                chart
                    .draw_series(Pattern::Solid.series(curve, colour, 2))?
                    .label(format!("Eq. P_tot, F = {f}"))
                    .legend(Pattern::Solid.legend(colour, 2));
                let exact = self
                    .rows
                    .iter()
                    .map(|r| TriangleMarker::new((r.track_width / URAD, r.exact[k]), 5, colour.filled()));
                chart.draw_series(exact)?.label(format!("exact P_fail, F = {f}")).legend(crate::plot::triangle(colour));
            }
            // The curves rise towards both ends; the middle's top stays free.
            crate::plot::legend(&mut chart, SeriesLabelPosition::UpperMiddle)?;
            Ok(())
        })
    }
}
