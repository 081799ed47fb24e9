//! The gyro-compass's plant: its MJCF (models/gyrocompass.xml, or models/gyrocompass_twin.xml
//! for the twin-gyro design) loaded and configured from the scenario's design, the names it
//! must have resolved once, the deck driven by the shared exact drive, and the damping
//! torquer on the sphere.

use crate::base::error::RigError;
use crate::base::units::{G_M_S2, rad};
use crate::config::limits::MAX_OMEGA_DT;
use crate::config::resolve::PlantInputs;
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::theory::forms::{Design, LevelRates, electric_growth_per_s};
use crate::instruments::gyrocompass::theory::twin::{Linkage, RollAxis};
use crate::instruments::gyrocompass::twin::{self, LinkIds};
use crate::motion::{self, DeckMotion, N_DECK};
use crate::physics::deck_drive::{
    DECK_DRIVES, DECK_JOINTS, DECK_PD_BANDWIDTH_RAD_S, DeckDrive, deck_addresses,
};
use crate::physics::model::{inertia_about, load_model};
use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// The built-in compass model's name after `builtin:` (crate::config::builtin::MODELS).
pub const BUILTIN_MODEL: &str = "builtin:gyrocompass";
/// The twin-gyro design's built-in model.
pub const BUILTIN_TWIN_MODEL: &str = "builtin:gyrocompass_twin";

/// Indices into MuJoCo's arrays, resolved by name once.
#[derive(Debug, Clone)]
struct Ids {
    deck_qpos: [usize; N_DECK],
    deck_dof: [usize; N_DECK],
    deck_act: [usize; N_DECK],
    sphere_qpos: usize,
    sphere_dof: usize,
    /// Each rotor's spin hinge: (qpos address, dof address, servo); one, or the twin's two.
    rotors: Vec<(usize, usize, usize)>,
    sphere_body: usize,
    /// The twin-gyro design's linkage.
    linkage: Option<LinkIds>,
}

/// The compass as simulated: design, geometry and the modes the timestep must resolve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub design: Design,
    pub rotor_speed_rad_s: f64,
    /// Centre of mass of the sphere below the joint, l = P/(m·g) (m), and its mass (kg).
    pub pendulum_length_m: f64,
    pub sphere_mass_kg: f64,
    /// Nutation H/√(A·C), A and C the transverse inertias about the joint (rad/s).
    pub nutation_rad_s: f64,
    /// The sphere's own pendulum about its spin axis, √(P/B) (rad/s).
    pub roll_pendulum_rad_s: f64,
    /// Spin servo's rate kv/J (rad/s).
    pub spin_servo_rad_s: f64,
    /// The sphere's inertia about its spin axis through the joint, B (kg·m², m·l² included).
    pub roll_inertia_kg_m2: f64,
    /// The sphere's own pendulous moment m·g·l (N·m): the design's P for the pendulous
    /// sphere, 0 for the electric design's balanced one (its P is the torquer's).
    pub sphere_pendulous_n_m: f64,
    /// The twin-gyro design's linkage (`theory::twin`): the design's H is its H_eff
    /// with the scissor at rest at the design latitude. `None`: one rotor.
    pub linkage: Option<Linkage>,
}

impl Params {
    /// The sphere about its North axis (B, the liquid's drag, its own P), as the twin's
    /// linkage mode sees it.
    pub fn roll_axis(&self) -> RollAxis {
        RollAxis {
            inertia_kg_m2: self.roll_inertia_kg_m2,
            viscous_n_m_s_rad: self.design.viscous_n_m_s_rad,
            pendulous_n_m: self.sphere_pendulous_n_m,
        }
    }
}

/// MuJoCo model and data of the compass.
pub struct CompassPlant {
    pub data: MjData<Box<MjModel>>,
    ids: Ids,
    pub params: Params,
    /// The deck chain, driven exactly (`crate::physics::deck_drive`).
    pub deck: DeckDrive,
    pub timestep_s: f64,
    /// The model loaded: `sim.model_path`, else the design's built-in one.
    pub model_path: String,
}

