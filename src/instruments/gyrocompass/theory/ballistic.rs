//! The gyro-compass after a speed or course change (docs/gyrocompass.md#after-a-manoeuvre):
//! the ballistic deflection, the settle point's move, the swing the difference leaves, and
//! the linear response to the prescribed manoeuvre.
//!
//! During the manoeuvre the North specific force f_N = dV_N/dt drives the α̇ equation's
//! −(P/H)·f_N/g term: integrated over a manoeuvre short against the period it turns the spin
//! axis by Δα_b = −(P/H)·ΔV_N/g, while the settle point moves by the change of the speed error
//! (≈ −ΔV_N/(R·ω_N)). The two are equal when P/H = g/(R·ω_N), the Schuler tuning: the compass
//! then goes straight to its new settle point without a swing. Otherwise it swings about the
//! new settle point from the residual offset. For a manoeuvre of any length the equations
//! below are integrated along the trajectory ([`linear_response`]). No MuJoCo here.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2, deg};
use crate::instruments::gyrocompass::theory::forms::{Design, Forms, LevelRates};
pub use crate::instruments::gyrocompass::theory::manoeuvre::ManoeuvreForms;
use crate::instruments::gyrocompass::theory::swing::FreeSwing;
use std::f64::consts::PI;

/// Where the compass's equations exact in the azimuth ([`rates`]) are at rest on a straight
/// course: (α, θ) with α̇ = θ̇ = 0 (rad). From α̇ = 0 the tilt
/// θ = (ω_U − (P/H)·f_∥/g)/(P/H + ω_N·cos α + ω_E·sin α); from θ̇ = 0
/// |ω_h|·sin(α − δ) = d·θ − (P/H)·(θ + f_∥/g)·f_⊥/g, δ = atan2(ω_E, ω_N) (the speed error's
/// exact form); eight fixed-point sweeps from α = δ (the f terms are ~1e-4 of the rest, so
/// each sweep gains four digits).
pub fn settle_point(d: &Design, w: &LevelRates) -> (f64, f64) {
    let (ph, dh) = (d.pendulous_n_m / d.h_n_m_s, d.damping_n_m_rad / d.h_n_m_s);
    let wh = w.north_rad_s.hypot(w.east_rad_s);
    let delta = w.east_rad_s.atan2(w.north_rad_s);
    let (mut alpha, mut theta) = (delta, 0.0);
    for _ in 0..8 {
        let (f_along, f_across) = along_across(w, alpha);
        let (sa, ca) = alpha.sin_cos();
        theta = (w.up_rad_s - ph * f_along) / (ph + w.north_rad_s * ca + w.east_rad_s * sa);
        alpha = delta + ((dh * theta - ph * (theta + f_along) * f_across) / wh).asin();
    }
    (alpha, theta)
}

/// The specific force along the spin axis' horizontal direction (sin α, cos α) and across it
/// (cos α, −sin α), over g.
fn along_across(w: &LevelRates, alpha: f64) -> (f64, f64) {
    let (sa, ca) = alpha.sin_cos();
    let (f_n, f_e) = (w.north_specific_force_m_s2 / G_M_S2, w.east_specific_force_m_s2 / G_M_S2);
    (f_e * sa + f_n * ca, f_e * ca - f_n * sa)
}

