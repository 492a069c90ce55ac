//! `lisa-acq link`: the link budget and far-field figures of the FarFieldLink FMU on its default
//! parameters, read through its FMI interface, beside the paper's values.

use anyhow::Result;
use std::path::Path;

use studies::link::rows;

/// Prints the rows of `studies::link` for the FarFieldLink binary in `lib_dir`.
pub fn print(lib_dir: &Path) -> Result<()> {
    println!("FarFieldLink FMU on its default (paper LISA) parameters; angles in urad on sky");
    println!("{:<42} {:>14} {:>10}  unit", "quantity", "lisa-acq", "paper");
    let number = |x: f64| {
        if x.abs() < 1e-3 { format!("{x:.4e}") } else { format!("{x:.4}") }
    };
    for r in rows(lib_dir)? {
        let paper = r.paper.map(number).unwrap_or_else(|| "-".into());
        println!("{:<42} {:>14} {:>10}  {}", r.quantity, number(r.ours), paper, r.unit);
    }
    Ok(())
}
