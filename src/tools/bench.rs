//! `rig bench`: the rig's cost against MuJoCo's own step, measured in one process and one run,
//! on the same model, timestep and integrator.
//!
//! Variants, each over the same scenario and the same number of steps:
//! - (a) **bare**: `mj_step` only, on a `Plant` built from the scenario and reset, with no
//!   controller, no deck drive, no observation and no logging — MuJoCo's floor for this model;
//! - (b) **rig**: [`experiment::run`] without recording and without an output directory;
//! - (c) **recording**: [`experiment::run`] writing the `.rrd` and summary at the scenario's
//!   `record_hz` into a temporary directory (removed afterwards);
//! - (d) **simplified**: the simplified-ODE model of the same scenario ([`simplified_loop`]),
//!   compared per simulated second (its step is its own).
//!
//! The variants are interleaved inside every repetition (and their order rotates from one
//! repetition to the next) so that a slow drift of the shared machine's load hits all of them
//! alike; every figure is the median over repetitions, and a ratio is the median of the
//! per-repetition ratios. (b) and (c) are timed around the whole `experiment::run` call, model
//! loading and summary included; (a) times only its stepping loop, so the ratios are upper
//! bounds of the rig's overhead. An extra line runs two independent (b) runs sequentially and
//! then on two threads, for the sweep speed-up.

use crate::base::error::RigError;
use crate::experiment::{self, RunOptions};
use crate::motion::DeckMotion;
use crate::physics::plant::Plant;
use crate::config::scenario::Scenario;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Default simulated time per variant and repetition (s): 30 000 steps at dt = 2 ms.
pub const DEFAULT_DURATION_S: f64 = 60.0;
/// Default number of repetitions.
pub const DEFAULT_REPS: usize = 5;
/// Simulated time of `rig run --mode integral`: two Schuler periods, 2 × 5064 s.
pub const INTEGRAL_RUN_SIM_S: f64 = 10_128.0;

/// The speed budget the rig is held to: the rig loop within 10% of the bare step, recording
/// within 25%, the main job under a minute, two sweep jobs at ≥ 1.8× one.
pub const BUDGET_RIG_OVER_BARE: f64 = 1.10;
pub const BUDGET_RECORDING_OVER_BARE: f64 = 1.25;
pub const BUDGET_INTEGRAL_RUN_WALL_S: f64 = 60.0;
pub const BUDGET_TWO_JOB_SPEEDUP: f64 = 1.8;

/// How to benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    pub reps: usize,
    /// Simulated time per variant and repetition (s); overrides the scenario's `sim.duration_s`.
    pub duration_s: f64,
    /// Also time two runs on two threads against two sequential runs.
    pub parallel: bool,
    /// Also measure the rig loop against duration and timestep ([`scaling`]).
    pub scaling: bool,
}

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions { reps: DEFAULT_REPS, duration_s: DEFAULT_DURATION_S, parallel: true, scaling: false }
    }
}

/// CPU time of the whole process, all its threads (rerun's included), in seconds.
pub fn process_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Wall and process-CPU clocks started together.
struct Clock {
    wall: Instant,
    cpu_s: f64,
}

impl Clock {
    fn start() -> Clock {
        Clock { cpu_s: process_cpu_s(), wall: Instant::now() }
    }
    /// (wall, cpu) seconds since start.
    fn stop(&self) -> (f64, f64) {
        let wall = self.wall.elapsed().as_secs_f64();
        (wall, process_cpu_s() - self.cpu_s)
    }
}

/// One timed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub steps: u64,
    pub sim_s: f64,
    pub wall_s: f64,
    /// Process CPU time over the same interval (s): insensitive to other users of the machine.
    pub cpu_s: f64,
}

impl Timing {
    /// Wall µs per step.
    pub fn us_per_step(&self) -> f64 {
        1e6 * self.wall_s / self.steps as f64
    }
    /// CPU µs per step.
    pub fn cpu_us_per_step(&self) -> f64 {
        1e6 * self.cpu_s / self.steps as f64
    }
    /// Simulated seconds per wall second.
    pub fn sim_per_wall(&self) -> f64 {
        self.sim_s / self.wall_s
    }
}

