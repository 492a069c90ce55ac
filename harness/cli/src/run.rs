//! `lisa-acq run`: a complete two-way acquisition of every arm of a system (by default the
//! three-arm constellation, `studies::run`), printed as a timeline per arm, with its trace, plot
//! and summary.

use anyhow::Result;
use std::path::PathBuf;
use studies::paper::CONSTELLATION_TIME as PAPER_T_CONST;
use studies::run::{Prepared, Setup};
use studies::sequence::Timeline;
use units::URAD;

/// What to run and which files to write.
pub struct RunCommand {
    /// The run.
    pub setup: Setup,
    /// Where the trace goes, and every how many seconds.
    pub trace: Option<(PathBuf, f64)>,
    /// Where the figure goes.
    pub plot: Option<PathBuf>,
    /// Where the summary (JSON) goes.
    pub summary: Option<PathBuf>,
    /// Where to write the configured system as an .ssp.
    pub write_system: Option<PathBuf>,
}

pub fn run(o: &RunCommand) -> Result<()> {
    let mut prepared = Prepared::new(&o.setup)?;
    crate::warn_all(&prepared.system.warnings);
    // Every output checked against every file the system was read from, and each other, before
    // the run.
    let mut outputs: Vec<(&str, &std::path::Path)> = Vec::new();
    outputs.extend(o.trace.as_ref().map(|(p, _)| ("--trace", p.as_path())));
    outputs.extend(o.plot.as_deref().map(|p| ("--plot", p)));
    outputs.extend(o.summary.as_deref().map(|p| ("--summary", p)));
    outputs.extend(o.write_system.as_deref().map(|p| ("--write-system", p)));
    output_files::check(&outputs, &prepared.system.inputs)?;
    if let Some(path) = &o.write_system {
        prepared.write_ssp(path)?;
        println!("wrote {} (the system as this run configures it)", path.display());
    }
    println!(
        "system '{}' ({} components), {} step {} ms, seed {}",
        prepared.system.name,
        prepared.system.components.len(),
        o.setup.coupling.name(),
        prepared.step * 1e3,
        o.setup.seed
    );
    for (path, width) in &prepared.chosen {
        println!(
            "  {path} = {:.3} urad (analytical P_fail 4.55 % for sigma_n {} urad)",
            width / URAD,
            o.setup.sigma_n / URAD
        );
    }
    let run = prepared.run(o.trace.as_ref().map(|(p, every)| (p.as_path(), *every)))?;
    let s = &run.summary;
    for arm in &s.arms {
        print_timeline(arm.scanner, arm.waiter, &arm.receiver, &arm.timeline, s.light_time, s.reorient_time);
    }
    match run.established() {
        Some(slowest) => println!("all {} arms established after {:.3} s", s.arms.len(), slowest),
        None => {
            let established = s.arms.iter().filter(|a| a.timeline.established.is_some()).count();
            println!("{established} of {} arms established by t = {:.3} s", s.arms.len(), run.end)
        }
    }
    if let Some(path) = &o.plot {
        run.svg(path)?;
        println!("wrote {}", path.display());
    }
    if let Some((path, _)) = &o.trace {
        println!("wrote {}", path.display());
    }
    if let Some(path) = &o.summary {
        output_files::write(path, serde_json::to_string_pretty(s)?)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn print_timeline(scanner: u8, waiter: u8, receiver: &[f64; 2], t: &Timeline, light_time: f64, reorient_time: f64) {
    let show = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:9.3} s"));
    println!(
        "\narm {scanner}->{waiter} (SC{scanner} scans, SC{waiter} waits): receiver at ({:.2}, {:.2}) urad, r = {:.2} urad",
        receiver[0] / URAD,
        receiver[1] / URAD,
        receiver[0].hypot(receiver[1]) / URAD
    );
    println!("  receiver hit by the scan      {}", show(t.receiver_hit));
    println!("  receiver re-pointed           {}", show(t.receiver_pointed));
    println!("  scanner detects return beam   {}", show(t.scanner_detects));
    println!("  scanner re-pointed            {}", show(t.scanner_pointed));
    println!("  link established              {}", show(t.established));
    if let (Some(detects), Some(pointed)) = (t.scanner_detects, t.receiver_pointed)
        && detects < pointed
    {
        println!(
            "  (the scanner lies within the waiter's beam at its nominal pointing: it saw the waiter before the scan found the waiter)"
        );
    }
    if let (Some(hit), Some(done)) = (t.receiver_hit, t.established) {
        let search = hit - light_time;
        let constant = 3.0 * light_time + 2.0 * reorient_time;
        println!(
            "  T_search {:.3} + 3 T_light {:.3} + 2 T_rd {:.3} = {:.3} s (measured {:.3} s); T_const {:.3} s, paper {PAPER_T_CONST} s",
            search,
            3.0 * light_time,
            2.0 * reorient_time,
            search + constant,
            done,
            constant
        );
    }
}
