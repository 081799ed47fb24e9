//! `rig bench`: the rig's cost against MuJoCo's own step, measured in one process and one run,
//! on the same model, timestep and integrator.
//!
//! Variants, each over the same scenario and the same number of steps:
//! - (a) **bare**: `mj_step` only, on a `Plant` built from the scenario and reset, with no
//!   controller, no deck drive, no observation and no logging — MuJoCo's floor for this model;
//! - (b) **rig**: [`pipeline::run`] without recording and without an output directory;
//! - (c) **recording**: [`pipeline::run`] writing the `.rrd` and summary at the scenario's
//!   `record_hz` into a temporary directory (removed afterwards);
//! - (d) **simplified**: the simplified-ODE model of the same scenario ([`simplified_loop`]),
//!   compared per simulated second (its step is its own).
//!
//! The variants are interleaved inside every repetition (and their order rotates from one
//! repetition to the next) so that a slow drift of the shared machine's load hits all of them
//! alike; every figure is the median over repetitions, and a ratio is the median of the
//! per-repetition ratios. (b) and (c) are timed around the whole `pipeline::run` call, model
//! loading and summary included; (a) times only its stepping loop, so the ratios are upper
//! bounds of the rig's overhead. An extra line runs two independent (b) runs sequentially and
//! then on two threads, for the sweep speed-up.
//!
//! Two comparisons with other configurations, in the same run:
//! - **speed-up against the reference** ([`speedup`]): the main job's scenario (`paper-integral`)
//!   in the earlier configuration ([`Engine::REFERENCE`]: the whole MJCF with geoms and sensor
//!   stage, RK4 at 2.5 ms, the controller reading last step's `sensordata`) against the rig's
//!   default ([`Engine::LEAN`] at the scenario's shipped timestep), both recording, with both
//!   drifts;
//! - **the accuracy/cost frontier** (`--frontier`, [`frontier`]): the drift at Δ = 0 and 90°
//!   against a converged reference (RK4, dt = 0.5 ms) for RK4 and the implicit integrator at
//!   several timesteps, with the CPU cost per simulated second; the shipped timesteps are the
//!   largest that keep both errors ≤ 0.3% inside the ω·dt bound.

use crate::base::error::RigError;
use crate::config::scenario::{Integrator, Scenario};
use crate::instrument::bench::{Bench, BenchOptions, Clock, Timing, median};
use crate::instrument::report::BenchReport as Report;
use crate::instruments::directional_gyro::physics::plant::{Engine, Plant};
use crate::instruments::directional_gyro::pipeline::{self, RunOptions};
use crate::motion::DeckMotion;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Simulated time of `rig run --mode integral` (`scenarios/paper-integral.toml`): 10 200 s,
/// a little more than two Schuler periods (2 × 5063.5 s).
pub const INTEGRAL_RUN_SIM_S: f64 = 10_200.0;

/// The speed budget the rig is held to: the rig loop within 10% of the bare step, recording
/// within 25%, the main job under a minute, two sweep jobs at ≥ 1.8× one.
pub const BUDGET_RIG_OVER_BARE: f64 = 1.10;
pub const BUDGET_RECORDING_OVER_BARE: f64 = 1.25;
pub const BUDGET_INTEGRAL_RUN_WALL_S: f64 = 60.0;
pub const BUDGET_TWO_JOB_SPEEDUP: f64 = 1.8;

/// Number of MuJoCo steps of a scenario: the same rule as `pipeline::run`
/// (`tests/bench.rs` checks that both loops step the same count).
pub fn n_steps(s: &Scenario) -> u64 {
    (s.sim.duration_s / s.sim.timestep_s).round() as u64
}

/// Plant built from the scenario and reset onto its deck trajectory at t = 0.
fn reset_plant(s: &Scenario) -> Result<Plant, RigError> {
    let r = s.resolve();
    let mut plant = Plant::new(&r.plant)?;
    plant.reset(&DeckMotion::of(&r));
    Ok(plant)
}

/// Wall time of `Plant::new` + `reset` (s): model compilation, the set-up cost that (b) and (c)
/// pay once per run and (a) does not.
pub fn setup_time(s: &Scenario) -> Result<f64, RigError> {
    let t = Instant::now();
    let plant = reset_plant(s)?;
    let wall = t.elapsed().as_secs_f64();
    drop(plant);
    Ok(wall)
}

/// (a) The bare loop: `mj_step` only, `n_steps(s)` times, on the scenario's plant after reset.
pub fn bare_loop(s: &Scenario) -> Result<Timing, RigError> {
    let mut plant = reset_plant(s)?;
    let n = n_steps(s);
    let t0 = plant.time_s();
    let clock = Clock::start();
    for _ in 0..n {
        plant.step();
    }
    let (wall_s, cpu_s) = clock.stop();
    if !plant.healthy() {
        return Err(RigError::other(format!("bench: the bare loop of {} diverged", s.name)));
    }
    Ok(Timing { steps: n, sim_s: plant.time_s() - t0, wall_s, cpu_s })
}

