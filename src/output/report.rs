//! The run summary (docs/cli.md#summary-json): JSON for machines, a table for people.

use serde::Serialize;

/// Closed-form values of the paper's simplified model for the same scenario.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnalyticSummary {
    pub drift_deg_per_h: f64,
    pub tilt_amplitude_deg: f64,
    /// Apparent drift from the level frame's turn about the vertical (deg/h),
    /// Ω_E·sin(lat) + V_E·tan(lat)/R, included in `drift_deg_per_h` unless latitude
    /// compensation is on.
    pub earth_rate_drift_deg_per_h: f64,
    /// The same with the pendulum's second-order lag (pendulum sensor only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drift_with_sensor_lag_deg_per_h: Option<f64>,
    /// Gimbal rectification: the free gyro's tilt rate b on this deck (deg/h), from the
    /// simulated instrument's inertias, pendulum, spin servo and inner-bearing damping.
    pub tilt_rate_deg_per_h: f64,
    /// Mean β over the estimation window that b (and, without an integrator, V_N/R) leaves in
    /// the loop (deg): b/ε for positional correction once settled; `null` without correction.
    pub tilt_mean_deg: Option<f64>,
    /// Integral modes: V̂_N at the end of the run with the bias b (m/s); it tends to
    /// `velocity_limit_m_s` = V_N + R·b with time constant `velocity_time_constant_s` ≈ ε/κ.
    pub velocity_estimate_m_s: Option<f64>,
    pub velocity_limit_m_s: Option<f64>,
    pub velocity_time_constant_s: Option<f64>,
    /// Integral mode: amplitude of the Schuler oscillation of β, √(β₀² + (b/ω_s)²) (deg).
    pub schuler_tilt_amplitude_deg: Option<f64>,
    /// Gimbal (Cardan) error with H level and North: mean and half peak-to-peak over a rolling
    /// period from the exact gimbal kinematics (deg), and the small-angle form of the same.
    pub gimbal_error_mean_deg: f64,
    pub gimbal_error_amplitude_deg: f64,
    pub gimbal_error_small_angle_mean_deg: f64,
    pub gimbal_error_small_angle_amplitude_deg: f64,
}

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
    pub azimuth_swing_deg: Option<f64>,
    pub tilt_mean_deg: Option<f64>,
    /// Slope of β over the estimation window (deg/h), rolling harmonics fitted alongside.
    pub tilt_rate_deg_per_h: Option<f64>,
    /// Gimbal (Cardan) error e = outer-gimbal heading minus the heading a level instrument
    /// with the same H shows: mean and half peak-to-peak over the estimation window (deg).
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
    /// Amplitude of β's Schuler-period oscillation (deg), integral modes over ≥ 1 period.
    pub schuler_tilt_amplitude_deg: Option<f64>,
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
    pub recording: Option<String>,
    /// Warnings about the run (MuJoCo's own among them), oldest first; empty when all is well.
    pub warnings: Vec<String>,
}

/// Difference of `a` from the reference `b` in percent; "≫" when `b` is below 1% of `|a|`
/// (a percentage of a near-zero reference says nothing: read the columns instead).
pub fn pct(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 && b.abs() >= 0.01 * a.abs() => format!("{:+.1}%", 100.0 * (a - b) / b.abs()),
        (Some(a), Some(_)) if a != 0.0 => "≫".into(),
        _ => String::new(),
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) => format!("{x:.digits$}"),
        None => "—".into(),
    }
}

impl Summary {
    /// The human-readable table printed by `rig run`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let pct = |m: Option<f64>, a: f64| pct(m, Some(a));
        s += &format!("scenario  {}  (mode {}, sensor {})\n", self.scenario, self.mode, self.sensor);
        s += &format!(
            "simulated {:.1} s in {} steps of {} s, wall {:.2} s ({:.0}× real time)\n",
            self.sim_time_s,
            self.steps,
            self.timestep_s,
            self.wall_time_s,
            self.sim_time_s / self.wall_time_s.max(1e-9)
        );
        s += &format!("{:<24} {:>14} {:>14} {:>8}\n", "quantity", "multibody", "closed form", "diff");
        s += &format!(
            "{:<24} {:>14} {:>14.4} {:>8}\n",
            "drift (deg/h)",
            opt(self.drift_deg_per_h, 4),
            self.analytic.drift_deg_per_h,
            pct(self.drift_deg_per_h, self.analytic.drift_deg_per_h)
        );
        s += &format!(
            "{:<24} {:>14} {:>14.5} {:>8}\n",
            "tilt amplitude (deg)",
            opt(self.tilt_amplitude_deg, 5),
            self.analytic.tilt_amplitude_deg,
            pct(self.tilt_amplitude_deg, self.analytic.tilt_amplitude_deg)
        );
        s += &format!("{:<24} {:>14}\n", "azimuth swing (deg)", opt(self.azimuth_swing_deg, 5));
        let row = |s: &mut String, name: &str, m: Option<f64>, a: Option<f64>, d: usize| {
            *s += &format!("{:<24} {:>14} {:>14} {:>8}\n", name, opt(m, d), opt(a, d), pct(m, a.unwrap_or(0.0)));
        };
        match self.analytic.tilt_mean_deg {
            Some(a) => row(&mut s, "tilt mean (deg)", self.tilt_mean_deg, Some(a), 6),
            None => row(&mut s, "tilt rate (deg/h)", self.tilt_rate_deg_per_h, Some(self.analytic.tilt_rate_deg_per_h), 5),
        }
        if self.schuler_tilt_amplitude_deg.is_some() {
            row(&mut s, "Schuler tilt ampl. (deg)", self.schuler_tilt_amplitude_deg, self.analytic.schuler_tilt_amplitude_deg, 6);
        }
        if self.gimbal_error_amplitude_deg.is_some_and(|g| g > 0.0) {
            row(&mut s, "gimbal error mean (deg)", self.gimbal_error_mean_deg, Some(self.analytic.gimbal_error_mean_deg), 5);
            row(&mut s, "gimbal error ampl. (deg)", self.gimbal_error_amplitude_deg, Some(self.analytic.gimbal_error_amplitude_deg), 5);
        }
        if let Some(v) = self.velocity_estimate_m_s {
            s += &format!("{:<24} {:>14.3} {:>14.3}\n", "velocity (m/s)", v, self.true_speed_m_s);
        }
        if self.diverged {
            s += &format!(
                "DIVERGED at t = {} s: {}\n",
                opt(self.diverged_at_s, 3),
                self.divergence_reason.as_deref().unwrap_or("")
            );
        }
        if self.interrupted {
            s += "INTERRUPTED: partial results\n";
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

    /// Percentages are of the reference's magnitude, and absent for a near-zero reference.
    #[test]
    fn percentages() {
        assert_eq!(pct(Some(-5.215), Some(-5.204)), "-0.2%");
        assert_eq!(pct(Some(1.1), Some(1.0)), "+10.0%");
        assert_eq!(pct(Some(0.0087), Some(0.0)), "≫");
        assert_eq!(pct(None, Some(1.0)), "");
    }
}