impl CompassPlant {
    /// Loads the scenario's compass model (`sim.model_path`, default the built-in one),
    /// sets timestep, integrator, the case's height and the design's pendulous moment, and
    /// checks the timestep against the model's fastest modes.
    pub fn new(s: &PlantInputs, c: &Compass) -> Result<CompassPlant, RigError> {
        let builtin = if c.is_twin() { BUILTIN_TWIN_MODEL } else { BUILTIN_MODEL };
        let path = s.model_path.as_deref().unwrap_or(builtin);
        let model = load_model(path).map_err(|e| RigError::input(format!("model {path}: {e}")))?;
        let mut m = Box::new(model);
        let ids = resolve(&m, path, c.is_twin())?;
        let params = configure(&mut m, &ids, (s, c), path)?;
        let mut modes = vec![
            ("compass nutation ω_n", params.nutation_rad_s),
            ("sphere's pendulum about its spin axis", params.roll_pendulum_rad_s),
            ("spin servo's rate kv/J", params.spin_servo_rad_s),
            ("deck drive's PD bandwidth", DECK_PD_BANDWIDTH_RAD_S),
        ];
        if let Some(l) = &params.linkage {
            let rest =
                l.static_scissor_rad(LevelRates::at_rest(rad(c.design_latitude_deg)).north_rad_s);
            modes.push((
                "sphere's turn about its North axis against the linkage",
                l.fastest_rad_s(&params.roll_axis(), rest),
            ));
        }
        let dt = s.timestep_s;
        if let Some((name, w)) = modes.iter().find(|(_, w)| w * dt > MAX_OMEGA_DT) {
            return Err(RigError::input(format!(
                "sim.timestep_s = {dt} is too long for the {name} ({w:.4} rad/s): ω·dt = {:.3} exceeds {MAX_OMEGA_DT}; use sim.timestep_s ≤ {:.6}",
                w * dt,
                MAX_OMEGA_DT / w
            )));
        }
        let deck = DeckDrive::new(&m, ids.deck_qpos, ids.deck_dof, ids.deck_act)
            .map_err(|e| RigError::input(format!("model {path}: {e}")))?;
        let timestep_s = m.opt().timestep;
        Ok(CompassPlant {
            data: MjData::new(m),
            ids,
            params,
            deck,
            timestep_s,
            model_path: path.to_string(),
        })
    }

