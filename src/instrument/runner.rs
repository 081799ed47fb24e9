//! The deck-drive runner an instrument's pipeline steps its plant with: the stepping loop over
//! the sampling plan ([`Plan`]), the exact deck drive (`crate::physics::deck_drive`) from the
//! prescribed motion or from a motion fed from outside (`crate::motion::feed`), gravity from
//! the level frame, the health check, the deck's tracking error, the caller's watch
//! (interrupt, `RunOptions::monitor`) and the progress bar. It knows no instrument: each one
//! hands it its own stages ([`Stages`]: the plant's MuJoCo data, what it does before each step
//! — sensor, law, torquers — and what it observes at the observation rate).
//!
//! Per step [t, t + dt]: (a motion from outside asked for its next sample, when the feed is
//! asked at each step) → the deck's desired state, the level frame and gravity at mid-step
//! t + dt/2 → gravity
//! set and the deck driven → the instrument's [`Stages::control`] → `mj_step`. After a step at
//! the observation rate (every `Plan::obs_every` steps, and the last): the health check, the
//! instrument's [`Stages::observe`], the deck's tracking error, the interrupt and the
//! caller's watch.

use crate::base::clock::{Clock, LoopTime};
use crate::base::error::RigError;
use crate::base::monitor::Monitor;
use crate::instrument::options::RunOptions;
use crate::instrument::summary::Head;
use crate::motion::feed::MotionFeed;
use crate::motion::{DeckMotion, DeckState, Level, N_DECK, YAW};
use crate::physics::deck_drive::DeckDrive;
use mujoco_rs::prelude::{MjData, MjModel};
use nalgebra::Vector3;
use std::sync::Arc;

/// When a run steps and observes: `n_steps` steps of `dt_s`, an observation every
/// `obs_every` steps (the observation rate `sim.record_hz`) and after the last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// The timestep (s).
    pub dt_s: f64,
    /// Steps in the run.
    pub n_steps: u64,
    /// Steps between observations.
    pub obs_every: u64,
}

impl Plan {
    /// The plan of a run of `duration_s` with timestep `dt_s`, observed at `record_hz`.
    pub fn new(duration_s: f64, dt_s: f64, record_hz: f64) -> Plan {
        Plan {
            dt_s,
            n_steps: (duration_s / dt_s).round() as u64,
            obs_every: ((1.0 / (record_hz * dt_s)).round() as u64).max(1),
        }
    }
}

/// The coming step as the instrument's [`Stages::control`] sees it: its start `t_s`, its
/// length `dt_s`, the deck's desired state `mid`, the level frame and MuJoCo's gravity at its
/// middle (one evaluation of the trajectory per step, shared by the deck drive and the law).
pub struct StepAt<'a> {
    /// The step's start (s).
    pub t_s: f64,
    /// Its length (s).
    pub dt_s: f64,
    /// The deck's desired state at its middle.
    pub mid: &'a DeckState,
    /// The level frame at its middle.
    pub level: &'a Level,
    /// MuJoCo's gravity over it (m/s², world): the level frame's.
    pub gravity: &'a Vector3<f64>,
}

/// What an instrument hands the runner: its plant and its own stages.
pub trait Stages {
    /// The plant's MuJoCo data and its deck chain.
    fn mujoco(&mut self) -> (&mut MjData<Box<MjModel>>, &DeckDrive);
    /// Before the step: the instrument's sensor, law and torquers for the step `at`, written
    /// into the plant's controls (the deck's own are the runner's). The law is the
    /// instrument's to choose: built in, or handed in by the caller.
    fn control(&mut self, motion: &DeckMotion, at: &StepAt);
    /// The step itself: `mj_step` on the plant's data by default; an instrument whose control
    /// took MuJoCo's position stage of this state ahead (`crate::physics::positions_ahead`)
    /// steps through it, so that the stage is not computed twice.
    fn step(&mut self) {
        self.mujoco().0.step();
    }
    /// The instrument's own bound on its state (a gimbal on its stop), checked with the health
    /// at each observation: why it is passed. None by default.
    fn out_of_bounds(&self) -> Option<String> {
        None
    }
    /// Whether a law of the caller's ended the run at the step just taken (its client went
    /// away or asked to stop): the step is observed and the run ends; the instrument reports
    /// why (`crate::instrument::controller::Driven::conclude`). Never, by default.
    fn law_stopped(&self) -> bool {
        false
    }
    /// After a step at the observation rate, on a healthy state at `t_s`: the observation kept
    /// (and recorded).
    fn observe(&mut self, motion: &DeckMotion, t_s: f64) -> Result<(), RigError>;
}

