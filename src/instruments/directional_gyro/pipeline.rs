//! One experiment as a pipeline of named stages, each a short function (as MuJoCo's
//! `mj_forward` is a list of stages):
//!
//! [`set_up`] → [`advance`] (per [`step`]: the controller's sample and its decision →
//! `drive` → `mj_step`; at the observation rate: `observe_sample`) → [`estimate`] →
//! [`summarise`] → [`write()`].
//!
//! The immutable inputs are the scenario, resolved once into the stages' inputs
//! ([`crate::config::resolve::Resolved`]), and the configured `MjModel`; everything that changes
//! lives in [`Rig`] (with MuJoCo's `MjData` inside the plant). Observation work never changes the
//! dynamics, so `--no-record` gives identical numbers.

use crate::base::clock::{Clock, LoopTime};
use crate::base::error::RigError;
use crate::base::monitor::Monitor;
use crate::base::units::{deg, deg_per_h, rad};
use crate::config::resolve::Resolved;
use crate::config::scenario::{Scenario, SensorKind};
use crate::estimate::drift::{self, Estimates};
use crate::estimate::received::FittedMotion;
use crate::instrument::summary::Head;
use crate::instruments::directional_gyro::physics::controller::DigitalController;
use crate::instruments::directional_gyro::physics::correction::LinearLaw;
pub use crate::instruments::directional_gyro::physics::observe::Samples;
use crate::instruments::directional_gyro::physics::observe::{Observation, Observer};
use crate::instruments::directional_gyro::physics::plant::{Engine, Plant};
use crate::instruments::directional_gyro::physics::sensor::{MidStepHold, Sensor};
use crate::instruments::directional_gyro::physics::spin_drive::InductionMotor;
use crate::instruments::directional_gyro::plots::write_plots;
use crate::instruments::directional_gyro::record::{Context, Recorder};
use crate::instruments::directional_gyro::summary::{
    AnalyticSummary, ModelSummary, Summary, TurnSummary,
};
use crate::instruments::directional_gyro::theory::analytic;
use crate::instruments::directional_gyro::theory::closed_forms::{
    closed_forms, for_whole_window, turn_closed_form,
};
use crate::instruments::directional_gyro::theory::turn::TurnPlan;
use crate::motion::feed::MotionFeed;
use crate::motion::{DeckMotion, DeckState, N_DECK, YAW};
use crate::output::files::write_atomic;
use crate::output::progress::progress_bar;
use crate::output::provenance::{check_overwrite, provenance};
use crate::physics::messages;
use nalgebra::Rotation3;
use std::sync::Arc;
use std::time::Instant;

pub use crate::instrument::options::{Invocation, RunOptions};

/// A finished run of the directional gyro: its summary and its samples, typed.
#[derive(Debug, Clone)]
pub struct GyroRun {
    pub summary: Summary,
    pub samples: Samples,
}

/// Mean and half peak-to-peak of the observed gimbal error over the estimation window (rad).
fn gimbal_error_stats(samples: &Samples, window_s: (f64, f64)) -> Option<(f64, f64)> {
    drift::mean_and_half_range(
        samples
            .obs
            .iter()
            .filter(|o| o.t_s >= window_s.0 && o.t_s <= window_s.1)
            .map(|o| o.gimbal_error_rad),
    )
}

/// Why a run stopped before its end.
#[derive(Debug, Clone, PartialEq)]
enum Stop {
    /// Diverged at a time (s), for a reason.
    Diverged(f64, String),
    /// SIGINT or SIGTERM.
    Interrupted,
    /// The correction law asked to stop (an outside controller went away) at a time (s), for a reason.
    Controller(f64, String),
}

/// Everything of one run that changes while it runs (MuJoCo's data inside the plant).
pub struct Rig {
    /// The scenario resolved: what every stage takes its inputs from.
    inputs: Resolved,
    motion: DeckMotion,
    plant: Plant,
    sensor: Sensor,
    /// The reading held over each step (mid-step extrapolation).
    hold: MidStepHold,
    /// The ideal sensor's reading an observation took, for the step that starts there.
    ahead: ReadingAhead,
    controller: DigitalController,
    /// The slip-type spin motor, when the scenario has one (else the model's servo).
    spin_motor: Option<InductionMotor>,
    observer: Observer,
    recorder: Option<Recorder>,
    analytic: AnalyticSummary,
    ctx: Context,
    samples: Samples,
    /// Timestep (s), number of steps to take, and steps between observation samples.
    dt_s: f64,
    n_steps: u64,
    obs_every: u64,
    /// Level frame's turn about the vertical Ω_E·sin(lat) (rad/s) and the torque on the inner
    /// axis that compensates it (N·m; 0 without latitude compensation).
    earth_vertical_rate_rad_s: f64,
    latitude_torque_n_m: f64,
    max_tilt_rad: f64,
    steps: u64,
    /// Largest deck tracking error seen at observation times (rad for hinges, m for slides).
    track_rad: f64,
    track_m: f64,
    stop: Option<Stop>,
    /// Warnings raised during the run (MuJoCo's among them), for the summary.
    warnings: Vec<String>,
    /// The caller's watch on the run (`RunOptions::monitor`).
    monitor: Option<Arc<Monitor>>,
    /// Where [`advance`] leaves its loop's time (`RunOptions::loop_time`).
    loop_time: Option<Arc<LoopTime>>,
    /// The feed of a motion from outside, whether it is asked at each control instant, and the
    /// step whose control instant it was last asked at.
    feed: Option<Box<dyn MotionFeed>>,
    feed_each_instant: bool,
    fed_at_step: Option<u64>,
}

