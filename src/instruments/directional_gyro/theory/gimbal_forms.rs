//! The run table's closed forms with the gimbals' dynamics (summary `analytic.gimbals`,
//! docs/physics.md#the-gimbals-in-the-loop): the paper's loop and the free gyro's
//! rectification ([`crate::instruments::directional_gyro::theory::closed_forms`]) completed by the first-order gimbal
//! response and the constant parts it leaves ([`crate::instruments::directional_gyro::theory::gimbal_loop`]), with the slow
//! loop ([`crate::instruments::directional_gyro::theory::slow_loop`]) started where the gimbals start it. One harmonic of
//! rolling on a straight course; the formulas are in those modules, this one only feeds them.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2, deg, deg_per_h, rad};
use crate::config::resolve::{Resolved, SensorKind};
use crate::estimate::drift;
use crate::instruments::directional_gyro::theory::analytic::{
    self, Instrument, LoopModel, Rolling,
};
use crate::instruments::directional_gyro::theory::gimbal_loop::{self as gl, Gimbals, Response};
use crate::instruments::directional_gyro::theory::slow_loop::SlowLoop;
use crate::motion::DeckMotion;
use serde::Serialize;

/// The closed forms of a run's table with the gimbals' dynamics (deg, deg/h, m/s).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GimbalForms {
    /// The drift: `analytic.drift_deg_per_h` (the paper's loop, the level frame, the
    /// imperfections) with the loop's term taken with the whole first-order tilt, plus the
    /// gimbals' part `bearing_drift_deg_per_h`.
    pub drift_deg_per_h: f64,
    /// The gimbals' part of the drift: the outer axis swung with H's azimuth swing, the
    /// housing's angular momentum turning with the inner axis, H's mean tilt and tilt rate.
    pub bearing_drift_deg_per_h: f64,
    /// |β̂| at the rolling frequency: the loop's and the bearings' tilt together.
    pub tilt_amplitude_deg: f64,
    /// Mean β over the estimation window from the slow loop (null without correction).
    pub tilt_mean_deg: Option<f64>,
    /// The slow loop's constant tilt rate: the free gyro's rectification and the
    /// imperfections' (`analytic.tilt_rate_deg_per_h`) plus the bearings' drag by the
    /// first-order tilt and by the drift.
    pub tilt_rate_deg_per_h: f64,
    /// The tilt rate per unit tilt λ (1/h): it grows a Schuler oscillation at λ/2.
    pub tilt_coupling_per_h: f64,
    /// The reading's constant part s₀ (deg): the loop holds β at −s₀ on average.
    pub reading_offset_deg: f64,
    /// The integral loop's Schuler oscillation at the window's middle (ε = 0).
    pub schuler_tilt_amplitude_deg: Option<f64>,
    /// V̂_N at the run's end (integral modes).
    pub velocity_estimate_m_s: Option<f64>,
    /// The gimbal error's mean and half peak-to-peak over the window, from the exact Cardan
    /// kinematics with H's first-order swing and the slow tilt's range over the window.
    pub gimbal_error_mean_deg: f64,
    pub gimbal_error_amplitude_deg: f64,
}

/// What the forms take from the run's other closed forms
/// (crate::instruments::directional_gyro::theory::closed_forms): the drift the run table
/// compares with, the mean tilt, the tilt rate and a pendulous housing's part of it, and the
/// loop (the correction law with its sample-and-hold).
#[derive(Debug, Clone)]
pub struct PaperForms {
    /// The reference drift (deg/h): with the pendulum's lag for the pendulum sensor.
    pub drift_deg_per_h: f64,
    pub tilt_mean_deg: Option<f64>,
    pub tilt_rate_deg_per_h: f64,
    pub housing_offset_tilt_rate_deg_per_h: Option<f64>,
    pub loop_model: LoopModel,
}

