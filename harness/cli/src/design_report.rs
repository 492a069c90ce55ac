//! `lisa-acq design`: the scan design found by the exact model (`studies::scan_design`), written
//! as `report.md` (with the command and its run time), `design.json` and the figures, and printed.

use anyhow::{Context, Result};
use std::path::Path;
use std::time::Instant;
use studies::scan_design::{DesignOptions, compute};

pub fn run(o: &DesignOptions, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let started = Instant::now();
    let design = compute(o)?;
    let seconds = started.elapsed().as_secs_f64();
    let command: Vec<String> = std::env::args().skip(1).collect();
    let body = design.markdown();
    let report = format!(
        "# The scan design found by the exact model\n\nMade by `lisa-acq {}` in {:.0} s ({:.1} min) on {} worker threads. \
         Angles in urad, speeds in urad/s, P_fail in percent, times in s.\n\n{body}",
        command.join(" "),
        seconds,
        seconds / 60.0,
        o.threads
    );
    output_files::write(&out.join("report.md"), report)?;
    output_files::write(&out.join("design.json"), serde_json::to_string_pretty(&design)?)?;
    let figures = design.svgs(out)?;
    print!("{body}");
    println!("wrote {} ({} figures, report.md, design.json) in {seconds:.0} s", out.display(), figures.len());
    Ok(())
}
