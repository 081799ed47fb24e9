//! The numbers of a table for people (`rig run`, `rig compare`, `rig sweep`, `rig runs`):
//! five significant digits, one mark for what does not apply, model minus reference and the
//! relative difference, a timestep in milliseconds.

/// The header of a run's table, its first column `name_width` wide.
pub fn table_header(name_width: usize) -> String {
    let h = ["quantity", "multibody", "resolution", "closed form", "mb − cf", "(mb − cf)/|cf|"];
    format!(
        "{:<name_width$} {:>12} {:>11} {:>12} {:>12} {:>13}\n",
        h[0], h[1], h[2], h[3], h[4], h[5]
    )
}

/// One row of a run's table under [`table_header`] for a measurement without a resolution:
/// [`resolved_row`] with [`NA`] in that column.
pub fn quantity_row(name_width: usize, name: &str, mb: Option<f64>, cf: Option<f64>) -> String {
    resolved_row(name_width, name, mb, None, cf)
}

/// One row of a run's table under [`table_header`]: multibody, its resolution (where the run
/// measures one), closed form, their difference and relative difference — the latter only
/// where both values stand above the resolution ([`pct_resolved`]).
pub fn resolved_row(
    name_width: usize,
    name: &str,
    mb: Option<f64>,
    resolution: Option<f64>,
    cf: Option<f64>,
) -> String {
    let (m, r, c) = (num(mb), num(resolution), num(cf));
    let (d, p) = (diff(mb, cf), pct_resolved(mb, cf, resolution));
    format!("{name:<name_width$} {m:>12} {r:>11} {c:>12} {d:>12} {p:>13}\n")
}

/// [`pct`], or [`NA`] where either value is below the measurement's `resolution` (both then
/// sit at what the run can tell apart from zero, and a percentage of them says nothing).
pub fn pct_resolved(a: Option<f64>, b: Option<f64>, resolution: Option<f64>) -> String {
    match (a, b, resolution) {
        (Some(a), Some(b), Some(r)) if a.abs() <= r || b.abs() <= r => NA.into(),
        _ => pct(a, b),
    }
}

/// The legend of the resolution column, printed under a run table that fills it.
pub const RESOLUTION_LEGEND: &str = "resolution: the measurement's standard error from its fit's residuals (a lower bound; — where the run gives none); (mb − cf)/|cf| is — where either value is below it";

/// The relative rounding of a number the rig computes (a closed form from a few dozen
/// operations, a fit): what is left of a quantity that is zero by construction is below this
/// part of the numbers of its unit it is computed with (a still deck's apparent-vertical
/// error, 5e-15 deg beside a heading error of 1.6 deg, is 3e-15 of it).
pub const ROUNDING: f64 = 1e-12;

/// `v`, or 0 where it is rounding beside `scale`, the largest of the numbers of its unit it is
/// computed with or added to ([`ROUNDING`]): a value zero by construction prints as 0.
pub fn at_resolution(v: f64, scale: f64) -> f64 {
    if v.abs() <= ROUNDING * scale.abs() { 0.0 } else { v }
}

/// The one mark of a table cell that does not apply (a quantity the run or model cannot give).
pub const NA: &str = "—";

/// A number for a table: 5 significant digits, in scientific notation when its magnitude is
/// below 1e-3 or at least 1e5 (fixed digits would print a small value as 0.00000); [`NA`]
/// when absent or not finite.
pub fn num(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) if x.is_finite() && (x.abs() < 1e-3 || x.abs() >= 1e5) => format!("{x:.4e}"),
        Some(x) if x.is_finite() => {
            let digits = (4 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
            format!("{x:.digits$}")
        }
        _ => NA.into(),
    }
}

/// A timestep for people: milliseconds to 4 significant digits without trailing zeros, and the
/// fraction `1/N s` when the step is one (`3.846 ms (1/260 s)`, `2 ms`).
pub fn timestep_text(dt_s: f64) -> String {
    let ms = format!("{:.4}", dt_s * 1e3);
    let ms = ms.trim_end_matches('0').trim_end_matches('.');
    let per_s = 1.0 / dt_s;
    let whole = per_s.round();
    if whole >= 2.0
        && (per_s - whole).abs() < 1e-9 * per_s
        && (dt_s * 1e3 * 1e4).fract().abs() > 1e-6
    {
        format!("{ms} ms (1/{whole} s)")
    } else {
        format!("{ms} ms")
    }
}

