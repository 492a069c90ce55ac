//! `lisa-acq jitter`: the platform jitter of both controllers, with the statistics the paper
//! gives for it (RMS, PSD and its cumulative integral, auto-correlation widths) and Fig. 2.
//!
//! The jitter comes from the AttitudeControl FMU itself (`studies::jitter`).

use anyhow::{Context, Result};
use plotters::prelude::*;
use std::path::Path;
use studies::design::Controller;
use studies::jitter::{measure, Statistics};

pub fn run(fmu: &Path, controllers: &[Controller], duration: f64, seed: i32, out: &Path) -> Result<()> {
    let all = controllers.iter().map(|&c| Ok((c, measure(fmu, c, duration, seed)?))).collect::<Result<Vec<_>>>()?;
    show(&all, fmu, duration, seed, out)
}

/// Prints the statistics of each controller beside the paper's and draws Fig. 2.
pub fn show(all: &[(Controller, Statistics)], fmu: &Path, duration: f64, seed: i32, out: &Path) -> Result<()> {
    println!(
        "Platform jitter per axis over {duration} s (seed {seed}), AttitudeControl FMU {}; angles in urad",
        fmu.display()
    );
    println!(
        "{:<22} {:>9} {:>9} {:>7} {:>9} {:>7} {:>9} {:>7} {:>9} {:>8} {:>8}",
        "controller",
        "rms x",
        "rms y",
        "paper",
        "tau_0 s",
        "paper",
        "tau_1/2 s",
        "paper",
        "xy corr",
        "fc mHz",
        "BW mHz"
    );
    for (c, s) in all {
        let paper = c.paper();
        let name = paper.controller;
        println!(
            "{:<22} {:>9.3} {:>9.3} {:>7.2} {:>9.2} {:>7.1} {:>9.2} {:>7.1} {:>9.4} {:>8.1} {:>8.1}",
            name,
            s.rms[0] * 1e6,
            s.rms[1] * 1e6,
            paper.rms * 1e6,
            s.tau_0,
            paper.tau_0,
            s.tau_half,
            paper.tau_half,
            s.axis_correlation,
            s.crossover * 1e3,
            s.bandwidth * 1e3
        );
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join("fig2_jitter.svg");
    plot(all, &path)?;
    println!("wrote {}", path.display());
    Ok(())
}

const COLOURS: [RGBColor; 2] = [RGBColor(200, 30, 30), RGBColor(30, 60, 200)];

/// Fig. 2: PSD (ASD) with the cumulative RMS on top, the auto-correlation below.
fn plot(all: &[(Controller, Statistics)], path: &Path) -> Result<()> {
    studies::plot::svg(path, (900, 900), |root| {
        let (top, bottom) = root.split_vertically(470);
        let mut psd = ChartBuilder::on(&top)
            .caption("Fig. 2 (top): jitter ASD (solid) and cumulative RMS (dashed)", ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .right_y_label_area_size(60)
            .build_cartesian_2d((1e-3f64..10.0f64).log_scale(), (1e-4f64..1e2f64).log_scale())?
            .set_secondary_coord((1e-3f64..10.0f64).log_scale(), 0.0f64..2.0f64);
        psd.configure_mesh().x_desc("frequency [Hz]").y_desc("ASD [urad/sqrt(Hz)]").draw()?;
        psd.configure_secondary_axes().y_desc("cumulative RMS [urad]").draw()?;
        for (c, s) in all {
            let colour = COLOURS[*c as usize];
            let name = c.name();
            let points: Vec<(f64, f64)> =
                s.psd.frequency.iter().zip(&s.psd.density).skip(1).map(|(&f, &d)| (f, d.sqrt() * 1e6)).collect();
            psd.draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            let cumulative: Vec<(f64, f64)> =
                s.psd.frequency.iter().zip(s.psd.cumulative()).skip(1).map(|(&f, v)| (f, v.sqrt() * 1e6)).collect();
            psd.draw_secondary_series(DashedLineSeries::new(cumulative, 6, 4, colour.stroke_width(2)))?;
        }
        psd.configure_series_labels().border_style(BLACK).background_style(WHITE).draw()?;

        let mut acf = ChartBuilder::on(&bottom)
            .caption("Fig. 2 (bottom): auto-correlation of the jitter", ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0f64..60.0f64, -0.6f64..1.0f64)?;
        acf.configure_mesh().x_desc("lag [s]").y_desc("r_xx / r_xx(0)").draw()?;
        for (c, s) in all {
            let colour = COLOURS[*c as usize];
            acf.draw_series(LineSeries::new(s.acf.iter().copied(), colour.stroke_width(2)))?
                .label(format!("{}: tau_0 {:.1} s, tau_1/2 {:.1} s", c.name(), s.tau_0, s.tau_half))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        acf.draw_series(LineSeries::new([(0.0, 0.0), (60.0, 0.0)], BLACK.stroke_width(1)))?;
        acf.configure_series_labels().border_style(BLACK).background_style(WHITE).draw()?;
        Ok(())
    })
}
