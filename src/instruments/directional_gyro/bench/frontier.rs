//! The directional gyro's accuracy/cost frontier (`--frontier`): the drift at Δ = 0 and 90°
//! against a converged reference, for RK4 and the implicit integrator at several timesteps.

use crate::base::error::RigError;
use crate::config::scenario::{Integrator, Scenario};
use crate::instruments::directional_gyro::bench::cells::opt;
use crate::instruments::directional_gyro::bench::loops::timed_run;
use crate::instruments::directional_gyro::bench::speedup::DRIFT_TOLERANCE_REL;
use crate::instruments::directional_gyro::physics::plant::{Engine, Plant};
use serde::Serialize;

/// Timesteps of the frontier: RK4 inside the ω·dt bound (up to 3.9 ms, ω_n·dt = 0.49; 1/300 s and
/// 1/260 s are the shipped ones, a whole number of steps per 50-Hz and 10-Hz sample) and past
/// it (5–16 ms, the bound lifted to show what limits; RK4's stability limit ω·dt = 2.83 is at
/// 22 ms), and the implicit integrator, the only other one that stays stable
/// (docs/physics.md#integrators-and-timestep).
pub const FRONTIER_GRID: [(Integrator, f64); 15] = [
    (Integrator::Rk4, 0.001),
    (Integrator::Rk4, 0.002),
    (Integrator::Rk4, 0.0025),
    (Integrator::Rk4, 0.003),
    (Integrator::Rk4, 1.0 / 300.0),
    (Integrator::Rk4, 1.0 / 260.0),
    (Integrator::Rk4, 0.0039),
    (Integrator::Rk4, 0.005),
    (Integrator::Rk4, 0.006),
    (Integrator::Rk4, 0.008),
    (Integrator::Rk4, 0.012),
    (Integrator::Rk4, 0.016),
    (Integrator::Implicit, 0.0005),
    (Integrator::Implicit, 0.001),
    (Integrator::Implicit, 0.002),
];
/// The converged reference of the frontier: RK4 at 0.5 ms.
pub const FRONTIER_REFERENCE_DT_S: f64 = 0.0005;
/// Roll phases of the frontier (deg): in phase, and the lag-sensitive quadrature.
pub const FRONTIER_PHASES_DEG: [f64; 2] = [0.0, 90.0];

/// One point of the frontier.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrontierPoint {
    pub integrator: String,
    pub timestep_s: f64,
    pub nutation_dt: f64,
    /// ω·dt ≤ 0.5 for every mode of the loop (`rig run` accepts it).
    pub within_bound: bool,
    /// At Δ = 0 and 90° (`null` if the run diverged).
    pub drift_deg_per_h: [Option<f64>; 2],
    /// |drift − reference| / |reference| at Δ = 0 and 90°.
    pub drift_error_rel: [Option<f64>; 2],
    /// Process-CPU seconds per simulated second (mean of the two runs).
    pub cpu_s_per_sim_s: f64,
    /// "ok" or why the run stopped.
    pub status: String,
}

/// The accuracy/cost frontier of a scenario.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrontierReport {
    pub scenario: String,
    pub duration_s: f64,
    pub phases_deg: [f64; 2],
    pub reference_timestep_s: f64,
    pub reference_drift_deg_per_h: [f64; 2],
    pub reference_cpu_s_per_sim_s: f64,
    pub tolerance_rel: f64,
    pub points: Vec<FrontierPoint>,
    /// The largest RK4 timestep inside the bound with both errors within the tolerance.
    pub chosen_timestep_s: Option<f64>,
    /// What stops a larger timestep: the bound, or the accuracy.
    pub limited_by: String,
}

/// Both phases of a scenario on one integrator and timestep: (drifts, CPU s per sim s, status).
fn frontier_runs(
    s: &Scenario,
    integrator: Integrator,
    dt: f64,
) -> Result<([Option<f64>; 2], f64, String), RigError> {
    let mut drift = [None, None];
    let mut cpu = 0.0;
    let mut status = "ok".to_string();
    for (k, phase) in FRONTIER_PHASES_DEG.iter().enumerate() {
        let mut c = s.clone();
        c.sim.timestep_s = dt;
        c.sim.integrator = integrator;
        c.motion.roll_phase_deg = *phase;
        let (t, sum) = timed_run(&c, false, Engine { timestep_bound: false, ..Engine::LEAN })?;
        cpu += 0.5 * t.cpu_s / t.sim_s;
        if sum.head.diverged {
            status = format!(
                "diverged at {:.1} s (Δ = {phase}°)",
                sum.head.diverged_at_s.unwrap_or(f64::NAN)
            );
        } else {
            drift[k] = sum.drift_deg_per_h;
        }
    }
    Ok((drift, cpu, status))
}

