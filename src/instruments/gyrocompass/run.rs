//! The gyro-compass's pipeline, as the directional gyro's in `experiment`: set up (the deck
//! over the rotating Earth, the plant, the closed forms) → advance (per step: deck drive,
//! damping torquer, `mj_step`; at the observation rate: the spin axis in the level frame) →
//! summarise (the swing fitted, the heading error over the window) → write (the recording,
//! the plots and the summary JSON: `gyrocompass::record`).

use crate::base::error::RigError;
use crate::base::units::{deg, rad, wrap_pi};
use crate::config::resolve::Resolved;
use crate::estimate::received::FittedMotion;
use crate::estimate::swing::{Swing, fit_swing};
use crate::instrument::options::RunOptions;
use crate::instrument::runner::{self, Plan, Runner, StepAt};
use crate::instrument::summary::Head;
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::plant::{CompassPlant, Params};
use crate::instruments::gyrocompass::record::RunWriter;
use crate::instruments::gyrocompass::rolling::{rolling_at, with_rolling};
use crate::instruments::gyrocompass::summary::{
    CompassMeasured, CompassModel, CompassSummary, LinkageMeasured, LinkageModel,
};
use crate::instruments::gyrocompass::theory::forms::{CompassAnalytic, Forms, LevelRates};
use crate::instruments::gyrocompass::torquer::Torquer;
use crate::motion::DeckMotion;
use crate::physics::deck_drive::DeckDrive;
use mujoco_rs::prelude::{MjData, MjModel};
use nalgebra::Vector3;
use std::time::Instant;

/// The band about the settle point within which the compass counts as settled (deg): the
/// settle-point accuracy type-approval asks of a marine compass, of the order of 1°.
pub const SETTLE_WITHIN_DEG: f64 = 1.0;

/// The observed series, one entry per observation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    pub t_s: Vec<f64>,
    /// Spin axis' azimuth East of true North and tilt (North end up) in the level frame (rad).
    pub azimuth_rad: Vec<f64>,
    pub tilt_rad: Vec<f64>,
    /// Indication minus true heading (rad).
    pub heading_error_rad: Vec<f64>,
    /// The twin-gyro's scissor angle and the frames' common turn (rad); empty for one rotor.
    pub scissor_rad: Vec<f64>,
    pub common_rad: Vec<f64>,
}

impl Samples {
    /// The latest observation: [t (s), azimuth, tilt, heading error (rad)].
    pub fn last(&self) -> [f64; 4] {
        let i = self.t_s.len() - 1;
        [self.t_s[i], self.azimuth_rad[i], self.tilt_rad[i], self.heading_error_rad[i]]
    }
}

impl crate::instrument::options::Samples for Samples {
    fn series(&self) -> Vec<crate::instrument::options::Series> {
        let one = |name, v: &Vec<f64>| crate::instrument::options::Series {
            name,
            columns: 1,
            values: v.clone(),
        };
        let mut out = vec![
            one("t_s", &self.t_s),
            one("azimuth_rad", &self.azimuth_rad),
            one("tilt_rad", &self.tilt_rad),
            one("heading_error_rad", &self.heading_error_rad),
        ];
        // The twin-gyro compass's linkage, observed with the rest (empty for one rotor).
        if !self.scissor_rad.is_empty() {
            out.push(one("scissor_rad", &self.scissor_rad));
            out.push(one("common_rad", &self.common_rad));
        }
        out
    }

