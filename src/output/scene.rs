//! The rig in 3-D for the recording: MJCF geoms drawn as rerun primitives, posed from
//! MuJoCo's body poses (`xpos`, `xquat` after `mj_kinematics`).
//!
//! Entity tree: only bodies that carry geoms are logged; each one's entity is a child of its
//! nearest logged ancestor's entity (the MJCF tree with geom-less frames folded in), e.g.
//! `rig/deck/instrument/outer_gimbal/housing/rotor`. Each entity holds the body's pose relative
//! to that parent, so a 3-D view whose origin is the instrument case shows the gimbal as seen
//! from the case. Geoms are static children (`…/geoms/<geom name>`). A body's pose is logged
//! over time only if some joint between it and its logged parent moves it; the rotor's spin
//! joint is not drawn (2500 rad/s aliases at any display rate; the rotor is axisymmetric).

use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A body drawn in the recording.
#[derive(Debug, Clone)]
pub struct SceneBody {
    pub body: usize,
    /// Nearest logged ancestor (`None`: the world, i.e. entity `rig`).
    pub parent: Option<usize>,
    pub path: String,
    /// Whether its pose relative to `parent` changes (some non-spin joint in between).
    pub dynamic: bool,
    /// For a body turned by one hinge about its own origin relative to its (direct) parent,
    /// with no orientation offset: (axis, qpos address). Its pose is then `body_pos` and the
    /// rotation (axis, q): logged as an axis-angle, whose constant axis costs ~nothing in
    /// the compressed file (a quaternion's four varying numbers would).
    pub hinge: Option<([f32; 3], usize, [f32; 3])>,
}

/// The drawn bodies, in MuJoCo body order (parents before children).
#[derive(Debug, Clone)]
pub struct Scene {
    pub bodies: Vec<SceneBody>,
    /// Entity path of the housing (for the static H arrow).
    pub housing_path: Option<String>,
    /// Entity path of the instrument case (origin of the instrument view).
    pub instrument_path: String,
    /// Entity of the arrows (child of the instrument case).
    pub arrows_path: String,
}

/// Root entity of the 3-D scene (z up).
pub const ROOT: &str = "rig";

fn body_name(m: &MjModel, b: usize) -> String {
    m.id_to_name(MjtObjBase::mjOBJ_BODY, b)
        .map(str::to_string)
        .unwrap_or_else(|| format!("body{b}"))
}

/// The MuJoCo data the scene is posed from (every instrument's plant holds one).
pub type Data = MjData<Box<MjModel>>;

/// The bodies an instrument's scene is built around.
#[derive(Debug, Clone, Copy)]
pub struct SceneIds {
    /// qpos addresses of the rotors' spin joints (one, or the twin-gyro compass's two), which
    /// are not drawn.
    pub spin_qpos: [Option<usize>; 2],
    /// The instrument's case (origin of the instrument view).
    pub instrument_body: usize,
    /// The body carrying the static H arrow, if any.
    pub housing_body: Option<usize>,
}

impl Scene {
    /// The entity tree of the model a recording draws (display geoms included), around the
    /// instrument's bodies `ids`.
    pub fn of_model(m: &MjModel, ids: SceneIds) -> Scene {
        let nbody = m.ffi().nbody as usize;
        let mut has_geom = vec![false; nbody];
        for &b in m.geom_bodyid() {
            has_geom[b as usize] = true;
        }
        let spin_joints: Vec<usize> = (0..m.ffi().njnt as usize)
            .filter(|&j| ids.spin_qpos.contains(&Some(m.jnt_qposadr()[j] as usize)))
            .collect();
        let moves = |b: usize| {
            let (n, adr) = (m.body_jntnum()[b], m.body_jntadr()[b]);
            (0..n).any(|k| !spin_joints.contains(&((adr + k) as usize)))
        };
        let mut paths: Vec<Option<String>> = vec![None; nbody];
        let mut bodies = Vec::new();
        for b in 1..nbody {
            if !has_geom[b] {
                continue;
            }
            // Walk up to the nearest logged ancestor; note any moving joint on the way.
            let mut dynamic = moves(b);
            let mut a = m.body_parentid()[b] as usize;
            while a != 0 && !has_geom[a] {
                dynamic |= moves(a);
                a = m.body_parentid()[a] as usize;
            }
            let parent = (a != 0).then_some(a);
            let direct = m.body_parentid()[b] as usize == a;
            let (n, adr) = (m.body_jntnum()[b], m.body_jntadr()[b]);
            let identity = m.body_quat()[b] == [1.0, 0.0, 0.0, 0.0];
            let hinge = (direct && identity && n == 1 && dynamic)
                .then_some(adr as usize)
                .filter(|&j| m.jnt_type()[j] == MjtJoint::mjJNT_HINGE && m.jnt_pos()[j] == [0.0; 3])
                .map(|j| {
                    let (ax, p) = (m.jnt_axis()[j], m.body_pos()[b]);
                    (
                        [ax[0] as f32, ax[1] as f32, ax[2] as f32],
                        m.jnt_qposadr()[j] as usize,
                        [p[0] as f32, p[1] as f32, p[2] as f32],
                    )
                });
            let base = parent.and_then(|p| paths[p].clone()).unwrap_or_else(|| ROOT.to_string());
            let path = format!("{base}/{}", body_name(m, b));
            paths[b] = Some(path.clone());
            bodies.push(SceneBody { body: b, parent, path, dynamic, hinge });
        }
        let path_of = |b: usize| paths[b].clone();
        let instrument_path = path_of(ids.instrument_body).unwrap_or_else(|| ROOT.to_string());
        Scene {
            housing_path: ids.housing_body.and_then(path_of),
            arrows_path: format!("{instrument_path}/arrows"),
            instrument_path,
            bodies,
        }
    }

