//! What a command over an instrument's models gives back for the command line and for Python
//! alike: the JSON the command prints with `--json` and the table it prints otherwise.

use crate::instrument::summary::RunSummary;

/// `rig compare`'s result: the closed form, the simplified model and the multibody run side by
/// side (the instrument's own quantities).
#[derive(Debug, Clone)]
pub struct Comparison {
    /// `rig compare --json`'s object, on one line.
    pub json: String,
    /// The table `rig compare` prints.
    pub table: String,
    /// The multibody run's summary when it ran here (`None` with `rig compare --run`).
    pub multibody: Option<RunSummary>,
    /// The multibody numbers are partial: the run (here or the finished one) diverged, or was
    /// interrupted.
    pub diverged: bool,
    /// The multibody run was stopped by SIGINT/SIGTERM or its caller.
    pub interrupted: bool,
}

/// `rig bench`'s result.
#[derive(Debug, Clone)]
pub struct BenchReport {
    /// `rig bench --json`'s object, on one line.
    pub json: String,
    /// The table `rig bench` prints.
    pub table: String,
}
