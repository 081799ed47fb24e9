//! The sweep proxy of a bench: N independent rig runs one after the other and then on N
//! threads (as `rig sweep --jobs N` runs its points), and the machine's load beside it.

use crate::base::error::RigError;
use crate::instrument::bench::stats::median;
use serde::Serialize;
use std::time::Instant;

/// `n` independent runs of `one`, one after the other and then on `n` threads: (sequential,
/// parallel) wall time (s).
pub fn n_runs<T: Send>(
    n: usize,
    one: impl Fn() -> Result<T, RigError> + Sync,
) -> Result<(f64, f64), RigError> {
    let t = Instant::now();
    for _ in 0..n {
        one()?;
    }
    let seq = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let results: Vec<_> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..n).map(|_| sc.spawn(&one)).collect();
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

/// The sweep proxy: N runs on N threads (N = the machine's cores) against the same N runs in
/// sequence.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParallelReport {
    /// Threads of the parallel line ([`parallel_jobs`]).
    pub threads: usize,
    /// Runs in each line.
    pub runs: usize,
    /// Wall time of the runs in sequence (s), median over repetitions.
    pub sequential_wall_s: f64,
    /// Wall time of the runs on the threads (s), median over repetitions.
    pub parallel_wall_s: f64,
    /// sequential / parallel (median over repetitions); N is perfect scaling.
    pub speedup: f64,
    /// speedup / N (the goal is ≥ 0.9 on idle cores).
    pub efficiency: f64,
    /// 1-minute load average before the parallel runs (other users' work shares the cores).
    pub load_average: f64,
}

impl ParallelReport {
    /// Its line of a bench's human table.
    pub fn line(&self) -> String {
        format!(
            "{} runs: sequential {:.3} s, on {} threads {:.3} s → speed-up {:.2}× ({:.2} of {}×; load average {:.2} before)\n",
            self.runs,
            self.sequential_wall_s,
            self.threads,
            self.parallel_wall_s,
            self.speedup,
            self.efficiency,
            self.threads,
            self.load_average
        )
    }
}

/// The report of the (sequential, parallel) wall times of each repetition ([`n_runs`] with
/// [`parallel_jobs`] runs); `None` when none was measured.
pub fn parallel_report(par: &[(f64, f64)], load: f64) -> Option<ParallelReport> {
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
