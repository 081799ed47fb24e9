//! The specific force at a point fixed to the prescribed deck, from the trajectory alone: what
//! every instrument's level or pendulum on the deck senses (the directional gyro's horizon
//! sensor, the gyro-compass's level, the vertical gyro's erection sensor).

use crate::motion::{self, DeckState, PITCH, ROLL, YAW};
use nalgebra::{Rotation3, Vector3};

/// Specific force (m/s², world) at the point `offset_m` above the rolling centre along the
/// deck normal: `a − g`, with the point's acceleration `a = p̈_rc + ω̇ × r + ω × (ω × r)`,
/// `r = R_deck·(0, 0, z_c)`, from the prescribed deck state (rolling-centre acceleration, deck
/// ω and ω̇ from the hinge chain). The gyro's gimbal centre and the compass's pivot.
#[inline]
pub fn specific_force_at(deck: &DeckState, gravity: &Vector3<f64>, offset_m: f64) -> Vector3<f64> {
    let hinge = |v: &[f64; motion::N_DECK]| [v[YAW], v[PITCH], v[ROLL]];
    let (q, qd, qdd) = (hinge(&deck.q), hinge(&deck.qd), hinge(&deck.qdd));
    let sc = motion::SinCos::of(&q);
    let (w, wd) = motion::chain_rates_sc(&sc, &qd, &qdd);
    let r: Rotation3<f64> = motion::deck_rotation_sc(&sc);
    let c = r * Vector3::new(0.0, 0.0, offset_m);
    let a_rc = Vector3::new(deck.qdd[motion::EAST], deck.qdd[motion::NORTH], deck.qdd[motion::UP]);
    a_rc + wd.cross(&c) + w.cross(&w.cross(&c)) - gravity
}
