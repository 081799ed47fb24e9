//! The directional gyroscope with horizontal correction (docs/physics.md): its plant, sensor,
//! correction laws and digital controller (physics/), its closed forms and simplified model
//! (theory/), its pipeline, summary, recording, plots, comparison and benchmark, and its own
//! dialect over `rig serve` and in `rig fmu` (outside/).

#[cfg(test)]
mod analytic_tests;
pub mod bench;
pub mod compare;
pub mod layout;
pub mod outside;
pub mod part;
pub mod paths;
pub mod physics;
pub mod pipeline;
pub mod plots;
pub mod record;
pub mod scene;
pub mod series;
pub mod summary;
pub mod sweep;
pub mod theory;

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::{
    Bench, Comparison, ControllerInterface, Instrument, Part, RunOptions, RunOutput, RunSummary,
    SweepPoint,
};
use physics::plant::Plant;

/// The directional gyro, as the registry holds it (`crate::instruments::ALL`).
pub struct DirectionalGyro;

impl Instrument for DirectionalGyro {
    fn part(&self) -> &Part {
        &part::PART
    }

    fn check(&self, s: &Scenario) -> Result<String, RigError> {
        let plant = Plant::new(&s.resolve().plant)?;
        Ok(format!(
            "mode {}, ω_n·dt = {:.3}",
            s.correction.mode.as_str(),
            plant.gyro.nutation_rad_s * plant.timestep_s
        ))
    }

    fn model_problems(&self, m: &mujoco_rs::prelude::MjModel) -> Vec<String> {
        Plant::contract_problems(m)
    }

    fn run(&self, s: &Scenario, o: &RunOptions) -> Result<RunOutput, RigError> {
        let run = pipeline::run(s, o)?;
        Ok(RunOutput { summary: RunSummary::new(run.summary), samples: Box::new(run.samples) })
    }

    fn analytic(&self, s: &Scenario) -> Result<String, RigError> {
        Ok(serde_json::to_string_pretty(&compare::analytic_report(s)).expect("json"))
    }

    fn simplified(&self, s: &Scenario) -> Result<serde_json::Value, RigError> {
        Ok(serde_json::to_value(compare::simplified_row(s)).expect("a row serialises"))
    }

    fn compare(
        &self,
        s: &Scenario,
        o: &RunOptions,
        finished: Option<(&serde_json::Value, &str)>,
    ) -> Result<Comparison, RigError> {
        let c = match finished {
            Some((v, from)) => {
                let mut c = compare::compare_finished(s, v)?;
                c.multibody_from = Some(from.to_string());
                c
            }
            None => compare::compare_with(s, o)?,
        };
        Ok(Comparison {
            json: serde_json::to_string(&c).expect("comparison serialises"),
            table: c.table(),
            diverged: c.diverged,
            interrupted: c.interrupted,
            multibody: c.multibody_summary.map(RunSummary::new),
        })
    }

    fn sweep_point(&self, s: &Scenario, o: &RunOptions) -> SweepPoint {
        sweep::point(s, o)
    }

    fn headline_closed_form(&self, s: &Scenario) -> Option<f64> {
        compare::closed_form(s).drift_deg_per_h
    }

    /// The same name under `analytic` (`turn.analytic` for the turn's fields); the drift
    /// without compensation against the drift's closed form.
    fn default_reference(&self, field: &str) -> Option<String> {
        let r = match field.strip_prefix("turn.") {
            Some(f) => format!("turn.analytic.{f}"),
            None if field == "drift_without_compensation_deg_per_h" => {
                "analytic.drift_deg_per_h".into()
            }
            None => format!("analytic.{field}"),
        };
        part::PART.references.contains(&r.as_str()).then_some(r)
    }

    fn controller(&self) -> Result<&'static ControllerInterface, &'static str> {
        Ok(&physics::correction::INTERFACE)
    }

    /// Its own frames over `rig serve` and variables in `rig fmu` (outside/).
    fn dialect(&self) -> Option<&'static dyn crate::instrument::dialect::Dialect> {
        Some(&outside::DIALECT)
    }

    fn bench(&self) -> Result<&dyn Bench, &'static str> {
        Ok(&bench::GyroBench)
    }

    /// Its pipeline takes the feed and drives the deck from the received motion.
    fn motion_inputs(&self) -> Result<(), &'static str> {
        Ok(())
    }
}
