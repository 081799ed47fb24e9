//! The rate gyro's plant: its MJCF (`models/rate_gyro.xml`, carried as `builtin:rate_gyro`)
//! loaded and configured from the scenario, the names it must have resolved once, the deck
//! driven by the rig's shared exact drive (`gyro_rig::physics::deck_drive`), and the gimbal's
//! angle read back.

use crate::config::Table;
use gyro_rig::RigError;
use gyro_rig::config::limits::MAX_OMEGA_DT;
use gyro_rig::config::resolve::PlantInputs;
use gyro_rig::motion::{DeckMotion, N_DECK};
use gyro_rig::physics::deck_drive::{DECK_DRIVES, DECK_JOINTS, DECK_PD_BANDWIDTH_RAD_S, DeckDrive};
use gyro_rig::physics::model::{inertia_about, load_model};
use mujoco_rs::prelude::*;
use nalgebra::Vector3;

/// The model's name after `builtin:` (the crate carries it: `RateGyro::builtins`).
pub const MODEL_NAME: &str = "rate_gyro";
/// What `sim.model_path` is by default.
pub const BUILTIN_MODEL: &str = "builtin:rate_gyro";
/// The model's MJCF.
pub const MODEL_XML: &str = include_str!("../models/rate_gyro.xml");

/// The names the model must have besides the deck chain's (docs/instruments.md).
pub const GIMBAL: &str = "gimbal";
pub const SPIN: &str = "spin";
pub const ROTOR: &str = "rotor";
pub const CASE: &str = "instrument";
pub const ROTOR_SPEED: &str = "rotor_speed_rad_s";

/// The gyro as simulated: what its closed forms are computed from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Params {
    /// The rotor's angular momentum H = J·Ω about its spin axis (N·m·s), J (kg·m²) and Ω (rad/s).
    pub h_n_m_s: f64,
    pub spin_inertia_kg_m2: f64,
    pub rotor_speed_rad_s: f64,
    /// The spring k (N·m/rad) and the damper c (N·m·s/rad) on the gimbal axis.
    pub stiffness_n_m_rad: f64,
    pub damping_n_m_s_rad: f64,
    /// I, everything that turns with the gimbal about its axis (kg·m²): the gimbal's own inertia
    /// about the axis, the rotor's *transverse* inertia (the rotor tilts with the gimbal about a
    /// diameter; its spin inertia J is about another axis and enters through H alone), each
    /// body's m·d² for a centre of mass off the axis, and the joint's armature. Its parts:
    pub inertia_kg_m2: f64,
    pub gimbal_inertia_kg_m2: f64,
    pub rotor_transverse_inertia_kg_m2: f64,
}

/// Indices into MuJoCo's arrays, resolved by name once.
#[derive(Debug, Clone)]
struct Ids {
    deck_qpos: [usize; N_DECK],
    deck_dof: [usize; N_DECK],
    deck_act: [usize; N_DECK],
    gimbal_qpos: usize,
    gimbal_dof: usize,
    spin_qpos: usize,
    spin_dof: usize,
}

/// MuJoCo model and data of the rate gyro.
pub struct Plant {
    pub data: MjData<Box<MjModel>>,
    ids: Ids,
    pub params: Params,
    /// The deck chain, driven exactly (`gyro_rig::physics::deck_drive`).
    pub deck: DeckDrive,
    pub timestep_s: f64,
}

impl Plant {
    /// Loads the scenario's model (`sim.model_path`, default the built-in one), applies the
    /// `[rate_gyro]` overrides, the timestep and integrator and the case's height, and checks
    /// the timestep against the gimbal's natural frequency and the deck drive's bandwidth.
    pub fn new(s: &PlantInputs, t: &Table) -> Result<Plant, RigError> {
        let path = s.model_path.as_deref().unwrap_or(BUILTIN_MODEL);
        let model = load_model(path).map_err(|e| RigError::input(format!("model {path}: {e}")))?;
        let mut m = Box::new(model);
        let problems = contract_problems(&m);
        if let Some(p) = problems.first() {
            return Err(RigError::input(format!("model {path}: {p}")));
        }
        let ids = resolve(&m);
        let params = configure(&mut m, &ids, s, t);
        let modes = [
            (
                "gimbal's natural frequency √(k/I)",
                (params.stiffness_n_m_rad / params.inertia_kg_m2).sqrt(),
            ),
            ("deck drive's PD bandwidth", DECK_PD_BANDWIDTH_RAD_S),
        ];
        let dt = s.timestep_s;
        if let Some((name, w)) = modes.iter().find(|(_, w)| !(w * dt <= MAX_OMEGA_DT)) {
            return Err(RigError::input(format!(
                "sim.timestep_s = {dt} is too long for the {name} ({w:.4} rad/s): ω·dt = {:.3} exceeds {MAX_OMEGA_DT}; use sim.timestep_s ≤ {:.6}",
                w * dt,
                MAX_OMEGA_DT / w
            )));
        }
        let deck = DeckDrive::new(&m, ids.deck_qpos, ids.deck_dof, ids.deck_act)
            .map_err(|e| RigError::input(format!("model {path}: {e}")))?;
        let timestep_s = m.opt().timestep;
        Ok(Plant { data: MjData::new(m), ids, params, deck, timestep_s })
    }

