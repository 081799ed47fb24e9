//! The rate gyro's closed forms (docs/instruments.md#5-the-closed-forms).
//!
//! The gimbal (angle θ about the case's lateral axis x) carries the rotor, whose angular
//! momentum H lies along the gimbal's y (the bow at θ = 0). With the case turning at ω about
//! its vertical z, H turns with it and takes the torque ω·H·cos θ about x, which the spring
//! and the damper give; so, for the gimbal alone (everything that turns with it about x, of
//! inertia I):
//!
//! ```text
//! I·θ̈ + c·θ̇ + k·θ = H·(ω·cos θ − ω_y·sin θ)
//! ```
//!
//! (ω_y the case's rate about its fore-and-aft axis, which H leans into as the gimbal
//! deflects: the horizontal Earth rate, 5e-5 rad/s at 45°, is 2e-4 of the torque at a
//! standard-rate turn's 12°; the case's angular acceleration about the gimbal axis and the
//! products of rates of the bodies' unequal inertias are left out, 1e-5 of it here.)
//! In a steady turn θ settles where k·θ = H·(ω·cos θ − ω_y·sin θ), k·θ = H·ω·cos θ at ω_y = 0;
//! for small angles θ = H·ω/k. About θ = 0
//! the equation is the damped oscillator of natural frequency ω_n = √(k/I) and damping ratio
//! ζ = c/(2·√(k·I)); a step of the turn rate (reached in a time short against 1/ω_n) swings
//! the gimbal past its new deflection by the overshoot exp(−π·ζ/√(1 − ζ²)) of the step, at the
//! peak time π/ω_d, ω_d = ω_n·√(1 − ζ²), and it stays within 2 % of the step after at most
//! t_s = −ln(0.02·√(1 − ζ²))/(ζ·ω_n) (the envelope's bound).
//!
//! The rate ω is the case's: the vehicle's turn, the Earth's rotation and the transport
//! rate, projected on the case's vertical ([`input_rate_rad_s`]), all as the rig drives the
//! deck.

use crate::plant::Params;
use gyro_rig::motion::{DeckMotion, PITCH, ROLL, YAW, deck_angular_velocity, deck_rotation};
use serde::Serialize;

/// The band around the new deflection within which the step response counts as settled, as a
/// fraction of the step.
pub const SETTLE_BAND: f64 = 0.02;

/// The case's inertial rates (rad/s) at `t`, as the deck is driven, in the case's axes: about
/// its fore-and-aft axis y and about its vertical z. The second is the gyro's input rate
/// (positive about Up: a turn to port, and the Earth's rate Ω_E·sin φ in the northern
/// hemisphere).
pub fn case_rates_rad_s(motion: &DeckMotion, t: f64) -> (f64, f64) {
    let s = motion.joints(t);
    let r = deck_rotation(s.q[YAW], s.q[PITCH], s.q[ROLL]);
    let w = r.inverse() * deck_angular_velocity(&s.q, &s.qd);
    (w.y, w.z)
}

/// The input rate alone: the case's rate about its vertical (rad/s) at `t`.
pub fn input_rate_rad_s(motion: &DeckMotion, t: f64) -> f64 {
    case_rates_rad_s(motion, t).1
}

/// The steady deflection (rad) where the spring balances the gyroscopic torque at the case's
/// rates (ω_y, ω): k·θ = H·(ω·cos θ − ω_y·sin θ), by Newton's method from the small-angle
/// θ = H·ω/k (|θ| < π/2: the one root there while |ω_y| is small against k/H).
pub fn steady_deflection_rad(p: &Params, (omega_y_rad_s, omega_rad_s): (f64, f64)) -> f64 {
    let (a, b) = (
        p.h_n_m_s * omega_rad_s / p.stiffness_n_m_rad,
        p.h_n_m_s * omega_y_rad_s / p.stiffness_n_m_rad,
    );
    let mut th = a.atan();
    for _ in 0..50 {
        let f = th - a * th.cos() + b * th.sin();
        let step = f / (1.0 + a * th.sin() + b * th.cos());
        th -= step;
        if step.abs() < 1e-16 {
            break;
        }
    }
    th
}

/// The closed forms of a scenario's run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Analytic {
    /// The input rate over the estimation window (its middle; deg/s).
    pub input_rate_deg_s: f64,
    /// The case's rate about its fore-and-aft axis over the window (its middle; deg/s).
    pub fore_aft_rate_deg_s: f64,
    /// The steady deflection k·θ = H·(ω·cos θ − ω_y·sin θ) (deg), and its small-angle form
    /// H·ω/k.
    pub steady_deflection_deg: f64,
    pub steady_deflection_small_angle_deg: f64,
    /// √(k/I) (rad/s) and c/(2·√(k·I)).
    pub natural_frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// The step response (a turn begun at a rate step, none without one): its overshoot as a
    /// fraction of the step, the peak time after the step (s), the 2 % settling bound (s).
    pub overshoot: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub settling_time_s: Option<f64>,
}

/// ω_n, ζ and the step response's overshoot, peak time and settling bound (`None` for the
/// last three when ζ ≥ 1: no overshoot).
pub fn oscillator(p: &Params) -> (f64, f64, Option<(f64, f64, f64)>) {
    let wn = (p.stiffness_n_m_rad / p.inertia_kg_m2).sqrt();
    let z = p.damping_n_m_s_rad / (2.0 * (p.stiffness_n_m_rad * p.inertia_kg_m2).sqrt());
    let step = (z < 1.0).then(|| {
        let r = (1.0 - z * z).sqrt();
        let overshoot = (-std::f64::consts::PI * z / r).exp();
        let peak = std::f64::consts::PI / (wn * r);
        let settle = -(SETTLE_BAND * r).ln() / (z * wn);
        (overshoot, peak, settle)
    });
    (wn, z, step)
}

/// The closed forms at the estimation window `window_s` (its middle), the step response's
/// when the run has a step (`has_step`).
pub fn analytic(p: &Params, motion: &DeckMotion, window_s: [f64; 2], has_step: bool) -> Analytic {
    let rates = case_rates_rad_s(motion, 0.5 * (window_s[0] + window_s[1]));
    let w = rates.1;
    let (wn, z, step) = oscillator(p);
    let step = step.filter(|_| has_step);
    Analytic {
        input_rate_deg_s: w.to_degrees(),
        fore_aft_rate_deg_s: rates.0.to_degrees(),
        steady_deflection_deg: steady_deflection_rad(p, rates).to_degrees(),
        steady_deflection_small_angle_deg: (p.h_n_m_s * w / p.stiffness_n_m_rad).to_degrees(),
        natural_frequency_rad_s: wn,
        damping_ratio: z,
        overshoot: step.map(|s| s.0),
        peak_time_s: step.map(|s| s.1),
        settling_time_s: step.map(|s| s.2),
    }
}
