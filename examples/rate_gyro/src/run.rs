//! The rate gyro's pipeline: set up (the deck's trajectory, the plant at the steady deflection
//! of its start) → advance (per step: the deck drive for the step, `mj_step`; at the
//! observation rate: the gimbal's deflection) → summarise (`measure`, `theory`) → write (the
//! recording, the plot, the summary JSON).

use crate::config::Table;
use crate::measure::{Measured, measure, step_time_s};
use crate::plant::{Params, Plant};
use crate::summary::RateGyroSummary;
use crate::theory::{
    Analytic, analytic, case_rates_rad_s, input_rate_rad_s, steady_deflection_rad,
};
use gyro_rig::RigError;
use gyro_rig::config::resolve::Resolved;
use gyro_rig::instrument::options::{RunOptions, Series};
use gyro_rig::instrument::runner::{self, Plan, Runner, StepAt};
use gyro_rig::instrument::summary::{Head, InstrumentSummary};
use gyro_rig::motion::DeckMotion;
use gyro_rig::physics::deck_drive::DeckDrive;
use mujoco_rs::prelude::{MjData, MjModel};
use std::time::Instant;

/// Beyond this deflection the gimbal would lie on its stop (the instrument's end of scale):
/// the run is declared diverged (rad, 80°).
pub const MAX_DEFLECTION_RAD: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// The observed series, one entry per observation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    pub t_s: Vec<f64>,
    /// The gimbal's deflection θ (rad).
    pub deflection_rad: Vec<f64>,
    /// The case's inertial rate about its vertical, as driven (rad/s).
    pub input_rate_rad_s: Vec<f64>,
}

impl gyro_rig::instrument::options::Samples for Samples {
    fn series(&self) -> Vec<Series> {
        let one = |name, v: &Vec<f64>| Series { name, columns: 1, values: v.clone() };
        vec![
            one("t_s", &self.t_s),
            one("deflection_rad", &self.deflection_rad),
            one("input_rate_rad_s", &self.input_rate_rad_s),
        ]
    }

