//! An instrument of one's own on gyro-rig, in a crate of its own: the rate gyro of a turn
//! indicator (docs/instruments.md, "Write your own instrument", follows this crate line by
//! line). A rotor of angular momentum H in one gimbal whose axis is the vehicle's lateral
//! (pitch) axis, held by a spring k and a damper c: in a turn at rate ω the gimbal deflects
//! until k·θ = H·ω·cos θ.
//!
//! config (its `[rate_gyro]` table) · plant (its MJCF on the rig's deck chain) · theory (its
//! closed forms) · ode (its simplified model) · measure (what a deflection series says) · run
//! (its pipeline) · summary · record (recording and plot) · compare · part (its names and
//! columns). `RateGyro` below is all the rig sees of it; `main.rs` registers it with one line.

pub mod compare;
pub mod config;
pub mod measure;
pub mod ode;
pub mod part;
pub mod plant;
pub mod record;
pub mod run;
pub mod summary;
pub mod theory;

use config::Table;
use gyro_rig::RigError;
use gyro_rig::config::builtin::Builtins;
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instrument::{
    Bench, Comparison, ControllerInterface, Instrument, Part, RunOptions, RunOutput, RunSummary,
    SweepPoint,
};
use gyro_rig::motion::DeckMotion;

/// The reference scenario's TOML (`scenarios/rate-gyro-turn.toml`), carried by the binary.
pub const REFERENCE_SCENARIO: &str = include_str!("../scenarios/rate-gyro-turn.toml");

/// The turn indicator's rate gyro, as the rig's registry holds it.
pub struct RateGyro;

/// The closed forms of a scenario, from its resolved inputs and the plant as built (not stepped).
fn closed_forms(s: &Scenario) -> Result<(theory::Analytic, plant::Params), RigError> {
    let r = s.resolve();
    let p = plant::Plant::new(&r.plant, &Table::of(s)?)?;
    Ok((run::closed_forms(&r, &p.params, &DeckMotion::of(&r), p.timestep_s), p.params))
}

impl Instrument for RateGyro {
    fn part(&self) -> &Part {
        &part::PART
    }

    fn check_table(&self, table: &toml::Value) -> Result<Option<toml::Value>, String> {
        Ok(Table::read(table)?.canonical())
    }

    fn check(&self, s: &Scenario) -> Result<String, RigError> {
        let p = plant::Plant::new(&s.resolve().plant, &Table::of(s)?)?;
        let (wn, _, _) = theory::oscillator(&p.params);
        Ok(format!("instrument {}, ω_n·dt = {:.3}", part::PART.name, wn * p.timestep_s))
    }

    fn model_problems(&self, m: &mujoco_rs::prelude::MjModel) -> Vec<String> {
        plant::contract_problems(m)
    }

    fn run(&self, s: &Scenario, o: &RunOptions) -> Result<RunOutput, RigError> {
        if o.law.is_some() {
            return Err(RigError::input(format!(
                "instrument = \"{}\" takes no law of the caller's: {}",
                part::PART.name,
                part::NO_CONTROLLER
            )));
        }
        let r = run::run(&s.resolve(), &Table::of(s)?, o)?;
        Ok(RunOutput { summary: RunSummary::new(r.summary), samples: Box::new(r.samples) })
    }

    fn analytic(&self, s: &Scenario) -> Result<String, RigError> {
        let (forms, params) = closed_forms(s)?;
        let mut v = serde_json::json!({
            "scenario": s.name,
            "instrument": part::PART.name,
            "rate_gyro_model": params,
        });
        let f = serde_json::to_value(forms).expect("closed forms serialise");
        if let (Some(o), Some(f)) = (v.as_object_mut(), f.as_object()) {
            o.extend(f.iter().map(|(k, x)| (k.clone(), x.clone())));
        }
        Ok(serde_json::to_string_pretty(&v).expect("json"))
    }

    fn simplified(&self, s: &Scenario) -> Result<serde_json::Value, RigError> {
        let (m, _, _) = run::simplified(&s.resolve(), &Table::of(s)?)?;
        Ok(serde_json::to_value(m).expect("fields serialise"))
    }

    fn compare(
        &self,
        s: &Scenario,
        o: &RunOptions,
        finished: Option<(&serde_json::Value, &str)>,
    ) -> Result<Comparison, RigError> {
        let (forms, _) = closed_forms(s)?;
        let closed_form = compare::row_of(&serde_json::json!({ "analytic": forms }), "analytic.");
        let simplified = compare::row_of(&self.simplified(s)?, "");
        let (json, summary, from) = match finished {
            Some((v, from)) => (v.clone(), None, Some(from.to_string())),
            None => {
                let out = self.run(s, o)?;
                (out.summary.value(), Some(out.summary), None)
            }
        };
        let flag = |k: &str| json.get(k).and_then(|v| v.as_bool()).unwrap_or(false);
        let warnings = json
            .get("warnings")
            .and_then(|w| w.as_array())
            .map(|a| a.iter().filter_map(|x| x.as_str().map(String::from)).collect())
            .unwrap_or_default();
        let c = compare::RateGyroComparison {
            scenario: s.name.clone(),
            instrument: part::PART.name.to_string(),
            closed_form,
            simplified,
            multibody: compare::row_of(&json, ""),
            interrupted: flag("interrupted"),
            diverged: flag("diverged"),
            warnings,
            multibody_from: from,
        };
        Ok(Comparison {
            json: serde_json::to_string(&c).expect("comparison serialises"),
            table: c.table(),
            multibody: summary,
            diverged: c.diverged,
            interrupted: c.interrupted,
        })
    }

    /// The run's fields, their closed forms from the same summary, and `simplified.NAME` from
    /// the one-DOF equation on the same trajectory.
    fn sweep_point(&self, s: &Scenario, o: &RunOptions) -> SweepPoint {
        let simplified = self.simplified(s).unwrap_or_default();
        let run = self.run(s, o).map(|out| out.summary);
        SweepPoint::from_summary(part::SWEEP_COLUMN_NAMES, &simplified, run)
    }

    fn headline_closed_form(&self, s: &Scenario) -> Option<f64> {
        closed_forms(s).ok().map(|(f, _)| f.steady_deflection_deg)
    }

    fn controller(&self) -> Result<&'static ControllerInterface, &'static str> {
        Err(part::NO_CONTROLLER)
    }

    fn bench(&self) -> Result<&dyn Bench, &'static str> {
        Err(part::NO_BENCH)
    }

    /// Its reference scenario and its model, so that `--scenario rate-gyro-turn` and
    /// `builtin:rate_gyro` are found from any directory.
    fn builtins(&self) -> Builtins {
        Builtins {
            scenarios: &[("rate-gyro-turn", REFERENCE_SCENARIO)],
            models: &[(plant::MODEL_NAME, plant::MODEL_XML)],
        }
    }
}