/// The forms for scenario `s` on instrument `ins`, completing its closed forms `a`; `None`
/// where they do not apply: several harmonics or a recorded motion, a still deck, bearing
/// friction (not viscous). (The caller leaves them out where the loop's own forms are null.)
pub fn gimbal_forms(s: &Resolved, ins: &Instrument, a: &PaperForms) -> Option<GimbalForms> {
    let r0 = Rolling::single(&s.deck)
        .filter(|r| r.freq_rad_s > 0.0 && (r.pitch_amp_rad != 0.0 || r.roll_amp_rad != 0.0))?;
    let gy = &s.plant.gyro;
    if gy.outer_friction_n_m > 0.0 || gy.inner_friction_n_m > 0.0 {
        return None;
    }
    let housing = ins.housing_mass_kg * G_M_S2 * gy.housing_offset_along_normal_m;
    let g = Gimbals { housing_pendulosity_n_m: housing, ..Gimbals::of(ins) };
    let lm = a
        .loop_model
        .with_sensor(s.sensor.kind, (ins.pendulum_freq_rad_s, ins.pendulum_damping_ratio));
    let motion = DeckMotion::of(s);
    let window = drift::window(s.span.settle_s, s.span.duration_s, motion.period_s());
    // The drift at H level (rad/s): the run's closed form (the level frame, the imperfections)
    // with the paper's rolling term replaced by the loop's with the whole first-order tilt and
    // the gimbals' part, for the rolling as seen from H.
    // A pendulous housing's drift is taken here at the apparent tilt the loop holds (below),
    // in place of the summary's at its mean tilt.
    let reference_deg_per_h = a.drift_deg_per_h;
    let housing_at_mean = a.tilt_mean_deg.map_or(0.0, |m| housing * rad(m) / ins.h_n_m_s);
    let rest =
        reference_deg_per_h / deg_per_h(1.0) - analytic::drift_rad_s(&lm, &r0) - housing_at_mean;
    let level_drift = |r: &Rolling| {
        let x = gl::response(&g, &lm, r).expect("the deck rolls");
        rest + gl::correction_drift_rad_s(r, &x)
            + gl::gimbal_drift_rad_s(&g, r, &x)
            + housing * gl::reading_offset_rad(r, &x) / g.h_n_m_s
    };
    // H drifts in azimuth, so the deck's heading relative to H changes over the window: the
    // forms of its middle (a fit over the window sees the mean of a slow change).
    let mid_s = 0.5 * (window.0 + window.1);
    let r = Rolling { heading_rad: r0.heading_rad - level_drift(&r0) * mid_s, ..r0 };
    let x = gl::response(&g, &lm, &r)?;
    let drift0 = level_drift(&r);
    // The imperfections' tilt rates with a pendulous housing's at any heading and with the
    // loop's tilt (the summary's is heading North's).
    let rates = a.tilt_rate_deg_per_h / deg_per_h(1.0)
        - a.housing_offset_tilt_rate_deg_per_h.map_or(0.0, |d| d / deg_per_h(1.0))
        + gl::housing_tilt_rate_rad_s(&g, &r, &x);
    let slow = slow_loop(s, &g, &lm, &r, &x, rates, drift0);
    let start = start_state(s, &g, &r0, &gl::response(&g, &lm, &r0)?);
    let corrected = lm.eps_per_s > 0.0 || lm.kappa_per_s2 > 0.0;
    let integral = s.correction.mode.has_integrator() && lm.kappa_per_s2 > 0.0;
    let steady = analytic::course_steady_tilt_rad(&s.vehicle, s.deck.heading_deg, &s.correction);
    let range = tilt_range(&slow, start, window);
    let slow_drift = slow_drift_rad_s(&g, &r, &slow, start, window, integral);
    let drift = drift0 + slow_drift;
    let p = nalgebra::Complex::new(0.0, r.freq_rad_s);
    let x_hat = x.reading / p;
    let end = s.span.duration_s;
    let velocity = integral.then(|| {
        let (_, x_end) = slow.state_at(start, end);
        let forced = (x_hat * nalgebra::Complex::from_polar(1.0, r.freq_rad_s * end)).im;
        motion.north_speed_m_s(end)
            + crate::instruments::directional_gyro::theory::gains::velocity_from_integral_m_s(
                lm.kappa_per_s2,
                x_end + forced,
            )
    });
    // The tilt at σ with H at its mean slow tilt over the window.
    let (_, beta_per_tilt) = gl::tilted_response(&g, &lm, &r);
    let tilt_amplitude = (x.beta + beta_per_tilt * (range.mean + steady)).norm();
    let (ge_mean, ge_amp) = gimbal_error_rad(&r, &x, &range, steady);
    Some(GimbalForms {
        drift_deg_per_h: deg_per_h(drift),
        bearing_drift_deg_per_h: deg_per_h(gl::gimbal_drift_rad_s(&g, &r, &x) + slow_drift),
        tilt_amplitude_deg: deg(tilt_amplitude),
        tilt_mean_deg: corrected.then(|| deg(range.mean + steady)),
        tilt_rate_deg_per_h: deg_per_h(slow.tilt_rate_rad_s),
        tilt_coupling_per_h: slow.tilt_coupling_per_s * 3600.0,
        reading_offset_deg: deg(gl::reading_offset_rad(&r, &x)),
        schuler_tilt_amplitude_deg: slow
            .oscillation_amplitude_rad(start, mid_s)
            .filter(|_| integral)
            .map(deg),
        velocity_estimate_m_s: velocity,
        gimbal_error_mean_deg: deg(ge_mean),
        gimbal_error_amplitude_deg: deg(ge_amp),
    })
}

