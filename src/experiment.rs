//! One experiment, the pipeline of named stages:
//! scenario → motion → plant ⇄ correction → observe → record/report.
//!
//! Per step: read the sensor → correction torque → deck drive → `mj_step`. At the observation
//! rate (`sim.record_hz`): `mj_kinematics` → observation → recording buffer → health check.
//! Observation work never changes the dynamics, so `--no-record` gives identical numbers.

use crate::analytic::{self, LoopModel, Rolling};
use crate::correction::Controller;
use crate::drift;
use crate::error::RigError;
use crate::motion::{DeckMotion, N_DECK, YAW};
use crate::observe::{Observation, Observer};
use crate::plant::Plant;
use crate::record::{Context, Live, Recorder};
use crate::report::{AnalyticSummary, ModelSummary, Summary};
use crate::scenario::Scenario;
use crate::sensor::Sensor;
use crate::units::{deg, deg_per_h, rad, schuler_period_s};
use nalgebra::Rotation3;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run (not what to simulate: that is the scenario).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output directory for the recording and the summary; `None` writes nothing.
    pub out_dir: Option<PathBuf>,
    /// Write the rerun recording.
    pub record: bool,
    /// Also stream the recording to a live viewer.
    pub live: Option<Live>,
    /// Show a progress bar on stderr (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Write `<name>-azimuth` and `<name>-tilt` PNG/SVG plots into `out_dir`.
    pub plots: bool,
}

/// A progress bar on stderr, or `None` when not wanted or stderr is not a terminal.
pub fn progress_bar(len: u64, unit: &str, wanted: bool) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !wanted || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40.cyan/blue}} {{pos}}/{{len}} {unit} ({{per_sec}}, ETA {{eta}})"
    ))
    .expect("valid template");
    bar.set_style(style);
    Some(bar)
}

/// Observed time series at the observation rate.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    pub t_s: Vec<f64>,
    pub alpha_rad: Vec<f64>,
    pub beta_rad: Vec<f64>,
    pub obs: Vec<Observation>,
}

impl Samples {
    fn push(&mut self, o: &Observation) {
        self.t_s.push(o.t_s);
        self.alpha_rad.push(o.alpha_rad);
        self.beta_rad.push(o.beta_rad);
        self.obs.push(*o);
    }
}

/// Result of a run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    pub summary: Summary,
    pub samples: Samples,
}