    /// Pose of body `b` relative to `parent` (world if `None`), from current kinematics:
    /// translation (m) and rotation.
    pub fn relative_pose_in(
        data: &Data,
        b: usize,
        parent: Option<usize>,
        disp: &DisplayFrame,
    ) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let (p, q) = world_pose_in(data, b);
        match parent {
            // The root is drawn in the level frame at the rolling centre, so the rig stays in
            // view while the vehicle travels (and the Earth turns) in MuJoCo's inertial world.
            None => (disp.level.inverse() * (p - disp.origin), disp.level.inverse() * q),
            Some(a) => {
                let (pa, qa) = world_pose_in(data, a);
                (qa.inverse() * (p - pa), qa.inverse() * q)
            }
        }
    }
}

/// The frame the 3-D scene is drawn in: the level frame, origin at the rolling centre.
#[derive(Debug, Clone, Copy)]
pub struct DisplayFrame {
    pub origin: Vector3<f64>,
    pub level: UnitQuaternion<f64>,
}

impl DisplayFrame {
    /// From the current kinematics of `data` (the deck body's origin is the rolling centre).
    pub fn at(data: &Data, deck_body: usize, r_level: &nalgebra::Rotation3<f64>) -> DisplayFrame {
        DisplayFrame {
            origin: world_pose_in(data, deck_body).0,
            level: UnitQuaternion::from_rotation_matrix(r_level),
        }
    }
}

/// World pose of body `b`: (xpos, xquat).
pub fn world_pose_in(d: &Data, b: usize) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let p = d.xpos()[b];
    let q = d.xquat()[b];
    (
        Vector3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
    )
}

/// rerun's quaternion (x, y, z, w) from nalgebra's.
pub fn xyzw(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.i as f32, q.j as f32, q.k as f32, q.w as f32]
}

/// One geom as a rerun primitive, in its body's frame.
pub enum Shape {
    Box {
        half: [f32; 3],
    },
    Cylinder {
        radius: f32,
        length: f32,
    },
    /// Rerun capsules start at their origin and extend along +z: the offset is applied.
    Capsule {
        radius: f32,
        length: f32,
    },
    Ellipsoid {
        half: [f32; 3],
    },
}

/// A geom ready to log.
pub struct Geom {
    pub body: usize,
    pub name: String,
    pub shape: Shape,
    pub center: [f32; 3],
    pub quat_xyzw: [f32; 4],
    pub rgba: [u8; 4],
}

/// Reads every drawable geom from the model; returns them and the names of geoms skipped
/// (planes, meshes, height fields: not needed by the built-in model).
pub fn geoms(m: &MjModel) -> (Vec<Geom>, Vec<String>) {
    use mujoco_rs::mujoco_c::_mjtGeomBase::*;
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    for g in 0..m.ffi().ngeom as usize {
        let name = m
            .id_to_name(MjtObjBase::mjOBJ_GEOM, g)
            .map(str::to_string)
            .unwrap_or_else(|| format!("geom{g}"));
        let s = m.geom_size()[g];
        let p = m.geom_pos()[g];
        let q = m.geom_quat()[g];
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let mut center = Vector3::new(p[0], p[1], p[2]);
        let shape = match m.geom_type()[g] {
            mjGEOM_BOX => Shape::Box { half: [s[0] as f32, s[1] as f32, s[2] as f32] },
            mjGEOM_CYLINDER => Shape::Cylinder { radius: s[0] as f32, length: (2.0 * s[1]) as f32 },
            mjGEOM_CAPSULE => {
                center -= rot * Vector3::new(0.0, 0.0, s[1]);
                Shape::Capsule { radius: s[0] as f32, length: (2.0 * s[1]) as f32 }
            }
            mjGEOM_SPHERE => Shape::Ellipsoid { half: [s[0] as f32; 3] },
            mjGEOM_ELLIPSOID => Shape::Ellipsoid { half: [s[0] as f32, s[1] as f32, s[2] as f32] },
            _ => {
                skipped.push(name);
                continue;
            }
        };
        let mat = m.geom_matid()[g];
        // A textured material is usually white (the texture carries the colour): draw it grey.
        let c = match mat {
            m_id if m_id >= 0 && m.mat_rgba()[m_id as usize] == [1.0; 4] => [0.3, 0.33, 0.36, 1.0],
            m_id if m_id >= 0 => m.mat_rgba()[m_id as usize],
            _ => m.geom_rgba()[g],
        };
        let rgba = c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
        out.push(Geom {
            body: m.geom_bodyid()[g] as usize,
            name,
            shape,
            center: [center.x as f32, center.y as f32, center.z as f32],
            quat_xyzw: xyzw(&rot),
            rgba,
        });
    }
    (out, skipped)
}
