//! The spin drive as a slip-type (induction or hysteresis) motor: a torque–speed curve instead
//! of the model's velocity servo (`gyro.spin_motor = "induction"`).
//!
//! Kloss's curve: with slip s = 1 − ω/ω_s (ω the rotor's speed relative to the housing, ω_s the
//! synchronous speed, here Ω), `T(s) = 2·T_k/(s/s_k + s_k/s)`: zero at synchronous speed, the
//! breakdown torque T_k at the breakdown slip s_k, falling off beyond. Near synchronous speed it
//! is a servo of stiffness `kv = dT/dω = 2·T_k/(s_k·ω_s)`, which is what enters the gimbal
//! rectification (docs/physics.md#the-spin-drive).
//!
//! MuJoCo applies it through the model's velocity actuator: with gain kv and bias −kv·ω, the
//! control `ω + T(ω)/kv` gives the force T(ω) at the step's start and, within the step, the
//! curve's tangent — the exact slope at synchronous speed.

/// Kloss's torque–speed curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InductionMotor {
    /// Breakdown (maximum) torque T_k (N·m).
    pub breakdown_torque_n_m: f64,
    /// Slip at the breakdown torque s_k.
    pub breakdown_slip: f64,
    /// Synchronous speed ω_s (rad/s).
    pub sync_speed_rad_s: f64,
}

impl InductionMotor {
    /// The scenario's induction motor synchronous at `sync_speed_rad_s` (Ω), or `None` for the
    /// servo.
    pub fn from_scenario(
        g: &crate::config::scenario::Gyro,
        sync_speed_rad_s: f64,
    ) -> Option<InductionMotor> {
        (g.spin_motor == crate::config::scenario::SpinMotorKind::Induction).then_some(
            InductionMotor {
                breakdown_torque_n_m: g.spin_motor_breakdown_torque_n_m,
                breakdown_slip: g.spin_motor_breakdown_slip,
                sync_speed_rad_s,
            },
        )
    }

    /// Torque (N·m) at rotor speed ω relative to the housing (rad/s).
    pub fn torque_n_m(&self, omega_rad_s: f64) -> f64 {
        let s = 1.0 - omega_rad_s / self.sync_speed_rad_s;
        if s == 0.0 {
            return 0.0;
        }
        let sk = self.breakdown_slip;
        2.0 * self.breakdown_torque_n_m / (s / sk + sk / s)
    }

    /// Stiffness at synchronous speed, −dT/dω = 2·T_k/(s_k·ω_s) (N·m·s/rad).
    pub fn stiffness_n_m_s_rad(&self) -> f64 {
        2.0 * self.breakdown_torque_n_m / (self.breakdown_slip * self.sync_speed_rad_s)
    }

    /// The spin actuator's control for a rotor turning at `omega_rad_s` relative to the housing:
    /// the velocity servo's set point that makes it deliver this motor's torque (the actuator's
    /// gain is the stiffness, set at configuration).
    #[inline]
    pub fn control(&self, omega_rad_s: f64) -> f64 {
        omega_rad_s + self.torque_n_m(omega_rad_s) / self.stiffness_n_m_s_rad()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curve: zero at synchronous speed, T_k at s_k (its maximum), odd in the slip, and
    /// its slope at synchronous speed the stiffness (finite difference, step 1e-3 rad/s).
    #[test]
    fn kloss_curve() {
        let m = InductionMotor {
            breakdown_torque_n_m: 0.01,
            breakdown_slip: 0.25,
            sync_speed_rad_s: 2500.0,
        };
        assert_eq!(m.torque_n_m(2500.0), 0.0);
        let at_sk = m.torque_n_m(2500.0 * 0.75);
        assert!((at_sk - 0.01).abs() < 1e-15, "{at_sk}");
        assert!(m.torque_n_m(2500.0 * 0.7) < at_sk && m.torque_n_m(2500.0 * 0.8) < at_sk);
        assert!((m.torque_n_m(2400.0) + m.torque_n_m(2600.0)).abs() < 1e-3 * m.torque_n_m(2400.0));
        let h = 1e-3;
        let slope = -(m.torque_n_m(2500.0 + h) - m.torque_n_m(2500.0 - h)) / (2.0 * h);
        assert!((slope / m.stiffness_n_m_s_rad() - 1.0).abs() < 1e-6, "{slope}");
    }
}