/// A fresh temporary output directory for one recording run.
fn temp_out_dir(tag: &str) -> Result<PathBuf, RigError> {
    let d = std::env::temp_dir().join(format!("rig-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).map_err(|e| RigError::other(format!("{}: {e}", d.display())))?;
    Ok(d)
}

/// (b) with `record = false`: the rig loop with no output at all; (c) with `record = true`:
/// recording and summary at the scenario's rates into a temporary directory (removed after).
pub fn rig_loop(s: &Scenario, record: bool) -> Result<Timing, RigError> {
    let (t, sum) = timed_run(s, record, Engine::LEAN)?;
    if sum.head.diverged {
        return Err(RigError::other(format!(
            "bench: the rig loop of {} diverged at {:?} s",
            s.name, sum.head.diverged_at_s
        )));
    }
    Ok(t)
}

/// One timed `pipeline::run` on an engine configuration, with its summary (recording, when
/// asked, into a temporary directory removed afterwards).
pub fn timed_run(
    s: &Scenario,
    record: bool,
    engine: Engine,
) -> Result<(Timing, crate::instruments::directional_gyro::summary::Summary), RigError> {
    let dir = if record { Some(temp_out_dir("rec")?) } else { None };
    let opts = RunOptions { out_dir: dir.clone(), record, ..RunOptions::default() };
    let clock = Clock::start();
    let out = pipeline::run_with_engine(s, &opts, engine);
    let (wall_s, cpu_s) = clock.stop();
    if let Some(d) = &dir {
        let _ = std::fs::remove_dir_all(d);
    }
    let sum = out?.summary;
    Ok((Timing { steps: sum.head.steps, sim_s: sum.head.sim_time_s, wall_s, cpu_s }, sum))
}

/// Why (d) is missing, while it is.
pub const SIMPLIFIED_MISSING: &str = "the simplified-ODE model did not run";

/// (d) The simplified-ODE model of the same scenario ([`crate::instruments::directional_gyro::theory::simplified::run`]), over the
/// same simulated time. It has its own, larger step, so (d) is compared per simulated second,
/// not per step. `Option` so that a build without the model reports (d) as missing.
pub fn simplified_loop(s: &Scenario) -> Option<Result<Timing, RigError>> {
    let clock = Clock::start();
    let out = crate::instruments::directional_gyro::theory::simplified::run(&s.resolve());
    let (wall_s, cpu_s) = clock.stop();
    // simplified::run integrates round(duration / dt) steps of its dt: the duration, to rounding.
    Some(Ok(Timing { steps: out.steps, sim_s: s.sim.duration_s, wall_s, cpu_s }))
}

/// `n` independent (b) runs, one after the other and then on `n` threads (as `rig sweep
/// --jobs n` runs its points): (sequential, parallel) wall time (s).
pub fn n_runs(s: &Scenario, n: usize) -> Result<(f64, f64), RigError> {
    let t = Instant::now();
    for _ in 0..n {
        rig_loop(s, false)?;
    }
    let seq = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let results: Vec<_> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..n).map(|_| sc.spawn(|| rig_loop(s, false))).collect();
        handles.into_iter().map(|h| h.join()).collect()
    });
    let par = t.elapsed().as_secs_f64();
    for r in results {
        r.map_err(|_| RigError::other("bench: a parallel run panicked"))??;
    }
    Ok((seq, par))
}

/// Threads of the parallel line: the machine's cores (at least 2).
pub fn parallel_jobs() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(2).max(2)
}

/// The machine's 1-minute load average (NaN where /proc/loadavg is unreadable).
pub fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().and_then(|x| x.parse().ok()))
        .unwrap_or(f64::NAN)
}

/// One row of the scaling note: the rig loop (b) at one duration and timestep.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ScalingRow {
    pub duration_s: f64,
    pub timestep_s: f64,
    pub steps: u64,
    /// Medians over the repetitions.
    pub wall_s: f64,
    pub cpu_s: f64,
    pub cpu_us_per_step: f64,
}

/// Wall and CPU time of the rig loop (b) against simulated duration (×1, ×2, ×4 at the
/// scenario's timestep) and against timestep (×½, ×1, ×2 at the base duration): both should
/// be linear in the number of steps. Repetitions interleave the rows.
pub fn scaling(s: &Scenario, reps: usize) -> Result<Vec<ScalingRow>, RigError> {
    let (d, dt) = (s.sim.duration_s, s.sim.timestep_s);
    let grid = [(d, dt), (2.0 * d, dt), (4.0 * d, dt), (d, 0.5 * dt), (d, 2.0 * dt)];
    let mut cases = Vec::new();
    for &(dur, step) in &grid {
        let mut c = with_duration(s, dur)?;
        c.sim.timestep_s = step;
        c.validate()
            .map_err(|e| RigError::input(format!("rig bench --scaling: timestep {step} s: {e}")))?;
        cases.push(c);
    }
    let mut t: Vec<Vec<Timing>> = vec![Vec::new(); cases.len()];
    for _ in 0..reps.max(1) {
        for (k, c) in cases.iter().enumerate() {
            t[k].push(rig_loop(c, false)?);
        }
    }
    Ok(cases
        .iter()
        .zip(&t)
        .map(|(c, t)| ScalingRow {
            duration_s: c.sim.duration_s,
            timestep_s: c.sim.timestep_s,
            steps: t[0].steps,
            wall_s: median(&t.iter().map(|x| x.wall_s).collect::<Vec<_>>()),
            cpu_s: median(&t.iter().map(|x| x.cpu_s).collect::<Vec<_>>()),
            cpu_us_per_step: median(&t.iter().map(Timing::cpu_us_per_step).collect::<Vec<_>>()),
        })
        .collect())
}

