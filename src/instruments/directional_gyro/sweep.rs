//! A sweep point of the directional gyro (`Part::sweep_columns`): the paper's closed form and
//! the simplified ODE of the point's scenario, then the multibody run's numbers beside the
//! summary's closed forms.

use crate::config::scenario::Scenario;
use crate::instrument::{RunOptions, RunSummary, SweepPoint};
use crate::instruments::directional_gyro::{compare, pipeline};

/// The point's columns and its run.
pub fn point(sc: &Scenario, o: &RunOptions) -> SweepPoint {
    let cf = compare::closed_form(sc);
    let ode = compare::simplified_row(sc);
    let mut values = vec![
        ("analytic.drift_deg_per_h", cf.drift_deg_per_h),
        ("analytic.tilt_amplitude_deg", cf.tilt_amplitude_deg),
        ("simplified.drift_deg_per_h", ode.drift_deg_per_h),
        ("simplified.tilt_amplitude_deg", ode.tilt_amplitude_deg),
    ];
    let run = pipeline::run(sc, o).map(|out| {
        let s = &out.summary;
        let a = &s.analytic;
        let finite = |x: f64| x.is_finite().then_some(x);
        values.extend([
            ("drift_deg_per_h", s.drift_deg_per_h),
            ("tilt_amplitude_deg", s.tilt_amplitude_deg),
            ("azimuth_swing_deg", s.azimuth_swing_deg),
            ("tilt_mean_deg", s.tilt_mean_deg),
            ("analytic.tilt_mean_deg", a.tilt_mean_deg),
            ("gimbal_error_mean_deg", s.gimbal_error_mean_deg),
            ("analytic.gimbal_error_mean_deg", finite(a.gimbal_error_mean_deg)),
            ("gimbal_error_amplitude_deg", s.gimbal_error_amplitude_deg),
            ("analytic.gimbal_error_amplitude_deg", finite(a.gimbal_error_amplitude_deg)),
            ("velocity_estimate_m_s", s.velocity_estimate_m_s),
            ("analytic.velocity_estimate_m_s", a.velocity_estimate_m_s),
        ]);
        if let Some(t) = &s.turn {
            values.push(("turn.drift_deg_per_h", t.drift_deg_per_h));
            values.push(("turn.analytic.drift_deg_per_h", t.analytic.drift_deg_per_h));
        }
        RunSummary::new(out.summary)
    });
    SweepPoint { values, run }
}