/// Samples of the slow signals across the window: the tilt's extremes, and the fit of the
/// drift's slow part.
const SLOW_SAMPLES: usize = 2000;

/// The drift's part from H's slow tilt (rad/s): α̇ has (∂ω/∂β)·β and, from the inner bearing's
/// drag, −(c_i/H)·β̇ ([`gl::drift_per_tilt_per_s`], [`gl::inner_drag_drift_rad_s`]); what the
/// estimator reports of it is the slope of a line fitted to that slow part of α over the window,
/// with the Schuler oscillation fitted alongside where the estimator fits it (integral modes,
/// a window of one Schuler period or more: `drift::estimate_run`).
fn slow_drift_rad_s(
    g: &Gimbals,
    r: &Rolling,
    slow: &SlowLoop,
    start: (f64, f64),
    (t0, t1): (f64, f64),
    integral: bool,
) -> f64 {
    let per_tilt = gl::drift_per_tilt_per_s(g, r);
    let (t, alpha): (Vec<f64>, Vec<f64>) = (0..=SLOW_SAMPLES)
        .map(|k| {
            let t = t0 + (t1 - t0) * k as f64 / SLOW_SAMPLES as f64;
            let (beta, x) = slow.state_at(start, t);
            // ∫β dt from ẋ = γβ + s₀; α's part from the inner bearing is −(c_i/H)·β.
            let tilt_integral = (x - slow.reading_offset_rad * t) / slow.reading_gain;
            (t, per_tilt * tilt_integral + gl::inner_drag_drift_rad_s(g, beta))
        })
        .unzip();
    let schuler = 2.0 * std::f64::consts::PI / crate::base::units::schuler_period_s();
    let freqs: &[f64] = if integral && (t1 - t0) * schuler >= 2.0 * std::f64::consts::PI {
        &[schuler]
    } else {
        &[]
    };
    drift::fit_trend(&t, &alpha, t0, t1, freqs).map_or(0.0, |f| f.slope)
}