/// Medians of one variant over the repetitions.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct VariantReport {
    pub steps: u64,
    pub sim_s: f64,
    /// Wall µs per step.
    pub us_per_step: f64,
    /// Process-CPU µs per step (all threads of the process).
    pub cpu_us_per_step: f64,
    pub sim_s_per_wall_s: f64,
    pub wall_s: f64,
    /// Wall µs per step of every repetition, in order.
    pub us_per_step_reps: Vec<f64>,
    /// CPU µs per step of every repetition, in order.
    pub cpu_us_per_step_reps: Vec<f64>,
}

impl VariantReport {
    fn from(t: &[Timing]) -> VariantReport {
        let us: Vec<f64> = t.iter().map(Timing::us_per_step).collect();
        let cpu: Vec<f64> = t.iter().map(Timing::cpu_us_per_step).collect();
        VariantReport {
            steps: t[0].steps,
            sim_s: t[0].sim_s,
            us_per_step: median(&us),
            cpu_us_per_step: median(&cpu),
            cpu_us_per_step_reps: cpu,
            sim_s_per_wall_s: median(&t.iter().map(Timing::sim_per_wall).collect::<Vec<_>>()),
            wall_s: median(&t.iter().map(|x| x.wall_s).collect::<Vec<_>>()),
            us_per_step_reps: us,
        }
    }
}

/// The sweep proxy: N runs on N threads (N = the machine's cores) against the same N runs in
/// sequence.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParallelReport {
    pub threads: usize,
    pub runs: usize,
    pub sequential_wall_s: f64,
    pub parallel_wall_s: f64,
    /// sequential / parallel (median over repetitions); N is perfect scaling.
    pub speedup: f64,
    /// speedup / N (the goal is ≥ 0.9 on idle cores).
    pub efficiency: f64,
    /// 1-minute load average before the parallel runs (other users' work shares the cores).
    pub load_average: f64,
}

/// The speed budget and whether this measurement meets it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BudgetReport {
    pub rig_over_bare_max: f64,
    pub recording_over_bare_max: f64,
    /// Projected time of the main job's [`INTEGRAL_RUN_SIM_S`] at this timestep with recording
    /// on an unloaded core: c's CPU µs/step × 10 200 s / dt (the run itself is `rig run --mode
    /// integral`).
    pub integral_run_projected_wall_s: f64,
    pub integral_run_wall_max_s: f64,
    pub two_job_speedup_min: f64,
    pub rig_ok: bool,
    pub recording_ok: bool,
    pub integral_run_ok: bool,
    pub two_job_ok: Option<bool>,
}

/// Everything `rig bench` reports.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BenchReport {
    pub scenario: String,
    pub integrator: String,
    pub timestep_s: f64,
    pub nutation_dt: f64,
    pub duration_s: f64,
    pub reps: usize,
    /// Plant::new + reset (s), median: paid once per run by (b) and (c), not timed in (a).
    pub setup_s: f64,
    pub bare: VariantReport,
    pub rig: VariantReport,
    pub recording: VariantReport,
    /// `null` while the simplified model is missing (see `simplified_missing`).
    pub simplified: Option<VariantReport>,
    pub simplified_missing: Option<String>,
    /// b/a: median over repetitions of the per-repetition ratio of process-CPU time per
    /// simulated second (= per step: (a) and (b) step the same steps)
    /// (CPU time, so that other users of the shared machine do not enter the ratio; it counts
    /// every thread of the process, rerun's too, so it is never lower than the wall ratio
    /// would be on an idle machine).
    pub ratio_rig_over_bare: f64,
    /// c/a, likewise.
    pub ratio_recording_over_bare: f64,
    /// d/a per simulated second (`null` while d is missing).
    pub ratio_simplified_over_bare: Option<f64>,
    /// b/a and c/a from wall time (sensitive to the machine's other load).
    pub ratio_rig_over_bare_wall: f64,
    pub ratio_recording_over_bare_wall: f64,
    /// 1-minute load average of the machine before and after the benchmark.
    pub load_average: [f64; 2],
    pub parallel: Option<ParallelReport>,
    pub budget: BudgetReport,
    /// c/b: what recording adds to the rig loop (CPU).
    pub ratio_recording_over_rig: f64,
    /// The main job's reference configuration over the rig's default, wall time ([`speedup`]).
    pub speedup_vs_reference: f64,
    pub speedup: SpeedupReport,
    /// `rig bench --frontier` only.
    pub frontier: Option<FrontierReport>,
    /// `rig bench --scaling` only.
    pub scaling: Option<Vec<ScalingRow>>,
}

/// The scenario with its duration replaced, validated like a `--set sim.duration_s=…`.
pub fn with_duration(s: &Scenario, duration_s: f64) -> Result<Scenario, RigError> {
    let mut s = s.clone();
    s.sim.duration_s = duration_s;
    s.validate()
        .map_err(|e| RigError::input(format!("rig bench --duration-s {duration_s}: {e}")))?;
    Ok(s)
}

/// Number of timed variants: bare, rig, recording, simplified.
const VARIANTS: usize = 4;

/// The raw timings of every repetition.
struct Measured {
    /// Per variant, one timing per repetition (the simplified one may be missing).
    t: [Vec<Timing>; VARIANTS],
    /// Set-up time per repetition (s).
    setup: Vec<f64>,
    /// (sequential, parallel) wall time of N runs per repetition (s).
    par: Vec<(f64, f64)>,
    /// Load average before the first parallel line.
    par_load: f64,
}

