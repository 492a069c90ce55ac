//! Fig. 5: P_fail against the scan speed at the design track width (an analytical 4.55 %), by the
//! HSM, the HSM through the camera's windows and the exact model, for both controllers; with the
//! regime limits gamma_- and gamma_+ and the paper's correlated-passes approximation
//! P_fail = P_lim E_r[1 - r_xx(2 pi r / gamma)] from our jitter's auto-correlation.

use super::{Comparison, Context, Figure, interval, pct, speed_text};
use crate::design::{self, DESIGN_P_FAIL, PaperController, ScanModel};
use crate::error::Result;
use crate::plot::Pattern;
use crate::single_scan::Summary;
use acquisition::analytic::{correlated_p_fail, gamma_minus, gamma_plus};
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig5_p_fail_speed.svg";

/// One speed of one controller.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedPoint {
    /// The controller.
    pub controller: PaperController,
    /// gamma [rad/s].
    pub speed: f64,
    /// R_d at gamma [rad].
    pub rd: f64,
    /// The design D_t [rad].
    pub track_width: f64,
    /// The exact model.
    pub exact: Summary,
    /// The HSM.
    pub hsm: Summary,
    /// The HSM detected through the camera's windows.
    pub camera: Summary,
    /// The correlated-jitter approximation (the paper's dashed lines).
    pub correlated: f64,
}

/// The speeds that bound the regime where the jitter decorrelates between revolutions.
#[derive(Debug, Clone, Serialize)]
pub struct Regime {
    /// The controller.
    pub controller: PaperController,
    /// gamma_- = 2 R_d / tau_1/2 [rad/s], R_d taken at gamma_- itself.
    pub gamma_minus: f64,
    /// gamma_+ [rad/s].
    pub gamma_plus: f64,
    /// Our jitter's tau_0 [s].
    pub tau_0: f64,
    /// Our jitter's tau_1/2 [s].
    pub tau_half: f64,
}

/// Fig. 5 as data.
#[derive(Debug, Clone, Serialize)]
pub struct Fig5 {
    /// Runs per point and model.
    pub runs: u64,
    /// Every point, low controller first, slowest first.
    pub points: Vec<SpeedPoint>,
    /// Per controller.
    pub regimes: Vec<Regime>,
    /// The correlated-passes approximation against gamma [rad/s], per controller.
    pub curves: Vec<(PaperController, Vec<(f64, f64)>)>,
}

/// The jitter measured on our AttitudeControl FMU as its normalised auto-correlation, a function
/// of the lag [s] (zero beyond the measured lags).
fn interpolated(acf: Vec<(f64, f64)>) -> impl Fn(f64) -> f64 {
    let acf: Vec<f64> = acf.into_iter().map(|(_, r)| r).collect();
    move |lag: f64| {
        let x = lag * crate::jitter::SAMPLE_RATE;
        let i = x.floor() as usize;
        match (acf.get(i), acf.get(i + 1)) {
            (Some(a), Some(b)) => a + (b - a) * (x - i as f64),
            _ => 0.0,
        }
    }
}

/// Runs every campaign of the figure.
pub fn compute(c: &mut Context) -> Result<Fig5> {
    let runs = c.options.runs(40_000);
    let speeds: &[f64] = if c.options.quick {
        &[0.5, 6.0, 60.0, 500.0]
    } else {
        &[0.2, 0.5, 1.0, 2.0, 4.0, 6.0, 10.0, 20.0, 30.0, 60.0, 100.0, 200.0, 500.0]
    };
    let mut fig = Fig5 { runs, points: Vec::new(), regimes: Vec::new(), curves: Vec::new() };
    for controller in PaperController::ALL {
        let sigma = controller.paper().rms;
        let stats = c.jitter(controller)?;
        let (tau_0, tau_half) = (stats.tau_0, stats.tau_half);
        let acf = interpolated(stats.acf);
        // gamma_- = 2 R_d / tau_1/2 with R_d at gamma_- itself (R_d falls with the speed).
        let mut g_minus = 2.0 * 3.0 * URAD / tau_half;
        for _ in 0..8 {
            g_minus = gamma_minus(c.rd(g_minus)?, tau_half);
        }
        let g_plus = gamma_plus(design::sigma_uc(), tau_0);
        fig.regimes.push(Regime { controller, gamma_minus: g_minus, gamma_plus: g_plus, tau_0, tau_half });
        let correlated = |speed: f64| correlated_p_fail(DESIGN_P_FAIL, &acf, design::sigma_uc(), speed);
        let curve = (0..=60).map(|k| 0.2 * URAD * 2500f64.powf(k as f64 / 60.0)).map(|g| (g, correlated(g)));
        fig.curves.push((controller, curve.collect()));
        for &g in speeds {
            let speed = g * URAD;
            let rd = c.rd(speed)?;
            let track_width = crate::design::designed_track_width(rd, sigma)?;
            let setup = c.scan(controller, speed, track_width, rd);
            let exact = c.campaign(ScanModel::Exact, setup, runs)?;
            let hsm = c.campaign(ScanModel::Hsm, setup, runs)?;
            let camera = c.campaign(ScanModel::HsmCamera, setup, runs)?;
            fig.points.push(SpeedPoint {
                controller,
                speed,
                rd,
                track_width,
                exact,
                hsm,
                camera,
                correlated: correlated(speed),
            });
        }
    }
    Ok(fig)
}

