//! Static plots (PNG and SVG, through `plotters`): time series of single runs, drift curves
//! and heat maps of sweeps. The font (DejaVu Sans) ships with the crate.

use crate::base::error::RigError;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // Cannot fail for a valid TTF; the font is part of the crate.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Series colours: blue, orange, green, red, purple.
pub const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];

/// Grey, for reference lines.
pub const GREY: RGBColor = RGBColor(110, 110, 110);

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    Markers,
    /// A filled band: `points` holds pairs `(t_start, low), (t_end, high)`, one pair per time
    /// bin, as [`min_max_band`] gives them.
    Band,
}

/// One series of an x–y chart.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    pub label: &'a str,
    pub points: &'a [(f64, f64)],
    pub color: RGBColor,
    pub style: Style,
}

/// Reduces a long series to at most `2·bins` points: per bin, its minimum and maximum in the
/// order they occur, so the drawn line covers the series' envelope without aliasing.
pub fn min_max_envelope(points: &[(f64, f64)], bins: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * bins {
        return points.to_vec();
    }
    let per = points.len().div_ceil(bins);
    let mut out = Vec::with_capacity(2 * bins);
    for chunk in points.chunks(per) {
        let lo = chunk.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1)).expect("non-empty chunk");
        let hi = chunk.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)).expect("non-empty chunk");
        if lo.0 <= hi.0 { out.extend([lo, hi]) } else { out.extend([hi, lo]) }
    }
    out
}

/// The min/max band of a long series for [`Style::Band`]: per bin of consecutive samples,
/// `(first t, min y), (last t, max y)`; bins meet (each starts at the previous bin's end) so
/// the band has no gaps. `None` when the series is short enough to draw as a line
/// (≤ 2·bins points). Plain decimation would alias an oscillation; a zigzag line through the
/// extremes is what a filled band draws without spikes.
pub fn min_max_band(points: &[(f64, f64)], bins: usize) -> Option<Vec<(f64, f64)>> {
    if points.len() <= 2 * bins || bins == 0 {
        return None;
    }
    let per = points.len().div_ceil(bins);
    let mut out = Vec::with_capacity(2 * bins);
    let mut start = points[0].0;
    for chunk in points.chunks(per) {
        let finite = chunk.iter().map(|p| p.1).filter(|y| y.is_finite());
        let (lo, hi) =
            finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
        let end = chunk[chunk.len() - 1].0;
        if lo.is_finite() {
            out.extend([(start, lo), (end, hi)]);
        }
        start = end;
    }
    Some(out)
}

fn err(path: &Path, e: impl std::fmt::Display) -> RigError {
    RigError::other(format!("{}: plot: {e}", path.display()))
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1e-12) };
    (lo - pad, hi + pad)
}

/// Tick label: up to 4 significant digits, scientific notation for magnitudes below 1e-3 or
/// at least 1e5 (so labels stay short and inside their label area).
pub fn tick(v: f64) -> String {
    // Tick positions are computed as start + k·step: a zero tick comes out as ±1e-17.
    if v.abs() < 1e-14 {
        return "0".into();
    }
    if v.abs() < 1e-3 || v.abs() >= 1e5 {
        return format!("{v:.2e}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let t = format!("{v:.digits$}");
    if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t }
}

/// Height of a figure's header: title, note lines, legend row.
fn header_height(notes: usize, legend: bool) -> u32 {
    12 + 28 + 20 * notes as u32 + if legend { 26 } else { 0 } + 4
}

/// Title, note lines and a legend row, drawn above the axes (never over the data).
fn draw_header<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    notes: &[String],
    series: &[Series],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.draw_text(title, &("sans-serif", 22).into_font().color(&BLACK), (16, 12)).map_err(e)?;
    let mut y = 12 + 28;
    for n in notes {
        area.draw_text(n, &("sans-serif", 15).into_font().color(&RGBColor(40, 40, 40)), (16, y))
            .map_err(e)?;
        y += 20;
    }
    if series.is_empty() {
        return Ok(());
    }
    let font = ("sans-serif", 14).into_font();
    let mut x = 16;
    let yc = y + 9;
    // A series without a label (the second line of a ± pair) has no legend entry.
    for s in series.iter().filter(|s| !s.label.is_empty()) {
        let c = s.color;
        match s.style {
            Style::Line => area
                .draw(&PathElement::new(vec![(x, yc), (x + 24, yc)], c.stroke_width(2)))
                .map_err(e)?,
            Style::Dashed => {
                for k in 0..3 {
                    area.draw(&PathElement::new(
                        vec![(x + 9 * k, yc), (x + 9 * k + 5, yc)],
                        c.stroke_width(2),
                    ))
                    .map_err(e)?;
                }
            }
            Style::Markers => area.draw(&Circle::new((x + 12, yc), 4, c.filled())).map_err(e)?,
            Style::Band => area
                .draw(&Rectangle::new([(x, yc - 6), (x + 24, yc + 6)], c.mix(0.75).filled()))
                .map_err(e)?,
        }
        let text = font.color(&BLACK);
        area.draw_text(s.label, &text, (x + 30, yc - 8)).map_err(e)?;
        let (w, _) = area.estimate_text_size(s.label, &text).map_err(e)?;
        x += 30 + w as i32 + 28;
    }
    Ok(())
}