/// Times the variants, interleaved inside every repetition with a rotating order.
fn measure(s: &Scenario, opts: &BenchOptions) -> Result<Measured, RigError> {
    let mut t: [Vec<Timing>; VARIANTS] = Default::default();
    let mut setup = Vec::new();
    let mut par: Vec<(f64, f64)> = Vec::new();
    let par_load = load_average();
    for rep in 0..opts.reps {
        for k in 0..VARIANTS {
            match (rep + k) % VARIANTS {
                0 => t[0].push(bare_loop(s)?),
                1 => t[1].push(rig_loop(s, false)?),
                2 => t[2].push(rig_loop(s, true)?),
                _ => {
                    if let Some(r) = simplified_loop(s) {
                        t[3].push(r?);
                    }
                }
            }
        }
        setup.push(setup_time(s)?);
        if opts.parallel {
            par.push(n_runs(s, parallel_jobs())?);
        }
    }
    Ok(Measured { t, setup, par, par_load })
}

/// Runs the benchmark on a scenario (its duration replaced by `opts.duration_s`).
pub fn run(scenario: &Scenario, opts: &BenchOptions) -> Result<BenchReport, RigError> {
    if opts.reps == 0 {
        return Err(RigError::input("--reps 0: need at least 1 repetition"));
    }
    let s = with_duration(scenario, opts.duration_s)?;
    let load0 = load_average();
    warm_up(&s)?;
    let m = measure(&s, opts)?;
    let speedup = speedup(
        &main_job_scenario(opts.speedup_duration_s.unwrap_or(opts.duration_s))?,
        opts.reps,
    )?;
    let frontier = if opts.frontier {
        Some(frontier(scenario, &FRONTIER_GRID, FRONTIER_REFERENCE_DT_S)?)
    } else {
        None
    };
    let scaling = if opts.scaling { Some(scaling(&s, opts.reps)?) } else { None };
    report(&s, opts, &m, [load0, load_average()], speedup, frontier, scaling)
}

/// Pages in the library and the model once before timing anything (1000 bare steps; the bare
/// loop needs no validated scenario: settle_s does not apply to it).
fn warm_up(s: &Scenario) -> Result<(), RigError> {
    let mut warm = s.clone();
    warm.sim.duration_s = (warm.sim.timestep_s * 1000.0).min(warm.sim.duration_s);
    bare_loop(&warm).map(|_| ())
}

/// Per-repetition ratios of variant `k` to the bare loop (a): median of CPU (or wall) time per
/// simulated second. For (b) and (c) — same steps, same sim time as (a) — this is the ratio of
/// µs per step; for (d), whose step differs, it is the ratio that means something.
fn ratio_to_bare(t: &[Vec<Timing>], k: usize, reps: usize, wall: bool) -> f64 {
    let per_sim = |x: &Timing| {
        if wall { x.wall_s / x.sim_s } else { x.cpu_s / x.sim_s }
    };
    median(&(0..reps).map(|r| per_sim(&t[k][r]) / per_sim(&t[0][r])).collect::<Vec<_>>())
}

fn parallel_report(par: &[(f64, f64)], load: f64) -> Option<ParallelReport> {
    let n = parallel_jobs();
    let speedup =
        (!par.is_empty()).then(|| median(&par.iter().map(|p| p.0 / p.1).collect::<Vec<_>>()))?;
    Some(ParallelReport {
        threads: n,
        runs: n,
        sequential_wall_s: median(&par.iter().map(|p| p.0).collect::<Vec<_>>()),
        parallel_wall_s: median(&par.iter().map(|p| p.1).collect::<Vec<_>>()),
        speedup,
        efficiency: speedup / n as f64,
        load_average: load,
    })
}

fn budget_report(
    rb: f64,
    cb: f64,
    projected: f64,
    parallel: Option<&ParallelReport>,
) -> BudgetReport {
    BudgetReport {
        rig_over_bare_max: BUDGET_RIG_OVER_BARE,
        recording_over_bare_max: BUDGET_RECORDING_OVER_BARE,
        integral_run_projected_wall_s: projected,
        integral_run_wall_max_s: BUDGET_INTEGRAL_RUN_WALL_S,
        two_job_speedup_min: BUDGET_TWO_JOB_SPEEDUP,
        rig_ok: rb <= BUDGET_RIG_OVER_BARE,
        recording_ok: cb <= BUDGET_RECORDING_OVER_BARE,
        integral_run_ok: projected < BUDGET_INTEGRAL_RUN_WALL_S,
        two_job_ok: parallel.map(|p| p.speedup >= BUDGET_TWO_JOB_SPEEDUP * p.threads as f64 / 2.0),
    }
}

/// Assembles the report from the measurements.
fn report(
    s: &Scenario,
    opts: &BenchOptions,
    m: &Measured,
    load_average: [f64; 2],
    speedup: SpeedupReport,
    frontier: Option<FrontierReport>,
    scaling: Option<Vec<ScalingRow>>,
) -> Result<BenchReport, RigError> {
    let (t, reps) = (&m.t, opts.reps);
    let (bare, rig, recording) =
        (VariantReport::from(&t[0]), VariantReport::from(&t[1]), VariantReport::from(&t[2]));
    let have_simplified = t[3].len() == reps;
    let parallel = parallel_report(&m.par, m.par_load);
    let (rb, cb) = (ratio_to_bare(t, 1, reps, false), ratio_to_bare(t, 2, reps, false));
    let projected =
        recording.cpu_us_per_step * 1e-6 * (INTEGRAL_RUN_SIM_S / s.sim.timestep_s).round();
    let plant = Plant::new(&s.resolve().plant)?;
    Ok(BenchReport {
        scenario: s.name.clone(),
        integrator: format!("{:?}", s.sim.integrator).to_lowercase(),
        timestep_s: s.sim.timestep_s,
        nutation_dt: plant.gyro.nutation_rad_s * s.sim.timestep_s,
        duration_s: s.sim.duration_s,
        reps,
        setup_s: median(&m.setup),
        budget: budget_report(rb, cb, projected, parallel.as_ref()),
        simplified: have_simplified.then(|| VariantReport::from(&t[3])),
        simplified_missing: (!have_simplified).then(|| SIMPLIFIED_MISSING.to_string()),
        bare,
        rig,
        recording,
        ratio_rig_over_bare: rb,
        ratio_recording_over_bare: cb,
        ratio_recording_over_rig: cb / rb,
        ratio_simplified_over_bare: have_simplified.then(|| ratio_to_bare(t, 3, reps, false)),
        ratio_rig_over_bare_wall: ratio_to_bare(t, 1, reps, true),
        ratio_recording_over_bare_wall: ratio_to_bare(t, 2, reps, true),
        load_average,
        parallel,
        speedup_vs_reference: speedup.speedup_wall,
        speedup,
        frontier,
        scaling,
    })
}

