//! The exact deck drive shared by every instrument's plant (docs/physics.md#exact-deck-motion):
//! each deck joint carries a huge armature and a motor whose torque is the armature times the
//! commanded acceleration plus a small PD term, so no reaction of the instrument moves the deck.

use crate::motion::{DeckState, N_DECK};

/// The deck chain's joints every instrument's model must have, in the order of
/// `motion::DeckState` (docs/model.md#body-tree), and their drives.
pub const DECK_JOINTS: [&str; N_DECK] = ["east", "north", "up", "yaw", "pitch", "roll"];
pub const DECK_DRIVES: [&str; N_DECK] =
    ["drive_east", "drive_north", "drive_up", "drive_yaw", "drive_pitch", "drive_roll"];

/// Bandwidth of the deck's PD tracking term (rad/s). The feed-forward term carries the motion;
/// PD only removes the O(dt³) residue of holding the acceleration over a step.
pub const DECK_PD_BANDWIDTH_RAD_S: f64 = 100.0;

/// The deck drive's controls for the step [t, t + dt] from the desired state at mid-step
/// `t + h`, h = dt/2: armature/gear × (q̈_des(t+h) + kp·e + kd·ė), where e, ė are the errors
/// the deck would have at mid-step under the feed-forward alone,
/// `e = q_des(t+h) − (q + q̇h + ½q̈_des h²)`, `ė = q̇_des(t+h) − (q̇ + q̈_des h)` — one
/// trajectory evaluation per step, and exact wherever the acceleration is smooth. `q`, `qd`:
/// the deck joints' positions and rates now; `ctrl_per_accel`: armature/gear per joint.
#[inline]
pub fn deck_controls(
    q: &[f64; N_DECK],
    qd: &[f64; N_DECK],
    ctrl_per_accel: &[f64; N_DECK],
    mid: &DeckState,
    half_dt_s: f64,
) -> [f64; N_DECK] {
    let kp = DECK_PD_BANDWIDTH_RAD_S * DECK_PD_BANDWIDTH_RAD_S;
    let kd = 2.0 * DECK_PD_BANDWIDTH_RAD_S;
    let h = half_dt_s;
    std::array::from_fn(|k| {
        let a = mid.qdd[k];
        let e = mid.q[k] - (q[k] + qd[k] * h + 0.5 * a * h * h);
        let ed = mid.qd[k] - (qd[k] + a * h);
        ctrl_per_accel[k] * (a + kp * e + kd * ed)
    })
}
