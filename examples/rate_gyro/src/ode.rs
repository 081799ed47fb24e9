//! The simplified model: the gimbal's one equation, I·θ̈ + c·θ̇ + k·θ = H·(ω·cos θ − ω_y·sin θ)
//! (`theory`), integrated by RK4 at the run's timestep on the scenario's trajectory (the case's
//! rates ω_y(t), ω(t) as the rig drives it, `theory::case_rates_rad_s`), sampled at the run's
//! observation times. What it leaves out, against the multibody run: the case's angular
//! acceleration about the gimbal axis, the bodies' products of rates (their inertias differ
//! about the three axes), and the rotor's speed changing relative to the gimbal as it turns.

use crate::plant::Params;
use crate::theory::{case_rates_rad_s, steady_deflection_rad};
use gyro_rig::motion::DeckMotion;

/// The deflection (rad) at the sample times `t_s`, from rest at the steady deflection of the
/// input rate at t = 0 (as the multibody run starts), stepped by `dt_s`.
pub fn deflection(p: &Params, motion: &DeckMotion, dt_s: f64, t_s: &[f64]) -> Vec<f64> {
    let (i, c, k, h) = (p.inertia_kg_m2, p.damping_n_m_s_rad, p.stiffness_n_m_rad, p.h_n_m_s);
    let accel = |t: f64, th: f64, w: f64| {
        let (wy, wz) = case_rates_rad_s(motion, t);
        (h * (wz * th.cos() - wy * th.sin()) - c * w - k * th) / i
    };
    let mut x = (steady_deflection_rad(p, case_rates_rad_s(motion, 0.0)), 0.0);
    let mut t = 0.0;
    let mut out = Vec::with_capacity(t_s.len());
    let mut steps = 0u64;
    for &ts in t_s {
        // Integer steps to the sample (the run samples on its step grid).
        let target = (ts / dt_s).round() as u64;
        while steps < target {
            let (th, w) = x;
            let k1 = (w, accel(t, th, w));
            let k2 = (
                w + 0.5 * dt_s * k1.1,
                accel(t + 0.5 * dt_s, th + 0.5 * dt_s * k1.0, w + 0.5 * dt_s * k1.1),
            );
            let k3 = (
                w + 0.5 * dt_s * k2.1,
                accel(t + 0.5 * dt_s, th + 0.5 * dt_s * k2.0, w + 0.5 * dt_s * k2.1),
            );
            let k4 = (w + dt_s * k3.1, accel(t + dt_s, th + dt_s * k3.0, w + dt_s * k3.1));
            x.0 += dt_s / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            x.1 += dt_s / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            steps += 1;
            t = steps as f64 * dt_s;
        }
        out.push(x.0);
    }
    out
}
