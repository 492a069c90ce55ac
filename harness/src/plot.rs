//! The frame every lisa-acq figure is drawn in: an SVG file (no font or image libraries needed),
//! white background, and drawing errors turned into one error naming the file.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Draws a `size` pixel SVG at `path` with `draw`.
pub fn svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult,
) -> anyhow::Result<()> {
    let root = SVGBackend::new(path, size).into_drawing_area();
    let drawn = (|| -> DrawResult {
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", path.display()))
}
