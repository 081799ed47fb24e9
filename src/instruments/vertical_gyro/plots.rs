//! The vertical gyro's run plots (PNG and SVG, docs/vertical-gyro.md#plots), the static
//! counterparts of its recording's attitude panel: `<name>-attitude` (indicated against true
//! pitch and roll), `<name>-error` (indicated minus true pitch and roll with the closed forms'
//! points: the turn's four, the acceleration's end, the steady errors over the estimation
//! window) and `<name>-lean` (the spin axis' path seen from above with the apparent vertical's,
//! and the closed-form steady lean), each with the summary's numbers in its header.

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::Resolved;
use crate::instruments::vertical_gyro::samples::{Samples, apparent_lean_level};
use crate::instruments::vertical_gyro::summary::VerticalSummary;
use crate::motion::DeckMotion;
use crate::output::plot::{GREY, PALETTE, Series, Style, min_max_band, xy_chart_with_notes};
use crate::output::table::num;
use nalgebra::Complex;
use std::path::Path;

/// The kinds of plot a run writes (`Part::plots`), `<name>-<kind>.png` and `.svg`.
pub const KINDS: &[&str] = &["attitude", "error", "lean"];

/// Time bins of a long series' min/max band (as the other instruments' plots).
const BINS: usize = 2000;
/// At most this many points of the paths seen from above are drawn (evenly spaced in time).
const PATH_POINTS: usize = 5000;

/// (t, v) points, as a min/max band when long.
fn over_time(t: &[f64], v: &[f64]) -> (Vec<(f64, f64)>, Style) {
    let pts: Vec<(f64, f64)> = t.iter().copied().zip(v.iter().copied()).collect();
    match min_max_band(&pts, BINS) {
        Some(band) => (band, Style::Band),
        None => (pts, Style::Line),
    }
}

fn degrees(v: &[f64]) -> Vec<f64> {
    v.iter().copied().map(deg).collect()
}

