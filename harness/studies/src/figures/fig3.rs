//! Fig. 3: the radius of detection R_d against the scan speed, and the track widths D_t that
//! give an analytical P_fail (Eq. P_tot) of 4.55 % and 0.27 % for both controllers' sigma_n
//! (paper section "Radius of detection"); with the widths at the two operating points of Fig. 4.

use super::{Comparison, Figure, speed_text};
use crate::design::PaperController;
use crate::error::Result;
use crate::paper::{FIG4, RADIUS_OF_DETECTION};
use crate::plot::Pattern;
use crate::radius::{PAIRS, Row, Sensor, TARGETS, table};
use acquisition::track_width_for;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig3_rd_track_width.svg";

/// The sigma_n of the track-width curves: both controllers' (paper section "Spacecraft control").
pub const SIGMAS: [f64; 2] = [crate::paper::JITTER[0].rms, crate::paper::JITTER[1].rms];

/// The figure's speed grid: 41 points, evenly spaced in log from 0.2 to 500 urad/s [rad/s].
pub fn speeds() -> Vec<f64> {
    (0..=40).map(|i| 0.2 * URAD * (2500f64).powf(i as f64 / 40.0)).collect()
}

/// R_d at a speed the paper quotes, beside the paper's.
#[derive(Debug, Clone, Serialize)]
pub struct Quoted {
    /// gamma [rad/s].
    pub speed: f64,
    /// Ours [rad].
    pub rd: f64,
    /// The paper's, read off its Fig. 3 [rad].
    pub paper: f64,
}

/// The design widths at one of Fig. 4's operating points, with one R_d.
#[derive(Debug, Clone, Serialize)]
pub struct OperatingPoint {
    /// The controller (its paper sigma_n).
    pub controller: PaperController,
    /// gamma [rad/s].
    pub speed: f64,
    /// Whose R_d: ours (`false`) or the paper's (`true`).
    pub papers_rd: bool,
    /// The R_d used [rad].
    pub rd: f64,
    /// D_t for each of `TARGETS` [rad]; `None` where no width gives it.
    pub track_widths: Vec<Option<f64>>,
    /// The paper's D_t for 4.55 % [rad].
    pub paper_track_width: f64,
}

/// Fig. 3 as data.
#[derive(Debug, Clone, Serialize)]
pub struct Fig3 {
    /// gamma t_int, the path the beam sweeps in one camera window [rad].
    pub window_path: f64,
    /// sigma_n of the curves [rad].
    pub sigmas: Vec<f64>,
    /// The curves, one row per speed.
    pub rows: Vec<Row>,
    /// R_d at the speeds the paper quotes.
    pub quoted: Vec<Quoted>,
    /// The widths at Fig. 4's operating points, with our R_d and with the paper's.
    pub operating_points: Vec<OperatingPoint>,
}

impl Fig3 {
    /// The curves at `speeds` for `sigmas` [rad], the camera's window sweeping `window_path`.
    pub fn compute(sensor: &Sensor, sigmas: &[f64], speeds: &[f64], window_path: f64) -> Result<Fig3> {
        let quoted = RADIUS_OF_DETECTION
            .iter()
            .map(|&(speed, paper)| Ok(Quoted { speed, rd: sensor.rd(speed, window_path)?, paper }))
            .collect::<Result<_>>()?;
        let mut operating_points = Vec::new();
        for p in FIG4 {
            let ours = sensor.rd(p.speed, window_path)?;
            for (papers_rd, rd) in [(false, ours), (true, p.rd)] {
                operating_points.push(OperatingPoint {
                    controller: p.controller,
                    speed: p.speed,
                    papers_rd,
                    rd,
                    track_widths: TARGETS
                        .iter()
                        .map(|&target| track_width_for(target, rd, p.controller.paper().rms, PAIRS))
                        .collect(),
                    paper_track_width: p.track_width,
                });
            }
        }
        Ok(Fig3 {
            window_path,
            sigmas: sigmas.to_vec(),
            rows: table(sensor, speeds, sigmas, window_path)?,
            quoted,
            operating_points,
        })
    }
}

impl Figure for Fig3 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// R_d at the quoted speeds against the paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        self.quoted
            .iter()
            .map(|q| {
                Comparison::value(
                    format!("Fig. 3: R_d at {} urad/s [urad]", speed_text(q.speed)),
                    q.paper / URAD,
                    q.rd / URAD,
                    3,
                    "the paper reads R_d off its curve; the camera's datasheet is not public (our defaults in \
                     AcquisitionCamera's documentation)",
                )
            })
            .collect()
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(w, "## Fig. 3: radius of detection\n\n| gamma | R_d | paper |\n|---|---|---|");
        for q in &self.quoted {
            let _ = writeln!(w, "| {} | {:.3} | {} |", speed_text(q.speed), q.rd / URAD, q.paper / URAD);
        }
        let _ = writeln!(w, "\nPlot: `{FILE}`.\n");
    }

    /// R_d (thick), the track widths per sigma_n (solid 4.55 %, dashed 0.27 %) and the paper's
    /// R_d at the speeds it quotes.
    fn svg(&self, path: &Path) -> Result<()> {
        crate::plot::svg(path, (900, 600), |root| {
            let mut chart = crate::plot::chart(root, "Fig. 3: radius of detection and track widths")
                .build_cartesian_2d((0.2f64..500.0f64).log_scale(), 0.0f64..7.0f64)?;
            crate::plot::axes(
                &mut chart,
                ("scan speed gamma [urad/s]", crate::plot::plain),
                ("[urad]", crate::plot::plain),
            )?;
            let rd: Vec<(f64, f64)> = self.rows.iter().map(|r| (r.speed / URAD, r.rd / URAD)).collect();
            chart
                .draw_series(Pattern::Solid.series(rd, BLACK, 3))?
                .label("R_d")
                .legend(Pattern::Solid.legend(BLACK, 3));
            let colours = [RGBColor(30, 60, 200), RGBColor(200, 30, 30)];
            for (i, s) in self.sigmas.iter().enumerate() {
                for (j, p) in TARGETS.iter().enumerate() {
                    let colour = colours[i % 2];
                    let points: Vec<(f64, f64)> = self
                        .rows
                        .iter()
                        .filter_map(|r| r.track_widths[i * TARGETS.len() + j].map(|d| (r.speed / URAD, d / URAD)))
                        .collect();
                    let label = format!("D_t, sigma_n {} urad, P_fail {:.2} %", s / URAD, 100.0 * p);
                    if j == 0 {
                        chart
                            .draw_series(Pattern::Solid.series(points, colour, 2))?
                            .label(label)
                            .legend(Pattern::Solid.legend(colour, 2));
                    } else {
                        chart
                            .draw_series(Pattern::Dashed.series(points, colour, 2))?
                            .label(label)
                            .legend(Pattern::Dashed.legend(colour, 2));
                    }
                }
            }
            chart
                .draw_series(
                    self.quoted.iter().map(|q| Circle::new((q.speed / URAD, q.paper / URAD), 5, BLACK.filled())),
                )?
                .label("R_d read off the paper's Fig. 3")
                .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
            crate::plot::legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
            Ok(())
        })
    }
}
