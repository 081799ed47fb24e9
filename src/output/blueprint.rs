//! A recording's default viewer layout, sent inside it as a rerun blueprint (rerun 0.36), built
//! by each instrument from the parts here (`time_series`, `spatial`, `text`,
//! `container`) so that the first screen tells the story of the run.
//!
//! Every time-series view shows the whole run: the x axis spans [0, duration] (a time
//! series' default view follows the time cursor, about 50 s wide, and hides the drift) and
//! the query covers the whole timeline. The 3-D views start from a camera framed on the rig.
//! The side panels start collapsed, the time panel as its playback bar.
//!
//! The rerun crate's `Blueprint` builder cannot set a time series' axis or a 3-D view's
//! camera, so the layout is written here as the blueprint archetypes the viewer reads (the
//! same entities that builder logs: `viewport`, `container/<id>`, `view/<id>` with the view's
//! properties under it, and the panels).

use rerun::external::re_log_types::{BlueprintActivationCommand, LogMsg, RecordingId};
use rerun::external::re_sdk_types::blueprint::archetypes as bpa;
use rerun::external::re_sdk_types::blueprint::components as bpc;
/// How a [`container`] lays out its children, and where a [`time_series`]' legend goes: rerun's
/// own types, here so that an instrument in a crate of its own lays itself out without naming
/// rerun.
pub use rerun::external::re_sdk_types::blueprint::components::{ContainerKind, Corner2D};
use rerun::external::re_sdk_types::datatypes;
use rerun::{AsComponents, RecordingStream, RecordingStreamBuilder, RecordingStreamResult};

/// Application id of the recordings (a blueprint applies to recordings of the same id).
pub const APP_ID: &str = "gyro-rig";
/// The timeline every series is logged on.
pub const TIMELINE: &str = "sim_time";
/// Margin after the end of the run on the time axis, as a fraction of the duration, so the
/// last tick label is not clipped.
const TIME_AXIS_MARGIN: f64 = 0.02;

/// World camera (m, level frame at the rolling centre, z up), for an instrument `offset_m`
/// above the rolling centre: from the starboard side, a little aft and above the deck,
/// looking at a third of the way up the mast, so the whole deck (3 m × 6 m, bow to the
/// right) and the instrument are in view; moved back in proportion for masts above 3 m.
pub fn world_camera(offset_m: f64) -> ([f32; 3], [f32; 3]) {
    let scale = (offset_m.abs() / 3.0).max(1.0) as f32;
    let target = [0.0, 0.3, 0.35 * offset_m as f32];
    let eye = [target[0] + 5.4 * scale, target[1] - 1.2 * scale, target[2] + 2.4 * scale];
    (eye, target)
}

/// A view or a container of the layout.
pub enum Part {
    View {
        class: &'static str,
        name: String,
        origin: String,
        contents: Vec<String>,
        properties: Vec<Property>,
    },
    Container {
        kind: bpc::ContainerKind,
        children: Vec<Part>,
        shares: Vec<f32>,
    },
}

