//! The directional gyro's rerun recording: scalar plots and the rig in 3-D on the `sim_time`
//! timeline, plus static context (scenario, model parameters, summary) and a default layout
//! ([`crate::output::blueprint`]).
//!
//! Everything over time is buffered and sent in columnar chunks (`send_columns`), so logging
//! costs little per sample: scalars at `sim.record_hz`, body poses and arrows at
//! `sim.transform_hz` (every k-th scalar sample, k = round(record_hz / transform_hz)), the
//! closed-form drift line at 1 Hz (a straight line: the viewer draws it exactly between points).
//! The sinks are the rig's (crate::output::rerun): the `.rrd` file and optionally a live viewer.

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::{Resolved, SensorKind};
use crate::instruments::directional_gyro::paths::{ANALYTIC_PATH, plot};
use crate::instruments::directional_gyro::physics::observe::Observation;
use crate::instruments::directional_gyro::physics::plant::Plant;
use crate::instruments::directional_gyro::scene as gyro_scene;
use crate::output::rerun::{CHUNK, Live, Opened, open_stream, rec_err, send_scalars};
use crate::output::scene::{self, Scene};
use crate::output::scene_log::BodyTracks;
use rerun::RecordingStream;
use std::path::{Path, PathBuf};

/// Interval of the closed-form drift line's points (s of simulated time).
pub const ANALYTIC_LINE_EVERY_S: f64 = 1.0;

/// Per-run constants the series need.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    pub alpha0_rad: f64,
    /// Closed-form drift of the straight run (rad/s; with the pendulum's lag when the sensor is
    /// the pendulum), drawn as the line ω·t beside α − α₀; `NaN` when it does not hold.
    pub analytic_drift_rad_s: f64,
    /// A turn of the vehicle: (start, end (s), its closed-form drift (rad/s)), added to the
    /// line while the vehicle turns.
    pub turn_drift: Option<(f64, f64, f64)>,
}

impl Context {
    /// The closed-form line at `t` (rad), [`drift_line`].
    pub fn drift_line_rad(&self, t: f64) -> f64 {
        drift_line(self.analytic_drift_rad_s, self.turn_drift, t)
    }
}

/// The closed-form drift line at `t`: `rate·t`, where over the part of [0, t] inside a turn's
/// span `(t0, t1, w)` the turn's rate w replaces the straight rate (w is the whole drift in the
/// turn: it holds the Earth's rate and the rolling's); any one angle unit per second in, the
/// same angle out.
pub fn drift_line(rate_per_s: f64, turn: Option<(f64, f64, f64)>, t: f64) -> f64 {
    let inside = turn.map_or(0.0, |(t0, t1, _)| (t.min(t1) - t0).max(0.0));
    rate_per_s * (t - inside) + turn.map_or(0.0, |(_, _, w)| w * inside)
}

/// One line of a plot: series name, colour, value from an observation.
struct Line {
    name: String,
    rgb: [u8; 3],
    get: fn(&Observation, &Context) -> f64,
}

/// One entity: one or more lines sharing the time column (one row per sample, one scalar
/// instance per line: less overhead per value than an entity per line).
struct Group {
    path: String,
    lines: Vec<Line>,
    values: Vec<f64>,
}

