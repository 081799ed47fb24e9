//! The vertical gyro (gyro horizon, artificial horizon), the rig's third instrument
//! (docs/vertical-gyro.md): a rotor with its spin axis held vertical by an erection system,
//! its case in roll and pitch gimbals on the deck (models/vertical_gyro.xml).
//!
//! plant (its MJCF on the shared exact deck drive) · erection (the sensor and the laws) ·
//! controller (its interface for an erection law from outside) ·
//! keys (its `[vertical]` table) · pipeline (a run) · forms (a scenario's closed forms, from
//! `theory`) · summary (what a run measured, beside them) · record (its recording) · plots (its run plots) · compare
//! (`rig compare`) · part (its names, fields and columns) · theory (the closed forms and the
//! small-angle equations, pure functions).

pub mod bench;
pub mod compare;
pub mod controller;
pub mod erection;
pub mod forms;
pub mod keys;
pub mod part;
pub mod pipeline;
pub mod plant;
pub mod plots;
pub mod record;
pub mod samples;
pub mod summary;
pub mod theory;

#[cfg(test)]
mod theory_tests;

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::{
    Bench, Comparison, ControllerInterface, Instrument, Part, RunOptions, RunOutput, RunSummary,
    SweepPoint,
};
use keys::Vertical;

/// The vertical gyro, as the registry holds it (`crate::instruments::ALL`).
pub struct VerticalGyro;

impl Instrument for VerticalGyro {
    fn part(&self) -> &Part {
        &part::PART
    }

    fn check_table(&self, table: &toml::Value) -> Result<Option<toml::Value>, String> {
        Ok(Vertical::read(table)?.canonical())
    }

    fn check(&self, s: &Scenario) -> Result<String, RigError> {
        let p = pipeline::plant(&s.resolve(), &Vertical::of(s)?.erection())?;
        Ok(format!(
            "instrument {}, ω_n·dt = {:.3}",
            part::PART.name,
            p.params.nutation_rad_s * p.timestep_s
        ))
    }

    fn model_problems(&self, m: &mujoco_rs::prelude::MjModel) -> Vec<String> {
        plant::contract_problems(m)
    }

    fn run(&self, s: &Scenario, o: &RunOptions) -> Result<RunOutput, RigError> {
        let resolved = s.resolve();
        let r = pipeline::run(&resolved, &Vertical::of(s)?, o)?;
        if let Some(dir) = o.out_dir.as_deref().filter(|_| o.plots) {
            let motion = crate::motion::DeckMotion::of(&resolved);
            plots::write_plots(dir, &resolved, &motion, &r.samples, &r.summary)?;
        }
        Ok(RunOutput { summary: RunSummary::new(r.summary), samples: Box::new(r.samples) })
    }

    fn analytic(&self, s: &Scenario) -> Result<String, RigError> {
        Ok(serde_json::to_string_pretty(&part::analytic_report(s)?).expect("json"))
    }

    fn simplified(&self, s: &Scenario) -> Result<serde_json::Value, RigError> {
        Ok(serde_json::to_value(part::simplified(s)?).expect("fields serialise"))
    }

    fn compare(
        &self,
        s: &Scenario,
        o: &RunOptions,
        finished: Option<(&serde_json::Value, &str)>,
    ) -> Result<Comparison, RigError> {
        let simplified = self.simplified(s)?;
        let who = (s.name.as_str(), part::PART.name);
        let (c, multibody) = match finished {
            Some((v, from)) => {
                let mut c = compare::VerticalComparison::new(who, v, &simplified)?;
                c.multibody_from = Some(from.to_string());
                (c, None)
            }
            None => {
                let out = self.run(s, o)?;
                let c = compare::VerticalComparison::new(who, &out.summary.value(), &simplified)?;
                (c, Some(out.summary))
            }
        };
        Ok(Comparison {
            json: serde_json::to_string(&c).expect("comparison serialises"),
            table: c.table(),
            diverged: c.diverged,
            interrupted: c.interrupted,
            multibody,
        })
    }

    /// The run's summary fields the part names, and `simplified.NAME` from the small-angle
    /// equations on the same trajectory.
    fn sweep_point(&self, s: &Scenario, o: &RunOptions) -> SweepPoint {
        let simplified = self.simplified(s).unwrap_or_default();
        let run = self.run(s, o).map(|out| out.summary);
        SweepPoint::from_summary(part::SWEEP_COLUMN_NAMES, &simplified, run)
    }

    fn headline_closed_form(&self, s: &Scenario) -> Option<f64> {
        part::closed_forms(s).ok().and_then(|f| f.analytic.steady_tilt_deg)
    }

    /// A turn's, an acceleration's and a rolling deck's fields are judged against their own
    /// block's `analytic`; the rest against the summary's `analytic`.
    fn default_reference(&self, field: &str) -> Option<String> {
        let r = match field.split_once('.') {
            Some((block @ ("turn" | "acceleration" | "rolling"), rest)) => {
                format!("{block}.analytic.{rest}")
            }
            _ => format!("analytic.{field}"),
        };
        self.part().references.contains(&r.as_str()).then_some(r)
    }

    fn controller(&self) -> Result<&'static ControllerInterface, &'static str> {
        Ok(&controller::INTERFACE)
    }

    fn bench(&self) -> Result<&dyn Bench, &'static str> {
        Ok(&bench::BENCH)
    }

    /// Its pipeline steps on the shared runner, which drives the deck from a motion fed from
    /// outside as from a prescribed one (`crate::instrument::runner`).
    fn motion_inputs(&self) -> Result<(), &'static str> {
        Ok(())
    }
}

/// A vertical-gyro summary is a [`RunSummary`]'s body when the run was the vertical gyro's.
pub fn summary_of(s: &RunSummary) -> Option<&summary::VerticalSummary> {
    s.downcast_ref::<summary::VerticalSummary>()
}