    /// Places the deck on its trajectory at t = 0, the gimbal at `theta0_rad` at rest relative
    /// to the case, and the rotor spinning at Ω relative to the gimbal.
    pub fn reset(&mut self, motion: &DeckMotion, theta0_rad: f64) {
        self.data.reset();
        let deck = motion.joints(0.0);
        let ids = self.ids.clone();
        self.deck.place(&mut self.data, &deck);
        self.data.qpos_mut()[ids.gimbal_qpos] = theta0_rad;
        {
            let qvel = self.data.qvel_mut();
            qvel[ids.spin_dof] = self.params.rotor_speed_rad_s;
        }
        self.set_gravity(&motion.level(0.0).gravity_m_s2);
        self.data.forward();
    }

    pub fn set_gravity(&mut self, g: &Vector3<f64>) {
        self.data.model_opt_mut().gravity = [g.x, g.y, g.z];
    }

    /// The gimbal's deflection θ (rad), positive about the case's x (starboard).
    pub fn deflection_rad(&self) -> f64 {
        self.data.qpos()[self.ids.gimbal_qpos]
    }

    /// Keeps the rotor's spin angle in (−π, π] (it is axisymmetric).
    pub fn wrap_spin(&mut self) {
        let i = self.ids.spin_qpos;
        let q = &mut self.data.qpos_mut()[i];
        *q = gyro_rig::base::units::wrap_pi(*q);
    }
}

/// Every breach of the rate gyro's model contract in a loaded MJCF: the six deck joints and
/// their drives, the case `instrument`, the hinge `gimbal` about the case's x axis, the hinge
/// `spin` about the gimbal's y axis in the body `rotor`, and the numeric `rotor_speed_rad_s`;
/// empty when it meets it.
pub fn contract_problems(m: &MjModel) -> Vec<String> {
    let mut out = Vec::new();
    let mut need = |kind: MjtObjBase, what: &str, name: &str| {
        let id = m.name_to_id(kind, name);
        if id.is_none() {
            out.push(format!("no {what} named \"{name}\" (the rate gyro needs it)"));
        }
        id
    };
    for k in 0..N_DECK {
        need(MjtObjBase::mjOBJ_JOINT, "joint", DECK_JOINTS[k]);
        need(MjtObjBase::mjOBJ_ACTUATOR, "actuator", DECK_DRIVES[k]);
    }
    need(MjtObjBase::mjOBJ_BODY, "body", CASE);
    need(MjtObjBase::mjOBJ_BODY, "body", ROTOR);
    need(MjtObjBase::mjOBJ_NUMERIC, "numeric", ROTOR_SPEED);
    let gimbal = need(MjtObjBase::mjOBJ_JOINT, "joint", GIMBAL);
    let spin = need(MjtObjBase::mjOBJ_JOINT, "joint", SPIN);
    let hinge_about = |j: usize, name: &str, axis: [f64; 3], about: &str| {
        let a = m.jnt_axis()[j];
        let along = a.iter().zip(axis).map(|(x, y)| x * y).sum::<f64>();
        (m.jnt_type()[j] != MjtJoint::mjJNT_HINGE || along < 1.0 - 1e-9)
            .then(|| format!("joint \"{name}\" must be a hinge about {about} (axis {axis:?})"))
    };
    out.extend(gimbal.and_then(|j| {
        hinge_about(j, GIMBAL, [1.0, 0.0, 0.0], "the case's x, the vehicle's lateral axis")
    }));
    out.extend(spin.and_then(|j| hinge_about(j, SPIN, [0.0, 1.0, 0.0], "the gimbal's y, the bow")));
    // The deck drives as the shared drive needs them (plain motors).
    out.extend(gyro_rig::physics::deck_drive::drive_kind_problems(m));
    out
}

