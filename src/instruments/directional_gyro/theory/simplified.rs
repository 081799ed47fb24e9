//! The paper's simplified equations (eq. 1–2, with the transport rate), integrated with RK4.
//!
//! State `x = (α, β, I)`, `I = ∫s dt`. With the correction torque per unit H
//! `m = M/H = −(ε·s + κ·I)` acting about the deck normal `n` (level frame, H ≈ North):
//!
//! - `β̇ = m·n_U + V_N/R` — the torque erects H; the level frame turns at V_N/R about East
//!   (paper eq. 2: β̇ = −(k/H)·s + V/R);
//! - `α̇ = m·n_E + Ω_v` — the part of the torque about the tilted outer axis that lies
//!   across H precesses it in azimuth (paper eq. 1, α̇ ≈ β̇_corr·φ for small roll), plus the
//!   level frame's turn about the vertical, Ω_E·sin(lat) + V_E·tan(lat)/R (removed by latitude
//!   compensation);
//! - `İ = s`, with the ideal sensor `s = β + W_N/g` (`W_N` the North acceleration of the gimbal
//!   centre from the same motion law as the multibody run).
//!
//! It leaves out everything the multibody model adds: nutation, bearing damping, pendulum
//! dynamics, the sensor's sampling delay, finite gimbal angles.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2, rad};
use crate::config::resolve::Resolved;
use crate::estimate::drift::{self, Estimates};
use crate::instruments::directional_gyro::theory::analytic::LoopModel;
use crate::instruments::directional_gyro::theory::gains::{
    integral_for_velocity_rad_s, velocity_from_integral_m_s,
};
use crate::motion::{DeckMotion, chain_rates, deck_rotation};
use nalgebra::Vector3;

/// Integration step of the simplified model (s): RK4 at σ·dt = 0.01 for σ = 1 rad/s has a
/// relative error ~(σ·dt)⁴/120 ≈ 1e-10; capped so fast rolling still gets ≥ 100 steps per period.
pub const DT_S: f64 = 0.01;

/// Result of a simplified-model run.
#[derive(Debug, Clone)]
pub struct SimplifiedOutput {
    pub t_s: Vec<f64>,
    pub alpha_rad: Vec<f64>,
    pub beta_rad: Vec<f64>,
    pub estimates: Option<Estimates>,
    pub velocity_estimate_m_s: Option<f64>,
    pub steps: u64,
}

struct Model<'a> {
    motion: &'a DeckMotion,
    eps: f64,
    kappa: f64,
    earth_vertical_rad_s: f64,
    /// A constant tilt rate added to β̇ (rad/s): 0 for the paper's equations.
    tilt_rate_rad_s: f64,
}

impl Model<'_> {
    /// North acceleration of the gimbal centre in the level frame and the deck normal.
    fn drive(&self, t: f64) -> (f64, Vector3<f64>) {
        let m = self.motion;
        // Pitch and roll as the deck moves them (the roll with a coordinated turn's bank).
        let [(th, thd, thdd), (ph, phd, phdd), _] = m.coordinates(t);
        let (psi, psid, psidd) = m.heading_at(t);
        let q = [psi, th, ph];
        let (w, wd) = chain_rates(&q, &[psid, thd, phd], &[psidd, thdd, phdd]);
        let r = deck_rotation(q[0], q[1], q[2]);
        let arm = r * Vector3::new(0.0, 0.0, m.offset_m);
        // a = ω̇ × r + ω × (ω × r) for the offset arm, plus the vehicle's acceleration along
        // its track (in a turn, its centripetal part too).
        let a_north = (wd.cross(&arm) + w.cross(&w.cross(&arm))).y + m.north_accel_m_s2(t);
        (a_north, r * Vector3::z())
    }

    fn rhs(&self, t: f64, x: &Vector3<f64>) -> Vector3<f64> {
        let (a_north, n) = self.drive(t);
        let s = x.y + a_north / G_M_S2;
        let m = -(self.eps * s + self.kappa * x.z);
        let v_north = self.motion.north_speed_m_s(t);
        Vector3::new(
            m * n.x + self.earth_vertical_rad_s,
            m * n.z + v_north / EARTH_RADIUS_M + self.tilt_rate_rad_s,
            s,
        )
    }
}

/// Runs the simplified model of a scenario over its duration.
pub fn run(s: &Resolved) -> SimplifiedOutput {
    run_with_tilt_rate(s, 0.0)
}