/// Margins of the axes inside a chart's area (px): outer margin, right margin, the x-label
/// band below and the y-label band left of the axes.
const MARGIN: u32 = 12;
const MARGIN_RIGHT: u32 = 28;
const X_LABEL_AREA: u32 = 45;
const Y_LABEL_AREA: u32 = 85;

/// Pixel rectangle `(left, top, right, bottom)` of the axes of an x–y chart written by
/// [`xy_chart_with_notes`] with `notes` note lines: everything of the data is drawn inside it.
pub fn xy_axes_px(notes: usize) -> (u32, u32, u32, u32) {
    let (w, h) = xy_size(notes);
    let top = header_height(notes, true);
    (MARGIN + Y_LABEL_AREA, top + MARGIN, w - MARGIN_RIGHT, h - MARGIN - X_LABEL_AREA)
}

/// Image size of an x–y chart with `notes` note lines.
fn xy_size(notes: usize) -> (u32, u32) {
    (1000, 600 + 20 * notes as u32)
}

/// Labelled cartesian axes over [x0, x1] × [y0, y1] (no caption: the header holds it).
fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_label: &str,
    y_label: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, String> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(chart)
}

fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, body) = area.split_vertically(header_height(notes.len(), true));
    draw_header(&top, title, notes, series)?;
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = chart(&body, (x0, x1), (y0, y1), x_label, y_label)?;
    // Every coordinate is kept inside the axes, so nothing is drawn over labels or title.
    let clip = |p: (f64, f64)| (p.0.clamp(x0, x1), p.1.clamp(y0, y1));
    for s in series {
        let color = s.color;
        let finite: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(clip)
            .collect();
        match s.style {
            // Segment by segment: a thick polyline's miter joins spike at sharp turns.
            Style::Line => chart
                .draw_series(
                    finite
                        .windows(2)
                        .map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(2))),
                )
                .map(|_| ())
                .map_err(|e| e.to_string())?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(finite, 8, 5, color.stroke_width(2)))
                .map(|_| ())
                .map_err(|e| e.to_string())?,
            Style::Markers => chart
                .draw_series(finite.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                .map(|_| ())
                .map_err(|e| e.to_string())?,
            Style::Band => {
                chart
                    .draw_series(
                        finite
                            .chunks_exact(2)
                            .map(|b| Rectangle::new([b[0], b[1]], color.mix(0.75).filled())),
                    )
                    .map_err(|e| e.to_string())?;
                // The edges, 1 px wide, so a band thinner than a pixel still shows as a line.
                let mid = |b: &[(f64, f64)]| 0.5 * (b[0].0 + b[1].0);
                for edge in [0, 1] {
                    let pts: Vec<(f64, f64)> =
                        finite.chunks_exact(2).map(|b| (mid(b), b[edge].1)).collect();
                    chart
                        .draw_series(
                            pts.windows(2)
                                .map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(1))),
                        )
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    area.present().map_err(|e| e.to_string())
}

/// A figure that can be drawn on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Writes `<stem>.png` and `<stem>.svg` of a figure; returns both paths.
fn write_png_svg(
    stem: &Path,
    size: (u32, u32),
    fig: &impl Figure,
) -> Result<Vec<PathBuf>, RigError> {
    register_font();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    fig.draw(&BitMapBackend::new(&png, size).into_drawing_area()).map_err(|e| err(&png, e))?;
    fig.draw(&SVGBackend::new(&svg, size).into_drawing_area()).map_err(|e| err(&svg, e))?;
    Ok(vec![png, svg])
}

struct XyFigure<'a> {
    title: &'a str,
    notes: &'a [String],
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series<'a>],
}

impl Figure for XyFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_xy(area, self.title, self.notes, self.x_label, self.y_label, self.series)
    }
}

