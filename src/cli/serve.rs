//! `rig serve`'s own flags (the client's connection and its pacing; docs/lockstep.md#options)
//! and what they resolve to for a scenario.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::outside::serve::ServeOptions;
use crate::transport::lockstep::{Pacing, Start};
use clap::{Args, ValueEnum};

/// `--start`'s values.
#[derive(Debug, Clone, Copy, PartialEq, ValueEnum)]
pub enum StartArg {
    /// The plant runs from the start, with zero correction torques, until the client answers.
    Free,
    /// The run starts at t = 0 once the client has connected and sent its hello.
    Wait,
}

/// How `rig serve` meets its client.
#[derive(Args, Debug, Clone)]
pub struct ServeArgs {
    /// Address to listen on for the one client, HOST:PORT (port 0: any free port; the address is
    /// printed on stderr's first line).
    #[arg(long, value_name = "HOST:PORT")]
    pub listen: String,
    /// Pace simulated time to the wall clock (SCHED_FIFO and locked memory where permitted);
    /// answers after --deadline-ms hold the last torques and are counted as overruns.
    #[arg(long)]
    pub realtime: bool,
    /// With --realtime: how long after its control instant an answer may come (ms); default: one
    /// control period.
    #[arg(long, value_name = "MS", requires = "realtime")]
    pub deadline_ms: Option<f64>,
    /// How the run starts: free (the plant runs from the start with zero correction torques,
    /// paced, until the client's first answer in time; needs --realtime) or wait (at t = 0 once
    /// the client has connected). Default: free with --realtime, else wait.
    #[arg(long, value_enum, value_name = "free|wait")]
    pub start: Option<StartArg>,
    /// End the run (exit 4, partial results kept) when the client is silent this long (s); with
    /// a free start also when no client has answered this long after the start.
    #[arg(long, value_name = "S", default_value_t = 10.0)]
    pub timeout_s: f64,
}

impl ServeArgs {
    /// The options for a run of `s` (bad input, exit 2, naming the flag).
    pub fn options(&self, s: &Scenario) -> Result<ServeOptions, RigError> {
        let timeout_s = self.timeout_s;
        if !(timeout_s.is_finite() && timeout_s > 0.0) {
            return Err(RigError::input(format!(
                "--timeout-s {timeout_s}: must be a positive number of seconds"
            )));
        }
        let period_s = s.correction.sample_hz.map_or(s.sim.timestep_s, |hz| 1.0 / hz);
        let pacing = match (self.realtime, self.deadline_ms) {
            (false, _) => Pacing::LockStep,
            (true, None) => Pacing::Realtime { deadline_s: period_s },
            (true, Some(ms)) if ms.is_finite() && ms > 0.0 => {
                Pacing::Realtime { deadline_s: ms * 1e-3 }
            }
            (true, Some(ms)) => {
                return Err(RigError::input(format!(
                    "--deadline-ms {ms}: must be a positive number of milliseconds"
                )));
            }
        };
        let start = match (self.start, self.realtime) {
            (Some(StartArg::Wait), _) | (None, false) => Start::Wait,
            (Some(StartArg::Free), true) | (None, true) => Start::Free,
            (Some(StartArg::Free), false) => {
                return Err(RigError::input(
                    "--start free needs --realtime: without it nothing paces the plant before the \
                     client answers, and the simulated time it ran alone would be set by the \
                     machine's speed and the client's start-up (use --realtime, or --start wait)",
                ));
            }
        };
        Ok(ServeOptions { pacing, start, timeout_s })
    }
}
