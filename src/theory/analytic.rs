//! The paper's simplified model in closed form, derived for this rig's conventions (docs/physics.md#closed-forms).
//!
//! Linearised loop (paper eq. 1–2): `β̇ = −C(p)·s`, with `C(p) = ε + κ/p` (κ = k_i/H; positional
//! κ = 0, integral ε = 0), sensor `s = G(p)·(β + u)`, `u = W_N/g`. Pitching about the rolling
//! centre gives `W_N = −z_c·θ̈`, so `u = w·sin σt`, `w = z_c θ_m σ²/g`. Roll tilts the outer axis,
//! so the correction torque precesses H in azimuth: `α̇ = (M/H)·sin φ ≈ −C·s·φ`. For sinusoids
//! the constant part of a product is `½·Re(x̂·ŷ*)`, hence (complex amplitudes at p = iσ)
//!
//! `β̂ = −C G ŵ / (iσ + C G)`,  `(C s)^ = C G iσ ŵ / (iσ + C G)`,  `ω = −½·Re[(C s)^ · φ̂*]`,
//!
//! with `φ̂ = φ_m e^{iΔ}`. For positional correction and an ideal sensor (G = 1) this is the
//! paper's estimate (eq. 5): `ω = −(A/2)·sin(Δ + γ₁)`, `A = ε z_c θ_m φ_m σ³ / (g √(ε²+σ²))`,
//! `γ₁ = atan(σ/ε)`; and the tilt amplitude (eq. 3) `β_m = ε z_c θ_m σ² / (g √(ε²+σ²))`.
//! Sign: with α clockwise from North and θ, φ as in docs/conventions.md, pitch and roll in phase give a
//! negative (anticlockwise) drift.

use crate::config::scenario::{Scenario, SensorKind};
use crate::base::units::{G_M_S2, rad};
use nalgebra::Complex;

/// Parameters of the simplified model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopModel {
    /// ε = k/H (1/s).
    pub eps_per_s: f64,
    /// κ = k_i/H (1/s²).
    pub kappa_per_s2: f64,
    /// Optional second-order sensor (natural frequency rad/s, damping ratio).
    pub sensor: Option<(f64, f64)>,
    /// Pure delay in the loop (s): T/2 for a controller sampling at period T with a zero-order
    /// hold (docs/physics.md#the-digital-controller); 0 in the paper's model.
    pub delay_s: f64,
}

/// The rolling law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rolling {
    pub offset_m: f64,
    pub pitch_amp_rad: f64,
    pub roll_amp_rad: f64,
    pub freq_rad_s: f64,
    pub roll_phase_rad: f64,
}

impl LoopModel {
    /// The paper's model of a scenario: ideal sensor.
    pub fn from_scenario(s: &Scenario) -> LoopModel {
        let (eps, kappa) = crate::theory::gains::specific_gains(&s.correction);
        LoopModel { eps_per_s: eps, kappa_per_s2: kappa, sensor: None, delay_s: 0.0 }
    }

    /// With the pendulum's second-order lag, when the scenario uses the pendulum.
    pub fn with_sensor(self, kind: SensorKind, pendulum: (f64, f64)) -> LoopModel {
        LoopModel { sensor: (kind == SensorKind::Pendulum).then_some(pendulum), ..self }
    }

    /// With a zero-order hold of period T: the delay T/2, `e^{−pT/2}` in the loop.
    pub fn with_sample_hold(self, period_s: f64) -> LoopModel {
        LoopModel { delay_s: 0.5 * period_s, ..self }
    }

    fn c(&self, p: Complex<f64>) -> Complex<f64> {
        Complex::new(self.eps_per_s, 0.0) + Complex::new(self.kappa_per_s2, 0.0) / p
    }

    fn g(&self, p: Complex<f64>) -> Complex<f64> {
        (-p * self.delay_s).exp() * self.sensor_g(p)
    }

    fn sensor_g(&self, p: Complex<f64>) -> Complex<f64> {
        match self.sensor {
            None => Complex::new(1.0, 0.0),
            Some((wp, zeta)) => {
                let wp2 = Complex::new(wp * wp, 0.0);
                wp2 / (p * p + p * (2.0 * zeta * wp) + wp2)
            }
        }
    }
}

