//! Errors that reach the user, with the exit code each maps to (docs/cli.md#exit-codes).

use std::fmt;

#[derive(Debug)]
pub enum RigError {
    /// Bad input (scenario, `--set`, model, command line): exit code 2, nothing written.
    Input(String),
    /// Anything else that stops the rig (I/O while writing results, …): exit code 1.
    Other(String),
    /// An outside controller failed before a run could start (no hello, garbage, gone):
    /// exit code 4 ([`EXIT_CONTROLLER`]).
    Controller(String),
}

impl RigError {
    pub fn input(msg: impl Into<String>) -> Self {
        RigError::Input(msg.into())
    }
    pub fn other(msg: impl Into<String>) -> Self {
        RigError::Other(msg.into())
    }
    pub fn exit_code(&self) -> i32 {
        match self {
            RigError::Input(_) => 2,
            RigError::Other(_) => 1,
            RigError::Controller(_) => EXIT_CONTROLLER,
        }
    }
}

impl fmt::Display for RigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RigError::Input(m) => write!(f, "bad input: {m}"),
            RigError::Other(m) => write!(f, "error: {m}"),
            RigError::Controller(m) => write!(f, "outside controller: {m}"),
        }
    }
}

impl std::error::Error for RigError {}

/// Exit code of a run that diverged (partial results kept).
pub const EXIT_DIVERGED: i32 = 3;

/// Exit code of a run ended by its outside controller (disconnected, malformed frame, no
/// answer within the timeout; partial results kept), or of one that never started because of it.
pub const EXIT_CONTROLLER: i32 = 4;
