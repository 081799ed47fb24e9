//! The directional gyro's model contract (docs/model.md#the-contract-a-model-must-meet): every
//! way a loaded MJCF breaks it, one message each.

use super::plant::Plant;
use crate::motion::N_DECK;
use crate::physics::deck_drive::{DECK_DRIVES, DECK_JOINTS};
use mujoco_rs::prelude::*;

impl Plant {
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
        out.extend(crate::physics::deck_drive::drive_kind_problems(m));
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
}
