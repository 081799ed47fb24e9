//! The plant: the MuJoCo model (configured once at set-up; afterwards only its gravity vector
//! changes, on a moving curved-Earth run) and its data (the mutable state).
//!
//! `Plant::new` loads the MJCF, applies the scenario's instrument parameters and offset, and
//! resolves every name once; the hot loop then touches only indices.

use crate::base::error::RigError;
use crate::config::resolve::PlantInputs;
use crate::instruments::directional_gyro::theory::analytic::Instrument;
use crate::motion::{self, DeckMotion, DeckState, N_DECK};
use crate::physics::model::{inertia_about, load_model, model_text};
use mujoco_rs::prelude::*;
use nalgebra::{Rotation3, Vector3};

/// The built-in model, `models/directional_gyro.xml`, embedded in the binary.
pub const BUILTIN_MODEL: &str = include_str!("../../../../models/directional_gyro.xml");
/// Display name of the built-in model in messages.
pub const BUILTIN_MODEL_NAME: &str = "models/directional_gyro.xml";
/// The built-in model's name (crate::config::builtin::MODELS): what `sim.model_path` is by
/// default.
pub const BUILTIN_MODEL_PATH: &str = "builtin:directional_gyro";

use crate::physics::deck_drive::{
    DECK_DRIVES, DECK_JOINTS, DECK_PD_BANDWIDTH_RAD_S, deck_controls,
};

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

/// Instrument parameters as the rig uses them (after scenario overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroParams {
    pub rotor_speed_rad_s: f64,
    /// Rotor inertia about the spin axis (kg·m²).
    pub rotor_spin_inertia_kg_m2: f64,
    /// H = J·Ω (N·m·s).
    pub h_n_m_s: f64,
    /// Inertia about the inner axis of housing + rotor + pendulum, at zero gimbal angles.
    pub inner_inertia_kg_m2: f64,
    /// Inertia about the outer axis of outer gimbal + housing + rotor + pendulum.
    pub outer_inertia_kg_m2: f64,
    /// The outer gimbal's own part of it (kg·m²).
    pub outer_gimbal_inertia_kg_m2: f64,
    /// Nutation frequency H/√(I_inner·I_outer) (rad/s).
    pub nutation_rad_s: f64,
    /// Housing inertia about the spin axis (kg·m²): what the roll swings about H.
    pub housing_spin_inertia_kg_m2: f64,
    pub outer_damping_n_m_s_rad: f64,
    pub inner_damping_n_m_s_rad: f64,
    pub pendulum_length_m: f64,
    pub pendulum_mass_kg: f64,
    /// Pendulum natural frequency √(m·g·l/I_pivot) (rad/s).
    pub pendulum_freq_rad_s: f64,
    pub pendulum_damping_ratio: f64,
    /// Spin servo's velocity gain kv = gain·gear² (N·m·s/rad).
    pub spin_servo_kv_n_m_s_rad: f64,
}

/// How the plant is built and stepped. [`Engine::LEAN`] is the rig's; [`Engine::REFERENCE`] the
/// earlier configuration, kept as the benchmark's baseline. Each switch on its own leaves the
/// physics unchanged except `stale_sensor` (tests/bench.rs compares the summaries).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Engine {
    /// Step the whole MJCF, display geoms included. Off: the model is compiled without its
    /// display-only elements (`mjs_discardVisual`: every geom here is contact-free and every
    /// body has an explicit inertial, so the dynamics are the same); the recording still draws
    /// the whole model ([`Plant::display_model`]).
    pub display_geoms: bool,
    /// Run MuJoCo's sensor stage in every `mj_step`. Off: the controller computes its reading
    /// from the current state (`physics::sensor`) and the MJCF sensors serve validation only.
    pub sensor_stage: bool,
    /// The controller reads `sensordata` as the last `mj_step` left it (the state at the start
    /// of that step: 1.5·dt old over the next step) instead of the current state. Needs
    /// `sensor_stage`.
    pub stale_sensor: bool,
    /// Refuse a timestep beyond the ω·dt bound (`TimestepBound::check`). Off only for the
    /// benchmark's accuracy frontier, which shows what lies past the bound.
    pub timestep_bound: bool,
}

