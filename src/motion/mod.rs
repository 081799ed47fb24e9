//! The deck's prescribed trajectory: pitch, roll, heave and heading about the rolling centre.
//!
//! Joint order everywhere in the rig: `[east, north, up, yaw, pitch, roll]` (the MJCF chain).
//! Attitude of the deck in the level frame (ENU): `R = Rz(−ψ)·Rx(θ)·Ry(φ)` — heading ψ
//! clockwise from North, pitch θ bow up about the ship's starboard axis, roll φ starboard down
//! about the bow axis (docs/conventions.md#angles-and-signs). Paper's law: `θ = θ_m sin σt`, `φ = φ_m sin(σt + Δ)`.
//!
//! One concept per file: [`signal`] (one coordinate against time), [`bank`] (several
//! harmonics evaluated together), [`deck`] (the motion law, [`DeckMotion`]), [`track`] (the
//! vehicle's course and track), [`earth`] (the Earth and the level frame), [`chain`] (the
//! hinge chain's kinematics), [`periods`] (frequencies and the common period), [`received`]
//! (the motion from outside, interpolated between its samples), [`feed`] (where it comes from).

pub mod bank;
pub mod chain;
pub mod deck;
pub mod earth;
pub mod feed;
pub mod periods;
pub mod received;
pub mod signal;
pub mod track;

pub use crate::base::profile::SpeedProfile;
pub use bank::Bank;
pub use chain::{
    SinCos, chain_angles, chain_jacobian, chain_jacobian_sc, chain_jdot_qd, chain_rates,
    chain_rates_sc, chain_solve, deck_angular_velocity, deck_rotation, deck_rotation_sc,
    gimbal_centre_position,
};
pub use deck::DeckMotion;
pub use earth::{Earth, Level};
pub use periods::{MAX_PERIOD_MULTIPLE, common_period_s, same_frequency};
pub use signal::{Column, Harmonic, Recorded, Signal};
pub use track::{TRACK_NODE_S, Turn};

/// Number of driven deck joints.
pub const N_DECK: usize = 6;
pub const EAST: usize = 0;
pub const NORTH: usize = 1;
pub const UP: usize = 2;
pub const YAW: usize = 3;
pub const PITCH: usize = 4;
pub const ROLL: usize = 5;

/// Desired joint positions, velocities and accelerations of the deck chain at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DeckState {
    pub q: [f64; N_DECK],
    pub qd: [f64; N_DECK],
    pub qdd: [f64; N_DECK],
}

#[cfg(test)]
mod tests;
