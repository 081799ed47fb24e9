//! An instrument's bench (`rig bench`): its rig loop timed against the bare MuJoCo step of its
//! own model, with its other variants, in one process and one run; and the clocks, timings and
//! medians every bench shares.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::report::BenchReport;
use std::time::Instant;

/// Default simulated time per variant and repetition (s): 30 000 steps at dt = 2 ms.
pub const DEFAULT_DURATION_S: f64 = 60.0;
/// Default number of repetitions.
pub const DEFAULT_REPS: usize = 5;

/// How to benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Repetitions of each timed variant (default [`DEFAULT_REPS`]).
    pub reps: usize,
    /// Simulated time per variant and repetition (s); overrides the scenario's `sim.duration_s`.
    pub duration_s: f64,
    /// Also time two runs on two threads against two sequential runs.
    pub parallel: bool,
    /// Also measure the rig loop against duration and timestep (the directional gyro's `bench::scaling`).
    pub scaling: bool,
    /// Also measure the accuracy/cost frontier (the directional gyro's `bench::frontier`; about a minute of CPU).
    pub frontier: bool,
    /// Simulated time of the speed-up runs (s); `None`: `duration_s`. The main job's own
    /// length is 10 200 s.
    pub speedup_duration_s: Option<f64>,
}

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions {
            reps: DEFAULT_REPS,
            duration_s: DEFAULT_DURATION_S,
            parallel: true,
            scaling: false,
            frontier: false,
            speedup_duration_s: None,
        }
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
pub struct Clock {
    wall: Instant,
    cpu_s: f64,
}

impl Clock {
    /// Starts the clocks now.
    pub fn start() -> Clock {
        Clock { cpu_s: process_cpu_s(), wall: Instant::now() }
    }
    /// (wall, cpu) seconds since start.
    pub fn stop(&self) -> (f64, f64) {
        let wall = self.wall.elapsed().as_secs_f64();
        (wall, process_cpu_s() - self.cpu_s)
    }
}

/// One timed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub sim_s: f64,
    /// Wall time (s).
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

/// Median of a non-empty list (mean of the middle two for an even count).
pub fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// An instrument's bench.
pub trait Bench: Sync {
    /// Benches the scenario: every variant, interleaved over the repetitions.
    fn run(&self, s: &Scenario, o: &BenchOptions) -> Result<BenchReport, RigError>;
}