impl Rolling {
    pub fn from_scenario(s: &Scenario) -> Rolling {
        let m = &s.motion;
        Rolling {
            offset_m: m.offset_m,
            pitch_amp_rad: rad(m.pitch_amplitude_deg),
            roll_amp_rad: rad(m.roll_amplitude_deg),
            freq_rad_s: m.frequency_rad_s,
            roll_phase_rad: rad(m.roll_phase_deg),
        }
    }

    /// w = z_c θ_m σ²/g: amplitude of the apparent-vertical deflection W_N/g.
    pub fn w(&self) -> f64 {
        self.offset_m * self.pitch_amp_rad * self.freq_rad_s.powi(2) / G_M_S2
    }
}

/// Complex amplitudes at p = iσ of the tilt response β̂ and of the correction rate (C s)^
/// (= −M/H), or `None` on a still deck.
fn responses(m: &LoopModel, r: &Rolling) -> Option<(Complex<f64>, Complex<f64>)> {
    if r.freq_rad_s <= 0.0 {
        return None;
    }
    let p = Complex::new(0.0, r.freq_rad_s);
    let (c, g) = (m.c(p), m.g(p));
    let beta = -c * g * r.w() / (p + c * g);
    let cs = c * g * p * r.w() / (p + c * g);
    Some((beta, cs))
}

/// Constant drift rate of α (rad/s) of the linearised loop: `−½·Re[(C s)^·φ̂*]`.
pub fn drift_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| -0.5 * (cs * Complex::from_polar(r.roll_amp_rad, r.roll_phase_rad).conj()).re)
}

/// Peak-to-peak of α's oscillation at 2σ (rad): `α̇ = −C·s·φ` has the 2σ part
/// `½·Re[(C s)^·φ̂·e^{2iσt}]`, so the swing is `|(C s)^|·φ_m/(2σ)`. Bearing damping, left out
/// here, adds to it in the multibody model.
pub fn azimuth_swing_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| cs.norm() * r.roll_amp_rad / (2.0 * r.freq_rad_s))
}

/// Amplitude of β at the rolling frequency (rad), paper eq. (3) generalised: `|β̂|`.
pub fn tilt_amplitude_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(beta, _)| beta.norm())
}

/// Paper eq. (5), positional correction, ideal sensor: `−(A/2)·sin(Δ + γ₁)` (rad/s).
pub fn positional_drift_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let a = positional_drift_amplitude_rad_s(eps_per_s, r);
    -0.5 * a * (r.roll_phase_rad + positional_phase_rad(eps_per_s, r)).sin()
}

/// The amplitude A of paper eq. (5): `A = ε z_c θ_m φ_m σ³ / (g √(ε²+σ²))` (rad/s).
pub fn positional_drift_amplitude_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * r.roll_amp_rad * s.powi(3) / (G_M_S2 * (e * e + s * s).sqrt())
}

/// The phase γ₁ = atan(σ/ε) of paper eq. (5) (rad).
pub fn positional_phase_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    r.freq_rad_s.atan2(eps_per_s)
}

/// Paper eq. (3), positional correction: `ε z_c θ_m σ² / (g √(ε²+σ²))` (rad).
pub fn positional_tilt_amplitude_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * s * s / (G_M_S2 * (e * e + s * s).sqrt())
}

