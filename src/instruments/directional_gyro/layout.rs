//! The directional gyro recording's default layout (a rerun blueprint, built from the parts of
//! [`crate::output::blueprint`]), so that the first screen tells the story of the run:
//!
//! - left: the summary table (top), the rig in 3-D (world, level frame at the rolling centre),
//!   and the instrument seen from its case with the ×20 arrows and their labels;
//! - right: α − α₀ with the closed-form drift line ω·t, β, and tabs with the other plots and
//!   the context documents.

use crate::instruments::directional_gyro::paths::plot;
use crate::output::blueprint::{Layout, container, spatial, text, time_series, world_camera};
use rerun::external::re_sdk_types::blueprint::components as bpc;

/// Instrument camera (m, case frame): 0.27 m from the gimbal centre, from the starboard
/// quarter and a little above, so the ±0.075 m gimbal fills the view and the arrows (H along
/// the bow axis, the apparent vertical along the deck normal) and their labels stand apart.
const INSTRUMENT_EYE_M: [f32; 3] = [0.21, -0.13, 0.11];

/// What the layout needs to know about the recording.
pub struct LayoutInput<'a> {
    /// Entity of the instrument case (origin of the instrument view, so the gimbal is seen
    /// from the case and its ±3° motion relative to it is visible).
    pub instrument_path: &'a str,
    /// Entities left out of the world view: the display arrows, whose labels would crowd
    /// the small instrument at world scale (they are drawn in the instrument view).
    pub world_excludes: Vec<String>,
    /// Simulated duration (s): the time axes span [0, duration].
    pub duration_s: f64,
    /// Height of the gimbal centre above the rolling centre (m), to frame the world view.
    pub offset_m: f64,
}

/// The layout (see the module documentation).
pub fn default_blueprint(input: &LayoutInput) -> Layout {
    use bpc::ContainerKind::{Horizontal, Tabs, Vertical};
    use bpc::Corner2D::{LeftBottom, RightTop};
    let d = input.duration_s;
    let (eye, target) = world_camera(input.offset_m);
    let world = spatial("rig (world, z up)", "/rig", &input.world_excludes, eye, target);
    let instrument = spatial(
        "instrument, seen from its case (red: H, true scale)",
        input.instrument_path,
        &[],
        INSTRUMENT_EYE_M,
        [0.0; 3],
    );
    let others = container(
        Tabs,
        vec![
            time_series("gimbal angles (deg)", plot::GIMBAL, d, LeftBottom),
            time_series("heading and gimbal error (deg)", plot::HEADING, d, LeftBottom),
            time_series("horizon sensor (deg)", plot::SENSOR, d, LeftBottom),
            time_series("correction torque (N·m)", plot::TORQUE, d, LeftBottom),
            time_series("integrator / north velocity (m/s)", plot::VELOCITY, d, LeftBottom),
            time_series("deck attitude (deg)", plot::DECK, d, LeftBottom),
            text("scenario", "/context/scenario"),
            text("model", "/context/model"),
        ],
        &[],
    );
    // The summary table is 7 lines: about a quarter of the left column.
    let left = container(
        Vertical,
        vec![text("summary", "/context/summary"), world, instrument],
        &[2.7, 3.8, 3.5],
    );
    let right = container(
        Vertical,
        vec![
            // The legend top right: a negative drift (the sign at every roll phase) runs
            // from the top left to the bottom right and leaves that corner free.
            time_series(
                "azimuth drift α − α₀ and closed form ω·t (deg)",
                plot::AZIMUTH,
                d,
                RightTop,
            ),
            time_series("tilt β (deg)", plot::TILT, d, LeftBottom),
            others,
        ],
        &[4.0, 3.0, 3.0],
    );
    Layout { root: container(Horizontal, vec![left, right], &[2.0, 3.0]) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rerun::external::re_log_types::LogMsg;

    /// The layout's entities: the viewport, the panels, 8 time series with their time axis
    /// and range, 2 cameras, 3 text documents, and every view listed in some container.
    #[test]
    fn layout_has_axes_cameras_and_panels() {
        use rerun::log::Chunk;
        let input = LayoutInput {
            instrument_path: "rig/deck/instrument",
            world_excludes: vec!["rig/x".into()],
            duration_s: 300.0,
            offset_m: 2.0,
        };
        let msgs = default_blueprint(&input).root.to_messages().unwrap();
        let mut entities = Vec::new();
        for m in &msgs {
            if let LogMsg::ArrowMsg(store, arrow) = m {
                assert_eq!(store.kind(), rerun::StoreKind::Blueprint);
                entities.push(
                    Chunk::from_arrow_msg(arrow)
                        .unwrap()
                        .entity_path()
                        .to_string()
                        .trim_start_matches('/')
                        .to_string(),
                );
            }
        }
        let count = |suffix: &str| {
            entities.iter().filter(|e| e.starts_with("view/") && e.ends_with(suffix)).count()
        };
        assert_eq!(count("/TimeAxis"), 8, "{entities:?}");
        assert_eq!(count("/VisibleTimeRanges"), 8);
        assert_eq!(count("/EyeControls3D"), 2);
        assert_eq!(count("/ViewContents"), 8 + 2 + 3);
        for e in ["viewport", "blueprint_panel", "selection_panel", "time_panel"] {
            assert!(entities.iter().any(|x| x == e), "no {e}: {entities:?}");
        }
        assert_eq!(
            entities.iter().filter(|e| e.starts_with("container/")).count(),
            4,
            "{entities:?}"
        );
    }
}
