//! The directional gyro's own dialect for a law from outside the rig
//! (`crate::instrument::dialect`): its lock-step frames ([`wire`]) and run over `rig serve`
//! ([`lockstep`]), and its FMU's variables ([`fmu_ports`]) and the run behind them
//! ([`fmu_run`]), which `rig serve`, `rig fmu` and the FMU library speak in place of its
//! controller interface's generic ones.

pub mod fmu_ports;
pub mod fmu_run;
pub mod lockstep;
pub mod wire;

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::dialect::{Dialect, FmuIds};
use crate::instrument::fmu_run::FmuRun;
use crate::instrument::{RunOptions, RunSummary};
use crate::transport::lockstep::{Greeting, LockStepLaw, Pacing};
use crate::transport::wire::OwnFrames;

/// The gyro's dialect, as `Instrument::dialect` gives it.
pub struct GyroDialect;

pub static DIALECT: GyroDialect = GyroDialect;

impl Dialect for GyroDialect {
    fn frames(&self) -> &'static dyn OwnFrames {
        &wire::FRAMES
    }

    fn hello(&self, s: &Scenario, pacing: Pacing) -> Result<Greeting, RigError> {
        lockstep::greeting(s, pacing)
    }

    fn serve(
        &self,
        s: &Scenario,
        law: LockStepLaw,
        o: &RunOptions,
    ) -> Result<RunSummary, RigError> {
        lockstep::serve(s, law, o)
    }

    fn model_description(&self, s: &Scenario, ids: FmuIds) -> String {
        fmu_ports::model_description(s, ids.model_identifier, ids.guid, ids.generation_tool)
    }

    fn fmu_run(&self, s: &Scenario) -> Box<dyn FmuRun> {
        Box::new(fmu_run::GyroFmuRun::new(s))
    }

    /// Its built-in MJCF, packed as the FMU's `resources/model.xml` when the scenario names none.
    fn packed_model(&self) -> Option<&'static str> {
        Some(super::physics::plant::BUILTIN_MODEL)
    }
}
