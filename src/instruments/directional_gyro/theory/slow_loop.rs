//! The correction loop on the slow time scale: the tilt β of H and the integrator's state x
//! (∫s dt, measured from its aligned start) under constant tilt rates and reading offsets, with
//! the gains the rolling deck and the gimbals leave the loop (docs/physics.md#the-slow-loop):
//!
//! `β̇ = λ·β − η·(ε·s + κ·x) + d`,  `ẋ = s`,  `s = γ·β + s₀`.
//!
//! The paper's loop is η = γ = 1, λ = 0, s₀ = 0. Solved exactly: the matrix exponential of the
//! augmented linear system (β, x, 1).

use nalgebra::{Matrix3, Vector3};

/// The slow loop's coefficients; see the module's equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowLoop {
    /// ε = k/H (1/s).
    pub eps_per_s: f64,
    /// κ = k_i/H (1/s²).
    pub kappa_per_s2: f64,
    /// η: the correction torque's effect on β per unit of the linear loop's (1 in the paper).
    pub torque_gain: f64,
    /// γ: the reading's change per unit change of β (1 in the paper).
    pub reading_gain: f64,
    /// λ: the tilt rate per unit tilt (1/s) (0 in the paper).
    pub tilt_coupling_per_s: f64,
    /// d: the constant tilt rate (rad/s).
    pub tilt_rate_rad_s: f64,
    /// s₀: the constant part of the reading at β = 0 (rad).
    pub reading_offset_rad: f64,
}

impl SlowLoop {
    /// The paper's loop with gains ε, κ under a constant tilt rate d (rad/s).
    pub fn plain(eps_per_s: f64, kappa_per_s2: f64, tilt_rate_rad_s: f64) -> SlowLoop {
        SlowLoop {
            eps_per_s,
            kappa_per_s2,
            torque_gain: 1.0,
            reading_gain: 1.0,
            tilt_coupling_per_s: 0.0,
            tilt_rate_rad_s,
            reading_offset_rad: 0.0,
        }
    }

    /// The augmented system matrix A of `d/dt (β, x, 1) = A·(β, x, 1)`.
    fn matrix(&self) -> Matrix3<f64> {
        let (eta, gamma, s0) = (self.torque_gain, self.reading_gain, self.reading_offset_rad);
        Matrix3::new(
            self.tilt_coupling_per_s - eta * self.eps_per_s * gamma,
            -eta * self.kappa_per_s2,
            self.tilt_rate_rad_s - eta * self.eps_per_s * s0,
            gamma,
            0.0,
            s0,
            0.0,
            0.0,
            0.0,
        )
    }

    /// (β, x) at time t (s) from `start` = (β, x) at t = 0.
    pub fn state_at(&self, start: (f64, f64), t_s: f64) -> (f64, f64) {
        let y = (self.matrix() * t_s).exp() * Vector3::new(start.0, start.1, 1.0);
        (y.x, y.y)
    }

    /// The reading s = γ·β + s₀ at tilt β (rad).
    pub fn reading_rad(&self, beta_rad: f64) -> f64 {
        self.reading_gain * beta_rad + self.reading_offset_rad
    }

    /// Mean β over [t0, t1] from `start` (rad): ẋ = γβ + s₀, so ∫β = (Δx − s₀·Δt)/γ.
    pub fn tilt_mean_rad(&self, start: (f64, f64), (t0, t1): (f64, f64)) -> f64 {
        let (_, x0) = self.state_at(start, t0);
        let (_, x1) = self.state_at(start, t1);
        (x1 - x0 - self.reading_offset_rad * (t1 - t0)) / (self.reading_gain * (t1 - t0))
    }

    /// The pure integral loop's (ε = 0) oscillation about its equilibrium at time t from
    /// `start`: its amplitude √((β − β*)² + (β̇/ω)²) (rad), ω² = η·κ·γ, with β* = −s₀/γ. `None`
    /// with ε > 0 or without κ.
    pub fn oscillation_amplitude_rad(&self, start: (f64, f64), t_s: f64) -> Option<f64> {
        if self.eps_per_s != 0.0 || self.kappa_per_s2 <= 0.0 {
            return None;
        }
        let omega = (self.torque_gain * self.kappa_per_s2 * self.reading_gain).sqrt();
        let (beta, x) = self.state_at(start, t_s);
        let rate = self.tilt_coupling_per_s * beta - self.torque_gain * self.kappa_per_s2 * x
            + self.tilt_rate_rad_s;
        let equilibrium = -self.reading_offset_rad / self.reading_gain;
        Some((beta - equilibrium).hypot(rate / omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against hand solutions: positional (κ = 0) β = (d/ε)(1 − e^{−εt}); the Schuler loop with
    /// a reading offset s₀ oscillates about β* = −s₀ at ω = √κ; a tilt coupling λ grows the
    /// oscillation at λ/2. The matrix exponential is exact to ~1e-12 relative here.
    #[test]
    fn matches_hand_solutions() {
        let d = -4.6e-6;
        let pos = SlowLoop::plain(0.1, 0.0, d);
        for t in [1.0, 10.0, 100.0] {
            let (b, _) = pos.state_at((0.0, 0.0), t);
            let want = d / 0.1 * (1.0 - (-0.1 * t).exp());
            assert!((b - want).abs() < 1e-9 * want.abs(), "t = {t}: {b} vs {want}");
        }
        let k: f64 = 1.54e-6;
        let w = k.sqrt();
        let s0 = -1.0e-6;
        let sch = SlowLoop { reading_offset_rad: s0, ..SlowLoop::plain(0.0, k, d) };
        for t in [300.0, 1700.0, 4000.0] {
            let (b, x) = sch.state_at((0.0, 0.0), t);
            // β̈ = −κ(β + s₀) from β(0) = 0, β̇(0) = d: β = −s₀(1 − cos ωt) + (d/ω) sin ωt.
            let want = -s0 * (1.0 - (w * t).cos()) + d / w * (w * t).sin();
            assert!((b - want).abs() < 1e-9 * (d / w).abs(), "t = {t}: {b} vs {want}");
            // x = (d − β̇)/κ.
            let rate = -s0 * w * (w * t).sin() + d * (w * t).cos();
            assert!((x - (d - rate) / k).abs() < 1e-9 * (d / k).abs(), "t = {t}: {x}");
        }
        // λ = 1e-7 1/s: the amplitude grows by e^{λt/2}; the amplitude's definition leaves out
        // the growth within a cycle, a relative error of order (λ/2)/ω = 4e-5: bound 1e-4.
        let grow = SlowLoop { tilt_coupling_per_s: 1e-7, ..SlowLoop::plain(0.0, k, 0.0) };
        let a0 = grow.oscillation_amplitude_rad((1e-3, 0.0), 0.0).unwrap();
        let a1 = grow.oscillation_amplitude_rad((1e-3, 0.0), 1e4).unwrap();
        assert!((a1 / a0 - (0.5e-7 * 1e4f64).exp()).abs() < 1e-4, "{}", a1 / a0);
    }
}
