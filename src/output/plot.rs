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
pub const PALETTE: [RGBColor; 5] =
    [RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44), RGBColor(214, 39, 40), RGBColor(148, 103, 189)];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    Markers,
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

/// A titled cartesian chart with labelled axes over [x0, x1] × [y0, y1].
fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    x_label: &str,
    y_label: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(chart)
}

fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = chart(area, title, (x0, x1), (y0, y1), x_label, y_label)?;
    for s in series {
        let color = s.color;
        let finite: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        let anno = match s.style {
            Style::Line => chart
                .draw_series(LineSeries::new(finite, color.stroke_width(2)))
                .map_err(|e| e.to_string())?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(finite, 8, 5, color.stroke_width(2)))
                .map_err(|e| e.to_string())?,
            Style::Markers => chart
                .draw_series(finite.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                .map_err(|e| e.to_string())?,
        };
        anno.label(s.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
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

/// A figure that can be drawn on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Writes `<stem>.png` and `<stem>.svg` of a figure; returns both paths.
fn write_png_svg(stem: &Path, size: (u32, u32), fig: &impl Figure) -> Result<Vec<PathBuf>, RigError> {
    register_font();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    fig.draw(&BitMapBackend::new(&png, size).into_drawing_area()).map_err(|e| err(&png, e))?;
    fig.draw(&SVGBackend::new(&svg, size).into_drawing_area()).map_err(|e| err(&svg, e))?;
    Ok(vec![png, svg])
}

struct XyFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series<'a>],
}

impl Figure for XyFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_xy(area, self.title, self.x_label, self.y_label, self.series)
    }
}

/// Writes `<stem>.png` and `<stem>.svg` of an x–y chart; returns both paths.
pub fn xy_chart(stem: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<Vec<PathBuf>, RigError> {
    write_png_svg(stem, (1000, 600), &XyFigure { title, x_label, y_label, series })
}

fn color_map(v: f64) -> RGBColor {
    // Blue (low) → white → red (high), v in [0, 1].
    let v = v.clamp(0.0, 1.0);
    let (a, b) = if v < 0.5 { ((59.0, 76.0, 192.0), (245.0, 245.0, 245.0)) } else { ((245.0, 245.0, 245.0), (180.0, 4.0, 38.0)) };
    let f = if v < 0.5 { v * 2.0 } else { (v - 0.5) * 2.0 };
    let lerp = |x: f64, y: f64| (x + (y - x) * f) as u8;
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

fn draw_heat<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    labels: (&str, &str, &str),
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<f64>],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (main, bar) = area.split_horizontally(880);
    let (z0, z1) = range(z.iter().flatten().copied());
    let cell = |v: &[f64], i: usize| {
        let lo = if i == 0 { v[0] - 0.5 * (v.get(1).unwrap_or(&(v[0] + 1.0)) - v[0]) } else { 0.5 * (v[i - 1] + v[i]) };
        let hi = if i + 1 == v.len() { v[i] + (v[i] - lo) } else { 0.5 * (v[i] + v[i + 1]) };
        (lo, hi)
    };
    let (x0, x1) = (cell(xs, 0).0, cell(xs, xs.len() - 1).1);
    let (y0, y1) = (cell(ys, 0).0, cell(ys, ys.len() - 1).1);
    let mut chart = chart(&main, title, (x0, x1), (y0, y1), labels.0, labels.1)?;
    for (j, _) in ys.iter().enumerate() {
        for (i, _) in xs.iter().enumerate() {
            let v = z[j][i];
            let (xa, xb) = cell(xs, i);
            let (ya, yb) = cell(ys, j);
            let c = if v.is_finite() { color_map((v - z0) / (z1 - z0)) } else { RGBColor(128, 128, 128) };
            chart.draw_series(std::iter::once(Rectangle::new([(xa, ya), (xb, yb)], c.filled()))).map_err(|e| e.to_string())?;
        }
    }
    let mut cb = ChartBuilder::on(&bar)
        .margin(12)
        .margin_top(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, z0..z1)
        .map_err(|e| e.to_string())?;
    cb.configure_mesh().disable_x_mesh().disable_x_axis().y_desc(labels.2).label_style(("sans-serif", 12)).draw().map_err(|e| e.to_string())?;
    let n = 100;
    for k in 0..n {
        let a = z0 + (z1 - z0) * k as f64 / n as f64;
        let b = z0 + (z1 - z0) * (k + 1) as f64 / n as f64;
        cb.draw_series(std::iter::once(Rectangle::new([(0.0, a), (1.0, b)], color_map(k as f64 / n as f64).filled())))
            .map_err(|e| e.to_string())?;
    }
    area.present().map_err(|e| e.to_string())
}

struct HeatFigure<'a> {
    title: &'a str,
    labels: (&'a str, &'a str, &'a str),
    xs: &'a [f64],
    ys: &'a [f64],
    z: &'a [Vec<f64>],
}

impl Figure for HeatFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_heat(area, self.title, self.labels, self.xs, self.ys, self.z)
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
    write_png_svg(stem, (1000, 700), &HeatFigure { title, labels, xs, ys, z })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The envelope keeps every bin's extremes, in time order, and passes short series through.
    #[test]
    fn envelope_keeps_extremes() {
        let pts: Vec<(f64, f64)> = (0..10_000).map(|i| (i as f64, (i as f64 * 0.37).sin())).collect();
        let env = min_max_envelope(&pts, 100);
        assert!(env.len() <= 200);
        assert!(env.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
        let (lo, hi) = env.iter().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        let (tlo, thi) = pts.iter().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        assert_eq!((lo, hi), (tlo, thi));
        assert_eq!(min_max_envelope(&pts[..50], 100), pts[..50].to_vec());
    }
}
