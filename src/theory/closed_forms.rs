//! The closed forms a run's summary prints, assembled for one scenario on the simulated
//! instrument: the paper's model (ideal sensor; with the pendulum's lag as a second figure), the
//! multibody effects (gimbal rectification and what the loop makes of it over the planned
//! estimation window, the gimbal error), the instrument's imperfections, and the steady turn.
//! The formulas are in [`crate::theory::analytic`] and [`crate::theory::turn`]; this module
//! only decides which apply and feeds them.

use crate::base::units::{deg, deg_per_h, rad};
use crate::config::scenario::{Scenario, SensorKind};
use crate::estimate::drift;
use crate::motion::DeckMotion;
use crate::theory::analytic::{self, Instrument, LoopModel, Rolling};
use crate::theory::turn::TurnPlan;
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
    /// Amplitude of β at σ with the pendulum's second-order lag (pendulum sensor only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_amplitude_with_sensor_lag_deg: Option<f64>,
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
    /// Instrument imperfections set in `[gyro]` (absent when not set; heading North, the
    /// closed forms of docs/physics.md#instrument-imperfections): a pendulous rotor's drift
    /// −m·g·l/H (included in `drift_deg_per_h`), …
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotor_offset_drift_deg_per_h: Option<f64>,
    /// … the positional loop's dead band M_f/(ε·H) from outer-bearing friction, …
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outer_friction_dead_band_deg: Option<f64>,
    /// … the tilt rate −(2/π)·M_f·φ_m·sin Δ/H from inner-bearing friction on the rolling deck, …
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner_friction_tilt_rate_deg_per_h: Option<f64>,
    /// … and a pendulous housing's tilt rate −m_h·d·(g + 2·z_c·σ²)·θ_m·φ_m·cos Δ/(2H).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub housing_offset_tilt_rate_deg_per_h: Option<f64>,
}

/// The closed forms of the steady turn (with the pendulum's lag when the sensor is the pendulum).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TurnAnalytic {
    pub drift_deg_per_h: f64,
    pub tilt_amplitude_deg: f64,
    /// The outer bearing's drag over ε (positional), 0 with an integrator (deg).
    pub tilt_mean_deg: f64,
    pub gimbal_error_mean_deg: f64,
    pub gimbal_error_amplitude_deg: f64,
}

/// The closed-form values for a scenario on the simulated instrument `g`: the paper's model
/// (ideal sensor; with the pendulum's lag as a second figure), and the multibody effects
/// (rectification and what the loop makes of it over the planned estimation window, the
/// gimbal error).
pub fn analytic_summary(s: &Scenario, g: &Instrument) -> AnalyticSummary {
    let loop_model = LoopModel::from_scenario(s);
    let rolling = Rolling::from_scenario(s);
    // Several harmonics: the bilinear terms (drift, rectification, small-angle mean gimbal
    // error) sum over the components; the forced response's start values and the exact gimbal
    // error belong to one harmonic (and are left out, or NaN, for several).
    let parts = Rolling::components(s);
    let single = parts.len() == 1;
    let pendulum = (g.pendulum_freq_rad_s, g.pendulum_damping_ratio);
    let b: f64 = parts.iter().map(|r| analytic::rectification_tilt_rate_rad_s(g, r)).sum();
    let motion = DeckMotion::from_scenario(s);
    let window = drift::window(s.sim.settle_s, s.sim.duration_s, motion.period_s());
    let v_north = motion.north_speed_m_s(s.sim.duration_s);
    // Started level with the integrator aligned, the loop's free transient starts at the
    // initial tilt less the forced response's start values; V̂ at the end adds the forced part.
    let (beta_f0, x_f0) =
        if single { analytic::forced_response_at(&loop_model, &rolling, 0.0) } else { (0.0, 0.0) };
    let start = (rad(s.gyro.initial_tilt_deg) - beta_f0, -x_f0);
    let bias = analytic::bias_response(&loop_model, b, start, v_north, window, s.correction.mode);
    let (_, x_f1) = if single {
        analytic::forced_response_at(&loop_model, &rolling, s.sim.duration_s)
    } else {
        (0.0, 0.0)
    };
    let v_forced = crate::theory::gains::velocity_from_integral_m_s(loop_model.kappa_per_s2, x_f1);
    let corrected = loop_model.eps_per_s > 0.0 || loop_model.kappa_per_s2 > 0.0;
    let (ge_mean, ge_amp) =
        if single { analytic::gimbal_error_exact_rad(&rolling) } else { (f64::NAN, f64::NAN) };
    let (ge_mean_s, ge_amp_s) = if single {
        analytic::gimbal_error_small_angle_rad(&rolling)
    } else {
        (parts.iter().map(|r| analytic::gimbal_error_small_angle_rad(r).0).sum(), f64::NAN)
    };
    AnalyticSummary {
        drift_deg_per_h: deg_per_h(analytic::scenario_drift_rad_s(s, &loop_model)),
        earth_rate_drift_deg_per_h: deg_per_h(analytic::scenario_earth_rate_rad_s(s)),
        tilt_amplitude_deg: deg(analytic::superposed_tilt_amplitude_rad(&loop_model, &parts)),
        drift_with_sensor_lag_deg_per_h: (s.sensor.kind == SensorKind::Pendulum).then(|| {
            deg_per_h(analytic::scenario_drift_rad_s(
                s,
                &loop_model.with_sensor(s.sensor.kind, pendulum),
            ))
        }),
        tilt_amplitude_with_sensor_lag_deg: (s.sensor.kind == SensorKind::Pendulum).then(|| {
            deg(analytic::tilt_amplitude_rad(
                &loop_model.with_sensor(s.sensor.kind, pendulum),
                &rolling,
            ))
        }),
        tilt_rate_deg_per_h: deg_per_h(b),
        tilt_mean_deg: corrected
            .then(|| deg(bias.tilt_mean_rad + analytic::scenario_steady_tilt_rad(s))),
        velocity_estimate_m_s: bias.velocity_estimate_m_s.map(|v| v + v_forced),
        velocity_limit_m_s: bias.velocity_limit_m_s,
        velocity_time_constant_s: s
            .correction
            .mode
            .has_integrator()
            .then(|| analytic::integral_time_constant_s(&loop_model))
            .flatten(),
        schuler_tilt_amplitude_deg: bias.schuler_tilt_amplitude_rad.map(deg),
        gimbal_error_mean_deg: deg(ge_mean),
        gimbal_error_amplitude_deg: deg(ge_amp),
        gimbal_error_small_angle_mean_deg: deg(ge_mean_s),
        gimbal_error_small_angle_amplitude_deg: deg(ge_amp_s),
        rotor_offset_drift_deg_per_h: None,
        outer_friction_dead_band_deg: None,
        inner_friction_tilt_rate_deg_per_h: None,
        housing_offset_tilt_rate_deg_per_h: None,
    }
}

