//! The gyro-compass's rerun recording (docs/gyrocompass.md#recording): its own plots and the
//! settle spiral on the `sim_time` timeline, the rig in 3-D, the static context (scenario,
//! model, summary) and its layout ([`crate::instruments::gyrocompass::blueprint`]). The sinks (the
//! `.rrd` file written as `.rrd.partial` and renamed when closed, a live viewer), the columnar
//! chunks and the 3-D scene are the shared output layer's ([`crate::output::rerun`],
//! [`crate::output::scene_log`]).
//!
//! A closed form that does not hold at an instant is logged as NaN there, which the viewer
//! draws as a gap in its line (a missing row would be drawn across); the spiral gets no
//! settle-point mark then.

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::Resolved;
use crate::instruments::gyrocompass::blueprint::{CompassLayoutInput, compass_blueprint};
use crate::instruments::gyrocompass::paths as p;
use crate::output::rerun::{CHUNK, Live, Opened, open_stream, rec_err, send_scalars};
use crate::output::scene::{Data, DisplayFrame, Scene, SceneIds};
use crate::output::scene_log::{BodyTracks, log_geometry};
use mujoco_rs::prelude::*;
use std::path::{Path, PathBuf};

/// One observation of the compass: what the recording logs (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompassObservation {
    pub t_s: f64,
    /// The spin axis' azimuth East of true North and tilt (North end up) in the level frame.
    pub azimuth_rad: f64,
    pub tilt_rad: f64,
    /// Indication minus true heading.
    pub heading_error_rad: f64,
    /// The closed-form settle point at this instant's speed, course, latitude and deck motion,
    /// as a heading error and a tilt (deg); NaN where no closed form holds.
    pub settle_heading_error_deg: f64,
    pub settle_tilt_deg: f64,
    /// The deck's pitch (bow up) and roll (starboard down).
    pub pitch_rad: f64,
    pub roll_rad: f64,
    /// The vehicle's speed over ground (m/s) and true heading.
    pub speed_m_s: f64,
    pub heading_rad: f64,
}

/// The rig in 3-D: the model the recording draws, the plant's data (current kinematics),
/// the bodies the scene is built around, the deck body (the display frame's origin).
pub struct SceneInput<'a> {
    pub model: &'a MjModel,
    pub data: &'a Data,
    pub ids: SceneIds,
    pub deck_body: usize,
    /// The body whose y axis is the spin axis (the sphere): it carries the spin-axis arrow.
    pub spin_axis_body: usize,
}

/// The spin-axis arrow's entity under the sphere's, and its length (m): out of the sphere
/// (radius 0.25 m) on the North side.
pub const SPIN_AXIS_LEAF: &str = "spin_axis";
const SPIN_AXIS_ARROW_M: f32 = 0.4;

/// One time-series entity: `n` lines sharing the recorder's time column.
struct Series {
    path: &'static str,
    names: Vec<&'static str>,
    rgb: Vec<[u8; 3]>,
    width: f32,
    values: Vec<f64>,
}

fn series(path: &'static str, lines: &[(&'static str, [u8; 3])]) -> Series {
    Series {
        path,
        names: lines.iter().map(|l| l.0).collect(),
        rgb: lines.iter().map(|l| l.1).collect(),
        width: 1.5,
        values: Vec::with_capacity(CHUNK * lines.len()),
    }
}

/// A closed form's line: light grey, wider, drawn over the multibody line.
fn closed_form(path: &'static str, name: &'static str) -> Series {
    Series { width: 2.5, ..series(path, &[(name, CLOSED_FORM_RGB)]) }
}

/// The series, in the order of [`CompassRecorder::push`].
fn all_series() -> Vec<Series> {
    vec![
        series(p::HEADING_ERROR_PATH, &[("heading error (multibody)", [100, 160, 255])]),
        closed_form(
            p::SETTLE_POINT_PATH,
            "closed-form settle point (speed + damping + apparent-vertical + rolling error)",
        ),
        series(p::TILT_PATH, &[("tilt θ (multibody)", [255, 150, 50])]),
        closed_form(p::SETTLE_TILT_PATH, "closed-form settle tilt θ_s"),
        series(
            p::DECK_PATH,
            &[
                ("deck pitch (bow up)", [70, 170, 220]),
                ("deck roll (starboard down)", [220, 110, 90]),
            ],
        ),
        series(p::SPEED_PATH, &[("speed over ground", [90, 200, 120])]),
        series(p::COURSE_PATH, &[("true heading", [200, 170, 70])]),
    ]
}

