//! The run summary (docs/cli.md#summary-json): JSON for machines, a table for people.

use serde::Serialize;

pub use crate::output::compass_summary::{CompassMeasured, CompassModel};
pub use crate::theory::closed_forms::{AnalyticSummary, TurnAnalytic};
pub use crate::theory::compass::CompassAnalytic;
pub use crate::theory::gimbal_forms::GimbalForms;

/// Instrument parameters as simulated.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelSummary {
    pub h_n_m_s: f64,
    pub rotor_speed_rad_s: f64,
    pub nutation_rad_s: f64,
    pub nutation_dt: f64,
    pub pendulum_freq_rad_s: f64,
    pub pendulum_damping_ratio: f64,
    pub outer_damping_n_m_s_rad: f64,
    pub inner_damping_n_m_s_rad: f64,
}

/// What was run and by what: enough to tell two results apart and to run one again.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct Provenance {
    /// The rig's version (Cargo.toml).
    pub rig_version: String,
    /// MuJoCo's version, as the linked library reports it.
    pub mujoco_version: String,
    /// `git rev-parse HEAD` of the source at build time (the commit; changes not yet
    /// committed are not marked), null when built outside a git checkout.
    pub source_revision: Option<String>,
    /// The scenario file, or the built-in scenario, as given on the command line.
    pub origin: Option<String>,
    /// The `--set KEY=VALUE` overrides (and `--record-hz`) as typed, in order.
    pub overrides: Vec<String>,
    /// FNV-1a 64-bit hash (hex) of the resolved scenario's TOML: equal hashes, same run.
    pub scenario_hash: String,
    /// The resolved scenario: every key, after overrides and defaults.
    pub scenario: serde_json::Value,
    /// Who computed the correction torques when that was not the rig: an outside controller
    /// (`rig serve`'s client, an FMU's master), as the law describes it. Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
}

pub use crate::base::hash::fnv1a64;

/// Summary of one run. Fields may be added, none removed or renamed: scripts depend on them.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    pub scenario: String,
    pub mode: String,
    pub sensor: String,
    pub sim_time_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub timestep_s: f64,
    pub drift_deg_per_h: Option<f64>,
    /// Standard error of the fitted drift (deg/h): from the fit's residuals, a lower bound
    /// since they are correlated from sample to sample (docs/cli.md#summary-json).
    pub drift_std_error_deg_per_h: Option<f64>,
    pub tilt_amplitude_deg: Option<f64>,
    /// Standard error of `tilt_amplitude_deg` from the fit's residuals (deg), where it is a
    /// fitted amplitude: the resolution the run table prints beside it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_amplitude_std_error_deg: Option<f64>,
    pub azimuth_swing_deg: Option<f64>,
    pub tilt_mean_deg: Option<f64>,
    /// The resolution of `tilt_mean_deg` (deg): the RMS of β's fit residuals over √n.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_mean_std_error_deg: Option<f64>,
    /// Slope of β over the estimation window (deg/h), rolling harmonics fitted alongside.
    pub tilt_rate_deg_per_h: Option<f64>,
    /// Gimbal (Cardan) error e = outer-gimbal heading minus the heading a level instrument
    /// with the same H shows: mean and half peak-to-peak over the estimation window (deg).
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
    /// Amplitude of β's Schuler-period oscillation (deg), integral modes over ≥ 1 period.
    pub schuler_tilt_amplitude_deg: Option<f64>,
    /// Its standard error from the fit's residuals (deg).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub schuler_tilt_amplitude_std_error_deg: Option<f64>,
    /// Drift with the latitude-compensation torque's precession removed (deg/h): what the
    /// instrument would show without compensation. Equal to the drift when it is off.
    pub drift_without_compensation_deg_per_h: Option<f64>,
    /// Velocity estimate minus true North speed at the end (m/s), integral modes.
    pub velocity_error_m_s: Option<f64>,
    pub velocity_estimate_m_s: Option<f64>,
    /// True North speed at the end of the run (m/s).
    pub true_speed_m_s: f64,
    /// Largest |desired − actual| deck hinge angle at observation times (rad).
    pub deck_tracking_error_rad: f64,
    /// Largest |desired − actual| deck slide position at observation times (m).
    pub deck_tracking_error_m: f64,
    pub estimation_window_s: Option<[f64; 2]>,
    pub analytic: AnalyticSummary,
    pub model: ModelSummary,
    pub diverged: bool,
    pub diverged_at_s: Option<f64>,
    pub divergence_reason: Option<String>,
    pub interrupted: bool,
    /// The run was ended by its correction law (an outside controller disconnected, sent a
    /// malformed frame or did not answer in time): when and why. Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by_controller: Option<String>,
    /// An outside controller's own report (docs/lockstep.md#the-summary): periods exchanged,
    /// late answers, lateness. Absent for the rig's own laws.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller: Option<serde_json::Value>,
    pub recording: Option<String>,
    /// Warnings about the run (MuJoCo's own among them), oldest first; empty when all is well.
    pub warnings: Vec<String>,
    /// The vehicle's turn, when its profile turns (docs/cli.md#summary-json).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn: Option<TurnSummary>,
    /// What was run (docs/cli.md#summary-json).
    pub provenance: Provenance,
    /// A gyro-compass run's own fields, at the top level (docs/gyrocompass.md#summary);
    /// absent for the directional gyro.
    #[serde(flatten)]
    pub compass: Option<Box<CompassMeasured>>,
}

