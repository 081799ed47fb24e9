//! The directional gyro's speed budget, and whether a measurement meets it.

use crate::instrument::bench::{ParallelReport, RIG_OVER_BARE_MAX};
use serde::Serialize;

/// Simulated time of `rig run --mode integral` (`scenarios/paper-integral.toml`): 10 200 s,
/// a little more than two Schuler periods (2 × 5063.5 s).
pub const INTEGRAL_RUN_SIM_S: f64 = 10_200.0;

/// The speed budget the rig is held to: the rig loop within 3% of the bare step (every instrument's), recording
/// within 25%, the main job under a minute, two sweep jobs at ≥ 1.8× one.
pub const BUDGET_RIG_OVER_BARE: f64 = RIG_OVER_BARE_MAX;
pub const BUDGET_RECORDING_OVER_BARE: f64 = 1.25;
pub const BUDGET_INTEGRAL_RUN_WALL_S: f64 = 60.0;
pub const BUDGET_TWO_JOB_SPEEDUP: f64 = 1.8;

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

pub fn budget_report(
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