/// Number of MuJoCo steps of a scenario: the same rule as `experiment::run`
/// (`tests/bench.rs` checks that both loops step the same count).
pub fn n_steps(s: &Scenario) -> u64 {
    (s.sim.duration_s / s.sim.timestep_s).round() as u64
}

/// Plant built from the scenario and reset onto its deck trajectory at t = 0.
fn reset_plant(s: &Scenario) -> Result<Plant, RigError> {
    let mut plant = Plant::new(s)?;
    plant.reset(&DeckMotion::from_scenario(s));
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
    let dir = if record { Some(temp_out_dir("rec")?) } else { None };
    let opts = RunOptions { out_dir: dir.clone(), record, live: None, progress: false, plots: false };
    let clock = Clock::start();
    let out = experiment::run(s, &opts);
    let (wall_s, cpu_s) = clock.stop();
    if let Some(d) = &dir {
        let _ = std::fs::remove_dir_all(d);
    }
    let sum = out?.summary;
    if sum.diverged {
        return Err(RigError::other(format!("bench: the rig loop of {} diverged at {:?} s", s.name, sum.diverged_at_s)));
    }
    Ok(Timing { steps: sum.steps, sim_s: sum.sim_time_s, wall_s, cpu_s })
}

/// Why (d) is missing, while it is.
pub const SIMPLIFIED_MISSING: &str = "the simplified-ODE model did not run";

/// (d) The simplified-ODE model of the same scenario ([`crate::theory::simplified::run`]), over the
/// same simulated time. It has its own, larger step, so (d) is compared per simulated second,
/// not per step. `Option` so that a build without the model reports (d) as missing.
pub fn simplified_loop(s: &Scenario) -> Option<Result<Timing, RigError>> {
    let clock = Clock::start();
    let out = crate::theory::simplified::run(s);
    let (wall_s, cpu_s) = clock.stop();
    // simplified::run integrates round(duration / dt) steps of its dt: the duration, to rounding.
    Some(Ok(Timing { steps: out.steps, sim_s: s.sim.duration_s, wall_s, cpu_s }))
}

/// Two independent (b) runs, one after the other and then on two threads: (sequential, parallel)
/// wall time (s).
pub fn two_runs(s: &Scenario) -> Result<(f64, f64), RigError> {
    let t = Instant::now();
    rig_loop(s, false)?;
    rig_loop(s, false)?;
    let seq = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (r1, r2) = std::thread::scope(|sc| {
        let h1 = sc.spawn(|| rig_loop(s, false));
        let h2 = sc.spawn(|| rig_loop(s, false));
        (h1.join(), h2.join())
    });
    let par = t.elapsed().as_secs_f64();
    for r in [r1, r2] {
        r.map_err(|_| RigError::other("bench: a parallel run panicked"))??;
    }
    Ok((seq, par))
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
        c.validate().map_err(|e| RigError::input(format!("rig bench --scaling: timestep {step} s: {e}")))?;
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

/// Median of a non-empty list (mean of the middle two for an even count).
pub fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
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

/// The sweep proxy: two runs on two threads against the same two runs in sequence.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParallelReport {
    pub threads: usize,
    pub runs: usize,
    pub sequential_wall_s: f64,
    pub parallel_wall_s: f64,
    /// sequential / parallel (median over repetitions); 2 is perfect scaling.
    pub speedup: f64,
}

/// The speed budget and whether this measurement meets it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BudgetReport {
    pub rig_over_bare_max: f64,
    pub recording_over_bare_max: f64,
    /// Projected time of a 10 128 s run at this timestep with recording on an unloaded core:
    /// c's CPU µs/step × 10 128 s / dt (the integral run itself is `rig run --mode integral`).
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
    /// `rig bench --scaling` only.
    pub scaling: Option<Vec<ScalingRow>>,
}