/// Writes `<stem>.png` and `<stem>.svg` of an x–y chart; returns both paths.
pub fn xy_chart(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<Vec<PathBuf>, RigError> {
    xy_chart_with_notes(stem, title, &[], x_label, y_label, series)
}

/// [`xy_chart`] with note lines (e.g. fitted and closed-form values) under the title.
pub fn xy_chart_with_notes(
    stem: &Path,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<Vec<PathBuf>, RigError> {
    write_png_svg(stem, xy_size(notes.len()), &XyFigure { title, notes, x_label, y_label, series })
}

fn color_map(v: f64) -> RGBColor {
    // Blue (low) → white → red (high), v in [0, 1].
    let v = v.clamp(0.0, 1.0);
    let (a, b) = if v < 0.5 {
        ((59.0, 76.0, 192.0), (245.0, 245.0, 245.0))
    } else {
        ((245.0, 245.0, 245.0), (180.0, 4.0, 38.0))
    };
    let f = if v < 0.5 { v * 2.0 } else { (v - 0.5) * 2.0 };
    let lerp = |x: f64, y: f64| (x + (y - x) * f) as u8;
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// How a heat map's colours span its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeatScale {
    /// From the smallest to the largest value.
    Range,
    /// Symmetric about zero (white at 0): for differences.
    Centered,
}

fn draw_heat<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &HeatFigure,
) -> Result<(), String> {
    let (xs, ys, z) = (f.xs, f.ys, f.z);
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, rest) = area.split_vertically(header_height(f.notes.len(), false));
    draw_header(&top, f.title, f.notes, &[])?;
    let (main, bar) = rest.split_horizontally(800);
    let (mut z0, mut z1) = range(z.iter().flatten().copied());
    if f.scale == HeatScale::Centered {
        let m = z0.abs().max(z1.abs());
        (z0, z1) = (-m, m);
    }
    let cell = |v: &[f64], i: usize| {
        let lo = if i == 0 {
            v[0] - 0.5 * (v.get(1).unwrap_or(&(v[0] + 1.0)) - v[0])
        } else {
            0.5 * (v[i - 1] + v[i])
        };
        let hi = if i + 1 == v.len() { v[i] + (v[i] - lo) } else { 0.5 * (v[i] + v[i + 1]) };
        (lo, hi)
    };
    let (x0, x1) = (cell(xs, 0).0, cell(xs, xs.len() - 1).1);
    let (y0, y1) = (cell(ys, 0).0, cell(ys, ys.len() - 1).1);
    let mut chart = chart(&main, (x0, x1), (y0, y1), f.labels.0, f.labels.1)?;
    for (j, _) in ys.iter().enumerate() {
        for (i, _) in xs.iter().enumerate() {
            let v = z[j][i];
            let (xa, xb) = cell(xs, i);
            let (ya, yb) = cell(ys, j);
            let c = if v.is_finite() {
                color_map((v - z0) / (z1 - z0))
            } else {
                RGBColor(128, 128, 128)
            };
            chart
                .draw_series(std::iter::once(Rectangle::new([(xa, ya), (xb, yb)], c.filled())))
                .map_err(|e| e.to_string())?;
        }
    }
    // The colour bar: its own axis with room for the labels and the quantity's name.
    let mut cb = ChartBuilder::on(&bar)
        .margin(12)
        .margin_left(8)
        .margin_right(60)
        .x_label_area_size(45)
        .y_label_area_size(0)
        .right_y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, z0..z1)
        .map_err(|e| e.to_string())?
        .set_secondary_coord(0.0..1.0, z0..z1);
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .disable_y_axis()
        .draw()
        .map_err(|e| e.to_string())?;
    cb.configure_secondary_axes()
        .y_desc(f.labels.2)
        .y_label_formatter(&|v| tick(*v))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())?;
    let n = 100;
    for k in 0..n {
        let a = z0 + (z1 - z0) * k as f64 / n as f64;
        let b = z0 + (z1 - z0) * (k + 1) as f64 / n as f64;
        cb.draw_series(std::iter::once(Rectangle::new(
            [(0.0, a), (1.0, b)],
            color_map((k as f64 + 0.5) / n as f64).filled(),
        )))
        .map_err(|e| e.to_string())?;
    }
    area.present().map_err(|e| e.to_string())
}

struct HeatFigure<'a> {
    title: &'a str,
    notes: &'a [String],
    labels: (&'a str, &'a str, &'a str),
    xs: &'a [f64],
    ys: &'a [f64],
    z: &'a [Vec<f64>],
    scale: HeatScale,
}

impl Figure for HeatFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_heat(area, self)
    }
}

/// Writes `<stem>.png` and `<stem>.svg` of a heat map `z[j][i]` over `xs[i]`, `ys[j]`.
pub fn heat_map(
    stem: &Path,
    title: &str,
    labels: (&str, &str, &str),
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<f64>],
) -> Result<Vec<PathBuf>, RigError> {
    heat_map_scaled(stem, title, &[], labels, (xs, ys, z), HeatScale::Range)
}

