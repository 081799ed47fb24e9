//! The directional gyro's rig loop (b) against simulated duration and timestep (`--scaling`).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::{Timing, median};
use crate::instruments::directional_gyro::bench::loops::{rig_loop, with_duration};
use serde::Serialize;

/// One row of the scaling note: the rig loop (b) at one duration and timestep.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ScalingRow {
    pub duration_s: f64,
    pub timestep_s: f64,
    pub steps: u64,
    /// Medians over the repetitions.
    pub wall_s: f64,
    pub cpu_s: f64,
    pub cpu_us_per_step: f64,
}

/// Wall and CPU time of the rig loop (b) against simulated duration (×1, ×2, ×4 at the
/// scenario's timestep) and against timestep (×½, ×1, ×2 at the base duration): both should
/// be linear in the number of steps. Repetitions interleave the rows.
pub fn scaling(s: &Scenario, reps: usize) -> Result<Vec<ScalingRow>, RigError> {
    let (d, dt) = (s.sim.duration_s, s.sim.timestep_s);
    let grid = [(d, dt), (2.0 * d, dt), (4.0 * d, dt), (d, 0.5 * dt), (d, 2.0 * dt)];
    let mut cases = Vec::new();
    for &(dur, step) in &grid {
        let mut c = with_duration(s, dur)?;
        c.sim.timestep_s = step;
        c.validate()
            .map_err(|e| RigError::input(format!("rig bench --scaling: timestep {step} s: {e}")))?;
        cases.push(c);
    }
    let mut t: Vec<Vec<Timing>> = vec![Vec::new(); cases.len()];
    for _ in 0..reps.max(1) {
        for (k, c) in cases.iter().enumerate() {
            t[k].push(rig_loop(c, false)?.0);
        }
    }
    Ok(cases
        .iter()
        .zip(&t)
        .map(|(c, t)| ScalingRow {
            duration_s: c.sim.duration_s,
            timestep_s: c.sim.timestep_s,
            steps: t[0].steps,
            wall_s: median(&t.iter().map(|x| x.wall_s).collect::<Vec<_>>()),
            cpu_s: median(&t.iter().map(|x| x.cpu_s).collect::<Vec<_>>()),
            cpu_us_per_step: median(&t.iter().map(Timing::cpu_us_per_step).collect::<Vec<_>>()),
        })
        .collect())
}
