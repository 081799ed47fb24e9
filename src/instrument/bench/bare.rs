//! The bare loop (a) of a bench: `mj_step` only, `n` times, on the process's clocks.

use crate::base::clock::{Clock, Timing};
use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::scenario::n_steps;

/// Times `n` calls of `step` (one `mj_step` of an instrument's plant); the simulated time is
/// `n·dt_s`, as the instruments' pipelines count it.
pub fn time_steps(n: u64, dt_s: f64, mut step: impl FnMut()) -> Timing {
    let clock = Clock::start();
    for _ in 0..n {
        step();
    }
    let (wall_s, cpu_s) = clock.stop();
    Timing { steps: n, sim_s: n as f64 * dt_s, wall_s, cpu_s }
}

/// (a) on an instrument's `plant`, built from `s` and reset: `n_steps(s)` calls of `step` (its
/// `mj_step`) of `dt_s` each, and an error when `healthy` says the state diverged.
pub fn bare_loop_of<P>(
    s: &Scenario,
    mut plant: P,
    dt_s: f64,
    step: fn(&mut P),
    healthy: fn(&P) -> bool,
) -> Result<Timing, RigError> {
    let t = time_steps(n_steps(s), dt_s, || step(&mut plant));
    if !healthy(&plant) {
        return Err(RigError::other(format!("bench: the bare loop of {} diverged", s.name)));
    }
    Ok(t)
}