/// Why a run ended before its last step.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// A non-finite state or MuJoCo's bad-acceleration warning, at `t` (s).
    Diverged(f64, String),
    /// SIGINT/SIGTERM, or the caller's watch asked (partial results kept).
    Interrupted,
    /// The motion from outside could not go on (its feed went away or sent bad values), at
    /// `t` (s): ended before a step it did not answer for.
    Fed(f64, String),
    /// The law of the caller's ended the run ([`Stages::law_stopped`]); the instrument's
    /// summary says why.
    Law,
}

/// A run of the plant along the deck's motion: the motion (with what was received from
/// outside), how far it got and how it ended.
pub struct Runner {
    /// The deck's motion: prescribed, or received from outside so far.
    pub motion: DeckMotion,
    /// When it steps and observes.
    pub plan: Plan,
    /// Steps taken.
    pub steps: u64,
    /// Largest |desired − actual| deck hinge angle (rad) and slide position (m) at observations.
    pub track_rad: f64,
    /// See `track_rad`.
    pub track_m: f64,
    /// Why it ended early, if it did.
    pub stop: Option<Stop>,
    /// Warnings raised during the run (the watch's stop, MuJoCo's own), oldest first.
    pub warnings: Vec<String>,
    feed: Option<Box<dyn MotionFeed>>,
    feed_each_step: bool,
    monitor: Option<Arc<Monitor>>,
    loop_time: Option<Arc<LoopTime>>,
}

impl Runner {
    /// A run along `motion` as planned: the feed of a motion from outside taken from `out`
    /// (`crate::motion::feed::take`, its first sample received; asked at each step unless its
    /// caller says when, [`Runner::motion_point`]) and the caller's watch.
    pub fn new(mut motion: DeckMotion, plan: Plan, out: &RunOptions) -> Result<Runner, RigError> {
        let feed = crate::motion::feed::take(&mut motion, out.motion.as_ref(), plan.dt_s)?;
        Ok(Runner {
            motion,
            plan,
            steps: 0,
            track_rad: 0.0,
            track_m: 0.0,
            stop: None,
            warnings: Vec::new(),
            feed,
            feed_each_step: out.motion.as_ref().is_some_and(|m| m.each_control_instant),
            monitor: out.monitor.clone(),
            loop_time: out.loop_time.clone(),
        })
    }

    /// Simulated time now (s): steps × timestep (MuJoCo's accumulated time carries rounding).
    pub fn t_s(&self) -> f64 {
        self.steps as f64 * self.plan.dt_s
    }

    /// Whether the run is over: its last step taken, or stopped.
    pub fn over(&self) -> bool {
        self.stop.is_some() || self.steps >= self.plan.n_steps
    }

