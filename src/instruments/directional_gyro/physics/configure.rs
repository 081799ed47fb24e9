//! The scenario's instrument parameters applied to the directional gyro's model: timestep,
//! integrator, offset, the `[gyro]` overrides and imperfections, and the model without its
//! display-only elements.

use super::ids::Ids;
use super::plant::{BUILTIN_MODEL_PATH, GyroParams, Plant};
use crate::base::error::RigError;
use crate::config::resolve::PlantInputs;
use crate::physics::model::{inertia_about, model_text};
use mujoco_rs::prelude::*;
use nalgebra::Vector3;

impl Plant {
    /// The scenario's model compiled without its display-only elements (`mjs_discardVisual`:
    /// materials, textures and the geoms that take no part in contacts). Bodies, joints,
    /// actuators, sites and sensors keep their indices, so [`Ids`] resolve to the same numbers.
    pub(super) fn without_display_geoms(
        inputs: &PlantInputs,
        origin: &str,
    ) -> Result<MjModel, RigError> {
        let path = inputs.model_path.as_deref().unwrap_or(BUILTIN_MODEL_PATH);
        let spec =
            match model_text(path).map_err(|e| RigError::input(format!("model {origin}: {e}")))? {
                Some(text) => MjSpec::from_xml_string(text),
                None => MjSpec::from_xml(path),
            };
        let fail = |e: MjEditError| RigError::input(format!("model {origin}: {e}"));
        let mut spec = spec.map_err(fail)?;
        spec.discard_visual().map_err(fail)?;
        spec.compile().map_err(fail)
    }

    /// Applies timestep, integrator, offset and the `[gyro]` overrides to the model.
    pub(super) fn configure(
        m: &mut MjModel,
        ids: &Ids,
        s: &PlantInputs,
        origin: &str,
    ) -> Result<GyroParams, RigError> {
        crate::physics::stages::apply_numerics(m, s);
        // Instrument offset z_c along the deck normal; the mast geom is redrawn to match.
        m.body_pos_mut()[ids.instrument_body] = [0.0, 0.0, s.offset_m];
        if let Some(mast) = m.name_to_id(MjtObjBase::mjOBJ_GEOM, "mast") {
            let top = s.offset_m - 0.1 * s.offset_m.signum();
            m.geom_pos_mut()[mast] = [0.0, 0.0, top / 2.0];
            m.geom_size_mut()[mast][1] = (top / 2.0).abs().max(1e-3);
        }

        let g = &s.gyro;
        if let Some(c) = g.outer_damping_n_m_s_rad {
            m.dof_damping_mut()[ids.outer_dof] = c;
        }
        if let Some(c) = g.inner_damping_n_m_s_rad {
            m.dof_damping_mut()[ids.inner_dof] = c;
        }
        Self::apply_imperfections(m, ids, g);
        // Pendulum: a bob of mass m at arm l (body_ipos) on a hinge ∥ the inner axis.
        // ω_p = √(m·g·l / I_pivot), damping c = 2·ζ·ω_p·I_pivot.
        let pb = ids.pendulum_body;
        let g_m_s2 = -m.opt().gravity[2];
        let pendulum = |m: &MjModel| {
            let mass = m.body_mass()[pb];
            let p = m.body_ipos()[pb];
            let len = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let pivot = mass * len * len
                + inertia_about(m, pb, Vector3::x())
                + m.dof_armature()[ids.pendulum_dof];
            let freq = (mass * g_m_s2 * len / pivot).sqrt();
            (mass, len, pivot, freq)
        };
        let (_, _, pivot0, freq0) = pendulum(m);
        let zeta_model = m.dof_damping()[ids.pendulum_dof] / (2.0 * freq0 * pivot0);
        if let Some(l) = g.pendulum_length_m {
            m.body_ipos_mut()[pb] = [0.0, 0.0, -l];
        }
        let (pend_mass, pend_len, pend_pivot_inertia, pend_freq) = pendulum(m);
        let pend_zeta = g.pendulum_damping_ratio.unwrap_or(zeta_model);
        m.dof_damping_mut()[ids.pendulum_dof] = 2.0 * pend_zeta * pend_freq * pend_pivot_inertia;

        let rotor_speed = match g.rotor_speed_rad_s {
            Some(w) => w,
            None => {
                let id = m.name_to_id(MjtObjBase::mjOBJ_NUMERIC, "rotor_speed_rad_s").ok_or_else(|| {
                    RigError::input(format!(
                        "model {origin}: no <numeric name=\"rotor_speed_rad_s\"> and no gyro.rotor_speed_rad_s in the scenario"
                    ))
                })?;
                m.numeric_data()[m.numeric_adr()[id] as usize]
            }
        };
        if let Some(motor) =
            crate::instruments::directional_gyro::physics::spin_drive::InductionMotor::from_scenario(
                g,
                rotor_speed,
            )
        {
            // The induction motor drives through the velocity actuator with its stiffness as kv
            // (crate::instruments::directional_gyro::physics::spin_drive), which the timestep bound then sees.
            let kv = motor.stiffness_n_m_s_rad();
            // SAFETY: plain parameters of a valid actuator index.
            unsafe {
                m.actuator_gainprm_mut()[ids.spin_act][0] = kv;
                m.actuator_biasprm_mut()[ids.spin_act][2] = -kv;
            }
        }
        let j_spin =
            inertia_about(m, ids.rotor_body, Vector3::y()) + m.dof_armature()[ids.spin_dof];
        let h = j_spin * rotor_speed;
        let x = Vector3::x();
        let z = Vector3::z();
        let inner_inertia = inertia_about(m, ids.housing_body, x)
            + inertia_about(m, ids.rotor_body, x)
            + pend_pivot_inertia
            + m.dof_armature()[ids.inner_dof];
        let outer_gimbal_inertia =
            inertia_about(m, ids.outer_body, z) + m.dof_armature()[ids.outer_dof];
        let outer_inertia = outer_gimbal_inertia
            + inertia_about(m, ids.housing_body, z)
            + inertia_about(m, ids.rotor_body, z)
            + inertia_about(m, pb, z);
        Ok(GyroParams {
            rotor_speed_rad_s: rotor_speed,
            rotor_spin_inertia_kg_m2: j_spin,
            h_n_m_s: h,
            inner_inertia_kg_m2: inner_inertia,
            outer_inertia_kg_m2: outer_inertia,
            outer_gimbal_inertia_kg_m2: outer_gimbal_inertia,
            nutation_rad_s: h / (inner_inertia * outer_inertia).sqrt(),
            housing_spin_inertia_kg_m2: inertia_about(m, ids.housing_body, Vector3::y()),
            outer_damping_n_m_s_rad: m.dof_damping()[ids.outer_dof],
            inner_damping_n_m_s_rad: m.dof_damping()[ids.inner_dof],
            pendulum_length_m: pend_len,
            pendulum_mass_kg: pend_mass,
            pendulum_freq_rad_s: pend_freq,
            pendulum_damping_ratio: pend_zeta,
            spin_servo_kv_n_m_s_rad: m.actuator_gainprm()[ids.spin_act][0]
                * m.actuator_gear()[ids.spin_act][0].powi(2),
        })
    }

