//! MuJoCo's position stage taken ahead of a step: an observation that needs the bodies' poses
//! at the current state computes the stage `mj_step` would compute first, and the step then
//! reuses it instead of computing it again.
//!
//! `mj_step` is `mj_checkPos`, `mj_checkVel`, `mj_forward` (= `mj_forwardSkip(mjSTAGE_NONE)`),
//! `mj_checkAcc`, then the integrator. Its position stage (`mj_fwdPosition` and
//! `mj_sensorPos`) depends on `qpos` and the model alone, so when an observation has run it at
//! the same `qpos` (bit for bit), the step may run `mj_forwardSkip(mjSTAGE_POS)` instead: the
//! same arithmetic on the same inputs, so the same state bit for bit, for one position stage
//! less (a directional-gyro observation took `mj_kinematics`, 5 400 instructions, on top of
//! the step's own stage; now it is the step's). The step checks that `qpos` is unchanged and
//! otherwise computes the stage itself, so a state changed between the two is never stepped
//! with stale poses.

use mujoco_rs::mujoco_c::mjtEnableBit::{mjENBL_ENERGY, mjENBL_FWDINV};
use mujoco_rs::prelude::{MjData, MjModel, MjtIntegrator, MjtStage};

/// The position stage of the current state, when it was taken ahead of the next step.
#[derive(Debug, Clone, Default)]
pub struct PositionsAhead {
    /// `qpos` (its bits) when the stage was computed; empty when none is pending.
    qpos_bits: Vec<u64>,
}

impl PositionsAhead {
    /// No stage taken ahead yet.
    pub fn new() -> PositionsAhead {
        PositionsAhead::default()
    }

    /// Computes MuJoCo's position stage at the current state (`mj_fwdPosition`, then
    /// `mj_sensorPos`, as `mj_forward` does): every body's, geom's and site's pose current. The
    /// next [`PositionsAhead::step`] reuses it when the model allows ([`reusable`]); a second
    /// call at the same `qpos` before that step computes nothing again.
    pub fn compute(&mut self, data: &mut MjData<Box<MjModel>>) {
        if self.is_current(data) {
            return;
        }
        data.fwd_position();
        data.sensor_pos();
        self.qpos_bits.clear();
        if reusable(data.model()) {
            self.qpos_bits.extend(data.qpos().iter().map(|q| q.to_bits()));
        }
    }

    /// One `mj_step`; when the position stage of this very state was computed by
    /// [`PositionsAhead::compute`] (and `mj_checkPos` left `qpos` as it was), without
    /// computing it again.
    pub fn step(&mut self, data: &mut MjData<Box<MjModel>>) {
        if self.qpos_bits.is_empty() {
            data.step();
            return;
        }
        data.check_pos();
        data.check_vel();
        let same = self.is_current(data);
        self.qpos_bits.clear();
        let skip = if same { MjtStage::mjSTAGE_POS } else { MjtStage::mjSTAGE_NONE };
        data.forward_skip(skip, false);
        data.check_acc();
        integrate(data);
    }
}

impl PositionsAhead {
    /// Whether a stage is pending and was computed at this very `qpos` (bit for bit).
    fn is_current(&self, data: &MjData<Box<MjModel>>) -> bool {
        !self.qpos_bits.is_empty()
            && data.qpos().iter().map(|q| q.to_bits()).eq(self.qpos_bits.iter().copied())
    }
}

/// Whether `mj_step` of the model is the sequence [`PositionsAhead::step`] repeats: the RK4 or
/// an implicit integrator, no energy (`mj_forward` computes the potential in its position
/// stage) and no forward–inverse comparison.
pub fn reusable(m: &MjModel) -> bool {
    let o = m.opt();
    let integrator = o.integrator;
    let known = integrator == MjtIntegrator::mjINT_RK4 as i32
        || integrator == MjtIntegrator::mjINT_IMPLICIT as i32
        || integrator == MjtIntegrator::mjINT_IMPLICITFAST as i32;
    known && o.enableflags & (mjENBL_ENERGY as i32 | mjENBL_FWDINV as i32) == 0
}

