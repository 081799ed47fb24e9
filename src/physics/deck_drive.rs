//! The exact deck drive shared by every instrument's plant (docs/physics.md#exact-deck-motion):
//! each deck joint carries a huge armature and a motor whose torque is the armature times the
//! commanded acceleration plus a small PD term, so no reaction of the instrument moves the deck.
//! The motor's force (gear × control) is written as the joint's applied force, which `mj_step`
//! sums with the actuators' bit for bit, without its actuator stage's work for six controls.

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

/// The deck drives of `m` (those it has, by [`DECK_DRIVES`]' names) that are not plain motors,
/// each as a model-contract line: what `rig check --model` lists with the instrument's own
/// contract, and what [`DeckDrive::new`] refuses.
pub fn drive_kind_problems(m: &MjModel) -> Vec<String> {
    use mujoco_rs::prelude::MjtObjBase;
    DECK_DRIVES
        .iter()
        .filter_map(|name| {
            let a = m.name_to_id(MjtObjBase::mjOBJ_ACTUATOR, name)?;
            (!plain_motor(m, a)).then(|| {
                format!(
                    "deck drive \"{name}\" must be a plain <motor> (gain 1, no bias, no ctrlrange or forcerange, no dynamics): the rig applies its force, gear × control, directly"
                )
            })
        })
        .collect()
}

