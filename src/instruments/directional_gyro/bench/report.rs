//! The directional gyro's bench: its variants interleaved over the repetitions with a rotating
//! order, and everything `rig bench` reports of it.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::interleave::order;
use crate::instrument::bench::{
    Bench, BenchOptions, ParallelReport, Timing, VariantReport, load_average, median,
    parallel_jobs, parallel_report, ratio_to_bare,
};
use crate::instrument::report::BenchReport as Report;
use crate::instruments::directional_gyro::bench::budget::{
    BudgetReport, INTEGRAL_RUN_SIM_S, budget_report,
};
use crate::instruments::directional_gyro::bench::frontier::{
    FRONTIER_GRID, FRONTIER_REFERENCE_DT_S, FrontierReport, frontier,
};
use crate::instruments::directional_gyro::bench::loops::{
    SIMPLIFIED_MISSING, bare_loop, n_runs, rig_loop, setup_time, simplified_loop, with_duration,
};
use crate::instruments::directional_gyro::bench::scaling::{ScalingRow, scaling};
use crate::instruments::directional_gyro::bench::speedup::{
    SpeedupReport, main_job_scenario, speedup,
};
use crate::instruments::directional_gyro::physics::plant::Plant;
use serde::Serialize;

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
    /// b/a and c/a with (b) and (c) timed around their whole run call (set-up, closed forms,
    /// summary and files included): what a short run pays on top of its loop.
    pub ratio_run_over_bare: f64,
    pub ratio_recording_run_over_bare: f64,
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

/// Number of timed variants: bare, rig, recording, simplified.
const VARIANTS: usize = 4;

/// The raw timings of every repetition.
struct Measured {
    /// Per variant, one timing per repetition (the simplified one may be missing); (b) and
    /// (c) their stepping loops.
    t: [Vec<Timing>; VARIANTS],
    /// (a), and (b) and (c) timed around their whole run call, per repetition.
    runs: [Vec<Timing>; 3],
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
    let mut runs: [Vec<Timing>; 3] = Default::default();
    let mut setup = Vec::new();
    let mut par: Vec<(f64, f64)> = Vec::new();
    let par_load = load_average();
    for rep in 0..opts.reps {
        for v in order(rep, VARIANTS) {
            match v {
                0 => {
                    let a = bare_loop(s)?;
                    t[0].push(a);
                    runs[0].push(a);
                }
                1 | 2 => {
                    let (stepping, run) = rig_loop(s, v == 2)?;
                    t[v].push(stepping);
                    runs[v].push(run);
                }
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
    Ok(Measured { t, runs, setup, par, par_load })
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
        ratio_run_over_bare: ratio_to_bare(&m.runs, 1, reps, false),
        ratio_recording_run_over_bare: ratio_to_bare(&m.runs, 2, reps, false),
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