/// The scenario with its duration replaced, validated like a `--set sim.duration_s=…`.
pub fn with_duration(s: &Scenario, duration_s: f64) -> Result<Scenario, RigError> {
    let mut s = s.clone();
    s.sim.duration_s = duration_s;
    s.validate().map_err(|e| RigError::input(format!("rig bench --duration-s {duration_s}: {e}")))?;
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
    /// (sequential, parallel) wall time of two runs per repetition (s).
    par: Vec<(f64, f64)>,
}

/// Times the variants, interleaved inside every repetition with a rotating order.
fn measure(s: &Scenario, opts: &BenchOptions) -> Result<Measured, RigError> {
    let mut t: [Vec<Timing>; VARIANTS] = Default::default();
    let mut setup = Vec::new();
    let mut par: Vec<(f64, f64)> = Vec::new();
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
            par.push(two_runs(s)?);
        }
    }
    Ok(Measured { t, setup, par })
}

/// Runs the benchmark on a scenario (its duration replaced by `opts.duration_s`).
pub fn run(scenario: &Scenario, opts: &BenchOptions) -> Result<BenchReport, RigError> {
    if opts.reps == 0 {
        return Err(RigError::input("--reps 0: need at least 1 repetition"));
    }
    let s = with_duration(scenario, opts.duration_s)?;
    let load0 = load_average();
    // Warm-up: page in the library and the model once before timing anything.
    // (1000 steps; the bare loop needs no validated scenario: settle_s does not apply to it.)
    let mut warm = s.clone();
    warm.sim.duration_s = (warm.sim.timestep_s * 1000.0).min(warm.sim.duration_s);
    bare_loop(&warm)?;

    let Measured { t, setup, par } = measure(&s, opts)?;
    // Per simulated second: for (b) and (c) — same steps, same sim time as (a) — this is the
    // ratio of µs per step; for (d), whose step differs, it is the ratio that means something.
    let cpu_per_sim = |x: &Timing| x.cpu_s / x.sim_s;
    let wall_per_sim = |x: &Timing| x.wall_s / x.sim_s;
    let ratio = |k: usize| median(&(0..opts.reps).map(|r| cpu_per_sim(&t[k][r]) / cpu_per_sim(&t[0][r])).collect::<Vec<_>>());
    let ratio_wall =
        |k: usize| median(&(0..opts.reps).map(|r| wall_per_sim(&t[k][r]) / wall_per_sim(&t[0][r])).collect::<Vec<_>>());
    let (bare, rig, recording) = (VariantReport::from(&t[0]), VariantReport::from(&t[1]), VariantReport::from(&t[2]));
    let have_simplified = t[3].len() == opts.reps;
    let simplified = have_simplified.then(|| VariantReport::from(&t[3]));
    let parallel = (!par.is_empty()).then(|| ParallelReport {
        threads: 2,
        runs: 2,
        sequential_wall_s: median(&par.iter().map(|p| p.0).collect::<Vec<_>>()),
        parallel_wall_s: median(&par.iter().map(|p| p.1).collect::<Vec<_>>()),
        speedup: median(&par.iter().map(|p| p.0 / p.1).collect::<Vec<_>>()),
    });
    let (rb, cb) = (ratio(1), ratio(2));
    let projected = recording.cpu_us_per_step * 1e-6 * (INTEGRAL_RUN_SIM_S / s.sim.timestep_s).round();
    let plant = Plant::new(&s)?;
    let scaling = if opts.scaling { Some(scaling(&s, opts.reps)?) } else { None };
    Ok(BenchReport {
        scaling,
        scenario: s.name.clone(),
        integrator: format!("{:?}", s.sim.integrator).to_lowercase(),
        timestep_s: s.sim.timestep_s,
        nutation_dt: plant.gyro.nutation_rad_s * s.sim.timestep_s,
        duration_s: s.sim.duration_s,
        reps: opts.reps,
        setup_s: median(&setup),
        budget: BudgetReport {
            rig_over_bare_max: BUDGET_RIG_OVER_BARE,
            recording_over_bare_max: BUDGET_RECORDING_OVER_BARE,
            integral_run_projected_wall_s: projected,
            integral_run_wall_max_s: BUDGET_INTEGRAL_RUN_WALL_S,
            two_job_speedup_min: BUDGET_TWO_JOB_SPEEDUP,
            rig_ok: rb <= BUDGET_RIG_OVER_BARE,
            recording_ok: cb <= BUDGET_RECORDING_OVER_BARE,
            integral_run_ok: projected < BUDGET_INTEGRAL_RUN_WALL_S,
            two_job_ok: parallel.as_ref().map(|p| p.speedup >= BUDGET_TWO_JOB_SPEEDUP),
        },
        bare,
        rig,
        recording,
        simplified,
        simplified_missing: (!have_simplified).then(|| SIMPLIFIED_MISSING.to_string()),
        ratio_rig_over_bare: rb,
        ratio_recording_over_bare: cb,
        ratio_simplified_over_bare: have_simplified.then(|| ratio(3)),
        ratio_rig_over_bare_wall: ratio_wall(1),
        ratio_recording_over_bare_wall: ratio_wall(2),
        load_average: [load0, load_average()],
        parallel,
    })
}