/// Light grey for the closed forms: visible on the viewer's dark background beside the
/// coloured multibody lines.
const CLOSED_FORM_RGB: [u8; 3] = [220, 220, 220];
/// A new settle-point mark in the spiral when the closed form moved by more than this in the
/// spiral's display units (deg).
const SETTLE_MARK_MOVE_DEG: f64 = 0.02;

/// The recording of one compass run.
pub struct CompassRecorder {
    sinks: Opened,
    duration_s: f64,
    gain: f64,
    times: Vec<f64>,
    series: Vec<Series>,
    /// The spiral's points (α, θ) (deg) and colours (time).
    spiral: Vec<[f32; 2]>,
    spiral_rgb: Vec<rerun::Color>,
    /// The settle point's marks: times, (α_s, θ_s) (deg); the last one logged.
    marks: Vec<(f64, [f64; 2])>,
    last_mark: Option<[f64; 2]>,
    /// The spiral's extent: α min, max, θ min, max (deg), the origin included.
    extent: [f64; 4],
    frames: Option<Frames>,
}

/// The 3-D frames: a frame every `every`-th observation.
struct Frames {
    every: usize,
    seen: usize,
    deck_body: usize,
    times: Vec<f64>,
    tracks: BodyTracks,
}

impl CompassRecorder {
    /// Opens the sinks (file `<dir>/<name>.rrd.partial` if `dir` is given; a live viewer if
    /// `live` is) and logs the static context: layout, scenario, model parameters
    /// (`model_rows`: quantity, value), the plots' styles, and the rig's geometry when
    /// `scene` is given. `tilt_display_gain`: the spiral's tilt magnification (display only).
    pub fn create(
        s: &Resolved,
        model_rows: &[(String, String)],
        tilt_display_gain: f64,
        scene: Option<SceneInput>,
        dir: Option<&Path>,
        live: Option<&Live>,
    ) -> Result<CompassRecorder, RigError> {
        let built = scene.as_ref().map(|sc| Scene::of_model(sc.model, sc.ids));
        let layout = compass_blueprint(&CompassLayoutInput {
            duration_s: s.span.duration_s,
            offset_m: s.deck.offset_m,
            tilt_display_gain,
            instrument_path: built.as_ref().map(|b| b.instrument_path.clone()),
        });
        let sinks = open_stream(&s.name, dir, live, &layout)?;
        let every = ((s.outputs.record_hz / s.outputs.transform_hz).round() as usize).max(1);
        let frames = built.as_ref().zip(scene.as_ref()).map(|(b, sc)| Frames {
            every,
            seen: 0,
            deck_body: sc.deck_body,
            times: Vec::with_capacity(CHUNK),
            tracks: BodyTracks::new(b),
        });
        let r = CompassRecorder {
            sinks,
            duration_s: s.span.duration_s,
            gain: tilt_display_gain,
            times: Vec::with_capacity(CHUNK),
            series: all_series(),
            spiral: Vec::with_capacity(CHUNK),
            spiral_rgb: Vec::with_capacity(CHUNK),
            marks: Vec::new(),
            last_mark: None,
            extent: [0.0; 4],
            frames,
        };
        r.log_text(
            "context/scenario",
            &format!("# {}\n\n{}\n\n```toml\n{}```", s.name, s.description, s.written.toml_pretty),
        )?;
        r.log_text("context/model", &model_markdown(model_rows, s, every))?;
        r.log_styles()?;
        if let (Some(b), Some(sc)) = (&built, &scene) {
            let disp = DisplayFrame::at(sc.data, sc.deck_body, &nalgebra::Rotation3::identity());
            log_geometry(&r.sinks.stream, sc.model, sc.data, &disp, b)?;
            // The spin axis (the sphere's y), true scale, turning with the sphere.
            if let Some(sphere) = b.bodies.iter().find(|x| x.body == sc.spin_axis_body) {
                r.stream()
                    .log_static(
                        format!("{}/{}", sphere.path, SPIN_AXIS_LEAF).as_str(),
                        &rerun::Arrows3D::from_vectors([[0.0, SPIN_AXIS_ARROW_M, 0.0]])
                            .with_colors([rerun::Color::from_rgb(255, 70, 50)])
                            .with_radii([0.008f32]),
                    )
                    .map_err(rec_err)?;
            }
        }
        Ok(r)
    }

    fn stream(&self) -> &rerun::RecordingStream {
        &self.sinks.stream
    }

