//! `lisa-acq reproduce`: the paper's Figs. 2 to 7 and the constellation's acquisition time
//! (`studies::figures`), written as a report with every number the paper states beside ours.

use anyhow::Result;
use studies::figures::{ReproduceOptions, compute};

/// Computes what `o` asks for and writes the report, the figures and the data.
pub fn run(o: &ReproduceOptions) -> Result<()> {
    let reproduction = compute(o)?;
    for path in reproduction.write(&o.out)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