    /// Places the deck on its trajectory at t = 0 and the sphere with its spin axis at azimuth
    /// `alpha0_rad` East of North and tilt `theta0_rad` in the level frame, its other axes
    /// level, turning with the level frame (no nutation); spins the rotor.
    pub fn reset(&mut self, motion: &DeckMotion, (alpha0_rad, theta0_rad): (f64, f64)) {
        self.data.reset();
        let deck = motion.joints(0.0);
        let level = motion.level(0.0);
        let ids = self.ids.clone();
        let r_deck =
            motion::deck_rotation(deck.q[motion::YAW], deck.q[motion::PITCH], deck.q[motion::ROLL]);
        let r_sphere = level.r_level
            * Rotation3::from_axis_angle(&Vector3::z_axis(), -alpha0_rad)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), theta0_rad);
        let q_ball = UnitQuaternion::from_rotation_matrix(&(r_deck.inverse() * r_sphere));
        // The ball joint's rate is the sphere's relative to the case, in the sphere's frame.
        let w_rel = r_sphere.inverse()
            * (level.omega_rad_s - motion::deck_angular_velocity(&deck.q, &deck.qd));
        let spin = self.params.rotor_speed_rad_s;
        // The twin's scissor at its rest under the sphere's turn about its North axis (the
        // level frame's rate along it), so that the linkage's own mode starts still.
        let scissor = self
            .params
            .linkage
            .map(|l| l.static_scissor_rad((r_sphere * Vector3::y()).dot(&level.omega_rad_s)));
        self.deck.place(&mut self.data, &deck);
        {
            let qpos = self.data.qpos_mut();
            let q = q_ball.quaternion();
            qpos[ids.sphere_qpos..ids.sphere_qpos + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
            if let (Some(link), Some(e)) = (&ids.linkage, scissor) {
                qpos[link.east.0] = e;
                qpos[link.west.0] = -e;
            }
        }
        {
            let qvel = self.data.qvel_mut();
            qvel[ids.sphere_dof..ids.sphere_dof + 3].copy_from_slice(&[w_rel.x, w_rel.y, w_rel.z]);
            for &(_, dof, _) in &ids.rotors {
                qvel[dof] = spin;
            }
        }
        for &(_, _, act) in &ids.rotors {
            self.data.ctrl_mut()[act] = spin;
        }
        self.set_gravity(&level.gravity_m_s2);
        self.data.forward();
    }

    /// The sphere's attitude in world coordinates from the current joint state: the deck's
    /// attitude times the ball joint's rotation (the case is fixed on the deck).
    pub fn sphere_rotation(&self) -> Matrix3<f64> {
        let qpos = self.data.qpos();
        let q = &qpos[self.ids.sphere_qpos..self.ids.sphere_qpos + 4];
        let ball =
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        let d = |k: usize| qpos[self.ids.deck_qpos[k]];
        motion::deck_rotation(d(motion::YAW), d(motion::PITCH), d(motion::ROLL)).matrix()
            * ball.to_rotation_matrix().matrix()
    }

    /// The spin axis (the sphere's y axis) in world coordinates from the current joint state.
    pub fn spin_axis_world(&self) -> Vector3<f64> {
        self.sphere_rotation().column(1).into_owned()
    }

    /// The torquers for the coming step of `dt_s`: a torque `torque_world` (N·m, world axes)
    /// between the case and the sphere (on the ball joint: the reaction is on the case, which
    /// the exact drive keeps on its track), given the sphere's attitude `r_sphere` now. The
    /// ball joint takes it in the sphere's frame and holds it there over the step: it is
    /// taken at the sphere's attitude at mid-step, `R(t + dt/2)ᵀ·τ = R(t)ᵀ·(τ − (dt/2)·ω × τ)`
    /// to first order, ω the sphere's angular velocity (world), so that it equals the torque
    /// held fixed in the world over the step to O((ω·dt)²) (docs/gyrocompass.md#the-torquers).
    pub fn set_sphere_torque(
        &mut self,
        r_sphere: &Matrix3<f64>,
        torque_world: &Vector3<f64>,
        dt_s: f64,
    ) {
        let c = self.data.cvel()[self.ids.sphere_body];
        let w = Vector3::new(c[0], c[1], c[2]);
        let tau = r_sphere.transpose() * (torque_world - w.cross(torque_world) * (0.5 * dt_s));
        let dof = self.ids.sphere_dof;
        self.data.qfrc_applied_mut()[dof..dof + 3].copy_from_slice(tau.as_slice());
    }

    pub fn set_gravity(&mut self, g: &Vector3<f64>) {
        self.data.model_opt_mut().gravity = [g.x, g.y, g.z];
    }

    /// Whether the state is finite and MuJoCo raised no bad-acceleration warning.
    pub fn healthy(&self) -> bool {
        crate::physics::stages::healthy(&self.data)
    }

    /// Keeps each rotor's spin angle in (−π, π] (it is axisymmetric).
    pub fn wrap_spin(&mut self) {
        for k in 0..self.ids.rotors.len() {
            let q = &mut self.data.qpos_mut()[self.ids.rotors[k].0];
            *q = crate::base::units::wrap_pi(*q);
        }
    }

    /// The twin-gyro's linkage: the scissor angle ε = (link_east − link_west)/2 and the two
    /// frames' common turn (link_east + link_west)/2, which the linkage holds at 0 (rad);
    /// `None` for one rotor.
    pub fn linkage_rad(&self) -> Option<(f64, f64)> {
        let l = self.ids.linkage.as_ref()?;
        let q = self.data.qpos();
        Some((0.5 * (q[l.east.0] - q[l.west.0]), 0.5 * (q[l.east.0] + q[l.west.0])))
    }

    /// Sets the twin-gyro's scissor angle (rad), the frames turned equally and oppositely and
    /// at rest relative to the sphere; for measuring the linkage's own mode from a release.
    pub fn set_scissor(&mut self, scissor_rad: f64) {
        if let Some(l) = self.ids.linkage.clone() {
            self.data.qpos_mut()[l.east.0] = scissor_rad;
            self.data.qpos_mut()[l.west.0] = -scissor_rad;
            self.data.qvel_mut()[l.east.1] = 0.0;
            self.data.qvel_mut()[l.west.1] = 0.0;
            self.data.forward();
        }
    }
}