    /// Logs a text document as static context.
    pub fn log_text(&self, path: &str, markdown: &str) -> Result<(), RigError> {
        self.stream()
            .log_static(path, &rerun::TextDocument::from_markdown(markdown))
            .map_err(rec_err)
    }

    fn log_styles(&self) -> Result<(), RigError> {
        let line = |names: Vec<String>, rgb: &[[u8; 3]], width: f32| {
            rerun::SeriesLines::new()
                .with_names(names)
                .with_colors(rgb.iter().map(|c| rerun::Color::from_rgb(c[0], c[1], c[2])))
                .with_widths(rgb.iter().map(|_| width))
        };
        for g in &self.series {
            let names = g.names.iter().map(|n| n.to_string()).collect();
            self.stream().log_static(g.path, &line(names, &g.rgb, g.width)).map_err(rec_err)?;
        }
        // Sizes in UI points: the plane's display scale must not stretch them.
        self.stream()
            .log_static(
                p::SPIRAL_PLANE,
                &rerun::Transform3D::from_scale([1.0, -self.gain as f32, 1.0]),
            )
            .map_err(rec_err)?;
        self.stream()
            .log_static(
                p::SPIRAL_PATH,
                &rerun::Points2D::update_fields().with_radii([rerun::Radius::new_ui_points(2.0)]),
            )
            .map_err(rec_err)?;
        let c = CLOSED_FORM_RGB;
        self.stream()
            .log_static(
                p::SPIRAL_SETTLE_PATH,
                &rerun::Points2D::update_fields()
                    .with_radii([rerun::Radius::new_ui_points(6.0)])
                    .with_colors([rerun::Color::from_rgb(c[0], c[1], c[2])]),
            )
            .map_err(rec_err)
    }

    /// Buffers one observation (and, every k-th, a 3-D frame from `data`'s current
    /// kinematics, `r_level` the level frame's attitude now); sends a chunk when full.
    pub fn push(
        &mut self,
        o: &CompassObservation,
        data: Option<(&Data, &nalgebra::Rotation3<f64>)>,
    ) -> Result<(), RigError> {
        self.times.push(o.t_s);
        let settle = [o.settle_heading_error_deg, o.settle_tilt_deg];
        // A closed form that does not hold is NaN: the viewer breaks its line there (logging
        // nothing would draw it straight across).
        let values = [
            vec![deg(o.heading_error_rad)],
            vec![settle[0]],
            vec![deg(o.tilt_rad)],
            vec![settle[1]],
            vec![deg(o.pitch_rad), deg(o.roll_rad)],
            vec![o.speed_m_s],
            vec![deg(o.heading_rad).rem_euclid(360.0)],
        ];
        for (g, v) in self.series.iter_mut().zip(values) {
            g.values.extend(v);
        }
        if settle.iter().all(|v| v.is_finite()) {
            // The settle point in the spiral: α_s = −(heading error), θ_s.
            let at = [-settle[0], settle[1]];
            let moved = self.last_mark.is_none_or(|m| {
                (m[0] - at[0]).hypot(self.gain * (m[1] - at[1])) > SETTLE_MARK_MOVE_DEG
            });
            if moved {
                self.marks.push((o.t_s, at));
                self.last_mark = Some(at);
                self.widen(at);
            }
        }
        let at = [deg(o.azimuth_rad), deg(o.tilt_rad)];
        self.widen(at);
        self.spiral.push([at[0] as f32, at[1] as f32]);
        self.spiral_rgb.push(time_colour(o.t_s / self.duration_s));
        if let (Some(f), Some((data, r_level))) = (self.frames.as_mut(), data) {
            f.seen += 1;
            if (f.seen - 1).is_multiple_of(f.every) {
                f.times.push(o.t_s);
                f.tracks.push(data, &DisplayFrame::at(data, f.deck_body, r_level));
            }
        }
        if self.times.len() >= CHUNK { self.flush() } else { Ok(()) }
    }

    fn widen(&mut self, [a, t]: [f64; 2]) {
        let e = &mut self.extent;
        *e = [e[0].min(a), e[1].max(a), e[2].min(t), e[3].max(t)];
    }