/// Difference `a − b` (model minus reference), [`NA`] when either is missing.
pub fn diff(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) => num(Some(a - b)),
        _ => NA.into(),
    }
}

/// Relative difference `(a − b)/|b|` in percent: negative when `a` is below `b` whatever the
/// sign of `b`. [`NA`] when `|b|` is below 1% of `|a|` or zero: a percentage of a near-zero
/// reference says nothing (read the difference column instead).
pub fn pct(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 && b.abs() >= 0.01 * a.abs() => {
            format!("{:+.1}%", 100.0 * (a - b) / b.abs())
        }
        _ => NA.into(),
    }
}

/// The legend of the difference columns, printed under every table that has them.
pub const DIFF_LEGEND: &str =
    "mb − cf: multibody minus closed form, same unit; (mb − cf)/|cf| < 0: multibody below it";

#[cfg(test)]
mod tests {
    use super::*;

    /// Timesteps read as milliseconds, with the fraction when the decimal is rounded.
    #[test]
    fn timesteps_for_people() {
        assert_eq!(timestep_text(0.002), "2 ms");
        assert_eq!(timestep_text(0.0025), "2.5 ms");
        assert_eq!(timestep_text(1.0 / 260.0), "3.8462 ms (1/260 s)");
        assert_eq!(timestep_text(1.0 / 300.0), "3.3333 ms (1/300 s)");
    }

    /// Small and large magnitudes go to scientific notation, others keep 5 significant digits;
    /// absent and non-finite values are the one not-applicable mark.
    #[test]
    fn numbers_are_formatted_for_tables() {
        assert_eq!(num(Some(-5.21502)), "-5.2150");
        assert_eq!(num(Some(0.058371)), "0.058371");
        assert_eq!(num(Some(0.00013)), "1.3000e-4");
        assert_eq!(num(Some(123456.0)), "1.2346e5");
        assert_eq!(num(Some(0.0)), "0");
        assert_eq!(num(None), NA);
        assert_eq!(num(Some(f64::NAN)), NA);
    }

    /// The relative difference is negative when the model is below the reference, also for a
    /// negative reference; a near-zero reference gives the not-applicable mark.
    #[test]
    fn relative_difference_sign_follows_model_minus_reference() {
        assert_eq!(pct(Some(-5.3), Some(-5.0)), "-6.0%");
        assert_eq!(pct(Some(-4.7), Some(-5.0)), "+6.0%");
        assert_eq!(pct(Some(1.0), Some(0.001)), NA);
        assert_eq!(diff(Some(1.5), Some(1.0)), "0.50000");
        assert_eq!(diff(None, Some(1.0)), NA);
    }

    /// Rounding beside its scale is 0; a small number that is no rounding is kept.
    #[test]
    fn rounding_prints_as_zero() {
        assert_eq!(num(Some(at_resolution(5.168e-15, 1.57))), "0");
        assert_eq!(at_resolution(-2.0e-18, 0.5), 0.0);
        assert_eq!(at_resolution(3.0e-9, 1.57), 3.0e-9);
    }

    /// A relative difference is printed only where both values stand above the resolution: two
    /// numbers at it (or one) give the not-applicable mark, as does a missing value.
    #[test]
    fn relative_difference_needs_values_above_the_resolution() {
        assert_eq!(pct_resolved(Some(1.9e-5), Some(-5.1e-5), Some(2.0e-5)), NA);
        assert_eq!(pct_resolved(Some(0.2137), Some(0.2129), Some(1e-4)), "+0.4%");
        assert_eq!(pct_resolved(Some(0.2137), Some(0.2129), None), "+0.4%");
        assert_eq!(pct_resolved(None, Some(0.2129), Some(1e-4)), NA);
    }
}