/// Every breach of the compass's model contract (docs/gyrocompass.md#the-model) in a loaded
/// MJCF: the six deck joints and their drives, the ball joint `sphere` and its body, the rotor's
/// `spin` joint, body and `spin_motor`, the `instrument` case and the `rotor_speed_rad_s` numeric;
/// empty when it meets it. A model with the twin-gyro's linkage (a joint `link_east`,
/// models/gyrocompass_twin.xml) is held against the twin's contract instead: its two rotors'
/// joints, servos and bodies, the linkage's hinges, tendon and equality.
pub fn contract_problems(m: &MjModel) -> Vec<String> {
    let mut out = Vec::new();
    let mut need = |kind: MjtObjBase, what: &str, name: &str| {
        let id = m.name_to_id(kind, name);
        if id.is_none() {
            out.push(format!("no {what} named \"{name}\" (the compass needs it)"));
        }
        id
    };
    for k in 0..N_DECK {
        need(MjtObjBase::mjOBJ_JOINT, "joint", DECK_JOINTS[k]);
        need(MjtObjBase::mjOBJ_ACTUATOR, "actuator", DECK_DRIVES[k]);
    }
    let sphere = need(MjtObjBase::mjOBJ_JOINT, "joint", "sphere");
    need(MjtObjBase::mjOBJ_BODY, "body", "sphere");
    if m.name_to_id(MjtObjBase::mjOBJ_JOINT, "link_east").is_some() {
        for (spin, servo, body) in twin::ROTORS {
            need(MjtObjBase::mjOBJ_JOINT, "joint", spin);
            need(MjtObjBase::mjOBJ_ACTUATOR, "actuator", servo);
            need(MjtObjBase::mjOBJ_BODY, "body", body);
        }
        for (kind, what, name) in twin::LINKAGE {
            need(kind, what, name);
        }
    } else {
        need(MjtObjBase::mjOBJ_JOINT, "joint", "spin");
        need(MjtObjBase::mjOBJ_ACTUATOR, "actuator", "spin_motor");
        need(MjtObjBase::mjOBJ_BODY, "body", "rotor");
    }
    need(MjtObjBase::mjOBJ_BODY, "body", "instrument");
    need(MjtObjBase::mjOBJ_NUMERIC, "numeric", "rotor_speed_rad_s");
    if let Some(j) = sphere
        && m.jnt_type()[j] != MjtJoint::mjJNT_BALL
    {
        out.push("joint \"sphere\" must be a ball joint (the floating gyro-sphere)".into());
    }
    out.extend(crate::physics::deck_drive::drive_kind_problems(m));
    out
}

fn resolve(m: &MjModel, origin: &str, twin: bool) -> Result<Ids, RigError> {
    let find = |kind: MjtObjBase, what: &str, name: &str| {
        m.name_to_id(kind, name).ok_or_else(|| {
            RigError::input(format!(
                "model {origin}: no {what} named \"{name}\" (the compass needs it)"
            ))
        })
    };
    let joint = |n: &str| find(MjtObjBase::mjOBJ_JOINT, "joint", n);
    let act = |n: &str| find(MjtObjBase::mjOBJ_ACTUATOR, "actuator", n);
    let deck = deck_addresses(m).map_err(|(what, name)| {
        RigError::input(format!(
            "model {origin}: no {what} named \"{name}\" (the compass needs it)"
        ))
    })?;
    let sphere = joint("sphere")?;
    if m.jnt_type()[sphere] != MjtJoint::mjJNT_BALL {
        return Err(RigError::input(format!(
            "model {origin}: joint \"sphere\" must be a ball joint (the floating gyro-sphere)"
        )));
    }
    // The twin's linkage first: its message names the design that needs it.
    let linkage = if twin { Some(twin::resolve(m, origin)?) } else { None };
    let names: &[(&str, &str, &str)] =
        if twin { &twin::ROTORS } else { &[("spin", "spin_motor", "rotor")] };
    let mut rotors = Vec::new();
    for (spin, servo, _) in names {
        let j = joint(spin)?;
        rotors.push((m.jnt_qposadr()[j] as usize, m.jnt_dofadr()[j] as usize, act(servo)?));
    }
    Ok(Ids {
        deck_qpos: deck.0,
        deck_dof: deck.1,
        deck_act: deck.2,
        sphere_qpos: m.jnt_qposadr()[sphere] as usize,
        sphere_dof: m.jnt_dofadr()[sphere] as usize,
        rotors,
        sphere_body: find(MjtObjBase::mjOBJ_BODY, "body", "sphere")?,
        linkage,
    })
}