/// Writes the three plots of a finished run into `dir`.
pub fn write_plots(
    dir: &Path,
    r: &Resolved,
    motion: &DeckMotion,
    smp: &Samples,
    sum: &VerticalSummary,
) -> Result<(), RigError> {
    let name = &r.name;
    let state = if sum.head.interrupted {
        " — INTERRUPTED, partial"
    } else if sum.head.diverged {
        " — DIVERGED, partial"
    } else {
        ""
    };
    let band = |st: Style| if st == Style::Band { " (min/max band)" } else { "" };
    let (m, a) = (&sum.measured, &sum.analytic.analytic);
    let window = sum
        .head
        .estimation_window_s
        .map(|[a, b]| format!("mean over {a:.0}–{b:.0} s"))
        .unwrap_or_else(|| "no window".into());
    let steady = format!(
        "steady tilt: multibody {}° ({window}) · closed form {}° · erected within {}° after {} s (closed form {} s)",
        num(m.steady_tilt_deg),
        num(a.steady_tilt_deg),
        num(Some(m.erected_within_deg)),
        num(m.erection_time_s),
        num(a.erection_time_s),
    );
    let t = &smp.t_s;

    // Indicated against true pitch and roll.
    let series = [
        (degrees(&smp.indicated_pitch_rad), "indicated pitch", PALETTE[0]),
        (degrees(&smp.true_pitch_rad), "true pitch", PALETTE[1]),
        (degrees(&smp.indicated_roll_rad), "indicated roll", PALETTE[2]),
        (degrees(&smp.true_roll_rad), "true roll", PALETTE[4]),
    ];
    let drawn: Vec<(Vec<(f64, f64)>, Style)> =
        series.iter().map(|(v, _, _)| over_time(t, v)).collect();
    let attitude: Vec<Series> = drawn
        .iter()
        .zip(&series)
        .map(|((pts, st), (_, label, color))| Series {
            label,
            points: pts,
            color: *color,
            style: *st,
        })
        .collect();
    let conventions = format!(
        "pitch bow up, roll starboard down, the deck's in the level frame{}",
        if drawn[0].1 == Style::Band { "; min/max bands of the samples" } else { "" }
    );
    xy_chart_with_notes(
        &dir.join(format!("{name}-attitude")),
        &format!("{name}: vertical gyro, indicated and true pitch and roll{state}"),
        &[steady.clone(), conventions],
        "time (s)",
        "angle (deg)",
        &attitude,
    )?;

    // The errors with the closed forms' points.
    let (pe, pe_style) = over_time(t, &degrees(&smp.pitch_error_rad()));
    let (re, re_style) = over_time(t, &degrees(&smp.roll_error_rad()));
    let [pitch_cf, roll_cf] = sum.analytic.error_points(r.span.settle_s, r.span.duration_s);
    let pe_label = format!("pitch error, multibody{}", band(pe_style));
    let re_label = format!("roll error, multibody{}", band(re_style));
    let mut notes = vec![steady.clone()];
    if let (Some(tm), Some(tf)) = (&m.turn, &sum.analytic.turn) {
        let four = |v: &[Option<f64>; 4]| v.map(num).join(" / ");
        for (what, mb, cf) in [
            ("pitch", &tm.pitch_error_deg, &tf.pitch_error_deg),
            ("roll", &tm.roll_error_deg, &tf.roll_error_deg),
        ] {
            notes.push(format!(
                "turn's {what} error after 90/180/270/360°: multibody {}° · closed form {}°",
                four(mb),
                four(cf)
            ));
        }
    }
    if let (Some(am), Some(af)) = (&m.acceleration, &sum.analytic.acceleration) {
        notes.push(format!(
            "acceleration's end: false nose-up {}° (closed form {}°; the apparent vertical's lean {}°)",
            num(am.pitch_error_deg),
            num(af.pitch_error_deg),
            num(Some(af.apparent_lean_deg)),
        ));
    }
    if let (Some(rm), Some(rf)) = (&m.rolling, &sum.analytic.rolling) {
        notes.push(format!(
            "rolling deck: tilt {}° (closed form {}°{})",
            num(rm.tilt_deg),
            num(rf.tilt_deg),
            rf.reason.as_deref().map(|w| format!(": {w}")).unwrap_or_default(),
        ));
    }
    let markers = |label, points, color| Series { label, points, color, style: Style::Markers };
    let mut error = vec![
        Series { label: &pe_label, points: &pe, color: PALETTE[0], style: pe_style },
        Series { label: &re_label, points: &re, color: PALETTE[1], style: re_style },
    ];
    if !pitch_cf.is_empty() {
        error.push(markers("pitch error, closed form", &pitch_cf, PALETTE[3]));
    }
    if !roll_cf.is_empty() {
        error.push(markers("roll error, closed form", &roll_cf, PALETTE[4]));
    }
    xy_chart_with_notes(
        &dir.join(format!("{name}-error")),
        &format!("{name}: vertical gyro, indicated − true pitch and roll{state}"),
        &notes,
        "time (s)",
        "error (deg)",
        &error,
    )?;

    // The spin axis' path seen from above, with the apparent vertical's.
    let stride = t.len().div_ceil(PATH_POINTS).max(1);
    let picked: Vec<usize> = (0..t.len()).step_by(stride).chain(t.len().checked_sub(1)).collect();
    let spin: Vec<(f64, f64)> =
        picked.iter().map(|&i| (deg(smp.lean_east_rad[i]), deg(smp.lean_north_rad[i]))).collect();
    let apparent: Vec<(f64, f64)> = picked
        .iter()
        .map(|&i| {
            let x = apparent_lean_level(motion, t[i]);
            (deg(x.re), deg(x.im))
        })
        .collect();
    let start: Vec<(f64, f64)> = spin.first().copied().into_iter().collect();
    // The steady lean in the level frame from the heading frame's pitch and roll errors: on a
    // straight course the heading is the scenario's.
    let heading = Complex::from_polar(1.0, crate::base::units::rad(r.deck.heading_deg));
    let settle: Vec<(f64, f64)> = match (a.steady_pitch_error_deg, a.steady_roll_error_deg) {
        (Some(p), Some(q)) => {
            let w = Complex::new(-q, p) * heading.conj();
            vec![(w.re, w.im)]
        }
        _ => Vec::new(),
    };
    let thinned = if stride > 1 { format!(" (every {stride}th sample)") } else { String::new() };
    let spin_label = format!("spin axis, multibody{thinned}");
    let within = m.erected_within_deg;
    let circle: Vec<(f64, f64)> = (0..=72)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 72.0;
            (within * a.cos(), within * a.sin())
        })
        .collect();
    let circle_label = format!("erected: within {}°", num(Some(within)));
    let mut lean = vec![
        Series {
            label: "apparent vertical",
            points: &apparent,
            color: PALETTE[1],
            style: Style::Line,
        },
        Series { label: &spin_label, points: &spin, color: PALETTE[0], style: Style::Line },
        markers("start", &start, PALETTE[2]),
        Series { label: &circle_label, points: &circle, color: GREY, style: Style::Dashed },
    ];
    if !settle.is_empty() {
        lean.push(markers("closed-form steady lean", &settle, PALETTE[3]));
    }
    xy_chart_with_notes(
        &dir.join(format!("{name}-lean")),
        &format!("{name}: the spin axis' lean seen from above{state}"),
        &[steady],
        "East (deg)",
        "North (deg)",
        &lean,
    )?;
    Ok(())
}