    /// Steps to the end or the stop, with a progress bar on stderr when `progress`; MuJoCo's
    /// warnings into [`Runner::warnings`] at the end; the loop's time into the caller's
    /// [`LoopTime`], when it handed one in.
    pub fn run(&mut self, stages: &mut dyn Stages, progress: bool) -> Result<(), RigError> {
        let duration_s = self.plan.n_steps as f64 * self.plan.dt_s;
        let bar = crate::output::progress::progress_bar(
            duration_s.ceil() as u64,
            "s simulated",
            progress,
        );
        let (clock, steps0) = (Clock::start(), self.steps);
        while !self.over() {
            if self.step(stages)?
                && let Some(b) = &bar
            {
                b.set_position(self.t_s() as u64);
            }
        }
        if let Some(lt) = &self.loop_time {
            lt.record(&clock, self.steps - steps0, self.plan.dt_s);
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        self.warnings.extend(crate::physics::messages::take());
        Ok(())
    }

    /// One step (see the module's order); `Ok(true)` when it ended with an observation.
    /// Nothing once the run is over.
    #[inline]
    pub fn step(&mut self, stages: &mut dyn Stages) -> Result<bool, RigError> {
        if self.over() {
            return Ok(false);
        }
        let dt = self.plan.dt_s;
        let t = self.t_s();
        if self.feed_each_step
            && let Err(why) = self.motion_point(t, t + dt)
        {
            self.stop = Some(Stop::Fed(t, why));
            let observed_now = self.steps.is_multiple_of(self.plan.obs_every);
            return if observed_now { Ok(false) } else { self.observation(stages) };
        }
        let (mid, level) = self.motion.joints_and_level(t + 0.5 * dt);
        let gravity = &level.gravity_m_s2;
        {
            let (data, deck) = stages.mujoco();
            data.model_opt_mut().gravity = [gravity.x, gravity.y, gravity.z];
            deck.drive(data, &mid, 0.5 * dt);
        }
        let at = StepAt { t_s: t, dt_s: dt, mid: &mid, level: &level, gravity };
        stages.control(&self.motion, &at);
        stages.step();
        self.steps += 1;
        if !self.steps.is_multiple_of(self.plan.obs_every)
            && self.steps != self.plan.n_steps
            && !stages.law_stopped()
        {
            return Ok(false);
        }
        self.observation(stages)
    }

    /// A communication point of the motion from outside at `t_now_s`, the next at `t_next_s`
    /// (`crate::motion::feed::point`): the feed's sample joins the received motion that drives
    /// the deck over [t_now, t_next]. The runner calls it at each step when its feed is asked
    /// at each control instant; a caller that says when (an FMU, at each `fmi2DoStep`) calls
    /// it itself. Nothing for a prescribed motion.
    pub fn motion_point(&mut self, t_now_s: f64, t_next_s: f64) -> Result<(), String> {
        match self.feed.as_mut() {
            None => Ok(()),
            Some(feed) => {
                crate::motion::feed::point(feed.as_mut(), &mut self.motion, t_now_s, t_next_s)
            }
        }
    }

    /// Who fed the motion from outside, for the summary; `None` for a prescribed motion.
    pub fn feed_name(&self) -> Option<String> {
        self.feed.as_ref().map(|f| f.name())
    }

    /// At the observation rate: the health check, the instrument's observation, the deck's
    /// tracking error, the interrupt and the caller's watch (its stop and progress).
    fn observation(&mut self, stages: &mut dyn Stages) -> Result<bool, RigError> {
        let t_now = self.t_s();
        if !crate::physics::stages::healthy(stages.mujoco().0) {
            let why = "non-finite state or MuJoCo bad-acceleration warning";
            self.stop = Some(Stop::Diverged(t_now, why.into()));
            return Ok(false);
        }
        if let Some(why) = stages.out_of_bounds() {
            self.stop = Some(Stop::Diverged(t_now, why));
            return Ok(false);
        }
        stages.observe(&self.motion, t_now)?;
        let want = self.motion.joints(t_now).q;
        let got = {
            let (data, deck) = stages.mujoco();
            deck.q(data)
        };
        for k in 0..N_DECK {
            let e = (want[k] - got[k]).abs();
            if k < YAW {
                self.track_m = self.track_m.max(e)
            } else {
                self.track_rad = self.track_rad.max(e)
            }
        }
        if self.stop.is_some() {
            // Observed where the feed stopped it.
        } else if stages.law_stopped() {
            self.stop = Some(Stop::Law);
        } else if crate::base::interrupt::requested().is_some() {
            self.stop = Some(Stop::Interrupted);
        } else if let Some(why) = self.monitor.as_ref().and_then(|m| m.stop_reason()) {
            self.warnings.push(format!("stopped at t = {t_now:.3} s: {why}"));
            self.stop = Some(Stop::Interrupted);
        } else if let Some(m) = &self.monitor {
            m.set_progress(t_now as u64);
        }
        Ok(true)
    }

    /// The head's fields the run decides: time reached, steps, timestep, the deck's tracking
    /// error and how the run ended (diverged, interrupted, stopped by its motion's feed).
    pub fn fill(&self, head: &mut Head) {
        head.sim_time_s = self.t_s();
        head.steps = self.steps;
        head.timestep_s = self.plan.dt_s;
        head.deck_tracking_error_rad = self.track_rad;
        head.deck_tracking_error_m = self.track_m;
        (head.diverged, head.diverged_at_s, head.divergence_reason) = match &self.stop {
            Some(Stop::Diverged(t, why)) => (true, Some(*t), Some(why.clone())),
            _ => (false, None, None),
        };
        head.interrupted = self.stop == Some(Stop::Interrupted);
        head.stopped_by_controller = match &self.stop {
            Some(Stop::Fed(t, why)) => {
                Some(format!("at t = {t:.6} s: the motion from outside: {why}"))
            }
            _ => None,
        };
    }
}
