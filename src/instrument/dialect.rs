//! An instrument's own dialect for a law from outside the rig: the lock-step frames and FMU
//! variables it speaks in place of its controller interface's generic ones (the interface's
//! hello, values and actuations over `rig serve`, docs/lockstep.md; its observations and
//! actuations as an FMU's outputs and inputs, and the run behind them, docs/fmu.md). `rig
//! serve`, `rig fmu` and the FMU library ask [`crate::instrument::Instrument::dialect`] and
//! speak the instrument's own when it has one, the interface's otherwise; none of them knows
//! which instrument it is.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::fmu_run::FmuRun;
use crate::instrument::options::RunOptions;
use crate::instrument::summary::RunSummary;
use crate::transport::lockstep::{Greeting, LockStepLaw, Pacing};
use crate::transport::wire::OwnFrames;

/// The front ends' dialect of one instrument.
pub trait Dialect: Sync {
    /// Its frames on the lock-step wire, which the shared codec checks and names through it.
    fn frames(&self) -> &'static dyn OwnFrames;

    /// `rig serve`'s hello for scenario `s` paced as `pacing` says, with the timing the exchange
    /// is sized by; bad input when the scenario cannot be served so. Called before the rig
    /// waits for its client.
    fn hello(&self, s: &Scenario, pacing: Pacing) -> Result<Greeting, RigError>;

    /// `rig serve`'s run of `s` with `law` (answered in [`Dialect::frames`]) as its law, and as
    /// its motion feed when the deck moves as the client says; the options `o` otherwise as
    /// given. The run's summary.
    fn serve(&self, s: &Scenario, law: LockStepLaw, o: &RunOptions)
    -> Result<RunSummary, RigError>;

    /// `rig fmu`'s `modelDescription.xml` for `s`: its variables, the shared parameters and the
    /// motion inputs (`crate::transport::fmi`), with the library's model identifier, the GUID
    /// and the tool that wrote it.
    fn model_description(&self, s: &Scenario, ids: FmuIds) -> String;

    /// The run behind an FMU of `s` in these variables (the FMU library's, one per instance),
    /// not yet set up: `s` is the FMU's scenario as packed, before the parameters are set.
    fn fmu_run(&self, s: &Scenario) -> Box<dyn FmuRun>;

    /// The MJCF `rig fmu` packs when the scenario names no model: its built-in one, or `None`
    /// when the FMU library carries it.
    fn packed_model(&self) -> Option<&'static str>;
}

/// What names an FMU's description: the library's model identifier, the GUID and the tool.
#[derive(Debug, Clone, Copy)]
pub struct FmuIds<'a> {
    /// The library's name in `binaries/linux64/` (without `.so`).
    pub model_identifier: &'a str,
    /// The GUID the library checks at `fmi2Instantiate`.
    pub guid: &'a str,
    /// The tool that wrote the description (`gyro-rig 0.1.0 (rig fmu)`).
    pub generation_tool: &'a str,
}