/// Timestep of the reference configuration of the main job (s).
pub const REFERENCE_TIMESTEP_S: f64 = 0.0025;
/// The accuracy the shipped timesteps keep: drift within 0.3% of the converged value.
pub const DRIFT_TOLERANCE_REL: f64 = 0.003;
/// Where the drift is near zero, equal drifts means within this (deg/h).
pub const DRIFT_TOLERANCE_ABS_DEG_PER_H: f64 = 0.002;
/// The speed-up the rig aims at against the reference.
pub const GOAL_SPEEDUP: f64 = 2.0;

/// One configuration of the main job, timed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ConfigReport {
    /// What differs: model, sensor stage, sensor reading.
    pub configuration: String,
    pub timestep_s: f64,
    pub steps: u64,
    /// Medians over the repetitions.
    pub wall_s: f64,
    pub cpu_s: f64,
    pub drift_deg_per_h: Option<f64>,
}

/// The main job in the reference configuration against the rig's default, side by side.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SpeedupReport {
    pub scenario: String,
    pub duration_s: f64,
    pub reference: ConfigReport,
    pub new: ConfigReport,
    /// Reference wall time / new wall time: median of the per-repetition ratios.
    pub speedup_wall: f64,
    /// The same from process-CPU time.
    pub speedup_cpu: f64,
    /// new − reference drift (deg/h) and relative to the reference.
    pub drift_diff_deg_per_h: Option<f64>,
    pub drift_diff_rel: Option<f64>,
    /// Within 0.3%, or within 0.002 deg/h.
    pub drift_equal: bool,
    /// speedup_wall ≥ 2 with equal drifts.
    pub goal_met: bool,
}

/// `paper-integral` (what `rig run --mode integral` runs) over `duration_s`.
pub fn main_job_scenario(duration_s: f64) -> Result<Scenario, RigError> {
    let (s, _) = crate::config::scenario::paper_scenario("integral", &[])?;
    with_duration(&s, duration_s)
}

/// Whether two drifts are equal to the benchmark's accuracy: 0.3%, or 0.002 deg/h near zero.
pub fn drifts_equal(a_deg_per_h: f64, b_deg_per_h: f64) -> bool {
    let d = (a_deg_per_h - b_deg_per_h).abs();
    d <= DRIFT_TOLERANCE_ABS_DEG_PER_H || d <= DRIFT_TOLERANCE_REL * b_deg_per_h.abs()
}

/// Times the main job in the reference configuration ([`Engine::REFERENCE`], RK4 at 2.5 ms)
/// and in the rig's ([`Engine::LEAN`] at the scenario's timestep), both recording as `rig run`
/// does, interleaved over `reps` repetitions with alternating order.
pub fn speedup(main: &Scenario, reps: usize) -> Result<SpeedupReport, RigError> {
    let mut reference = main.clone();
    reference.sim.timestep_s = REFERENCE_TIMESTEP_S;
    reference.sim.integrator = Integrator::Rk4;
    let mut t: [Vec<Timing>; 2] = Default::default();
    let mut drift: [Option<f64>; 2] = [None, None];
    for rep in 0..reps.max(1) {
        for k in [rep % 2, 1 - rep % 2] {
            let (scn, engine) =
                if k == 0 { (&reference, Engine::REFERENCE) } else { (main, Engine::LEAN) };
            let (timing, sum) = timed_run(scn, true, engine)?;
            t[k].push(timing);
            drift[k] = sum.drift_deg_per_h;
        }
    }
    let config = |k: usize, what: &str, dt: f64| ConfigReport {
        configuration: what.to_string(),
        timestep_s: dt,
        steps: t[k][0].steps,
        wall_s: median(&t[k].iter().map(|x| x.wall_s).collect::<Vec<_>>()),
        cpu_s: median(&t[k].iter().map(|x| x.cpu_s).collect::<Vec<_>>()),
        drift_deg_per_h: drift[k],
    };
    let ratio = |f: &dyn Fn(&Timing) -> f64| {
        median(&(0..t[0].len()).map(|r| f(&t[0][r]) / f(&t[1][r])).collect::<Vec<_>>())
    };
    let (speedup_wall, speedup_cpu) = (ratio(&|x| x.wall_s), ratio(&|x| x.cpu_s));
    let diff = drift[1].zip(drift[0]).map(|(n, r)| n - r);
    let drift_equal = drift[1].zip(drift[0]).is_some_and(|(n, r)| drifts_equal(n, r));
    Ok(SpeedupReport {
        scenario: main.name.clone(),
        duration_s: main.sim.duration_s,
        reference: config(
            0,
            "whole MJCF (geoms, sensor stage), controller on last step's sensordata",
            reference.sim.timestep_s,
        ),
        new: config(
            1,
            "no display geoms, no sensor stage, sensor at the current state held at mid-step",
            main.sim.timestep_s,
        ),
        speedup_wall,
        speedup_cpu,
        drift_diff_deg_per_h: diff,
        drift_diff_rel: diff.zip(drift[0]).map(|(d, r)| d / r.abs()),
        drift_equal,
        goal_met: drift_equal && speedup_wall >= GOAL_SPEEDUP,
    })
}

