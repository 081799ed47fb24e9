//! The closed forms a run's summary prints, assembled for one scenario on the simulated
//! instrument: the paper's model (ideal sensor; with the pendulum's lag as a second figure), the
//! multibody effects (gimbal rectification and what the loop makes of it over the planned
//! estimation window, the gimbal error), the instrument's imperfections, and the steady turn.
//! The formulas are in [`crate::instruments::directional_gyro::theory::analytic`] and [`crate::instruments::directional_gyro::theory::turn`]; this module
//! only decides which apply and feeds them.

use crate::base::units::{deg, deg_per_h, rad};
use crate::config::resolve::{Correction, Resolved, SensorKind};
use crate::estimate::drift;
use crate::instruments::directional_gyro::theory::analytic::{
    self, Instrument, LoopModel, Rolling,
};
use crate::instruments::directional_gyro::theory::gimbal_forms::{PaperForms, gimbal_forms};
use crate::instruments::directional_gyro::theory::turn::TurnPlan;
use crate::instruments::directional_gyro::theory::validity;
use crate::motion::DeckMotion;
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
    /// The run table's forms with the gimbals' dynamics
    /// (crate::instruments::directional_gyro::theory::gimbal_forms): one harmonic on a straight
    /// course, absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gimbals: Option<crate::instruments::directional_gyro::theory::gimbal_forms::GimbalForms>,
    /// Why forms that a straight, linear loop has are null here (a turning vehicle's whole
    /// window; a torque limit, resolution or sample rate that takes the loop out of its linear
    /// model, crate::instruments::directional_gyro::theory::validity); absent when none is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub null_because: Option<String>,
}

impl AnalyticSummary {
    /// The closed forms a run's drift and tilt amplitude are held against: with the
    /// pendulum's lag when the sensor is the pendulum, else the ideal sensor's; and which.
    pub fn reference(&self) -> (f64, f64, &'static str) {
        match (self.drift_with_sensor_lag_deg_per_h, self.tilt_amplitude_with_sensor_lag_deg) {
            (Some(d), Some(t)) => (d, t, "with the pendulum's lag"),
            (Some(d), None) => (d, self.tilt_amplitude_deg, "with the pendulum's lag"),
            _ => (self.drift_deg_per_h, self.tilt_amplitude_deg, "ideal sensor"),
        }
    }
}

/// The closed forms of the steady turn (with the pendulum's lag when the sensor is the pendulum).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TurnAnalytic {
    /// The drift in the turn (deg/h): the turn's, the rolling's averaged over the heading, and
    /// the level frame's turn about the vertical the instrument sees.
    pub drift_deg_per_h: Option<f64>,
    /// The level deck's forms (null when the deck also rolls, docs/cli.md#summary-json): tilt
    /// amplitude at the turn's frequency, the outer bearing's drag over ε (positional; 0 with
    /// an integrator) (deg), the gimbal error's mean and amplitude.
    pub tilt_amplitude_deg: Option<f64>,
    pub tilt_mean_deg: Option<f64>,
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
}

