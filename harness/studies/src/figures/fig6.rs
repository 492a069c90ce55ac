//! Fig. 6: the mean search time T_ms against the scan speed, by Eq. multi_scan with the exact
//! model's P_fail of Fig. 5 and with the design's 4.55 %.

use super::fig5::Fig5;
use super::{Comparison, Figure, speed_text};
use crate::design::{self, DESIGN_P_FAIL, PaperController};
use crate::error::Result;
use crate::plot::Pattern;
use acquisition::analytic::{multi_scan_time, single_scan_time};
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig6_search_time_speed.svg";

/// T_ms at one speed of one controller.
#[derive(Debug, Clone, Serialize)]
pub struct SearchTime {
    /// The controller.
    pub controller: PaperController,
    /// gamma [rad/s].
    pub speed: f64,
    /// T_ms with the exact P_fail [s].
    pub exact: f64,
    /// T_ms with P_fail = 4.55 % [s].
    pub analytic: f64,
}

/// Fig. 6 as data.
#[derive(Debug, Clone, Serialize)]
pub struct Fig6 {
    /// Every speed of Fig. 5, in its order.
    pub points: Vec<SearchTime>,
}

impl Fig6 {
    /// T_ms at every point of Fig. 5, at the design's scan region.
    pub fn compute(fig5: &Fig5) -> Fig6 {
        let t_ms = |width: f64, speed: f64, p_fail: f64| {
            multi_scan_time(single_scan_time(design::sigma_uc(), width, speed), design::confidence(), p_fail)
        };
        let points = fig5
            .points
            .iter()
            .map(|p| SearchTime {
                controller: p.controller,
                speed: p.speed,
                exact: t_ms(p.track_width, p.speed, p.exact.p_fail.value),
                analytic: t_ms(p.track_width, p.speed, DESIGN_P_FAIL),
            })
            .collect();
        Fig6 { points }
    }
}

impl Figure for Fig6 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// The low controller's T_ms at the speeds the paper quotes.
    fn comparisons(&self) -> Vec<Comparison> {
        crate::paper::SEARCH_TIMES
            .iter()
            .filter_map(|&(speed, paper)| {
                let p = self
                    .points
                    .iter()
                    .find(|p| p.controller == PaperController::Low && (p.speed - speed).abs() < 1e-9 * URAD)?;
                Some(Comparison::value(
                    format!("Fig. 6, low: T_ms at {} urad/s [s]", speed_text(speed)),
                    paper,
                    p.exact,
                    2,
                    "read off the paper's plot; our P_fail and D_t as in Fig. 5",
                ))
            })
            .collect()
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(
            w,
            "## Fig. 6: mean search time T_ms against scan speed (Eq. multi_scan with the exact P_fail)\n\n\
             | controller | gamma | T_ms [s] | analytic (4.55 %) [s] |\n|---|---|---|---|"
        );
        for p in &self.points {
            let _ = writeln!(
                w,
                "| {} | {} | {:.2} | {:.2} |",
                p.controller.name(),
                speed_text(p.speed),
                p.exact,
                p.analytic
            );
        }
        let quoted: Vec<String> =
            crate::paper::SEARCH_TIMES.iter().map(|&(g, t)| format!("{t} s at {} urad/s", speed_text(g))).collect();
        let _ = writeln!(w, "\nThe paper (50 mHz): about {}.\n\nPlot: `{FILE}`.\n", quoted.join(" down to about "));
    }

    /// T_ms from the exact P_fail (triangles on a solid line) and at the design's 4.55 %
    /// (dashed), per controller.
    fn svg(&self, path: &Path) -> Result<()> {
        crate::plot::svg(path, (800, 520), |root| {
            let mut chart = crate::plot::chart(root, "")
                .build_cartesian_2d((0.1f64..1000.0f64).log_scale(), (0.5f64..3000.0f64).log_scale())?;
            crate::plot::axes(
                &mut chart,
                ("scan speed gamma [urad/s]", crate::plot::plain),
                ("T_ms [s]", crate::plot::plain),
            )?;
            for controller in PaperController::ALL {
                let colour = [RGBColor(30, 60, 200), RGBColor(200, 30, 30)][controller.fmu_value() as usize];
                let name = controller.name();
                let mine: Vec<&SearchTime> = self.points.iter().filter(|p| p.controller == controller).collect();
                let exact: Vec<(f64, f64)> = mine.iter().map(|p| (p.speed / URAD, p.exact)).collect();
                chart
                    .draw_series(Pattern::Solid.series(exact.clone(), colour, 2))?
                    .label(format!("exact P_fail, {name}"))
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (20, 0)], colour.stroke_width(2))
                            + TriangleMarker::new((10, 0), 5, colour.filled())
                    });
                chart.draw_series(exact.into_iter().map(|p| TriangleMarker::new(p, 5, colour.filled())))?;
                let analytic: Vec<(f64, f64)> = mine.iter().map(|p| (p.speed / URAD, p.analytic)).collect();
                chart
                    .draw_series(Pattern::Dashed.series(analytic, colour, 1))?
                    .label(format!("P_fail = {} %, {name}", crate::plot::percent(&DESIGN_P_FAIL)))
                    .legend(Pattern::Dashed.legend(colour, 1));
            }
            crate::plot::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        })
    }
}