/// The longest turn of the vehicle profile: multibody fits over its steady part (whole turns
/// after the ramp and five loop time constants) next to the closed forms of the steady turn
/// (docs/physics.md#turns).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TurnSummary {
    /// Index of the segment in `vehicle.profile`.
    pub segment: usize,
    /// The segment from its start to the next one's (or the run's end) (s).
    pub span_s: [f64; 2],
    pub turn_rate_deg_s: f64,
    /// Speed at the middle of the window (m/s).
    pub speed_m_s: f64,
    /// The deck's bank from the turn (deg): atan(V·ψ̇/g) when coordinated, 0 when flat.
    pub bank_deg: f64,
    /// The apparent vertical's lean V·ψ̇/g towards the turn's centre (deg).
    pub deflection_deg: f64,
    /// The fitted window (s); `null` when less than one whole turn is steady.
    pub window_s: Option<[f64; 2]>,
    /// Multibody: α's slope, β's amplitude at the turn's frequency, the gimbal error's mean
    /// and half peak-to-peak, over the window.
    pub drift_deg_per_h: Option<f64>,
    pub tilt_amplitude_deg: Option<f64>,
    /// Multibody: β's mean over the window (the fitted line at the window's middle) (deg).
    pub tilt_mean_deg: Option<f64>,
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
    /// Multibody: the change of the heading ψ and of H's azimuth α over the whole segment,
    /// entry and exit included (deg): α's change is what the turn leaves on the instrument.
    pub heading_change_deg: Option<f64>,
    pub azimuth_change_deg: Option<f64>,
    pub analytic: TurnAnalytic,
}

impl Summary {
    /// The table's second line: simulated time, steps, timestep, wall time and the speed-up.
    fn timing_line(&self) -> String {
        format!(
            "simulated {:.1} s in {} steps of {}, wall {:.2} s ({:.0}× real time)\n",
            self.sim_time_s,
            self.steps,
            timestep_text(self.timestep_s),
            self.wall_time_s,
            self.sim_time_s / self.wall_time_s.max(1e-9)
        )
    }

    /// A gyro-compass run's table: its measured fields next to their closed forms.
    fn compass_table(&self, c: &CompassMeasured, a: &CompassAnalytic) -> String {
        let mut s = format!("scenario  {}  (instrument gyrocompass)\n", self.scenario);
        s += &self.timing_line();
        let row =
            |name: &str, mb: Option<f64>, cf: Option<f64>| quantity_row(28, name, mb, None, cf);
        s += &table_header(28);
        s += &row("heading error (deg)", c.heading_error_deg, Some(a.heading_error_deg));
        s +=
            &row("settle point error (deg)", c.settle_heading_error_deg, Some(a.heading_error_deg));
        s += &row("  speed error (deg)", None, Some(a.speed_error_deg));
        s += &row("  damping error (deg)", None, Some(a.damping_error_deg));
        s += &row("  app. vertical error (deg)", None, Some(a.vertical_error_deg));
        s += &row("  rolling error (deg)", None, a.rolling_error_deg);
        s += &row("period (s)", c.period_s, Some(a.period_s));
        s += &row("undamped period (s)", None, Some(a.undamped_period_s));
        s += &row("damping ratio", c.damping_ratio, Some(a.damping_ratio));
        s += &row("swing ratio", c.swing_ratio, Some(a.swing_ratio));
        let settle = format!("settling to {}° (s)", c.settle_within_deg);
        s += &row(&settle, c.settling_time_s, a.settling_time_s);
        s += &row("settle tilt (deg)", c.settle_tilt_deg, Some(a.settle_tilt_deg));
        s += &manoeuvre_rows(c.manoeuvre.as_ref(), a.manoeuvre.as_ref());
        for w in &self.warnings {
            s += &format!("warning: {w}\n");
        }
        s
    }
}

