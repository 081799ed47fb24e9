//! The vertical gyro's pipeline: set up (the deck over the Earth, the plant with its erection
//! system checked, the closed forms) → advance (per step: gravity and the deck drive at the
//! step's middle, the erection sensor and law, the torquers, `mj_step`; at the observation
//! rate: the gimbal angles against the deck's true pitch and roll, the spin axis' lean) →
//! summarise (`summary::measure`, beside the closed forms) → write (the recording, the summary
//! JSON).

use crate::base::error::RigError;
use crate::base::units::rad;
use crate::config::resolve::Resolved;
use crate::instrument::options::RunOptions;
use crate::instrument::runner::{self, Plan, Runner, StepAt};
use crate::instrument::summary::Head;
use crate::instruments::vertical_gyro::controller::Erector;
use crate::instruments::vertical_gyro::erection::Erection;
use crate::instruments::vertical_gyro::forms::{Analytic, Forms, Inputs, forms};
use crate::instruments::vertical_gyro::keys::Vertical;
use crate::instruments::vertical_gyro::plant::{Settings, VgPlant};
use crate::instruments::vertical_gyro::record::Recorder;
pub use crate::instruments::vertical_gyro::samples::Samples;
use crate::instruments::vertical_gyro::summary::{VerticalSummary, measure, model_summary};
use crate::motion::DeckMotion;
use crate::physics::deck_drive::DeckDrive;
use mujoco_rs::prelude::{MjData, MjModel};
use nalgebra::Complex;
use std::time::Instant;

/// The plant's settings from the resolved inputs.
pub fn settings(r: &Resolved) -> Settings {
    Settings {
        model_path: r.plant.model_path.clone(),
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    }
}