/// Runs one scenario of the directional gyro: the pipeline of stages, on the rig's engine
/// ([`Engine::LEAN`]). What to run is the scenario; how (outputs, a law of the caller's,
/// provenance) is in `opts`.
pub fn run(scenario: &Scenario, opts: &RunOptions) -> Result<GyroRun, RigError> {
    run_with_engine(scenario, opts, Engine::LEAN)
}

/// [`run`] on the engine configuration `engine` (`rig bench` times [`Engine::REFERENCE`]
/// against the rig's).
pub fn run_with_engine(
    scenario: &Scenario,
    opts: &RunOptions,
    engine: Engine,
) -> Result<GyroRun, RigError> {
    let wall = Instant::now();
    let inputs = scenario.resolve();
    if let Some(dir) = &opts.out_dir {
        check_overwrite(dir, &inputs.name, &inputs.written.hash, opts.invocation.overwrite)?;
    }
    let mut rig = set_up_with(inputs, opts, engine)?;
    advance(&mut rig, opts.progress)?;
    let est = estimate(&rig);
    let mut summary = summarise(&rig, est.as_ref());
    summary.head.provenance.origin = opts.invocation.origin.clone();
    summary.head.provenance.overrides = opts.invocation.overrides.clone();
    write(rig, summary, opts, wall)
}

/// Stage 1, set up: the deck trajectory, the plant on it at t = 0 (on the rig's engine),
/// sensor, controller (with `opts.law`, or the built-in law), the closed forms, the first
/// observation and the recording's static context.
pub fn set_up(scenario: &Scenario, opts: &RunOptions) -> Result<Rig, RigError> {
    set_up_with(scenario.resolve(), opts, Engine::LEAN)
}

/// [`set_up`] from the scenario already resolved, on the engine configuration `engine`.
pub fn set_up_with(inputs: Resolved, opts: &RunOptions, engine: Engine) -> Result<Rig, RigError> {
    messages::take(); // a fresh list: nothing left over from an earlier run on this thread
    let scenario = &inputs;
    let mut motion = DeckMotion::of(scenario);
    let control_period_s =
        scenario.correction.sample_hz.map_or(scenario.plant.timestep_s, |hz| 1.0 / hz);
    let mut feed = crate::motion::feed::take(&mut motion, opts.motion.as_ref(), control_period_s)?;
    let mut plant = Plant::with_engine(&scenario.plant, engine)?;
    let sensor = Sensor::new(scenario.sensor.kind, &plant);
    let h = plant.gyro.h_n_m_s;
    let plant_rotor_speed = plant.gyro.rotor_speed_rad_s;
    let law = match &opts.law {
        Some(law) => crate::instruments::directional_gyro::physics::correction::taken(law)?,
        None => Box::new(LinearLaw::new(&scenario.correction, h)),
    };
    let mut controller = DigitalController::new(law, &scenario.correction, &scenario.sensor, h);
    // The straight run's forms: the closed-form line over the straight legs; the summary's are
    // null over a turning run's whole window (for_whole_window).
    // A motion from outside: its closed forms come from what was received, at the end.
    let straight = if motion.received.is_some() {
        not_yet_received()
    } else {
        closed_forms(scenario, &plant.instrument())
    };

    let dt = plant.timestep_s;
    let n_steps = (scenario.span.duration_s / dt).round() as u64;
    let obs_every = ((1.0 / (scenario.outputs.record_hz * dt)).round() as u64).max(1);
    let level0 = motion.level(0.0);
    plant.set_gravity(&level0.gravity_m_s2);
    controller.align_velocity(motion.north_speed_m_s(0.0));
    // Latitude compensation: H must turn with the level frame about the vertical at
    // Ω_v = Ω_E·sin(lat) + V_E·tan(lat)/R; a torque −H·Ω_v about the inner (≈ East) axis
    // precesses it so.
    let earth_vertical_rate =
        analytic::course_level_rate_rad_s(&scenario.vehicle, scenario.deck.heading_deg);
    let latitude_torque = if scenario.correction.latitude_compensation {
        -plant.gyro.h_n_m_s * earth_vertical_rate
    } else {
        0.0
    };
    if let Some(dir) = &opts.out_dir {
        crate::output::files::prepare_dir(dir)?;
    }
    plant.reset(&motion);
    let r_level = level0.r_level;
    let mut observer = Observer::new();
    let (deck0, gravity0) = motion.joints_and_gravity(0.0);
    let first = observe(
        &mut observer,
        &mut plant,
        &motion,
        &r_level,
        (&deck0, &gravity0),
        &sensor,
        &controller,
    );
    // Over the turn the line climbs at the turn's drift, or is absent (NaN) where that is null.
    let turn_drift = turn_closed_form(scenario, &plant.instrument()).map(|(p, a)| {
        let w = a.drift_deg_per_h.map_or(f64::NAN, |d| d / deg_per_h(1.0));
        (p.span_s.0, p.span_s.1, w)
    });
    let ctx = Context {
        alpha0_rad: first.alpha_rad,
        analytic_drift_rad_s: straight.reference().0 / deg_per_h(1.0),
        turn_drift,
    };
    let analytic = for_whole_window(straight, scenario.vehicle.turns());
    let file_dir = opts.out_dir.as_deref().filter(|_| opts.record);
    let recorder = match (file_dir, &opts.live) {
        (None, None) => None,
        (dir, live) => Some(Recorder::create(scenario, &plant, ctx, dir, live.as_ref())?),
    };
    let mut rig = Rig {
        motion,
        plant,
        sensor,
        hold: MidStepHold::default(),
        ahead: ReadingAhead::default(),
        controller,
        spin_motor: InductionMotor::from_scenario(&scenario.plant.gyro, plant_rotor_speed),
        observer,
        recorder,
        analytic,
        ctx,
        samples: Samples::default(),
        dt_s: dt,
        n_steps,
        obs_every,
        earth_vertical_rate_rad_s: earth_vertical_rate,
        latitude_torque_n_m: latitude_torque,
        max_tilt_rad: rad(scenario.span.max_tilt_deg),
        steps: 0,
        track_rad: 0.0,
        track_m: 0.0,
        stop: None,
        warnings: Vec::new(),
        monitor: opts.monitor.clone(),
        loop_time: opts.loop_time.clone(),
        feed_each_instant: opts.motion.as_ref().is_some_and(|m| m.each_control_instant),
        feed: feed.take(),
        fed_at_step: None,
        inputs,
    };
    keep(&mut rig, &first, &r_level)?;
    Ok(rig)
}