    fn flush(&mut self) -> Result<(), RigError> {
        let stream = &self.sinks.stream;
        if !self.times.is_empty() {
            let times = std::mem::take(&mut self.times);
            for g in &mut self.series {
                let n = g.names.len();
                send_scalars(stream, g.path, &times, std::mem::take(&mut g.values), n)?;
            }
            let col = rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
            let cols = rerun::Points2D::update_fields()
                .with_positions(std::mem::take(&mut self.spiral))
                .with_colors(std::mem::take(&mut self.spiral_rgb))
                .columns_of_unit_batches()
                .map_err(rec_err)?;
            stream.send_columns(p::SPIRAL_PATH, [col], cols).map_err(rec_err)?;
        }
        if !self.marks.is_empty() {
            let marks = std::mem::take(&mut self.marks);
            let col = rerun::TimeColumn::new_duration_secs("sim_time", marks.iter().map(|m| m.0));
            let cols = rerun::Points2D::update_fields()
                .with_positions(marks.iter().map(|m| [m.1[0] as f32, m.1[1] as f32]))
                .with_labels(marks.iter().map(|m| {
                    format!("closed-form settle point α_s = {:.3}°, θ_s = {:.4}°", m.1[0], m.1[1])
                }))
                .columns_of_unit_batches()
                .map_err(rec_err)?;
            stream.send_columns(p::SPIRAL_SETTLE_PATH, [col], cols).map_err(rec_err)?;
        }
        if let Some(f) = self.frames.as_mut().filter(|f| !f.times.is_empty()) {
            let times = std::mem::take(&mut f.times);
            f.tracks.send(stream, &times)?;
        }
        Ok(())
    }

    /// Sends what is buffered, the spiral's axes (the meridian and the level across its
    /// extent) and the summary table (`summary_table`), closes the sinks; returns the file's
    /// path if one was written, and warnings about the live view.
    pub fn finish(
        mut self,
        summary_table: &str,
    ) -> Result<(Option<PathBuf>, Vec<String>), RigError> {
        self.flush()?;
        let [a0, a1, t0, t1] = self.extent;
        // 15 % beyond the extent, at least 0.1° in α and 0.1°/gain in θ.
        let pad = |lo: f64, hi: f64, min: f64| {
            let m = (0.15 * (hi - lo)).max(min);
            [(lo - m) as f32, (hi + m) as f32]
        };
        let (a, t) = (pad(a0, a1, 0.1), pad(t0, t1, 0.1 / self.gain));
        let grey = rerun::Color::from_rgb(130, 130, 130);
        self.stream()
            .log_static(
                p::SPIRAL_AXES_PATH,
                &rerun::LineStrips2D::new([[[0.0, t[0]], [0.0, t[1]]], [[a[0], 0.0], [a[1], 0.0]]])
                    .with_colors([grey])
                    .with_radii([rerun::Radius::new_ui_points(0.75)]),
            )
            .map_err(rec_err)?;
        // The axes' names at their ends (the top of the meridian, the East end of the level),
        // away from the settle point's label.
        self.stream()
            .log_static(
                p::SPIRAL_AXIS_NAMES_PATH,
                &rerun::Points2D::new([[0.0, t[1]], [a[1], 0.0]])
                    .with_labels(["meridian α = 0 (true North)", "level θ = 0, East →"])
                    .with_colors([grey])
                    .with_radii([rerun::Radius::new_ui_points(1.5)]),
            )
            .map_err(rec_err)?;
        self.log_text("context/summary", &format!("```\n{summary_table}```"))?;
        self.sinks.close()
    }
}

/// The spiral's colour at a fraction `x` of the run: blue at the release to yellow at the
/// end, so the path's direction in time reads at a glance.
fn time_colour(x: f64) -> rerun::Color {
    let x = x.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * x).round() as u8;
    rerun::Color::from_rgb(mix(60.0, 250.0), mix(120.0, 210.0), mix(240.0, 60.0))
}

/// The model parameters as a markdown table: the compass's (`rows`) and the run's sampling.
fn model_markdown(rows: &[(String, String)], s: &Resolved, frame_every: usize) -> String {
    let mut md =
        String::from("# Model parameters (as simulated)\n\n| quantity | value |\n| --- | --- |\n");
    for (k, v) in rows {
        md += &format!("| {k} | {v} |\n");
    }
    md += &format!("| scalars logged at (Hz) | {} |\n", s.outputs.record_hz);
    md +=
        &format!("| 3-D frames logged at (Hz) | {} |\n", s.outputs.record_hz / frame_every as f64);
    md += "\nThe settle spiral: the spin axis' azimuth α (East of North, right) and tilt θ \
           (North end up) in the level frame, logged in degrees; the view draws θ magnified \
           (its title gives the factor) and coloured from blue (release) to yellow (end).\n";
    md
}