impl Engine {
    pub const LEAN: Engine = Engine {
        display_geoms: false,
        sensor_stage: false,
        stale_sensor: false,
        timestep_bound: true,
    };
    pub const REFERENCE: Engine = Engine {
        display_geoms: true,
        sensor_stage: true,
        stale_sensor: true,
        timestep_bound: true,
    };
}

impl Default for Engine {
    fn default() -> Engine {
        Engine::LEAN
    }
}

/// MuJoCo model + data of the rig, with resolved indices and the instrument's parameters.
pub struct Plant {
    pub data: MjData<Box<MjModel>>,
    /// The whole model as loaded (display geoms included) with the same scenario parameters:
    /// what the recording draws. `None` when it is the stepped model itself.
    display: Option<Box<MjModel>>,
    pub engine: Engine,
    pub ids: Ids,
    pub gyro: GyroParams,
    /// Armature over drive gear of each deck joint: the drive's control is this times the
    /// commanded acceleration (1 when gear = armature, as in the built-in model).
    deck_ctrl_per_accel: [f64; N_DECK],
    pub timestep_s: f64,
    /// Initial housing rate about the inner axis (rad/s), from the scenario.
    nutation_kick_rad_s: f64,
    /// Initial elevation of H (rad), from the scenario.
    initial_tilt_rad: f64,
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

impl Plant {
    /// Loads the model and applies the instrument's parameters (`inputs`, from
    /// [`crate::config::resolve::Resolved::plant`]), for the rig's [`Engine::LEAN`].
    pub fn new(inputs: &PlantInputs) -> Result<Plant, RigError> {
        Self::with_engine(inputs, Engine::LEAN)
    }

    /// Loads the model and applies the instrument's parameters, for an engine configuration.
    pub fn with_engine(inputs: &PlantInputs, engine: Engine) -> Result<Plant, RigError> {
        let path = inputs.model_path.as_deref();
        let origin = path.unwrap_or(BUILTIN_MODEL_NAME).to_string();
        let model = load_model(path.unwrap_or(BUILTIN_MODEL_PATH))
            .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
        // A model wired otherwise than the rig assumes would run and give wrong numbers.
        let problems = Self::contract_problems(&model);
        if !problems.is_empty() {
            return Err(RigError::input(format!(
                "model {origin} does not meet the rig's contract (docs/model.md; `rig check --model` lists it):\n  - {}",
                problems.join("\n  - ")
            )));
        }
        let mut model = Box::new(model);
        let ids = Self::resolve(&model, &origin)?;
        let gyro = Self::configure(&mut model, &ids, inputs, &origin)?;
        let (mut model, display) = if engine.display_geoms {
            (model, None)
        } else {
            let mut lean = Box::new(Self::without_display_geoms(inputs, &origin)?);
            let lean_ids = Self::resolve(&lean, &origin)?;
            if lean_ids != ids || lean.ffi().nbody != model.ffi().nbody {
                return Err(RigError::input(format!(
                    "model {origin}: removing the display geoms renumbered the rig's bodies, joints or sensors"
                )));
            }
            Self::configure(&mut lean, &lean_ids, inputs, &origin)?;
            (lean, Some(model))
        };
        if !engine.sensor_stage {
            crate::physics::stages::disable_sensor_stage(&mut model);
        }
        // The timestep must resolve the model's fastest modes (scenario::MAX_OMEGA_DT).
        let spin_gear = model.actuator_gear()[ids.spin_act][0];
        let spin_servo = model.actuator_gainprm()[ids.spin_act][0] * spin_gear * spin_gear
            / gyro.rotor_spin_inertia_kg_m2;
        if engine.timestep_bound {
            inputs
                .timestep_bound
                .check(&[
                    ("rotor's nutation ω_n", gyro.nutation_rad_s),
                    ("pendulum's frequency ω_p", gyro.pendulum_freq_rad_s),
                    ("spin servo's rate kv/J", spin_servo),
                    ("deck drive's PD bandwidth", DECK_PD_BANDWIDTH_RAD_S),
                ])
                .map_err(RigError::input)?;
        }
        let mut deck_ctrl_per_accel = [0.0; N_DECK];
        for (k, &dof) in ids.deck_dof.iter().enumerate() {
            let armature = model.dof_armature()[dof];
            if armature < 1e6 {
                return Err(RigError::input(format!(
                    "model {origin}: deck joint \"{}\" has armature {armature} — the exact deck drive needs ≥ 1e6 so that the gyro's reaction cannot move the deck (docs/physics.md#exact-deck-motion)",
                    DECK_JOINTS[k]
                )));
            }
            let gear = model.actuator_gear()[ids.deck_act[k]][0];
            if gear <= 0.0 {
                return Err(RigError::input(format!(
                    "model {origin}: actuator \"{}\" needs a positive gear",
                    DECK_DRIVES[k]
                )));
            }
            deck_ctrl_per_accel[k] = armature / gear;
        }
        let timestep_s = model.opt().timestep;
        let data = MjData::new(model);
        Ok(Plant {
            data,
            display,
            engine,
            ids,
            gyro,
            deck_ctrl_per_accel,
            timestep_s,
            nutation_kick_rad_s: inputs.gyro.nutation_kick_rad_s,
            initial_tilt_rad: crate::base::units::rad(inputs.gyro.initial_tilt_deg),
        })
    }