/// The slow loop of the run: its gains with the rolling's and the gimbals' corrections, the
/// tilt rate `rate_rad_s` (rectification and imperfections) plus the bearings' drag by the
/// first-order tilt and by the drift `drift_rad_s` at H level, and the reading's offset less the
/// sensor's bias. Without an integrator the level frame's turn V_N/R is a tilt rate too (an
/// aligned integrator cancels it, as in [`analytic::bias_response`]).
fn slow_loop(
    s: &Resolved,
    g: &Gimbals,
    lm: &LoopModel,
    r: &Rolling,
    x: &Response,
    rate_rad_s: f64,
    drift_rad_s: f64,
) -> SlowLoop {
    let integral = s.correction.mode.has_integrator() && lm.kappa_per_s2 > 0.0;
    let corrected = lm.eps_per_s > 0.0 || lm.kappa_per_s2 > 0.0;
    let level_frame = if integral {
        0.0
    } else {
        DeckMotion::of(s).north_speed_m_s(s.span.duration_s) / EARTH_RADIUS_M
    };
    let bias = if corrected { rad(s.sensor.bias_deg) } else { 0.0 };
    let reading_gain = match s.sensor.kind {
        SensorKind::Ideal => gl::reading_gain(r),
        // The pendulum's gain for a slow tilt of the housing is not derived here: the paper's.
        _ => 1.0,
    };
    SlowLoop {
        eps_per_s: lm.eps_per_s,
        kappa_per_s2: lm.kappa_per_s2,
        torque_gain: gl::torque_gain(g, r),
        reading_gain,
        tilt_coupling_per_s: gl::tilt_coupling_per_s(g, lm, r, x),
        tilt_rate_rad_s: (rate_rad_s + gl::tilt_rate_rad_s(g, r, x, drift_rad_s) + level_frame)
            * gl::slow_drag_gain(g),
        reading_offset_rad: gl::reading_offset_rad(r, x) - bias,
    }
}

/// The slow loop's start (β, x): the initial tilt with the gimbals' start ([`gl::start_tilt_rad`]),
/// and the integrator (aligned with the speed, so 0 here) less the forced reading's integral
/// at t = 0, −Im(ŝ/(iσ)).
fn start_state(s: &Resolved, g: &Gimbals, r: &Rolling, x: &Response) -> (f64, f64) {
    let p = nalgebra::Complex::new(0.0, r.freq_rad_s);
    (rad(s.plant.gyro.initial_tilt_deg) + gl::start_tilt_rad(g, r, x), -(x.reading / p).im)
}

/// The slow tilt over the window: lowest, highest, mean (rad).
struct TiltRange {
    lo: f64,
    hi: f64,
    mean: f64,
}

fn tilt_range(slow: &SlowLoop, start: (f64, f64), (t0, t1): (f64, f64)) -> TiltRange {
    let (lo, hi) = (0..=SLOW_SAMPLES)
        .map(|k| slow.state_at(start, t0 + (t1 - t0) * k as f64 / SLOW_SAMPLES as f64).0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), b| (l.min(b), h.max(b)));
    TiltRange { lo, hi, mean: slow.tilt_mean_rad(start, (t0, t1)) }
}

/// The gimbal error's mean and half peak-to-peak over the window (rad): the exact Cardan
/// kinematics over one rolling period with H at α = Im(α̂ e^{iσt}), β = β̄ + Im(β̂ e^{iσt}),
/// for the slow tilt β̄ at both ends of its range (the error is linear in β̄ to the order kept);
/// the mean at the slow tilt's mean.
fn gimbal_error_rad(r: &Rolling, x: &Response, range: &TiltRange, steady_rad: f64) -> (f64, f64) {
    let n = 3600;
    let at = |beta_bar: f64| {
        (0..n).map(move |k| {
            let ph = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let e = nalgebra::Complex::from_polar(1.0, ph);
            analytic::gimbal_error_rad(
                r.heading_rad,
                r.pitch_amp_rad * ph.sin(),
                r.roll_amp_rad * (ph + r.roll_phase_rad).sin(),
                (x.alpha * e).im,
                beta_bar + steady_rad + (x.beta * e).im,
            )
        })
    };
    let mean = at(range.mean).sum::<f64>() / n as f64;
    let (lo, hi) = at(range.lo)
        .chain(at(range.hi))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), e| (l.min(e), h.max(e)));
    (mean, 0.5 * (hi - lo))
}