/// Stage 2, advance: steps the plant to the end of the run, observing at the observation
/// rate, until the end, a divergence, an interrupt or the law's stop; the loop's time into the
/// caller's [`LoopTime`], when it handed one in.
pub fn advance(rig: &mut Rig, progress: bool) -> Result<(), RigError> {
    let bar = progress_bar(rig.inputs.span.duration_s.ceil() as u64, "s simulated", progress);
    let bar_every = ((1.0 / rig.dt_s).round() as u64).max(1);
    let (clock, steps0) = (Clock::start(), rig.steps);
    while !step(rig)? {
        if let Some(b) = &bar
            && rig.steps.is_multiple_of(bar_every)
        {
            b.set_position(rig.steps / bar_every);
        }
        if let Some(m) = &rig.monitor
            && rig.steps.is_multiple_of(bar_every)
        {
            m.set_progress(rig.steps / bar_every);
        }
    }
    if let Some(lt) = &rig.loop_time {
        lt.record(&clock, rig.steps - steps0, rig.dt_s);
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(())
}

/// One step of [`advance`] (the stepping interface an FMU drives): control → drive →
/// `mj_step` → at the observation rate, the observation. `Ok(true)` when the run is over (its
/// last step done, diverged, interrupted, or stopped by the law); then it does nothing more.
#[inline]
pub fn step(rig: &mut Rig) -> Result<bool, RigError> {
    if rig.stop.is_some() || rig.steps >= rig.n_steps {
        return Ok(true);
    }
    let dt = rig.dt_s;
    let t = rig.steps as f64 * dt;
    if rig.feed_each_instant
        && rig.fed_at_step != Some(rig.steps)
        && rig.controller.due(t, dt)
        && let Err(why) = motion_point(rig, t, control_instant_after(rig, t))
    {
        rig.stop = Some(Stop::Controller(t, why));
        if !rig.steps.is_multiple_of(rig.obs_every) {
            observe_sample(rig)?;
        }
        return finish_steps(rig);
    }
    let (mid, gravity) = rig.motion.joints_and_gravity(t + 0.5 * dt);
    sample_control(rig, t, dt, &mid);
    apply_control(rig);
    if let Some(why) = rig.controller.stop_request() {
        // The law cannot go on (an outside controller went away): end here, before a step
        // it did not answer for, with an observation of this state.
        rig.stop = Some(Stop::Controller(t, why));
        if !rig.steps.is_multiple_of(rig.obs_every) {
            observe_sample(rig)?;
        }
        return finish_steps(rig);
    }
    drive(rig, &mid, &gravity, dt);
    rig.plant.step();
    rig.steps += 1;
    if (rig.steps.is_multiple_of(rig.obs_every) || rig.steps == rig.n_steps)
        && observe_sample(rig)?.is_some()
    {
        return finish_steps(rig);
    }
    if rig.steps == rig.n_steps { finish_steps(rig) } else { Ok(false) }
}

/// The closed forms of a run whose motion comes from outside, before it has come: null, with
/// the reason; [`summarise`] fits them to what was received.
fn not_yet_received() -> AnalyticSummary {
    crate::instruments::directional_gyro::theory::closed_forms::unknown("the motion comes from outside: its closed forms are fitted to the received motion at the run's end".into())
}

/// The control instant after the one at `t` (s): the first step at or after the controller's
/// next sample time, or the next step; the run's end at most.
fn control_instant_after(rig: &Rig, t: f64) -> f64 {
    let dt = rig.dt_s;
    let next = match rig.inputs.correction.sample_hz {
        None => t + dt,
        Some(hz) => {
            // The controller samples when a step starts within half a step of its due time.
            let due = rig.controller.next_sample_s()
                + if rig.controller.due(t, dt) { 1.0 / hz } else { 0.0 };
            ((due - 0.5 * dt) / dt).ceil().max(rig.steps as f64 + 1.0) * dt
        }
    };
    next.min(rig.n_steps as f64 * dt)
}

/// A communication point of the motion from outside at `t_now_s`, the next at `t_next_s`
/// ([`crate::motion::feed::point`]): the feed's sample joins the received motion that drives
/// the deck over [t_now, t_next]. An FMU calls it at each `fmi2DoStep`; the rig itself at each control
/// instant when its feed is a lock-step client or a callable. Nothing for a prescribed motion.
pub fn motion_point(rig: &mut Rig, t_now_s: f64, t_next_s: f64) -> Result<(), String> {
    let Some(feed) = rig.feed.as_mut() else {
        return Ok(());
    };
    crate::motion::feed::point(feed.as_mut(), &mut rig.motion, t_now_s, t_next_s)?;
    // The received motion may now run differently through t_now: read the deck afresh.
    rig.ahead = ReadingAhead::default();
    rig.fed_at_step = Some(rig.steps);
    Ok(())
}

/// The run's end: MuJoCo's warnings into the summary's list.
fn finish_steps(rig: &mut Rig) -> Result<bool, RigError> {
    rig.warnings.extend(messages::take());
    Ok(true)
}

/// What an outside caller (an FMU) reads of a run between steps.
#[derive(Debug, Clone, Copy, Default)]
pub struct View {
    /// Simulated time (s): steps × timestep.
    pub t_s: f64,
    /// The reading the law gets at this instant when a sample is due ([`sample_ahead`]),
    /// else the last one it got (rad); and the configured sensor's raw reading now (rad).
    pub reading_rad: f64,
    pub raw_rad: f64,
    pub state: crate::instruments::directional_gyro::physics::correction::LawState,
    /// The deck joints' actual positions and rates (`crate::motion` order).
    pub deck_q: [f64; N_DECK],
    pub deck_qd: [f64; N_DECK],
    pub h_n_m_s: f64,
    /// Whether the run is over (its end, a divergence, an interrupt, the law's stop).
    pub over: bool,
}

/// The run's [`View`] now.
pub fn view(rig: &Rig) -> View {
    let t = rig.steps as f64 * rig.dt_s;
    let (now, gravity) = rig.motion.joints_and_gravity(t);
    let state = match rig.controller.pending() {
        Some((at, _, Some(st))) if at == t => *st,
        _ => law_state(rig, t),
    };
    let reading = match rig.controller.pending() {
        Some((at, r, _)) if at == t => r,
        _ => rig.controller.last_reading_rad,
    };
    let (qpos, qvel) = (rig.plant.data.qpos(), rig.plant.data.qvel());
    let ids = &rig.plant.ids;
    View {
        t_s: t,
        reading_rad: reading,
        raw_rad: rig.sensor.read(&rig.plant, &now, &gravity),
        state,
        deck_q: std::array::from_fn(|k| qpos[ids.deck_qpos[k]]),
        deck_qd: std::array::from_fn(|k| qvel[ids.deck_dof[k]]),
        h_n_m_s: rig.plant.gyro.h_n_m_s,
        over: rig.stop.is_some() || rig.steps >= rig.n_steps,
    }
}

/// Why the run stopped early, if it did: a divergence, an interrupt or the law's request.
pub fn stop_reason(rig: &Rig) -> Option<String> {
    rig.stop.as_ref().map(|s| match s {
        Stop::Diverged(t, why) => format!("diverged at t = {t} s: {why}"),
        Stop::Interrupted => "interrupted".into(),
        Stop::Controller(t, why) => format!("stopped at t = {t} s: {why}"),
    })
}

/// Takes the controller's sample for the coming step now, as [`step`] would at its start, so
/// that a caller sees the reading (and state) the law will get before choosing its input (an
/// FMU's outputs before its master sets the inputs). Nothing when no sample is due.
pub fn sample_ahead(rig: &mut Rig) {
    if rig.stop.is_none() && rig.steps < rig.n_steps {
        let dt = rig.dt_s;
        let t = rig.steps as f64 * dt;
        let (mid, _) = rig.motion.joints_and_gravity(t + 0.5 * dt);
        sample_control(rig, t, dt, &mid);
    }
}

/// Per step, first half: the sensor reading at the current state (time `t`, from the
/// trajectory there) → held at its mid-step value → the digital layer's sample (the law sees
/// the deck's state at mid-step). The reference engine reads MuJoCo's `sensordata` of the last
/// step instead, unheld. Nothing when the sample for `t` was already taken ([`sample_ahead`]).
#[inline]
fn sample_control(rig: &mut Rig, t: f64, dt: f64, mid: &DeckState) {
    if rig.controller.pending().is_some_and(|(at, _, _)| at == t) {
        return;
    }
    let s = if rig.plant.engine.stale_sensor {
        rig.sensor.stale_reading(&rig.plant)
    } else {
        let raw = match rig.ahead.take(t, rig.plant.data.qpos()) {
            Some(reading) => reading,
            None => {
                let (now, gravity) = rig.motion.joints_and_gravity(t);
                rig.sensor.read(&rig.plant, &now, &gravity)
            }
        };
        rig.hold.hold(raw)
    };
    if rig.controller.wants_state() && rig.controller.due(t, dt) {
        let state = law_state(rig, t);
        rig.controller.set_state(state);
    }
    rig.controller.sample(t, dt, s, mid);
}

/// Per step, second half: the law on the sample → torques on the gimbal axes.
#[inline]
fn apply_control(rig: &mut Rig) {
    let torques = rig.controller.decide();
    rig.plant.set_torques(torques.outer_n_m, torques.inner_n_m + rig.latitude_torque_n_m);
    if let Some(motor) = &rig.spin_motor {
        rig.plant.drive_spin(motor);
    }
}

/// The instrument's state at time `t` for a law that asks for it (an outside controller): H
/// from the joint angles in the level frame, the gimbals, the spin rate and the vehicle.
pub fn law_state(
    rig: &Rig,
    t: f64,
) -> crate::instruments::directional_gyro::physics::correction::LawState {
    let level = rig.motion.level(t);
    let h = level.r_level.inverse() * rig.sensor.spin_axis_world(&rig.plant);
    let (az, el) = Observer::azimuth_elevation(&h);
    let (qpos, qvel) = (rig.plant.data.qpos(), rig.plant.data.qvel());
    let ids = &rig.plant.ids;
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    crate::instruments::directional_gyro::physics::correction::LawState {
        alpha_rad: rig.observer.unwrap_near(az),
        beta_rad: el,
        outer_rad: qpos[ids.outer_qpos],
        inner_rad: qpos[ids.inner_qpos],
        pendulum_rad: qpos[ids.pendulum_qpos],
        spin_rate_rad_s: qvel[ids.spin_dof],
        vehicle_position_m: v3(&level.position_m),
        vehicle_velocity_m_s: v3(&level.velocity_m_s),
    }
}

/// Per step: deck drive and gravity from the trajectory at mid-step (held over the RK4 step).
#[inline]
fn drive(rig: &mut Rig, mid: &DeckState, gravity: &nalgebra::Vector3<f64>, dt: f64) {
    if rig.motion.earth.is_some() {
        rig.plant.set_gravity(gravity);
    }
    rig.plant.drive_deck(mid, 0.5 * dt);
}

/// The ideal sensor's reading at an observation, `tilt_above_normal_plane` of the spin axis
/// from the joint angles and the specific force of the deck's state then: exactly what the
/// sensor reads at the start of the next step, for the same time and joint angles. That step
/// takes it instead of reading again (the deck's state, the spin axis and the specific force:
/// about 2 000 instructions an observation); a different time or any change of `qpos` in
/// between (a reset, a state set from outside) reads afresh, as does a motion received after
/// the observation.
#[derive(Debug, Default)]
struct ReadingAhead {
    /// (t (s), the reading (rad)), with the joint positions it was read at.
    at: Option<(f64, f64)>,
    qpos: Vec<f64>,
}

impl ReadingAhead {
    fn keep(&mut self, t_s: f64, qpos: &[f64], reading_rad: f64) {
        self.qpos.clear();
        self.qpos.extend_from_slice(qpos);
        self.at = Some((t_s, reading_rad));
    }

    /// The reading kept for `t_s` at these joint positions (bit for bit), once.
    fn take(&mut self, t_s: f64, qpos: &[f64]) -> Option<f64> {
        let (t, reading) = self.at.take()?;
        let same = t == t_s && self.qpos.iter().zip(qpos).all(|(a, b)| a.to_bits() == b.to_bits());
        same.then_some(reading)
    }
}

/// At the observation rate: health check, observation, deck tracking, the sample kept and
/// recorded, the tilt bound and the interrupt flag. Returns why the run stops, if it does.
fn observe_sample(rig: &mut Rig) -> Result<Option<Stop>, RigError> {
    rig.plant.wrap_spin();
    if !rig.plant.healthy() {
        let stop = Stop::Diverged(
            rig.plant.time_s(),
            "non-finite state or MuJoCo bad-acceleration warning".into(),
        );
        rig.stop = Some(stop);
        return Ok(rig.stop.clone());
    }
    // Time as steps·dt: MuJoCo's accumulated d.time carries rounding (~N·ulp(t)) that
    // would show up as tracking error on fast-moving slides.
    let t_now = rig.steps as f64 * rig.dt_s;
    let r_level = rig.motion.level(t_now).r_level;
    let (want, gravity) = rig.motion.joints_and_gravity(t_now);
    let mut o = observe(
        &mut rig.observer,
        &mut rig.plant,
        &rig.motion,
        &r_level,
        (&want, &gravity),
        &rig.sensor,
        &rig.controller,
    );
    o.t_s = t_now;
    if rig.sensor.kind == SensorKind::Ideal {
        rig.ahead.keep(t_now, rig.plant.data.qpos(), o.ideal_rad);
    }
    o.true_speed_m_s = rig.motion.north_speed_m_s(t_now);
    let got = rig.plant.deck_q();
    for (k, (w, g)) in want.q.iter().zip(got.iter()).enumerate().take(N_DECK) {
        let e = (w - g).abs();
        if k < YAW {
            rig.track_m = rig.track_m.max(e)
        } else {
            rig.track_rad = rig.track_rad.max(e)
        }
    }
    keep(rig, &o, &r_level)?;
    if o.beta_rad.abs() > rig.max_tilt_rad {
        let why = format!(
            "|β| = {:.3}° exceeds sim.max_tilt_deg = {}",
            deg(o.beta_rad.abs()),
            rig.inputs.span.max_tilt_deg
        );
        rig.stop = Some(Stop::Diverged(o.t_s, why));
    } else if rig.stop.is_some() {
        // Already stopping (the law asked): keep that reason.
    } else if crate::base::interrupt::requested().is_some() {
        // SIGINT / SIGTERM (crate::base::interrupt): stop here, keep what ran.
        rig.stop = Some(Stop::Interrupted);
    } else if let Some(why) = rig.monitor.as_ref().and_then(|m| m.stop_reason()) {
        // The caller asked (crate::base::monitor): stopped and kept as on a signal.
        rig.warnings.push(format!("stopped at t = {:.3} s: {why}", o.t_s));
        rig.stop = Some(Stop::Interrupted);
    }
    Ok(rig.stop.clone())
}

/// Keeps an observation: in the samples and, when recording, in the recording.
fn keep(rig: &mut Rig, o: &Observation, r_level: &Rotation3<f64>) -> Result<(), RigError> {
    rig.samples.push(o);
    if let Some(r) = rig.recorder.as_mut() {
        r.push(o)?;
        r.push_frame(&rig.plant, o, r_level)?;
    }
    Ok(())
}

/// Stage 3, estimate: drift, amplitudes and swing from the kept samples.
pub fn estimate(rig: &Rig) -> Option<Estimates> {
    let s = &rig.samples;
    let end_s = rig.steps as f64 * rig.dt_s;
    let integral = rig.inputs.correction.mode.has_integrator();
    // A motion from outside: the frequencies fitted to it; not a few harmonics: as a recorded one.
    let (freqs, recorded) = match received_fit(rig) {
        None => (rig.motion.frequencies_rad_s(), rig.motion.is_recorded()),
        Some(Ok(f)) => (f.frequencies_rad_s(), false),
        Some(Err(_)) => (Vec::new(), true),
    };
    drift::estimate_run(
        &s.t_s,
        &s.alpha_rad,
        &s.beta_rad,
        rig.inputs.span.settle_s,
        end_s,
        &freqs,
        recorded,
        integral,
    )
}

/// Stage 4, summarise: the run's summary (wall time and recording path filled in by [`write()`]).
pub fn summarise(rig: &Rig, est: Option<&Estimates>) -> Summary {
    let scenario = &rig.inputs;
    let fitted = received_fit(rig);
    let analytic = match &fitted {
        None => rig.analytic.clone(),
        Some(Ok(f)) => closed_forms(&f.as_prescribed(scenario), &rig.plant.instrument()),
        Some(Err(why)) => {
            crate::instruments::directional_gyro::theory::closed_forms::unknown(format!(
                "the closed forms of a motion from outside are fitted to it over the estimation window: {why}"
            ))
        }
    };
    let sim_time = rig.steps as f64 * rig.dt_s;
    let g = rig.plant.gyro;
    let compensated = rig.latitude_torque_n_m != 0.0;
    let gimbal = est.and_then(|e| gimbal_error_stats(&rig.samples, e.window_s));
    let (diverged_at_s, divergence_reason) = match &rig.stop {
        Some(Stop::Diverged(t, why)) => (Some(*t), Some(why.clone())),
        _ => (None, None),
    };
    let head = Head {
        scenario: scenario.name.clone(),
        instrument: crate::instruments::directional_gyro::part::PART.name.into(),
        sim_time_s: sim_time,
        steps: rig.steps,
        wall_time_s: 0.0,
        timestep_s: rig.dt_s,
        true_speed_m_s: rig.motion.north_speed_m_s(sim_time),
        deck_tracking_error_rad: rig.track_rad,
        deck_tracking_error_m: rig.track_m,
        estimation_window_s: est.map(|e| [e.window_s.0, e.window_s.1]),
        diverged: diverged_at_s.is_some(),
        diverged_at_s,
        divergence_reason,
        interrupted: rig.stop == Some(Stop::Interrupted),
        stopped_by_controller: match &rig.stop {
            Some(Stop::Controller(t, why)) => Some(format!("at t = {t:.6} s: {why}")),
            _ => None,
        },
        controller: rig.controller.law().report(),
        motion_inputs: motion_inputs_report(rig, fitted.as_ref()),
        recording: None,
        warnings: rig.warnings.iter().cloned().chain(quality_flags(rig, est)).collect(),
        provenance: crate::output::provenance::Provenance {
            controller: rig.controller.law().provenance(),
            ..provenance(&scenario.written)
        },
    };
    Summary {
        head,
        mode: rig.controller.law().name().into(),
        sensor: format!("{:?}", scenario.sensor.kind).to_lowercase(),
        drift_deg_per_h: est.map(|e| deg_per_h(e.drift_rad_s)),
        drift_std_error_deg_per_h: est.map(|e| deg_per_h(e.drift_std_error_rad_s)),
        tilt_amplitude_deg: est.map(|e| deg(e.tilt_amplitude_rad)),
        tilt_amplitude_std_error_deg: est.and_then(|e| e.tilt_amplitude_std_error_rad.map(deg)),
        azimuth_swing_deg: est.map(|e| deg(e.azimuth_swing_rad)),
        tilt_mean_deg: est.map(|e| deg(e.tilt_mean_rad)),
        tilt_mean_std_error_deg: est.map(|e| deg(e.tilt_mean_std_error_rad)),
        tilt_rate_deg_per_h: est.map(|e| deg_per_h(e.tilt_rate_rad_s)),
        gimbal_error_mean_deg: gimbal.map(|g| deg(g.0)),
        gimbal_error_amplitude_deg: gimbal.map(|g| deg(g.1)),
        schuler_tilt_amplitude_deg: est.and_then(|e| e.schuler_tilt_amplitude_rad.map(deg)),
        schuler_tilt_amplitude_std_error_deg: est
            .and_then(|e| e.schuler_tilt_amplitude_std_error_rad.map(deg)),
        // The compensation torque precesses α at −H·Ω_v/H = −Ω_v; add it back.
        drift_without_compensation_deg_per_h: est.map(|e| {
            deg_per_h(e.drift_rad_s + if compensated { rig.earth_vertical_rate_rad_s } else { 0.0 })
        }),
        velocity_error_m_s: rig
            .controller
            .law()
            .velocity_estimate_m_s()
            .map(|v| v - rig.motion.north_speed_m_s(sim_time)),
        velocity_estimate_m_s: rig.controller.law().velocity_estimate_m_s(),
        analytic,
        model: ModelSummary {
            h_n_m_s: g.h_n_m_s,
            rotor_speed_rad_s: g.rotor_speed_rad_s,
            nutation_rad_s: g.nutation_rad_s,
            nutation_dt: g.nutation_rad_s * rig.dt_s,
            pendulum_freq_rad_s: g.pendulum_freq_rad_s,
            pendulum_damping_ratio: g.pendulum_damping_ratio,
            outer_damping_n_m_s_rad: g.outer_damping_n_m_s_rad,
            inner_damping_n_m_s_rad: g.inner_damping_n_m_s_rad,
        },
        turn: turn_summary(rig),
    }
}

/// The motion received from outside, fitted over the estimation window
/// ([`crate::estimate::received::fit`]); `None` for a prescribed motion.
fn received_fit(rig: &Rig) -> Option<Result<FittedMotion, String>> {
    let r = rig.motion.received.as_ref()?;
    let [settle_s, end_s] = rig.estimation_window();
    Some(crate::estimate::received::fit(r, &rig.samples.t_s, settle_s, end_s))
}

/// The summary's `motion_inputs` of a run driven from outside
/// ([`crate::estimate::received::report`]).
fn motion_inputs_report(
    rig: &Rig,
    fitted: Option<&Result<FittedMotion, String>>,
) -> Option<serde_json::Value> {
    let (r, fitted) = (rig.motion.received.as_ref()?, fitted?);
    let feed = rig.feed.as_ref().map(|f| f.name());
    Some(crate::estimate::received::report(r, feed, fitted, rig.estimation_window()))
}

impl Rig {
    /// The estimation window [settle, end] (s).
    fn estimation_window(&self) -> [f64; 2] {
        [self.inputs.span.settle_s, self.steps as f64 * self.dt_s]
    }
}

/// The vehicle's longest turn ([`TurnPlan`]): multibody fits of α and β over its steady part
/// with the turn's frequency and its second harmonic, the gimbal error's statistics there,
/// the changes of ψ and α over the whole segment, and the steady turn's closed forms.
fn turn_summary(rig: &Rig) -> Option<TurnSummary> {
    let s = &rig.inputs;
    let (plan, analytic) = turn_closed_form(s, &rig.plant.instrument())?;
    let smp = &rig.samples;
    let end_s = rig.steps as f64 * rig.dt_s;
    let window = plan.window_s.filter(|w| w.1 <= end_s + 0.5 * rig.dt_s);
    let fit = |y: &[f64], r: f64| {
        window.and_then(|(a, b)| drift::fit_trend(&smp.t_s, y, a, b, &[r, 2.0 * r]))
    };
    let alpha = fit(&smp.alpha_rad, plan.turn.rate_rad_s.abs());
    // The tilt follows the apparent vertical's turn relative to H, at the heading's rate less
    // H's drift: fitted at the heading's rate alone, a steep turn's swing would leak into its
    // mean (docs/physics.md#turns).
    let relative = (plan.turn.rate_rad_s - alpha.as_ref().map_or(0.0, |f| f.slope)).abs();
    let beta = fit(&smp.beta_rad, relative);
    let gimbal = window.and_then(|w| gimbal_error_stats(smp, w));
    // The sample nearest a time, when the run got there.
    let at = |t: f64| {
        (t <= end_s + 0.5 * rig.dt_s)
            .then(|| smp.t_s.partition_point(|&x| x < t).min(smp.t_s.len() - 1))
    };
    let (i0, i1) = (at(plan.span_s.0), at(plan.span_s.1));
    let change = |f: &dyn Fn(usize) -> f64| i0.zip(i1).map(|(a, b)| deg(f(b) - f(a)));
    Some(TurnSummary {
        segment: plan.segment,
        span_s: [plan.span_s.0, plan.span_s.1],
        turn_rate_deg_s: s.vehicle.profile[plan.segment].turn_rate_deg_s,
        speed_m_s: plan.turn.speed_m_s,
        bank_deg: deg(plan.turn.bank_rad),
        deflection_deg: deg(plan.turn.deflection_rad()),
        window_s: window.map(|(a, b)| [a, b]),
        drift_deg_per_h: alpha.as_ref().map(|f| deg_per_h(f.slope)),
        tilt_amplitude_deg: beta.as_ref().map(|f| deg(f.amplitude(0))),
        tilt_mean_deg: beta
            .as_ref()
            .zip(window)
            .map(|(f, (a, b))| deg(f.offset + f.slope * 0.5 * (a + b))),
        gimbal_error_mean_deg: gimbal.map(|g| deg(g.0)),
        gimbal_error_amplitude_deg: gimbal.map(|g| deg(g.1)),
        heading_change_deg: change(&|i| rig.motion.heading_at(smp.t_s[i]).0),
        azimuth_change_deg: change(&|i| smp.alpha_rad[i]),
        analytic,
    })
}

/// The quality flags of a run's estimates (crate::estimate::quality).
fn quality_flags(rig: &Rig, est: Option<&Estimates>) -> Vec<String> {
    let s = &rig.inputs;
    crate::estimate::quality::warnings(&crate::estimate::quality::Inputs {
        window_s: est.map(|e| e.window_s),
        rolling_period_s: rig.motion.period_s(),
        schuler_period_s: s
            .correction
            .mode
            .has_integrator()
            .then(crate::base::units::schuler_period_s),
        samples_per_s: 1.0 / (rig.obs_every as f64 * rig.dt_s),
        deck_amplitude_rad: rad(s.deck.angle_amplitude_deg()),
        manoeuvre: s
            .vehicle
            .profile
            .iter()
            .any(|seg| seg.accel_m_s2 != 0.0 || seg.turn_rate_deg_s != 0.0),
        turn: TurnPlan::new(&s.vehicle, &s.correction, s.span.duration_s, 0.0).map(|p| {
            p.window_s.is_some_and(|w| w.1 <= rig.steps as f64 * rig.dt_s + 0.5 * rig.dt_s)
        }),
    })
}

/// Stage 5, write: closes the recording (with the summary table in it), the plots and the
/// summary JSON.
pub fn write(
    rig: Rig,
    mut summary: Summary,
    opts: &RunOptions,
    wall: Instant,
) -> Result<GyroRun, RigError> {
    let name = rig.inputs.name.clone();
    if let Some(r) = rig.recorder {
        if let Some(received) = &rig.motion.received {
            r.log_received(received.samples())?;
        }
        summary.head.wall_time_s = wall.elapsed().as_secs_f64();
        r.log_text("context/summary", &format!("```\n{}```", summary.table()))?;
        let (path, live_warnings) = r.finish()?;
        summary.head.recording = path.map(|p| p.display().to_string());
        summary.head.warnings.extend(live_warnings);
    }
    summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(dir) = &opts.out_dir {
        if opts.plots {
            write_plots(dir, &name, &rig.inputs.deck, &rig.samples, &rig.ctx, &summary)?;
        }
        let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
        write_atomic(&dir.join(format!("{name}.json")), json.as_bytes())?;
    }
    Ok(GyroRun { summary, samples: rig.samples })
}

/// The observation at the current state: H and the gimbals ([`Observer::observe`]), both sensor
/// readings, the controller's state; `r_level`, the deck state and gravity are the
/// trajectory's at the current time.
fn observe(
    observer: &mut Observer,
    plant: &mut Plant,
    motion: &DeckMotion,
    r_level: &Rotation3<f64>,
    (deck, gravity): (&crate::motion::DeckState, &nalgebra::Vector3<f64>),
    sensor: &Sensor,
    controller: &DigitalController,
) -> Observation {
    // The heading at this instant (a recorded heading changes; otherwise constant).
    let heading = motion.heading_at(plant.time_s()).0;
    let mut o = observer.observe(plant, r_level, heading);
    let f = sensor.specific_force_world(deck, gravity);
    o.specific_force_world = [f.x, f.y, f.z];
    o.ideal_rad = crate::instruments::directional_gyro::physics::sensor::tilt_above_normal_plane(
        &sensor.spin_axis_world(plant),
        &f,
    );
    // With bias, noise or resolution the law's input differs from the sensor: show the former.
    o.sensor_rad = if controller.alters_reading() {
        controller.last_reading_rad
    } else {
        match sensor.kind {
            SensorKind::Ideal => o.ideal_rad,
            SensorKind::Pendulum => sensor.pendulum(plant),
        }
    };
    o.torque_n_m = controller.held.outer_n_m;
    o.inner_torque_n_m = controller.held.inner_n_m;
    o.integral_rad_s = controller.law().integral_rad_s().unwrap_or(0.0);
    o.velocity_estimate_m_s = controller.law().velocity_estimate_m_s().unwrap_or(f64::NAN);
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's positional case with its ideal sensor, set up for a short run.
    fn rig() -> Rig {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/paper-positional-phase0.toml");
        let sets = ["sim.duration_s=2".to_string(), "sim.settle_s=1".to_string()];
        let s = Scenario::load(&path, &sets).unwrap();
        let rig = set_up(&s, &RunOptions::default()).unwrap();
        assert_eq!(rig.sensor.kind, SensorKind::Ideal);
        rig
    }

    /// The reading an observation keeps is the one the sensor reads afresh at the start of the
    /// next step, bit for bit; the step takes it once, and a change of the joint positions in
    /// between (one ulp of one joint) makes it read afresh.
    #[test]
    fn the_reading_taken_ahead_is_the_reading_read_afresh() {
        let mut rig = rig();
        while !(rig.steps > 0 && rig.steps.is_multiple_of(rig.obs_every)) {
            step(&mut rig).unwrap();
        }
        let t = rig.steps as f64 * rig.dt_s;
        let (now, gravity) = rig.motion.joints_and_gravity(t);
        let fresh = rig.sensor.read(&rig.plant, &now, &gravity);
        let q = rig.plant.data.qpos().to_vec();
        let kept = rig.ahead.take(t, &q).expect("the observation kept its reading");
        assert_eq!(kept.to_bits(), fresh.to_bits());
        assert!(rig.ahead.take(t, &q).is_none(), "taken once");
        rig.ahead.keep(t, &q, kept);
        let mut moved = q.clone();
        moved[rig.plant.ids.outer_qpos] =
            f64::from_bits(moved[rig.plant.ids.outer_qpos].to_bits() + 1);
        assert!(rig.ahead.take(t, &moved).is_none(), "joint moved: read afresh");
        rig.ahead.keep(t, &q, kept);
        assert!(rig.ahead.take(t + rig.dt_s, &q).is_none(), "another time: read afresh");
    }
}