/// The plant of a scenario with its erection system checked against the model's nutation.
pub fn plant(r: &Resolved, e: &Erection) -> Result<VgPlant, RigError> {
    let plant = VgPlant::new(&settings(r))?;
    plant.check_erection(e)?;
    Ok(plant)
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct VerticalRun {
    pub summary: VerticalSummary,
    pub samples: Samples,
}

/// Runs a vertical-gyro scenario, resolved, with its `[vertical]` keys, as `out` says (its
/// outputs, provenance and watch, and an erection law of the caller's,
/// `vertical_gyro::controller`).
pub fn run(r: &Resolved, v: &Vertical, out: &RunOptions) -> Result<VerticalRun, RigError> {
    let wall = Instant::now();
    if let Some(dir) = &out.out_dir {
        crate::output::provenance::check_overwrite(
            dir,
            &r.name,
            &r.written.hash,
            out.invocation.overwrite,
        )?;
        crate::output::files::prepare_dir(dir)?;
    }
    crate::physics::messages::take();
    let e = v.erection();
    let mut plant = plant(r, &e)?;
    let erector = Erector::new(out.law.as_ref())?;
    let plan = Plan::new(r.span.duration_s, plant.timestep_s, r.outputs.record_hz);
    let mut runner = Runner::new(DeckMotion::of(r), plan, out)?;
    let params = plant.params;
    let motion = &runner.motion;
    let inputs = Inputs { r, v, e, params: &params, motion };
    // A motion from outside: its closed forms come from what was received, at the end.
    let closed =
        if motion.received.is_some() { unknown_forms(NOT_YET_RECEIVED) } else { forms(&inputs) };
    plant.reset(motion, inputs.initial_lean_level());
    let mut smp = Samples::default();
    smp.push(&plant, motion, 0.0);
    let sinks = (out.out_dir.as_deref().filter(|_| out.record), out.live.as_ref());
    let mut recorder = Recorder::open(r, &plant, sinks, &closed, v.erected_within_deg)?;
    if let Some(rec) = recorder.as_mut() {
        rec.observe(&plant, motion, &smp)?;
    }
    let mut stages = Stages { e, erector, plant, smp, recorder };
    runner.run(&mut stages, out.progress)?;
    let Stages { smp, recorder, erector, .. } = stages;
    let motion = &runner.motion;
    let fitted = motion
        .received
        .as_ref()
        .map(|rm| crate::estimate::received::fit(rm, &smp.t_s, r.span.settle_s, runner.t_s()));
    let closed = match &fitted {
        None => closed,
        Some(Ok(f)) => {
            let prescribed = f.as_prescribed(r);
            let m = DeckMotion::of(&prescribed);
            forms(&Inputs { r: &prescribed, v, e, params: &params, motion: &m })
        }
        Some(Err(why)) => unknown_forms(why),
    };
    let (measured, window_s) = measure(&smp, r, v, &closed);
    let mut head = Head {
        scenario: r.name.clone(),
        instrument: crate::instruments::vertical_gyro::keys::NAME.into(),
        true_speed_m_s: r.vehicle.speed_profile().eval(runner.t_s()).1,
        estimation_window_s: window_s,
        warnings: runner.warnings.clone(),
        provenance: crate::output::provenance::provenance(&r.written),
        ..Head::default()
    };
    runner.fill(&mut head);
    if let Some(d) = erector.outside() {
        d.conclude(&mut head);
    }
    if let (Some(rm), Some(fitted), Some(window)) = (&motion.received, &fitted, window_s) {
        let report = crate::estimate::received::report(rm, runner.feed_name(), fitted, window);
        head.motion_inputs = Some(report);
    }
    let mut summary =
        VerticalSummary { head, measured, analytic: closed, model: model_summary(&params, &e) };
    summary.head.provenance.origin = out.invocation.origin.clone();
    summary.head.provenance.overrides = out.invocation.overrides.clone();
    // The recording's summary table says the wall time (the recording's closing not in it).
    summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(rec) = recorder {
        let table = crate::instrument::summary::InstrumentSummary::table(&summary);
        let (path, w) = rec.finish(&table)?;
        summary.head.recording = path.map(|p| p.display().to_string());
        summary.head.warnings.extend(w);
        summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    }
    if let Some(dir) = &out.out_dir {
        let json = crate::instrument::summary::InstrumentSummary::json(&summary, true);
        crate::output::files::write_atomic(&dir.join(format!("{}.json", r.name)), json.as_bytes())?;
    }
    Ok(VerticalRun { summary, samples: smp })
}

/// Why a run driven from outside has no closed forms before its motion has come.
const NOT_YET_RECEIVED: &str = "the motion comes from outside: its closed forms are fitted to the received motion at the run's end";

/// The closed forms where none hold, each with the reason `why`.
fn unknown_forms(why: &str) -> Forms {
    Forms {
        analytic: Analytic {
            erection_time_s: None,
            erection_time_reason: Some(why.into()),
            steady_tilt_deg: None,
            steady_tilt_reason: Some(why.into()),
            steady_pitch_error_deg: None,
            steady_roll_error_deg: None,
        },
        turn: None,
        acceleration: None,
        rolling: None,
    }
}

/// The vertical gyro's stages on the shared runner: its plant, its erection system (the
/// law: built in, from the `[vertical]` keys, or the caller's, `vertical_gyro::controller`), the
/// samples and the recorder.
struct Stages {
    e: Erection,
    erector: Erector,
    plant: VgPlant,
    smp: Samples,
    recorder: Option<Recorder>,
}

impl runner::Stages for Stages {
    fn mujoco(&mut self) -> (&mut MjData<Box<MjModel>>, &DeckDrive) {
        (&mut self.plant.data, &self.plant.deck)
    }

    /// The plant's step, which reuses the position stage the erection system took.
    fn step(&mut self) {
        self.plant.step();
    }

    /// The erection system at mid-step: its sensor on the deck's desired state, its gates on
    /// the heading's rate, its law and torquers.
    fn control(&mut self, motion: &DeckMotion, at: &StepAt) {
        let t_mid = at.t_s + 0.5 * at.dt_s;
        let turn_rate = motion.heading_at(t_mid).1;
        self.erector.erect(
            &mut self.plant,
            (&self.e, t_mid, at.dt_s),
            (at.mid, at.gravity),
            turn_rate,
        );
    }

    fn law_stopped(&self) -> bool {
        self.erector.outside().is_some_and(|d| d.stopped())
    }

    fn observe(&mut self, motion: &DeckMotion, t_s: f64) -> Result<(), RigError> {
        self.plant.wrap_spin();
        self.smp.push(&self.plant, motion, t_s);
        match self.recorder.as_mut() {
            Some(rec) => rec.observe(&self.plant, motion, &self.smp),
            None => Ok(()),
        }
    }
}

/// The simplified model (`theory::simplified`) run on the scenario's trajectory from the same
/// start, sampled as the multibody run is: its samples in the run's form (the indicated angles
/// as true plus the model's errors; the lean in the level frame).
pub fn simplified_samples(r: &Resolved, v: &Vertical) -> Samples {
    use crate::instruments::vertical_gyro::theory::simplified;
    let e = v.erection();
    let motion = DeckMotion::of(r);
    let lean0 = simplified::initial_lean(
        rad(v.initial_tilt_deg),
        rad(v.initial_tilt_azimuth_deg),
        rad(r.deck.heading_deg),
    );
    let series = simplified::run(&motion, &e, lean0, r.span.duration_s, 1.0 / r.outputs.record_hz);
    let mut smp = Samples::default();
    for k in 0..series.t_s.len() {
        let t = series.t_s[k];
        let c = motion.coordinates(t);
        smp.t_s.push(t);
        smp.true_pitch_rad.push(c[0].0);
        smp.true_roll_rad.push(c[1].0);
        smp.indicated_pitch_rad.push(c[0].0 + series.pitch_error_rad[k]);
        smp.indicated_roll_rad.push(c[1].0 + series.roll_error_rad[k]);
        let u: Complex<f64> = series.lean[k];
        smp.lean_east_rad.push(u.re);
        smp.lean_north_rad.push(u.im);
    }
    smp
}