/// Roots of the linearised gimbal dynamics with positional correction on the outer axis and
/// viscous bearing damping (docs/physics.md#nutation-and-bearing-damping). Small angles, H along the rotor axis:
/// `I_i b̈ + c_i ḃ − H ȧ = 0`, `I_o ä + c_o ȧ + H ḃ = −k b`  ⇒
/// `I_o I_i s³ + (I_o c_i + I_i c_o) s² + (c_o c_i + H²) s + k H = 0`.
/// Without damping: `s³ + ω_n² s + ε ω_n² = 0`, slow root ≈ −ε, nutation pair at Re = +ε/2.
pub fn gimbal_roots(
    h_n_m_s: f64,
    inner_kg_m2: f64,
    outer_kg_m2: f64,
    c_inner: f64,
    c_outer: f64,
    k_n_m_rad: f64,
) -> [Complex<f64>; 3] {
    let a3 = outer_kg_m2 * inner_kg_m2;
    let a2 = (outer_kg_m2 * c_inner + inner_kg_m2 * c_outer) / a3;
    let a1 = (c_outer * c_inner + h_n_m_s * h_n_m_s) / a3;
    let a0 = k_n_m_rad * h_n_m_s / a3;
    let companion = nalgebra::Matrix3::new(-a2, -a1, -a0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let ev = companion.complex_eigenvalues();
    [ev[0], ev[1], ev[2]]
}

/// The nutation pair's growth rate (real part, 1/s) and frequency (rad/s).
pub fn nutation_growth(roots: &[Complex<f64>; 3]) -> (f64, f64) {
    let r = roots.iter().max_by(|a, b| a.im.abs().total_cmp(&b.im.abs())).expect("three roots");
    (r.re, r.im.abs())
}

/// Apparent drift of a DG from Earth's rotation: the level frame turns about the vertical at
/// Ω_E·sin(latitude) (anticlockwise seen from above in the north), so α, measured clockwise from
/// North, grows at +Ω_E·sin(latitude) (rad/s).
pub fn earth_rate_drift_rad_s(earth_rotation: bool, latitude_rad: f64) -> f64 {
    if earth_rotation { crate::base::units::EARTH_RATE_RAD_S * latitude_rad.sin() } else { 0.0 }
}

/// The Earth-rate apparent drift of a scenario (rad/s), zero when the Earth does not turn.
pub fn scenario_earth_rate_rad_s(s: &Scenario) -> f64 {
    earth_rate_drift_rad_s(s.vehicle.earth_rotation, rad(s.vehicle.latitude_deg))
}

/// The part of it the instrument shows: none with latitude compensation.
pub fn scenario_earth_rate_seen_rad_s(s: &Scenario) -> f64 {
    if s.correction.latitude_compensation { 0.0 } else { scenario_earth_rate_rad_s(s) }
}

/// The drift a scenario's instrument shows in the closed form (rad/s): the rolling term of
/// the loop model `m` plus the Earth-rate apparent drift it sees.
pub fn scenario_drift_rad_s(s: &Scenario, m: &LoopModel) -> f64 {
    drift_rad_s(m, &Rolling::from_scenario(s)) + scenario_earth_rate_seen_rad_s(s)
}

/// Schuler period 2π·√(R/g) (s).
pub fn schuler_period_s() -> f64 {
    crate::base::units::schuler_period_s()
}

/// Tilt of the positional loop on a vehicle moving North at V: the level frame turns at V/R,
/// the loop holds `s = V/(R·ε)`; with s = β on a steady course, β = V/(R·ε) (rad). (Paper:
/// β_ск = −V/(Rε), with the opposite sign convention for β.)
pub fn positional_velocity_tilt_rad(speed_north_m_s: f64, eps_per_s: f64) -> f64 {
    speed_north_m_s / (crate::base::units::EARTH_RADIUS_M * eps_per_s)
}

/// Gimbal rectification (a multibody effect outside the paper's model): the constant tilt rate
/// of a free gyro on the rolling deck, leading order in θ_m·φ_m (rad/s):
///
/// `β̇ = −(θ_m φ_m σ / 2H)·(I_s·σ·cos Δ + c_i·sin Δ)`.
///
/// - Inertia term: the roll swings the housing about H (its angle about H ≈ φ), which takes a
///   torque I_s·φ̈ along H from the outer gimbal. The outer gimbal, free about its own axis
///   (the deck normal, whose component along H is −θ), can pass no torque about that axis, so
///   the housing also receives I_s·φ̈·θ across H, about its vertical axis: β̇ = ⟨I_s φ̈ θ⟩/H.
/// - Damping term: the inner bearing's torque c_i·θ̇ acts about the inner axis, which the roll
///   tilts by φ out of the horizontal: β̇ = −c_i·⟨θ̇ φ⟩/H. (The outer bearing's relative rate
///   is d(θφ)/dt, with no constant part.)
///
/// Positional correction holds the offset β = β̇/ε; a Schuler-tuned integral loop turns it into
/// a Schuler oscillation of amplitude β̇/√(g/R) (see README, "Where the models part").
pub fn rectification_tilt_rate_rad_s(housing_spin_inertia_kg_m2: f64, c_inner: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    let (s, d) = (r.freq_rad_s, r.roll_phase_rad);
    -(r.pitch_amp_rad * r.roll_amp_rad * s / (2.0 * h_n_m_s)) * (housing_spin_inertia_kg_m2 * s * d.cos() + c_inner * d.sin())
}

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
pub fn housing_offset_tilt_rate_rad_s(housing_mass_kg: f64, offset_m: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    -housing_mass_kg * offset_m * (G_M_S2 + 2.0 * r.offset_m * r.freq_rad_s.powi(2)) * r.pitch_amp_rad * r.roll_amp_rad
        * r.roll_phase_rad.cos()
        / (2.0 * h_n_m_s)
}

/// Drift (rad/s) of a pendulous housing held at a mean apparent tilt ⟨s⟩ (rad): its weight's
/// torque about the inner axis m_h·g·d·s turns H in azimuth, `α̇ = m_h·g·d·⟨s⟩/H`.
pub fn housing_offset_drift_rad_s(housing_mass_kg: f64, offset_m: f64, h_n_m_s: f64, mean_tilt_rad: f64) -> f64 {
    housing_mass_kg * G_M_S2 * offset_m * mean_tilt_rad / h_n_m_s
}

/// Mean tilt rate (rad/s) from Coulomb friction `M_f` in the inner bearing on the rolling deck:
/// the bearing turns at ≈ θ̇, so its torque is the square wave M_f·sign(θ̇), whose first
/// harmonic (4/π)·M_f replaces c_i·σ·θ_m in the damping term of
/// [`rectification_tilt_rate_rad_s`]: `β̇ = −(2/π)·M_f·φ_m·sin Δ/H`.
pub fn inner_friction_tilt_rate_rad_s(friction_n_m: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    -(2.0 / std::f64::consts::PI) * friction_n_m * r.roll_amp_rad * r.roll_phase_rad.sin() / h_n_m_s
}

/// The spin drive's part of the gimbal rectification (rad/s): the roll turns the housing about
/// H at φ̇, and a drive of stiffness kv (rate a = kv/J) makes the rotor follow with
/// J·a/(a + p): the torque along H the outer gimbal supplies becomes (I_s + J·a/(a + p))·φ̈.
/// Its in-phase part adds J·a²/(a² + σ²) to I_s in [`rectification_tilt_rate_rad_s`]'s inertia
/// term, its quadrature part acts as a damping J·a·σ²/(a² + σ²) along H in the damping term:
/// `β̇ = −(θ_m φ_m σ/2H)·J·(a²·σ·cos Δ + a·σ²·sin Δ)/(a² + σ²)`.
pub fn spin_drive_rectification_rate_rad_s(rotor_j_kg_m2: f64, kv_n_m_s_rad: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    let (s, d) = (r.freq_rad_s, r.roll_phase_rad);
    let a = kv_n_m_s_rad / rotor_j_kg_m2;
    -(r.pitch_amp_rad * r.roll_amp_rad * s / (2.0 * h_n_m_s)) * rotor_j_kg_m2 * (a * a * s * d.cos() + a * s * s * d.sin())
        / (a * a + s * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::units::deg_per_h;
    
    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }
    
    /// The paper's positional case, Δ = 0, as shipped.
    fn paper_positional() -> Scenario {
        let text = include_str!("../../scenarios/paper-positional-phase0.toml");
        Scenario::from_toml(text, "paper-positional-phase0", &[]).unwrap()
    }

    /// The general closed form reduces to the paper's eq. (5) and (3) for positional correction.
    #[test]
    fn closed_form_matches_paper_numbers() {
        let sc = paper_positional();
        let m = LoopModel::from_scenario(&sc);
        let mut r = Rolling::from_scenario(&sc);
        let d0 = deg_per_h(drift_rad_s(&m, &r));
        assert!(rel(d0.abs(), 5.204) < 1e-3, "{d0}");
        r.roll_phase_rad = std::f64::consts::FRAC_PI_2;
        let d90 = deg_per_h(drift_rad_s(&m, &r));
        assert!(rel(d90.abs(), 0.5204) < 1e-3, "{d90}");
        for k in 0..24 {
            r.roll_phase_rad = k as f64 * std::f64::consts::PI / 12.0;
            let a = drift_rad_s(&m, &r);
            let b = positional_drift_rad_s(0.1, &r);
            assert!((a - b).abs() < 1e-15, "general vs eq. (5) at Δ = {}: {a} {b}", r.roll_phase_rad);
        }
        let tilt = tilt_amplitude_rad(&m, &r);
        assert!(rel(tilt, 1.013e-3) < 5e-3, "{tilt}");
        assert!(rel(tilt, positional_tilt_amplitude_rad(0.1, &r)) < 1e-12);
    }
}
