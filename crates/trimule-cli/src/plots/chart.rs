//! The one chart layout every figure uses: a titled grid of panels, each with a caption, axis
//! labels with units, and a legend naming every series; rendered as an SVG string in memory.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Series colours (Okabe and Ito's palette, readable with colour-blindness), in order.
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermilion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

const FONT: &str = "sans-serif";

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stroke {
    Solid,
    /// For reference values (a threshold) rather than data.
    Dashed,
    /// Separate marked points, no line.
    Points,
}

/// One named series: one or more pieces of polyline in one colour. A gap between pieces is
/// a discontinuity that the plot must not bridge (Fig. 4's jump at the singular axis).
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub(crate) label: String,
    pub(crate) colour: RGBColor,
    pub(crate) stroke: Stroke,
    pub(crate) pieces: Vec<Vec<(f64, f64)>>,
}

impl Series {
    pub(crate) fn line(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self::pieces(label, colour, vec![points])
    }

    pub(crate) fn pieces(
        label: impl Into<String>,
        colour: RGBColor,
        pieces: Vec<Vec<(f64, f64)>>,
    ) -> Self {
        Self { label: label.into(), colour, stroke: Stroke::Solid, pieces }
    }

    pub(crate) fn dashed(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self { stroke: Stroke::Dashed, ..Self::line(label, colour, points) }
    }

    pub(crate) fn points(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self { stroke: Stroke::Points, ..Self::line(label, colour, points) }
    }
}

/// The y axis's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Scale {
    Linear,
    /// Logarithmic; values below `floor` are drawn at `floor`.
    Log {
        floor: f64,
    },
}

/// One chart of a figure.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) series: Vec<Series>,
    pub(crate) y_scale: Scale,
    /// Only data within this x range is shown (a zoom); `None` shows all.
    pub(crate) x_window: Option<(f64, f64)>,
}

impl Panel {
    pub(crate) fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            y_scale: Scale::Linear,
            x_window: None,
        }
    }

    pub(crate) fn x_window(self, lo: f64, hi: f64) -> Self {
        Self { x_window: Some((lo, hi)), ..self }
    }

    pub(crate) fn log_y(self, floor: f64) -> Self {
        Self { y_scale: Scale::Log { floor }, ..self }
    }

    /// The pieces of a series as drawn: inside the x window, on the y scale.
    fn visible(&self, series: &Series) -> Vec<Vec<(f64, f64)>> {
        let (lo, hi) = self.x_window.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        series
            .pieces
            .iter()
            .map(|piece| {
                piece
                    .iter()
                    .filter(|(x, y)| (lo..=hi).contains(x) && y.is_finite())
                    .map(|&(x, y)| match self.y_scale {
                        Scale::Linear => (x, y),
                        Scale::Log { floor } => (x, y.max(floor)),
                    })
                    .collect()
            })
            .collect()
    }

    /// The axes' ranges: the x window or the data's span, and the data's y span with a margin.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let points: Vec<(f64, f64)> =
            self.series.iter().flat_map(|s| self.visible(s)).flatten().collect();
        let span = |values: &mut dyn Iterator<Item = f64>| {
            values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
        };
        let x = self.x_window.unwrap_or_else(|| {
            let (lo, hi) = span(&mut points.iter().map(|p| p.0));
            // Room for a marker at the edge to show whole.
            let markers = self.series.iter().any(|s| s.stroke == Stroke::Points);
            let pad = if markers { 0.02 * (hi - lo) } else { 0.0 };
            (lo - pad, hi + pad)
        });
        let (y_lo, y_hi) = span(&mut points.iter().map(|p| p.1));
        let y = match self.y_scale {
            Scale::Linear => {
                let pad =
                    if y_hi > y_lo { 0.06 * (y_hi - y_lo) } else { y_lo.abs().max(1.0) * 0.1 };
                (y_lo - pad, y_hi + pad)
            }
            // Two decades at least, or the axis has no tick to label.
            Scale::Log { floor } => (floor, (y_hi * 2.0).max(floor * 100.0)),
        };
        (widen(x), widen(y))
    }
}

