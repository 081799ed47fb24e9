//! An instrument's accuracy/cost frontier against the timestep: its run at each timestep of a
//! grid, the summary fields that measure what it is for (a compass's heading error, a vertical
//! gyro's erection time) against a converged reference at a short timestep, with the CPU cost
//! per simulated second; the largest timestep within the tolerance, and what stops a larger one
//! — the accuracy, or the rig's ω·dt bound (a timestep past it is refused by the instrument's
//! own check, with its reason).

use crate::base::clock::Clock;
use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::Instrument;
use crate::instrument::bench::scenario::bench_scenario;
use crate::instrument::options::RunOptions;
use crate::instrument::summary::field;
use serde::Serialize;

/// What an instrument's frontier measures.
#[derive(Debug, Clone, Copy)]
pub struct FrontierSpec {
    /// The summary fields compared with the reference (dotted paths, as a programme names them).
    pub fields: &'static [&'static str],
    /// The timesteps of the grid (s), ascending.
    pub timesteps_s: &'static [f64],
    /// The converged reference's timestep (s).
    pub reference_dt_s: f64,
    /// Simulated time per run (s); `None`: the scenario's own.
    pub duration_s: Option<f64>,
    /// The relative error a timestep may make on every field.
    pub tolerance_rel: f64,
}

/// One timestep of the frontier.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrontierPoint {
    /// The timestep (s).
    pub timestep_s: f64,
    /// The instrument's check accepts it (ω·dt within the bound for every mode).
    pub within_bound: bool,
    /// Each field's value (`null`: refused, diverged or not measured).
    pub values: Vec<Option<f64>>,
    /// |value − reference| / |reference| per field.
    pub error_rel: Vec<Option<f64>>,
    /// Process-CPU seconds per simulated second (`null` when refused).
    pub cpu_s_per_sim_s: Option<f64>,
    /// "ok", or why the run did not give the fields.
    pub status: String,
}

/// The frontier of a scenario.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TimestepFrontier {
    /// The scenario.
    pub scenario: String,
    /// Simulated time per run (s).
    pub duration_s: f64,
    /// The fields compared.
    pub fields: Vec<String>,
    /// The reference's timestep (s), values and cost.
    pub reference_timestep_s: f64,
    /// The reference's value of each field.
    pub reference_values: Vec<f64>,
    /// The reference's CPU seconds per simulated second.
    pub reference_cpu_s_per_sim_s: f64,
    /// The tolerance on every field's relative error.
    pub tolerance_rel: f64,
    /// Every timestep of the grid.
    pub points: Vec<FrontierPoint>,
    /// The scenario's own timestep (s).
    pub scenario_timestep_s: f64,
    /// The largest timestep within the bound with every error within the tolerance.
    pub chosen_timestep_s: Option<f64>,
    /// What stops a larger timestep: the bound, or the accuracy.
    pub limited_by: String,
}

/// One run at `dt`: (the fields, CPU s per sim s), or why it gave none (`Err` of a refusal is
/// bad input: the bound).
fn point_run(
    it: &dyn Instrument,
    s: &Scenario,
    dt: f64,
    fields: &[&str],
) -> Result<(Vec<Option<f64>>, f64, String), RigError> {
    let mut c = s.clone();
    c.sim.timestep_s = dt;
    let clock = Clock::start();
    let out = it.run(&c, &RunOptions::default())?;
    let cpu = clock.stop().1;
    let h = out.summary.head();
    let json = out.summary.value();
    let status = match (h.diverged, &h.divergence_reason) {
        (false, _) => "ok".to_string(),
        (true, why) => {
            format!(
                "diverged at {:.1} s: {}",
                h.diverged_at_s.unwrap_or(f64::NAN),
                why.as_deref().unwrap_or("")
            )
        }
    };
    let values = fields.iter().map(|f| if h.diverged { None } else { field(&json, f) }).collect();
    Ok((values, cpu / h.sim_time_s.max(f64::MIN_POSITIVE), status))
}