impl Fig5 {
    /// The points of `controller`, slowest first.
    pub fn of(&self, controller: PaperController) -> impl Iterator<Item = &SpeedPoint> {
        self.points.iter().filter(move |p| p.controller == controller)
    }
}

impl Figure for Fig5 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// The regime limits, then the peak and the fall towards both ends, against the paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        let mut rows = Vec::new();
        for r in &self.regimes {
            const WHY: &str = "from our jitter's tau_1/2 and tau_0 (Fig. 2)";
            let name = r.controller.name();
            let (paper_minus, paper_plus) = crate::paper::REGIME_LIMITS[r.controller.fmu_value() as usize];
            rows.push(Comparison::value(
                format!("Fig. 5, {name}: gamma_- [urad/s]"),
                paper_minus / URAD,
                r.gamma_minus / URAD,
                2,
                WHY,
            ));
            rows.push(Comparison::value(
                format!("Fig. 5, {name}: gamma_+ [urad/s]"),
                paper_plus / URAD,
                r.gamma_plus / URAD,
                2,
                WHY,
            ));
        }
        for controller in PaperController::ALL {
            let name = controller.name();
            let mine: Vec<&SpeedPoint> = self.of(controller).collect();
            let Some(peak) = mine.iter().max_by(|a, b| a.exact.p_fail.value.total_cmp(&b.exact.p_fail.value)) else {
                continue;
            };
            rows.push(Comparison::p_fail(
                format!("Fig. 5, {name}: peak exact P_fail (at {} urad/s)", speed_text(peak.speed)),
                DESIGN_P_FAIL,
                &peak.exact,
                "the peak lies below P_lim for the reasons of Fig. 4",
            ));
            for (end, p) in [("slowest", mine[0]), ("fastest", mine[mine.len() - 1])] {
                // With no miss, the fall is at least the ratio to the interval's upper limit.
                let (value, bound) = match p.exact.p_fail.successes {
                    0 => (p.exact.p_fail.high, "at least "),
                    _ => (p.exact.p_fail.value, ""),
                };
                let fall = peak.exact.p_fail.value / value;
                rows.push(Comparison {
                    quantity: format!(
                        "Fig. 5, {name}: fall from the peak to the {end} speed ({} urad/s)",
                        speed_text(p.speed)
                    ),
                    paper: "10 or more".into(),
                    ours: format!("{bound}{fall:.1}"),
                    deviation: if fall >= 10.0 { "as the paper".into() } else { "a smaller fall".into() },
                    why: if fall >= 10.0 {
                        String::new()
                    } else {
                        "the correlated-passes line (Fig. 5, dashed) predicts as small a fall: our jitter \
                         decorrelates faster than the paper's (tau_1/2, Fig. 2), so revolutions stay less correlated"
                            .into()
                    },
                });
            }
        }
        rows
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(
            w,
            "## Fig. 5: P_fail against scan speed, D_t for an analytical 4.55 % ({} runs per point and model)\n\n\
             | controller | gamma | R_d | D_t | correlated passes (dashed) | HSM | HSM, camera windows | exact |\n|---|---|---|---|---|---|---|---|",
            self.runs
        );
        for p in &self.points {
            let _ = writeln!(
                w,
                "| {} | {} | {:.3} | {:.3} | {} | {} | {} | {} |",
                p.controller.name(),
                speed_text(p.speed),
                p.rd / URAD,
                p.track_width / URAD,
                pct(p.correlated),
                interval(&p.hsm),
                interval(&p.camera),
                interval(&p.exact)
            );
        }
        let _ = writeln!(
            w,
            "\nThe paper: the peak close to 4.55 % inside [gamma_-, gamma_+], falling by an order of magnitude or more \
             towards both ends. The dashed lines are the paper's approximation P_fail = P_lim E_r[1 - r_xx(2 pi r/gamma)] \
             with the auto-correlation r_xx of our AttitudeControl's jitter. Below some 10 urad/s the exact model \
             misses more than the HSM, by a factor that grows as the speed falls: the camera window gamma t_int = \
             1 urad then lasts seconds, during which the jitter moves the beam, and the column `HSM, camera \
             windows` (the HSM detected through the camera's windows, as in Fig. 4) follows the exact model.\n\n\
             Plot: `{FILE}`.\n"
        );
        for r in &self.regimes {
            let (paper_minus, paper_plus) = crate::paper::REGIME_LIMITS[r.controller.fmu_value() as usize];
            let _ = writeln!(
                w,
                "- {}: gamma_- {:.2} urad/s (paper {}), gamma_+ {:.2} urad/s (paper {}), from our tau_1/2 {:.2} s \
                 and tau_0 {:.2} s",
                r.controller.name(),
                r.gamma_minus / URAD,
                paper_minus / URAD,
                r.gamma_plus / URAD,
                paper_plus / URAD,
                r.tau_half,
                r.tau_0
            );
        }
        let _ = writeln!(w);
    }

    /// P_fail against gamma, log-log, both controllers, with P_lim dotted and the correlated
    /// passes dashed in the colour of the controller's exact points.
    fn svg(&self, path: &Path) -> Result<()> {
        crate::plot::svg(path, (900, 560), |root| {
            let mut chart = crate::plot::chart(root, "")
                .build_cartesian_2d((0.1f64..1000.0f64).log_scale(), (1e-5f64..0.2f64).log_scale())?;
            crate::plot::axes(
                &mut chart,
                ("scan speed gamma [urad/s]", crate::plot::plain),
                ("P_fail [%]", crate::plot::percent),
            )?;
            // What is drawn, for the legend to avoid.
            let mut data: Vec<(f64, f64)> =
                (0..=30).map(|k| (0.1 * 1e4f64.powf(k as f64 / 30.0), DESIGN_P_FAIL)).collect();
            let mut labels = vec![format!("P_lim = {} %", crate::plot::percent(&DESIGN_P_FAIL))];
            chart
                .draw_series(Pattern::Dotted.series([(0.1, DESIGN_P_FAIL), (1000.0, DESIGN_P_FAIL)], BLACK, 1))?
                .label(&labels[0])
                .legend(Pattern::Dotted.legend(BLACK, 1));
            let palette =
                [[RGBColor(30, 60, 200), RGBColor(200, 30, 30)], [RGBColor(0, 150, 200), RGBColor(230, 120, 0)]];
            for (controller, curve) in &self.curves {
                let name = controller.name();
                let [hsm_colour, exact_colour] = palette[controller.fmu_value() as usize];
                let line: Vec<(f64, f64)> = curve.iter().map(|&(g, p)| (g / URAD, p.max(1e-6))).collect();
                data.extend(&line);
                labels.push(format!("correlated passes, {name}"));
                chart
                    .draw_series(Pattern::Dashed.series(line, exact_colour, 2))?
                    .label(&labels[labels.len() - 1])
                    .legend(Pattern::Dashed.legend(exact_colour, 2));
                let of = |f: fn(&SpeedPoint) -> &Summary| -> Vec<(f64, campaign::Proportion)> {
                    self.of(*controller).map(|p| (p.speed / URAD, f(p).p_fail)).collect()
                };
                for (points, colour, label) in
                    [(of(|p| &p.hsm), hsm_colour, "HSM"), (of(|p| &p.exact), exact_colour, "exact (FMUs)")]
                {
                    data.extend(points.iter().flat_map(|&(x, p)| [(x, p.low), (x, p.value), (x, p.high)]));
                    labels.push(format!("{label}, {name}"));
                    crate::plot::proportions(&mut chart, &points, colour, &labels[labels.len() - 1])?;
                }
            }
            // At the paper's sample sizes the points reach from 0.001 % to 10 %, into most corners.
            let longest = labels.iter().map(String::len).max().unwrap_or(0);
            crate::plot::legend_avoiding(&mut chart, &data, labels.len(), longest)?;
            Ok(())
        })
    }
}
