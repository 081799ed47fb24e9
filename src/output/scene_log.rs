//! The 3-D scene ([`crate::output::scene`]) logged into a recording, for any instrument: its
//! static geometry (view coordinates, the fixed bodies' poses, the MJCF geoms as rerun
//! primitives) and the moving bodies' poses over time, buffered and sent in columns.

use crate::base::error::RigError;
use crate::output::scene::{self, Data, DisplayFrame, Scene, SceneBody, Shape};
use mujoco_rs::prelude::*;
use rerun::RecordingStream;

/// A recording's error (every recorder's): what rerun said, as the rig's error.
pub fn rec_err(e: impl std::fmt::Display) -> RigError {
    RigError::other(format!("recording: {e}"))
}

/// Static geometry: view coordinates, the fixed bodies' poses (in `disp`, the display frame
/// at t = 0), the hinged bodies' constant translations, and every drawable geom of `model`
/// (the model the recording draws) under its body's entity.
pub(crate) fn log_geometry(
    s: &RecordingStream,
    model: &MjModel,
    data: &Data,
    disp: &DisplayFrame,
    scene: &Scene,
) -> Result<(), RigError> {
    s.log_static(scene::ROOT, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(rec_err)?;
    for b in scene.bodies.iter().filter(|b| !b.dynamic) {
        let (p, q) = Scene::relative_pose_in(data, b.body, b.parent, disp);
        s.log_static(
            b.path.as_str(),
            &rerun::Transform3D::from_translation_rotation(
                [p.x as f32, p.y as f32, p.z as f32],
                rerun::Quaternion::from_xyzw(scene::xyzw(&q)),
            ),
        )
        .map_err(rec_err)?;
    }
    for b in scene.bodies.iter() {
        if let Some((_, _, pos)) = b.hinge {
            s.log_static(
                b.path.as_str(),
                &rerun::Transform3D::update_fields().with_translation(pos),
            )
            .map_err(rec_err)?;
        }
    }
    let (geoms, skipped) = scene::geoms(model);
    if !skipped.is_empty() {
        eprintln!(
            "rig: recording: geoms not drawn (plane/mesh/hfield not supported): {}",
            skipped.join(", ")
        );
    }
    for g in &geoms {
        let Some(body) = scene.bodies.iter().find(|b| b.body == g.body) else {
            continue;
        };
        let path = format!("{}/geoms/{}", body.path, g.name);
        let color =
            rerun::Color::from_unmultiplied_rgba(g.rgba[0], g.rgba[1], g.rgba[2], g.rgba[3]);
        let quat = rerun::Quaternion::from_xyzw(g.quat_xyzw);
        let solid = rerun::FillMode::Solid;
        let res = match g.shape {
            Shape::Box { half } => s.log_static(
                path.as_str(),
                &rerun::Boxes3D::from_centers_and_half_sizes([g.center], [half])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(solid),
            ),
            Shape::Cylinder { radius, length } => s.log_static(
                path.as_str(),
                &rerun::Cylinders3D::from_lengths_and_radii([length], [radius])
                    .with_centers([g.center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(solid),
            ),
            Shape::Capsule { radius, length } => s.log_static(
                path.as_str(),
                &rerun::Capsules3D::from_lengths_and_radii([length], [radius])
                    .with_translations([g.center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(solid),
            ),
            Shape::Ellipsoid { half } => s.log_static(
                path.as_str(),
                &rerun::Ellipsoids3D::from_centers_and_half_sizes([g.center], [half])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(solid),
            ),
        };
        res.map_err(rec_err)?;
    }
    Ok(())
}

/// A moving body's track: (scene body, translations, rotations: xyzw quaternion, or hinge
/// angle in [0]).
type BodyTrack = (SceneBody, Vec<[f32; 3]>, Vec<[f32; 4]>);

/// The moving bodies' poses, buffered between chunks.
pub(crate) struct BodyTracks {
    tracks: Vec<BodyTrack>,
}

impl BodyTracks {
    /// One track per moving body of `scene`.
    pub(crate) fn new(scene: &Scene) -> BodyTracks {
        let tracks = scene
            .bodies
            .iter()
            .filter(|b| b.dynamic)
            .map(|b| (b.clone(), Vec::new(), Vec::new()))
            .collect();
        BodyTracks { tracks }
    }

    /// Buffers every moving body's pose from current kinematics (`disp`: the display frame
    /// now).
    pub(crate) fn push(&mut self, data: &Data, disp: &DisplayFrame) {
        for (b, tr, rot) in &mut self.tracks {
            match b.hinge {
                Some((_, qadr, _)) => rot.push([data.qpos()[qadr] as f32, 0.0, 0.0, 0.0]),
                None => {
                    let (p, q) = Scene::relative_pose_in(data, b.body, b.parent, disp);
                    tr.push([p.x as f32, p.y as f32, p.z as f32]);
                    rot.push(scene::xyzw(&q));
                }
            }
        }
    }

    /// Sends what is buffered, one row per time of `times` (s, the buffered frames' times).
    pub(crate) fn send(&mut self, stream: &RecordingStream, times: &[f64]) -> Result<(), RigError> {
        let time_col = || rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
        for (b, tr, rot) in &mut self.tracks {
            let tr = std::mem::take(tr);
            let rot = std::mem::take(rot);
            let t = match b.hinge {
                // The translation of a hinged body is constant: logged once, statically.
                Some((axis, _, _)) => rerun::Transform3D::update_fields()
                    .with_many_rotation_axis_angle(rot.into_iter().map(|r| {
                        rerun::RotationAxisAngle::new(axis, rerun::Angle::from_radians(r[0]))
                    })),
                None => rerun::Transform3D::update_fields()
                    .with_many_translation(tr)
                    .with_many_quaternion(rot.into_iter().map(rerun::Quaternion::from_xyzw)),
            };
            let cols = t.columns_of_unit_batches().map_err(rec_err)?;
            stream.send_columns(b.path.as_str(), [time_col()], cols).map_err(rec_err)?;
        }
        Ok(())
    }
}