/// The state's rates of the compass's equations exact in α, small in θ, with the sphere's
/// inertias, the apparent vertical and the liquid's drag against a case turning at
/// `case_yaw_rad_s` (clockwise from above) (docs/gyrocompass.md#after-a-manoeuvre):
///
/// ```text
/// A·θ̈ + c·θ̇ + H·(α̇ − ω_U + θ·(ω_N·cos α + ω_E·sin α)) = −P·(θ + f_∥/g)
/// C·α̈ + c·α̇ − H·(θ̇ + ω_E·cos α − ω_N·sin α) = D·θ − P·(θ + f_∥/g)·f_⊥/g + c·ψ̇
/// ```
///
/// f_∥ along the spin axis' horizontal direction, f_⊥ across it: the pendulum hangs along the
/// specific force, so in a turn the centripetal acceleration f_⊥ leans it and its torque
/// P·(θ + f_∥/g) gets a part about the vertical. State [α, θ, α̇, θ̇] with A·C > 0; in the
/// gyroscopic limit (A·C = 0) the two first-order equations for [α, θ] (α̇, θ̇ from the
/// 2 × 2 system the two make with A = C = 0; the last two entries unused).
pub fn rates(d: &Design, w: &LevelRates, case_yaw_rad_s: f64, x: &[f64; 4]) -> [f64; 4] {
    let (h, p, c) = (d.h_n_m_s, d.pendulous_n_m, d.viscous_n_m_s_rad);
    let (a_in, c_in) = (d.tilt_inertia_kg_m2, d.azimuth_inertia_kg_m2);
    let [alpha, theta, alpha_d, theta_d] = *x;
    let (sa, ca) = alpha.sin_cos();
    let (f_along, f_across) = along_across(w, alpha);
    let pend = p * (theta + f_along);
    // E: −P·(θ + f_∥/g) − H·(θ·(ω_N·cos α + ω_E·sin α) − ω_U) = A·θ̈ + c·θ̇ + H·α̇ = r1.
    let r1 = -pend - h * (theta * (w.north_rad_s * ca + w.east_rad_s * sa) - w.up_rad_s);
    // U: D·θ − P·(θ + f_∥/g)·f_⊥/g + c·ψ̇ + H·(ω_E·cos α − ω_N·sin α) = C·α̈ + c·α̇ − H·θ̇ = r2.
    let r2 = d.damping_n_m_rad * theta - pend * f_across
        + c * case_yaw_rad_s
        + h * (w.east_rad_s * ca - w.north_rad_s * sa);
    if a_in * c_in == 0.0 {
        // H·α̇ + c·θ̇ = r1, −H·θ̇ + c·α̇ = r2.
        let det = h * h + c * c;
        return [(h * r1 + c * r2) / det, (c * r1 - h * r2) / det, 0.0, 0.0];
    }
    [
        alpha_d,
        theta_d,
        (r2 - c * alpha_d + h * theta_d) / c_in,
        (r1 - c * theta_d - h * alpha_d) / a_in,
    ]
}

/// The state [α, θ, α̇, θ̇] at `nodes`' last time after starting at rest at `start` (α, θ)
/// on the first, the equations [`rates`] integrated by RK4 with the level frame's rates and
/// the case's yaw rate `along(t)` from the prescribed trajectory. `nodes`: ascending times
/// that include every break of the trajectory's acceleration or turn rate (between them it is
/// smooth); each interval is cut into equal steps no longer than `step_s`.
pub fn linear_response(
    d: &Design,
    along: &dyn Fn(f64) -> (LevelRates, f64),
    nodes: &[f64],
    start: (f64, f64),
    step_s: f64,
) -> [f64; 4] {
    let mut x = [start.0, start.1, 0.0, 0.0];
    for pair in nodes.windows(2) {
        if pair[1] > pair[0] {
            let n = ((pair[1] - pair[0]) / step_s).ceil().max(1.0) as usize;
            x = rk4(d, along, (pair[0], pair[1], n), x, &mut |_| ());
        }
    }
    x
}

/// `n` RK4 steps of [`rates`] over [lo, hi] from `x`, the stages kept inside the interval
/// (the trajectory may break at its ends); `visit` sees the state at the start of each step.
fn rk4(
    d: &Design,
    along: &dyn Fn(f64) -> (LevelRates, f64),
    (lo, hi, n): (f64, f64, usize),
    mut x: [f64; 4],
    visit: &mut dyn FnMut(&[f64; 4]),
) -> [f64; 4] {
    let plus = |x: &[f64; 4], k: &[f64; 4], h: f64| std::array::from_fn(|i| x[i] + h * k[i]);
    let h = (hi - lo) / n as f64;
    let inside = |t: f64| t.clamp(lo + 1e-9 * h, hi - 1e-9 * h);
    let f = |t: f64, s: &[f64; 4]| {
        let (w, r) = along(inside(t));
        rates(d, &w, r, s)
    };
    for i in 0..n {
        visit(&x);
        let t = lo + i as f64 * h;
        let k1 = f(t, &x);
        let k2 = f(t + 0.5 * h, &plus(&x, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &plus(&x, &k2, 0.5 * h));
        let k4 = f(t + h, &plus(&x, &k3, h));
        x = std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]));
    }
    x
}