/// The closed-form (paper) values for a scenario and its pendulum parameters.
pub fn analytic_summary(s: &Scenario, pendulum: (f64, f64)) -> AnalyticSummary {
    let loop_model = LoopModel::from_scenario(s);
    let rolling = Rolling::components(s);
    let earth = analytic::scenario_earth_rate_rad_s(s);
    let earth_seen = analytic::scenario_earth_rate_seen_rad_s(s);
    AnalyticSummary {
        drift_deg_per_h: deg_per_h(analytic::superposed_drift_rad_s(&loop_model, &rolling) + earth_seen),
        earth_rate_drift_deg_per_h: deg_per_h(earth),
        tilt_amplitude_deg: deg(analytic::superposed_tilt_amplitude_rad(&loop_model, &rolling)),
        drift_with_sensor_lag_deg_per_h: (s.sensor.kind == crate::scenario::SensorKind::Pendulum).then(|| {
            deg_per_h(analytic::superposed_drift_rad_s(&loop_model.with_sensor(s.sensor.kind, pendulum), &rolling) + earth_seen)
        }),
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename (never half-written).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RigError> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, bytes).map_err(|e| RigError::other(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| RigError::other(format!("{}: {e}", path.display())))
}

/// Runs one scenario.
pub fn run(scenario: &Scenario, opts: &RunOptions) -> Result<RunOutput, RigError> {
    let wall = Instant::now();
    let motion = DeckMotion::from_scenario(scenario);
    let mut plant = Plant::new(scenario)?;
    let sensor = Sensor::new(scenario.sensor.kind, &plant);
    let mut controller = Controller::new(&scenario.correction, plant.gyro.h_n_m_s);
    let analytic = analytic_summary(scenario, (plant.gyro.pendulum_freq_rad_s, plant.gyro.pendulum_damping_ratio));

    let dt = plant.timestep_s;
    let n_steps = (scenario.sim.duration_s / dt).round() as u64;
    let obs_every = ((1.0 / (scenario.sim.record_hz * dt)).round() as u64).max(1);
    let heading = motion.heading_rad;
    let level0 = motion.level(0.0);
    plant.set_gravity(&level0.gravity_m_s2);
    controller.align_velocity(motion.north_speed_m_s(0.0));
    // Latitude compensation: H must turn with the level frame about the vertical at
    // Ω_E·sin(lat); a torque −H·Ω_E·sin(lat) about the inner (≈ East) axis precesses it so.
    let earth_vertical_rate = analytic::scenario_earth_rate_rad_s(scenario);
    let latitude_torque = if scenario.correction.latitude_compensation {
        -plant.gyro.h_n_m_s * earth_vertical_rate
    } else {
        0.0
    };
    let max_tilt = rad(scenario.sim.max_tilt_deg);

    if let Some(dir) = &opts.out_dir {
        std::fs::create_dir_all(dir).map_err(|e| RigError::other(format!("{}: {e}", dir.display())))?;
    }
    plant.reset(&motion);
    let r_level = level0.r_level;
    let mut observer = Observer::new();
    let mut samples = Samples::default();
    let first = observe(&mut observer, &mut plant, &r_level, heading, &sensor, &controller);
    let ctx = Context { alpha0_rad: first.alpha_rad, analytic_drift_rad_s: analytic.drift_deg_per_h / deg_per_h(1.0) };
    let file_dir = opts.out_dir.as_deref().filter(|_| opts.record);
    let mut recorder = match (file_dir, &opts.live) {
        (None, None) => None,
        (dir, live) => Some(Recorder::create(scenario, &plant, ctx, dir, live.as_ref())?),
    };
    samples.push(&first);
    if let Some(r) = recorder.as_mut() {
        r.push(&first)?;
        r.push_frame(&plant, &first, &r_level)?;
    }

    let bar = progress_bar(scenario.sim.duration_s.ceil() as u64, "s simulated", opts.progress);
    let bar_every = ((1.0 / dt).round() as u64).max(1);
    let mut steps = 0u64;
    // Largest deck tracking error seen at observation times (rad for hinges, m for slides).
    let (mut track_rad, mut track_m) = (0.0f64, 0.0f64);
    let mut divergence: Option<(f64, String)> = None;
    let mut interrupted = false;
    for i in 0..n_steps {
        let t = i as f64 * dt;
        let s = sensor.read(&plant);
        let torque = controller.update(s, dt);
        plant.set_torques(torque, latitude_torque);
        // Deck drive and gravity from the trajectory at mid-step (held over the RK4 step).
        let (mid, gravity) = motion.joints_and_gravity(t + 0.5 * dt);
        if motion.earth.is_some() {
            plant.set_gravity(&gravity);
        }
        plant.drive_deck(&mid, 0.5 * dt);
        plant.step();
        steps += 1;
        if let Some(b) = &bar
            && steps % bar_every == 0
        {
            b.set_position(steps / bar_every);
        }
        if steps % obs_every == 0 || steps == n_steps {
            plant.wrap_spin();
            if !plant.healthy() {
                divergence = Some((plant.time_s(), "non-finite state or MuJoCo bad-acceleration warning".into()));
                break;
            }
            // Time as steps·dt: MuJoCo's accumulated d.time carries rounding (~N·ulp(t)) that
            // would show up as tracking error on fast-moving slides.
            let t_now = steps as f64 * dt;
            let r_level = motion.level(t_now).r_level;
            let mut o = observe(&mut observer, &mut plant, &r_level, heading, &sensor, &controller);
            o.t_s = t_now;
            o.true_speed_m_s = motion.north_speed_m_s(t_now);
            let want = motion.joints(t_now);
            let got = plant.deck_q();
            for k in 0..N_DECK {
                let e = (want.q[k] - got[k]).abs();
                if k < YAW { track_m = track_m.max(e) } else { track_rad = track_rad.max(e) }
            }
            samples.push(&o);
            if let Some(r) = recorder.as_mut() {
                r.push(&o)?;
                r.push_frame(&plant, &o, &r_level)?;
            }
            if o.beta_rad.abs() > max_tilt {
                divergence = Some((
                    o.t_s,
                    format!("|β| = {:.3}° exceeds sim.max_tilt_deg = {}", deg(o.beta_rad.abs()), scenario.sim.max_tilt_deg),
                ));
                break;
            }
            // SIGINT / SIGTERM (crate::interrupt): stop here, keep what ran.
            if crate::interrupt::requested().is_some() {
                interrupted = true;
                break;
            }
        }
    }

    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let sim_time = steps as f64 * dt;
    let period = motion.period_s();
    let window = drift::window(scenario.sim.settle_s, sim_time, period);
    let schuler = scenario.correction.mode.has_integrator().then(|| 2.0 * std::f64::consts::PI / schuler_period_s());
    let est = if sim_time > scenario.sim.settle_s {
        drift::estimate_with(
            &samples.t_s,
            &samples.alpha_rad,
            &samples.beta_rad,
            window,
            &motion.frequencies_rad_s(),
            schuler,
        )
    } else {
        None
    };
    let g = plant.gyro;
    let mut summary = Summary {
        scenario: scenario.name.clone(),
        mode: scenario.correction.mode.as_str().into(),
        sensor: format!("{:?}", scenario.sensor.kind).to_lowercase(),
        sim_time_s: sim_time,
        steps,
        wall_time_s: 0.0,
        timestep_s: dt,
        drift_deg_per_h: est.map(|e| deg_per_h(e.drift_rad_s)),
        tilt_amplitude_deg: est.map(|e| deg(e.tilt_amplitude_rad)),
        azimuth_swing_deg: est.map(|e| deg(e.azimuth_swing_rad)),
        tilt_mean_deg: est.map(|e| deg(e.tilt_mean_rad)),
        schuler_tilt_amplitude_deg: est.and_then(|e| e.schuler_tilt_amplitude_rad.map(deg)),
        // The compensation torque precesses α at −H·Ω_v/H = −Ω_v; add it back.
        drift_without_compensation_deg_per_h: est.map(|e| {
            deg_per_h(e.drift_rad_s + if latitude_torque != 0.0 { earth_vertical_rate } else { 0.0 })
        }),
        velocity_error_m_s: controller.velocity_estimate_m_s().map(|v| v - motion.north_speed_m_s(sim_time)),
        velocity_estimate_m_s: controller.velocity_estimate_m_s(),
        true_speed_m_s: motion.north_speed_m_s(sim_time),
        deck_tracking_error_rad: track_rad,
        deck_tracking_error_m: track_m,
        estimation_window_s: est.map(|e| [e.window_s.0, e.window_s.1]),
        analytic,
        model: ModelSummary {
            h_n_m_s: g.h_n_m_s,
            rotor_speed_rad_s: g.rotor_speed_rad_s,
            nutation_rad_s: g.nutation_rad_s,
            nutation_dt: g.nutation_rad_s * dt,
            pendulum_freq_rad_s: g.pendulum_freq_rad_s,
            pendulum_damping_ratio: g.pendulum_damping_ratio,
            outer_damping_n_m_s_rad: g.outer_damping_n_m_s_rad,
            inner_damping_n_m_s_rad: g.inner_damping_n_m_s_rad,
        },
        diverged: divergence.is_some(),
        diverged_at_s: divergence.as_ref().map(|d| d.0),
        divergence_reason: divergence.map(|d| d.1),
        interrupted,
        recording: None,
    };
    if let Some(r) = recorder {
        summary.wall_time_s = wall.elapsed().as_secs_f64();
        r.log_text("context/summary", &format!("```\n{}```", summary.table()))?;
        summary.recording = r.finish()?.map(|p| p.display().to_string());
    }
    summary.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(dir) = &opts.out_dir {
        if opts.plots {
            write_plots(dir, scenario, &samples, ctx.alpha0_rad, ctx.analytic_drift_rad_s)?;
        }
        let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
        write_atomic(&dir.join(format!("{}.json", scenario.name)), json.as_bytes())?;
    }
    Ok(RunOutput { summary, samples })
}

/// `<name>-azimuth.png/.svg` (α − α₀ with the closed-form line ω·t) and `<name>-tilt.png/.svg`,
/// in the spirit of the paper's Fig. 2 and 3; long runs are reduced to the min/max envelope
/// of 2000 bins (plain decimation would alias the rolling oscillation).
fn write_plots(dir: &Path, s: &Scenario, samples: &Samples, alpha0: f64, analytic_rad_s: f64) -> Result<(), RigError> {
    use crate::plot::{PALETTE, Series, Style, min_max_envelope, xy_chart};
    let pick = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        let pts: Vec<(f64, f64)> = (0..samples.t_s.len()).map(|i| (samples.t_s[i], f(i))).collect();
        min_max_envelope(&pts, 2000)
    };
    let alpha = pick(&|i| deg(samples.alpha_rad[i] - alpha0));
    let line = pick(&|i| deg(analytic_rad_s * samples.t_s[i]));
    let beta = pick(&|i| deg(samples.beta_rad[i]));
    xy_chart(
        &dir.join(format!("{}-azimuth", s.name)),
        &format!("{}: azimuth of H", s.name),
        "time (s)",
        "α − α₀ (deg)",
        &[
            Series { label: "multibody α − α₀", points: &alpha, color: PALETTE[0], style: Style::Line },
            Series { label: "closed-form drift ω·t", points: &line, color: PALETTE[3], style: Style::Dashed },
        ],
    )?;
    xy_chart(
        &dir.join(format!("{}-tilt", s.name)),
        &format!("{}: tilt of H", s.name),
        "time (s)",
        "β (deg)",
        &[Series { label: "multibody β", points: &beta, color: PALETTE[0], style: Style::Line }],
    )?;
    Ok(())
}

fn observe(
    observer: &mut Observer,
    plant: &mut Plant,
    r_level: &Rotation3<f64>,
    heading: f64,
    sensor: &Sensor,
    controller: &Controller,
) -> Observation {
    let mut o = observer.observe(plant, r_level, heading);
    let (ideal, _) = sensor.read_both(plant);
    o.ideal_rad = ideal;
    o.sensor_rad = sensor.read(plant);
    o.torque_n_m = controller.torque_n_m;
    o.integral_rad_s = controller.integral_rad_s;
    o.velocity_estimate_m_s = controller.velocity_estimate_m_s().unwrap_or(f64::NAN);
    o
}

