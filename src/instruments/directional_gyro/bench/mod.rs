//! The directional gyro's `rig bench`: the rig's cost against MuJoCo's own step, measured in one process and one run,
//! on the same model, timestep and integrator.
//!
//! Variants, each over the same scenario and the same number of steps:
//! - (a) **bare**: `mj_step` only, on a `Plant` built from the scenario and reset, with no
//!   controller, no deck drive, no observation and no logging — MuJoCo's floor for this model;
//! - (b) **rig**: [`crate::instruments::directional_gyro::pipeline::run`] without recording and without an output directory;
//! - (c) **recording**: [`crate::instruments::directional_gyro::pipeline::run`] writing the `.rrd` and summary at the scenario's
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
//! - **speed-up against the reference** ([`mod@speedup`]): the main job's scenario (`paper-integral`)
//!   in the earlier configuration ([`crate::instruments::directional_gyro::physics::engine::Engine::REFERENCE`]: the whole MJCF with geoms and sensor
//!   stage, RK4 at 2.5 ms, the controller reading last step's `sensordata`) against the rig's
//!   default ([`crate::instruments::directional_gyro::physics::engine::Engine::LEAN`] at the scenario's shipped timestep), both recording, with both
//!   drifts;
//! - **the accuracy/cost frontier** (`--frontier`, [`mod@frontier`]): the drift at Δ = 0 and 90°
//!   against a converged reference (RK4, dt = 0.5 ms) for RK4 and the implicit integrator at
//!   several timesteps, with the CPU cost per simulated second; the shipped timesteps are the
//!   largest that keep both errors ≤ 0.3% inside the ω·dt bound.
//!
//! One concept per file: [`loops`] (the timed variants), [`report`] (their interleaving over
//! the repetitions and the report), [`budget`] (the speed budget), [`mod@speedup`] (the main job
//! against its reference configuration), [`mod@frontier`] (the accuracy/cost frontier),
//! [`mod@scaling`] (the rig loop against duration and timestep), [`table`] (the human table) and
//! [`cells`] (what its tables share).
//! The clocks, medians, paired ratios and the parallel line are the shared bench's
//! (`crate::instrument::bench`).

pub mod budget;
pub mod cells;
pub mod frontier;
pub mod loops;
pub mod report;
pub mod scaling;
pub mod speedup;
pub mod table;

pub use crate::instrument::bench::{
    ParallelReport, VariantReport, load_average, n_steps, parallel_jobs,
};
pub use budget::{
    BUDGET_INTEGRAL_RUN_WALL_S, BUDGET_RECORDING_OVER_BARE, BUDGET_RIG_OVER_BARE,
    BUDGET_TWO_JOB_SPEEDUP, BudgetReport, INTEGRAL_RUN_SIM_S,
};
pub use frontier::{
    FRONTIER_GRID, FRONTIER_PHASES_DEG, FRONTIER_REFERENCE_DT_S, FrontierPoint, FrontierReport,
    frontier,
};
pub use loops::{
    SIMPLIFIED_MISSING, bare_loop, n_runs, rig_loop, setup_time, simplified_loop, timed_run,
    with_duration,
};
pub use report::{BenchReport, GyroBench, run};
pub use scaling::{ScalingRow, scaling};
pub use speedup::{
    ConfigReport, DRIFT_TOLERANCE_ABS_DEG_PER_H, DRIFT_TOLERANCE_REL, GOAL_SPEEDUP,
    REFERENCE_TIMESTEP_S, SpeedupReport, drifts_equal, main_job_scenario, speedup,
};
