//! How to benchmark (`rig bench`'s flags).

/// Default simulated time per variant and repetition (s): 30 000 steps at dt = 2 ms.
pub const DEFAULT_DURATION_S: f64 = 60.0;
/// Default number of repetitions.
pub const DEFAULT_REPS: usize = 5;

/// How to benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Repetitions of each timed variant (default [`DEFAULT_REPS`]).
    pub reps: usize,
    /// Simulated time per variant and repetition (s); overrides the scenario's `sim.duration_s`
    /// (default [`DEFAULT_DURATION_S`]).
    pub duration_s: f64,
    /// Also time N runs on N threads against N sequential runs (default on).
    pub parallel: bool,
    /// Also measure the rig loop against duration and timestep (the directional gyro's
    /// `bench::scaling`; default off).
    pub scaling: bool,
    /// Also measure the instrument's accuracy/cost frontier against the timestep (default off:
    /// it takes from seconds to about a minute of CPU).
    pub frontier: bool,
    /// Simulated time of the directional gyro's speed-up runs (s); `None` (default):
    /// `duration_s`. The main job's own length is 10 200 s.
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
