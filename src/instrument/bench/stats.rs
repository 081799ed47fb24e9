//! The statistics of a bench: medians over the repetitions, and the paired ratio of a variant
//! to the bare loop (each repetition's own ratio, its variants having run back to back under
//! the same load, then the median of those).

use crate::base::clock::Timing;
use serde::Serialize;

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
    /// Steps of one repetition.
    pub steps: u64,
    /// Simulated time of one repetition (s).
    pub sim_s: f64,
    /// Wall µs per step.
    pub us_per_step: f64,
    /// Process-CPU µs per step (all threads of the process).
    pub cpu_us_per_step: f64,
    /// Simulated seconds per wall second.
    pub sim_s_per_wall_s: f64,
    /// Wall time of one repetition (s).
    pub wall_s: f64,
    /// Wall µs per step of every repetition, in order.
    pub us_per_step_reps: Vec<f64>,
    /// CPU µs per step of every repetition, in order.
    pub cpu_us_per_step_reps: Vec<f64>,
}

impl VariantReport {
    /// The medians of a non-empty list of timings.
    pub fn from(t: &[Timing]) -> VariantReport {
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

/// Per-repetition ratios of variant `k` to the bare loop (variant 0): median of CPU (or wall)
/// time per simulated second. For variants stepping the same steps over the same simulated time
/// as the bare loop this is the ratio of µs per step; for one whose step differs (a simplified
/// model), it is the ratio that means something.
pub fn ratio_to_bare(t: &[Vec<Timing>], k: usize, reps: usize, wall: bool) -> f64 {
    let per_sim = |x: &Timing| {
        if wall { x.wall_s / x.sim_s } else { x.cpu_s / x.sim_s }
    };
    median(&(0..reps).map(|r| per_sim(&t[k][r]) / per_sim(&t[0][r])).collect::<Vec<_>>())
}