/// The swing's part of the state `x` at `t_s` after the manoeuvre: the nutation the
/// manoeuvre's jerks excite (at ≈ H/√(A·C), 51 rad/s in the rig's model; its angles ~1e-6
/// rad, but its rates as large as the swing's) averaged out over one of its periods, the
/// mean of 20 equally spaced states (exact for a sinusoid) — the slow motion's mean over
/// that period is its value at the middle. Returns (the middle's time after `t_s`, the mean
/// state); in the gyroscopic limit, the state itself with its rates.
fn swing_part(
    d: &Design,
    along: &dyn Fn(f64) -> (LevelRates, f64),
    t_s: f64,
    x: [f64; 4],
) -> (f64, [f64; 4]) {
    let nutation_s = 2.0 * PI * (d.tilt_inertia_kg_m2 * d.azimuth_inertia_kg_m2).sqrt() / d.h_n_m_s;
    if nutation_s == 0.0 {
        let (w, r) = along(t_s);
        let v = rates(d, &w, r, &x);
        return (0.0, [x[0], x[1], v[0], v[1]]);
    }
    let mut sum = [0.0; 4];
    rk4(d, along, (t_s, t_s + nutation_s, 20), x, &mut |s| {
        (0..4).for_each(|i| sum[i] += s[i] / 20.0)
    });
    (0.5 * nutation_s - 0.5 * nutation_s / 20.0, sum)
}

/// The integration step for [`linear_response`] (s): a 20th of the nutation's period
/// 2π·√(A·C)/H (ω·dt ≈ 0.3, where RK4's amplitude error is (ω·dt)⁶/144 per step), at most a
/// 5000th of the swing's `period_s`.
pub fn response_step_s(d: &Design, period_s: f64) -> f64 {
    let nutation_s = 2.0 * PI * (d.tilt_inertia_kg_m2 * d.azimuth_inertia_kg_m2).sqrt() / d.h_n_m_s;
    let swing = period_s / 5000.0;
    if nutation_s > 0.0 { (nutation_s / 20.0).min(swing) } else { swing }
}

/// The ratio (P/H)·R·ω_N/g of the ballistic deflection to the settle point's move: 1 for a
/// compass Schuler-tuned where it is.
pub fn schuler_ratio(d: &Design, w: &LevelRates) -> f64 {
    d.pendulous_n_m / d.h_n_m_s * EARTH_RADIUS_M * w.north_rad_s / G_M_S2
}

/// The manoeuvre's closed forms for the compass `d`: `before`/`after` the level frame's
/// rates just before `start_s` and at `end_s`; `along` and `nodes` the trajectory for
/// [`linear_response`]; `dv_north_m_s` the North speed's change.
pub fn manoeuvre_forms(
    d: &Design,
    (before, after): (&LevelRates, &LevelRates),
    along: &dyn Fn(f64) -> (LevelRates, f64),
    nodes: &[f64],
    dv_north_m_s: f64,
) -> ManoeuvreForms {
    let (f0, f1) = (Forms::new(d, before), Forms::new(d, after));
    let (start_s, end_s) = (nodes[0], nodes[nodes.len() - 1]);
    let period_s = 2.0 * PI / f1.damped_rad_s;
    let ballistic = deg(d.pendulous_n_m / d.h_n_m_s * dv_north_m_s / G_M_S2);
    let settle_change = f1.heading_error_deg() - f0.heading_error_deg();
    let s0 = settle_point(d, before);
    let s1 = settle_point(d, after);
    let end = linear_response(d, along, nodes, s0, response_step_s(d, period_s));
    // The free swing from the swing's part of the end state (azimuth and its rate), taken
    // back to the end from the middle of the nutation period it is averaged over.
    let (mid_s, slow) = swing_part(d, along, end_s, end);
    let at_mid = f1.swing(d, after, (slow[0] - s1.0, 0.0));
    let sigma = at_mid.decay_per_s;
    let at_mid =
        FreeSwing { sin_rad: (slow[2] + sigma * at_mid.cos_rad) / at_mid.freq_rad_s, ..at_mid };
    let swing = at_mid.shifted(-mid_s);
    let (t1, x1) = swing.first_extreme();
    ManoeuvreForms {
        start_s,
        end_s,
        duration_over_period: (end_s - start_s) / period_s,
        schuler_ratio: schuler_ratio(d, before),
        north_speed_change_m_s: dv_north_m_s,
        ballistic_deflection_deg: ballistic,
        settle_change_deg: settle_change,
        short_residual_deg: ballistic - settle_change,
        deflection_deg: -deg(swing.cos_rad + s1.0 - s0.0),
        settle_heading_error_deg: -deg(s1.0),
        residual_deg: -deg(swing.cos_rad),
        swing_amplitude_deg: deg(swing.amplitude_rad()),
        first_extreme_deg: -deg(x1),
        first_extreme_after_s: t1,
        max_departure_deg: -deg(swing.largest_rad()),
        swing_ratio: f1.swing_ratio(),
        period_s,
    }
}
