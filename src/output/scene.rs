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
//!
//! Arrows (world frame, entity `rig/arrows`): the apparent vertical (specific force at the
//! gimbal centre), and, clearly labelled, the same and `H` with their small angles multiplied
//! by [`DISPLAY_GAIN`] so the sub-degree motions are visible. `H` at true scale is a static
//! arrow on the housing (`…/housing/H`), which turns with it.

use crate::physics::observe::Observation;
use crate::physics::plant::Plant;
use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Factor applied to small angles in the arrows labelled "×20" (display only).
pub const DISPLAY_GAIN: f64 = 20.0;
/// Length of the arrows (m): about the gimbal's size.
const ARROW_M: f64 = 0.12;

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
    /// Builds the entity tree from the model the recording draws (display geoms included).
    pub fn new(plant: &Plant) -> Scene {
        Scene::of_model(
            plant.display_model(),
            SceneIds {
                spin_qpos: [Some(plant.ids.spin_qpos), None],
                instrument_body: plant.ids.instrument_body,
                housing_body: Some(plant.ids.housing_body),
            },
        )
    }

    /// [`Scene::new`] for any instrument's model.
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
    pub fn relative_pose(
        plant: &Plant,
        b: usize,
        parent: Option<usize>,
        disp: &DisplayFrame,
    ) -> (Vector3<f64>, UnitQuaternion<f64>) {
        Scene::relative_pose_in(&plant.data, b, parent, disp)
    }

    /// [`Scene::relative_pose`] from any instrument's data.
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

    /// Arrow vectors in the instrument-case frame, from the gimbal centre, current kinematics:
    /// [apparent vertical (tilt ×gain), H (angles ×gain)] (the true-scale apparent vertical
    /// differs from the vertical by < 1°: invisible, so not logged).
    /// `alpha0_rad` is the initial azimuth; `o` gives the observed direction of H and the
    /// specific force at the gimbal centre.
    pub fn arrows(
        plant: &Plant,
        o: &Observation,
        alpha0_rad: f64,
        disp: &DisplayFrame,
    ) -> [[f32; 3]; 2] {
        let (alpha_rad, beta_rad) = (o.alpha_rad, o.beta_rad);
        let f = Vector3::from(o.specific_force_world);
        // Exaggerate in the level frame (α, β are level-frame angles), then back to the world.
        let up = disp.level.inverse() * if f.norm() > 0.0 { f.normalize() } else { Vector3::z() };
        let up_x =
            disp.level * Vector3::new(DISPLAY_GAIN * up.x, DISPLAY_GAIN * up.y, up.z).normalize();
        let (az, el) =
            (alpha0_rad + DISPLAY_GAIN * (alpha_rad - alpha0_rad), DISPLAY_GAIN * beta_rad);
        let h_x = disp.level * Vector3::new(az.sin() * el.cos(), az.cos() * el.cos(), el.sin());
        // World → case frame.
        let (_, q_case) = world_pose(plant, plant.ids.instrument_body);
        let v = |u: Vector3<f64>| {
            let c = q_case.inverse() * (ARROW_M * u);
            [c.x as f32, c.y as f32, c.z as f32]
        };
        [v(up_x), v(h_x)]
    }

    /// Labels and colours of the arrows returned by [`Scene::arrows`].
    pub fn arrow_styles() -> ([String; 2], [[u8; 4]; 2]) {
        let g = DISPLAY_GAIN;
        (
            [
                format!("apparent vertical, tilt ×{g} (display only)"),
                format!("H, α−α₀ and β ×{g} (display only)"),
            ],
            [[60, 200, 255, 255], [255, 140, 40, 255]],
        )
    }

    /// Length of the true-scale H arrow on the housing (m).
    pub fn h_arrow_m() -> f32 {
        (1.3 * ARROW_M) as f32
    }
}

/// The frame the 3-D scene is drawn in: the level frame, origin at the rolling centre.
#[derive(Debug, Clone, Copy)]
pub struct DisplayFrame {
    pub origin: Vector3<f64>,
    pub level: UnitQuaternion<f64>,
}

impl DisplayFrame {
    /// From the current kinematics (the deck body's origin is the rolling centre).
    pub fn of(plant: &Plant, r_level: &nalgebra::Rotation3<f64>) -> DisplayFrame {
        DisplayFrame::at(&plant.data, plant.ids.deck_body, r_level)
    }

    /// [`DisplayFrame::of`] from any instrument's data and its deck body.
    pub fn at(data: &Data, deck_body: usize, r_level: &nalgebra::Rotation3<f64>) -> DisplayFrame {
        DisplayFrame {
            origin: world_pose_in(data, deck_body).0,
            level: UnitQuaternion::from_rotation_matrix(r_level),
        }
    }
}

/// World pose of body `b`: (xpos, xquat).
pub fn world_pose(plant: &Plant, b: usize) -> (Vector3<f64>, UnitQuaternion<f64>) {
    world_pose_in(&plant.data, b)
}

/// [`world_pose`] from any instrument's data.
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