fn groups(sensor: SensorKind) -> Vec<Group> {
    fn line(name: &str, rgb: [u8; 3], get: fn(&Observation, &Context) -> f64) -> Line {
        Line { name: name.to_string(), rgb, get }
    }
    fn g(plot: &str, leaf: &str, lines: Vec<Line>) -> Group {
        let n = lines.len();
        Group { path: format!("plots/{plot}/{leaf}"), lines, values: Vec::with_capacity(CHUNK * n) }
    }
    let (pend, ideal) = match sensor {
        SensorKind::Pendulum => ("pendulum (in loop)", "apparent vertical (ideal sensor)"),
        SensorKind::Ideal => ("pendulum", "apparent vertical (ideal sensor, in loop)"),
    };
    use plot::*;
    vec![
        g(
            AZIMUTH,
            "alpha_minus_alpha0_deg",
            vec![line("α − α₀ (multibody)", [40, 120, 230], |o, c| {
                deg(o.alpha_rad - c.alpha0_rad)
            })],
        ),
        g(TILT, "beta_deg", vec![line("β (multibody)", [230, 120, 30], |o, _| deg(o.beta_rad))]),
        g(
            GIMBAL,
            "angles_deg",
            vec![
                line(
                    "outer gimbal (about deck normal) = heading indication",
                    [200, 160, 50],
                    |o, _| deg(o.outer_rad),
                ),
                line("inner gimbal (housing)", [90, 115, 155], |o, _| deg(o.inner_rad)),
            ],
        ),
        g(
            HEADING,
            "errors_deg",
            vec![
                line("heading error: indication − true heading", [100, 60, 160], |o, _| {
                    deg(o.heading_error_rad)
                }),
                line("gimbal error: indication − level instrument's", [230, 180, 60], |o, _| {
                    deg(o.gimbal_error_rad)
                }),
            ],
        ),
        g(
            SENSOR,
            "tilt_reading_deg",
            vec![
                line(pend, [220, 60, 60], |o, _| deg(o.pendulum_rad)),
                line(ideal, [60, 190, 230], |o, _| deg(o.ideal_rad)),
            ],
        ),
        g(
            TORQUE,
            "correction_n_m",
            vec![line("correction torque M (outer axis)", [150, 80, 200], |o, _| o.torque_n_m)],
        ),
        // The integrator state ∫s dt is shown in physical units: V̂_N = R·(k_i/H)·∫s dt is the
        // same series times a constant (NaN without an integrator), so it is logged once.
        g(
            VELOCITY,
            "north_m_s",
            vec![
                line("integrator state as V̂_N = R·(k_i/H)·∫s dt", [40, 160, 90], |o, _| {
                    o.velocity_estimate_m_s
                }),
                line("true V_N", [220, 220, 220], |o, _| o.true_speed_m_s),
            ],
        ),
        g(
            DECK,
            "attitude_deg",
            vec![
                line("pitch θ (bow up)", [70, 130, 180], |o, _| deg(o.pitch_rad)),
                line("roll φ (starboard down)", [180, 90, 70], |o, _| deg(o.roll_rad)),
            ],
        ),
    ]
}

/// Buffered 3-D frames.
struct Frames {
    /// A frame every `every`-th scalar sample.
    every: usize,
    seen: usize,
    times: Vec<f64>,
    bodies: BodyTracks,
    arrows_path: String,
    arrow_vectors: Vec<[f32; 3]>,
}

/// The recording of one run.
pub struct Recorder {
    stream: RecordingStream,
    /// (partial, final) file paths when writing a file.
    file: Option<(PathBuf, PathBuf)>,
    /// The live viewer's URL and the count of messages it did not take.
    live: Option<(String, std::sync::Arc<std::sync::atomic::AtomicU64>)>,
    /// Warnings about the live view, for the summary.
    warnings: Vec<String>,
    times: Vec<f64>,
    groups: Vec<Group>,
    analytic_times: Vec<f64>,
    analytic_next_s: f64,
    analytic_last_t_s: f64,
    last_t_s: f64,
    frames: Frames,
    ctx: Context,
}

impl Recorder {
    /// Opens the sinks (file `<dir>/<name>.rrd.partial` if `dir` is given; a live viewer if
    /// `live` is) and logs the static context: layout, scenario, model parameters, the rig's
    /// geometry and the plots' styles. Needs current kinematics (call after the first
    /// observation).
    pub fn create(
        scenario: &Resolved,
        plant: &Plant,
        ctx: Context,
        dir: Option<&Path>,
        live: Option<&Live>,
    ) -> Result<Recorder, RigError> {
        let scene = gyro_scene::scene(plant);
        let layout = crate::instruments::directional_gyro::layout::default_blueprint(
            &crate::instruments::directional_gyro::layout::LayoutInput {
                instrument_path: &scene.instrument_path,
                world_excludes: [
                    Some(scene.arrows_path.clone()),
                    scene.housing_path.as_ref().map(|h| format!("{h}/H")),
                ]
                .into_iter()
                .flatten()
                .collect(),
                duration_s: scenario.span.duration_s,
                offset_m: scenario.deck.offset_m,
            },
        );
        let Opened { stream, file, live, warnings } =
            open_stream(&scenario.name, dir, live, &layout)?;
        let every =
            ((scenario.outputs.record_hz / scenario.outputs.transform_hz).round() as usize).max(1);
        let frames = Frames {
            every,
            seen: 0,
            times: Vec::with_capacity(CHUNK),
            bodies: BodyTracks::new(&scene),
            arrows_path: scene.arrows_path.clone(),
            arrow_vectors: Vec::new(),
        };
        let r = Recorder {
            stream,
            file,
            live,
            warnings,
            times: Vec::with_capacity(CHUNK),
            groups: groups(scenario.sensor.kind),
            analytic_times: Vec::new(),
            analytic_next_s: 0.0,
            analytic_last_t_s: f64::NEG_INFINITY,
            last_t_s: f64::NEG_INFINITY,
            frames,
            ctx,
        };
        let toml_text = &scenario.written.toml_pretty;
        r.log_text(
            "context/scenario",
            &format!("# {}\n\n{}\n\n```toml\n{toml_text}```", scenario.name, scenario.description),
        )?;
        r.log_text("context/model", &model_markdown(scenario, plant, &scene, every))?;
        r.log_styles(ctx)?;
        r.log_scene(plant, &scene)?;
        Ok(r)
    }

