//! The Cardan (gimbal) error: the heading the outer gimbal shows on a rolled deck.

use super::model::Rolling;
use nalgebra::Vector3;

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
pub fn gimbal_heading_error_rad(
    heading_rad: f64,
    roll_rad: f64,
    h_azimuth_rad: f64,
    h_elevation_rad: f64,
) -> f64 {
    let rel = heading_rad - h_azimuth_rad;
    let (sb, cb) = h_elevation_rad.sin_cos();
    let shown = (roll_rad.cos() * cb * rel.sin() + roll_rad.sin() * sb).atan2(cb * rel.cos());
    let e = shown - rel;
    (e + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// Cardan (gimbal) error, exact: the heading the outer gimbal indicates minus the heading a level
/// instrument with the same H indicates (rad), for H at azimuth α_H and elevation β_H and the
/// deck at heading ψ, pitch θ, roll φ (docs/physics.md#gimbal-error). With h_d = R_deckᵀ·h the
/// housing axis in deck coordinates, the outer gimbal stands at q_o = atan2(−h_d,x, h_d,y)
/// whatever the inner gimbal's angle; the level instrument reads ψ − α_H.
pub fn gimbal_error_rad(
    heading_rad: f64,
    pitch_rad: f64,
    roll_rad: f64,
    h_azimuth_rad: f64,
    h_elevation_rad: f64,
) -> f64 {
    let (sb, cb) = h_elevation_rad.sin_cos();
    let h = Vector3::new(h_azimuth_rad.sin() * cb, h_azimuth_rad.cos() * cb, sb);
    let hd = crate::motion::deck_rotation(heading_rad, pitch_rad, roll_rad).inverse() * h;
    crate::base::units::wrap_pi((-hd.x).atan2(hd.y) - (heading_rad - h_azimuth_rad))
}

/// Mean and amplitude (half peak-to-peak) of the gimbal error over one rolling period, from
/// the exact kinematics [`gimbal_error_rad`] with H level and North (rad).
pub fn gimbal_error_exact_rad(r: &Rolling) -> (f64, f64) {
    over_one_period(|ph| {
        gimbal_error_rad(
            r.heading_rad,
            r.pitch_amp_rad * ph.sin(),
            r.roll_amp_rad * (ph + r.roll_phase_rad).sin(),
            0.0,
            0.0,
        )
    })
}

/// Mean and half peak-to-peak of a 2π-periodic function, sampled at 3600 phases.
pub fn over_one_period(f: impl Fn(f64) -> f64) -> (f64, f64) {
    let n = 3600;
    crate::estimate::drift::mean_and_half_range(
        (0..n).map(|k| f(2.0 * std::f64::consts::PI * k as f64 / n as f64)),
    )
    .expect("n > 0")
}

/// Small-angle gimbal error: `e = −½·(θ'φ' + θφ)` (the symmetric Cardan term of the tilt
/// about and across H, plus the yaw ½θφ that the pitch-then-roll chain adds), so its mean is
/// `−¼·Re(θ̂'*φ̂' + θ̂*φ̂)` and its 2σ amplitude `¼·|θ̂'φ̂' + θ̂φ̂|` (rad).
pub fn gimbal_error_small_angle_rad(r: &Rolling) -> (f64, f64) {
    let (a, b) = (r.across_h_hat(), r.about_h_hat());
    let (t, p) = (r.pitch_hat(), r.roll_hat());
    (-0.25 * (a.conj() * b + t.conj() * p).re, 0.25 * (a * b + t * p).norm())
}
