//! The correction loop's specific gains, and what its integrator measures.
//!
//! The law `M = −(k_i·∫s dt + k·s)` divided by H is the paper's eq. (1)–(2) with the specific
//! gains ε = k/H (1/s) and κ = k_i/H (1/s²): positional κ = 0, integral ε = 0,
//! integral-positional both, none neither.
//!
//! With Schuler tuning the integrator holds the torque that turns H with the level frame,
//! −H·V_N/R, so it measures the North speed: `V̂_N = R·κ·∫s dt` (see `docs/physics.md`).

use crate::base::units::EARTH_RADIUS_M;
use crate::config::scenario::Correction;

/// (ε, κ) of a scenario's correction: ε = k/H in 1/s, κ = k_i/H in 1/s² (the mapping lives
/// with the keys, [`Correction::specific_gains`]).
pub fn specific_gains(c: &Correction) -> (f64, f64) {
    c.specific_gains()
}

/// North speed measured by an integrator state `∫s dt` (rad·s): `V̂_N = R·κ·∫s dt` (m/s).
#[inline]
pub fn velocity_from_integral_m_s(kappa_per_s2: f64, integral_rad_s: f64) -> f64 {
    EARTH_RADIUS_M * kappa_per_s2 * integral_rad_s
}

/// The integrator state that measures a North speed (the inverse of
/// [`velocity_from_integral_m_s`]); 0 without an integral gain.
pub fn integral_for_velocity_rad_s(kappa_per_s2: f64, north_speed_m_s: f64) -> f64 {
    if kappa_per_s2 > 0.0 { north_speed_m_s / (EARTH_RADIUS_M * kappa_per_s2) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::{IntegralGain, Mode};

    fn correction(mode: Mode) -> Correction {
        Correction {
            mode,
            epsilon_per_s: 0.2,
            integral_gain: IntegralGain::PerS2(3e-6),
            ..Correction::default()
        }
    }

    /// Each mode keeps exactly the terms of its law.
    #[test]
    fn modes_keep_their_terms() {
        assert_eq!(specific_gains(&correction(Mode::None)), (0.0, 0.0));
        assert_eq!(specific_gains(&correction(Mode::Positional)), (0.2, 0.0));
        assert_eq!(specific_gains(&correction(Mode::IntegralPositional)), (0.2, 3e-6));
        assert_eq!(specific_gains(&correction(Mode::Integral)), (0.0, 3e-6));
    }

    /// The velocity read-out and its inverse agree to round-off, and no gain measures nothing.
    #[test]
    fn velocity_round_trip() {
        let kappa = 9.81 / 6.371e6;
        let i = integral_for_velocity_rad_s(kappa, 100.0);
        assert!((velocity_from_integral_m_s(kappa, i) - 100.0).abs() < 1e-12);
        assert_eq!(integral_for_velocity_rad_s(0.0, 100.0), 0.0);
    }
}