/// The closed-form values for a scenario on the simulated instrument `g`: the paper's model
/// (ideal sensor; with the pendulum's lag as a second figure), and the multibody effects
/// (rectification and what the loop makes of it over the planned estimation window, the
/// gimbal error).
pub fn analytic_summary(s: &Resolved, g: &Instrument) -> AnalyticSummary {
    let loop_model = summary_loop(&s.correction, s.plant.timestep_s);
    // The motion's components whatever its form (single keys, harmonics, spectrum, recorded):
    // the bilinear terms (drift, rectification, small-angle mean gimbal error) sum over them,
    // the tilt amplitudes add in quadrature; the forced response's start values and the exact
    // gimbal error belong to one harmonic (and are left out, or null, for several).
    let parts = Rolling::components(&s.deck, s.span.window_s());
    let one = Rolling::single(&s.deck);
    let pendulum = (g.pendulum_freq_rad_s, g.pendulum_damping_ratio);
    let rates = imperfection_tilt_rates_rad_s(s, g, &parts, one);
    let b: f64 = parts.iter().map(|r| analytic::rectification_tilt_rate_rad_s(g, r)).sum::<f64>()
        + rates.0.unwrap_or(0.0)
        + rates.1.unwrap_or(0.0);
    let motion = DeckMotion::of(s);
    let window = drift::window(s.span.settle_s, s.span.duration_s, motion.period_s());
    let v_north = motion.north_speed_m_s(s.span.duration_s);
    // Started level with the integrator aligned, the loop's free transient starts at the
    // initial tilt less the forced response's start values; V̂ at the end adds the forced part.
    // A sensor bias b_s shifts the loop's null: it holds β at b_s, so the transient starts at
    // β₀ − b_s about it (docs/physics.md#instrument-imperfections).
    let forced =
        |t: f64| one.map_or((0.0, 0.0), |r| analytic::forced_response_at(&loop_model, &r, t));
    let (beta_f0, x_f0) = forced(0.0);
    let corrected = loop_model.eps_per_s > 0.0 || loop_model.kappa_per_s2 > 0.0;
    let null_rad = if corrected { rad(s.sensor.bias_deg) } else { 0.0 };
    let start = (rad(s.plant.gyro.initial_tilt_deg) - null_rad - beta_f0, -x_f0);
    let bias = analytic::bias_response(
        &loop_model,
        b,
        start,
        v_north,
        window,
        s.span.duration_s,
        s.correction.mode,
    );
    let (_, x_f1) = forced(s.span.duration_s);
    let v_forced = crate::instruments::directional_gyro::theory::gains::velocity_from_integral_m_s(
        loop_model.kappa_per_s2,
        x_f1,
    );
    let (ge_mean, ge_amp) =
        one.map_or((f64::NAN, f64::NAN), |r| analytic::gimbal_error_exact_rad(&r));
    let (ge_mean_s, ge_amp_s) = match one {
        Some(r) => analytic::gimbal_error_small_angle_rad(&r),
        None => (parts.iter().map(|r| analytic::gimbal_error_small_angle_rad(r).0).sum(), f64::NAN),
    };
    // The tilt amplitude is the rolling's: on a still deck the multibody value is the half
    // peak-to-peak of a transient or a manoeuvre's response, which it does not give (null).
    let moving = parts
        .iter()
        .any(|r| r.freq_rad_s > 0.0 && (r.pitch_amp_rad != 0.0 || r.roll_amp_rad != 0.0));
    let rolling_tilt = |m: &LoopModel| {
        if moving { deg(analytic::superposed_tilt_amplitude_rad(m, &parts)) } else { f64::NAN }
    };
    let steady = analytic::course_steady_tilt_rad(&s.vehicle, s.deck.heading_deg, &s.correction);
    let lagged = (s.sensor.kind == SensorKind::Pendulum)
        .then(|| loop_model.with_sensor(s.sensor.kind, pendulum));
    AnalyticSummary {
        drift_deg_per_h: deg_per_h(analytic::resolved_drift_rad_s(s, &loop_model)),
        earth_rate_drift_deg_per_h: deg_per_h(analytic::course_level_rate_rad_s(
            &s.vehicle,
            s.deck.heading_deg,
        )),
        tilt_amplitude_deg: rolling_tilt(&loop_model),
        drift_with_sensor_lag_deg_per_h: lagged
            .map(|m| deg_per_h(analytic::resolved_drift_rad_s(s, &m))),
        tilt_amplitude_with_sensor_lag_deg: lagged.map(|m| rolling_tilt(&m)),
        tilt_rate_deg_per_h: deg_per_h(b),
        // The forced response's start values need the components' phases at t = 0, which
        // the superposition drops (a time shift changes no constant part): the mean tilt over
        // the window and V̂ at the end hold for one harmonic only.
        tilt_mean_deg: (corrected && one.is_some())
            .then(|| deg(null_rad + bias.tilt_mean_rad + steady)),
        velocity_estimate_m_s: bias
            .velocity_estimate_m_s
            .filter(|_| one.is_some())
            .map(|v| v + v_forced),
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
        gimbals: None,
        null_because: None,
    }
}

/// What the forms with the gimbals' dynamics take from the closed forms `a` of scenario `s`.
fn paper_forms(s: &Resolved, a: &AnalyticSummary) -> PaperForms {
    PaperForms {
        drift_deg_per_h: a.reference().0,
        tilt_mean_deg: a.tilt_mean_deg,
        tilt_rate_deg_per_h: a.tilt_rate_deg_per_h,
        housing_offset_tilt_rate_deg_per_h: a.housing_offset_tilt_rate_deg_per_h,
        loop_model: summary_loop(&s.correction, s.plant.timestep_s),
    }
}

/// The linear loop of a scenario as the rig runs it: its gains and, for a digital controller
/// (`correction.sample_hz`), the hold's extra delay (T − dt)/2 beyond the every-step loop's
/// mid-step hold (docs/physics.md#the-digital-controller). The pendulum's lag is added where a
/// closed form is given with it.
pub fn summary_loop(correction: &Correction, timestep_s: f64) -> LoopModel {
    let m = LoopModel::of(correction);
    match correction.sample_hz {
        Some(hz) => m.with_sample_hold(1.0 / hz - timestep_s),
        None => m,
    }
}

