//! The instrument's imperfections in closed form: rotor and housing offsets, bearing
//! friction, the spin drive's rectification.

use super::model::Rolling;
use crate::base::units::G_M_S2;

/// Instrument imperfections (docs/physics.md#instrument-imperfections), heading North,
/// leading order.
///
/// A rotor whose centre of mass sits `offset_m` along H (towards +H): its weight m·g makes a
/// torque −m·g·l about East, which turns H anticlockwise: `α̇ = −m·g·l/H` (rad/s). The deck's
/// rolling changes it only at relative order w²·ε²/(2(ε² + σ²)) (5e-7 for the paper's case).
pub fn rotor_offset_drift_rad_s(rotor_mass_kg: f64, offset_m: f64, h_n_m_s: f64) -> f64 {
    -rotor_mass_kg * G_M_S2 * offset_m / h_n_m_s
}

/// Dead band of positional correction with Coulomb friction `M_f` in the outer bearing: a torque
/// about the outer axis below M_f is held by the stuck bearing and precesses nothing, so the
/// loop stops where ε·H·|s| = M_f: `|β| = M_f/(ε·H)` (rad), on a still deck.
pub fn outer_friction_dead_band_rad(friction_n_m: f64, eps_per_s: f64, h_n_m_s: f64) -> f64 {
    friction_n_m / (eps_per_s * h_n_m_s)
}

/// Mean tilt rate (rad/s) of a free gyro whose housing's centre of mass sits `offset_m` along
/// its own z axis (mass m_h), on the rolling deck: the pendulous housing's torque −m_h·d·(z_h × f)
/// projected on the gimbal axes has the constant part
/// `β̇ = −m_h·d·(g + 2·z_c·σ²)·θ_m·φ_m·cos Δ/(2H)`.
pub fn housing_offset_tilt_rate_rad_s(
    housing_mass_kg: f64,
    offset_m: f64,
    h_n_m_s: f64,
    r: &Rolling,
) -> f64 {
    -housing_mass_kg
        * offset_m
        * (G_M_S2 + 2.0 * r.offset_m * r.freq_rad_s.powi(2))
        * r.pitch_amp_rad
        * r.roll_amp_rad
        * r.roll_phase_rad.cos()
        / (2.0 * h_n_m_s)
}

/// Drift (rad/s) of a pendulous housing held at a mean apparent tilt ⟨s⟩ (rad): its weight's
/// torque about the inner axis m_h·g·d·s turns H in azimuth, `α̇ = m_h·g·d·⟨s⟩/H`.
pub fn housing_offset_drift_rad_s(
    housing_mass_kg: f64,
    offset_m: f64,
    h_n_m_s: f64,
    mean_tilt_rad: f64,
) -> f64 {
    housing_mass_kg * G_M_S2 * offset_m * mean_tilt_rad / h_n_m_s
}

/// Mean tilt rate (rad/s) from Coulomb friction `M_f` in the inner bearing on the rolling deck:
/// the bearing turns at ≈ θ̇, so its torque is the square wave M_f·sign(θ̇), whose first
/// harmonic (4/π)·M_f replaces c_i·σ·θ_m in the damping term of
/// [`super::bias::rectification_tilt_rate_rad_s`]: `β̇ = −(2/π)·M_f·φ_m·sin Δ/H`.
pub fn inner_friction_tilt_rate_rad_s(friction_n_m: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    -(2.0 / std::f64::consts::PI) * friction_n_m * r.roll_amp_rad * r.roll_phase_rad.sin() / h_n_m_s
}

/// The spin drive's part of the gimbal rectification (rad/s): the roll turns the housing about
/// H at φ̇, and a drive of stiffness kv (rate a = kv/J) makes the rotor follow with
/// J·a/(a + p): the torque along H the outer gimbal supplies becomes (I_s + J·a/(a + p))·φ̈.
/// Its in-phase part adds J·a²/(a² + σ²) to I_s in [`super::bias::rectification_tilt_rate_rad_s`]'s inertia
/// term, its quadrature part acts as a damping J·a·σ²/(a² + σ²) along H in the damping term:
/// `β̇ = −(θ_m φ_m σ/2H)·J·(a²·σ·cos Δ + a·σ²·sin Δ)/(a² + σ²)`.
pub fn spin_drive_rectification_rate_rad_s(
    rotor_j_kg_m2: f64,
    kv_n_m_s_rad: f64,
    h_n_m_s: f64,
    r: &Rolling,
) -> f64 {
    let (s, d) = (r.freq_rad_s, r.roll_phase_rad);
    let a = kv_n_m_s_rad / rotor_j_kg_m2;
    -(r.pitch_amp_rad * r.roll_amp_rad * s / (2.0 * h_n_m_s))
        * rotor_j_kg_m2
        * (a * a * s * d.cos() + a * s * s * d.sin())
        / (a * a + s * s)
}
