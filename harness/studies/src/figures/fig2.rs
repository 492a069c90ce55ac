//! Fig. 2: the platform jitter of both controllers as the AttitudeControl FMU produces it, its
//! amplitude spectral density with the cumulative RMS, and its auto-correlation with the widths
//! tau_0 and tau_1/2 (paper section "Spacecraft control").

use super::{Comparison, Context, Figure};
use crate::design::PaperController;
use crate::error::Result;
use crate::jitter::Statistics;
use crate::plot::Pattern;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use units::URAD;

/// The figure's file name.
pub const FILE: &str = "fig2_jitter.svg";

/// Fig. 2 as data.
#[derive(Clone, Serialize)]
pub struct Fig2 {
    /// The length of the series [s].
    pub duration: f64,
    /// The AttitudeControl seed.
    pub seed: i32,
    /// Each controller with its measured statistics.
    pub controllers: Vec<(PaperController, Statistics)>,
}

/// Both controllers' jitter from the reproduction's measurements.
pub fn compute(c: &mut Context) -> Result<Fig2> {
    let controllers = PaperController::ALL.iter().map(|&k| Ok((k, c.jitter(k)?))).collect::<Result<_>>()?;
    Ok(Fig2 { duration: c.jitter_duration(), seed: super::JITTER_SEED, controllers })
}

impl Fig2 {
    /// Measures `controllers` on the AttitudeControl FMU at `fmu` for `duration` seconds.
    pub fn measure(fmu: &Path, controllers: &[PaperController], duration: f64, seed: i32) -> Result<Fig2> {
        let controllers = controllers
            .iter()
            .map(|&k| Ok((k, crate::jitter::measure(fmu, k, duration, seed)?)))
            .collect::<Result<_>>()?;
        Ok(Fig2 { duration, seed, controllers })
    }
}

impl Figure for Fig2 {
    fn file(&self) -> Option<&'static str> {
        Some(FILE)
    }

    /// sigma_n, tau_0 and tau_1/2 of each controller against the paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        const WHY: &str = "the paper's time series are unpublished; ours match the physics notes' independent \
                           evaluation of the printed controllers";
        let mut rows = Vec::new();
        for (k, s) in &self.controllers {
            let p = k.paper();
            rows.push(Comparison::value(
                format!("Fig. 2, {}: sigma_n [urad]", p.controller),
                p.rms / URAD,
                s.sigma_n() / URAD,
                3,
                WHY,
            ));
            rows.push(Comparison::value(format!("Fig. 2, {}: tau_0 [s]", p.controller), p.tau_0, s.tau_0, 2, WHY));
            rows.push(Comparison::value(
                format!("Fig. 2, {}: tau_1/2 [s]", p.controller),
                p.tau_half,
                s.tau_half,
                2,
                WHY,
            ));
        }
        rows
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(w, "## Fig. 2: platform jitter\n");
        let _ = writeln!(
            w,
            "| controller | sigma_n | paper | tau_0 s | paper | tau_1/2 s | paper |\n|---|---|---|---|---|---|---|"
        );
        for (k, s) in &self.controllers {
            let p = k.paper();
            let _ = writeln!(
                w,
                "| {} | {:.3} | {} | {:.2} | {} | {:.2} | {} |",
                p.controller,
                s.sigma_n() / URAD,
                p.rms / URAD,
                s.tau_0,
                p.tau_0,
                s.tau_half,
                p.tau_half
            );
        }
        let _ = writeln!(w, "\nPlot: `{FILE}`.\n");
    }

    /// The PSD (as ASD) with the cumulative RMS on top, the auto-correlation below.
    fn svg(&self, path: &Path) -> Result<()> {
        const COLOURS: [RGBColor; 2] = [RGBColor(200, 30, 30), RGBColor(30, 60, 200)];
        let colour = |k: &PaperController| COLOURS[k.fmu_value() as usize];
        crate::plot::svg(path, (900, 900), |root| {
            let (top, bottom) = root.split_vertically(470);
            let mut psd = crate::plot::chart(&top, "Fig. 2 (top): jitter ASD (solid) and cumulative RMS (dashed)")
                .right_y_label_area_size(60)
                .build_cartesian_2d((1e-3f64..10.0f64).log_scale(), (1e-4f64..1e2f64).log_scale())?
                .set_secondary_coord((1e-3f64..10.0f64).log_scale(), 0.0f64..2.0f64);
            crate::plot::axes(
                &mut psd,
                ("frequency [Hz]", crate::plot::plain),
                ("ASD [urad/sqrt(Hz)]", crate::plot::plain),
            )?;
            psd.configure_secondary_axes()
                .y_desc("cumulative RMS [urad]")
                .y_label_formatter(&crate::plot::plain)
                .draw()?;
            for (k, s) in &self.controllers {
                let colour = colour(k);
                let points: Vec<(f64, f64)> =
                    s.psd.frequency.iter().zip(&s.psd.density).skip(1).map(|(&f, &d)| (f, d.sqrt() / URAD)).collect();
                psd.draw_series(Pattern::Solid.series(points, colour, 2))?
                    .label(format!("{} ASD", k.name()))
                    .legend(Pattern::Solid.legend(colour, 2));
                let cumulative: Vec<(f64, f64)> = s
                    .psd
                    .frequency
                    .iter()
                    .zip(s.psd.cumulative())
                    .skip(1)
                    .map(|(&f, v)| (f, v.sqrt() / URAD))
                    .collect();
                psd.draw_secondary_series(Pattern::Dashed.series(cumulative, colour, 2))?
                    .label(format!("{} cumulative RMS", k.name()))
                    .legend(Pattern::Dashed.legend(colour, 2));
            }
            crate::plot::legend(&mut psd, SeriesLabelPosition::UpperRight)?;

            let mut acf = crate::plot::chart(&bottom, "Fig. 2 (bottom): auto-correlation of the jitter")
                .build_cartesian_2d(0.0f64..60.0f64, -0.6f64..1.0f64)?;
            crate::plot::axes(&mut acf, ("lag [s]", crate::plot::plain), ("r_xx / r_xx(0)", crate::plot::plain))?;
            for (k, s) in &self.controllers {
                let colour = colour(k);
                acf.draw_series(Pattern::Solid.series(s.acf.iter().copied(), colour, 2))?
                    .label(format!("{}: tau_0 {:.1} s, tau_1/2 {:.1} s", k.name(), s.tau_0, s.tau_half))
                    .legend(Pattern::Solid.legend(colour, 2));
            }
            acf.draw_series(Pattern::Solid.series([(0.0, 0.0), (60.0, 0.0)], BLACK, 1))?;
            crate::plot::legend(&mut acf, SeriesLabelPosition::UpperRight)?;
            Ok(())
        })
    }
}
