//! The frame every lisa-acq figure is drawn in: an SVG file (no font or image libraries needed),
//! white background, and drawing errors turned into one error naming the file.

use crate::error::{Error, Result};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::{CoordTranslate, Shift};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;

/// What drawing into a chart returns: plotters' errors, whatever the backend.
pub type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Draws a `size` pixel SVG at `path` with `draw`.
pub fn svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult,
) -> Result<()> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        let drawn = (|| -> DrawResult {
            root.fill(&WHITE)?;
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        drawn.map_err(|e| Error::Study(format!("cannot draw {}: {e}", path.display())))?;
    }
    // Written whole, so that a figure is never half drawn over the last one.
    Ok(output_files::write(path, text)?)
}

/// The frame every chart is built in: a 10 px margin, room for the axes' labels, and a caption
/// unless `caption` is empty.
pub fn chart<'a, 'b, DB: DrawingBackend>(area: &'a DrawingArea<DB, Shift>, caption: &str) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder.margin(10).x_label_area_size(40).y_label_area_size(65);
    if !caption.is_empty() {
        builder.caption(caption, ("sans-serif", 18));
    }
    builder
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

/// A point in a backend's pixels.
type BackendCoord = (i32, i32);

/// How a line is drawn: the series and its legend entry come from the same pattern, so that
/// the legend shows what the plot draws.
#[derive(Debug, Clone, Copy)]
pub enum Pattern {
    /// Continuous.
    Solid,
    /// Dashes of 6 pixels, gaps of 4.
    Dashed,
    /// Dots of 2 pixels, gaps of 3.
    Dotted,
}

impl Pattern {
    /// Dash and gap [px]; a solid line is one dash.
    fn dash(self) -> (u32, u32) {
        match self {
            Pattern::Solid => (u32::MAX / 4, 0),
            Pattern::Dashed => (6, 4),
            Pattern::Dotted => (2, 3),
        }
    }

    /// The series through `points`.
    pub fn series<I>(self, points: I, colour: RGBColor, width: u32) -> DashedLineSeries<I::IntoIter, u32>
    where
        I: IntoIterator<Item = (f64, f64)>,
        I::IntoIter: Clone,
    {
        let (dash, gap) = self.dash();
        DashedLineSeries::new(points, dash, gap, colour.stroke_width(width))
    }

    /// Its legend entry.
    pub fn legend(
        self,
        colour: RGBColor,
        width: u32,
    ) -> impl Fn(BackendCoord) -> DashedPathElement<std::vec::IntoIter<BackendCoord>, u32> {
        let (dash, gap) = self.dash();
        move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 20, y)], dash, gap, colour.stroke_width(width))
    }
}

/// A legend entry for a filled marker: the series' own triangle.
pub fn triangle(colour: RGBColor) -> impl Fn(BackendCoord) -> TriangleMarker<BackendCoord, i32> {
    move |(x, y)| TriangleMarker::new((x + 10, y), 5, colour.filled())
}

/// The legend where it covers the fewest of `data` (in the chart's coordinates: every point,
/// curve sample and error-bar end the figure draws), trying the corners first, then the middles
/// of the edges. `entries` and `longest` (in characters) are the legend's lines, for its size.
pub fn legend_avoiding<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    data: &[(f64, f64)],
    entries: usize,
    longest: usize,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    use SeriesLabelPosition::*;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let (width, height) = (xs.end - xs.start, ys.end - ys.start);
    // plotters' legend: a margin of 10 px, 30 px of symbol, 12 px sans-serif text (about 7 px a
    // character, 15 px a line, a little more than it measures).
    let (w, h) = (2 * 10 + 30 + 7 * longest as i32, 2 * 10 + 15 * entries as i32);
    let pixels: Vec<(i32, i32)> =
        data.iter().map(|p| chart.as_coord_spec().translate(p)).map(|(x, y)| (x - xs.start, y - ys.start)).collect();
    let covered = |position: &SeriesLabelPosition| {
        let x = match position {
            UpperLeft | MiddleLeft | LowerLeft => 5,
            UpperMiddle | LowerMiddle => (width - w) / 2,
            _ => width - w - 5,
        };
        let y = match position {
            UpperLeft | UpperMiddle | UpperRight => 5,
            MiddleLeft | MiddleRight => (height - h) / 2,
            _ => height - h - 5,
        };
        pixels.iter().filter(|&&(px, py)| (x..=x + w).contains(&px) && (y..=y + h).contains(&py)).count()
    };
    let candidates = [UpperRight, UpperLeft, LowerLeft, LowerRight, UpperMiddle, LowerMiddle, MiddleRight, MiddleLeft];
    let best = candidates.into_iter().min_by_key(covered).expect("candidates");
    legend(chart, best)
}

/// The axes of a figure: described, ticks labelled by `x_label` and `y_label` ([`plain`] or
/// [`percent`]).
pub fn axes<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    (x_desc, x_label): (&str, fn(&f64) -> String),
    (y_desc, y_label): (&str, fn(&f64) -> String),
) -> DrawResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .draw()?;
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
    let text = text.trim_end_matches('0').trim_end_matches('.');
    // A tick a rounding error below zero.
    if text == "-0" { "0".into() } else { text.into() }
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
        assert_eq!(super::plain(&-1e-17), "0");
        assert_eq!(super::plain(&-0.2), "-0.2");
    }

    /// Where the legend of a 400 x 300 chart lands with `data` drawn: its box's top-left corner.
    fn legend_corner(data: &[(f64, f64)]) -> (i32, i32) {
        use plotters::prelude::*;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (400, 300)).into_drawing_area();
            let mut chart = ChartBuilder::on(&root).build_cartesian_2d(0.0..1.0, 0.0..1.0).unwrap();
            chart
                .draw_series(super::Pattern::Solid.series(data.to_vec(), BLACK, 1))
                .unwrap()
                .label("a line")
                .legend(super::Pattern::Solid.legend(BLACK, 1));
            super::legend_avoiding(&mut chart, data, 1, 6).unwrap();
            root.present().unwrap();
        }
        // The legend's box is the one rectangle drawn translucent.
        let rect = svg.lines().find(|l| l.starts_with("<rect") && l.contains("opacity=\"0.85\"")).expect("legend box");
        let attribute = |name: &str| -> i32 {
            let start = rect.find(&format!(" {name}=\"")).expect(name) + name.len() + 3;
            rect[start..].split('"').next().unwrap().parse().unwrap()
        };
        (attribute("x"), attribute("y"))
    }

    #[test]
    fn the_legend_goes_where_nothing_is_drawn() {
        // Nothing drawn: the upper right, where plotters puts legends.
        let free = legend_corner(&[]);
        assert!(free.0 > 200 && free.1 < 100, "{free:?}");
        // A dense cloud in the upper half: the legend moves below it.
        let upper: Vec<(f64, f64)> =
            (0..400).map(|k| ((k % 20) as f64 / 19.0, 0.5 + 0.5 * (k / 20) as f64 / 19.0)).collect();
        let (_, y) = legend_corner(&upper);
        assert!(y > 150, "legend at y = {y} covers the data");
    }
}