/// The tilt rates of the instrument's imperfections on this deck (rad/s): a pendulous housing's
/// (bilinear in the deck's amplitudes, so summed over the components) and inner-bearing
/// friction's (a square wave locked to one harmonic's pitch rate: one component only, `None`
/// for several). Each `None` when not set.
fn imperfection_tilt_rates_rad_s(
    s: &Resolved,
    ins: &Instrument,
    parts: &[Rolling],
    one: Option<Rolling>,
) -> (Option<f64>, Option<f64>) {
    let (gy, h) = (&s.plant.gyro, ins.h_n_m_s);
    let housing = (gy.housing_offset_along_normal_m != 0.0).then(|| {
        let rate = |r: &Rolling| {
            analytic::housing_offset_tilt_rate_rad_s(
                ins.housing_mass_kg,
                gy.housing_offset_along_normal_m,
                h,
                r,
            )
        };
        parts.iter().map(rate).sum()
    });
    let inner = (gy.inner_friction_n_m > 0.0)
        .then(|| {
            one.map(|r| analytic::inner_friction_tilt_rate_rad_s(gy.inner_friction_n_m, h, &r))
        })
        .flatten();
    (housing, inner)
}

/// The closed forms of a run: [`analytic_summary`] (whose tilt rate, mean tilt and velocity
/// already hold the imperfections' tilt rates), plus the imperfections' own figures: a pendulous
/// rotor's drift −m·g·l/H and a pendulous housing's m_h·g·d·⟨s⟩/H at the loop's mean tilt (both
/// added to the drift), the positional loop's dead band from outer-bearing friction, and the
/// tilt rates of a pendulous housing and of inner-bearing friction.
pub fn closed_forms(scenario: &Resolved, ins: &Instrument) -> AnalyticSummary {
    let mut a = analytic_summary(scenario, ins);
    let (gy, h) = (&scenario.plant.gyro, ins.h_n_m_s);
    let parts = Rolling::components(&scenario.deck, scenario.span.window_s());
    if gy.rotor_offset_along_spin_m != 0.0 {
        let drift = deg_per_h(analytic::rotor_offset_drift_rad_s(
            ins.rotor_mass_kg,
            gy.rotor_offset_along_spin_m,
            h,
        ));
        add_drift(&mut a, drift);
        a.rotor_offset_drift_deg_per_h = Some(drift);
    }
    let (eps, _) = scenario.correction.specific_gains();
    if gy.outer_friction_n_m > 0.0 && eps > 0.0 {
        a.outer_friction_dead_band_deg =
            Some(deg(analytic::outer_friction_dead_band_rad(gy.outer_friction_n_m, eps, h)));
    }
    let (housing, inner) =
        imperfection_tilt_rates_rad_s(scenario, ins, &parts, Rolling::single(&scenario.deck));
    a.inner_friction_tilt_rate_deg_per_h = inner.map(deg_per_h);
    a.housing_offset_tilt_rate_deg_per_h = housing.map(deg_per_h);
    if housing.is_some() {
        // The housing's weight about the inner axis at the mean reading ⟨s⟩ = the mean tilt
        // (⟨W_N/g⟩ = 0); a free gyro's tilt grows without bound, so only with correction.
        if let Some(mean_deg) = a.tilt_mean_deg {
            let drift = analytic::housing_offset_drift_rad_s(
                ins.housing_mass_kg,
                gy.housing_offset_along_normal_m,
                h,
                rad(mean_deg),
            );
            add_drift(&mut a, deg_per_h(drift));
        }
    }
    let lm = summary_loop(&scenario.correction, scenario.plant.timestep_s);
    let turn = turn_plan(scenario, ins).map(|p| p.turn);
    let b = a.tilt_rate_deg_per_h / deg_per_h(1.0);
    if let Some(why) = validity::nonlinear_loop(scenario, ins, &lm, &parts, b, turn.as_ref()) {
        null_loop_forms(&mut a, why);
    } else if let Some(why) =
        a.tilt_mean_deg.and_then(|m| validity::resolution_spoils_tilt_mean(scenario, rad(m)))
    {
        a.tilt_mean_deg = None;
        a.null_because = Some(why);
    }
    a.gimbals = a
        .null_because
        .is_none()
        .then(|| gimbal_forms(scenario, ins, &paper_forms(scenario, &a)))
        .flatten();
    a
}

