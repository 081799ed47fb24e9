//! The directional gyro's model names resolved once to MuJoCo's indices ([`Ids`]): the hot
//! loop touches only indices.

use crate::base::error::RigError;
use crate::motion::N_DECK;
use crate::physics::deck_drive::deck_addresses;
use mujoco_rs::prelude::*;

/// Indices into MuJoCo's arrays, resolved by name once.
#[derive(Debug, Clone, PartialEq)]
pub struct Ids {
    pub deck_qpos: [usize; N_DECK],
    pub deck_dof: [usize; N_DECK],
    pub deck_act: [usize; N_DECK],
    pub outer_qpos: usize,
    pub outer_dof: usize,
    pub inner_qpos: usize,
    pub inner_dof: usize,
    pub spin_qpos: usize,
    pub spin_dof: usize,
    pub pendulum_qpos: usize,
    pub pendulum_dof: usize,
    pub spin_act: usize,
    pub correction_act: usize,
    pub latitude_act: usize,
    pub deck_body: usize,
    pub instrument_body: usize,
    pub outer_body: usize,
    pub housing_body: usize,
    pub rotor_body: usize,
    pub pendulum_body: usize,
    /// sensordata address of the accelerometer (3 values, housing frame).
    pub accel_adr: usize,
    /// sensordata address of the pendulum's joint angle.
    pub pendulum_adr: usize,
}

fn find(
    model: &MjModel,
    kind: MjtObjBase,
    what: &str,
    name: &str,
    origin: &str,
) -> Result<usize, RigError> {
    model.name_to_id(kind, name).ok_or_else(|| {
        RigError::input(format!("model {origin}: no {what} named \"{name}\" (the rig needs it)"))
    })
}

/// The model's names resolved to MuJoCo's indices; an error names the element missing.
pub fn resolve(m: &MjModel, origin: &str) -> Result<Ids, RigError> {
    use mujoco_rs::mujoco_c::_mjtObjBase::*;
    let joint = |n: &str| find(m, mjOBJ_JOINT, "joint", n, origin);
    let act = |n: &str| find(m, mjOBJ_ACTUATOR, "actuator", n, origin);
    let body = |n: &str| find(m, mjOBJ_BODY, "body", n, origin);
    let sensor = |n: &str| find(m, mjOBJ_SENSOR, "sensor", n, origin);
    let qadr = |j: usize| m.jnt_qposadr()[j] as usize;
    let dadr = |j: usize| m.jnt_dofadr()[j] as usize;
    let (deck_qpos, deck_dof, deck_act) = deck_addresses(m).map_err(|(what, name)| {
        RigError::input(format!("model {origin}: no {what} named \"{name}\" (the rig needs it)"))
    })?;
    let outer = joint("outer")?;
    let inner = joint("inner")?;
    let spin = joint("spin")?;
    let pend = joint("pendulum")?;
    let accel = sensor("accel")?;
    let pend_sensor = sensor("pendulum_angle")?;
    Ok(Ids {
        deck_qpos,
        deck_dof,
        deck_act,
        outer_qpos: qadr(outer),
        outer_dof: dadr(outer),
        inner_qpos: qadr(inner),
        inner_dof: dadr(inner),
        spin_qpos: qadr(spin),
        spin_dof: dadr(spin),
        pendulum_qpos: qadr(pend),
        pendulum_dof: dadr(pend),
        spin_act: act("spin_motor")?,
        correction_act: act("correction_motor")?,
        latitude_act: act("latitude_motor")?,
        deck_body: body("deck")?,
        instrument_body: body("instrument")?,
        outer_body: body("outer_gimbal")?,
        housing_body: body("housing")?,
        rotor_body: body("rotor")?,
        pendulum_body: body("pendulum")?,
        accel_adr: m.sensor_adr()[accel] as usize,
        pendulum_adr: m.sensor_adr()[pend_sensor] as usize,
    })
}