/// The same with a constant tilt rate b added to β̇ (rad/s), e.g. the multibody model's gimbal
/// rectification, to see what the loop makes of it.
pub fn run_with_tilt_rate(s: &Resolved, tilt_rate_rad_s: f64) -> SimplifiedOutput {
    let motion = DeckMotion::of(s);
    let lm = LoopModel::of(&s.correction);
    let earth_vertical =
        crate::instruments::directional_gyro::theory::analytic::course_level_rate_seen_rad_s(
            &s.vehicle,
            s.deck.heading_deg,
            &s.correction,
        );
    let model = Model {
        motion: &motion,
        eps: lm.eps_per_s,
        kappa: lm.kappa_per_s2,
        earth_vertical_rad_s: earth_vertical,
        tilt_rate_rad_s,
    };
    // The fastest component's period sets the step.
    let dt = match motion.frequencies_rad_s().iter().copied().reduce(f64::max) {
        Some(w) => DT_S.min(2.0 * std::f64::consts::PI / w / 100.0),
        None => DT_S,
    };
    let n = (s.span.duration_s / dt).round() as u64;
    let every = ((1.0 / (s.outputs.record_hz * dt)).round() as u64).max(1);
    // Same initial state as the multibody rig: H level and North, the integrator aligned with
    // the initial North speed, tilted by gyro.initial_tilt_deg.
    let v0 = motion.north_speed_m_s(0.0);
    let i0 = integral_for_velocity_rad_s(lm.kappa_per_s2, v0);
    let mut x = Vector3::new(0.0, rad(s.plant.gyro.initial_tilt_deg), i0);
    let (mut t_s, mut alpha, mut beta) = (vec![0.0], vec![x.x], vec![x.y]);
    for i in 0..n {
        let t = i as f64 * dt;
        let k1 = model.rhs(t, &x);
        let k2 = model.rhs(t + 0.5 * dt, &(x + k1 * (0.5 * dt)));
        let k3 = model.rhs(t + 0.5 * dt, &(x + k2 * (0.5 * dt)));
        let k4 = model.rhs(t + dt, &(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        if (i + 1) % every == 0 {
            t_s.push((i + 1) as f64 * dt);
            alpha.push(x.x);
            beta.push(x.y);
        }
    }
    let end = n as f64 * dt;
    let integral = s.correction.mode.has_integrator();
    let estimates = drift::estimate_run(
        &t_s,
        &alpha,
        &beta,
        s.span.settle_s,
        end,
        &motion.frequencies_rad_s(),
        motion.is_recorded(),
        integral,
    );
    SimplifiedOutput {
        t_s,
        alpha_rad: alpha,
        beta_rad: beta,
        estimates,
        velocity_estimate_m_s: integral.then(|| velocity_from_integral_m_s(lm.kappa_per_s2, x.z)),
        steps: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::Scenario;
    use crate::instruments::directional_gyro::theory::analytic;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The simplified ODE (paper eq. 1–2, RK4, exact deck kinematics and W_N) against the
    /// heading-aware closed form, positional correction, at headings 0, 45°, 90°, 200°, phases
    /// 0, 90°, 135° and unequal amplitudes (2.9° pitch, 1.7° roll: the intercardinal
    /// (φ_m² − θ_m²)·sin 2ψ term is on). Error measured on the amplitude scale
    /// S = `drift_bound_rad_s` of the drift: largest 8.8e-4·S (ψ = 45°, Δ = 0: the
    /// second-order terms the closed form drops, ~θ_m²/2 = 1.3e-3); bound 3e-3·S, 3× that. Tilt
    /// amplitude: largest 0.25% off; bound 0.8%.
    #[test]
    fn simplified_ode_matches_closed_form_at_any_heading() {
        let text = include_str!("../../../../scenarios/paper-positional-phase0.toml");
        let mut worst: f64 = 0.0;
        for heading in [0.0, 45.0, 90.0, 200.0] {
            for phase in [0.0, 90.0, 135.0] {
                let sets = [
                    format!("motion.roll_phase_deg={phase}"),
                    format!("motion.heading_deg={heading}"),
                    "motion.roll_amplitude_deg=1.7".to_string(),
                    "sim.duration_s=130".to_string(),
                ];
                let s =
                    Scenario::from_toml(text, "paper-positional-phase0", &sets).unwrap().resolve();
                let m = LoopModel::of(&s.correction);
                let r = analytic::Rolling::single(&s.deck).expect("one harmonic");
                let d_cf = analytic::resolved_drift_rad_s(&s, &m);
                let t_cf = analytic::tilt_amplitude_rad(&m, &r);
                let scale = analytic::drift_bound_rad_s(&m, &r);
                let e = run(&s).estimates.unwrap();
                let (d_ode, t_ode) = (e.drift_rad_s, e.tilt_amplitude_rad);
                let err = (d_ode - d_cf).abs() / scale;
                worst = worst.max(err);
                println!(
                    "ψ = {heading}, Δ = {phase}: drift closed {d_cf:e}, ODE {d_ode:e} ({err:.2e} of scale); tilt closed {t_cf:e}, ODE {t_ode:e}"
                );
                assert!(
                    err < 3e-3,
                    "ψ = {heading}, Δ = {phase}: drift ODE {d_ode} vs closed form {d_cf}"
                );
                if t_cf > 1e-6 {
                    assert!(
                        rel(t_ode, t_cf) < 0.008,
                        "ψ = {heading}, Δ = {phase}: tilt ODE {t_ode} vs closed form {t_cf}"
                    );
                }
            }
        }
        println!("largest drift error {worst:.2e} of the scale");
    }
}
