//! A programme's time before it runs (`rig programme list`, `rig programme run --dry-run`):
//! each test's steps — its runs' simulated time over their timestep — at the step rate this
//! rig has now on this machine, measured by a calibration run of the test's first scenario
//! stopped after [`CALIBRATION_CPU_S`] of CPU time: its steps over the CPU time of the thread
//! that ran it (the model, the loop and the motion the test's runs step, at their cost per
//! step, whatever else the machine runs; the calibration's start-up — parsing, building the
//! model — counted in, as each run has one). The wall time assumes a thread a core.

use super::spec::Test;
use crate::base::error::RigError;
use crate::base::monitor::Monitor;
use crate::instrument::RunOptions;
use crate::instrument::bench::process_cpu_s;
use crate::tools::pool::thread_cpu_s;
use std::sync::Arc;

/// CPU time of a calibration run (s): some thousand steps of any instrument, and a listing of
/// a programme of twenty tests in seconds.
pub const CALIBRATION_CPU_S: f64 = 0.25;

/// A test's estimated time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Steps of all its runs.
    pub steps: f64,
    /// The measured step rate (steps per CPU second, one thread).
    pub steps_per_s: f64,
    /// CPU time of all its runs (s).
    pub cpu_s: f64,
    /// The longest of its runs (s): no number of threads makes the test shorter.
    pub longest_s: f64,
    /// Its runs.
    pub runs: usize,
}

impl Estimate {
    /// Wall time on `jobs` threads (s): the CPU time spread over the threads its runs can
    /// use, never below its longest run.
    pub fn wall_s(&self, jobs: usize) -> f64 {
        (self.cpu_s / jobs.min(self.runs).max(1) as f64).max(self.longest_s)
    }
}

/// The estimate of test `t` from a calibration run of its first scenario.
pub fn test(t: &Test) -> Result<Estimate, RigError> {
    let (first, _) = t.scenario(0)?;
    let monitor = Arc::new(Monitor::new());
    let (tx, rx) = std::sync::mpsc::channel::<f64>();
    let watch = {
        let m = monitor.clone();
        // Polls the CPU time the calibrating thread reports (the watch sleeps the while).
        std::thread::spawn(move || {
            let Ok(start) = rx.recv() else { return };
            while !m.stop_requested() {
                std::thread::sleep(std::time::Duration::from_millis(10));
                if process_cpu_s() - start >= CALIBRATION_CPU_S {
                    m.stop("calibration of the step rate");
                }
            }
        })
    };
    let opts = RunOptions { monitor: Some(monitor.clone()), ..RunOptions::default() };
    let cpu0 = thread_cpu_s();
    let _ = tx.send(process_cpu_s());
    let run = crate::instruments::run(&first, &opts);
    let cpu_s = thread_cpu_s() - cpu0;
    // A run shorter than the calibration ends before the watch stops it.
    monitor.stop("calibration done");
    let _ = watch.join();
    let head = run?.summary.head().clone();
    let steps_per_s = head.steps as f64 / cpu_s.max(1e-9);
    let mut steps = Vec::with_capacity(t.members());
    for k in 0..t.members() {
        let (s, _) = t.scenario(k)?;
        steps.push((s.sim.duration_s / head.timestep_s).ceil());
    }
    let total: f64 = steps.iter().sum();
    let longest = steps.iter().cloned().fold(0.0, f64::max);
    Ok(Estimate {
        steps: total,
        steps_per_s,
        cpu_s: total / steps_per_s,
        longest_s: longest / steps_per_s,
        runs: t.members(),
    })
}

/// A duration for people: seconds below two minutes, minutes below two hours, else hours.
pub fn duration_text(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wall time spreads the CPU time over the threads the runs can use, never below the
    /// longest run; durations read in the unit that suits them.
    #[test]
    fn wall_time_and_durations() {
        let e = Estimate { steps: 4e5, steps_per_s: 1e5, cpu_s: 4.0, longest_s: 1.5, runs: 3 };
        assert_eq!(e.wall_s(1), 4.0);
        assert_eq!(e.wall_s(2), 2.0);
        assert_eq!(e.wall_s(8), 1.5, "3 runs on 8 threads: the longest of them");
        assert_eq!(duration_text(42.04), "42.0 s");
        assert_eq!(duration_text(600.0), "10.0 min");
        assert_eq!(duration_text(16200.0), "4.5 h");
    }
}
