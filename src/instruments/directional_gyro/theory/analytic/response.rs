//! The linearised loop's forced response to the rolling (docs/physics.md#closed-forms): the
//! complex amplitudes of the tilt and the correction rate, the drift, and what a sum of
//! harmonics gives.

use super::model::{LoopModel, Rolling};
use crate::base::units::G_M_S2;
use nalgebra::Complex;

/// Complex amplitudes at p = iσ of the tilt response β̂ and of the correction rate (C s)^
/// (= −M/H), or `None` on a still deck.
pub(super) fn responses(m: &LoopModel, r: &Rolling) -> Option<(Complex<f64>, Complex<f64>)> {
    if r.freq_rad_s <= 0.0 {
        return None;
    }
    let p = Complex::new(0.0, r.freq_rad_s);
    let (c, g, u) = (m.c(p), m.g(p), r.u_hat());
    let beta = -c * g * u / (p + c * g);
    let cs = c * g * p * u / (p + c * g);
    Some((beta, cs))
}

/// Constant drift rate of α (rad/s) of the linearised loop for one harmonic of the rolling:
/// `−½·Re[(C s)^·φ̂'*]` (docs/physics.md#closed-forms). The one formula for the drift: callers
/// with several harmonics sum it over them.
pub fn drift_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| -0.5 * (cs * r.about_h_hat().conj()).re)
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

/// Upper bound of |[`drift_rad_s`]| over heading and phase for the harmonic's amplitudes:
/// `½·|T(iσ)|·(z_c σ²/g)·(θ_m² + φ_m²)/2`, with T = C G iσ/(iσ + C G) the loop's transfer from
/// u to C·s (|θ̂'|·|φ̂'| ≤ (θ_m² + φ_m²)/2). The scale for errors of the drift near its zeros.
pub fn drift_bound_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    if r.freq_rad_s <= 0.0 {
        return 0.0;
    }
    let p = Complex::new(0.0, r.freq_rad_s);
    let cg = m.c(p) * m.g(p);
    let t = (cg * p / (p + cg)).norm();
    0.25 * t * r.offset_m * r.freq_rad_s.powi(2) / G_M_S2
        * (r.pitch_amp_rad.powi(2) + r.roll_amp_rad.powi(2))
}

/// Peak-to-peak of α's oscillation at 2σ (rad): `α̇ = −C·s·φ'` has the 2σ part
/// `½·Re[(C s)^·φ̂'·e^{2iσt}]`, so the swing is `|(C s)^|·|φ̂'|/(2σ)`. Bearing damping, left out
/// here, adds to it in the multibody model.
pub fn azimuth_swing_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| cs.norm() * r.about_h_hat().norm() / (2.0 * r.freq_rad_s))
}

/// Amplitude of the correction rate C·s at the rolling frequency (rad/s), `|(C s)^|`: the
/// torque the linear loop asks for there is H times it.
pub fn correction_rate_amplitude_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| cs.norm())
}

/// Amplitude of the reading s = G·(β + u) at the rolling frequency (rad): `|(C s)^| / |C|`
/// (0 on a still deck, or with no correction).
pub fn reading_amplitude_rad(m: &LoopModel, r: &Rolling) -> f64 {
    let p = Complex::new(0.0, r.freq_rad_s);
    responses(m, r).filter(|_| m.c(p).norm() > 0.0).map_or(0.0, |(_, cs)| cs.norm() / m.c(p).norm())
}

/// Amplitude of β at the rolling frequency (rad), paper eq. (3) generalised: `|β̂|`.
pub fn tilt_amplitude_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(beta, _)| beta.norm())
}

/// The forced (periodic) response at time t: β_f(t) = Im(β̂ e^{iσt}) and the integrator's
/// x_f(t) = Im(x̂ e^{iσt}), x̂ = ŝ/(iσ) = (β̂ + û)/(iσ) (rad, rad·s). A loop started level with
/// its integrator aligned has the free transient from (−β_f(0), −x_f(0)) on top of it, which
/// shifts the mean tilt of an early window and the integrator's level.
pub fn forced_response_at(m: &LoopModel, r: &Rolling, t_s: f64) -> (f64, f64) {
    responses(m, r).map_or((0.0, 0.0), |(beta, _)| {
        let p = Complex::new(0.0, r.freq_rad_s);
        let e = Complex::from_polar(1.0, r.freq_rad_s * t_s);
        let x = (beta + r.u_hat() * m.g(p)) / p;
        ((beta * e).im, (x * e).im)
    })
}
