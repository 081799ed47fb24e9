//! The directional gyro's main job in its earlier, reference configuration against the rig's
//! default, both recording, in the same run.

use crate::base::error::RigError;
use crate::config::scenario::{Integrator, Scenario};
use crate::instrument::bench::{Timing, median};
use crate::instruments::directional_gyro::bench::cells::opt;
use crate::instruments::directional_gyro::bench::loops::{timed_run, with_duration};
use crate::instruments::directional_gyro::physics::plant::Engine;
use serde::Serialize;

/// Timestep of the reference configuration of the main job (s).
pub const REFERENCE_TIMESTEP_S: f64 = 0.0025;
/// The accuracy the shipped timesteps keep: drift within 0.3% of the converged value.
pub const DRIFT_TOLERANCE_REL: f64 = 0.003;
/// Where the drift is near zero, equal drifts means within this (deg/h).
pub const DRIFT_TOLERANCE_ABS_DEG_PER_H: f64 = 0.002;
/// The speed-up the rig aims at against the reference.
pub const GOAL_SPEEDUP: f64 = 2.0;

/// One configuration of the main job, timed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ConfigReport {
    /// What differs: model, sensor stage, sensor reading.
    pub configuration: String,
    pub timestep_s: f64,
    pub steps: u64,
    /// Medians over the repetitions.
    pub wall_s: f64,
    pub cpu_s: f64,
    pub drift_deg_per_h: Option<f64>,
}

/// The main job in the reference configuration against the rig's default, side by side.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SpeedupReport {
    pub scenario: String,
    pub duration_s: f64,
    pub reference: ConfigReport,
    pub new: ConfigReport,
    /// Reference wall time / new wall time: median of the per-repetition ratios.
    pub speedup_wall: f64,
    /// The same from process-CPU time.
    pub speedup_cpu: f64,
    /// new − reference drift (deg/h) and relative to the reference.
    pub drift_diff_deg_per_h: Option<f64>,
    pub drift_diff_rel: Option<f64>,
    /// Within 0.3%, or within 0.002 deg/h.
    pub drift_equal: bool,
    /// speedup_wall ≥ 2 with equal drifts.
    pub goal_met: bool,
}

/// `paper-integral` (what `rig run --mode integral` runs) over `duration_s`.
pub fn main_job_scenario(duration_s: f64) -> Result<Scenario, RigError> {
    let (s, _) = crate::config::scenario::paper_scenario("integral", &[])?;
    with_duration(&s, duration_s)
}

/// Whether two drifts are equal to the benchmark's accuracy: 0.3%, or 0.002 deg/h near zero.
pub fn drifts_equal(a_deg_per_h: f64, b_deg_per_h: f64) -> bool {
    let d = (a_deg_per_h - b_deg_per_h).abs();
    d <= DRIFT_TOLERANCE_ABS_DEG_PER_H || d <= DRIFT_TOLERANCE_REL * b_deg_per_h.abs()
}

/// Times the main job in the reference configuration ([`Engine::REFERENCE`], RK4 at 2.5 ms)
/// and in the rig's ([`Engine::LEAN`] at the scenario's timestep), both recording as `rig run`
/// does, interleaved over `reps` repetitions with alternating order.
pub fn speedup(main: &Scenario, reps: usize) -> Result<SpeedupReport, RigError> {
    let mut reference = main.clone();
    reference.sim.timestep_s = REFERENCE_TIMESTEP_S;
    reference.sim.integrator = Integrator::Rk4;
    let mut t: [Vec<Timing>; 2] = Default::default();
    let mut drift: [Option<f64>; 2] = [None, None];
    for rep in 0..reps.max(1) {
        for k in [rep % 2, 1 - rep % 2] {
            let (scn, engine) =
                if k == 0 { (&reference, Engine::REFERENCE) } else { (main, Engine::LEAN) };
            let (timing, sum) = timed_run(scn, true, engine)?;
            t[k].push(timing);
            drift[k] = sum.drift_deg_per_h;
        }
    }
    let config = |k: usize, what: &str, dt: f64| ConfigReport {
        configuration: what.to_string(),
        timestep_s: dt,
        steps: t[k][0].steps,
        wall_s: median(&t[k].iter().map(|x| x.wall_s).collect::<Vec<_>>()),
        cpu_s: median(&t[k].iter().map(|x| x.cpu_s).collect::<Vec<_>>()),
        drift_deg_per_h: drift[k],
    };
    let ratio = |f: &dyn Fn(&Timing) -> f64| {
        median(&(0..t[0].len()).map(|r| f(&t[0][r]) / f(&t[1][r])).collect::<Vec<_>>())
    };
    let (speedup_wall, speedup_cpu) = (ratio(&|x| x.wall_s), ratio(&|x| x.cpu_s));
    let diff = drift[1].zip(drift[0]).map(|(n, r)| n - r);
    let drift_equal = drift[1].zip(drift[0]).is_some_and(|(n, r)| drifts_equal(n, r));
    Ok(SpeedupReport {
        scenario: main.name.clone(),
        duration_s: main.sim.duration_s,
        reference: config(
            0,
            "whole MJCF (geoms, sensor stage), controller on last step's sensordata",
            reference.sim.timestep_s,
        ),
        new: config(
            1,
            "no display geoms, no sensor stage, sensor at the current state held at mid-step",
            main.sim.timestep_s,
        ),
        speedup_wall,
        speedup_cpu,
        drift_diff_deg_per_h: diff,
        drift_diff_rel: diff.zip(drift[0]).map(|(d, r)| d / r.abs()),
        drift_equal,
        goal_met: drift_equal && speedup_wall >= GOAL_SPEEDUP,
    })
}

impl SpeedupReport {
    /// The speed-up lines of the human table.
    pub fn table(&self) -> String {
        let row = |name: &str, c: &ConfigReport| {
            format!(
                "  {name:<10} dt {:>6.4} ms  {:>9} steps  wall {:>8.3} s  CPU {:>8.3} s  drift {} deg/h  ({})\n",
                1e3 * c.timestep_s,
                c.steps,
                c.wall_s,
                c.cpu_s,
                opt(c.drift_deg_per_h, 5),
                c.configuration
            )
        };
        let mut out = format!(
            "\nspeed-up of the main job ({}, {} s simulated, recording):\n",
            self.scenario, self.duration_s
        );
        out += &row("reference", &self.reference);
        out += &row("rig", &self.new);
        out += &format!(
            "  speedup_vs_reference {:.2}× wall, {:.2}× CPU; drift difference {} deg/h ({}) — drifts {}; goal ≥ {GOAL_SPEEDUP}× with equal drifts: {}\n",
            self.speedup_wall,
            self.speedup_cpu,
            opt(self.drift_diff_deg_per_h, 5),
            self.drift_diff_rel
                .map(|r| format!("{:+.3}%", 100.0 * r))
                .unwrap_or_else(|| "—".into()),
            if self.drift_equal { "equal" } else { "DIFFER" },
            if self.goal_met { "met" } else { "not met" }
        );
        out
    }
}