    /// Logs a text document as static context.
    pub fn log_text(&self, path: &str, markdown: &str) -> Result<(), RigError> {
        self.stream.log_static(path, &rerun::TextDocument::from_markdown(markdown)).map_err(rec_err)
    }

    fn log_styles(&self, ctx: Context) -> Result<(), RigError> {
        for g in &self.groups {
            let style = rerun::SeriesLines::new()
                .with_names(g.lines.iter().map(|l| l.name.clone()))
                .with_colors(
                    g.lines.iter().map(|l| rerun::Color::from_rgb(l.rgb[0], l.rgb[1], l.rgb[2])),
                )
                .with_widths(g.lines.iter().map(|_| 1.5f32));
            self.stream.log_static(g.path.as_str(), &style).map_err(rec_err)?;
        }
        let drift_deg_h = crate::base::units::deg_per_h(ctx.analytic_drift_rad_s);
        self.stream
            .log_static(
                ANALYTIC_PATH,
                &rerun::SeriesLines::new()
                    .with_names([match ctx.turn_drift {
                        None => format!("closed form ω·t, ω = {drift_deg_h:.3} deg/h"),
                        Some((_, _, w)) => format!(
                            "closed form ω·t, ω = {drift_deg_h:.3} deg/h, {:.3} deg/h while turning",
                            crate::base::units::deg_per_h(w)
                        ),
                    }])
                    // Light grey: visible on the viewer's dark background, beside the blue α.
                    .with_colors([rerun::Color::from_rgb(220, 220, 220)])
                    .with_widths([2.5f32]),
            )
            .map_err(rec_err)
    }

