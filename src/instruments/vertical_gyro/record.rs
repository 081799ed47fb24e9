//! The vertical gyro's rerun recording (docs/vertical-gyro.md#recording): its attitude panel —
//! indicated against true pitch and roll, the pitch and roll errors beside their closed forms
//! (the turn's four points, the acceleration's end, the steady tilt over the estimation
//! window), the spin axis' lean seen from above with the apparent vertical's — the rig in 3-D
//! (the shared scene, [`crate::output::scene_log`]), the static context (scenario, model,
//! summary) and its layout. The sinks are the shared ones ([`crate::output::rerun`]).

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::Resolved;
use crate::instruments::vertical_gyro::forms::Forms;
use crate::instruments::vertical_gyro::plant::VgPlant;
use crate::instruments::vertical_gyro::samples::{Samples, apparent_lean_level};
use crate::motion::DeckMotion;
use crate::output::blueprint::{
    Layout, container, spatial, text, time_series, whole_run, world_camera,
};
use crate::output::rerun::{CHUNK, Live, Opened, open_stream, rec_err, send_scalars};
use crate::output::scene::{DisplayFrame, Scene, SceneIds};
use crate::output::scene_log::{BodyTracks, log_geometry};
use mujoco_rs::prelude::*;
use rerun::external::re_sdk_types::blueprint::components as bpc;
use std::path::{Path, PathBuf};

/// The entities (under `plots/`, as the shared layout's time series want them).
const PITCH: &str = "vertical/pitch";
const ROLL: &str = "vertical/roll";
const PITCH_ERROR: &str = "vertical/pitch_error";
const ROLL_ERROR: &str = "vertical/roll_error";
/// The spin axis' lean seen from above (2-D, East right, North up, deg): the view's origin;
/// its plane turns rerun's 2-D y (down) to North (up).
const LEAN: &str = "lean";
const LEAN_PLANE: &str = "lean/plane";
/// Segments drawn on the plane around the circle of `vertical.erected_within_deg`.
const CIRCLE_SEGMENTS: usize = 72;

/// Light grey for the closed forms, as the other instruments draw them.
const CLOSED_FORM_RGB: [u8; 3] = [220, 220, 220];

/// One time-series entity: `n` lines sharing the time column.
struct Series {
    path: String,
    names: &'static [&'static str],
    rgb: &'static [[u8; 3]],
    values: Vec<f64>,
}

/// The recording of one run.
pub struct Recorder {
    sinks: Opened,
    times: Vec<f64>,
    series: Vec<Series>,
    lean: Vec<[f32; 2]>,
    apparent: Vec<[f32; 2]>,
    /// The 3-D scene's tracks, the deck body, observations seen, the frames' times.
    frames: Option<(BodyTracks, usize, usize, Vec<f64>)>,
    every: usize,
}

fn plot(sub: &str) -> String {
    format!("plots/{sub}")
}

