//! The scenario a bench times: the instrument's own, over the bench's duration.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;

/// Number of MuJoCo steps of a scenario: `round(duration / dt)`, the rule every instrument's
/// pipeline steps by (`tests/bench.rs` checks the loops step the same count).
pub fn n_steps(s: &Scenario) -> u64 {
    (s.sim.duration_s / s.sim.timestep_s).round() as u64
}

/// The scenario with its duration replaced by `duration_s`, validated like a `--set
/// sim.duration_s=…`. With `clamp_settle` a `sim.settle_s` not shorter than the new duration
/// is set to half of it (a bench times steps; a run's estimates need a window, whose length
/// does not change the cost of a step), and without it such a duration is refused.
pub fn bench_scenario(
    s: &Scenario,
    duration_s: f64,
    clamp_settle: bool,
) -> Result<Scenario, RigError> {
    let mut s = s.clone();
    s.sim.duration_s = duration_s;
    if clamp_settle && duration_s.is_finite() && s.sim.settle_s >= duration_s {
        s.sim.settle_s = 0.5 * duration_s;
    }
    s.validate()
        .map_err(|e| RigError::input(format!("rig bench --duration-s {duration_s}: {e}")))?;
    Ok(s)
}