    /// The deflection (deg) and the input rate (deg/s).
    fn trace(&self) -> [Vec<(f64, f64)>; 2] {
        let series = |v: &[f64]| -> Vec<(f64, f64)> {
            self.t_s.iter().zip(v).map(|(&t, &x)| (t, x.to_degrees())).collect()
        };
        [series(&self.deflection_rad), series(&self.input_rate_rad_s)]
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Run {
    pub summary: RateGyroSummary,
    pub samples: Samples,
}

/// The observation times of a run (s): 0, then every `round(1/(record_hz·dt))` steps, and the
/// last step.
pub fn sample_times(s: &Resolved, dt_s: f64) -> Vec<f64> {
    let n_steps = (s.span.duration_s / dt_s).round() as u64;
    let every = ((1.0 / (s.outputs.record_hz * dt_s)).round() as u64).max(1);
    let mut steps: Vec<u64> = (0..).map(|i| i * every).take_while(|&k| k < n_steps).collect();
    steps.push(n_steps);
    steps.into_iter().map(|k| k as f64 * dt_s).collect()
}

/// The estimation window a run of `s` samples: its first sample at or after `sim.settle_s` and
/// its last.
pub fn planned_window(s: &Resolved, dt_s: f64) -> Option<[f64; 2]> {
    let t = sample_times(s, dt_s);
    let first = t.iter().copied().find(|&x| x >= s.span.settle_s)?;
    Some([first, *t.last()?])
}

/// The closed forms of a run of `s` by the plant `p` (the window as the run will sample it).
pub fn closed_forms(s: &Resolved, p: &Params, motion: &DeckMotion, dt_s: f64) -> Analytic {
    let window = planned_window(s, dt_s).unwrap_or([s.span.settle_s, s.span.duration_s]);
    analytic(p, motion, window, step_time_s(&s.vehicle).is_some())
}

/// The simplified model's fields, measured as a run's are.
pub fn simplified(s: &Resolved, t: &Table) -> Result<(Measured, Vec<f64>, Vec<f64>), RigError> {
    let plant = Plant::new(&s.plant, t)?;
    let motion = DeckMotion::of(s);
    let times = sample_times(s, plant.timestep_s);
    let th = crate::ode::deflection(&plant.params, &motion, plant.timestep_s, &times);
    let m = measure(&times, &th, s.span.settle_s, step_time_s(&s.vehicle));
    Ok((m, times, th))
}

/// Runs a rate-gyro scenario, resolved, with its `[rate_gyro]` table, as `o` says.
pub fn run(s: &Resolved, t: &Table, o: &RunOptions) -> Result<Run, RigError> {
    let wall = Instant::now();
    if let Some(dir) = &o.out_dir {
        gyro_rig::output::provenance::check_overwrite(
            dir,
            &s.name,
            &s.written.hash,
            o.invocation.overwrite,
        )?;
        gyro_rig::output::files::prepare_dir(dir)?;
    }
    gyro_rig::physics::messages::take();
    let mut plant = Plant::new(&s.plant, t)?;
    let plan = Plan::new(s.span.duration_s, plant.timestep_s, s.outputs.record_hz);
    let mut runner = Runner::new(DeckMotion::of(s), plan, o)?;
    let motion = &runner.motion;
    plant.reset(motion, steady_deflection_rad(&plant.params, case_rates_rad_s(motion, 0.0)));
    let dt = plant.timestep_s;
    let mut stages = Stages { plant, smp: Samples::default() };
    runner::Stages::observe(&mut stages, motion, 0.0)?;
    runner.run(&mut stages, false)?;
    let Stages { plant, smp } = stages;
    let motion = &runner.motion;
    let measured = measure(&smp.t_s, &smp.deflection_rad, s.span.settle_s, step_time_s(&s.vehicle));
    let window: Vec<f64> = smp.t_s.iter().copied().filter(|&x| x >= s.span.settle_s).collect();
    let window_s = window.first().zip(window.last()).map(|(&a, &b)| [a, b]);
    let forms = closed_forms(s, &plant.params, motion, dt);
    let mut head = Head {
        scenario: s.name.clone(),
        instrument: crate::config::NAME.into(),
        true_speed_m_s: s.vehicle.speed_profile().eval(runner.t_s()).1,
        estimation_window_s: window_s,
        warnings: runner.warnings.clone(),
        provenance: gyro_rig::output::provenance::provenance(&s.written),
        ..Head::default()
    };
    runner.fill(&mut head);
    let mut summary = RateGyroSummary { head, measured, model: plant.params, analytic: forms };
    summary.head.provenance.origin = o.invocation.origin.clone();
    summary.head.provenance.overrides = o.invocation.overrides.clone();
    write(s, o, &plant.params, motion, &smp, &mut summary)?;
    summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(dir) = &o.out_dir {
        let json = summary.json(true);
        gyro_rig::output::files::write_atomic(
            &dir.join(format!("{}.json", s.name)),
            json.as_bytes(),
        )?;
    }
    Ok(Run { summary, samples: smp })
}

/// The rate gyro's stages on the shared runner: its plant (no law: the spring holds the
/// gimbal) and the samples.
struct Stages {
    plant: Plant,
    smp: Samples,
}

impl runner::Stages for Stages {
    fn mujoco(&mut self) -> (&mut MjData<Box<MjModel>>, &DeckDrive) {
        (&mut self.plant.data, &self.plant.deck)
    }

    fn control(&mut self, _: &DeckMotion, _: &StepAt) {}

    /// The gimbal on its stop ends the run.
    fn out_of_bounds(&self) -> Option<String> {
        (!(self.plant.deflection_rad().abs() <= MAX_DEFLECTION_RAD))
            .then(|| "the gimbal past 80° (its stop)".to_string())
    }

    fn observe(&mut self, motion: &DeckMotion, t_s: f64) -> Result<(), RigError> {
        self.plant.wrap_spin();
        self.smp.t_s.push(t_s);
        self.smp.deflection_rad.push(self.plant.deflection_rad());
        self.smp.input_rate_rad_s.push(input_rate_rad_s(motion, t_s));
        Ok(())
    }
}

/// The recording and the plot, as `o` asks.
fn write(
    s: &Resolved,
    o: &RunOptions,
    p: &Params,
    motion: &DeckMotion,
    smp: &Samples,
    summary: &mut RateGyroSummary,
) -> Result<(), RigError> {
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<f64>>();
    let steady: Vec<f64> = smp
        .t_s
        .iter()
        .map(|&t| steady_deflection_rad(p, case_rates_rad_s(motion, t)).to_degrees())
        .collect();
    let (theta, rate) = (deg(&smp.deflection_rad), deg(&smp.input_rate_rad_s));
    let r = crate::record::Recorded {
        t_s: &smp.t_s,
        deflection_deg: &theta,
        steady_deg: &steady,
        input_rate_deg_s: &rate,
    };
    let dir = o.out_dir.as_deref();
    if (o.record && dir.is_some()) || o.live.is_some() {
        let (file, warnings) = crate::record::write_recording(
            &s.name,
            (dir.filter(|_| o.record), o.live.as_ref()),
            s.span.duration_s,
            &r,
        )?;
        summary.head.recording = file.map(|f| f.display().to_string());
        summary.head.warnings.extend(warnings);
    }
    if let Some(dir) = dir.filter(|_| o.plots) {
        let times = &smp.t_s;
        let ode = crate::ode::deflection(p, motion, summary.head.timestep_s, times);
        let notes = crate::record::notes(&summary.measured, &summary.analytic);
        crate::record::write_plot(dir, &s.name, &r, &deg(&ode), &notes)?;
    }
    Ok(())
}