    /// The heading error and the spin axis' tilt (deg).
    fn trace(&self) -> [Vec<(f64, f64)>; 2] {
        let series = |v: &[f64]| -> Vec<(f64, f64)> {
            self.t_s.iter().zip(v).map(|(&t, &x)| (t, deg(x))).collect()
        };
        [series(&self.heading_error_rad), series(&self.tilt_rad)]
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A finished compass run.
#[derive(Debug, Clone)]
pub struct CompassRun {
    pub summary: CompassSummary,
    pub samples: Samples,
}

/// Runs a gyro-compass scenario, resolved (`inputs`), with its `[compass]` keys, as `out` says
/// (its outputs, provenance and watch; the compass takes no law of the caller's, which its
/// `Instrument::run` refuses before).
pub fn run(inputs: &Resolved, c: &Compass, out: &RunOptions) -> Result<CompassRun, RigError> {
    let wall = Instant::now();
    if let Some(dir) = &out.out_dir {
        let hash = &inputs.written.hash;
        let overwrite = out.invocation.overwrite;
        crate::output::provenance::check_overwrite(dir, &inputs.name, hash, overwrite)?;
        crate::output::files::prepare_dir(dir)?;
    }
    crate::physics::messages::take();
    let motion = DeckMotion::new(&inputs.deck, &inputs.vehicle, inputs.span.duration_s);
    let mut plant = CompassPlant::new(&inputs.plant, c)?;
    let plan = Plan::new(inputs.span.duration_s, plant.timestep_s, inputs.outputs.record_hz);
    let mut runner = Runner::new(motion, plan, out)?;
    let motion = &runner.motion;
    let start = (rad(c.initial_azimuth_deg), rad(c.initial_tilt_deg));
    plant.reset(motion, start);
    if let Some(e) = c.initial_scissor_deg {
        plant.set_scissor(rad(e));
    }
    let torquer = crate::instruments::gyrocompass::torquer::of(
        c,
        &plant,
        inputs.plant.offset_m,
        out.law.as_ref(),
    )?;
    let mut smp = Samples::default();
    observe(&plant, motion, 0.0, &mut smp);
    let sinks = (out.out_dir.as_deref().filter(|_| out.record), out.live.as_ref());
    let mut writer = RunWriter::open(inputs, &plant, sinks, &level_rates(inputs, motion, 0.0))?;
    let params = plant.params;
    writer.observe(&plant, motion, smp.last(), settle_point_deg(inputs, &params, motion, 0.0))?;
    let mut stages = Stages { inputs, plant, torquer, smp, writer };
    runner.run(&mut stages, out.progress)?;
    let Stages { plant, smp, writer, torquer, .. } = stages;
    let stages_law = torquer.outside();
    let motion = &runner.motion;
    let mut summary =
        summarise((inputs, c), &plant, motion, &smp, runner.feed_name(), runner.warnings.clone());
    let h = &mut summary.head;
    runner.fill(h);
    if let Some(d) = stages_law.as_ref() {
        d.conclude(h);
    }
    h.true_speed_m_s = true_speed_m_s(inputs, motion, h.sim_time_s);
    h.provenance.origin = out.invocation.origin.clone();
    h.provenance.overrides = out.invocation.overrides.clone();
    h.wall_time_s = wall.elapsed().as_secs_f64();
    let series = [&smp.t_s[..], &smp.azimuth_rad, &smp.tilt_rad, &smp.heading_error_rad];
    let plots_dir = out.out_dir.as_deref().filter(|_| out.plots);
    writer.finish(inputs, series, &mut summary, plots_dir)?;
    summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(dir) = &out.out_dir {
        let json = crate::instrument::summary::InstrumentSummary::json(&summary, true);
        crate::output::files::write_atomic(
            &dir.join(format!("{}.json", inputs.name)),
            json.as_bytes(),
        )?;
    }
    Ok(CompassRun { summary, samples: smp })
}

/// The compass's stages on the shared runner: its plant, its torquer (the law: the pendulous
/// design's damping or the electric design's level-fed torquers), the samples and the writer.
struct Stages<'a> {
    inputs: &'a Resolved,
    plant: CompassPlant,
    torquer: Torquer,
    smp: Samples,
    writer: RunWriter,
}

impl runner::Stages for Stages<'_> {
    fn mujoco(&mut self) -> (&mut MjData<Box<MjModel>>, &DeckDrive) {
        (&mut self.plant.data, &self.plant.deck)
    }

