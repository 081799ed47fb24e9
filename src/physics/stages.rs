//! MuJoCo pipeline switches: stages of `mj_step` that add nothing for a given model are
//! turned off once, when the plant is configured.

use crate::config::resolve::{Integrator, PlantInputs};
use mujoco_rs::prelude::{MjData, MjModel, MjtIntegrator, MjtWarning};

/// The numerics every instrument's plant sets first: the scenario's timestep and integrator,
/// then the stages that are no-ops for the model turned off ([`disable_noop_stages`]).
pub fn apply_numerics(m: &mut MjModel, s: &PlantInputs) {
    m.opt_mut().timestep = s.timestep_s;
    m.opt_mut().integrator = match s.integrator {
        Integrator::Rk4 => MjtIntegrator::mjINT_RK4 as i32,
        Integrator::Implicit => MjtIntegrator::mjINT_IMPLICIT as i32,
    };
    disable_noop_stages(m);
}

/// Disables MuJoCo stages that are exact no-ops for the model, measured to save time:
/// springs (mjDSBL_SPRING, −1.4 % of a step's instructions) when no joint, tendon or flex has
/// stiffness, and control clamping (mjDSBL_CLAMPCTRL, −0.2 %) when no actuator is ctrl-limited.
/// Skipping a stage that adds zero leaves every result bit-for-bit the same (checked on the
/// paper cases' summaries). Called when the plant is configured.
pub fn disable_noop_stages(m: &mut MjModel) {
    use mujoco_rs::mujoco_c::mjtDisableBit::{mjDSBL_CLAMPCTRL, mjDSBL_SPRING};
    let zero = |v: &[f64]| v.iter().all(|&k| k == 0.0);
    let no_springs = zero(m.jnt_stiffness())
        && m.jnt_stiffnesspoly().iter().all(|p| zero(p))
        && zero(m.tendon_stiffness())
        && m.tendon_stiffnesspoly().iter().all(|p| zero(p))
        && m.ffi().nflex == 0;
    if no_springs {
        m.opt_mut().disableflags |= mjDSBL_SPRING as i32;
    }
    if m.actuator_ctrllimited().iter().all(|&l| !l) {
        m.opt_mut().disableflags |= mjDSBL_CLAMPCTRL as i32;
    }
}

/// Turns off MuJoCo's sensor stage (mjDSBL_SENSOR): the rig's controller computes its reading
/// from the current state (`physics::sensor`), so `mj_step` need not evaluate the MJCF sensors
/// (nor the accelerometer's extra pass `mj_rnePostConstraint`). The sensors stay in the model,
/// for validation through `Plant::forward_with_sensors`.
pub fn disable_sensor_stage(m: &mut MjModel) {
    use mujoco_rs::mujoco_c::mjtDisableBit::mjDSBL_SENSOR;
    m.opt_mut().disableflags |= mjDSBL_SENSOR as i32;
}

/// Whether a plant's state is finite and MuJoCo raised no bad-acceleration warning: the
/// per-step health check every instrument's run loop makes.
pub fn healthy(data: &MjData<Box<MjModel>>) -> bool {
    data.ffi().warning[MjtWarning::mjWARN_BADQACC as usize].number == 0
        && data.qpos().iter().chain(data.qvel()).all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hinge with a damper and a motor without a control range: no spring, no control limit.
    const MODEL: &str = r#"<mujoco><worldbody><body>
        <joint name="j" type="hinge" axis="0 0 1" damping="2e-4"/>
        <geom type="sphere" size="0.1" mass="1"/>
    </body></worldbody><actuator><motor joint="j"/></actuator></mujoco>"#;

    /// The speed flags are set only where they are exact no-ops: springs off when nothing has
    /// stiffness, clamping off when no control has a range; the spring stage kept on as soon as
    /// a joint has a spring.
    #[test]
    fn noop_stages_are_disabled_only_when_they_are_noops() {
        use mujoco_rs::mujoco_c::mjtDisableBit::{mjDSBL_CLAMPCTRL, mjDSBL_SPRING};
        let spring = mjDSBL_SPRING as i32;
        let clamp = mjDSBL_CLAMPCTRL as i32;
        let mut m = MjModel::from_xml_string(MODEL).unwrap();
        disable_noop_stages(&mut m);
        assert_ne!(m.opt().disableflags & spring, 0, "no springs: the spring stage should be off");
        assert_ne!(m.opt().disableflags & clamp, 0, "no ctrl limits: clamping should be off");

        let with_spring = MODEL.replace(r#"damping="2e-4""#, r#"damping="2e-4" stiffness="1e-3""#);
        assert_ne!(with_spring, MODEL, "the test's edit must hit the model");
        let mut m = MjModel::from_xml_string(&with_spring).unwrap();
        disable_noop_stages(&mut m);
        assert_eq!(
            m.opt().disableflags & spring,
            0,
            "a model with a spring must keep the spring stage"
        );
    }
}
