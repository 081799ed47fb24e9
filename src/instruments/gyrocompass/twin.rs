//! The twin-gyro compass's plant parts (models/gyrocompass_twin.xml,
//! docs/gyrocompass.md#the-twin-gyro-compass): its linkage's names resolved once, the linkage
//! spring set from the scenario, the rotors' geometry read off the model (each rotor's H, the
//! half angle α between the spin axes), and the sphere's composite inertia about its joint,
//! the rotor frames and rotors included. The closed forms are `theory::twin`'s.

use crate::base::error::RigError;
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::theory::twin::Linkage;
use crate::physics::model::inertia_about;
use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The linkage's joints (the two rotor frames' hinges about the sphere's vertical), its spring
/// (a fixed tendon on the scissor angle) and its equality constraint.
#[derive(Debug, Clone)]
pub struct LinkIds {
    /// (qpos address, dof address) of "link_east" and "link_west".
    pub east: (usize, usize),
    pub west: (usize, usize),
    pub tendon: usize,
}

/// The rotor of each frame, by name: (hinge, servo, body).
pub const ROTORS: [(&str, &str, &str); 2] = [
    ("spin_east", "spin_motor_east", "rotor_east"),
    ("spin_west", "spin_motor_west", "rotor_west"),
];

/// The linkage's elements, by kind and name: the two frames' hinges, the spring's tendon and
/// the equality that links them.
pub const LINKAGE: [(MjtObjBase, &str, &str); 4] = [
    (MjtObjBase::mjOBJ_JOINT, "joint", "link_east"),
    (MjtObjBase::mjOBJ_JOINT, "joint", "link_west"),
    (MjtObjBase::mjOBJ_TENDON, "tendon", "linkage"),
    (MjtObjBase::mjOBJ_EQUALITY, "equality", "linkage"),
];

/// The linkage's names resolved, or an error naming what the twin-gyro model lacks.
pub fn resolve(m: &MjModel, origin: &str) -> Result<LinkIds, RigError> {
    let missing = |what: &str, name: &str| {
        RigError::input(format!(
            "model {origin}: no {what} named \"{name}\" (compass.design = \"twin-gyro\" needs the linkage of models/gyrocompass_twin.xml)"
        ))
    };
    let hinge = |name: &str| -> Result<(usize, usize), RigError> {
        let j =
            m.name_to_id(MjtObjBase::mjOBJ_JOINT, name).ok_or_else(|| missing("joint", name))?;
        if m.jnt_type()[j] != MjtJoint::mjJNT_HINGE {
            return Err(RigError::input(format!(
                "model {origin}: joint \"{name}\" must be a hinge (a rotor frame's, about the sphere's vertical)"
            )));
        }
        Ok((m.jnt_qposadr()[j] as usize, m.jnt_dofadr()[j] as usize))
    };
    let (east, west) = (hinge("link_east")?, hinge("link_west")?);
    let tendon = m
        .name_to_id(MjtObjBase::mjOBJ_TENDON, "linkage")
        .ok_or_else(|| missing("tendon", "linkage"))?;
    m.name_to_id(MjtObjBase::mjOBJ_EQUALITY, "linkage")
        .ok_or_else(|| missing("equality", "linkage"))?;
    use mujoco_rs::mujoco_c::mjtDisableBit::{mjDSBL_CONSTRAINT, mjDSBL_EQUALITY};
    if m.opt().disableflags & (mjDSBL_CONSTRAINT as i32 | mjDSBL_EQUALITY as i32) != 0 {
        return Err(RigError::input(format!(
            "model {origin}: the twin-gyro linkage is an equality constraint; the model disables constraints or equalities (<flag constraint=… equality=…>)"
        )));
    }
    Ok(LinkIds { east, west, tendon })
}

/// Sets the linkage spring from `compass.linkage_*` (before the plant's numerics, which turn
/// the spring stage off for a model without stiffness) and the solver's tolerance to 0: its
/// stopping test is scaled by the model's mean inertia, which the deck's 1e10 armature
/// inflates so far that it would stop before its first iteration and leave the frames
/// unlinked (Newton's first iteration solves the one equality row exactly).
pub fn set_linkage(m: &mut MjModel, ids: &LinkIds, c: &Compass) {
    if let Some(k) = c.linkage_stiffness_n_m_rad {
        m.tendon_stiffness_mut()[ids.tendon] = k;
    }
    if let Some(b) = c.linkage_damping_n_m_s_rad {
        m.tendon_damping_mut()[ids.tendon] = b;
    }
    m.opt_mut().tolerance = 0.0;
}

/// A body's orientation and origin in the frame of its ancestor `root` (MuJoCo's body_quat and
/// body_pos composed up the tree).
fn pose_in(m: &MjModel, body: usize, root: usize) -> (UnitQuaternion<f64>, Vector3<f64>) {
    let (mut q, mut p) = (UnitQuaternion::identity(), Vector3::zeros());
    let mut b = body;
    while b != root {
        let bq = m.body_quat()[b];
        let local = UnitQuaternion::from_quaternion(Quaternion::new(bq[0], bq[1], bq[2], bq[3]));
        let bp = m.body_pos()[b];
        p = Vector3::new(bp[0], bp[1], bp[2]) + local * p;
        q = local * q;
        b = m.body_parentid()[b] as usize;
    }
    (q, p)
}