    /// The instrument's parameters the closed forms use ([`Instrument`]), as simulated.
    pub fn instrument(&self) -> Instrument {
        let g = &self.gyro;
        let mass = |body: usize| self.model().body_mass()[body];
        Instrument {
            h_n_m_s: g.h_n_m_s,
            housing_spin_inertia_kg_m2: g.housing_spin_inertia_kg_m2,
            rotor_spin_inertia_kg_m2: g.rotor_spin_inertia_kg_m2,
            spin_servo_kv_n_m_s_rad: g.spin_servo_kv_n_m_s_rad,
            pendulum_mass_kg: g.pendulum_mass_kg,
            pendulum_length_m: g.pendulum_length_m,
            inner_damping_n_m_s_rad: g.inner_damping_n_m_s_rad,
            outer_damping_n_m_s_rad: g.outer_damping_n_m_s_rad,
            inner_inertia_kg_m2: g.inner_inertia_kg_m2,
            outer_inertia_kg_m2: g.outer_inertia_kg_m2,
            outer_gimbal_inertia_kg_m2: g.outer_gimbal_inertia_kg_m2,
            pendulum_freq_rad_s: g.pendulum_freq_rad_s,
            pendulum_damping_ratio: g.pendulum_damping_ratio,
            rotor_mass_kg: mass(self.ids.rotor_body),
            housing_mass_kg: mass(self.ids.housing_body),
        }
    }