/// The accuracy/cost frontier of `s` (over its own duration) on `grid`, against RK4 at
/// `reference_dt_s`.
pub fn frontier(
    s: &Scenario,
    grid: &[(Integrator, f64)],
    reference_dt_s: f64,
) -> Result<FrontierReport, RigError> {
    let (ref_drift, ref_cpu, ref_status) = frontier_runs(s, Integrator::Rk4, reference_dt_s)?;
    let reference = match ref_drift {
        [Some(a), Some(b)] => [a, b],
        _ => {
            return Err(RigError::other(format!(
                "bench --frontier: the reference run failed: {ref_status}"
            )));
        }
    };
    let plant = Plant::new(&s.resolve().plant)?;
    let mut points = Vec::new();
    for &(integrator, dt) in grid {
        let (drift, cpu, status) = frontier_runs(s, integrator, dt)?;
        let mut c = s.clone();
        c.sim.timestep_s = dt;
        points.push(FrontierPoint {
            integrator: format!("{integrator:?}").to_lowercase(),
            timestep_s: dt,
            nutation_dt: plant.gyro.nutation_rad_s * dt,
            within_bound: Plant::new(&c.resolve().plant).is_ok(),
            drift_error_rel: std::array::from_fn(|k| {
                drift[k].map(|d| (d - reference[k]).abs() / reference[k].abs())
            }),
            drift_deg_per_h: drift,
            cpu_s_per_sim_s: cpu,
            status,
        });
    }
    let good = |p: &FrontierPoint| {
        p.integrator == "rk4"
            && p.drift_error_rel.iter().all(|e| e.is_some_and(|e| e <= DRIFT_TOLERANCE_REL))
    };
    let chosen =
        points.iter().filter(|p| p.within_bound && good(p)).map(|p| p.timestep_s).reduce(f64::max);
    let past =
        points.iter().filter(|p| !p.within_bound && good(p)).map(|p| p.timestep_s).reduce(f64::max);
    let limited_by = match (chosen, past) {
        (Some(_), Some(p)) => format!(
            "the ω·dt ≤ 0.5 bound: past it RK4 still meets the tolerance up to {} ms",
            1e3 * p
        ),
        (Some(_), None) => "the accuracy: the next timestep misses the tolerance".to_string(),
        (None, _) => "the accuracy: no RK4 timestep of the grid meets the tolerance".to_string(),
    };
    Ok(FrontierReport {
        scenario: s.name.clone(),
        duration_s: s.sim.duration_s,
        phases_deg: FRONTIER_PHASES_DEG,
        reference_timestep_s: reference_dt_s,
        reference_drift_deg_per_h: reference,
        reference_cpu_s_per_sim_s: ref_cpu,
        tolerance_rel: DRIFT_TOLERANCE_REL,
        points,
        chosen_timestep_s: chosen,
        limited_by,
    })
}

impl FrontierReport {
    /// The frontier table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "\naccuracy/cost frontier ({}, {} s per run, Δ = 0 and 90°; reference RK4 at {} ms: {:.5} / {:.5} deg/h, {:.4} CPU s per sim s):\n",
            self.scenario,
            self.duration_s,
            1e3 * self.reference_timestep_s,
            self.reference_drift_deg_per_h[0],
            self.reference_drift_deg_per_h[1],
            self.reference_cpu_s_per_sim_s
        );
        out += &format!(
            "{:<9} {:>7} {:>7} {:>7} {:>11} {:>11} {:>10} {:>10} {:>12}  status\n",
            "integr.",
            "dt ms",
            "ω_n·dt",
            "bound",
            "drift Δ=0",
            "drift Δ=90",
            "err Δ=0",
            "err Δ=90",
            "CPU s/sim s"
        );
        let pct =
            |e: Option<f64>| e.map(|e| format!("{:.4}%", 100.0 * e)).unwrap_or_else(|| "—".into());
        for p in &self.points {
            out += &format!(
                "{:<9} {:>7.4} {:>7.3} {:>7} {:>11} {:>11} {:>10} {:>10} {:>12.4}  {}\n",
                p.integrator,
                1e3 * p.timestep_s,
                p.nutation_dt,
                if p.within_bound { "inside" } else { "past" },
                opt(p.drift_deg_per_h[0], 5),
                opt(p.drift_deg_per_h[1], 5),
                pct(p.drift_error_rel[0]),
                pct(p.drift_error_rel[1]),
                p.cpu_s_per_sim_s,
                p.status
            );
        }
        out += &format!(
            "largest RK4 timestep inside the bound with both errors ≤ {}%: {}; limited by {}\n",
            100.0 * self.tolerance_rel,
            self.chosen_timestep_s
                .map(|d| format!("{} ms", 1e3 * d))
                .unwrap_or_else(|| "none".into()),
            self.limited_by
        );
        out
    }
}
