//! Horizontal-correction laws: the torque on the outer gimbal axis from the sensor reading.
//!
//! `M = −(k_i·∫s dt + k·s)` with `k = ε·H` (docs/physics.md#the-correction-loop): positional `k_i = 0`, integral `k = 0`,
//! integral-positional both. Divided by H this is the paper's eq. (1)–(2):
//! `β̇ = −ε·s − (k_i/H)·∫s dt` (M about the outer axis precesses H in elevation).

use crate::config::scenario::{Correction, Mode};
use crate::theory::gains::{integral_for_velocity_rad_s, specific_gains, velocity_from_integral_m_s};

#[derive(Debug, Clone)]
pub struct Controller {
    pub mode: Mode,
    /// k = ε·H (N·m/rad).
    pub k_n_m_rad: f64,
    /// k_i (N·m/(rad·s)).
    pub ki_n_m_rad_s: f64,
    /// k_i/H (1/s²).
    pub ki_over_h_per_s2: f64,
    /// ∫s dt (rad·s).
    pub integral_rad_s: f64,
    /// The last torque commanded (N·m).
    pub torque_n_m: f64,
}

impl Controller {
    pub fn new(c: &Correction, h_n_m_s: f64) -> Controller {
        let (eps, kih) = specific_gains(c);
        Controller {
            mode: c.mode,
            k_n_m_rad: eps * h_n_m_s,
            ki_n_m_rad_s: kih * h_n_m_s,
            ki_over_h_per_s2: kih,
            integral_rad_s: 0.0,
            torque_n_m: 0.0,
        }
    }

    /// Advances the integrator by one step with reading `s` and returns the torque (N·m).
    #[inline]
    pub fn update(&mut self, s_rad: f64, dt_s: f64) -> f64 {
        if self.mode.has_integrator() {
            self.integral_rad_s += s_rad * dt_s;
        }
        self.torque_n_m = -(self.ki_n_m_rad_s * self.integral_rad_s + self.k_n_m_rad * s_rad);
        self.torque_n_m
    }

    /// Starts the integrator aligned with a known North speed (V̂_N = V), as an instrument
    /// initialised with the vehicle's speed; no effect without an integrator.
    pub fn align_velocity(&mut self, north_speed_m_s: f64) {
        if self.mode.has_integrator() && self.ki_over_h_per_s2 > 0.0 {
            self.integral_rad_s = integral_for_velocity_rad_s(self.ki_over_h_per_s2, north_speed_m_s);
        }
    }

    /// V̂_N = R·(k_i/H)·∫s dt (m/s), [`velocity_from_integral_m_s`].
    pub fn velocity_estimate_m_s(&self) -> Option<f64> {
        self.mode
            .has_integrator()
            .then(|| velocity_from_integral_m_s(self.ki_over_h_per_s2, self.integral_rad_s))
    }
}
