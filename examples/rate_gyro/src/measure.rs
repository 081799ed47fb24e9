//! What a run's deflection series says, measured the same way for the multibody run and for
//! the simplified model: the steady deflection over the estimation window and the step
//! response to the scenario's first change of turn rate (its overshoot, peak time and
//! settling, and the ω_n and ζ they give).

use crate::theory::SETTLE_BAND;
use gyro_rig::config::scenario::Vehicle;
use serde::Serialize;

/// The measured fields of a run (docs/instruments.md#8-the-summary).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Measured {
    /// The gimbal's deflection, mean over the estimation window (deg; positive about the
    /// case's starboard axis: a turn to port).
    pub steady_deflection_deg: Option<f64>,
    /// The step response to the first change of turn rate, timed from the middle of its ramp:
    /// the first peak past the new deflection as a fraction of the step, its time (s), the
    /// time after which the deflection stays within 2 % of the step (s), and the natural
    /// frequency (rad/s) and damping ratio the overshoot and peak time give for a damped
    /// oscillator (ζ = −ln M/√(π² + ln² M), ω_n = π/(t_p·√(1 − ζ²))). Null without a step, or
    /// without a peak.
    pub overshoot: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub settling_time_s: Option<f64>,
    pub natural_frequency_rad_s: Option<f64>,
    pub damping_ratio: Option<f64>,
}

/// The scenario's step: the middle of the first profile segment's turn-rate ramp (s), when
/// that segment changes the turn rate (from 0: before the first segment there is none).
pub fn step_time_s(v: &Vehicle) -> Option<f64> {
    let first = v.profile.first()?;
    (first.turn_rate_deg_s != 0.0).then_some(first.t_s + 0.5 * v.turn_ramp_s)
}

/// The vertex of the parabola through three equally spaced samples around a peak: its time
/// offset from the middle one (in samples) and its value.
fn parabola_peak(y0: f64, y1: f64, y2: f64) -> (f64, f64) {
    let den = y0 - 2.0 * y1 + y2;
    if den == 0.0 {
        return (0.0, y1);
    }
    let u = 0.5 * (y0 - y2) / den;
    (u, y1 - 0.25 * (y0 - y2) * u)
}

/// Measures a deflection series `theta_rad` at times `t_s` over the window from `settle_s`,
/// with the step at `step_s` (its ramp's middle).
pub fn measure(t_s: &[f64], theta_rad: &[f64], settle_s: f64, step_s: Option<f64>) -> Measured {
    let window: Vec<usize> = (0..t_s.len()).filter(|&i| t_s[i] >= settle_s).collect();
    let steady = (!window.is_empty())
        .then(|| window.iter().map(|&i| theta_rad[i]).sum::<f64>() / window.len() as f64);
    let mut m =
        Measured { steady_deflection_deg: steady.map(f64::to_degrees), ..Measured::default() };
    let (Some(steady), Some(step_s)) = (steady, step_s) else { return m };
    // The deflection before the step: at the last sample before it.
    let Some(before) = (0..t_s.len()).rev().find(|&i| t_s[i] <= step_s) else { return m };
    let size = steady - theta_rad[before];
    if size == 0.0 {
        return m;
    }
    let sign = size.signum();
    let y = |i: usize| sign * theta_rad[i];
    // The first sample after the step that is a peak (in the step's direction).
    let peak =
        (before + 1..t_s.len().saturating_sub(1)).find(|&i| y(i) >= y(i - 1) && y(i) > y(i + 1));
    if let Some(i) = peak {
        let (u, top) = parabola_peak(y(i - 1), y(i), y(i + 1));
        let dt = t_s[i + 1] - t_s[i];
        let tp = t_s[i] + u * dt - step_s;
        let over = (top - sign * steady) / size.abs();
        m.overshoot = Some(over);
        m.peak_time_s = Some(tp);
        if over > 0.0 {
            let l = over.ln();
            let z = -l / (std::f64::consts::PI.powi(2) + l * l).sqrt();
            m.damping_ratio = Some(z);
            m.natural_frequency_rad_s = Some(std::f64::consts::PI / (tp * (1.0 - z * z).sqrt()));
        }
    }
    // Settled from the sample after the last one off the band (still off at the end: none).
    let band = SETTLE_BAND * size.abs();
    let last_off = (before..t_s.len()).rev().find(|&i| (theta_rad[i] - steady).abs() > band);
    m.settling_time_s = match last_off {
        Some(i) if i + 1 < t_s.len() => Some(t_s[i + 1] - step_s),
        Some(_) => None,
        None => Some(0.0),
    };
    m
}
