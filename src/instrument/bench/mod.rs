//! An instrument's bench (`rig bench`): its rig loop timed against the bare MuJoCo step of its
//! own model, with its other variants, in one process and one run; and what every bench
//! shares, one algorithm per file: the clocks and timings (`crate::base::clock`, re-exported), the bench's options
//! ([`options`]), the interleaving of the variants over the repetitions ([`interleave`]), the
//! medians and paired ratios ([`stats`]), the sweep proxy on N threads ([`parallel`]), the
//! scenario a bench times ([`scenario`]), the bare loop's timing ([`bare`]), the variants' rows
//! of the human table ([`table`]), the timestep frontier ([`mod@frontier`]), and the bench any
//! instrument gets from its bare loop alone ([`loops`]).

pub mod bare;
pub mod contract;
pub mod frontier;
pub mod interleave;
pub mod loops;
pub mod options;
pub mod parallel;
pub mod scenario;
pub mod stats;
pub mod table;

pub use crate::base::clock::{Clock, LoopTime, Timing, process_cpu_s};
pub use bare::{bare_loop_of, time_steps};
pub use contract::Bench;
pub use frontier::{FrontierPoint, FrontierSpec, TimestepFrontier, frontier};
pub use interleave::order;
pub use loops::{LoopBench, LoopReport, RIG_OVER_BARE_MAX};
pub use options::{BenchOptions, DEFAULT_DURATION_S, DEFAULT_REPS};
pub use parallel::{ParallelReport, load_average, n_runs, parallel_jobs, parallel_report};
pub use scenario::{bench_scenario, n_steps};
pub use stats::{VariantReport, median, ratio_to_bare};