/// A view property: its archetype's name (the entity under the view) and its components.
pub struct Property(&'static str, Vec<rerun::SerializedComponentBatch>);

pub fn property(name: &'static str, archetype: &dyn AsComponents) -> Property {
    Property(name, archetype.as_serialized_batches())
}

/// A view's visible time range: the whole run, whatever the time cursor.
pub fn whole_run() -> Property {
    let ranges =
        bpa::VisibleTimeRanges::new([bpc::VisibleTimeRange(datatypes::VisibleTimeRange {
            timeline: TIMELINE.into(),
            range: datatypes::TimeRange {
                start: datatypes::TimeRangeBoundary::Infinite,
                end: datatypes::TimeRangeBoundary::Infinite,
            },
        })]);
    property("VisibleTimeRanges", &ranges)
}

/// The layout of one recording.
pub struct Layout {
    pub(crate) root: Part,
}

pub fn time_series(title: &str, subtree: &str, duration_s: f64, legend: bpc::Corner2D) -> Part {
    let ns = |s: f64| datatypes::TimeInt((s * 1e9).round() as i64);
    let axis = bpa::TimeAxis::new()
        // Independent: a linked axis ignores its own view range.
        .with_link(bpc::LinkAxis::Independent)
        .with_view_range(bpc::TimeRange(datatypes::TimeRange {
            start: datatypes::TimeRangeBoundary::Absolute(ns(0.0)),
            end: datatypes::TimeRangeBoundary::Absolute(ns(duration_s * (1.0 + TIME_AXIS_MARGIN))),
        }));
    Part::View {
        class: "TimeSeries",
        name: title.to_string(),
        origin: format!("/plots/{subtree}"),
        contents: vec!["$origin/**".into()],
        properties: vec![
            property("TimeAxis", &axis),
            whole_run(),
            property("PlotLegend", &bpa::PlotLegend::new().with_corner(legend)),
        ],
    }
}

pub fn spatial(
    name: &str,
    origin: &str,
    excludes: &[String],
    eye: [f32; 3],
    target: [f32; 3],
) -> Part {
    let eye = bpa::EyeControls3D::new()
        .with_kind(bpc::Eye3DKind::Orbital)
        .with_position(eye)
        .with_look_target(target)
        .with_eye_up([0.0f32, 0.0, 1.0]);
    let mut contents = vec!["$origin/**".to_string()];
    contents.extend(excludes.iter().map(|e| format!("- /{}/**", e.trim_start_matches('/'))));
    Part::View {
        class: "3D",
        name: name.to_string(),
        origin: format!("/{}", origin.trim_start_matches('/')),
        contents,
        properties: vec![property("EyeControls3D", &eye)],
    }
}

pub fn text(name: &str, origin: &str) -> Part {
    Part::View {
        class: "TextDocument",
        name: name.into(),
        origin: origin.into(),
        contents: vec!["$origin/**".into()],
        properties: vec![],
    }
}

pub fn container(kind: bpc::ContainerKind, children: Vec<Part>, shares: &[f32]) -> Part {
    Part::Container { kind, children, shares: shares.to_vec() }
}

/// Blueprint ids: UUIDs (version 4 layout) from a per-layout random prefix and a counter.
/// Random like the rerun crate's, so that the viewer's per-view state (zoom, camera) of one
/// recording never carries over to another.
struct Ids {
    prefix: u64,
    n: u64,
}

impl Ids {
    fn new() -> Ids {
        use std::hash::{BuildHasher, Hasher};
        Ids { prefix: std::collections::hash_map::RandomState::new().build_hasher().finish(), n: 0 }
    }

    fn next(&mut self) -> datatypes::Uuid {
        self.n += 1;
        let mut bytes = [0u8; 16];
        bytes[..8].copy_from_slice(&self.prefix.to_be_bytes());
        bytes[8..].copy_from_slice(&self.n.to_be_bytes());
        bytes[6] = (bytes[6] & 0x0f) | 0x40; // version 4
        bytes[8] = (bytes[8] & 0x3f) | 0x80; // RFC 4122 variant
        datatypes::Uuid { bytes }
    }
}

/// The hyphenated form of a UUID, as blueprint entity paths use it.
fn hyphenated(id: &datatypes::Uuid) -> String {
    let h: String = id.bytes.iter().map(|b| format!("{b:02x}")).collect();
    format!("{}-{}-{}-{}-{}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}

impl Part {
    /// Logs the part (children first) and returns its id and blueprint entity path.
    fn log(
        &self,
        rec: &RecordingStream,
        ids: &mut Ids,
    ) -> RecordingStreamResult<(datatypes::Uuid, String)> {
        match self {
            Part::View { class, name, origin, contents, properties } => {
                let id = ids.next();
                let path = format!("view/{}", hyphenated(&id));
                rec.log(
                    format!("{path}/ViewContents"),
                    &bpa::ViewContents::new(
                        contents.iter().map(|q| bpc::QueryExpression(q.as_str().into())),
                    ),
                )?;
                rec.log(
                    path.as_str(),
                    &bpa::ViewBlueprint::new(bpc::ViewClass((*class).into()))
                        .with_display_name(rerun::components::Name(name.as_str().into()))
                        .with_space_origin(origin.as_str()),
                )?;
                for Property(prop, batches) in properties {
                    rec.log_serialized_batches(
                        format!("{path}/{prop}"),
                        false,
                        batches.iter().cloned(),
                    )?;
                }
                Ok((id, path))
            }
            Part::Container { kind, children, shares } => {
                let id = ids.next();
                let mut child_paths = Vec::new();
                for c in children {
                    child_paths.push(c.log(rec, ids)?.1);
                }
                let mut arch = bpa::ContainerBlueprint::new(*kind).with_contents(
                    child_paths
                        .iter()
                        .map(|p| bpc::IncludedContent(datatypes::EntityPath::from(p.as_str()))),
                );
                let share = |s: &f32| datatypes::Float32(*s);
                match kind {
                    bpc::ContainerKind::Horizontal => {
                        arch =
                            arch.with_col_shares(shares.iter().map(|s| bpc::ColumnShare(share(s))));
                    }
                    bpc::ContainerKind::Vertical => {
                        arch = arch.with_row_shares(shares.iter().map(|s| bpc::RowShare(share(s))));
                    }
                    _ => {}
                }
                if let (bpc::ContainerKind::Tabs, Some(first)) = (kind, child_paths.first()) {
                    arch = arch.with_active_tab(bpc::ActiveTab(datatypes::EntityPath::from(
                        first.as_str(),
                    )));
                }
                let path = format!("container/{}", hyphenated(&id));
                rec.log(path.as_str(), &arch)?;
                Ok((id, path))
            }
        }
    }

    /// The blueprint store's messages.
    pub(crate) fn to_messages(&self) -> RecordingStreamResult<Vec<LogMsg>> {
        let (rec, storage) = RecordingStreamBuilder::new(APP_ID)
            .recording_id(RecordingId::random())
            .blueprint()
            .memory()?;
        // The viewer reads blueprint data on this timeline.
        rec.set_time_sequence("blueprint", 0);
        let mut ids = Ids::new();
        let (root_id, _) = self.log(&rec, &mut ids)?;
        rec.log(
            "viewport",
            &bpa::ViewportBlueprint::new()
                .with_root_container(bpc::RootContainer(root_id))
                .with_auto_layout(bpc::AutoLayout(datatypes::Bool(false)))
                .with_auto_views(bpc::AutoViews(datatypes::Bool(false))),
        )?;
        rec.log(
            "blueprint_panel",
            &bpa::PanelBlueprint::new().with_state(bpc::PanelState::Collapsed),
        )?;
        rec.log(
            "selection_panel",
            &bpa::PanelBlueprint::new().with_state(bpc::PanelState::Collapsed),
        )?;
        rec.log(
            "time_panel",
            &bpa::TimePanelBlueprint::new()
                .with_state(bpc::PanelState::Collapsed)
                .with_timeline(bpc::TimelineName(TIMELINE.into())),
        )?;
        Ok(storage.take())
    }
}

impl Layout {
    /// The layout whose root is `root` (a view, or a [`container`] of them).
    pub fn new(root: Part) -> Layout {
        Layout { root }
    }

    /// Sends the layout into `stream` (before any data) and makes it the active and default
    /// layout of the application, as the rerun crate's `with_blueprint` does.
    pub fn send(&self, stream: &RecordingStream) -> RecordingStreamResult<()> {
        let msgs = self.root.to_messages()?;
        let blueprint_id = msgs
            .iter()
            .find_map(|m| match m {
                LogMsg::SetStoreInfo(info) => Some(info.info.store_id.clone()),
                _ => None,
            })
            .expect("a blueprint store starts with its store info");
        stream.send_blueprint(
            msgs,
            BlueprintActivationCommand { blueprint_id, make_active: true, make_default: true },
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_distinct_uuids() {
        let mut ids = Ids { prefix: 0x0123_4567_89ab_cdef, n: 0 };
        let a = ids.next();
        let b = ids.next();
        assert_ne!(a.bytes, b.bytes);
        assert_eq!(hyphenated(&a), "01234567-89ab-4def-8000-000000000001");
    }
}