/// Timestep, integrator, the case's height, the rotor speed, and the sphere's centre of mass
/// l = P/(m·g) below the joint for the design's P.
fn configure(
    m: &mut MjModel,
    ids: &Ids,
    (s, c): (&PlantInputs, &Compass),
    origin: &str,
) -> Result<Params, RigError> {
    if let Some(link) = &ids.linkage {
        twin::set_linkage(m, link, c);
    }
    crate::physics::stages::apply_numerics(m, s);
    let instrument = m.name_to_id(MjtObjBase::mjOBJ_BODY, "instrument").ok_or_else(|| {
        RigError::input(format!(
            "model {origin}: no body named \"instrument\" (the compass's case)"
        ))
    })?;
    m.body_pos_mut()[instrument] = [0.0, 0.0, s.offset_m];
    let numeric =
        m.name_to_id(MjtObjBase::mjOBJ_NUMERIC, "rotor_speed_rad_s").ok_or_else(|| {
            RigError::input(format!("model {origin}: no <numeric name=\"rotor_speed_rad_s\">"))
        })?;
    let rotor_speed = m.numeric_data()[m.numeric_adr()[numeric] as usize];
    if let Some(v) = c.sphere_damping_n_m_s_rad {
        for k in 0..3 {
            m.dof_damping_mut()[ids.sphere_dof + k] = v;
        }
    }
    if let Some(link) = &ids.linkage {
        return configure_twin(m, ids, link, c, (origin, rotor_speed));
    }
    let rotor = m.name_to_id(MjtObjBase::mjOBJ_BODY, "rotor").ok_or_else(|| {
        RigError::input(format!("model {origin}: no body named \"rotor\" (the compass's rotor)"))
    })?;
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let (_, spin_dof, spin_act) = ids.rotors[0];
    let j_spin = inertia_about(m, rotor, y) + m.dof_armature()[spin_dof];
    let h = j_spin * rotor_speed;
    let mass = m.body_mass()[ids.sphere_body];
    let sb = ids.sphere_body;
    let about = |m: &MjModel, axis: Vector3<f64>| {
        inertia_about(m, sb, axis) + inertia_about(m, rotor, axis)
    };
    // P is the classic formula's (no inertia) and fixes l; D = 2·ζ·ω₀·H takes ω₀ with the
    // inertias about the joint at that l (m·l² about the horizontal axes).
    let viscous = m.dof_damping()[ids.sphere_dof];
    let tuned = |l: f64| {
        let inertia = (about(m, x) + mass * l * l, about(m, z), viscous);
        Design::tuned(h, inertia, rad(c.design_latitude_deg), c.period_s(), c.damping_ratio)
    };
    let design = tuned(tuned(0.0).pendulous_n_m / (mass * G_M_S2));
    // The electric design: the same P made by the torquer, the sphere balanced (l = 0), D
    // re-tuned with the level filter (docs/gyrocompass.md#the-compensated-design).
    let (design, l) = match c.electric_filter_s() {
        Some(tau) => {
            let inertia = (about(m, x), about(m, z));
            let electric =
                design.electric(inertia, rad(c.design_latitude_deg), c.damping_ratio, tau);
            let electric = electric.ok_or_else(|| {
                RigError::input(format!(
                    "compass.level_filter_s = {tau} is too long for compass.damping_ratio = {} with a {:.1}-s period: the filter's lag keeps the swing's damping below it; use a shorter filter or a lower damping ratio (docs/gyrocompass.md#the-compensated-design)",
                    c.damping_ratio,
                    c.period_s()
                ))
            })?;
            let rest = LevelRates::at_rest(rad(c.design_latitude_deg));
            if let Some(g) = electric_growth_per_s(&electric, &rest).filter(|g| *g > 0.0) {
                return Err(RigError::input(format!(
                    "compass.level_filter_s = {tau} makes the electric design unstable (a mode grows at {g:.3e} /s: the filter's lag on the pendulous torque pumps the nutation); use a longer filter or a larger compass.sphere_damping_n_m_s_rad"
                )));
            }
            (electric, 0.0)
        }
        None => (design, design.pendulous_n_m / (mass * G_M_S2)),
    };
    let sphere_p = if l == 0.0 { 0.0 } else { design.pendulous_n_m };
    m.body_ipos_mut()[ids.sphere_body] = [0.0, 0.0, -l];
    let (a, b, cz) = (about(m, x) + mass * l * l, about(m, y) + mass * l * l, about(m, z));
    let kv = m.actuator_gainprm()[spin_act][0] * m.actuator_gear()[spin_act][0].powi(2);
    Ok(Params {
        design,
        rotor_speed_rad_s: rotor_speed,
        pendulum_length_m: l,
        sphere_mass_kg: mass,
        nutation_rad_s: h / (a * cz).sqrt(),
        roll_pendulum_rad_s: (sphere_p / b).sqrt(),
        spin_servo_rad_s: kv / j_spin,
        roll_inertia_kg_m2: b,
        sphere_pendulous_n_m: sphere_p,
        linkage: None,
    })
}

