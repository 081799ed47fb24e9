//! The run's two plots, `<name>-azimuth` and `<name>-tilt` (PNG and SVG).

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::{Deck, MotionForm};
use crate::instruments::directional_gyro::physics::observe::Samples;
use crate::instruments::directional_gyro::record::Context;
use crate::instruments::directional_gyro::summary::Summary;
use std::path::Path;

/// `<name>-azimuth.png/.svg` (α − α₀ with the closed-form line ω·t) and `<name>-tilt.png/.svg`,
/// in the spirit of the paper's Fig. 2 and 3, each with the summary's numbers in its header.
/// A long run is drawn as the filled min/max band of 2000 time bins (plain decimation would
/// alias the rolling oscillation).
pub fn write_plots(
    dir: &Path,
    name: &str,
    deck: &Deck,
    samples: &Samples,
    ctx: &Context,
    sum: &Summary,
) -> Result<(), RigError> {
    use crate::output::plot::{PALETTE, Series, Style, min_max_band, xy_chart_with_notes};
    use crate::output::table::num;
    const BINS: usize = 2000;
    let series = |f: &dyn Fn(usize) -> f64| -> (Vec<(f64, f64)>, Style) {
        let pts: Vec<(f64, f64)> = (0..samples.t_s.len()).map(|i| (samples.t_s[i], f(i))).collect();
        match min_max_band(&pts, BINS) {
            Some(band) => (band, Style::Band),
            None => (pts, Style::Line),
        }
    };
    let (drift_ref, tilt_ref, ref_name) = sum.reference();
    let (t_first, t_last) =
        (samples.t_s.first().copied().unwrap_or(0.0), samples.t_s.last().copied().unwrap_or(0.0));
    let (alpha, alpha_style) = series(&|i| deg(samples.alpha_rad[i] - ctx.alpha0_rad));
    // ω·t is a straight line: its two ends draw it exactly; a turn replaces its rate over its span
    // (two more corners). The line is the recording's (the straight run's closed form, the
    // turn's over its span): absent where a closed form does not hold.
    let mut corners = vec![t_first];
    if let Some((t0, t1, _)) = ctx.turn_drift {
        corners.extend([t0, t1].into_iter().filter(|&c| c > t_first && c < t_last));
    }
    corners.push(t_last);
    let line: Vec<(f64, f64)> =
        corners.into_iter().map(|t| (t, deg(ctx.drift_line_rad(t)))).collect();
    let line_holds = line.iter().all(|p| p.1.is_finite());
    let (beta, beta_style) = series(&|i| deg(samples.beta_rad[i]));
    let window = sum
        .head
        .estimation_window_s
        .map(|[a, b]| format!("fitted over {a:.0}–{b:.0} s"))
        .unwrap_or_else(|| "no estimate".into());
    let state = if sum.head.interrupted {
        " — INTERRUPTED, partial"
    } else if sum.head.diverged {
        " — DIVERGED, partial"
    } else {
        ""
    };
    let band_or_line = |st: Style| {
        if st == Style::Band { " (min/max band)" } else { "" }
    };
    let alpha_label = format!("multibody α − α₀{}", band_or_line(alpha_style));
    xy_chart_with_notes(
        &dir.join(format!("{name}-azimuth")),
        &format!("{name}: azimuth of H{state}"),
        &std::iter::once(format!(
            "drift: multibody {} deg/h ({window}) · closed form {} deg/h ({ref_name})",
            num(sum.drift_deg_per_h),
            num(Some(drift_ref))
        ))
        .chain(sum.turn.as_ref().map(|t| {
            format!(
                "in the turn: multibody {} deg/h · closed form {} deg/h (line: at this rate over {:.0}–{:.0} s)",
                num(t.drift_deg_per_h),
                num(t.analytic.drift_deg_per_h),
                t.span_s[0],
                t.span_s[1]
            )
        }))
        .collect::<Vec<_>>(),
        "time (s)",
        "α − α₀ (deg)",
        &[
            Series { label: &alpha_label, points: &alpha, color: PALETTE[0], style: alpha_style },
            Series { label: "closed-form drift ω·t", points: &line, color: PALETTE[3], style: Style::Dashed },
        ][..if line_holds { 2 } else { 1 }],
    )?;
    let beta_label = format!("multibody β{}", band_or_line(beta_style));
    xy_chart_with_notes(
        &dir.join(format!("{name}-tilt")),
        &format!("{name}: tilt of H{state}"),
        &tilt_notes(deck, sum, &window, tilt_ref, ref_name),
        "time (s)",
        "β (deg)",
        &[Series { label: &beta_label, points: &beta, color: PALETTE[0], style: beta_style }],
    )?;
    Ok(())
}

/// The tilt plot's header: the amplitude of what fills the plot. The rolling's amplitude is
/// "at σ" for one harmonic only (several harmonics: the root-sum-square over them; a
/// recorded or irregular sea: √2 × the RMS of β); in an integral mode the Schuler oscillation,
/// which dwarfs it there (0.21° against 1.3e-4° in the paper's case), comes first, on its own
/// line.
fn tilt_notes(
    deck: &Deck,
    sum: &Summary,
    window: &str,
    tilt_ref: f64,
    ref_name: &str,
) -> Vec<String> {
    use crate::output::table::num;
    let what = match (deck.form, deck.single()) {
        (MotionForm::Single, Some(h)) => {
            format!("amplitude at σ = {} rad/s", num(Some(h.frequency_rad_s)))
        }
        (MotionForm::Harmonics, _) => {
            "rolling amplitude (root-sum-square over the harmonics)".to_string()
        }
        _ => "rolling amplitude (√2 × RMS of β)".to_string(),
    };
    let mut notes = vec![format!(
        "{what}: multibody {}° ({window}) · closed form {}° ({ref_name})",
        num(sum.tilt_amplitude_deg),
        num(Some(tilt_ref))
    )];
    // What fills the plot comes first: in an integral mode the Schuler swing.
    if let Some(a) = sum.schuler_tilt_amplitude_deg {
        notes.insert(
            0,
            format!(
                "Schuler oscillation (period {:.1} min): multibody {}° · closed form {}°",
                crate::base::units::schuler_period_s() / 60.0,
                num(Some(a)),
                num(sum.analytic.schuler_tilt_amplitude_deg)
            ),
        );
    }
    notes
}