    /// The scenario's model compiled without its display-only elements (`mjs_discardVisual`:
    /// materials, textures and the geoms that take no part in contacts). Bodies, joints,
    /// actuators, sites and sensors keep their indices, so [`Ids`] resolve to the same numbers.
    fn without_display_geoms(inputs: &PlantInputs, origin: &str) -> Result<MjModel, RigError> {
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

    fn resolve(m: &MjModel, origin: &str) -> Result<Ids, RigError> {
        use mujoco_rs::mujoco_c::_mjtObjBase::*;
        let joint = |n: &str| find(m, mjOBJ_JOINT, "joint", n, origin);
        let act = |n: &str| find(m, mjOBJ_ACTUATOR, "actuator", n, origin);
        let body = |n: &str| find(m, mjOBJ_BODY, "body", n, origin);
        let sensor = |n: &str| find(m, mjOBJ_SENSOR, "sensor", n, origin);
        let qadr = |j: usize| m.jnt_qposadr()[j] as usize;
        let dadr = |j: usize| m.jnt_dofadr()[j] as usize;
        let mut deck_qpos = [0; N_DECK];
        let mut deck_dof = [0; N_DECK];
        let mut deck_act = [0; N_DECK];
        for k in 0..N_DECK {
            let j = joint(DECK_JOINTS[k])?;
            deck_qpos[k] = qadr(j);
            deck_dof[k] = dadr(j);
            deck_act[k] = act(DECK_DRIVES[k])?;
        }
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

    /// Every way a model breaks the rig's contract (docs/model.md#the-contract-a-model-must-meet),
    /// one message each, naming the element: missing joints, actuators, bodies and sensors,
    /// joints of the wrong type or axis, deck joints without the drive's armature, deck drives
    /// without a positive gear, an accelerometer of the wrong kind. Empty when it meets it.
    pub fn contract_problems(m: &MjModel) -> Vec<String> {
        use mujoco_rs::mujoco_c::_mjtObjBase::*;
        let mut out = Vec::new();
        let id = |kind, name: &str| m.name_to_id(kind, name);
        let axis_ok = |j: usize, want: [f64; 3], either_sign: bool| {
            let a = m.jnt_axis()[j];
            let dot = a[0] * want[0] + a[1] * want[1] + a[2] * want[2];
            (if either_sign { dot.abs() } else { dot }) > 1.0 - 1e-9
        };
        let hinge = mujoco_rs::mujoco_c::mjtJoint::mjJNT_HINGE as i32;
        let slide = mujoco_rs::mujoco_c::mjtJoint::mjJNT_SLIDE as i32;
        // (name, type, axis in the parent body's frame, either sign allowed)
        let joints: [(&str, i32, [f64; 3], bool); 10] = [
            ("east", slide, [1.0, 0.0, 0.0], false),
            ("north", slide, [0.0, 1.0, 0.0], false),
            ("up", slide, [0.0, 0.0, 1.0], false),
            ("yaw", hinge, [0.0, 0.0, -1.0], false),
            ("pitch", hinge, [1.0, 0.0, 0.0], false),
            ("roll", hinge, [0.0, 1.0, 0.0], false),
            ("outer", hinge, [0.0, 0.0, 1.0], false),
            ("inner", hinge, [1.0, 0.0, 0.0], false),
            ("spin", hinge, [0.0, 1.0, 0.0], false),
            ("pendulum", hinge, [1.0, 0.0, 0.0], true),
        ];
        for (k, (name, ty, axis, either)) in joints.iter().enumerate() {
            let Some(j) = id(mjOBJ_JOINT, name) else {
                out.push(format!("no joint named \"{name}\""));
                continue;
            };
            let kind = if *ty == hinge { "hinge" } else { "slide" };
            if m.jnt_type()[j] as i32 != *ty {
                out.push(format!("joint \"{name}\" must be a {kind}"));
            } else if !axis_ok(j, *axis, *either) {
                let a = m.jnt_axis()[j];
                out.push(format!(
                    "joint \"{name}\" has axis ({}, {}, {}); the rig needs ({}, {}, {}){}",
                    a[0],
                    a[1],
                    a[2],
                    axis[0],
                    axis[1],
                    axis[2],
                    if *either { " or its opposite" } else { "" }
                ));
            }
            if k < N_DECK {
                let arm = m.dof_armature()[m.jnt_dofadr()[j] as usize];
                if arm < 1e6 {
                    out.push(format!(
                        "deck joint \"{name}\" has armature {arm}; the exact deck drive needs ≥ 1e6"
                    ));
                }
            }
        }
        for (k, name) in DECK_DRIVES
            .iter()
            .chain(&["spin_motor", "correction_motor", "latitude_motor"])
            .enumerate()
        {
            match id(mjOBJ_ACTUATOR, name) {
                None => out.push(format!("no actuator named \"{name}\"")),
                Some(a) if k < N_DECK && m.actuator_gear()[a][0] <= 0.0 => {
                    out.push(format!("actuator \"{name}\" needs a positive gear"))
                }
                Some(_) => {}
            }
        }
        for name in ["deck", "instrument", "outer_gimbal", "housing", "rotor", "pendulum"] {
            if id(mjOBJ_BODY, name).is_none() {
                out.push(format!("no body named \"{name}\""));
            }
        }
        match id(mjOBJ_SENSOR, "accel") {
            None => out.push("no sensor named \"accel\"".into()),
            Some(sn)
                if m.sensor_type()[sn] as i32
                    != mujoco_rs::mujoco_c::mjtSensor::mjSENS_ACCELEROMETER as i32 =>
            {
                out.push("sensor \"accel\" must be an accelerometer".into())
            }
            Some(_) => {}
        }
        if id(mjOBJ_SENSOR, "pendulum_angle").is_none() {
            out.push("no sensor named \"pendulum_angle\"".into());
        }
        out.extend(Self::wiring_problems(m));
        out
    }

    /// What the elements are wired to, as the rig assumes (docs/model.md): each actuator drives
    /// its joint (the correction torque about the outer axis, the latitude torque about the
    /// inner one, the spin servo on the rotor, each deck drive on its deck joint); each gimbal
    /// joint moves its body, in the chain deck → instrument → outer_gimbal → housing → rotor,
    /// pendulum; the accelerometer sits at the gimbal centre in the housing (where the ideal
    /// sensor's specific force is taken); `pendulum_angle` reads the pendulum's hinge. Elements
    /// that are missing are reported by [`Plant::contract_problems`] and skipped here.
    fn wiring_problems(m: &MjModel) -> Vec<String> {
        use mujoco_rs::mujoco_c::_mjtObjBase::*;
        let mut out = Vec::new();
        let id = |kind, name: &str| m.name_to_id(kind, name);
        let joint_name = |j: i32| {
            m.id_to_name(mjOBJ_JOINT, j as usize).unwrap_or("an unnamed joint").to_string()
        };
        let body_name =
            |b: i32| m.id_to_name(mjOBJ_BODY, b as usize).unwrap_or("an unnamed body").to_string();
        let drives =
            DECK_DRIVES.iter().zip(DECK_JOINTS.iter()).map(|(a, j)| (*a, *j, "its deck joint"));
        let own = [
            ("spin_motor", "spin", "the rotor's spin"),
            ("correction_motor", "outer", "the correction torque acts about the outer axis"),
            ("latitude_motor", "inner", "the latitude torque acts about the inner axis"),
        ];
        for (act, joint, why) in drives.chain(own) {
            let (Some(a), Some(j)) = (id(mjOBJ_ACTUATOR, act), id(mjOBJ_JOINT, joint)) else {
                continue;
            };
            let joint_trn = mujoco_rs::mujoco_c::mjtTrn::mjTRN_JOINT as i32;
            if m.actuator_trntype()[a] as i32 != joint_trn {
                out.push(format!("actuator \"{act}\" must act on joint \"{joint}\" ({why}), not through a tendon or site"));
            } else if m.actuator_trnid()[a][0] != j as i32 {
                out.push(format!(
                    "actuator \"{act}\" drives joint \"{}\"; the rig needs joint \"{joint}\" ({why})",
                    joint_name(m.actuator_trnid()[a][0])
                ));
            }
        }
        for (joint, body) in [
            ("outer", "outer_gimbal"),
            ("inner", "housing"),
            ("spin", "rotor"),
            ("pendulum", "pendulum"),
        ] {
            let (Some(j), Some(b)) = (id(mjOBJ_JOINT, joint), id(mjOBJ_BODY, body)) else {
                continue;
            };
            if m.jnt_bodyid()[j] != b as i32 {
                out.push(format!(
                    "joint \"{joint}\" moves body \"{}\"; the rig needs it on body \"{body}\"",
                    body_name(m.jnt_bodyid()[j])
                ));
            }
        }
        for (body, parent) in [
            ("instrument", "deck"),
            ("outer_gimbal", "instrument"),
            ("housing", "outer_gimbal"),
            ("rotor", "housing"),
            ("pendulum", "housing"),
        ] {
            let (Some(b), Some(p)) = (id(mjOBJ_BODY, body), id(mjOBJ_BODY, parent)) else {
                continue;
            };
            if m.body_parentid()[b] != p as i32 {
                out.push(format!(
                    "body \"{body}\" hangs from \"{}\"; the rig needs it inside \"{parent}\"",
                    body_name(m.body_parentid()[b])
                ));
            }
        }
        // The gimbal centre is the instrument body's origin: the outer gimbal and the housing
        // pivot there (the sensor and the closed forms put the gimbal centre at offset_m).
        let tiny = |v: [f64; 3]| v.iter().all(|x| x.abs() < 1e-9);
        for body in ["outer_gimbal", "housing"] {
            if let Some(b) = id(mjOBJ_BODY, body)
                && !tiny(m.body_pos()[b])
            {
                let p = m.body_pos()[b];
                out.push(format!(
                    "body \"{body}\" is at ({}, {}, {}) in its parent; the gimbals must pivot at the gimbal centre (0, 0, 0)",
                    p[0], p[1], p[2]
                ));
            }
        }
        if let (Some(sn), Some(housing)) = (id(mjOBJ_SENSOR, "accel"), id(mjOBJ_BODY, "housing")) {
            let site = m.sensor_objid()[sn];
            if m.sensor_objtype()[sn] as i32 == mjOBJ_SITE as i32 && site >= 0 {
                let (site, body) = (site as usize, m.site_bodyid()[site as usize]);
                let p = m.site_pos()[site];
                if body != housing as i32 {
                    out.push(format!(
                        "sensor \"accel\" sits on body \"{}\"; the rig's accelerometer is in the housing at the gimbal centre",
                        body_name(body)
                    ));
                } else if !tiny(p) {
                    out.push(format!(
                        "sensor \"accel\" sits at ({}, {}, {}) in the housing; the rig's accelerometer is at the gimbal centre (0, 0, 0)",
                        p[0], p[1], p[2]
                    ));
                }
            }
        }
        if let (Some(sn), Some(j)) =
            (id(mjOBJ_SENSOR, "pendulum_angle"), id(mjOBJ_JOINT, "pendulum"))
        {
            let reads_joint = m.sensor_objtype()[sn] as i32 == mjOBJ_JOINT as i32;
            if !reads_joint || m.sensor_objid()[sn] != j as i32 {
                out.push(
                    "sensor \"pendulum_angle\" must read joint \"pendulum\" (a jointpos sensor)"
                        .into(),
                );
            }
        }
        out
    }

    /// Applies timestep, integrator, offset and the `[gyro]` overrides to the model.
    fn configure(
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

    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The model the recording draws: the whole MJCF, display geoms included, configured like
    /// the stepped model (bodies have the same indices in both).
    pub fn display_model(&self) -> &MjModel {
        self.display.as_deref().unwrap_or_else(|| self.data.model())
    }

    /// `mj_forward` with MuJoCo's sensor stage on, whatever the engine: fills `sensordata` for
    /// the current state (validation of the rig's own sensor reading). Leaves qpos and qvel
    /// untouched.
    pub fn forward_with_sensors(&mut self) {
        use mujoco_rs::mujoco_c::mjtDisableBit::mjDSBL_SENSOR;
        let flags = self.data.model().opt().disableflags;
        self.data.model_opt_mut().disableflags = flags & !(mjDSBL_SENSOR as i32);
        self.data.forward();
        self.data.model_opt_mut().disableflags = flags;
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.data.time()
    }

    /// Places the deck on its trajectory at t = 0 and the gimbals so that H points North,
    /// elevated by `gyro.initial_tilt_deg` (level by default), with no inertial angular velocity
    /// across H (no initial nutation); spins the rotor. At t = 0 the world is the level frame.
    pub fn reset(&mut self, motion: &DeckMotion) {
        self.data.reset();
        let deck = motion.joints(0.0);
        let ids = self.ids.clone();
        {
            let qpos = self.data.qpos_mut();
            for k in 0..N_DECK {
                qpos[ids.deck_qpos[k]] = deck.q[k];
            }
        }
        {
            let qvel = self.data.qvel_mut();
            for k in 0..N_DECK {
                qvel[ids.deck_dof[k]] = deck.qd[k];
            }
        }
        let r_deck =
            motion::deck_rotation(deck.q[motion::YAW], deck.q[motion::PITCH], deck.q[motion::ROLL]);
        let w_deck = motion::deck_angular_velocity(&deck.q, &deck.qd);
        // Target H in the deck frame; housing y = Rz(q_o)·Rx(q_i)·ŷ = (−sin q_o cos q_i, cos q_o cos q_i, sin q_i).
        let (sb, cb) = self.initial_tilt_rad.sin_cos();
        let h = Vector3::new(0.0, cb, sb);
        let v = r_deck.inverse() * h;
        let q_i = v.z.clamp(-1.0, 1.0).asin();
        let q_o = (-v.x).atan2(v.y);
        // Gimbal rates that cancel the deck's angular velocity across H:
        // e1 = inner axis (⟂ H), e2 = H × e1; ω·e1 = 0, ω·e2 = 0.
        let r_outer = r_deck * Rotation3::from_axis_angle(&Vector3::z_axis(), q_o);
        let z_o = r_outer * Vector3::z();
        let e1 = r_outer * Vector3::x();
        let e2 = h.cross(&e1);
        let qd_o = -w_deck.dot(&e2) / z_o.dot(&e2);
        let qd_i = -w_deck.dot(&e1) + self.nutation_kick_rad_s;
        let spin = self.gyro.rotor_speed_rad_s;
        {
            let qpos = self.data.qpos_mut();
            qpos[ids.outer_qpos] = q_o;
            qpos[ids.inner_qpos] = q_i;
        }
        {
            let qvel = self.data.qvel_mut();
            qvel[ids.outer_dof] = qd_o;
            qvel[ids.inner_dof] = qd_i;
            qvel[ids.spin_dof] = spin;
        }
        self.data.ctrl_mut()[ids.spin_act] = spin;
        self.data.forward();
    }

    /// Writes the deck drive for the step [t, t + dt] from the desired state at mid-step
    /// ([`crate::physics::deck_drive::deck_controls`]).
    #[inline]
    pub fn drive_deck(&mut self, mid: &DeckState, half_dt_s: f64) {
        let (q, qd) = {
            let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
            let q: [f64; N_DECK] = std::array::from_fn(|k| qpos[self.ids.deck_qpos[k]]);
            let qd: [f64; N_DECK] = std::array::from_fn(|k| qvel[self.ids.deck_dof[k]]);
            (q, qd)
        };
        let tau = deck_controls(&q, &qd, &self.deck_ctrl_per_accel, mid, half_dt_s);
        let ctrl = self.data.ctrl_mut();
        for k in 0..N_DECK {
            ctrl[self.ids.deck_act[k]] = tau[k];
        }
    }

    /// Drives the rotor with an induction motor for the coming step (its curve at the current
    /// spin rate, through the velocity actuator).
    #[inline]
    pub fn drive_spin(
        &mut self,
        motor: &crate::instruments::directional_gyro::physics::spin_drive::InductionMotor,
    ) {
        let u = motor.control(self.data.qvel()[self.ids.spin_dof]);
        self.data.ctrl_mut()[self.ids.spin_act] = u;
    }

    /// Sets the correction torque on the outer axis and the compensation torque on the inner.
    #[inline]
    pub fn set_torques(&mut self, outer_n_m: f64, inner_n_m: f64) {
        let ctrl = self.data.ctrl_mut();
        ctrl[self.ids.correction_act] = outer_n_m;
        ctrl[self.ids.latitude_act] = inner_n_m;
    }

    /// Sets MuJoCo's (uniform) gravity vector, world frame (m/s²).
    #[inline]
    pub fn set_gravity(&mut self, g: &Vector3<f64>) {
        self.data.model_opt_mut().gravity = [g.x, g.y, g.z];
    }

    /// One MuJoCo step.
    #[inline]
    pub fn step(&mut self) {
        self.data.step();
    }

    /// Whether the state is finite and MuJoCo raised no bad-acceleration warning.
    pub fn healthy(&self) -> bool {
        let d = self.data.ffi();
        if d.warning[MjtWarning::mjWARN_BADQACC as usize].number > 0 {
            return false;
        }
        self.data.qpos().iter().all(|v| v.is_finite())
            && self.data.qvel().iter().all(|v| v.is_finite())
    }

    /// Keeps the rotor's spin angle in (−π, π] (the rotor is axisymmetric; this only keeps the
    /// number small for long runs).
    pub fn wrap_spin(&mut self) {
        let i = self.ids.spin_qpos;
        let q = &mut self.data.qpos_mut()[i];
        *q = crate::base::units::wrap_pi(*q);
    }

    /// Deck joint positions.
    pub fn deck_q(&self) -> [f64; N_DECK] {
        let qpos = self.data.qpos();
        std::array::from_fn(|k| qpos[self.ids.deck_qpos[k]])
    }
}