/// The twin-gyro design (docs/gyrocompass.md#the-twin-gyro-compass): H_eff = 2·H·cos(α − ε_s)
/// from the rotors as modelled, the scissor at rest ε_s at the design latitude; P from the
/// classic formula with H_eff fixes l; D = 2·ζ·ω₀·H_eff with the sphere's composite inertias
/// about the joint (rotor frames and rotors included) at that l.
fn configure_twin(
    m: &mut MjModel,
    ids: &Ids,
    link: &LinkIds,
    c: &Compass,
    (origin, rotor_speed): (&str, f64),
) -> Result<Params, RigError> {
    let sb = ids.sphere_body;
    let geometry = twin::rotors(m, sb, rotor_speed, origin)?;
    let linkage = twin::linkage(m, link, geometry, origin)?;
    let latitude = rad(c.design_latitude_deg);
    let h = linkage
        .effective_h_n_m_s(linkage.static_scissor_rad(LevelRates::at_rest(latitude).north_rad_s));
    let (mass, viscous) = (m.body_mass()[sb], m.dof_damping()[ids.sphere_dof]);
    let mut inertia_at = |l: f64| {
        m.body_ipos_mut()[sb] = [0.0, 0.0, -l];
        twin::composite_inertia(m, sb)
    };
    let tuned = |i: &nalgebra::Matrix3<f64>| {
        Design::tuned(h, (i[(0, 0)], i[(2, 2)], viscous), latitude, c.period_s(), c.damping_ratio)
    };
    let l = tuned(&inertia_at(0.0)).pendulous_n_m / (mass * G_M_S2);
    let inertia = inertia_at(l);
    let design = tuned(&inertia);
    let (a, b, cz) = (inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]);
    let act = ids.rotors[0].2;
    let kv = m.actuator_gainprm()[act][0] * m.actuator_gear()[act][0].powi(2);
    let p = design.pendulous_n_m;
    Ok(Params {
        design,
        rotor_speed_rad_s: rotor_speed,
        pendulum_length_m: l,
        sphere_mass_kg: mass,
        nutation_rad_s: h / (a * cz).sqrt(),
        roll_pendulum_rad_s: (p / b).sqrt(),
        spin_servo_rad_s: kv * rotor_speed / geometry.0,
        roll_inertia_kg_m2: b,
        sphere_pendulous_n_m: p,
        linkage: Some(linkage),
    })
}