/// A range that plotters can draw: finite and not empty.
fn widen((lo, hi): (f64, f64)) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// A figure: a title, the legend of its series, and a grid of panels, `columns` wide.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    pub(crate) title: String,
    pub(crate) panels: Vec<Panel>,
    pub(crate) columns: usize,
    /// Size of one panel in pixels as shown.
    pub(crate) panel_size: (u32, u32),
}

/// plotters rounds coordinates to whole pixels, which makes smooth curves jagged: it draws at
/// this many times the size, and the SVG's `width` and `height` bring it back.
const SCALE: u32 = 2;
const TITLE_HEIGHT: u32 = 36;
const LEGEND_ROW: u32 = 20;
const LEGEND_FONT: u32 = 13;
/// Width of a legend entry's sample line and the gap after it.
const LEGEND_SAMPLE: u32 = 34;

/// A size in drawing pixels.
fn px(size: u32) -> i32 {
    i32::try_from(size * SCALE).expect("figure sizes are small")
}

impl Figure {
    /// The figure as a standalone SVG document.
    pub(crate) fn render(&self) -> miette::Result<String> {
        self.draw().map_err(|e| miette::miette!("cannot draw {}: {e}", self.title))
    }

    fn draw(&self) -> Result<String, Box<dyn std::error::Error>> {
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let (w, h) = self.panel_size;
        let width = w * u32::try_from(columns)?;
        let legend = self.legend();
        let layout = LegendLayout::new(&legend, width);
        let legend_height = layout.height();
        let height = TITLE_HEIGHT + legend_height + h * u32::try_from(rows)?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width * SCALE, height * SCALE))
                .into_drawing_area();
            root.fill(&WHITE)?;
            let (title, rest) = root.split_vertically(px(TITLE_HEIGHT));
            title.titled(&self.title, (FONT, px(20)))?;
            let (legend_area, body) = rest.split_vertically(px(legend_height));
            layout.draw(&legend_area, &legend)?;
            for (panel, area) in self.panels.iter().zip(body.split_evenly((rows, columns))) {
                draw_panel(&area, panel)?;
            }
            root.present()?;
        }
        Ok(shown_at(&svg, width, height))
    }

    /// Every series of the figure once, in order of first appearance: the panels share one
    /// legend, above them, where it hides no data.
    fn legend(&self) -> Vec<&Series> {
        let mut legend: Vec<&Series> = Vec::new();
        for series in self.panels.iter().flat_map(|p| &p.series) {
            if !legend.iter().any(|s| s.label == series.label && s.colour == series.colour) {
                legend.push(series);
            }
        }
        legend
    }
}

/// The legend's layout: entries left to right, wrapped into centred rows.
struct LegendLayout {
    /// Per row, each entry's index and x offset, and the row's width.
    rows: Vec<(Vec<(usize, u32)>, u32)>,
}

/// Space between legend entries.
const LEGEND_GAP: u32 = 28;

impl LegendLayout {
    fn new(legend: &[&Series], width: u32) -> Self {
        let usable = width.saturating_sub(40);
        let mut rows: Vec<(Vec<(usize, u32)>, u32)> = vec![(Vec::new(), 0)];
        for (k, series) in legend.iter().enumerate() {
            // plotters cannot measure text without font files; 0.6 em a character is generous
            // for sans-serif.
            let chars = u32::try_from(series.label.chars().count()).unwrap_or(u32::MAX / 64);
            let entry = LEGEND_SAMPLE + chars * LEGEND_FONT * 6 / 10;
            let (row, used) = rows.last_mut().expect("one row at least");
            let start = if row.is_empty() { 0 } else { *used + LEGEND_GAP };
            if !row.is_empty() && start + entry > usable {
                rows.push((vec![(k, 0)], entry));
            } else {
                row.push((k, start));
                *used = start + entry;
            }
        }
        rows.retain(|(row, _)| !row.is_empty());
        Self { rows }
    }