/// Timesteps of the frontier: RK4 inside the ω·dt bound (up to 3.9 ms, ω_n·dt = 0.49; 1/300 s and
/// 1/260 s are the shipped ones, a whole number of steps per 50-Hz and 10-Hz sample) and past
/// it (5–16 ms, the bound lifted to show what limits; RK4's stability limit ω·dt = 2.83 is at
/// 22 ms), and the implicit integrator, the only other one that stays stable
/// (docs/physics.md#integrators-and-timestep).
pub const FRONTIER_GRID: [(Integrator, f64); 15] = [
    (Integrator::Rk4, 0.001),
    (Integrator::Rk4, 0.002),
    (Integrator::Rk4, 0.0025),
    (Integrator::Rk4, 0.003),
    (Integrator::Rk4, 1.0 / 300.0),
    (Integrator::Rk4, 1.0 / 260.0),
    (Integrator::Rk4, 0.0039),
    (Integrator::Rk4, 0.005),
    (Integrator::Rk4, 0.006),
    (Integrator::Rk4, 0.008),
    (Integrator::Rk4, 0.012),
    (Integrator::Rk4, 0.016),
    (Integrator::Implicit, 0.0005),
    (Integrator::Implicit, 0.001),
    (Integrator::Implicit, 0.002),
];
/// The converged reference of the frontier: RK4 at 0.5 ms.
pub const FRONTIER_REFERENCE_DT_S: f64 = 0.0005;
/// Roll phases of the frontier (deg): in phase, and the lag-sensitive quadrature.
pub const FRONTIER_PHASES_DEG: [f64; 2] = [0.0, 90.0];

/// One point of the frontier.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrontierPoint {
    pub integrator: String,
    pub timestep_s: f64,
    pub nutation_dt: f64,
    /// ω·dt ≤ 0.5 for every mode of the loop (`rig run` accepts it).
    pub within_bound: bool,
    /// At Δ = 0 and 90° (`null` if the run diverged).
    pub drift_deg_per_h: [Option<f64>; 2],
    /// |drift − reference| / |reference| at Δ = 0 and 90°.
    pub drift_error_rel: [Option<f64>; 2],
    /// Process-CPU seconds per simulated second (mean of the two runs).
    pub cpu_s_per_sim_s: f64,
    /// "ok" or why the run stopped.
    pub status: String,
}

/// The accuracy/cost frontier of a scenario.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrontierReport {
    pub scenario: String,
    pub duration_s: f64,
    pub phases_deg: [f64; 2],
    pub reference_timestep_s: f64,
    pub reference_drift_deg_per_h: [f64; 2],
    pub reference_cpu_s_per_sim_s: f64,
    pub tolerance_rel: f64,
    pub points: Vec<FrontierPoint>,
    /// The largest RK4 timestep inside the bound with both errors within the tolerance.
    pub chosen_timestep_s: Option<f64>,
    /// What stops a larger timestep: the bound, or the accuracy.
    pub limited_by: String,
}

/// Both phases of a scenario on one integrator and timestep: (drifts, CPU s per sim s, status).
fn frontier_runs(
    s: &Scenario,
    integrator: Integrator,
    dt: f64,
) -> Result<([Option<f64>; 2], f64, String), RigError> {
    let mut drift = [None, None];
    let mut cpu = 0.0;
    let mut status = "ok".to_string();
    for (k, phase) in FRONTIER_PHASES_DEG.iter().enumerate() {
        let mut c = s.clone();
        c.sim.timestep_s = dt;
        c.sim.integrator = integrator;
        c.motion.roll_phase_deg = *phase;
        let (t, sum) = timed_run(&c, false, Engine { timestep_bound: false, ..Engine::LEAN })?;
        cpu += 0.5 * t.cpu_s / t.sim_s;
        if sum.head.diverged {
            status = format!(
                "diverged at {:.1} s (Δ = {phase}°)",
                sum.head.diverged_at_s.unwrap_or(f64::NAN)
            );
        } else {
            drift[k] = sum.drift_deg_per_h;
        }
    }
    Ok((drift, cpu, status))
}

