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
        LoopModel { eps_per_s: eps, kappa_per_s2: kappa, sensor: None }
    }

    /// With the pendulum's second-order lag, when the scenario uses the pendulum.
    pub fn with_sensor(self, kind: SensorKind, pendulum: (f64, f64)) -> LoopModel {
        LoopModel { sensor: (kind == SensorKind::Pendulum).then_some(pendulum), ..self }
    }

    fn c(&self, p: Complex<f64>) -> Complex<f64> {
        Complex::new(self.eps_per_s, 0.0) + Complex::new(self.kappa_per_s2, 0.0) / p
    }

    fn g(&self, p: Complex<f64>) -> Complex<f64> {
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
    /// The single-harmonic keys of a scenario (see [`Rolling::components`] for any motion).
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

    /// The motion of a scenario as one [`Rolling`] per distinct frequency, for superposition.
    /// Harmonics at the same frequency are one sinusoid: their pitch and roll phasors
    /// `θ_m e^{i p_θ}`, `φ_m e^{i p_φ}` are added first; the roll phase of the sum is taken
    /// relative to its pitch (a time shift changes no constant part). A component without
    /// pitch keeps its roll phase relative to t = 0 (its drift is zero anyway).
    pub fn components(s: &Scenario) -> Vec<Rolling> {
        if let Some(rec) = &s.motion.recorded {
            return recorded_components(s, rec);
        }
        if s.motion.harmonics.is_empty() && s.motion.spectrum.is_none() {
            return vec![Rolling::from_scenario(s)];
        }
        let mut groups: Vec<(f64, Complex<f64>, Complex<f64>)> = Vec::new();
        for h in s.motion.components() {
            let pitch = Complex::from_polar(rad(h.pitch_amplitude_deg), rad(h.pitch_phase_deg));
            let roll = Complex::from_polar(rad(h.roll_amplitude_deg), rad(h.roll_phase_deg));
            match groups.iter_mut().find(|g| crate::motion::same_frequency(g.0, h.frequency_rad_s)) {
                Some(g) => {
                    g.1 += pitch;
                    g.2 += roll;
                }
                None => groups.push((h.frequency_rad_s, pitch, roll)),
            }
        }
        groups
            .into_iter()
            .map(|(w, pitch, roll)| Rolling {
                offset_m: s.motion.offset_m,
                pitch_amp_rad: pitch.norm(),
                roll_amp_rad: roll.norm(),
                freq_rad_s: w,
                roll_phase_rad: roll.arg() - if pitch.norm() > 0.0 { pitch.arg() } else { 0.0 },
            })
            .collect()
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

/// A recorded motion as one [`Rolling`] per bin of its spectrum over the estimation window
/// [`sim.settle_s`, `sim.duration_s`]: pitch and roll resampled every
/// [`RECORDED_SPECTRUM_DT_S`] (or the file's interval if finer), mean removed, Hann window,
/// zero-padded FFT. Bin k gets the complex amplitudes `θ̂_k = c·X_k`, `φ̂_k = c·Y_k` with
/// `c = 2/√(N·Σw²)`: by Parseval, `Σ_k ½·Re(θ̂_k φ̂_k*)` is then the window-weighted mean
/// `Σw²θφ / Σw²` of the product, so the sum of the bins' closed forms is the drift the
/// cross-spectrum of pitch and roll gives (each bin weighted by the loop's smooth response).
fn recorded_components(s: &Scenario, rec: &crate::config::motion_file::RecordedMotion) -> Vec<Rolling> {
    let (t0, t1) = (s.sim.settle_s, s.sim.duration_s);
    let dt = RECORDED_SPECTRUM_DT_S.min(rec.median_dt_s);
    let n = ((t1 - t0) / dt).floor() as usize + 1;
    if n < 8 {
        return Vec::new();
    }
    let sample = |sp: &crate::config::motion_file::Spline| -> Vec<f64> {
        let v: Vec<f64> = (0..n).map(|i| rad(sp.eval(t0 + i as f64 * dt).0)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        v.into_iter().map(|x| x - mean).collect()
    };
    let (pitch, roll) = (sample(&rec.pitch_deg), sample(&rec.roll_deg));
    let w: Vec<f64> = (0..n).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos()).collect();
    let len = n.next_power_of_two() * 2;
    let windowed = |x: &[f64]| -> Vec<Complex<f64>> {
        let mut z = vec![Complex::new(0.0, 0.0); len];
        for i in 0..n {
            z[i] = Complex::new(x[i] * w[i], 0.0);
        }
        fft(&mut z);
        z
    };
    let (px, rx) = (windowed(&pitch), windowed(&roll));
    let c = 2.0 / (len as f64 * w.iter().map(|x| x * x).sum::<f64>()).sqrt();
    (1..len / 2)
        .map(|k| {
            let (p, r) = (px[k] * c, rx[k] * c);
            Rolling {
                offset_m: s.motion.offset_m,
                pitch_amp_rad: p.norm(),
                roll_amp_rad: r.norm(),
                freq_rad_s: 2.0 * std::f64::consts::PI * k as f64 / (len as f64 * dt),
                roll_phase_rad: r.arg() - p.arg(),
            }
        })
        .collect()
}

/// Resampling interval of a recorded motion's spectrum (s): Nyquist 31 rad/s, at least 20
/// samples per period for deck motion up to 3 rad/s.
pub const RECORDED_SPECTRUM_DT_S: f64 = 0.1;

/// In-place radix-2 FFT, `X_k = Σ x_n e^{−2πikn/N}` (N a power of two).
fn fft(z: &mut [Complex<f64>]) {
    let n = z.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            z.swap(i, j);
        }
    }
    let mut size = 2;
    while size <= n {
        let step = Complex::from_polar(1.0, -2.0 * std::f64::consts::PI / size as f64);
        for start in (0..n).step_by(size) {
            let mut tw = Complex::new(1.0, 0.0);
            for k in 0..size / 2 {
                let a = z[start + k];
                let b = z[start + k + size / 2] * tw;
                z[start + k] = a + b;
                z[start + k + size / 2] = a - b;
                tw *= step;
            }
        }
        size *= 2;
    }
}