/// The forms of the loop made null (drift, tilt amplitude and mean, velocity estimate, Schuler
/// amplitude: `NaN` for the plain numbers, which the summary writes as `null`), with the
/// reason; the kinematic gimbal-error forms and the imperfections' own figures stay.
fn null_loop_forms(a: &mut AnalyticSummary, why: String) {
    a.drift_deg_per_h = f64::NAN;
    a.tilt_amplitude_deg = f64::NAN;
    a.drift_with_sensor_lag_deg_per_h = a.drift_with_sensor_lag_deg_per_h.map(|_| f64::NAN);
    a.tilt_amplitude_with_sensor_lag_deg = a.tilt_amplitude_with_sensor_lag_deg.map(|_| f64::NAN);
    a.tilt_mean_deg = None;
    a.velocity_estimate_m_s = None;
    a.velocity_limit_m_s = None;
    a.schuler_tilt_amplitude_deg = None;
    a.gimbals = None;
    a.null_because = Some(why);
}

/// Closed forms that do not apply, for the reason given: the loop's forms and the gimbal
/// error null (NaN), `null_because` the reason.
pub fn unknown(why: String) -> AnalyticSummary {
    let nan = f64::NAN;
    AnalyticSummary {
        drift_deg_per_h: nan,
        tilt_amplitude_deg: nan,
        earth_rate_drift_deg_per_h: nan,
        drift_with_sensor_lag_deg_per_h: None,
        tilt_amplitude_with_sensor_lag_deg: None,
        tilt_rate_deg_per_h: nan,
        tilt_mean_deg: None,
        velocity_estimate_m_s: None,
        velocity_limit_m_s: None,
        velocity_time_constant_s: None,
        schuler_tilt_amplitude_deg: None,
        gimbal_error_mean_deg: nan,
        gimbal_error_amplitude_deg: nan,
        gimbal_error_small_angle_mean_deg: nan,
        gimbal_error_small_angle_amplitude_deg: nan,
        rotor_offset_drift_deg_per_h: None,
        outer_friction_dead_band_deg: None,
        inner_friction_tilt_rate_deg_per_h: None,
        housing_offset_tilt_rate_deg_per_h: None,
        gimbals: None,
        null_because: Some(why),
    }
}

/// The whole window's forms of a run whose vehicle turns: that window mixes straight and
/// turning legs, which no one closed form covers, so the loop's forms are null (the turn's own
/// are in `turn`); a straight run's as they are.
pub fn for_whole_window(mut a: AnalyticSummary, turns: bool) -> AnalyticSummary {
    if turns && a.null_because.is_none() {
        null_loop_forms(
            &mut a,
            "the vehicle turns: the whole window mixes straight and turning legs; the turn's closed forms are in `turn`".into(),
        );
    }
    if turns {
        a.gimbal_error_mean_deg = f64::NAN;
        a.gimbal_error_amplitude_deg = f64::NAN;
        a.gimbals = None;
    }
    a
}

/// The vehicle's longest turn on the instrument `ins` (its outer bearing's drag), `None` when
/// it goes straight.
fn turn_plan(s: &Resolved, ins: &Instrument) -> Option<TurnPlan> {
    TurnPlan::new(
        &s.vehicle,
        &s.correction,
        s.span.duration_s,
        ins.outer_damping_n_m_s_rad / ins.h_n_m_s,
    )
}