/// The accuracy/cost frontier of `s` (over its own duration) on `grid`, against RK4 at
/// `reference_dt_s`.
pub fn frontier(
    s: &Scenario,
    grid: &[(Integrator, f64)],
    reference_dt_s: f64,
) -> Result<FrontierReport, RigError> {
    let (ref_drift, ref_cpu, ref_status) = frontier_runs(s, Integrator::Rk4, reference_dt_s)?;
    let reference = match ref_drift {
        [Some(a), Some(b)] => [a, b],
        _ => {
            return Err(RigError::other(format!(
                "bench --frontier: the reference run failed: {ref_status}"
            )));
        }
    };
    let plant = Plant::new(&s.resolve().plant)?;
    let mut points = Vec::new();
    for &(integrator, dt) in grid {
        let (drift, cpu, status) = frontier_runs(s, integrator, dt)?;
        let mut c = s.clone();
        c.sim.timestep_s = dt;
        points.push(FrontierPoint {
            integrator: format!("{integrator:?}").to_lowercase(),
            timestep_s: dt,
            nutation_dt: plant.gyro.nutation_rad_s * dt,
            within_bound: Plant::new(&c.resolve().plant).is_ok(),
            drift_error_rel: std::array::from_fn(|k| {
                drift[k].map(|d| (d - reference[k]).abs() / reference[k].abs())
            }),
            drift_deg_per_h: drift,
            cpu_s_per_sim_s: cpu,
            status,
        });
    }
    let good = |p: &FrontierPoint| {
        p.integrator == "rk4"
            && p.drift_error_rel.iter().all(|e| e.is_some_and(|e| e <= DRIFT_TOLERANCE_REL))
    };
    let chosen =
        points.iter().filter(|p| p.within_bound && good(p)).map(|p| p.timestep_s).reduce(f64::max);
    let past =
        points.iter().filter(|p| !p.within_bound && good(p)).map(|p| p.timestep_s).reduce(f64::max);
    let limited_by = match (chosen, past) {
        (Some(_), Some(p)) => format!(
            "the ω·dt ≤ 0.5 bound: past it RK4 still meets the tolerance up to {} ms",
            1e3 * p
        ),
        (Some(_), None) => "the accuracy: the next timestep misses the tolerance".to_string(),
        (None, _) => "the accuracy: no RK4 timestep of the grid meets the tolerance".to_string(),
    };
    Ok(FrontierReport {
        scenario: s.name.clone(),
        duration_s: s.sim.duration_s,
        phases_deg: FRONTIER_PHASES_DEG,
        reference_timestep_s: reference_dt_s,
        reference_drift_deg_per_h: reference,
        reference_cpu_s_per_sim_s: ref_cpu,
        tolerance_rel: DRIFT_TOLERANCE_REL,
        points,
        chosen_timestep_s: chosen,
        limited_by,
    })
}

impl BenchReport {
    /// The human table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "bench: {} — {} at dt = {} s (ω_n·dt = {:.3}), {} s simulated per variant, median of {} reps\n\n",
            self.scenario,
            self.integrator,
            self.timestep_s,
            self.nutation_dt,
            self.duration_s,
            self.reps
        );
        out += &format!(
            "{:<30} {:>12} {:>9} {:>12} {:>14} {:>12} {:>12}\n",
            "variant",
            "CPU µs/step",
            "÷ (a)",
            "wall µs/step",
            "sim s/wall s",
            "paired CPU",
            "paired wall"
        );
        // "÷ (a)" is the ratio of the medians shown beside it; "paired" the median of each
        // repetition's own ratio (the variants interleaved, so both saw the same load), which is
        // what the budget and the JSON's ratios are. The two differ when the load changes
        // between repetitions.
        let bare_cpu = self.bare.cpu_us_per_step;
        let row = |name: &str, v: &VariantReport, r: f64, rw: f64| {
            format!(
                "{name:<30} {:>12.3} {:>9.3} {:>12.3} {:>14.1} {:>12.3} {:>12.3}\n",
                v.cpu_us_per_step,
                v.cpu_us_per_step / bare_cpu,
                v.us_per_step,
                v.sim_s_per_wall_s,
                r,
                rw
            )
        };
        out += &row("(a) bare mj_step", &self.bare, 1.0, 1.0);
        out += &row(
            "(b) rig loop, no recording",
            &self.rig,
            self.ratio_rig_over_bare,
            self.ratio_rig_over_bare_wall,
        );
        out += &row(
            "(c) rig loop, recording",
            &self.recording,
            self.ratio_recording_over_bare,
            self.ratio_recording_over_bare_wall,
        );
        match (&self.simplified, self.ratio_simplified_over_bare) {
            (Some(v), Some(r)) => {
                out += &row(
                    "(d) simplified ODE (own step)",
                    v,
                    r,
                    self.bare.sim_s_per_wall_s / v.sim_s_per_wall_s,
                )
            }
            _ => {
                out += &format!(
                    "{:<34} missing: {}\n",
                    "(d) simplified ODE",
                    self.simplified_missing.as_deref().unwrap_or("")
                )
            }
        }
        out += "÷ (a): ratio of the CPU medians; paired: median over the repetitions of each one's ratio to (a) (the budget's)\n";
        out += &format!(
            "\nset-up (model load + reset), once per run: {:.2} ms; load average {:.2} → {:.2} on {} CPUs\n",
            1e3 * self.setup_s,
            self.load_average[0],
            self.load_average[1],
            std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0)
        );
        if let Some(p) = &self.parallel {
            out += &format!(
                "{} runs: sequential {:.3} s, on {} threads {:.3} s → speed-up {:.2}× ({:.2} of {}×; load average {:.2} before)\n",
                p.runs,
                p.sequential_wall_s,
                p.threads,
                p.parallel_wall_s,
                p.speedup,
                p.efficiency,
                p.threads,
                p.load_average
            );
        }
        out += &format!(
            "recording over the rig loop (c/b, CPU): {:.3}\n",
            self.ratio_recording_over_rig
        );
        let b = &self.budget;
        let ok = |x: bool| if x { "ok" } else { "OVER" };
        out += &format!(
            "budget: b/a {:.3} (limit {}) {}; c/a {:.3} (limit {}) {}; {} s run (projected, recording) {:.1} s (limit {} s) {}",
            self.ratio_rig_over_bare,
            b.rig_over_bare_max,
            ok(b.rig_ok),
            self.ratio_recording_over_bare,
            b.recording_over_bare_max,
            ok(b.recording_ok),
            INTEGRAL_RUN_SIM_S,
            b.integral_run_projected_wall_s,
            b.integral_run_wall_max_s,
            ok(b.integral_run_ok)
        );
        if let (Some(p), Some(x)) = (&self.parallel, b.two_job_ok) {
            out += &format!(
                "; {}-job speed-up {:.2} (at least {:.1}) {}",
                p.threads,
                p.speedup,
                b.two_job_speedup_min * p.threads as f64 / 2.0,
                ok(x)
            );
        }
        out += "\n";
        out += &self.speedup.table();
        if let Some(f) = &self.frontier {
            out += &f.table();
        }
        if let Some(rows) = &self.scaling {
            out += "\nscaling of the rig loop (b), median wall and CPU time:\n";
            out += &format!(
                "{:>12} {:>12} {:>10} {:>10} {:>10} {:>12}\n",
                "sim s", "dt s", "steps", "wall s", "CPU s", "CPU µs/step"
            );
            for r in rows {
                out += &format!(
                    "{:>12} {:>12} {:>10} {:>10.3} {:>10.3} {:>12.3}\n",
                    r.duration_s, r.timestep_s, r.steps, r.wall_s, r.cpu_s, r.cpu_us_per_step
                );
            }
        }
        out
    }
}