/// The directional gyro's indication on a banked deck (gimbal error, kinematics only): with H
/// at azimuth α and elevation β, the deck at heading ψ rolled by φ (pitch 0), the outer gimbal
/// turns about the deck normal to the projection of H on the deck plane (the inner axis,
/// n × H, is that projection turned by 90° in the plane). In the deck's axes, forward f and
/// starboard s = cos φ·s₀ − sin φ·Up, `H·f = cos β cos(ψ − α)` and
/// `−H·s = cos φ cos β sin(ψ − α) + sin φ sin β`, so the indication relative to H is
/// `ψ̂ − α = atan2(cos φ cos β sin(ψ − α) + sin φ sin β, cos β cos(ψ − α))`. Level H: the
/// classic `tan(ψ̂ − α) = cos φ·tan(ψ − α)`, error ≈ −(φ²/4)·sin 2(ψ − α), zero on the cardinal
/// headings relative to H and largest 45° between them; a tilt of H adds ≈ sin φ·β/cos(ψ − α).
/// Returns `(ψ̂ − α) − (ψ − α)` wrapped to (−π, π] (rad).
pub fn gimbal_heading_error_rad(heading_rad: f64, roll_rad: f64, h_azimuth_rad: f64, h_elevation_rad: f64) -> f64 {
    let rel = heading_rad - h_azimuth_rad;
    let (sb, cb) = h_elevation_rad.sin_cos();
    let shown = (roll_rad.cos() * cb * rel.sin() + roll_rad.sin() * sb).atan2(cb * rel.cos());
    let e = shown - rel;
    (e + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// Constant drift of a motion made of several frequencies (rad/s): the sum of each
/// component's [`drift_rad_s`]. The loop is linear, so s and the torque are sums over the
/// components; in `⟨C·s·φ⟩` a product of components at σ_i ≠ σ_j oscillates at σ_i ± σ_j and
/// averages out over whole common periods, leaving each component's own constant part.
pub fn superposed_drift_rad_s(m: &LoopModel, parts: &[Rolling]) -> f64 {
    parts.iter().map(|r| drift_rad_s(m, r)).sum()
}

/// Tilt amplitude of several frequencies (rad): the root-sum-square `√Σ|β̂_k|²` of each
/// component's [`tilt_amplitude_rad`] (one component: its amplitude).
pub fn superposed_tilt_amplitude_rad(m: &LoopModel, parts: &[Rolling]) -> f64 {
    match parts {
        [one] => tilt_amplitude_rad(m, one),
        _ => parts.iter().map(|r| tilt_amplitude_rad(m, r).powi(2)).sum::<f64>().sqrt(),
    }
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
/// the loop model `m` (summed over the motion's frequencies, [`superposed_drift_rad_s`]) plus
/// the Earth-rate apparent drift it sees.
pub fn scenario_drift_rad_s(s: &Scenario, m: &LoopModel) -> f64 {
    superposed_drift_rad_s(m, &Rolling::components(s)) + scenario_earth_rate_seen_rad_s(s)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(motion: &str) -> Scenario {
        Scenario::from_toml(&format!("[motion]\n{motion}"), "test", &[]).unwrap()
    }

    /// Harmonics at one frequency are one sinusoid: pitch 2° + 1° in phase and roll 1° at 30°
    /// + 1° at 30° are the single harmonic θ_m = 3°, φ_m = 2°, Δ = 30°; shifting both by the
    /// same phase (a time shift) changes nothing.
    #[test]
    fn harmonics_at_one_frequency_add_as_phasors() {
        let single = Rolling::from_scenario(&scenario(
            "pitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\nroll_phase_deg = 30.0\nfrequency_rad_s = 0.8",
        ));
        let split = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
             [[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 1.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0",
        );
        let shifted = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\npitch_phase_deg = 100.0\nroll_phase_deg = 130.0",
        );
        let m = LoopModel { eps_per_s: 0.1, kappa_per_s2: 0.0, sensor: None };
        for s in [split, shifted] {
            let parts = Rolling::components(&s);
            assert_eq!(parts.len(), 1);
            let r = parts[0];
            assert!((r.pitch_amp_rad - single.pitch_amp_rad).abs() < 1e-15);
            assert!((r.roll_amp_rad - single.roll_amp_rad).abs() < 1e-15);
            assert!((r.roll_phase_rad - single.roll_phase_rad).abs() < 1e-14);
            let (a, b) = (superposed_drift_rad_s(&m, &parts), drift_rad_s(&m, &single));
            assert!((a - b).abs() < 1e-14 * b.abs(), "{a} {b}");
        }
    }

    /// Distinct frequencies stay separate components, each with its own relative phase.
    #[test]
    fn distinct_frequencies_are_separate_components() {
        let s = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 1.0\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
             [[motion.harmonics]]\nfrequency_rad_s = 0.5\npitch_amplitude_deg = 4.0\nroll_amplitude_deg = 3.0\npitch_phase_deg = 40.0\nroll_phase_deg = 10.0",
        );
        let parts = Rolling::components(&s);
        assert_eq!(parts.len(), 2);
        assert!((parts[1].roll_phase_rad - rad(-30.0)).abs() < 1e-14);
        assert!((parts[1].pitch_amp_rad - rad(4.0)).abs() < 1e-15);
    }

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
