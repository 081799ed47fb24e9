//! A constant bias in the loop: the gimbal rectification's tilt rate and the response of the
//! positional and integral loops to a constant rate.

use super::model::{Instrument, LoopModel, Rolling};
use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::config::resolve::Mode;
use nalgebra::{Complex, Vector3};

/// Gimbal rectification (a multibody effect outside the paper's model): the constant tilt rate
/// b of a free gyro on the rolling deck, to second order in the deck angles (rad/s),
/// docs/physics.md#gimbal-rectification:
///
/// `H·b = ½·Re[θ̂'*·(P(σ) − σ²·(I_s + J_eff))·φ̂'] − ½·c_i·σ·Im[θ̂'*·φ̂']`,
/// `P(σ) = (m l/g)·(g + z_c σ²)²`,  `J_eff = J·kv/(kv + iσJ)`.
///
/// The roll about H (φ') swings the housing about the spin axis. That takes a torque along H
/// from the outer gimbal: the housing's inertia I_s, the rotor dragged round with it through
/// the spin servo (J_eff: J for a stiff servo, 0 for a free rotor), less the pendulum's
/// restoring pendulosity m·l·(g + z_c σ²) (gravity and the gimbal centre's East acceleration
/// z_c·φ̈' on the bob). The outer gimbal, free about the deck normal (which leans by −θ' along
/// H), passes no torque about its own axis on average, so the torque along H comes with a part
/// θ'·τ_H about the vertical across H; the bob's own force, with the pendulum following the
/// apparent vertical, adds m l z_c σ²(1 + z_c σ²/g)·⟨θ'φ'⟩ about the vertical (together the
/// square in P). The inner bearing, turning at −θ̇', puts c_i·θ̇' on an axis the roll tilts by
/// φ'. Heading North θ' = θ, φ' = φ and the inertia and pendulum terms go as cos Δ, the
/// damping term as sin Δ.
pub fn rectification_tilt_rate_rad_s(ins: &Instrument, r: &Rolling) -> f64 {
    let sg = r.freq_rad_s;
    if sg <= 0.0 || ins.h_n_m_s == 0.0 {
        return 0.0;
    }
    let (j, kv) = (ins.rotor_spin_inertia_kg_m2, ins.spin_servo_kv_n_m_s_rad);
    let j_eff = Complex::new(j * kv, 0.0) / Complex::new(kv, sg * j);
    let pend = ins.pendulum_mass_kg * ins.pendulum_length_m / G_M_S2
        * (G_M_S2 + r.offset_m * sg * sg).powi(2);
    let k = Complex::new(pend - sg * sg * ins.housing_spin_inertia_kg_m2, 0.0) - j_eff * (sg * sg);
    let cross = r.across_h_hat().conj() * r.about_h_hat();
    (0.5 * (cross * k).re - 0.5 * ins.inner_damping_n_m_s_rad * sg * cross.im) / ins.h_n_m_s
}

/// The state (β, x) of the loop `β̇ = −ε β − κ x + d`, `ẋ = β` at time t, from β(0) = β₀,
/// x(0) = 0, for a constant tilt rate d (rad/s): x is the integrator's departure from its
/// initial value. Exact (matrix exponential of the augmented linear system), every mode.
pub fn constant_rate_response(m: &LoopModel, d_rad_s: f64, beta0_rad: f64, t_s: f64) -> (f64, f64) {
    constant_rate_response_from(m, d_rad_s, (beta0_rad, 0.0), t_s)
}

/// The same from a general initial state (β₀, x₀).
pub fn constant_rate_response_from(
    m: &LoopModel,
    d_rad_s: f64,
    start: (f64, f64),
    t_s: f64,
) -> (f64, f64) {
    let a = nalgebra::Matrix3::new(
        -m.eps_per_s,
        -m.kappa_per_s2,
        d_rad_s,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    );
    let x = (a * t_s).exp() * Vector3::new(start.0, start.1, 1.0);
    (x.x, x.y)
}

/// The slow time constant of an integral-positional loop (s): the roots of s² + ε s + κ = 0
/// are ≈ −ε and ≈ −κ/ε, so an integrator bias settles over ≈ ε/κ (18 h for ε = 0.1 1/s and
/// Schuler tuning); `None` without both gains.
pub fn integral_time_constant_s(m: &LoopModel) -> Option<f64> {
    let (e, k) = (m.eps_per_s, m.kappa_per_s2);
    (e > 0.0 && k > 0.0).then(|| {
        let disc = e * e - 4.0 * k;
        if disc > 0.0 { 2.0 / (e - disc.sqrt()) } else { 2.0 / e }
    })
}

/// What a constant tilt rate b (rectification) does to a loop whose integrator was aligned
/// with the vehicle's speed, over an estimation window [t0, t1] (s), with initial tilt β₀ and
/// North speed V_N (constant; the level frame's turn V_N/R is a tilt rate too, cancelled by the
/// aligned integrator in integral modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasResponse {
    /// Mean β over the window (rad).
    pub tilt_mean_rad: f64,
    /// Integral modes: V̂_N at the run's end (m/s), `V_N + R·κ·x(t_end)`.
    pub velocity_estimate_m_s: Option<f64>,
    /// Integral modes with ε > 0: the limit V̂_N → V_N + R·b.
    pub velocity_limit_m_s: Option<f64>,
    /// Integral mode (ε = 0): amplitude √(β₀² + (b/ω_s)²) of the Schuler oscillation (rad).
    pub schuler_tilt_amplitude_rad: Option<f64>,
}

/// With `start` = (β₀, x₀) the free transient's initial state (the initial tilt, less the
/// forced response's start values, [`super::response::forced_response_at`]); V̂ at the run's end `end_s`.
pub fn bias_response(
    m: &LoopModel,
    b_rad_s: f64,
    start: (f64, f64),
    north_speed_m_s: f64,
    window_s: (f64, f64),
    end_s: f64,
    mode: Mode,
) -> BiasResponse {
    let beta0_rad = start.0;
    let integral = mode.has_integrator() && m.kappa_per_s2 > 0.0;
    let d = if integral { b_rad_s } else { b_rad_s + north_speed_m_s / EARTH_RADIUS_M };
    let (t0, t1) = window_s;
    let (_, x0) = constant_rate_response_from(m, d, start, t0);
    let (_, x1) = constant_rate_response_from(m, d, start, t1);
    let (_, x_end) = constant_rate_response_from(m, d, start, end_s);
    BiasResponse {
        tilt_mean_rad: (x1 - x0) / (t1 - t0),
        velocity_estimate_m_s: integral
            .then_some(north_speed_m_s + EARTH_RADIUS_M * m.kappa_per_s2 * x_end),
        velocity_limit_m_s: (integral && m.eps_per_s > 0.0)
            .then_some(north_speed_m_s + EARTH_RADIUS_M * b_rad_s),
        schuler_tilt_amplitude_rad: (integral && m.eps_per_s == 0.0)
            .then(|| beta0_rad.hypot(b_rad_s / m.kappa_per_s2.sqrt())),
    }
}
