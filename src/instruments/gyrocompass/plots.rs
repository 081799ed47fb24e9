//! The gyro-compass run's plots (PNG and SVG), its counterparts of the gyro's azimuth and
//! tilt plots (`output::run_plots`): `<name>-heading-error` (the heading error with the
//! closed-form settle point), `<name>-tilt` (the spin axis' tilt with the closed-form settle
//! tilt) and `<name>-spiral` (tilt against azimuth, the settle spiral, with the closed-form
//! settle point of the estimation window), each with the summary's numbers in its header.

use crate::base::error::RigError;
use crate::instruments::gyrocompass::summary::CompassSummary;
use crate::output::plot::{PALETTE, Series, Style, min_max_band, xy_chart_with_notes};
use crate::output::table::num;
use std::path::Path;

/// Time bins of a long series' min/max band (as the gyro's plots).
const BINS: usize = 2000;
/// At most this many points of the spiral are drawn (evenly spaced in time).
const SPIRAL_POINTS: usize = 5000;

/// The run's series (deg), one value per sample time `t_s` (s); the closed forms NaN where
/// they do not hold.
pub struct CompassSeries<'a> {
    pub t_s: &'a [f64],
    pub azimuth_deg: &'a [f64],
    pub tilt_deg: &'a [f64],
    pub heading_error_deg: &'a [f64],
    pub settle_heading_error_deg: &'a [f64],
    pub settle_tilt_deg: &'a [f64],
}

/// (t, v) points, as a min/max band when long; the closed-form line only where it holds.
fn over_time(t: &[f64], v: &[f64]) -> (Vec<(f64, f64)>, Style) {
    let pts: Vec<(f64, f64)> = t.iter().copied().zip(v.iter().copied()).collect();
    match min_max_band(&pts, BINS) {
        Some(band) => (band, Style::Band),
        None => (pts, Style::Line),
    }
}

/// The runs of finite values of (t, v): a closed form's line, with gaps where it does not
/// hold (none is drawn across them).
fn segments(t: &[f64], v: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for (&t, &v) in t.iter().zip(v) {
        match (v.is_finite(), open) {
            (true, true) => out.last_mut().expect("open run").push((t, v)),
            (true, false) => out.push(vec![(t, v)]),
            (false, _) => {}
        }
        open = v.is_finite();
    }
    out
}

/// A multibody series and a closed form's segments (the legend names the first one).
fn with_line<'a>(
    first: Series<'a>,
    label: &'a str,
    line: &'a [Vec<(f64, f64)>],
) -> Vec<Series<'a>> {
    let seg = |(i, points): (usize, &'a Vec<(f64, f64)>)| Series {
        label: if i == 0 { label } else { "" },
        points,
        color: PALETTE[3],
        style: Style::Dashed,
    };
    std::iter::once(first).chain(line.iter().enumerate().map(seg)).collect()
}