/// The closed forms of a run: [`analytic_summary`], plus those of the instrument's
/// imperfections the scenario sets (a pendulous rotor's −m·g·l/H, the friction and housing
/// offset forms; they need the model's masses).
pub fn closed_forms(scenario: &Scenario, ins: &Instrument) -> AnalyticSummary {
    let mut a = analytic_summary(scenario, ins);
    let (gy, h) = (&scenario.gyro, ins.h_n_m_s);
    let rolling = Rolling::from_scenario(scenario);
    if gy.rotor_offset_along_spin_m != 0.0 {
        let drift = deg_per_h(analytic::rotor_offset_drift_rad_s(
            ins.rotor_mass_kg,
            gy.rotor_offset_along_spin_m,
            h,
        ));
        a.drift_deg_per_h += drift;
        a.rotor_offset_drift_deg_per_h = Some(drift);
    }
    let (eps, _) = scenario.correction.specific_gains();
    if gy.outer_friction_n_m > 0.0 && eps > 0.0 {
        a.outer_friction_dead_band_deg =
            Some(deg(analytic::outer_friction_dead_band_rad(gy.outer_friction_n_m, eps, h)));
    }
    if gy.inner_friction_n_m > 0.0 {
        a.inner_friction_tilt_rate_deg_per_h = Some(deg_per_h(
            analytic::inner_friction_tilt_rate_rad_s(gy.inner_friction_n_m, h, &rolling),
        ));
    }
    if gy.housing_offset_along_normal_m != 0.0 {
        let rate = analytic::housing_offset_tilt_rate_rad_s(
            ins.housing_mass_kg,
            gy.housing_offset_along_normal_m,
            h,
            &rolling,
        );
        a.housing_offset_tilt_rate_deg_per_h = Some(deg_per_h(rate));
    }
    a
}

/// The vehicle's longest turn and its steady-turn closed forms on the simulated instrument
/// `g` (its outer bearing's damping, and the pendulum's lag when the sensor is the pendulum);
/// `None` when the vehicle goes straight.
pub fn turn_closed_form(s: &Scenario, g: &Instrument) -> Option<(TurnPlan, TurnAnalytic)> {
    let plan = TurnPlan::from_scenario(s, g.outer_damping_n_m_s_rad / g.h_n_m_s)?;
    let lm = LoopModel::from_scenario(s)
        .with_sensor(s.sensor.kind, (g.pendulum_freq_rad_s, g.pendulum_damping_ratio));
    let cf = crate::theory::turn::steady_turn(&lm, &plan.turn)?;
    let analytic = TurnAnalytic {
        drift_deg_per_h: deg_per_h(
            cf.drift_rad_s + crate::theory::turn::scenario_vertical_rate_seen_rad_s(s),
        ),
        tilt_amplitude_deg: deg(cf.tilt_amplitude_rad),
        tilt_mean_deg: deg(cf.tilt_mean_rad),
        gimbal_error_mean_deg: deg(cf.gimbal_error_mean_rad),
        gimbal_error_amplitude_deg: deg(cf.gimbal_error_amplitude_rad),
    };
    Some((plan, analytic))
}
