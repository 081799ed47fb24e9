//! The exact deck drive shared by every instrument's plant (docs/physics.md#exact-deck-motion):
//! each deck joint carries a huge armature and a motor whose torque is the armature times the
//! commanded acceleration plus a small PD term, so no reaction of the instrument moves the deck.

use crate::motion::{DeckState, N_DECK};
use mujoco_rs::prelude::{MjData, MjModel};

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

/// Each deck joint's position address, velocity address and drive, in the order of
/// [`DECK_JOINTS`].
pub type DeckAddresses = ([usize; N_DECK], [usize; N_DECK], [usize; N_DECK]);

/// The deck chain's addresses in `m`, found by their names ([`DECK_JOINTS`], [`DECK_DRIVES`]),
/// in the order of `motion::DeckState`: each joint's position (`qpos`) and velocity address and
/// its drive. `Err((what, name))` names the first joint or actuator the model lacks, for the
/// instrument's own message.
pub fn deck_addresses(m: &MjModel) -> Result<DeckAddresses, (&'static str, &'static str)> {
    use mujoco_rs::prelude::MjtObjBase;
    let mut deck = ([0; N_DECK], [0; N_DECK], [0; N_DECK]);
    for k in 0..N_DECK {
        let j = m
            .name_to_id(MjtObjBase::mjOBJ_JOINT, DECK_JOINTS[k])
            .ok_or(("joint", DECK_JOINTS[k]))?;
        deck.0[k] = m.jnt_qposadr()[j] as usize;
        deck.1[k] = m.jnt_dofadr()[j] as usize;
        deck.2[k] = m
            .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, DECK_DRIVES[k])
            .ok_or(("actuator", DECK_DRIVES[k]))?;
    }
    Ok(deck)
}

/// A model's deck chain as MuJoCo holds it, in the order of [`DECK_JOINTS`]: each joint's
/// position and velocity address, its drive, and the drive's control per unit of commanded
/// acceleration (armature/gear). Every instrument's plant places, drives and reads its deck
/// through it.
#[derive(Debug, Clone)]
pub struct DeckDrive {
    /// Each joint's position address (`qpos`).
    pub qpos: [usize; N_DECK],
    /// Each joint's velocity address (`qvel`).
    pub dof: [usize; N_DECK],
    /// Each joint's drive (actuator).
    pub act: [usize; N_DECK],
    ctrl_per_accel: [f64; N_DECK],
}

impl DeckDrive {
    /// The deck chain at the joints' addresses `qpos`, `dof` and the drives `act` of the model
    /// `m`; an error names the joint whose armature (≥ 1e6, so that no reaction of the
    /// instrument moves the deck) or drive gear (> 0) does not make the exact drive.
    pub fn new(
        m: &MjModel,
        qpos: [usize; N_DECK],
        dof: [usize; N_DECK],
        act: [usize; N_DECK],
    ) -> Result<DeckDrive, String> {
        let mut ctrl_per_accel = [0.0; N_DECK];
        for (k, c) in ctrl_per_accel.iter_mut().enumerate() {
            let armature = m.dof_armature()[dof[k]];
            let gear = m.actuator_gear()[act[k]][0];
            if armature < 1e6 || gear <= 0.0 {
                return Err(format!(
                    "deck joint \"{}\" needs armature ≥ 1e6 and its drive a positive gear (docs/physics.md#exact-deck-motion)",
                    DECK_JOINTS[k]
                ));
            }
            *c = armature / gear;
        }
        Ok(DeckDrive { qpos, dof, act, ctrl_per_accel })
    }

    /// Places the deck at the state `deck` (positions and rates), as a plant's reset does.
    pub fn place(&self, data: &mut MjData<Box<MjModel>>, deck: &DeckState) {
        let qpos = data.qpos_mut();
        for k in 0..N_DECK {
            qpos[self.qpos[k]] = deck.q[k];
        }
        let qvel = data.qvel_mut();
        for k in 0..N_DECK {
            qvel[self.dof[k]] = deck.qd[k];
        }
    }

    /// Writes the deck drive's controls for the coming step from the desired mid-step state
    /// `mid` ([`deck_controls`]).
    #[inline]
    pub fn drive(&self, data: &mut MjData<Box<MjModel>>, mid: &DeckState, half_dt_s: f64) {
        let (q, qd) = (self.q(data), self.qd(data));
        let tau = deck_controls(&q, &qd, &self.ctrl_per_accel, mid, half_dt_s);
        let ctrl = data.ctrl_mut();
        for k in 0..N_DECK {
            ctrl[self.act[k]] = tau[k];
        }
    }

    /// The deck joints' positions now.
    #[inline]
    pub fn q(&self, data: &MjData<Box<MjModel>>) -> [f64; N_DECK] {
        let qpos = data.qpos();
        std::array::from_fn(|k| qpos[self.qpos[k]])
    }

    /// The deck joints' rates now.
    #[inline]
    pub fn qd(&self, data: &MjData<Box<MjModel>>) -> [f64; N_DECK] {
        let qvel = data.qvel();
        std::array::from_fn(|k| qvel[self.dof[k]])
    }
}
