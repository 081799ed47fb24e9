//! The gyro-compass recording's default layout (a rerun blueprint, built from the parts of
//! [`crate::output::blueprint`]):
//!
//! - left: the summary table (top) and the settle spiral (tilt θ against azimuth α, a 2-D
//!   view of the whole run's path, coloured by time);
//! - right: the heading error with the closed-form settle point beside it, the spin axis'
//!   tilt with its closed-form settle tilt, and tabs with the deck's attitude, the vehicle's
//!   speed and heading, the rig in 3-D (deck, binnacle, sphere), the compass seen from its
//!   case, and the context documents.
//!
//! The spiral shows the whole run whatever the time cursor (the viewer opens a file at its
//! start, where a path up to the cursor would be one point).

use crate::instruments::gyrocompass::paths as p;
use crate::output::blueprint::{
    Layout, Part, container, property, spatial, text, time_series, world_camera,
};
use rerun::external::re_sdk_types::blueprint::archetypes as bpa;
use rerun::external::re_sdk_types::blueprint::components as bpc;
use rerun::external::re_sdk_types::datatypes;

/// The compass camera (m, case frame): about 1 m from the sphere's centre (radius 0.25 m),
/// from starboard, a little forward and above, so the spin axis (its arrow) points to the
/// right across the view and the card and the rotor are seen from above.
const COMPASS_EYE_M: [f32; 3] = [0.9, 0.2, 0.45];

/// What the layout needs to know about the recording.
pub struct CompassLayoutInput {
    /// Simulated duration (s): the time axes span [0, duration].
    pub duration_s: f64,
    /// Height of the case above the rolling centre (m), to frame the world view.
    pub offset_m: f64,
    /// How much the spiral's tilt axis is magnified for display (the title says it).
    pub tilt_display_gain: f64,
    /// The 3-D scene's case entity, when the rig is drawn.
    pub instrument_path: Option<String>,
}

/// The settle spiral: a 2-D view of the spin axis' path over the whole run.
fn spiral(gain: f64) -> Part {
    let ranges =
        bpa::VisibleTimeRanges::new([bpc::VisibleTimeRange(datatypes::VisibleTimeRange {
            timeline: crate::output::blueprint::TIMELINE.into(),
            range: datatypes::TimeRange {
                start: datatypes::TimeRangeBoundary::Infinite,
                end: datatypes::TimeRangeBoundary::Infinite,
            },
        })]);
    Part::View {
        class: "2D",
        name: format!(
            "settle spiral: spin axis' tilt θ (up, drawn ×{gain}) against azimuth α (East right), deg"
        ),
        origin: format!("/{}", p::SPIRAL),
        contents: vec!["$origin/**".into()],
        properties: vec![property("VisibleTimeRanges", &ranges)],
    }
}

/// The layout (see the module documentation).
pub fn compass_blueprint(input: &CompassLayoutInput) -> Layout {
    use bpc::ContainerKind::{Horizontal, Tabs, Vertical};
    use bpc::Corner2D::{LeftBottom, RightTop};
    let d = input.duration_s;
    let left = vec![text("summary", "/context/summary"), spiral(input.tilt_display_gain)];
    let mut tabs = vec![
        time_series("deck attitude (deg)", p::DECK, d, LeftBottom),
        time_series("vehicle speed over ground (m/s)", p::SPEED, d, LeftBottom),
        time_series("vehicle true heading (deg)", p::COURSE, d, LeftBottom),
    ];
    if let Some(case) = &input.instrument_path {
        let (eye, target) = world_camera(input.offset_m);
        tabs.push(spatial("rig (level frame, z up, bow to the right)", "/rig", &[], eye, target));
        tabs.push(spatial(
            "compass, seen from its case (red: the spin axis, North end)",
            case,
            &[],
            COMPASS_EYE_M,
            [0.0; 3],
        ));
    }
    tabs.extend([text("scenario", "/context/scenario"), text("model", "/context/model")]);
    // The compass's table is 15 lines: under a third of the column.
    let left = container(Vertical, left, &[2.9, 7.1]);
    let right = container(
        Vertical,
        vec![
            time_series(
                "heading error: indication − true heading, and the closed-form settle point (deg)",
                p::HEADING_ERROR,
                d,
                RightTop,
            ),
            time_series(
                "spin axis' tilt θ (North end up) and the closed-form settle tilt (deg)",
                p::TILT,
                d,
                RightTop,
            ),
            container(Tabs, tabs, &[]),
        ],
        &[4.0, 3.0, 3.0],
    );
    Layout { root: container(Horizontal, vec![left, right], &[2.0, 3.0]) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rerun::external::re_log_types::LogMsg;

    fn entities(layout: &Layout) -> Vec<String> {
        let mut out = Vec::new();
        for m in &layout.root.to_messages().unwrap() {
            if let LogMsg::ArrowMsg(_, arrow) = m {
                let chunk = rerun::log::Chunk::from_arrow_msg(arrow).unwrap();
                out.push(chunk.entity_path().to_string().trim_start_matches('/').to_string());
            }
        }
        out
    }

    /// With the rig drawn: 5 time series (heading error, tilt, deck, speed, heading), the
    /// spiral (with its visible range), 2 cameras, 3 text documents; without it, no camera.
    #[test]
    fn layout_has_the_compass_panels() {
        let mut input = CompassLayoutInput {
            duration_s: 600.0,
            offset_m: 2.0,
            tilt_display_gain: 20.0,
            instrument_path: Some("rig/deck/instrument".into()),
        };
        let e = entities(&compass_blueprint(&input));
        let count = |suffix: &str| {
            e.iter().filter(|x| x.starts_with("view/") && x.ends_with(suffix)).count()
        };
        assert_eq!(count("/TimeAxis"), 5, "{e:?}");
        assert_eq!(count("/VisibleTimeRanges"), 5 + 1);
        assert_eq!(count("/EyeControls3D"), 2);
        assert_eq!(count("/ViewContents"), 5 + 1 + 2 + 3);
        input.instrument_path = None;
        let e = entities(&compass_blueprint(&input));
        assert_eq!(e.iter().filter(|x| x.ends_with("/EyeControls3D")).count(), 0);
        assert_eq!(e.iter().filter(|x| x.ends_with("/ViewContents")).count(), 5 + 1 + 3);
    }
}