impl BenchReport {
    /// The human table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "bench: {} — {} at dt = {} s (ω_n·dt = {:.3}), {} s simulated per variant, median of {} reps\n\n",
            self.scenario, self.integrator, self.timestep_s, self.nutation_dt, self.duration_s, self.reps
        );
        out += &format!(
            "{:<30} {:>12} {:>12} {:>14} {:>12} {:>12}\n",
            "variant", "CPU µs/step", "wall µs/step", "sim s/wall s", "÷ bare CPU", "÷ bare wall"
        );
        let row = |name: &str, v: &VariantReport, r: f64, rw: f64| {
            format!(
                "{name:<30} {:>12.3} {:>12.3} {:>14.1} {:>12.3} {:>12.3}\n",
                v.cpu_us_per_step, v.us_per_step, v.sim_s_per_wall_s, r, rw
            )
        };
        out += &row("(a) bare mj_step", &self.bare, 1.0, 1.0);
        out += &row("(b) rig loop, no recording", &self.rig, self.ratio_rig_over_bare, self.ratio_rig_over_bare_wall);
        out += &row(
            "(c) rig loop, recording",
            &self.recording,
            self.ratio_recording_over_bare,
            self.ratio_recording_over_bare_wall,
        );
        match (&self.simplified, self.ratio_simplified_over_bare) {
            (Some(v), Some(r)) => {
                out += &row("(d) simplified ODE (own step)", v, r, self.bare.sim_s_per_wall_s / v.sim_s_per_wall_s)
            }
            _ => out += &format!("{:<34} missing: {}\n", "(d) simplified ODE", self.simplified_missing.as_deref().unwrap_or("")),
        }
        out += &format!(
            "\nset-up (model load + reset), once per run: {:.2} ms; load average {:.2} → {:.2} on {} CPUs\n",
            1e3 * self.setup_s,
            self.load_average[0],
            self.load_average[1],
            std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0)
        );
        if let Some(p) = &self.parallel {
            out += &format!(
                "2 runs: sequential {:.3} s, on 2 threads {:.3} s → speed-up {:.2}×\n",
                p.sequential_wall_s, p.parallel_wall_s, p.speedup
            );
        }
        let b = &self.budget;
        let ok = |x: bool| if x { "ok" } else { "OVER" };
        out += &format!(
            "budget: b/a {:.3} ≤ {} {}; c/a {:.3} ≤ {} {}; {} s run (projected, recording) {:.1} s < {} s {}",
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
            out += &format!("; 2-job speed-up {:.2} ≥ {} {}", p.speedup, b.two_job_speedup_min, ok(x));
        }
        out += "\n";
        if let Some(rows) = &self.scaling {
            out += "\nscaling of the rig loop (b), median wall and CPU time:\n";
            out += &format!("{:>12} {:>12} {:>10} {:>10} {:>10} {:>12}\n", "sim s", "dt s", "steps", "wall s", "CPU s", "CPU µs/step");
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