    /// Static geometry: view coordinates, geoms per body, static body poses, the H arrow.
    fn log_scene(&self, plant: &Plant, scene: &Scene) -> Result<(), RigError> {
        let s = &self.stream;
        let disp = gyro_scene::display_frame(plant, &nalgebra::Rotation3::identity());
        crate::output::scene_log::log_geometry(
            s,
            plant.display_model(),
            &plant.data,
            &disp,
            scene,
        )?;
        if let Some(h) = &scene.housing_path {
            s.log_static(
                format!("{h}/H").as_str(),
                // No label: it would lie on the label of the ×20 H arrow beside it; the
                // instrument view's title names it.
                &rerun::Arrows3D::from_vectors([[0.0, gyro_scene::h_arrow_m(), 0.0]])
                    .with_colors([rerun::Color::from_rgb(255, 80, 60)]),
            )
            .map_err(rec_err)?;
        }
        let (labels, colors) = gyro_scene::arrow_styles();
        s.log_static(
            scene.arrows_path.as_str(),
            &rerun::Arrows3D::update_fields().with_labels(labels).with_colors(
                colors.map(|c| rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])),
            ),
        )
        .map_err(rec_err)
    }

    /// The deck's motion received from outside (`motion.source = "inputs"`), at the times its
    /// samples describe: `motion/received/{pitch_deg, roll_deg, heading_deg, heave_m}`, beside
    /// the deck's actual angles.
    pub fn log_received(
        &self,
        samples: &[crate::motion::received::MotionSample],
    ) -> Result<(), RigError> {
        use crate::motion::received::{HEADING, HEAVE, PITCH, ROLL};
        if samples.is_empty() {
            return Ok(());
        }
        let times: Vec<f64> = samples.iter().map(|s| s.t_s).collect();
        for (name, j, scale) in [
            ("pitch_deg", PITCH, deg(1.0)),
            ("roll_deg", ROLL, deg(1.0)),
            ("heading_deg", HEADING, deg(1.0)),
            ("heave_m", HEAVE, 1.0),
        ] {
            let values = samples.iter().map(|s| s.values[j] * scale).collect();
            send_scalars(&self.stream, &format!("motion/received/{name}"), &times, values, 1)?;
        }
        Ok(())
    }

    /// Buffers one scalar sample; sends a chunk when full.
    pub fn push(&mut self, o: &Observation) -> Result<(), RigError> {
        self.times.push(o.t_s);
        self.last_t_s = o.t_s;
        for g in &mut self.groups {
            for l in &g.lines {
                g.values.push((l.get)(o, &self.ctx));
            }
        }
        if o.t_s >= self.analytic_next_s - 1e-9 {
            self.analytic_times.push(o.t_s);
            self.analytic_last_t_s = o.t_s;
            self.analytic_next_s += ANALYTIC_LINE_EVERY_S;
        }
        if self.times.len() >= CHUNK { self.flush_scalars() } else { Ok(()) }
    }

    /// Buffers a 3-D frame (body poses, arrows) on every k-th call; call it after [`Self::push`]
    /// for every observation, with current kinematics.
    /// `r_level`: the level frame's attitude in the world at the observation time.
    pub fn push_frame(
        &mut self,
        plant: &Plant,
        o: &Observation,
        r_level: &nalgebra::Rotation3<f64>,
    ) -> Result<(), RigError> {
        let f = &mut self.frames;
        f.seen += 1;
        if !(f.seen - 1).is_multiple_of(f.every) {
            return Ok(());
        }
        let disp = gyro_scene::display_frame(plant, r_level);
        f.times.push(o.t_s);
        f.bodies.push(&plant.data, &disp);
        f.arrow_vectors.extend(gyro_scene::arrows(plant, o, self.ctx.alpha0_rad, &disp));
        if f.times.len() >= CHUNK { self.flush_frames() } else { Ok(()) }
    }

    fn flush_scalars(&mut self) -> Result<(), RigError> {
        if !self.times.is_empty() {
            let times = std::mem::take(&mut self.times);
            for g in &mut self.groups {
                let values = std::mem::take(&mut g.values);
                let n = g.lines.len();
                send_scalars(&self.stream, g.path.as_str(), &times, values, n)?;
                g.values.reserve(CHUNK * n);
            }
            self.times.reserve(CHUNK);
        }
        self.flush_analytic()
    }

    fn flush_analytic(&mut self) -> Result<(), RigError> {
        if self.analytic_times.is_empty() {
            return Ok(());
        }
        let times = std::mem::take(&mut self.analytic_times);
        let values: Vec<f64> = times.iter().map(|&t| deg(self.ctx.drift_line_rad(t))).collect();
        send_scalars(&self.stream, ANALYTIC_PATH, &times, values, 1)
    }

    fn flush_frames(&mut self) -> Result<(), RigError> {
        let f = &mut self.frames;
        if f.times.is_empty() {
            return Ok(());
        }
        let times = std::mem::take(&mut f.times);
        let time_col = || rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
        f.bodies.send(&self.stream, &times)?;
        let per_frame = f.arrow_vectors.len() / times.len();
        let cols = rerun::Arrows3D::update_fields()
            .with_vectors(std::mem::take(&mut f.arrow_vectors))
            .columns(std::iter::repeat_n(per_frame, times.len()))
            .map_err(rec_err)?;
        self.stream.send_columns(f.arrows_path.as_str(), [time_col()], cols).map_err(rec_err)
    }

    /// Sends what is buffered (and the drift line's point at the last time), flushes and
    /// closes the sinks, renames the file into place; returns the file's path if one was
    /// written, and warnings about the live view (a viewer that did not take everything costs
    /// at most the live flush bound, never the file).
    pub fn finish(mut self) -> Result<(Option<PathBuf>, Vec<String>), RigError> {
        // The line's last point at the last sample time, so the two curves end together.
        if self.last_t_s > self.analytic_last_t_s + 1e-9 {
            self.analytic_times.push(self.last_t_s);
        }
        self.flush_scalars()?;
        self.flush_frames()?;
        let warnings = std::mem::take(&mut self.warnings);
        Opened { stream: self.stream, file: self.file, live: self.live, warnings }.close()
    }
}