/// A compass run's rows for its manoeuvre (docs/gyrocompass.md#after-a-manoeuvre): none
/// without one.
fn manoeuvre_rows(
    m: Option<&crate::output::compass_summary::ManoeuvreMeasured>,
    a: Option<&crate::theory::compass_manoeuvre::ManoeuvreForms>,
) -> String {
    let Some(m) = m else { return String::new() };
    let row = |name: &str, mb: Option<f64>, cf: Option<f64>| quantity_row(28, name, mb, None, cf);
    let f = |g: fn(&crate::theory::compass_manoeuvre::ManoeuvreForms) -> f64| a.map(g);
    let mut s = format!("manoeuvre {} – {} s\n", m.start_s, m.end_s);
    s += &row("  deflection (deg)", m.deflection_deg, f(|a| a.deflection_deg));
    s += &row("    short form (deg)", None, f(|a| a.ballistic_deflection_deg));
    s += &row("  settle point move (deg)", None, f(|a| a.settle_change_deg));
    s += &row("  offset at the end (deg)", m.residual_deg, f(|a| a.residual_deg));
    s += &row("  largest offset after (deg)", m.max_departure_deg, f(|a| a.max_departure_deg));
    s += &row("  swing envelope (deg)", m.swing_amplitude_deg, f(|a| a.swing_amplitude_deg));
    s += &row("  first extreme (deg)", m.first_extreme_deg, f(|a| a.first_extreme_deg));
    s += &row("  first extreme after (s)", m.first_extreme_after_s, f(|a| a.first_extreme_after_s));
    s
}

/// The header of a run's table, its first column `name_width` wide.
fn table_header(name_width: usize) -> String {
    let h = ["quantity", "multibody", "resolution", "closed form", "mb − cf", "(mb − cf)/|cf|"];
    format!(
        "{:<name_width$} {:>12} {:>11} {:>12} {:>12} {:>13}\n",
        h[0], h[1], h[2], h[3], h[4], h[5]
    )
}