/// The frontier of instrument `it` on `s` as `spec` says.
pub fn frontier(
    it: &dyn Instrument,
    s: &Scenario,
    spec: &FrontierSpec,
) -> Result<TimestepFrontier, RigError> {
    let s = match spec.duration_s {
        Some(d) => bench_scenario(s, d, true)?,
        None => s.clone(),
    };
    let (ref_values, ref_cpu, ref_status) = point_run(it, &s, spec.reference_dt_s, spec.fields)?;
    let reference: Vec<f64> = match ref_values.iter().copied().collect::<Option<Vec<f64>>>() {
        Some(v) => v,
        None => {
            return Err(RigError::other(format!(
                "bench --frontier: the reference run at dt = {} s gave no {:?} ({ref_status})",
                spec.reference_dt_s, spec.fields
            )));
        }
    };
    let mut points = Vec::new();
    for &dt in spec.timesteps_s {
        let p = match point_run(it, &s, dt, spec.fields) {
            Ok((values, cpu, status)) => FrontierPoint {
                timestep_s: dt,
                within_bound: true,
                error_rel: values
                    .iter()
                    .zip(&reference)
                    .map(|(v, r)| v.map(|v| (v - r).abs() / r.abs()))
                    .collect(),
                values,
                cpu_s_per_sim_s: Some(cpu),
                status,
            },
            Err(RigError::Input(why)) => FrontierPoint {
                timestep_s: dt,
                within_bound: false,
                values: vec![None; spec.fields.len()],
                error_rel: vec![None; spec.fields.len()],
                cpu_s_per_sim_s: None,
                status: format!("refused: {why}"),
            },
            Err(e) => return Err(e),
        };
        points.push(p);
    }
    let good = |p: &FrontierPoint| {
        p.within_bound && p.error_rel.iter().all(|e| e.is_some_and(|e| e <= spec.tolerance_rel))
    };
    let chosen = points.iter().filter(|p| good(p)).map(|p| p.timestep_s).reduce(f64::max);
    let next = chosen.and_then(|c| points.iter().find(|p| p.timestep_s > c));
    let limited_by = match (chosen, next) {
        (None, _) => "the accuracy: no timestep of the grid meets the tolerance".to_string(),
        (Some(_), None) => "the grid: its largest timestep meets the tolerance".to_string(),
        (Some(_), Some(p)) if !p.within_bound => {
            format!("the ω·dt ≤ 0.5 bound: {} ms is {}", 1e3 * p.timestep_s, p.status)
        }
        (Some(_), Some(p)) => {
            format!("the accuracy: {} ms misses the tolerance ({})", 1e3 * p.timestep_s, p.status)
        }
    };
    Ok(TimestepFrontier {
        scenario: s.name.clone(),
        duration_s: s.sim.duration_s,
        fields: spec.fields.iter().map(|f| f.to_string()).collect(),
        reference_timestep_s: spec.reference_dt_s,
        reference_values: reference,
        reference_cpu_s_per_sim_s: ref_cpu,
        tolerance_rel: spec.tolerance_rel,
        points,
        scenario_timestep_s: s.sim.timestep_s,
        chosen_timestep_s: chosen,
        limited_by,
    })
}

impl TimestepFrontier {
    /// The frontier table.
    pub fn table(&self) -> String {
        let fmt = |x: Option<f64>| x.map(|v| format!("{v:.6}")).unwrap_or_else(|| "—".into());
        let pct =
            |e: Option<f64>| e.map(|e| format!("{:.4}%", 100.0 * e)).unwrap_or_else(|| "—".into());
        let mut out = format!(
            "\naccuracy/cost frontier ({}, {} s per run; reference at {} ms: {}; {:.4} CPU s per sim s):\n",
            self.scenario,
            self.duration_s,
            1e3 * self.reference_timestep_s,
            self.fields
                .iter()
                .zip(&self.reference_values)
                .map(|(f, v)| format!("{f} = {v:.6}"))
                .collect::<Vec<_>>()
                .join(", "),
            self.reference_cpu_s_per_sim_s
        );
        out += &format!("{:>8} {:>7}", "dt ms", "bound");
        for f in &self.fields {
            out += &format!(" {:>26} {:>10}", f, "error");
        }
        out += &format!(" {:>12}  status\n", "CPU s/sim s");
        for p in &self.points {
            out += &format!(
                "{:>8.4} {:>7}",
                1e3 * p.timestep_s,
                if p.within_bound { "inside" } else { "past" }
            );
            for (v, e) in p.values.iter().zip(&p.error_rel) {
                out += &format!(" {:>26} {:>10}", fmt(*v), pct(*e));
            }
            let cost = p.cpu_s_per_sim_s.map(|c| format!("{c:.4}")).unwrap_or_else(|| "—".into());
            out += &format!(" {cost:>12}  {}\n", p.status);
        }
        out += &format!(
            "largest timestep inside the bound with every error ≤ {}%: {} (the scenario's: {} ms); limited by {}\n",
            100.0 * self.tolerance_rel,
            self.chosen_timestep_s
                .map(|d| format!("{} ms", 1e3 * d))
                .unwrap_or_else(|| "none".into()),
            1e3 * self.scenario_timestep_s,
            self.limited_by
        );
        out
    }
}