impl Recorder {
    /// Opens the sinks when a recording is asked for (`dir`: the file's directory, `live`: a
    /// viewer) and logs the static context, the closed forms' points and the rig's geometry;
    /// `None` when neither is asked for.
    pub fn open(
        r: &Resolved,
        plant: &VgPlant,
        (dir, live): (Option<&Path>, Option<&Live>),
        forms: &Forms,
        erected_within_deg: f64,
    ) -> Result<Option<Recorder>, RigError> {
        if dir.is_none() && live.is_none() {
            return Ok(None);
        }
        let m = plant.data.model();
        let body = |n: &str| m.name_to_id(MjtObjBase::mjOBJ_BODY, n);
        let spin = m.name_to_id(MjtObjBase::mjOBJ_JOINT, "spin");
        let scene = match (spin, body("instrument"), body("deck")) {
            (Some(spin), Some(instrument), Some(deck)) => {
                let ids = SceneIds {
                    spin_qpos: [Some(m.jnt_qposadr()[spin] as usize), None],
                    instrument_body: instrument,
                    housing_body: body("housing"),
                };
                Some((Scene::of_model(m, ids), deck))
            }
            _ => None,
        };
        let layout = layout(r, scene.as_ref().map(|s| s.0.instrument_path.clone()));
        let sinks = open_stream(&r.name, dir, live, &layout)?;
        let every = ((r.outputs.record_hz / r.outputs.transform_hz).round() as usize).max(1);
        const IND: [u8; 3] = [100, 160, 255];
        const TRUE: [u8; 3] = [255, 150, 50];
        let series = vec![
            Series {
                path: plot(PITCH),
                names: &["indicated pitch", "true pitch (bow up)"],
                rgb: &[IND, TRUE],
                values: Vec::new(),
            },
            Series {
                path: plot(ROLL),
                names: &["indicated roll", "true roll (starboard down)"],
                rgb: &[IND, TRUE],
                values: Vec::new(),
            },
            Series {
                path: format!("{}/multibody", plot(PITCH_ERROR)),
                names: &["pitch error, indicated − true (multibody)"],
                rgb: &[IND],
                values: Vec::new(),
            },
            Series {
                path: format!("{}/multibody", plot(ROLL_ERROR)),
                names: &["roll error, indicated − true (multibody)"],
                rgb: &[TRUE],
                values: Vec::new(),
            },
        ];
        let mut rec = Recorder {
            sinks,
            times: Vec::with_capacity(CHUNK),
            series,
            lean: Vec::new(),
            apparent: Vec::new(),
            frames: None,
            every,
        };
        let stream = &rec.sinks.stream;
        stream
            .log_static(
                "context/scenario",
                &rerun::TextDocument::from_markdown(format!(
                    "# {}\n\n{}\n\n```toml\n{}```",
                    r.name, r.description, r.written.toml_pretty
                )),
            )
            .map_err(rec_err)?;
        let p = &plant.params;
        stream
            .log_static(
                "context/model",
                &rerun::TextDocument::from_markdown(format!(
                    "# Model parameters (as simulated)\n\n| quantity | value |\n| --- | --- |\n| model | {} |\n| timestep (s) | {} |\n| H (N·m·s) | {:.5} |\n| nutation ω_n (rad/s) | {:.2} |\n| bearings' damping, outer / inner (N·m·s/rad) | {:.2e} / {:.2e} |\n| gimbal centre above the rolling centre (m) | {} |\n| scalars logged at (Hz) | {} |\n",
                    r.plant.model_path.as_deref().unwrap_or(crate::instruments::vertical_gyro::plant::BUILTIN_MODEL),
                    plant.timestep_s,
                    p.h_n_m_s,
                    p.nutation_rad_s,
                    p.outer_damping_n_m_s_rad,
                    p.inner_damping_n_m_s_rad,
                    r.plant.offset_m,
                    r.outputs.record_hz
                )),
            )
            .map_err(rec_err)?;
        for s in &rec.series {
            stream
                .log_static(
                    s.path.as_str(),
                    &rerun::SeriesLines::new()
                        .with_names(s.names.iter().map(|n| n.to_string()))
                        .with_colors(s.rgb.iter().map(|c| rerun::Color::from_rgb(c[0], c[1], c[2])))
                        .with_widths(s.rgb.iter().map(|_| 1.5f32)),
                )
                .map_err(rec_err)?;
        }
        rec.log_closed_forms(r, forms)?;
        rec.log_lean_plane(erected_within_deg)?;
        if let Some((scene, deck)) = scene {
            let disp = DisplayFrame::at(&plant.data, deck, &nalgebra::Rotation3::<f64>::identity());
            log_geometry(&rec.sinks.stream, m, &plant.data, &disp, &scene)?;
            rec.frames = Some((BodyTracks::new(&scene), deck, 0, Vec::new()));
        }
        Ok(Some(rec))
    }