/// Whether actuator `a` of `m` is a plain motor: force = 1 × control, no bias, no control or
/// force limit, no activation dynamics — the drive whose force [`DeckDrive::drive`] applies
/// directly.
fn plain_motor(m: &MjModel, a: usize) -> bool {
    use mujoco_rs::mujoco_c::{mjtBias, mjtDyn, mjtGain};
    m.actuator_gaintype()[a] == mjtGain::mjGAIN_FIXED
        && m.actuator_gainprm()[a][0] == 1.0
        && m.actuator_biastype()[a] == mjtBias::mjBIAS_NONE
        && m.actuator_dyntype()[a] == mjtDyn::mjDYN_NONE
        && !m.actuator_ctrllimited()[a]
        && !m.actuator_forcelimited()[a]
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
    /// Each drive's gear: its generalised force per unit of control.
    gear: [f64; N_DECK],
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
        let gears: [f64; N_DECK] = std::array::from_fn(|k| m.actuator_gear()[act[k]][0]);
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
            if !plain_motor(m, act[k]) {
                return Err(format!(
                    "deck drive \"{}\" must be a plain <motor> (gain 1, no bias, no ctrlrange or forcerange, no dynamics): the rig applies its force, gear × control, directly (docs/physics.md#exact-deck-motion)",
                    DECK_DRIVES[k]
                ));
            }
        }
        Ok(DeckDrive { qpos, dof, act, ctrl_per_accel, gear: gears })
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

    /// Drives the deck for the coming step from the desired mid-step state `mid`
    /// ([`deck_controls`]): each drive's force, gear × control, as its joint's applied force
    /// (the motor's own control stays zero; MuJoCo's sum of applied and actuator forces is
    /// the same bit for bit).
    #[inline]
    pub fn drive(&self, data: &mut MjData<Box<MjModel>>, mid: &DeckState, half_dt_s: f64) {
        let (q, qd) = (self.q(data), self.qd(data));
        let tau = deck_controls(&q, &qd, &self.ctrl_per_accel, mid, half_dt_s);
        let qfrc = data.qfrc_applied_mut();
        for k in 0..N_DECK {
            qfrc[self.dof[k]] = self.gear[k] * tau[k];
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The deck chain with a pendulum on it, its six drives `DRIVE` (a plain motor by default).
    const MODEL: &str = r#"<mujoco><option integrator="RK4" timestep="0.004"/>
      <default><default class="j"><joint armature="1e10" damping="0"/></default>
        <default class="d"><motor gear="1e10" DRIVE/></default></default>
      <worldbody><body name="vehicle"><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
        <joint name="east" class="j" type="slide" axis="1 0 0"/>
        <joint name="north" class="j" type="slide" axis="0 1 0"/>
        <joint name="up" class="j" type="slide" axis="0 0 1"/>
        <body><joint name="yaw" class="j" type="hinge" axis="0 0 1"/>
          <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
          <body><joint name="pitch" class="j" type="hinge" axis="1 0 0"/>
            <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
            <body><joint name="roll" class="j" type="hinge" axis="0 1 0"/>
              <inertial pos="0 0 0" mass="10" diaginertia="10 3 12"/>
              <body pos="0 0 0.2"><joint name="swing" type="hinge" axis="1 0 0" damping="0.01"/>
                <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" mass="0.4"/></body>
            </body></body></body></body></worldbody>
      <actuator><motor name="drive_east" joint="east" class="d"/>
        <motor name="drive_north" joint="north" class="d"/><motor name="drive_up" joint="up" class="d"/>
        <motor name="drive_yaw" joint="yaw" class="d"/><motor name="drive_pitch" joint="pitch" class="d"/>
        <motor name="drive_roll" joint="roll" class="d"/></actuator></mujoco>"#;

    fn model(drive: &str) -> MjModel {
        MjModel::from_xml_string(&MODEL.replace("DRIVE", drive)).unwrap()
    }

    fn drive_of(m: &MjModel) -> Result<DeckDrive, String> {
        let (qpos, dof, act) = deck_addresses(m).unwrap();
        DeckDrive::new(m, qpos, dof, act)
    }

    /// The drive's force applied directly steps the plant exactly as the same force through the
    /// motors' controls does (MuJoCo's sum of applied and actuator forces, bit for bit), over a
    /// rolling, heaving, turning deck with a pendulum swinging on it.
    #[test]
    fn the_applied_force_steps_as_the_motors_control_bit_for_bit() {
        let m = model("");
        let drive = drive_of(&m).unwrap();
        let (mut applied, mut motors) =
            (MjData::new(Box::new(m.clone())), MjData::new(Box::new(m)));
        let dt = 0.004;
        for n in 0..500 {
            let t = (n as f64 + 0.5) * dt;
            let mut mid = DeckState::default();
            for k in 0..N_DECK {
                let (w, a) = (0.3 + 0.2 * k as f64, 0.05 * (k as f64 + 1.0));
                mid.q[k] = a * (w * t).sin();
                mid.qd[k] = a * w * (w * t).cos();
                mid.qdd[k] = -a * w * w * (w * t).sin();
            }
            drive.drive(&mut applied, &mid, 0.5 * dt);
            let tau = deck_controls(
                &drive.q(&motors),
                &drive.qd(&motors),
                &drive.ctrl_per_accel,
                &mid,
                0.5 * dt,
            );
            for (a, u) in drive.act.iter().zip(tau) {
                motors.ctrl_mut()[*a] = u;
            }
            applied.step();
            motors.step();
            let bits = |d: &MjData<Box<MjModel>>| -> Vec<u64> {
                d.qpos().iter().chain(d.qvel()).map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(&applied), bits(&motors), "step {n}");
        }
        assert!(applied.qpos()[6].abs() > 1e-4, "the pendulum must swing: {}", applied.qpos()[6]);
    }

    /// A drive that is not a plain motor (a control range, a bias, a gain other than 1) would
    /// not exert gear × control: refused, naming it.
    #[test]
    fn a_drive_other_than_a_plain_motor_is_refused() {
        assert!(drive_of(&model("")).is_ok());
        for drive in
            [r#"ctrlrange="-1 1" ctrllimited="true""#, r#"forcerange="-1 1" forcelimited="true""#]
        {
            let e = drive_of(&model(drive)).unwrap_err();
            assert!(
                e.contains("deck drive \"drive_east\" must be a plain <motor>"),
                "{drive}: {e}"
            );
            // The model contract lists all six (the class sets every drive).
            let listed = drive_kind_problems(&model(drive));
            assert_eq!(listed.len(), 6, "{drive}: {listed:?}");
        }
        assert!(drive_kind_problems(&model("")).is_empty());
    }
}