/// [`heat_map`] with note lines and a choice of colour scale.
pub fn heat_map_scaled(
    stem: &Path,
    title: &str,
    notes: &[String],
    labels: (&str, &str, &str),
    (xs, ys, z): (&[f64], &[f64], &[Vec<f64>]),
    scale: HeatScale,
) -> Result<Vec<PathBuf>, RigError> {
    write_png_svg(
        stem,
        (1000, 700 + 20 * notes.len() as u32),
        &HeatFigure { title, notes, labels, xs, ys, z, scale },
    )
}

/// A vertical marker line on a histogram.
#[derive(Debug, Clone)]
pub struct Marker<'a> {
    pub label: &'a str,
    pub x: f64,
    pub color: RGBColor,
    pub style: Style,
}

fn draw_histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    values: &[f64],
    markers: &[Marker],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (x0, x1) = range(finite.iter().copied().chain(markers.iter().map(|m| m.x)));
    // √n bins (at least 3) over the data's own range; markers may lie outside it.
    let bins = ((finite.len() as f64).sqrt().ceil() as usize).max(3);
    let (lo, hi) = range(finite.iter().copied());
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for v in &finite {
        counts[(((v - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.15;
    let area = area.titled(title, ("sans-serif", 22)).map_err(|e| e.to_string())?;
    let mut chart = chart(&area, (x0.min(lo), x1.max(hi)), (0.0, top), x_label, "points")?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let a = lo + width * k as f64;
            Rectangle::new([(a, 0.0), (a + width, c as f64)], PALETTE[0].mix(0.6).filled())
        }))
        .map_err(|e| e.to_string())?
        .label(format!("multibody, {} points", finite.len()))
        .legend(|(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], PALETTE[0].mix(0.6).filled())
        });
    // Bin edges, so neighbouring bars stay apart.
    chart
        .draw_series(counts.iter().enumerate().filter(|(_, c)| **c > 0).map(|(k, &c)| {
            let a = lo + width * k as f64;
            Rectangle::new([(a, 0.0), (a + width, c as f64)], WHITE.stroke_width(2))
        }))
        .map_err(|e| e.to_string())?;
    for m in markers {
        let color = m.color;
        let line = vec![(m.x, 0.0), (m.x, top)];
        let anno = match m.style {
            Style::Dashed => {
                chart.draw_series(DashedLineSeries::new(line, 8, 5, color.stroke_width(2)))
            }
            _ => chart.draw_series(LineSeries::new(line, color.stroke_width(2))),
        }
        .map_err(|e| e.to_string())?;
        if !m.label.is_empty() {
            anno.label(m.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

struct HistogramFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    values: &'a [f64],
    markers: &'a [Marker<'a>],
}

impl Figure for HistogramFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_histogram(area, self.title, self.x_label, self.values, self.markers)
    }
}

/// Writes `<stem>.png` and `<stem>.svg` of a histogram of `values` (√n bins) with vertical
/// marker lines; returns both paths.
pub fn histogram(
    stem: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    markers: &[Marker],
) -> Result<Vec<PathBuf>, RigError> {
    write_png_svg(stem, (1000, 600), &HistogramFigure { title, x_label, values, markers })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The band covers every sample: each bin's pair spans its min and max, bins meet.
    #[test]
    fn band_covers_the_series_and_bins_meet() {
        let pts: Vec<(f64, f64)> =
            (0..10_000).map(|i| (i as f64 * 0.1, (i as f64 * 0.7).sin())).collect();
        let band = min_max_band(&pts, 100).unwrap();
        assert_eq!(band.len(), 200);
        for w in band.chunks_exact(2).collect::<Vec<_>>().windows(2) {
            assert_eq!(w[0][1].0, w[1][0].0, "bins meet");
        }
        let per = 100;
        for (k, b) in band.chunks_exact(2).enumerate() {
            let chunk = &pts[k * per..(k + 1) * per];
            let lo = chunk.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let hi = chunk.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((b[0].1, b[1].1), (lo, hi));
        }
        assert!(min_max_band(&pts[..150], 100).is_none(), "short series stay lines");
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(2000.0), "2000");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(-0.0004), "-4.00e-4");
        assert_eq!(tick(1.5e6), "1.50e6");
    }

    /// The envelope keeps every bin's extremes, in time order, and passes short series through.
    #[test]
    fn envelope_keeps_extremes() {
        let pts: Vec<(f64, f64)> =
            (0..10_000).map(|i| (i as f64, (i as f64 * 0.37).sin())).collect();
        let env = min_max_envelope(&pts, 100);
        assert!(env.len() <= 200);
        assert!(env.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
        let (lo, hi) = env.iter().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        let (tlo, thi) =
            pts.iter().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        assert_eq!((lo, hi), (tlo, thi));
        assert_eq!(min_max_envelope(&pts[..50], 100), pts[..50].to_vec());
    }
}
