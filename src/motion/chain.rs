//! The deck's hinge chain yaw → pitch → roll: its attitude, angular velocity, Jacobian and the
//! angles of an attitude (docs/conventions.md#angles-and-signs).

use super::{EAST, N_DECK, NORTH, PITCH, ROLL, UP, YAW};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Deck attitude `Rz(−ψ)·Rx(θ)·Ry(φ)` from the three hinge angles of the chain.
pub fn deck_rotation(yaw: f64, pitch: f64, roll: f64) -> Rotation3<f64> {
    deck_rotation_sc(&SinCos::of(&[yaw, pitch, roll]))
}

/// The sines and cosines of the chain's three angles (yaw, pitch, roll), taken once for the
/// functions of the chain that need them.
#[derive(Debug, Clone, Copy)]
pub struct SinCos {
    /// (sin, cos) of yaw, pitch and roll.
    pub sc: [(f64, f64); 3],
}

impl SinCos {
    /// Of the angles `q` = (yaw, pitch, roll).
    #[inline]
    pub fn of(q: &[f64; 3]) -> SinCos {
        SinCos { sc: [q[0].sin_cos(), q[1].sin_cos(), q[2].sin_cos()] }
    }
}

/// [`deck_rotation`] from the angles' sines and cosines.
pub fn deck_rotation_sc(t: &SinCos) -> Rotation3<f64> {
    let [(sa, ca), (sb, cb), (sc, cc)] = t.sc;
    let rz = Matrix3::new(ca, sa, 0.0, -sa, ca, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cb, -sb, 0.0, sb, cb);
    let ry = Matrix3::new(cc, 0.0, sc, 0.0, 1.0, 0.0, -sc, 0.0, cc);
    Rotation3::from_matrix_unchecked(rz * rx * ry)
}

/// Angular velocity of the deck in the world frame for hinge angles and rates of the chain.
pub fn deck_angular_velocity(q: &[f64; N_DECK], qd: &[f64; N_DECK]) -> Vector3<f64> {
    let r_yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), -q[YAW]);
    let r_pitch = r_yaw * Rotation3::from_axis_angle(&Vector3::x_axis(), q[PITCH]);
    -Vector3::z() * qd[YAW] + r_yaw * Vector3::x() * qd[PITCH] + r_pitch * Vector3::y() * qd[ROLL]
}

/// Position of the gimbal centre relative to the world origin for the deck joints' angles q:
/// p = p_rc + R(q)·(0, 0, z_c); the position only, no rates.
pub fn gimbal_centre_position(q: &[f64; N_DECK], offset_m: f64) -> Vector3<f64> {
    Vector3::new(q[EAST], q[NORTH], q[UP])
        + deck_rotation(q[YAW], q[PITCH], q[ROLL]) * Vector3::new(0.0, 0.0, offset_m)
}

/// The chain's joint axes in the world for angles q = (yaw, pitch, roll): columns
/// `−ẑ`, `Rz(−a)·x̂`, `Rz(−a)·Rx(b)·ŷ` (ω = J·q̇).
pub fn chain_jacobian(q: &[f64; 3]) -> Matrix3<f64> {
    chain_jacobian_sc(q[0].sin_cos(), q[1].sin_cos())
}

/// [`chain_jacobian`] from the sines and cosines of yaw `(sa, ca)` and pitch `(sb, cb)`.
pub fn chain_jacobian_sc((sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> Matrix3<f64> {
    // Rz(−a)·x̂ = (cos a, −sin a, 0); Rz(−a)·Rx(b)·ŷ = (sin a cos b, cos a cos b, sin b).
    Matrix3::from_columns(&[
        -Vector3::z(),
        Vector3::new(ca, -sa, 0.0),
        Vector3::new(sa * cb, ca * cb, sb),
    ])
}

/// J̇·q̇ of the chain (J from [`chain_jacobian`]): the pitch axis turns with the yaw rate, the
/// roll axis with yaw + pitch.
pub fn chain_jdot_qd(j: &Matrix3<f64>, qd: &[f64; 3]) -> Vector3<f64> {
    let (j1, j2, j3) =
        (j.column(0).into_owned(), j.column(1).into_owned(), j.column(2).into_owned());
    let w_yaw = j1 * qd[0];
    let w_pitch = w_yaw + j2 * qd[1];
    w_yaw.cross(&j2) * qd[1] + w_pitch.cross(&j3) * qd[2]
}

/// The chain's rates q̇ for an angular velocity ω = J·q̇ (world), J = [`chain_jacobian`] at yaw
/// `(sa, ca)` and pitch `(sb, cb)`: with J's columns −ẑ, u = (ca, −sa, 0) and
/// v = (sa·cb, ca·cb, sb), `ca·ωx − sa·ωy = q̇_pitch`, `sa·ωx + ca·ωy = cb·q̇_roll` and
/// `ωz = −q̇_yaw + sb·q̇_roll` (away from pitch = ±90°, where cb = 0).
#[inline]
pub fn chain_solve((sa, ca): (f64, f64), (sb, cb): (f64, f64), w: &Vector3<f64>) -> Vector3<f64> {
    let pitch = ca * w.x - sa * w.y;
    let roll = (sa * w.x + ca * w.y) / cb;
    Vector3::new(sb * roll - w.z, pitch, roll)
}

/// Angular velocity and acceleration (world) of the chain's last body.
pub fn chain_rates(q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> (Vector3<f64>, Vector3<f64>) {
    chain_rates_sc(&SinCos::of(q), qd, qdd)
}

/// [`chain_rates`] from the angles' sines and cosines.
pub fn chain_rates_sc(t: &SinCos, qd: &[f64; 3], qdd: &[f64; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let j = chain_jacobian_sc(t.sc[0], t.sc[1]);
    let qd_v = Vector3::new(qd[0], qd[1], qd[2]);
    let qdd_v = Vector3::new(qdd[0], qdd[1], qdd[2]);
    (j * qd_v, j * qdd_v + chain_jdot_qd(&j, qd))
}

/// Angles (yaw, pitch, roll) of the hinge chain for a world attitude `R = Rz(−a)·Rx(b)·Ry(c)`:
/// the third row of R is (−cos b sin c, sin b, cos b cos c), the second column
/// (sin a cos b, cos a cos b, sin b).
pub fn chain_angles(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let b = m[(2, 1)].clamp(-1.0, 1.0).asin();
    let c = (-m[(2, 0)]).atan2(m[(2, 2)]);
    let a = m[(0, 1)].atan2(m[(1, 1)]);
    [a, b, c]
}