    fn height(&self) -> u32 {
        u32::try_from(self.rows.len()).unwrap_or(0) * LEGEND_ROW + 10
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        legend: &[&Series],
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let width = area.dim_in_pixel().0 / SCALE;
        let text = TextStyle::from((FONT, px(LEGEND_FONT)).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (r, (row, used)) in (0u32..).zip(&self.rows) {
            let left = width.saturating_sub(*used) / 2;
            let y = px(5 + r * LEGEND_ROW + LEGEND_ROW / 2);
            for &(k, offset) in row {
                let series = legend[k];
                let x = px(left + offset);
                let line = series.colour.stroke_width(px(2).unsigned_abs());
                match series.stroke {
                    Stroke::Solid => {
                        area.draw(&PathElement::new([(x, y), (x + px(24), y)], line))?;
                    }
                    Stroke::Dashed => {
                        area.draw(&PathElement::new([(x, y), (x + px(9), y)], line))?;
                        area.draw(&PathElement::new([(x + px(15), y), (x + px(24), y)], line))?;
                    }
                    Stroke::Points => {
                        area.draw(&Circle::new((x + px(12), y), px(5), series.colour.filled()))?;
                    }
                }
                area.draw(&Text::new(series.label.as_str(), (x + px(LEGEND_SAMPLE), y), &text))?;
            }
        }
        Ok(())
    }
}

/// The SVG shown at `width` x `height`, whatever size it was drawn at (its `viewBox`).
fn shown_at(svg: &str, width: u32, height: u32) -> String {
    let drawn = format!("<svg width=\"{}\" height=\"{}\"", width * SCALE, height * SCALE);
    svg.replacen(&drawn, &format!("<svg width=\"{width}\" height=\"{height}\""), 1)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ((x_lo, x_hi), (y_lo, y_hi)) = panel.ranges();
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, (FONT, px(15)))
        .margin(px(8))
        .margin_right(px(24))
        .x_label_area_size(px(40))
        .y_label_area_size(px(64));
    match panel.y_scale {
        Scale::Linear => draw_series(builder.build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?, panel),
        Scale::Log { .. } => {
            draw_series(builder.build_cartesian_2d(x_lo..x_hi, (y_lo..y_hi).log_scale())?, panel)
        }
    }
}

fn draw_series<'a, DB, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style((FONT, px(12)))
        .axis_desc_style((FONT, px(13)))
        .set_all_tick_mark_size(px(4))
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.14))
        .draw()?;
    let x_range = chart.x_range();
    let columns = chart.plotting_area().dim_in_pixel().0;
    for series in &panel.series {
        let line = series.colour.stroke_width(px(2).unsigned_abs());
        for piece in panel.visible(series) {
            match series.stroke {
                Stroke::Solid => {
                    let piece = thinned(piece, (x_range.start, x_range.end), columns);
                    chart.draw_series(LineSeries::new(piece, line))?;
                }
                Stroke::Dashed => {
                    let piece = thinned(piece, (x_range.start, x_range.end), columns);
                    chart.draw_series(DashedLineSeries::new(piece, px(7), px(5), line))?;
                }
                Stroke::Points => {
                    let dot = series.colour.filled();
                    chart.draw_series(piece.into_iter().map(|p| Circle::new(p, px(5), dot)))?;
                }
            }
        }
    }
    Ok(())
}