    /// The torquer (gyrocompass::torquer): from the spin axis' tilt now (the level frame of the
    /// same instant as the state: the frame turns at ω_N, so a half-step apart would lean the
    /// tilt by ω_N·dt/2; its vertical now from the mid-step frame's, turned back by its rate
    /// over half a step, `Up(t) = Up(t + h) − h·ω × Up(t + h)`, exact to O((ω·h)²) ~ 1e-14),
    /// held over the step.
    fn control(&mut self, _: &DeckMotion, at: &StepAt) {
        let up_mid = at.level.r_level * Vector3::z();
        let up = up_mid - at.level.omega_rad_s.cross(&up_mid) * (0.5 * at.dt_s);
        let r_sphere = self.plant.sphere_rotation();
        let axis = r_sphere.column(1).into_owned();
        let tau = self.torquer.torque(at.t_s, &axis, &up, at.dt_s, (at.mid, at.gravity));
        self.plant.set_sphere_torque(&r_sphere, &tau, at.dt_s);
    }

    fn law_stopped(&self) -> bool {
        self.torquer.outside().is_some_and(|d| d.stopped())
    }

    fn observe(&mut self, motion: &DeckMotion, t_s: f64) -> Result<(), RigError> {
        self.plant.wrap_spin();
        observe(&self.plant, motion, t_s, &mut self.smp);
        let settle = settle_point_deg(self.inputs, &self.plant.params, motion, t_s);
        self.writer.observe(&self.plant, motion, self.smp.last(), settle)
    }
}

/// One observation: the spin axis in the level frame at `t`, and the heading error.
fn observe(plant: &CompassPlant, motion: &DeckMotion, t: f64, smp: &mut Samples) {
    let h = motion.level(t).r_level.inverse() * plant.spin_axis_world();
    let azimuth = h.x.atan2(h.y);
    smp.t_s.push(t);
    smp.azimuth_rad.push(azimuth);
    smp.tilt_rad.push(h.z.clamp(-1.0, 1.0).asin());
    // The card is fixed to the sphere, its North on the spin axis: the bow reads ψ − α.
    smp.heading_error_rad.push(wrap_pi(-azimuth));
    if let Some((scissor, common)) = plant.linkage_rad() {
        smp.scissor_rad.push(scissor);
        smp.common_rad.push(common);
    }
}

/// The level frame's rates and North specific force at `t` from the run's resolved motion.
pub fn level_rates(s: &Resolved, motion: &DeckMotion, t: f64) -> LevelRates {
    let lat = motion.latitude_rad(t).unwrap_or(rad(s.vehicle.latitude_deg));
    let level = motion.level(t);
    let f = level.r_level.inverse() * (level.acceleration_m_s2 - level.gravity_m_s2);
    LevelRates::moving(lat, north_east_velocity_m_s(motion, t), (f.y, f.x))
}

/// The vehicle's North and East velocity over the ground at `t` (m/s): the prescribed speed
/// along the heading, or the received velocity of a motion from outside.
fn north_east_velocity_m_s(motion: &DeckMotion, t: f64) -> (f64, f64) {
    if let Some(r) = &motion.received {
        return r.at(t).map_or((0.0, 0.0), |m| (m.north.1, m.east.1));
    }
    let (_, speed, _) = motion.speed.eval(t);
    let (se, ce) = motion.heading_at(t).0.sin_cos();
    (speed * ce, speed * se)
}

/// The vehicle's speed over the ground at the run's end `end_s` (m/s), the summary's
/// `true_speed_m_s`: the scenario's speed profile, or the received velocity.
fn true_speed_m_s(s: &Resolved, motion: &DeckMotion, end_s: f64) -> f64 {
    match &motion.received {
        None => s.vehicle.speed_profile().eval(end_s).1,
        Some(_) => {
            let (n, e) = north_east_velocity_m_s(motion, end_s);
            n.hypot(e)
        }
    }
}