    /// The closed forms as points on the error plots: the turn's four, the acceleration's end,
    /// the steady errors at the estimation window's ends (each where it holds).
    fn log_closed_forms(&self, r: &Resolved, f: &Forms) -> Result<(), RigError> {
        let [pitch, roll] = f.error_points(r.span.settle_s, r.span.duration_s);
        let c = CLOSED_FORM_RGB;
        for (path, pts) in [(PITCH_ERROR, pitch), (ROLL_ERROR, roll)] {
            if pts.is_empty() {
                continue;
            }
            let path = format!("{}/closed_form", plot(path));
            let stream = &self.sinks.stream;
            stream
                .log_static(
                    path.as_str(),
                    &rerun::SeriesPoints::new()
                        .with_names(["closed form"])
                        .with_colors([rerun::Color::from_rgb(c[0], c[1], c[2])])
                        .with_marker_sizes([5.0f32]),
                )
                .map_err(rec_err)?;
            let times: Vec<f64> = pts.iter().map(|x| x.0).collect();
            send_scalars(stream, &path, &times, pts.iter().map(|x| x.1).collect(), 1)?;
        }
        Ok(())
    }

    /// The lean's plane (North up), its points' sizes, and the circle of `erected_within_deg`
    /// about the true vertical (dark grey).
    fn log_lean_plane(&self, erected_within_deg: f64) -> Result<(), RigError> {
        let stream = &self.sinks.stream;
        stream
            .log_static(LEAN_PLANE, &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]))
            .map_err(rec_err)?;
        for (path, radius) in [("spin_axis", 2.0), ("apparent_vertical", 1.5)] {
            stream
                .log_static(
                    format!("{LEAN_PLANE}/{path}"),
                    &rerun::Points2D::update_fields()
                        .with_radii([rerun::Radius::new_ui_points(radius)]),
                )
                .map_err(rec_err)?;
        }
        let r = erected_within_deg as f32;
        let circle: Vec<[f32; 2]> = (0..=CIRCLE_SEGMENTS)
            .map(|k| {
                let a = std::f32::consts::TAU * k as f32 / CIRCLE_SEGMENTS as f32;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let c = CLOSED_FORM_RGB;
        stream
            .log_static(
                format!("{LEAN_PLANE}/erected_within"),
                &rerun::LineStrips2D::new([circle])
                    .with_colors([rerun::Color::from_rgb(c[0] / 2, c[1] / 2, c[2] / 2)])
                    .with_labels([format!("erected: within {erected_within_deg}°")]),
            )
            .map_err(rec_err)?;
        Ok(())
    }

    /// Buffers the latest observation of `smp` (and every k-th a 3-D frame); sends a chunk
    /// when full.
    pub fn observe(
        &mut self,
        plant: &VgPlant,
        motion: &DeckMotion,
        smp: &Samples,
    ) -> Result<(), RigError> {
        let k = smp.t_s.len() - 1;
        let t = smp.t_s[k];
        self.times.push(t);
        let values = [
            [deg(smp.indicated_pitch_rad[k]), deg(smp.true_pitch_rad[k])].to_vec(),
            [deg(smp.indicated_roll_rad[k]), deg(smp.true_roll_rad[k])].to_vec(),
            vec![deg(smp.indicated_pitch_rad[k] - smp.true_pitch_rad[k])],
            vec![deg(smp.indicated_roll_rad[k] - smp.true_roll_rad[k])],
        ];
        for (s, v) in self.series.iter_mut().zip(values) {
            s.values.extend(v);
        }
        self.lean.push([deg(smp.lean_east_rad[k]) as f32, deg(smp.lean_north_rad[k]) as f32]);
        let x = apparent_lean_level(motion, t);
        self.apparent.push([deg(x.re) as f32, deg(x.im) as f32]);
        if let Some((tracks, deck, seen, times)) = self.frames.as_mut() {
            if (*seen).is_multiple_of(self.every) {
                times.push(t);
                tracks.push(
                    &plant.data,
                    &DisplayFrame::at(&plant.data, *deck, &motion.level(t).r_level),
                );
            }
            *seen += 1;
        }
        if self.times.len() >= CHUNK { self.flush() } else { Ok(()) }
    }

    fn flush(&mut self) -> Result<(), RigError> {
        let stream = &self.sinks.stream;
        if !self.times.is_empty() {
            let times = std::mem::take(&mut self.times);
            for s in &mut self.series {
                send_scalars(
                    stream,
                    &s.path,
                    &times,
                    std::mem::take(&mut s.values),
                    s.names.len(),
                )?;
            }
            for (path, pts, rgb) in [
                (
                    format!("{LEAN_PLANE}/spin_axis"),
                    std::mem::take(&mut self.lean),
                    [100u8, 160, 255],
                ),
                (
                    format!("{LEAN_PLANE}/apparent_vertical"),
                    std::mem::take(&mut self.apparent),
                    CLOSED_FORM_RGB,
                ),
            ] {
                let col = rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
                let n = pts.len();
                let cols = rerun::Points2D::update_fields()
                    .with_positions(pts)
                    .with_colors(std::iter::repeat_n(
                        rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2]),
                        n,
                    ))
                    .columns_of_unit_batches()
                    .map_err(rec_err)?;
                stream.send_columns(path.as_str(), [col], cols).map_err(rec_err)?;
            }
        }
        if let Some((tracks, _, _, times)) = self.frames.as_mut().filter(|f| !f.3.is_empty()) {
            let times = std::mem::take(times);
            tracks.send(stream, &times)?;
        }
        Ok(())
    }

    /// Sends what is buffered and the summary's table, closes the sinks; the file's path if
    /// one was written, and warnings about the live view.
    pub fn finish(mut self, table: &str) -> Result<(Option<PathBuf>, Vec<String>), RigError> {
        self.flush()?;
        self.sinks
            .stream
            .log_static(
                "context/summary",
                &rerun::TextDocument::from_markdown(format!("```\n{table}```")),
            )
            .map_err(rec_err)?;
        self.sinks.close()
    }
}

