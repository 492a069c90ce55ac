//! The frame every lisa-acq figure is drawn in: an SVG file (no font or image libraries needed),
//! white background, and drawing errors turned into one error naming the file.

use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use std::path::Path;

/// What drawing into a chart returns: plotters' errors, whatever the backend.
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
pub fn proportions<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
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
    // The legend shows what the series draws: a point with its error bar.
    chart.draw_series(bars)?.label(label).legend(move |(x, y)| {
        EmptyElement::at((x + 10, y))
            + Circle::new((0, 0), 3, colour.filled())
            + PathElement::new(vec![(0, -6), (0, 6)], colour.stroke_width(1))
    });
    let limits = points
        .iter()
        .filter(|(_, p)| p.successes == 0)
        .map(|&(x, p)| EmptyElement::at((x, p.high)) + Polygon::new(vec![(-5, -4), (5, -4), (0, 5)], colour.filled()));
    chart.draw_series(limits)?;
    Ok(())
}

/// The legend every figure draws: framed on a translucent white, at `position` (a place the
/// figure keeps free of data).
pub fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart.configure_series_labels().position(position).border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
    Ok(())
}

/// Tick labels of a proportion axis in percent, as the reports speak of P_fail, without a
/// floating-point tail ("0.1", not "0.10000000000000002").
pub fn percent(p: &f64) -> String {
    plain(&(100.0 * p))
}

/// Tick labels as a person writes them: "1000", "0.1", "2.5", never "1000.0" or a
/// floating-point tail.
pub fn plain(x: &f64) -> String {
    let text = format!("{x:.6}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn percent_labels_are_short() {
        assert_eq!(super::percent(&0.001), "0.1");
        assert_eq!(super::percent(&1.0), "100");
        assert_eq!(super::percent(&0.0455), "4.55");
        assert_eq!(super::plain(&1000.0), "1000");
        assert_eq!(super::plain(&0.1), "0.1");
    }
}