/// The model parameters as a markdown table.
fn model_markdown(s: &Resolved, plant: &Plant, _scene: &Scene, frame_every: usize) -> String {
    let g = &plant.gyro;
    let rows: Vec<(&str, String)> = vec![
        (
            "model",
            s.plant.model_path.clone().unwrap_or_else(|| {
                crate::instruments::directional_gyro::physics::plant::BUILTIN_MODEL_NAME.to_string()
            }),
        ),
        ("timestep (s)", format!("{}", plant.timestep_s)),
        ("integrator", format!("{:?}", s.plant.integrator).to_lowercase()),
        ("rotor speed Ω (rad/s)", format!("{:.1}", g.rotor_speed_rad_s)),
        ("rotor spin inertia J (kg·m²)", format!("{:.4e}", g.rotor_spin_inertia_kg_m2)),
        ("angular momentum H = J·Ω (N·m·s)", format!("{:.5}", g.h_n_m_s)),
        ("inertia about inner axis (kg·m²)", format!("{:.4e}", g.inner_inertia_kg_m2)),
        ("inertia about outer axis (kg·m²)", format!("{:.4e}", g.outer_inertia_kg_m2)),
        ("nutation ω_n (rad/s)", format!("{:.2}", g.nutation_rad_s)),
        ("ω_n·dt", format!("{:.3}", g.nutation_rad_s * plant.timestep_s)),
        ("outer bearing damping (N·m·s/rad)", format!("{:.3e}", g.outer_damping_n_m_s_rad)),
        ("inner bearing damping (N·m·s/rad)", format!("{:.3e}", g.inner_damping_n_m_s_rad)),
        ("pendulum length (m)", format!("{:.4}", g.pendulum_length_m)),
        ("pendulum mass (kg)", format!("{:.4}", g.pendulum_mass_kg)),
        ("pendulum frequency ω_p (rad/s)", format!("{:.2}", g.pendulum_freq_rad_s)),
        ("pendulum damping ratio ζ", format!("{:.3}", g.pendulum_damping_ratio)),
        (
            "correction",
            format!("{} , ε = {} 1/s", s.correction.mode.as_str(), s.correction.epsilon_per_s),
        ),
        ("sensor in loop", format!("{:?}", s.sensor.kind).to_lowercase()),
        ("instrument offset z_c (m)", format!("{}", s.plant.offset_m)),
        ("scalars logged at (Hz)", format!("{}", s.outputs.record_hz)),
        ("3-D frames logged at (Hz)", format!("{}", s.outputs.record_hz / frame_every as f64)),
    ];
    let mut md =
        String::from("# Model parameters (as simulated)\n\n| quantity | value |\n| --- | --- |\n");
    for (k, v) in rows {
        md += &format!("| {k} | {v} |\n");
    }
    md += &format!(
        "\n3-D: bodies drawn from the MJCF geoms under `{}`; the rotor's spin is not drawn \
         (it aliases at any display rate). Arrows labelled ×{} have their small angles multiplied \
         by {} for display only.\n",
        scene::ROOT,
        gyro_scene::DISPLAY_GAIN,
        gyro_scene::DISPLAY_GAIN
    );
    md
}

#[cfg(test)]
mod tests {
    use super::Context;

    /// The closed-form line is ω·t, and over a turn's span it climbs at the turn's drift
    /// instead (exact arithmetic on these numbers up to rounding, 1e-18).
    #[test]
    fn drift_line_takes_the_turns_rate_over_its_span() {
        let c = Context {
            alpha0_rad: 0.0,
            analytic_drift_rad_s: 1e-5,
            turn_drift: Some((10.0, 20.0, 2e-5)),
        };
        for (t, want) in [(5.0, 5e-5), (15.0, 10e-5 + 5.0 * 2e-5), (30.0, 20e-5 + 10.0 * 2e-5)] {
            assert!((c.drift_line_rad(t) - want).abs() < 1e-18, "t = {t}: {}", c.drift_line_rad(t));
        }
        let straight = Context { turn_drift: None, ..c };
        assert_eq!(straight.drift_line_rad(30.0), 30.0 * 1e-5);
    }
}