/// One row of a run's table under [`table_header`]: multibody, its resolution (where the run
/// measures one), closed form, their difference and relative difference — the latter only
/// where both values stand above the resolution ([`pct_resolved`]).
fn quantity_row(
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

/// The legend of the resolution column, printed under every run table.
pub const RESOLUTION_LEGEND: &str = "resolution: the measurement's standard error from its fit's residuals (a lower bound; — where the run gives none); (mb − cf)/|cf| is — where either value is below it";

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

impl Summary {
    /// The closed-form reference a run is compared with: with the pendulum's lag for a
    /// pendulum-sensor run (the drift and the tilt amplitude), else the ideal-sensor closed form.
    pub fn reference(&self) -> (f64, f64, &'static str) {
        self.analytic.reference()
    }

    /// The human-readable table printed by `rig run`.
    pub fn table(&self) -> String {
        if let (Some(c), Some(a)) = (&self.compass, &self.analytic.compass) {
            return self.compass_table(c, a);
        }
        let mut s = String::new();
        let (drift_ref, tilt_ref, ref_name) = self.reference();
        // The forms with the gimbals' dynamics where they apply (one harmonic, straight course),
        // else the paper's loop with the free gyro's rectification.
        let g = self.analytic.gimbals.as_ref();
        let with_g =
            |f: fn(&GimbalForms) -> Option<f64>, otherwise: Option<f64>| g.map_or(otherwise, f);
        s +=
            &format!("scenario  {}  (mode {}, sensor {})\n", self.scenario, self.mode, self.sensor);
        s += &self.timing_line();
        let row = |name: &str, mb: Option<f64>, res: Option<f64>, cf: Option<f64>| {
            quantity_row(26, name, mb, res, cf)
        };
        s += &table_header(26);
        s += &row(
            "drift (deg/h)",
            self.drift_deg_per_h,
            self.drift_std_error_deg_per_h,
            with_g(|g| Some(g.drift_deg_per_h), Some(drift_ref)),
        );
        s += &row(
            "tilt amplitude (deg)",
            self.tilt_amplitude_deg,
            self.tilt_amplitude_std_error_deg,
            with_g(|g| Some(g.tilt_amplitude_deg), Some(tilt_ref)),
        );
        s += &row("azimuth swing (deg)", self.azimuth_swing_deg, None, None);
        // The free gyro's tilt rate is the closed form of an uncorrected loop; a corrected one
        // holds a mean tilt instead (its closed form null where it does not hold).
        let corrected =
            self.provenance.scenario.pointer("/correction/mode").and_then(|m| m.as_str())
                != Some("none");
        let tilt_mean = with_g(|g| g.tilt_mean_deg, self.analytic.tilt_mean_deg);
        let mean_res = self.tilt_mean_std_error_deg;
        match tilt_mean {
            Some(a) => s += &row("tilt mean (deg)", self.tilt_mean_deg, mean_res, Some(a)),
            None if corrected => s += &row("tilt mean (deg)", self.tilt_mean_deg, mean_res, None),
            None => {
                s += &row(
                    "tilt rate (deg/h)",
                    self.tilt_rate_deg_per_h,
                    None,
                    with_g(
                        |g| Some(g.tilt_rate_deg_per_h),
                        Some(self.analytic.tilt_rate_deg_per_h),
                    ),
                )
            }
        }
        if self.schuler_tilt_amplitude_deg.is_some() {
            s += &row(
                "Schuler tilt ampl. (deg)",
                self.schuler_tilt_amplitude_deg,
                self.schuler_tilt_amplitude_std_error_deg,
                with_g(|g| g.schuler_tilt_amplitude_deg, self.analytic.schuler_tilt_amplitude_deg),
            );
        }
        if self.gimbal_error_amplitude_deg.is_some_and(|g| g > 0.0) {
            let finite = |v: f64| Some(v).filter(|v| v.is_finite());
            s += &row(
                "gimbal error mean (deg)",
                self.gimbal_error_mean_deg,
                None,
                with_g(
                    |g| Some(g.gimbal_error_mean_deg),
                    finite(self.analytic.gimbal_error_mean_deg),
                ),
            );
            s += &row(
                "gimbal error ampl. (deg)",
                self.gimbal_error_amplitude_deg,
                None,
                with_g(
                    |g| Some(g.gimbal_error_amplitude_deg),
                    finite(self.analytic.gimbal_error_amplitude_deg),
                ),
            );
        }
        if let Some(v) = self.velocity_estimate_m_s {
            s += &row(
                "velocity V̂_N (m/s)",
                Some(v),
                None,
                with_g(|g| g.velocity_estimate_m_s, self.analytic.velocity_estimate_m_s),
            );
            s += &format!("{:<26} {:>12}\n", "true V_N (m/s)", num(Some(self.true_speed_m_s)));
        }
        if let Some(t) = &self.turn {
            s += &format!(
                "turn: vehicle.profile[{}], {} deg/s at {} m/s, bank {}°, fitted {}\n",
                t.segment,
                num(Some(t.turn_rate_deg_s)),
                num(Some(t.speed_m_s)),
                num(Some(t.bank_deg)),
                t.window_s.map_or(format!("{NA} (less than one steady turn)"), |[a, b]| format!(
                    "over {a:.0}–{b:.0} s"
                ))
            );
            let a = &t.analytic;
            s += &row("turn drift (deg/h)", t.drift_deg_per_h, None, a.drift_deg_per_h);
            s += &row("turn tilt ampl. (deg)", t.tilt_amplitude_deg, None, a.tilt_amplitude_deg);
            s += &row(
                "turn tilt mean (deg)",
                t.tilt_mean_deg,
                None,
                a.tilt_mean_deg.filter(|v| v.is_finite()),
            );
            s += &row(
                "turn gimbal err. mean",
                t.gimbal_error_mean_deg,
                None,
                a.gimbal_error_mean_deg,
            );
            s += &row(
                "turn gimbal err. ampl.",
                t.gimbal_error_amplitude_deg,
                None,
                a.gimbal_error_amplitude_deg,
            );
            s += &row("turn: α change (deg)", t.azimuth_change_deg, None, None);
        }
        let reference = match g {
            Some(_) => format!("with the gimbals' dynamics (analytic.gimbals), {ref_name}"),
            None => ref_name.to_string(),
        };
        s += &format!(
            "reference: closed form, {reference}\n{DIFF_LEGEND}; {NA}: not applicable\n{RESOLUTION_LEGEND}\n"
        );
        for w in &self.warnings {
            s += &format!("warning: {w}\n");
        }
        if self.diverged {
            s += &format!(
                "DIVERGED at t = {} s: {}: partial results\n",
                num(self.diverged_at_s),
                self.divergence_reason.as_deref().unwrap_or("")
            );
        }
        if let Some(why) = &self.stopped_by_controller {
            s += &format!(
                "STOPPED by the outside controller {why}: partial results, not the scenario's numbers\n"
            );
        }
        if self.interrupted {
            s += &format!(
                "INTERRUPTED at t = {} s: partial results, not the scenario's numbers\n",
                num(Some(self.sim_time_s))
            );
        }
        if let Some(r) = &self.recording {
            s += &format!("recording {r}\n");
        }
        s
    }
}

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

    #[test]
    fn fnv1a64_matches_reference_vectors() {
        // Reference values of FNV-1a 64 (the empty string and "a").
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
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
}