/// "−5.2124" or "—".
fn opt(x: Option<f64>, prec: usize) -> String {
    x.map(|v| format!("{v:.prec$}")).unwrap_or_else(|| "—".to_string())
}

impl SpeedupReport {
    /// The speed-up lines of the human table.
    pub fn table(&self) -> String {
        let row = |name: &str, c: &ConfigReport| {
            format!(
                "  {name:<10} dt {:>6.4} ms  {:>9} steps  wall {:>8.3} s  CPU {:>8.3} s  drift {} deg/h  ({})\n",
                1e3 * c.timestep_s,
                c.steps,
                c.wall_s,
                c.cpu_s,
                opt(c.drift_deg_per_h, 5),
                c.configuration
            )
        };
        let mut out = format!(
            "\nspeed-up of the main job ({}, {} s simulated, recording):\n",
            self.scenario, self.duration_s
        );
        out += &row("reference", &self.reference);
        out += &row("rig", &self.new);
        out += &format!(
            "  speedup_vs_reference {:.2}× wall, {:.2}× CPU; drift difference {} deg/h ({}) — drifts {}; goal ≥ {GOAL_SPEEDUP}× with equal drifts: {}\n",
            self.speedup_wall,
            self.speedup_cpu,
            opt(self.drift_diff_deg_per_h, 5),
            self.drift_diff_rel
                .map(|r| format!("{:+.3}%", 100.0 * r))
                .unwrap_or_else(|| "—".into()),
            if self.drift_equal { "equal" } else { "DIFFER" },
            if self.goal_met { "met" } else { "not met" }
        );
        out
    }
}

impl FrontierReport {
    /// The frontier table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "\naccuracy/cost frontier ({}, {} s per run, Δ = 0 and 90°; reference RK4 at {} ms: {:.5} / {:.5} deg/h, {:.4} CPU s per sim s):\n",
            self.scenario,
            self.duration_s,
            1e3 * self.reference_timestep_s,
            self.reference_drift_deg_per_h[0],
            self.reference_drift_deg_per_h[1],
            self.reference_cpu_s_per_sim_s
        );
        out += &format!(
            "{:<9} {:>7} {:>7} {:>7} {:>11} {:>11} {:>10} {:>10} {:>12}  status\n",
            "integr.",
            "dt ms",
            "ω_n·dt",
            "bound",
            "drift Δ=0",
            "drift Δ=90",
            "err Δ=0",
            "err Δ=90",
            "CPU s/sim s"
        );
        let pct =
            |e: Option<f64>| e.map(|e| format!("{:.4}%", 100.0 * e)).unwrap_or_else(|| "—".into());
        for p in &self.points {
            out += &format!(
                "{:<9} {:>7.4} {:>7.3} {:>7} {:>11} {:>11} {:>10} {:>10} {:>12.4}  {}\n",
                p.integrator,
                1e3 * p.timestep_s,
                p.nutation_dt,
                if p.within_bound { "inside" } else { "past" },
                opt(p.drift_deg_per_h[0], 5),
                opt(p.drift_deg_per_h[1], 5),
                pct(p.drift_error_rel[0]),
                pct(p.drift_error_rel[1]),
                p.cpu_s_per_sim_s,
                p.status
            );
        }
        out += &format!(
            "largest RK4 timestep inside the bound with both errors ≤ {}%: {}; limited by {}\n",
            100.0 * self.tolerance_rel,
            self.chosen_timestep_s
                .map(|d| format!("{} ms", 1e3 * d))
                .unwrap_or_else(|| "none".into()),
            self.limited_by
        );
        out
    }
}

/// The directional gyro's bench, as its `Instrument::bench` gives it.
pub struct GyroBench;

impl Bench for GyroBench {
    fn run(&self, s: &Scenario, o: &BenchOptions) -> Result<Report, RigError> {
        let r = run(s, o)?;
        Ok(Report {
            json: serde_json::to_string(&r).expect("bench report serialises"),
            table: r.table(),
        })
    }
}
