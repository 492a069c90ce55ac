//! `lisa-acq rd`: radius of detection R_d(gamma) and the track widths D_t(gamma) that give an
//! analytical P_fail of 4.55 % and 0.27 % (paper Fig. 3).
//!
//! R_d comes from `studies::radius::Sensor`, on the FMUs' own default parameters.

use acquisition::track_width_for;
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::path::Path;

use units::URAD;

use studies::paper::RADIUS_OF_DETECTION as PAPER_RD;
use studies::radius::{table, Row, Sensor, PAIRS, TARGETS};

pub fn run(sigmas: &[f64], window_path: f64, at: &[f64], out: &Path) -> Result<()> {
    let setup = Sensor::defaults()?;
    println!(
        "Radius of detection: P_max {:.2} pW, SNR > {}, gamma t_int = {} urad, window centred on closest approach",
        setup.peak_power * 1e12,
        setup.snr_threshold,
        window_path / URAD
    );
    println!("{:>12} {:>10} {:>10} {:>8}", "gamma urad/s", "R_d urad", "paper", "dev %");
    for (g, paper) in PAPER_RD {
        let rd = setup.rd(g, window_path)? / URAD;
        let (g, paper) = (g / URAD, paper / URAD);
        println!("{g:>12.1} {rd:>10.3} {paper:>10.1} {:>8.1}", 100.0 * (rd / paper - 1.0));
    }

    println!("\nTrack width D_t [urad] for analytical P_fail (Eq. P_tot, N = {PAIRS}) at the Fig. 4 operating points");
    println!("{:<46} {:>8} {:>10} {:>10} {:>8}", "operating point", "R_d", "D_t 4.55%", "paper", "D_t 0.27%");
    for (label, g, sigma, paper_dt, paper_rd) in
        [("250 mHz, 30 urad/s, sigma 1.4", 30.0, 1.4, 3.57, 2.7), ("50 mHz, 6 urad/s, sigma 0.7", 6.0, 0.7, 5.69, 3.0)]
    {
        let ours = setup.rd(g * URAD, window_path)?;
        for (which, rd) in [("our R_d", ours), ("paper's R_d", paper_rd * URAD)] {
            let dt = |p| track_width_for(p, rd, sigma * URAD, PAIRS).map_or(f64::NAN, |d| d / URAD);
            println!(
                "{:<46} {:>8.3} {:>10.3} {:>10.2} {:>8.3}",
                format!("{label} ({which})"),
                rd / URAD,
                dt(acquisition::DESIGN_P_FAIL),
                paper_dt,
                dt(0.0027)
            );
        }
    }

    let speeds: Vec<f64> = if at.is_empty() {
        (0..=40).map(|i| 0.2 * URAD * (2500f64).powf(i as f64 / 40.0)).collect()
    } else {
        at.iter().map(|g| g * URAD).collect()
    };
    let sigmas_rad: Vec<f64> = sigmas.iter().map(|s| s * URAD).collect();
    let rows = table(&setup, &speeds, &sigmas_rad, window_path)?;
    println!("\nFig. 3 curves [urad]");
    print!("{:>12} {:>8}", "gamma urad/s", "R_d");
    for s in sigmas {
        for p in TARGETS {
            print!(" {:>13}", format!("D_t s{s} {:.2}%", 100.0 * p));
        }
    }
    println!();
    for r in &rows {
        print!("{:>12.3} {:>8.3}", r.speed / URAD, r.rd / URAD);
        for d in &r.track_widths {
            print!(" {:>13.3}", d.map_or(f64::NAN, |d| d / URAD));
        }
        println!();
    }
    if !at.is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join("fig3_rd_track_width.svg");
    plot(&rows, sigmas, &path)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn plot(rows: &[Row], sigmas: &[f64], path: &Path) -> Result<()> {
    studies::plot::svg(path, (900, 600), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption("Fig. 3: radius of detection and track widths", ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((0.2f64..500.0f64).log_scale(), 0.0f64..7.0f64)?;
        chart.configure_mesh().x_desc("scan speed gamma [urad/s]").y_desc("[urad]").draw()?;
        let rd: Vec<(f64, f64)> = rows.iter().map(|r| (r.speed / URAD, r.rd / URAD)).collect();
        chart
            .draw_series(LineSeries::new(rd, BLACK.stroke_width(3)))?
            .label("R_d")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(3)));
        let colours = [RGBColor(30, 60, 200), RGBColor(200, 30, 30)];
        for (i, s) in sigmas.iter().enumerate() {
            for (j, p) in TARGETS.iter().enumerate() {
                let colour = colours[i % 2];
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter_map(|r| r.track_widths[i * TARGETS.len() + j].map(|d| (r.speed / URAD, d / URAD)))
                    .collect();
                let label = format!("D_t, sigma_n {s} urad, P_fail {:.2} %", 100.0 * p);
                if j == 0 {
                    chart
                        .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(points, 8, 5, colour.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1)));
                }
            }
        }
        for (g, r) in PAPER_RD {
            chart.draw_series(std::iter::once(Circle::new((g / URAD, r / URAD), 5, BLACK.filled())))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;
        Ok(())
    })
}
