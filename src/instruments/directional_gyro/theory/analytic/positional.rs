//! The paper's positional correction in closed form (eq. 3 and 5).

use super::model::Rolling;
use crate::base::units::G_M_S2;

/// Paper eq. (5), positional correction, ideal sensor, heading North: `−(A/2)·sin(Δ + γ₁)` (rad/s).
pub fn positional_drift_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let a = positional_drift_amplitude_rad_s(eps_per_s, r);
    -0.5 * a * (r.roll_phase_rad + positional_phase_rad(eps_per_s, r)).sin()
}

/// The amplitude A of paper eq. (5): `A = ε z_c θ_m φ_m σ³ / (g √(ε²+σ²))` (rad/s).
pub fn positional_drift_amplitude_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * r.roll_amp_rad * s.powi(3)
        / (G_M_S2 * (e * e + s * s).sqrt())
}

/// The phase γ₁ = atan(σ/ε) of paper eq. (5) (rad).
pub fn positional_phase_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    r.freq_rad_s.atan2(eps_per_s)
}

/// Paper eq. (3), positional correction, heading North: `ε z_c θ_m σ² / (g √(ε²+σ²))` (rad).
pub fn positional_tilt_amplitude_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * s * s / (G_M_S2 * (e * e + s * s).sqrt())
}
