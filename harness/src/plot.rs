//! The frame every lisa-acq figure is drawn in: an SVG file (no font or image libraries needed),
//! white background, and drawing errors turned into one error naming the file.

use plotters::coord::{CoordTranslate, Shift};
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

/// Monte Carlo proportions at x: the value with its 95 % interval, or, where no run failed, a
/// downward triangle at the interval's upper limit (a log axis has no place for zero).
pub fn proportions<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: &[(f64, campaign::Proportion)],
    colour: RGBColor,
    label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let bars = points
        .iter()
        .filter(|(_, p)| p.successes > 0)
        .map(|&(x, p)| ErrorBar::new_vertical(x, p.low, p.value, p.high, colour.filled(), 6));
    chart.draw_series(bars)?.label(label).legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, colour.filled()));
    let limits = points
        .iter()
        .filter(|(_, p)| p.successes == 0)
        .map(|&(x, p)| EmptyElement::at((x, p.high)) + Polygon::new(vec![(-5, -4), (5, -4), (0, 5)], colour.filled()));
    chart.draw_series(limits)?;
    Ok(())
}