/// The vehicle's longest turn and its steady-turn closed forms on the simulated instrument
/// `g` (its outer bearing's damping, and the pendulum's lag when the sensor is the pendulum);
/// `None` when the vehicle goes straight.
pub fn turn_closed_form(s: &Resolved, g: &Instrument) -> Option<(TurnPlan, TurnAnalytic)> {
    let mut plan = turn_plan(s, g)?;
    let lm = summary_loop(&s.correction, s.plant.timestep_s)
        .with_sensor(s.sensor.kind, (g.pendulum_freq_rad_s, g.pendulum_damping_ratio));
    // A sensor bias shifts the corrected loop's null (docs/physics.md#instrument-imperfections).
    if lm.eps_per_s > 0.0 || lm.kappa_per_s2 > 0.0 {
        plan.turn.null_tilt_rad = rad(s.sensor.bias_deg);
    }
    let cf = crate::instruments::directional_gyro::theory::turn::steady_turn(&lm, &plan.turn)?;
    // A rolling deck in the turn: its components are far from the turn's frequency, so their
    // products with the turn's inputs have no constant part and the drifts add; the rolling's
    // drift depends on the heading, which runs through whole turns in the window: its mean
    // over the heading. The turn's tilt and gimbal-error forms are the level deck's (null when
    // the deck also rolls: the rolling's own mean tilt and Cardan error vary with the heading
    // and are not in them).
    let parts: Vec<Rolling> = Rolling::components(&s.deck, s.span.window_s())
        .into_iter()
        .filter(|r| r.freq_rad_s > 0.0 && (r.pitch_amp_rad != 0.0 || r.roll_amp_rad != 0.0))
        .collect();
    let still = parts.is_empty();
    let (rolling_drift, rolling_swing) =
        if still { (0.0, 0.0) } else { heading_mean_drift_rad_s(&lm, &parts) };
    let level = |v: f64| still.then_some(deg(v));
    // Outside the linear loop (a torque limit, resolution or sample rate, crate::instruments::directional_gyro::theory::validity)
    // none of the turn's forms hold.
    let b: f64 = parts.iter().map(|r| analytic::rectification_tilt_rate_rad_s(g, r)).sum();
    let loop_model = summary_loop(&s.correction, s.plant.timestep_s);
    if validity::nonlinear_loop(s, g, &loop_model, &parts, b, Some(&plan.turn)).is_some() {
        let none = TurnAnalytic {
            drift_deg_per_h: None,
            tilt_amplitude_deg: None,
            tilt_mean_deg: None,
            gimbal_error_mean_deg: None,
            gimbal_error_amplitude_deg: None,
        };
        return Some((plan, none));
    }
    // A pendulous rotor drifts at −m·g·l/H whatever the turn; a pendulous housing's drift
    // depends on the mean apparent tilt of the banked, turning deck, which the turn's forms do
    // not give: null.
    let gy = &s.plant.gyro;
    let rotor = analytic::rotor_offset_drift_rad_s(
        g.rotor_mass_kg,
        gy.rotor_offset_along_spin_m,
        g.h_n_m_s,
    );
    let drift_rad_s = cf.drift_rad_s
        + rolling_drift
        + rotor
        + crate::instruments::directional_gyro::theory::turn::turn_vertical_rate_seen_rad_s(
            &s.vehicle,
            s.deck.heading_deg,
            &s.correction,
        );
    // The heading mean leaves a residual of the rolling's drift, which swings with the heading
    // (validity::turn_rolling_residual of that swing): null when it is not small against the
    // drift.
    let averaged = still
        || validity::turn_rolling_averages_out(
            &parts,
            plan.turn.rate_rad_s,
            rolling_swing,
            drift_rad_s,
        );
    let analytic = TurnAnalytic {
        drift_deg_per_h: (gy.housing_offset_along_normal_m == 0.0 && averaged)
            .then(|| deg_per_h(drift_rad_s)),
        tilt_amplitude_deg: level(cf.tilt_amplitude_rad),
        tilt_mean_deg: level(cf.tilt_mean_rad),
        gimbal_error_mean_deg: level(cf.gimbal_error_mean_rad),
        gimbal_error_amplitude_deg: level(cf.gimbal_error_amplitude_rad),
    };
    Some((plan, analytic))
}

/// Adds an imperfection's drift (deg/h) to the drift and to the drift with the pendulum's lag.
fn add_drift(a: &mut AnalyticSummary, drift_deg_per_h: f64) {
    a.drift_deg_per_h += drift_deg_per_h;
    if let Some(d) = a.drift_with_sensor_lag_deg_per_h.as_mut() {
        *d += drift_deg_per_h;
    }
}

/// Headings over which the rolling's drift is averaged in a turn.
const TURN_HEADINGS: usize = 360;

/// The rolling's drift (rad/s) averaged over a whole turn of the heading (the components'
/// own headings shifted together, [`TURN_HEADINGS`] of them), and half its range over the
/// heading (rad/s).
fn heading_mean_drift_rad_s(m: &LoopModel, parts: &[Rolling]) -> (f64, f64) {
    let at = |k: usize| {
        let turned: Vec<Rolling> = parts
            .iter()
            .map(|r| Rolling {
                heading_rad: r.heading_rad
                    + 2.0 * std::f64::consts::PI * k as f64 / TURN_HEADINGS as f64,
                ..*r
            })
            .collect();
        analytic::superposed_drift_rad_s(m, &turned)
    };
    let drifts: Vec<f64> = (0..TURN_HEADINGS).map(at).collect();
    let (lo, hi) =
        drifts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &d| (l.min(d), h.max(d)));
    (drifts.iter().sum::<f64>() / TURN_HEADINGS as f64, 0.5 * (hi - lo))
}