/// `piece` with what a pixel column cannot show left out: each run of consecutive points in
/// one of `columns` columns across `x` keeps its first, lowest, highest and last point, in
/// their order, so the line drawn covers the same pixels (a joint sampled every millisecond
/// over minutes has thousands of samples a column, and the SVG carried every one).
fn thinned(piece: Vec<(f64, f64)>, (lo, hi): (f64, f64), columns: u32) -> Vec<(f64, f64)> {
    let width = hi - lo;
    if piece.len() <= 4 * columns as usize || !(width > 0.0) {
        return piece;
    }
    #[allow(clippy::cast_possible_truncation)]
    let column = |x: f64| (f64::from(columns) * (x - lo) / width).floor() as i64;
    let mut kept = Vec::with_capacity(4 * columns as usize);
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut flush = |run: &mut Vec<(f64, f64)>| {
        let (Some(&first), Some(&last)) = (run.first(), run.last()) else { return };
        let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let low = run.iter().min_by(by_y).copied().unwrap_or(first);
        let high = run.iter().max_by(by_y).copied().unwrap_or(first);
        let (a, b) = if run.iter().position(|p| *p == low) <= run.iter().position(|p| *p == high) {
            (low, high)
        } else {
            (high, low)
        };
        for p in [first, a, b, last] {
            if kept.last() != Some(&p) {
                kept.push(p);
            }
        }
        run.clear();
    };
    for p in piece {
        if run.last().is_some_and(|q| column(q.0) != column(p.0)) {
            flush(&mut run);
        }
        run.push(p);
    }
    flush(&mut run);
    kept
}

/// A tick label: short, without float noise, powers of ten on log axes as `1e-3`.
fn tick(v: f64) -> String {
    // A tick at zero computed as a sum of steps (-0.15 + 3 x 0.05) comes out as 1e-17 or so.
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let magnitude = v.abs();
    if !(1e-3..1e5).contains(&magnitude) {
        let text = format!("{v:.3e}");
        // 2.500e-4 -> 2.5e-4
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let text = format!("{v:.6}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(-2.776e-17), "0");
        assert_eq!(tick(0.300_000_000_000_000_04), "0.3");
        assert_eq!(tick(-2.0), "-2");
        assert_eq!(tick(1e-4), "1e-4");
        assert_eq!(tick(2.5e-4), "2.5e-4");
        assert_eq!(tick(1234.5), "1234.5");
        assert_eq!(tick(1e6), "1e6");
    }

    #[test]
    fn a_zoom_shows_only_its_window_and_a_log_axis_floors_the_data() {
        let series = Series::line("s", PALETTE[0], vec![(0.0, 0.0), (1.0, 1e-9), (2.0, 5.0)]);
        let panel = Panel::new("t", "x", "y", vec![series]).x_window(0.5, 2.5).log_y(1e-6);
        assert_eq!(panel.visible(&panel.series[0]), vec![vec![(1.0, 1e-6), (2.0, 5.0)]]);
        let ((x0, x1), (y0, y1)) = panel.ranges();
        assert_eq!((x0, x1, y0), (0.5, 2.5, 1e-6));
        assert!(y1 > 5.0);
    }

    #[test]
    fn thinning_keeps_each_columns_first_extremes_and_last() {
        let piece: Vec<(f64, f64)> =
            (0..1000).map(|k| (f64::from(k) / 1000.0, f64::from(k % 7))).collect();
        let kept = thinned(piece.clone(), (0.0, 1.0), 10);
        assert!(kept.len() <= 40, "{}", kept.len());
        assert_eq!((kept[0], kept[kept.len() - 1]), (piece[0], piece[999]));
        for c in 0..10 {
            let column: Vec<f64> =
                kept.iter().filter(|p| (p.0 * 10.0).floor() == f64::from(c)).map(|p| p.1).collect();
            assert!(column.contains(&0.0) && column.contains(&6.0), "column {c}: {column:?}");
        }
        let short = vec![(0.0, 1.0), (0.5, 2.0)];
        assert_eq!(thinned(short.clone(), (0.0, 1.0), 10), short);
    }

    #[test]
    fn empty_and_flat_data_still_give_drawable_ranges() {
        let empty = Panel::new("t", "x", "y", vec![]);
        assert_eq!(empty.ranges(), ((0.0, 1.0), (0.0, 1.0)));
        let flat = Panel::new("t", "x", "y", vec![Series::line("s", PALETTE[0], vec![(1.0, 2.0)])]);
        let ((x0, x1), (y0, y1)) = flat.ranges();
        assert!(x1 > x0 && y1 > y0);
        let figure = Figure {
            title: "T".into(),
            panels: vec![empty, flat],
            columns: 2,
            panel_size: (300, 200),
        };
        assert!(figure.render().unwrap().starts_with("<svg"));
    }
}