/// The series the swing is fitted to on a moving deck: running means over the deck's period
/// (the samples in each span of `period_s`, at their mean time). The spin axis follows the
/// sea's accelerations at their own frequencies (the gyro's precession under the pivot's
/// fore-and-aft acceleration, 0.05° at 0.22 m/s²), which would otherwise make the crossings
/// that start the fit; an 84-minute swing loses 4e-6 of its amplitude to an 8-s mean.
fn sea_averaged(t: &[f64], y: &[f64], period_s: f64) -> (Vec<f64>, Vec<f64>) {
    let dt = if t.len() > 1 { (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64 } else { 0.0 };
    let n = if dt > 0.0 { ((period_s / dt).round() as usize).max(1) } else { 1 };
    if n <= 1 || n >= t.len() {
        return (t.to_vec(), y.to_vec());
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    (t.windows(n).map(mean).collect(), y.windows(n).map(mean).collect())
}

/// The observation times of a run of `s` with timestep `dt_s` (s): the first at 0, then every
/// `round(1/(record_hz·dt))` steps, and the last step, as [`run`] samples them.
pub fn sample_times(s: &Resolved, dt_s: f64) -> Vec<f64> {
    let n_steps = (s.span.duration_s / dt_s).round() as u64;
    let every = ((1.0 / (s.outputs.record_hz * dt_s)).round() as u64).max(1);
    let mut steps: Vec<u64> = (0..).map(|i| i * every).take_while(|&k| k < n_steps).collect();
    steps.push(n_steps);
    steps.into_iter().map(|k| k as f64 * dt_s).collect()
}

/// The estimation window [sim.settle_s, end] as a finished run samples it (its first and last
/// sample times), so that the closed forms can be had without running ([`closed_forms`]);
/// `None` when no sample is in it.
pub fn planned_window(s: &Resolved, dt_s: f64) -> Option<[f64; 2]> {
    let t = sample_times(s, dt_s);
    let first = t.iter().copied().find(|&x| x >= s.span.settle_s)?;
    Some([first, *t.last()?])
}

/// The compass's measured fields from its observed series: the swing fitted over the whole
/// series, the heading error's and tilt's means over [settle_s, end], the settling time to
/// [`SETTLE_WITHIN_DEG`]; with the window's first and last sample times. On a moving deck
/// (`sea_period_s`, the deck motion's common period) the swing is fitted to the sea-averaged
/// azimuth (`sea_averaged`). `model` is the compass as simulated.
pub fn measure(
    smp: &Samples,
    (settle_s, sea_period_s): (f64, Option<f64>),
    model: CompassModel,
) -> (CompassMeasured, Option<[f64; 2]>) {
    let window: Vec<usize> = (0..smp.t_s.len()).filter(|&i| smp.t_s[i] >= settle_s).collect();
    let mean = |v: &[f64]| {
        (!window.is_empty())
            .then(|| window.iter().map(|&i| v[i]).sum::<f64>() / window.len() as f64)
    };
    let swing: Option<Swing> = match sea_period_s {
        None => fit_swing(&smp.t_s, &smp.azimuth_rad),
        Some(period) => {
            let (t, a) = sea_averaged(&smp.t_s, &smp.azimuth_rad, period);
            fit_swing(&t, &a)
        }
    };
    let within = rad(SETTLE_WITHIN_DEG);
    let settled_at = swing.filter(|f| f.decay_per_s > 0.0).and_then(|f| {
        let last_off =
            (0..smp.t_s.len()).rev().find(|&i| (smp.azimuth_rad[i] - f.settle).abs() > within);
        match last_off {
            None => Some(0.0),
            Some(i) if i + 1 < smp.t_s.len() => Some(smp.t_s[i]),
            Some(_) => None,
        }
    });
    let measured = CompassMeasured {
        heading_error_deg: mean(&smp.heading_error_rad).map(deg),
        settle_heading_error_deg: swing.map(|f| deg(-f.settle)),
        period_s: swing.map(|f| f.period_s()),
        damping_ratio: swing.map(|f| f.damping_ratio()),
        swing_ratio: swing.map(|f| (-std::f64::consts::PI * f.decay_per_s / f.freq_rad_s).exp()),
        settling_time_s: settled_at,
        settle_within_deg: SETTLE_WITHIN_DEG,
        settle_tilt_deg: mean(&smp.tilt_rad).map(deg),
        linkage: None,
        swing_fit_rms_deg: swing.map(|f| deg(f.rms)),
        compass_model: model,
        manoeuvre: None,
    };
    let window_s = window.first().zip(window.last()).map(|(&a, &b)| [smp.t_s[a], smp.t_s[b]]);
    (measured, window_s)
}

/// The twin-gyro's linkage from the observed scissor angle: its window mean over
/// [settle_s, end], and when the run released it (`released`) its own mode fitted to the
/// whole series; `None` for one rotor.
fn measure_linkage(smp: &Samples, settle_s: f64, released: bool) -> Option<LinkageMeasured> {
    if smp.scissor_rad.is_empty() || smp.scissor_rad.len() != smp.t_s.len() {
        return None;
    }
    let window: Vec<f64> = (0..smp.t_s.len())
        .filter(|&i| smp.t_s[i] >= settle_s)
        .map(|i| smp.scissor_rad[i])
        .collect();
    let mean = (!window.is_empty()).then(|| deg(window.iter().sum::<f64>() / window.len() as f64));
    let mode = released.then(|| fit_swing(&smp.t_s, &smp.scissor_rad)).flatten();
    Some(LinkageMeasured {
        scissor_deg: mean,
        common_max_deg: deg(smp.common_rad.iter().fold(0.0, |m: f64, c| m.max(c.abs()))),
        period_s: mode.map(|f| f.period_s()),
        damping_ratio: mode.map(|f| f.damping_ratio()),
    })
}

/// The compass as simulated, for its summary.
pub fn model_summary(p: &crate::instruments::gyrocompass::plant::Params) -> CompassModel {
    CompassModel {
        h_n_m_s: p.design.h_n_m_s,
        pendulous_moment_n_m: p.design.pendulous_n_m,
        damping_torque_n_m_per_rad: p.design.damping_n_m_rad,
        pendulum_length_m: p.pendulum_length_m,
        nutation_rad_s: p.nutation_rad_s,
        roll_pendulum_rad_s: p.roll_pendulum_rad_s,
        design: match (p.design.level_filter_s, &p.linkage) {
            (Some(_), _) => "electric",
            (None, Some(_)) => "twin-gyro",
            (None, None) => "pendulous",
        },
        level_filter_s: p.design.level_filter_s,
        linkage: p.linkage.map(|l| LinkageModel {
            rotor_h_n_m_s: l.rotor_h_n_m_s,
            half_angle_deg: deg(l.half_angle_rad),
            scissor_inertia_kg_m2: l.scissor_inertia_kg_m2,
            stiffness_n_m_rad: l.stiffness_n_m_rad,
            damping_n_m_s_rad: l.damping_n_m_s_rad,
        }),
    }
}

/// The closed forms of the settle point at `t`: the level frame's rates then and the rolling
/// error of the deck's harmonics ([`with_rolling`]).
fn forms_at(s: &Resolved, p: &Params, motion: &DeckMotion, t: f64) -> (Option<f64>, Forms) {
    let rates = level_rates(s, motion, t);
    let rolling = rolling_at(s, p, motion, (t, &rates));
    with_rolling(rolling, &p.design, (Forms::new(&p.design, &rates), &rates))
}

/// The settle point's heading error (deg): speed, damping and apparent-vertical errors and the
/// rolling error (none where it has no closed form).
fn heading_error_deg(forms: &Forms, rolling_rad: Option<f64>) -> f64 {
    forms.heading_error_deg() + rolling_rad.map(deg).unwrap_or(0.0)
}

/// The closed-form settle point at `t` (deg): the heading error and the tilt, as the summary's
/// `analytic` gives them at the window's middle ([`closed_forms`]); what the recording and the
/// plots draw beside the measured ones.
pub fn settle_point_deg(s: &Resolved, p: &Params, motion: &DeckMotion, t: f64) -> (f64, f64) {
    if motion.received.is_some() {
        // The received motion's forms are known only at the end (`forms_from`).
        return (f64::NAN, f64::NAN);
    }
    let (rolling_rad, forms) = forms_at(s, p, motion, t);
    (heading_error_deg(&forms, rolling_rad), deg(forms.settle_tilt_rad))
}

/// The closed forms of a run of `s` on the compass `p` as simulated, at the middle of its
/// estimation window `window_s` (the settling time from the release `compass.initial_*` with
/// the level frame's rates at t = 0).
pub fn closed_forms(
    (s, c): (&Resolved, &Compass),
    p: &crate::instruments::gyrocompass::plant::Params,
    motion: &DeckMotion,
    window_s: Option<[f64; 2]>,
) -> CompassAnalytic {
    let t_mid = window_s.map_or(0.0, |[a, b]| 0.5 * (a + b));
    let (rolling_rad, forms) = forms_at(s, p, motion, t_mid);
    let rolling_deg = rolling_rad.map(deg);
    let start = (rad(c.initial_azimuth_deg), rad(c.initial_tilt_deg));
    CompassAnalytic {
        heading_error_deg: heading_error_deg(&forms, rolling_rad),
        rolling_error_deg: rolling_deg,
        speed_error_deg: deg(forms.speed_error_rad),
        damping_error_deg: deg(forms.damping_error_rad),
        vertical_error_deg: deg(forms.vertical_error_rad),
        period_s: 2.0 * std::f64::consts::PI / forms.damped_rad_s,
        undamped_period_s: 2.0 * std::f64::consts::PI / forms.omega0_rad_s,
        damping_ratio: forms.damping_ratio,
        swing_ratio: forms.swing_ratio(),
        // The electric design's filter adds a third mode the two-mode envelope leaves out.
        settling_time_s: p
            .design
            .level_filter_s
            .is_none()
            .then(|| {
                forms.settling_time_s(
                    &p.design,
                    &level_rates(s, motion, 0.0),
                    start,
                    rad(SETTLE_WITHIN_DEG),
                )
            })
            .flatten(),
        settle_tilt_deg: deg(forms.settle_tilt_rad),
        manoeuvre: crate::instruments::gyrocompass::manoeuvre::forms(
            (&s.vehicle, s.span.duration_s),
            &p.design,
            motion,
            &|t| level_rates(s, motion, t),
        ),
        linkage: p
            .linkage
            .map(|l| l.forms(&p.roll_axis(), level_rates(s, motion, t_mid).north_rad_s)),
    }
}

/// What a run's closed forms are computed from.
enum FormsFrom {
    /// The scenario's own prescribed motion.
    Prescribed,
    /// A motion from outside: its harmonic content fitted over the estimation window (on a
    /// steady heading with the vehicle at rest, `crate::estimate::received::fit`), prescribed.
    Fitted(Box<Resolved>, FittedMotion),
    /// A motion from outside on a still deck (no pitch, roll or heave received): the received
    /// track itself, whose velocity and latitude give the level frame's rates.
    StillDeck(Box<Resolved>),
    /// A motion from outside that is neither: why there are none.
    Unknown(String),
}

/// What the closed forms of a run of `s` along `motion`, observed at `t_s`, come from.
fn forms_from(s: &Resolved, motion: &DeckMotion, t_s: &[f64]) -> FormsFrom {
    let Some(r) = motion.received.as_ref() else { return FormsFrom::Prescribed };
    let end_s = t_s.last().copied().unwrap_or(0.0);
    let still = r.samples().iter().all(|m| {
        m.values[..8].iter().enumerate().all(|(k, &v)| {
            // pitch, roll (values and rates), heave and its rate: the deck's own motion.
            (k == 4 || k == 5) || v == 0.0
        })
    });
    let mut cleared = s.clone();
    cleared.deck.harmonics.clear();
    cleared.deck.recorded = None;
    if still {
        return FormsFrom::StillDeck(Box::new(cleared));
    }
    match crate::estimate::received::fit(r, t_s, s.span.settle_s, end_s) {
        Ok(f) => FormsFrom::Fitted(Box::new(f.as_prescribed(s)), f),
        Err(why) => FormsFrom::Unknown(why),
    }
}

/// The closed forms where none hold: every number NaN (null, "—"), with no optional part.
fn no_closed_forms() -> CompassAnalytic {
    CompassAnalytic {
        heading_error_deg: f64::NAN,
        rolling_error_deg: None,
        speed_error_deg: f64::NAN,
        damping_error_deg: f64::NAN,
        vertical_error_deg: f64::NAN,
        period_s: f64::NAN,
        undamped_period_s: f64::NAN,
        damping_ratio: f64::NAN,
        swing_ratio: f64::NAN,
        settling_time_s: None,
        settle_tilt_deg: f64::NAN,
        manoeuvre: None,
        linkage: None,
    }
}

/// The summary: the swing fitted over the whole run, the heading error over the window
/// [sim.settle_s, end], and the closed forms at the window's middle (from the motion
/// received, for a motion from outside: [`forms_from`]); `feed` names who fed it.
fn summarise(
    (s, c): (&Resolved, &Compass),
    plant: &CompassPlant,
    motion: &DeckMotion,
    smp: &Samples,
    feed: Option<String>,
    warnings: Vec<String>,
) -> CompassSummary {
    let p = &plant.params;
    let from = forms_from(s, motion, &smp.t_s);
    let fitted_motion;
    let (fs, fm): (&Resolved, &DeckMotion) = match &from {
        FormsFrom::Fitted(r, _) => {
            fitted_motion = DeckMotion::of(r);
            (r, &fitted_motion)
        }
        FormsFrom::StillDeck(r) => (r, motion),
        _ => (s, motion),
    };
    let sea_period_s = fm.period_s();
    let (mut measured, window_s) = measure(smp, (s.span.settle_s, sea_period_s), model_summary(p));
    measured.linkage = measure_linkage(smp, s.span.settle_s, c.initial_scissor_deg.is_some());
    let analytic = match &from {
        FormsFrom::Unknown(_) => no_closed_forms(),
        _ => closed_forms((fs, c), p, fm, window_s),
    };
    let (mut measured, mut warnings) = (measured, warnings);
    let after = crate::instruments::gyrocompass::manoeuvre::summarise(
        (&s.vehicle, s.span.duration_s),
        &p.design,
        &|t| level_rates(fs, fm, t),
        (&smp.t_s, &smp.heading_error_rad),
    );
    measured.manoeuvre = after.measured;
    warnings.extend(after.warnings);
    warnings.extend(crate::instruments::gyrocompass::quality::warnings(
        &crate::instruments::gyrocompass::quality::Inputs {
            window_s,
            period_s: analytic.period_s,
            settling_time_s: analytic.settling_time_s,
            within_deg: SETTLE_WITHIN_DEG,
            decay_per_s: {
                let w_d = 2.0 * std::f64::consts::PI / analytic.period_s;
                let z = analytic.damping_ratio;
                z * w_d / (1.0 - z * z).sqrt()
            },
            manoeuvre: s
                .vehicle
                .profile
                .iter()
                .any(|seg| seg.accel_m_s2 != 0.0 || seg.turn_rate_deg_s != 0.0),
        },
    ));
    let mut summary = compass_summary(s, plant, window_s, measured, analytic, warnings);
    if let (Some(r), Some(window)) = (motion.received.as_ref(), window_s) {
        let fitted = match from {
            FormsFrom::Fitted(_, f) => Ok(f),
            FormsFrom::StillDeck(_) => {
                Ok(FittedMotion { components: Vec::new(), heading_deg: f64::NAN })
            }
            FormsFrom::Unknown(why) => Err(why),
            FormsFrom::Prescribed => unreachable!("a received motion is not prescribed"),
        };
        let mut report = crate::estimate::received::report(r, feed, &fitted, window);
        if matches!(fitted, Ok(ref f) if f.components.is_empty()) {
            // The still deck's forms come from the received track, not from a fit.
            report["closed_forms_from"] = serde_json::json!({
                "received_track": "a still deck: the level frame's rates from the received velocity and latitude",
            });
        }
        summary.head.motion_inputs = Some(report);
    }
    summary
}

/// The compass run's summary: the head (the window, warnings, provenance; the time, steps,
/// deck tracking, speed and how it ended are set by [`run`]) and the compass's own fields and closed forms.
fn compass_summary(
    s: &Resolved,
    plant: &CompassPlant,
    window_s: Option<[f64; 2]>,
    measured: CompassMeasured,
    analytic: CompassAnalytic,
    warnings: Vec<String>,
) -> CompassSummary {
    let head = Head {
        scenario: s.name.clone(),
        instrument: crate::instruments::gyrocompass::config::NAME.into(),
        timestep_s: plant.timestep_s,
        estimation_window_s: window_s,
        warnings,
        provenance: crate::output::provenance::provenance(&s.written),
        ..Head::default()
    };
    CompassSummary { head, measured, analytic }
}