/// Indices by name (the contract has been checked).
fn resolve(m: &MjModel) -> Ids {
    let joint = |n: &str| m.name_to_id(MjtObjBase::mjOBJ_JOINT, n).expect("contract checked");
    let act = |n: &str| m.name_to_id(MjtObjBase::mjOBJ_ACTUATOR, n).expect("contract checked");
    let (gimbal, spin) = (joint(GIMBAL), joint(SPIN));
    Ids {
        deck_qpos: std::array::from_fn(|k| m.jnt_qposadr()[joint(DECK_JOINTS[k])] as usize),
        deck_dof: std::array::from_fn(|k| m.jnt_dofadr()[joint(DECK_JOINTS[k])] as usize),
        deck_act: std::array::from_fn(|k| act(DECK_DRIVES[k])),
        gimbal_qpos: m.jnt_qposadr()[gimbal] as usize,
        gimbal_dof: m.jnt_dofadr()[gimbal] as usize,
        spin_qpos: m.jnt_qposadr()[spin] as usize,
        spin_dof: m.jnt_dofadr()[spin] as usize,
    }
}

/// The `[rate_gyro]` overrides (spring, damper, rotor speed), the case's height, the
/// timestep and integrator; the gyro as simulated read back from the model.
fn configure(m: &mut MjModel, ids: &Ids, s: &PlantInputs, t: &Table) -> Params {
    let gimbal_joint = m.name_to_id(MjtObjBase::mjOBJ_JOINT, GIMBAL).expect("contract checked");
    if let Some(k) = t.stiffness_n_m_rad {
        m.jnt_stiffness_mut()[gimbal_joint] = k;
    }
    if let Some(c) = t.damping_n_m_s_rad {
        m.dof_damping_mut()[ids.gimbal_dof] = c;
    }
    let numeric = m.name_to_id(MjtObjBase::mjOBJ_NUMERIC, ROTOR_SPEED).expect("contract checked");
    let adr = m.numeric_adr()[numeric] as usize;
    if let Some(w) = t.rotor_speed_rad_s {
        m.numeric_data_mut()[adr] = w;
    }
    let rotor_speed = m.numeric_data()[adr];
    // After the overrides: a spring set here keeps MuJoCo's spring stage on.
    gyro_rig::physics::stages::apply_numerics(m, s);
    let case = m.name_to_id(MjtObjBase::mjOBJ_BODY, CASE).expect("contract checked");
    m.body_pos_mut()[case] = [0.0, 0.0, s.offset_m];
    let gimbal = m.jnt_bodyid()[gimbal_joint] as usize;
    let rotor = m.name_to_id(MjtObjBase::mjOBJ_BODY, ROTOR).expect("contract checked");
    let x = Vector3::x();
    // m·d² of a centre of mass at `c` (gimbal frame) off the gimbal axis x.
    let off_axis = |body: usize, c: [f64; 3]| m.body_mass()[body] * (c[1] * c[1] + c[2] * c[2]);
    let ig = m.body_ipos()[gimbal];
    let gimbal_i = inertia_about(m, gimbal, x) + off_axis(gimbal, ig);
    let (rp, ri) = (m.body_pos()[rotor], m.body_ipos()[rotor]);
    let rotor_c = [rp[0] + ri[0], rp[1] + ri[1], rp[2] + ri[2]];
    let rotor_i = inertia_about(m, rotor, x) + off_axis(rotor, rotor_c);
    let j_spin = inertia_about(m, rotor, Vector3::y()) + m.dof_armature()[ids.spin_dof];
    Params {
        h_n_m_s: j_spin * rotor_speed,
        spin_inertia_kg_m2: j_spin,
        rotor_speed_rad_s: rotor_speed,
        stiffness_n_m_rad: m.jnt_stiffness()[gimbal_joint],
        damping_n_m_s_rad: m.dof_damping()[ids.gimbal_dof],
        inertia_kg_m2: gimbal_i + rotor_i + m.dof_armature()[ids.gimbal_dof],
        gimbal_inertia_kg_m2: gimbal_i,
        rotor_transverse_inertia_kg_m2: rotor_i,
    }
}