/// The layout: left the summary and the spin axis' lean seen from above; right the pitch and
/// roll errors with their closed forms, and tabs with indicated against true pitch and roll,
/// the rig in 3-D and the context.
fn layout(r: &Resolved, instrument_path: Option<String>) -> Layout {
    use bpc::ContainerKind::{Horizontal, Tabs, Vertical};
    use bpc::Corner2D::{LeftBottom, RightTop};
    let d = r.span.duration_s;
    // The whole run's path whatever the time cursor (the viewer opens a file at its start).
    let lean = crate::output::blueprint::Part::View {
        class: "2D",
        name: "spin axis' lean seen from above (blue) and the apparent vertical's (grey): East right, North up (deg)".into(),
        origin: format!("/{LEAN}"),
        contents: vec!["$origin/**".into()],
        properties: vec![whole_run()],
    };
    let left = container(Vertical, vec![text("summary", "/context/summary"), lean], &[4.0, 6.0]);
    let mut tabs = vec![
        time_series("indicated and true pitch (deg)", PITCH, d, LeftBottom),
        time_series("indicated and true roll (deg)", ROLL, d, LeftBottom),
    ];
    if let Some(case) = &instrument_path {
        let (eye, target) = world_camera(r.plant.offset_m);
        tabs.push(spatial("rig (level frame, z up, bow to the right)", "/rig", &[], eye, target));
        tabs.push(spatial("the gyro, seen from its case", case, &[], [0.5, -0.3, 0.3], [0.0; 3]));
    }
    tabs.extend([text("scenario", "/context/scenario"), text("model", "/context/model")]);
    let right = container(
        Vertical,
        vec![
            time_series(
                "pitch error: indicated − true, and its closed form (deg)",
                PITCH_ERROR,
                d,
                RightTop,
            ),
            time_series(
                "roll error: indicated − true, and its closed form (deg)",
                ROLL_ERROR,
                d,
                RightTop,
            ),
            container(Tabs, tabs, &[]),
        ],
        &[3.5, 3.5, 3.0],
    );
    Layout { root: container(Horizontal, vec![left, right], &[2.0, 3.0]) }
}
