//! The directional gyro in the recording's 3-D scene (crate::output::scene): its entity tree
//! around the case, the housing and the rotor, and its arrows.
//!
//! Arrows (world frame, entity `rig/arrows`): the apparent vertical (specific force at the
//! gimbal centre), and, clearly labelled, the same and `H` with their small angles multiplied
//! by [`DISPLAY_GAIN`] so the sub-degree motions are visible. `H` at true scale is a static
//! arrow on the housing (`…/housing/H`), which turns with it.

use crate::instruments::directional_gyro::physics::observe::Observation;
use crate::instruments::directional_gyro::physics::plant::Plant;
use crate::output::scene::{DisplayFrame, Scene, SceneIds, world_pose_in};
use nalgebra::Vector3;

/// Factor applied to small angles in the arrows labelled "×20" (display only).
pub const DISPLAY_GAIN: f64 = 20.0;
/// Length of the arrows (m): about the gimbal's size.
const ARROW_M: f64 = 0.12;

/// Builds the entity tree from the model the recording draws (display geoms included).
pub fn scene(plant: &Plant) -> Scene {
    Scene::of_model(
        plant.display_model(),
        SceneIds {
            spin_qpos: [Some(plant.ids.spin_qpos), None],
            instrument_body: plant.ids.instrument_body,
            housing_body: Some(plant.ids.housing_body),
        },
    )
}

/// The frame the scene is drawn in, from the current kinematics (the deck body's origin is the
/// rolling centre).
pub fn display_frame(plant: &Plant, r_level: &nalgebra::Rotation3<f64>) -> DisplayFrame {
    DisplayFrame::at(&plant.data, plant.ids.deck_body, r_level)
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
    let (az, el) = (alpha0_rad + DISPLAY_GAIN * (alpha_rad - alpha0_rad), DISPLAY_GAIN * beta_rad);
    let h_x = disp.level * Vector3::new(az.sin() * el.cos(), az.cos() * el.cos(), el.sin());
    // World → case frame.
    let (_, q_case) = world_pose_in(&plant.data, plant.ids.instrument_body);
    let v = |u: Vector3<f64>| {
        let c = q_case.inverse() * (ARROW_M * u);
        [c.x as f32, c.y as f32, c.z as f32]
    };
    [v(up_x), v(h_x)]
}

/// Labels and colours of the arrows returned by [`arrows`].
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
