//! The marine gyro-compass, the rig's second instrument (docs/gyrocompass.md): a pendulous,
//! damped gyro-sphere on the same deck over the rotating Earth, which seeks the meridian.
//!
//! plant (its MJCF on the shared exact deck drive) · run (its pipeline) · record (its
//! recording and plots) · manoeuvre (what a speed or course change does to it, measured and in
//! closed form) · torquer (the damping torquer, and the electric design's level sensor and
//! torquers) · controller (the electric design's interface for a law from outside) · ode (its small-angle equations integrated on the run's trajectory: the
//! simplified model) · quality (when its estimates cannot be trusted) · twin (the twin-gyro
//! design's linkage and rotors in the plant). Its closed forms are in `theory/` (the twin's own
//! in `theory::twin`), the fit of its swing in `estimate::swing`, its summary fields in
//! `summary`.

pub mod bench;
pub mod blueprint;
pub mod compare;
pub mod config;
pub mod controller;
pub mod manoeuvre;
pub mod ode;
pub mod part;
pub mod paths;
pub mod plant;
pub mod plots;
pub mod quality;
pub mod record;
pub mod recorder;
pub mod rolling;
pub mod run;
pub mod summary;
pub mod theory;
pub mod torquer;
pub mod twin;

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::{
    Bench, Comparison, ControllerInterface, Instrument, Part, RunOptions, RunOutput, RunSummary,
    SweepPoint,
};
use config::Compass;

/// The gyro-compass, as the registry holds it (`crate::instruments::ALL`).
pub struct Gyrocompass;

impl Instrument for Gyrocompass {
    fn part(&self) -> &Part {
        &part::PART
    }

    fn check_table(&self, table: &toml::Value) -> Result<Option<toml::Value>, String> {
        Ok(Compass::read(table)?.canonical())
    }

    fn check(&self, s: &Scenario) -> Result<String, RigError> {
        // The compass's own model and timestep bound (its contract is its own:
        // docs/gyrocompass.md).
        let p = plant::CompassPlant::new(&s.resolve().plant, &Compass::of(s)?)?;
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
        let r = run::run(&s.resolve(), &Compass::of(s)?, o)?;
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

    /// The run's summary fields the part names, the closed forms from the same summary, and
    /// `simplified.NAME` from its small-angle equations integrated on the same trajectory.
    fn sweep_point(&self, s: &Scenario, o: &RunOptions) -> SweepPoint {
        // The simplified model's fields by the summary's names (none when it cannot be set up:
        // the run says why).
        let simplified = self.simplified(s).unwrap_or_default();
        let run = self.run(s, o).map(|out| out.summary);
        SweepPoint::from_summary(part::SWEEP_COLUMN_NAMES, &simplified, run)
    }

    fn headline_closed_form(&self, s: &Scenario) -> Option<f64> {
        part::closed_forms(s).ok().map(|f| f.heading_error_deg)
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

/// A compass summary is a [`RunSummary`]'s body when the run was the compass's.
pub fn summary_of(s: &RunSummary) -> Option<&summary::CompassSummary> {
    s.downcast_ref::<summary::CompassSummary>()
}