/// The composite inertia of `root`'s subtree about `root`'s origin, in its frame (kg·m²):
/// each body's inertia at its centre of mass, turned into the root's frame, plus m·(|r|²·1 −
/// r·rᵀ) for its centre of mass at r (the model as configured: the sphere's l included).
pub fn composite_inertia(m: &MjModel, root: usize) -> Matrix3<f64> {
    let mut total = Matrix3::zeros();
    for b in 0..m.ffi().nbody as usize {
        let mut a = b;
        while a != root && a != 0 {
            a = m.body_parentid()[a] as usize;
        }
        if a != root {
            continue;
        }
        let (q, p) = pose_in(m, b, root);
        let iq = m.body_iquat()[b];
        let principal =
            q * UnitQuaternion::from_quaternion(Quaternion::new(iq[0], iq[1], iq[2], iq[3]));
        let d = m.body_inertia()[b];
        let r = principal.to_rotation_matrix();
        let ip = m.body_ipos()[b];
        let com = p + q * Vector3::new(ip[0], ip[1], ip[2]);
        let mass = m.body_mass()[b];
        total += r.matrix()
            * Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2]))
            * r.matrix().transpose()
            + mass * (Matrix3::identity() * com.norm_squared() - com * com.transpose());
    }
    total
}

/// The rotors' geometry in the sphere's frame: each rotor's H = J·Ω (J about its spin hinge,
/// armature included) and the half angle α between its spin axis and the sphere's North axis
/// y; an error when the two are not mirror images about y in the horizontal plane (the
/// linkage's closed forms assume it).
pub fn rotors(
    m: &MjModel,
    sphere_body: usize,
    rotor_speed_rad_s: f64,
    origin: &str,
) -> Result<(f64, f64), RigError> {
    let mut found = Vec::new();
    for (joint, _, body) in ROTORS {
        let j = m.name_to_id(MjtObjBase::mjOBJ_JOINT, joint).expect("resolved at load");
        let b = m.name_to_id(MjtObjBase::mjOBJ_BODY, body).ok_or_else(|| {
            RigError::input(format!(
                "model {origin}: no body named \"{body}\" (the twin-gyro's rotor)"
            ))
        })?;
        let ax = m.jnt_axis()[j];
        let local = Vector3::new(ax[0], ax[1], ax[2]).normalize();
        let axis = pose_in(m, b, sphere_body).0 * local;
        let dof = m.jnt_dofadr()[j] as usize;
        let h = (inertia_about(m, b, local) + m.dof_armature()[dof]) * rotor_speed_rad_s;
        found.push((h, axis));
    }
    let ((h_e, a_e), (h_w, a_w)) = (found[0], found[1]);
    let mirror = (a_e.x + a_w.x).abs() < 1e-9 && (a_e.y - a_w.y).abs() < 1e-9;
    if (h_e - h_w).abs() > 1e-9 * h_e || !mirror || a_e.z.abs() > 1e-9 || a_e.x <= 0.0 {
        return Err(RigError::input(format!(
            "model {origin}: the twin-gyro's rotors must be equal, their spin axes horizontal and mirror images about the sphere's North axis, the East one at +α (found H {h_e:.6}, {h_w:.6} N·m·s; axes {a_e:?}, {a_w:?})"
        )));
    }
    Ok((h_e, a_e.y.clamp(-1.0, 1.0).acos()))
}

/// The linkage as simulated: the rotors' geometry, the two frames' inertia about their hinges
/// (each frame with its rotor: the scissor's 2·J_f) and the tendon's stiffness and damping (on
/// the scissor angle: the tendon is (link_east − link_west)/2, checked).
pub fn linkage(
    m: &MjModel,
    ids: &LinkIds,
    (rotor_h_n_m_s, half_angle_rad): (f64, f64),
    origin: &str,
) -> Result<Linkage, RigError> {
    let t = ids.tendon;
    let adr = m.tendon_adr()[t] as usize;
    let coefs: Vec<(usize, f64)> = (adr..adr + m.tendon_num()[t] as usize)
        .map(|w| (m.wrap_objid()[w] as usize, m.wrap_prm()[w]))
        .collect();
    let dof_of = |j: usize| m.jnt_dofadr()[j] as usize;
    let scissor = coefs.len() == 2
        && coefs.iter().any(|&(j, k)| dof_of(j) == ids.east.1 && (k - 0.5).abs() < 1e-12)
        && coefs.iter().any(|&(j, k)| dof_of(j) == ids.west.1 && (k + 0.5).abs() < 1e-12);
    if !scissor {
        return Err(RigError::input(format!(
            "model {origin}: tendon \"linkage\" must be the scissor angle, link_east with coef 0.5 and link_west with −0.5"
        )));
    }
    let frame_inertia = |dof: usize| {
        let body = m.dof_bodyid()[dof] as usize;
        let hinge = m.jnt_axis()[m.dof_jntid()[dof] as usize];
        let axis = Vector3::new(hinge[0], hinge[1], hinge[2]).normalize();
        (composite_inertia(m, body) * axis).dot(&axis) + m.dof_armature()[dof]
    };
    Ok(Linkage {
        rotor_h_n_m_s,
        half_angle_rad,
        scissor_inertia_kg_m2: frame_inertia(ids.east.1) + frame_inertia(ids.west.1),
        stiffness_n_m_rad: m.tendon_stiffness()[t],
        damping_n_m_s_rad: m.tendon_damping()[t],
    })
}