/// Writes the three plots into `dir`.
pub fn write_compass_plots(
    dir: &Path,
    name: &str,
    s: &CompassSeries,
    sum: &CompassSummary,
) -> Result<(), RigError> {
    let (m, a) = (Some(&sum.measured), Some(&sum.analytic));
    let state = if sum.head.interrupted {
        " — INTERRUPTED, partial"
    } else if sum.head.diverged {
        " — DIVERGED, partial"
    } else {
        ""
    };
    let window = sum
        .head
        .estimation_window_s
        .map(|[a, b]| format!("mean over {a:.0}–{b:.0} s"))
        .unwrap_or_else(|| "no window".into());
    let band = |st: Style| if st == Style::Band { " (min/max band)" } else { "" };

    let (he, he_style) = over_time(s.t_s, s.heading_error_deg);
    let he_line = segments(s.t_s, s.settle_heading_error_deg);
    let he_label = format!("multibody: indication − true heading{}", band(he_style));
    let mut notes = vec![
        format!(
            "heading error: multibody {}° ({window}) · closed form {}°",
            num(m.and_then(|m| m.heading_error_deg)),
            num(a.map(|a| a.heading_error_deg)),
        ),
        format!(
            "closed form = speed {}° + damping {}° + apparent vertical {}° + rolling {}° (errors)",
            num(a.map(|a| a.speed_error_deg)),
            num(a.map(|a| a.damping_error_deg)),
            num(a.map(|a| a.vertical_error_deg)),
            num(a.and_then(|a| a.rolling_error_deg)),
        ),
    ];
    notes.push(format!(
        "fitted swing: period {} s (closed form {} s), damping ratio {} ({}), settle point {}°",
        num(m.and_then(|m| m.period_s)),
        num(a.map(|a| a.period_s)),
        num(m.and_then(|m| m.damping_ratio)),
        num(a.map(|a| a.damping_ratio)),
        num(m.and_then(|m| m.settle_heading_error_deg)),
    ));
    let closed_form = "closed-form settle point (steady course and speed; none while manoeuvring)";
    xy_chart_with_notes(
        &dir.join(format!("{name}-heading-error")),
        &format!("{name}: gyro-compass heading error{state}"),
        &notes,
        "time (s)",
        "heading error (deg)",
        &with_line(
            Series { label: &he_label, points: &he, color: PALETTE[0], style: he_style },
            closed_form,
            &he_line,
        ),
    )?;

    let (tilt, tilt_style) = over_time(s.t_s, s.tilt_deg);
    let tilt_line = segments(s.t_s, s.settle_tilt_deg);
    let tilt_label = format!("multibody θ{}", band(tilt_style));
    xy_chart_with_notes(
        &dir.join(format!("{name}-tilt")),
        &format!("{name}: tilt of the spin axis (North end up){state}"),
        &[format!(
            "settle tilt: multibody {}° ({window}) · closed form {}°",
            num(m.and_then(|m| m.settle_tilt_deg)),
            num(a.map(|a| a.settle_tilt_deg)),
        )],
        "time (s)",
        "θ (deg)",
        &with_line(
            Series { label: &tilt_label, points: &tilt, color: PALETTE[1], style: tilt_style },
            "closed-form settle tilt θ_s",
            &tilt_line,
        ),
    )?;

    let stride = s.t_s.len().div_ceil(SPIRAL_POINTS).max(1);
    let path: Vec<(f64, f64)> = (0..s.t_s.len())
        .step_by(stride)
        .chain(s.t_s.len().checked_sub(1))
        .map(|i| (s.azimuth_deg[i], s.tilt_deg[i]))
        .collect();
    let release: Vec<(f64, f64)> = path.first().copied().into_iter().collect();
    // The summary's closed form (at the window's middle), absent where it does not hold.
    let settle: Vec<(f64, f64)> = a
        .map(|a| (-a.heading_error_deg, a.settle_tilt_deg))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .into_iter()
        .collect();
    let thinned = if stride > 1 { format!(" (every {stride}th sample)") } else { String::new() };
    let path_label = format!("multibody spin axis{thinned}");
    xy_chart_with_notes(
        &dir.join(format!("{name}-spiral")),
        &format!("{name}: settle spiral of the spin axis{state}"),
        &[format!(
            "settle point: closed form α_s = {}°, θ_s = {}° · multibody (window mean) α = {}°, θ = {}°",
            num(settle.first().map(|p| p.0)),
            num(settle.first().map(|p| p.1)),
            num(m.and_then(|m| m.heading_error_deg).map(|h| -h)),
            num(m.and_then(|m| m.settle_tilt_deg)),
        )],
        "azimuth α, East of North (deg)",
        "tilt θ, North end up (deg)",
        &[
            Series { label: &path_label, points: &path, color: PALETTE[0], style: Style::Line },
            Series { label: "release", points: &release, color: PALETTE[2], style: Style::Markers },
            Series {
                label: "closed-form settle point",
                points: &settle,
                color: PALETTE[3],
                style: Style::Markers,
            },
        ][..if settle.is_empty() { 2 } else { 3 }],
    )?;
    Ok(())
}