    /// The instrument's imperfections (`[gyro]` keys, docs/physics.md#instrument-imperfections):
    /// centre-of-mass offsets of the rotor (along its spin axis y) and of the housing (along its
    /// z), and Coulomb friction of the gimbal bearings. MuJoCo's friction loss is a constraint,
    /// so the constraint and friction-loss stages are switched on only when a friction is set:
    /// the frictionless model keeps its cost.
    fn apply_imperfections(m: &mut MjModel, ids: &Ids, g: &crate::config::scenario::Gyro) {
        use mujoco_rs::mujoco_c::mjtDisableBit::{mjDSBL_CONSTRAINT, mjDSBL_FRICTIONLOSS};
        // Moving a centre of mass off the body origin: MuJoCo skips the inertial frame of a
        // body compiled with it on the origin (body_sameframe), so that flag is cleared too.
        let offset = |m: &mut MjModel, body: usize, axis: usize, by: f64| {
            if by != 0.0 {
                m.body_ipos_mut()[body][axis] += by;
                // SAFETY: `body` is a valid body index of this model (resolved by name).
                unsafe { *m.ffi_mut().body_sameframe.add(body) = 0 };
            }
        };
        offset(m, ids.rotor_body, 1, g.rotor_offset_along_spin_m);
        if let Some(kv) = g.spin_servo_kv_n_m_s_rad {
            // A velocity servo is gain kv, bias −kv·ω (MuJoCo's <velocity> actuator).
            // SAFETY: plain parameters of a valid actuator index; no derived quantity depends on them.
            unsafe {
                m.actuator_gainprm_mut()[ids.spin_act][0] = kv;
                m.actuator_biasprm_mut()[ids.spin_act][2] = -kv;
            }
        }
        offset(m, ids.housing_body, 2, g.housing_offset_along_normal_m);
        if g.outer_friction_n_m > 0.0 || g.inner_friction_n_m > 0.0 {
            for (dof, f) in
                [(ids.outer_dof, g.outer_friction_n_m), (ids.inner_dof, g.inner_friction_n_m)]
            {
                m.dof_frictionloss_mut()[dof] = f;
                // Near-hard friction: MuJoCo's friction is a soft constraint, and a stuck outer
                // bearing creeps at a rate set by its impedance (default 0.9) and time constant
                // (0.02 s); 0.99999 and 0.01 s (≥ 2·dt for the RK4 step at the default
                // timestep) keep the creep through the dead band small (docs/physics.md#instrument-imperfections).
                m.dof_solimp_mut()[dof][..2].copy_from_slice(&[0.99999, 0.99999]);
                m.dof_solref_mut()[dof][0] = 0.01;
            }
            m.opt_mut().disableflags &= !(mjDSBL_CONSTRAINT as i32 | mjDSBL_FRICTIONLOSS as i32);
            // The solver's stopping test is scaled by the model's mean inertia, which the deck's
            // 1e10 armature inflates by 13 orders of magnitude: it would stop before its first
            // iteration and apply no friction. Tolerance 0 lets Newton run to its exact
            // solution (one or two iterations for these two friction rows).
            m.opt_mut().tolerance = 0.0;
        }
    }
}