/// The integrator `mj_step` calls for the model's option ([`reusable`] ones only).
fn integrate(data: &mut MjData<Box<MjModel>>) {
    if data.model().opt().integrator == MjtIntegrator::mjINT_RK4 as i32 {
        data.runge_kutta(4);
    } else {
        data.implicit();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A double pendulum with a motor: two hinges whose poses the position stage computes.
    const MODEL: &str = r#"<mujoco><option integrator="RK4" timestep="0.002"/><worldbody>
        <body pos="0 0 1"><joint name="a" type="hinge" axis="1 0 0" damping="0.01"/>
          <geom type="capsule" fromto="0 0 0 0 0.3 0" size="0.02" mass="1"/>
          <body pos="0 0.3 0"><joint name="b" type="hinge" axis="0 1 1" damping="0.01"/>
            <geom type="capsule" fromto="0 0 0 0 0.3 0.1" size="0.02" mass="0.5"/></body>
        </body></worldbody><actuator><motor joint="a"/></actuator></mujoco>"#;

    fn data(integrator: &str) -> MjData<Box<MjModel>> {
        let xml = MODEL.replace("RK4", integrator);
        let m = MjModel::from_xml_string(&xml).unwrap();
        let mut d = MjData::new(Box::new(m));
        d.qpos_mut().copy_from_slice(&[0.7, -0.4]);
        d.qvel_mut().copy_from_slice(&[1.3, 2.1]);
        d
    }

    fn state(d: &MjData<Box<MjModel>>) -> Vec<u64> {
        let poses = d.xpos().iter().flatten();
        d.qpos().iter().chain(d.qvel()).chain(poses).map(|v| v.to_bits()).collect()
    }

    /// Stepping with the position stage taken ahead gives `mj_step`'s state bit for bit, with
    /// every other step taken ahead and the control changed in between (the stage does not
    /// depend on it), for the RK4 and the implicit integrators; and a `qpos` changed after the
    /// stage was taken is stepped with its own poses, not the stale ones.
    #[test]
    fn steps_with_the_stage_ahead_are_mj_steps_bit_for_bit() {
        for integrator in ["RK4", "implicit", "implicitfast"] {
            let (mut plain, mut ahead) = (data(integrator), data(integrator));
            let mut stage = PositionsAhead::new();
            for k in 0..200 {
                let u = (k as f64 * 0.1).sin();
                plain.ctrl_mut()[0] = u;
                plain.step();
                if k % 2 == 0 {
                    stage.compute(&mut ahead);
                }
                ahead.ctrl_mut()[0] = u;
                stage.step(&mut ahead);
                assert_eq!(state(&plain), state(&ahead), "{integrator}, step {k}");
            }
            // Taken twice at one state: the second computes nothing, the step is the same.
            stage.compute(&mut ahead);
            stage.compute(&mut ahead);
            plain.step();
            stage.step(&mut ahead);
            assert_eq!(state(&plain), state(&ahead), "{integrator}, the stage taken twice");
            // A state moved after the stage was taken: the step must not use the old poses, nor
            // a second take return them.
            stage.compute(&mut ahead);
            ahead.qpos_mut()[0] -= 0.2;
            stage.compute(&mut ahead);
            let xpos_now = ahead.xpos().to_vec();
            plain.qpos_mut().copy_from_slice(ahead.qpos());
            plain.kinematics();
            assert_eq!(xpos_now, plain.xpos().to_vec(), "{integrator}, a take after qpos moved");
            stage.compute(&mut ahead);
            ahead.qpos_mut()[1] += 0.3;
            plain.qpos_mut().copy_from_slice(ahead.qpos());
            plain.step();
            stage.step(&mut ahead);
            assert_eq!(state(&plain), state(&ahead), "{integrator}, qpos moved after the stage");
        }
    }

    /// Models whose `mj_step` is another sequence are stepped by `mj_step` itself.
    #[test]
    fn only_the_sequences_it_repeats_are_reused() {
        assert!(reusable(data("RK4").model()));
        assert!(!reusable(data("Euler").model()));
        let energy = MODEL.replace(
            r#"timestep="0.002"/>"#,
            r#"timestep="0.002"><flag energy="enable"/></option>"#,
        );
        assert_ne!(energy, MODEL, "the test's edit must hit the model");
        let m = MjModel::from_xml_string(&energy).unwrap();
        assert!(!reusable(&m), "energy on: mj_forward's position stage also computes it");
    }
}
