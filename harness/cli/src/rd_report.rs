//! `lisa-acq rd`: radius of detection R_d(gamma) and the track widths D_t(gamma) that give an
//! analytical P_fail of 4.55 % and 0.27 % (paper Fig. 3, `studies::figures::fig3`).

use anyhow::{Context, Result};
use std::path::Path;
use studies::figures::Figure;
use studies::figures::fig3::{FILE, Fig3, speeds};
use studies::radius::{PAIRS, Sensor, TARGETS};
use units::URAD;

/// Prints Fig. 3's numbers for `sigmas` [rad] at the speeds `at` [rad/s] (by default the figure's
/// grid, then also drawn into `out`), the camera's window sweeping `window_path` [rad].
pub fn run(sigmas: &[f64], window_path: f64, at: &[f64], out: &Path) -> Result<()> {
    let sensor = Sensor::defaults()?;
    let grid = if at.is_empty() { speeds() } else { at.to_vec() };
    let fig = Fig3::compute(&sensor, sigmas, &grid, window_path)?;
    println!(
        "Radius of detection: P_max {:.2} pW, SNR > {}, gamma t_int = {} urad, window centred on closest approach",
        sensor.peak_power * 1e12,
        sensor.snr_threshold,
        window_path / URAD
    );
    println!("{:>12} {:>10} {:>10} {:>8}", "gamma urad/s", "R_d urad", "paper", "dev %");
    for q in &fig.quoted {
        let (g, rd, paper) = (q.speed / URAD, q.rd / URAD, q.paper / URAD);
        println!("{g:>12.1} {rd:>10.3} {paper:>10.1} {:>8.1}", 100.0 * (rd / paper - 1.0));
    }

    println!("\nTrack width D_t [urad] for analytical P_fail (Eq. P_tot, N = {PAIRS}) at the Fig. 4 operating points");
    print!("{:<58} {:>8}", "operating point", "R_d");
    for (k, p) in TARGETS.iter().enumerate() {
        print!(" {:>10}", format!("D_t {}%", studies::plot::percent(p)));
        if k == 0 {
            print!(" {:>10}", "paper");
        }
    }
    println!();
    for p in &fig.operating_points {
        let label = format!(
            "{}, {} urad/s, sigma {} ({})",
            p.controller.name(),
            studies::plot::plain(&(p.speed / URAD)),
            studies::plot::plain(&(p.controller.paper().rms / URAD)),
            if p.papers_rd { "paper's R_d" } else { "our R_d" }
        );
        print!("{label:<58} {:>8.3}", p.rd / URAD);
        for (k, d) in p.track_widths.iter().enumerate() {
            print!(" {:>10.3}", d.map_or(f64::NAN, |d| d / URAD));
            if k == 0 {
                print!(" {:>10.2}", p.paper_track_width / URAD);
            }
        }
        println!();
    }

    println!("\nFig. 3 curves [urad]");
    print!("{:>12} {:>8}", "gamma urad/s", "R_d");
    for s in sigmas {
        for p in TARGETS {
            print!(" {:>13}", format!("D_t s{} {}%", studies::plot::plain(&(s / URAD)), studies::plot::percent(&p)));
        }
    }
    println!();
    for r in &fig.rows {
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
    let path = out.join(FILE);
    fig.svg(&path)?;
    println!("wrote {}", path.display());
    Ok(())
}
