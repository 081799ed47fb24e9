//! What an instrument's bench is to the rig: one call that benches a scenario.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::options::BenchOptions;
use crate::instrument::report::BenchReport;

/// An instrument's bench.
pub trait Bench: Sync {
    /// Benches the scenario: every variant, interleaved over the repetitions.
    fn run(&self, s: &Scenario, o: &BenchOptions) -> Result<BenchReport, RigError>;
}
