//! What every command shares: the scenario it was given, an output directory checked before
//! any work, and the exit code of a command whose numbers come from one run
//! (docs/cli.md#exit-codes).

use crate::base::error::{EXIT_DIVERGED, RigError};
use crate::base::interrupt;
use crate::cli::args::ScenarioArgs;
use crate::config::scenario::Scenario;
use crate::instrument::summary::Head;

/// The scenario a command was given and its origin (file name or built-in name) for
/// messages; `default_mode` when neither `--mode` nor `--scenario` is given.
pub fn load(
    which: &ScenarioArgs,
    default_mode: Option<&str>,
) -> Result<(Scenario, String), RigError> {
    which.load(default_mode)
}

/// Checks before any computation that an output directory can be created and written
/// (bad input, exit 2, naming the flag and the path).
pub fn check_out_dir(flag: &str, dir: &std::path::Path) -> Result<(), RigError> {
    crate::output::files::prepare_dir(dir).map_err(|e| match e {
        RigError::Input(m) => RigError::input(format!("{flag}: {m}")),
        other => other,
    })
}

/// The exit code of a command whose numbers come from one run (docs/cli.md#exit-codes): 3 when
/// it diverged, 130/143 when interrupted, else 0; says so on stderr as `rig: {what}… ; {tail}`.
/// Never 0 on partial numbers.
pub fn ending_exit(what: &str, tail: &str, sum: &Head) -> i32 {
    if sum.diverged {
        eprintln!(
            "rig: {what}simulation diverged at t = {:.3} s: {}; {tail}",
            sum.diverged_at_s.unwrap_or(sum.sim_time_s),
            sum.divergence_reason.as_deref().unwrap_or("unknown reason")
        );
        EXIT_DIVERGED
    } else if sum.interrupted {
        let sig = interrupt::requested().unwrap_or(0);
        eprintln!(
            "rig: {what}interrupted by {} at t = {:.3} s; {tail}",
            interrupt::signal_name(sig),
            sum.sim_time_s
        );
        interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT)
    } else if let Some(why) = &sum.stopped_by_controller {
        eprintln!("rig: {what}stopped {why}; {tail}");
        crate::base::error::EXIT_CONTROLLER
    } else {
        0
    }
}

/// [`ending_exit`] for a command named `what` whose outputs are not files (e.g. `rig compare`).
pub fn partial_exit(what: &str, sum: &Head) -> i32 {
    ending_exit(&format!("{what}: "), "the numbers are partial", sum)
}

/// `rig compare`'s exit code: as the run ended when it ran here, else as the finished run did.
pub fn compare_exit(sum: Option<&Head>, diverged: bool, interrupted: bool) -> i32 {
    match sum {
        Some(sum) => partial_exit("compare", sum),
        None if diverged => {
            eprintln!("rig: compare: the run diverged; its numbers are partial");
            EXIT_DIVERGED
        }
        None if interrupted => {
            eprintln!("rig: compare: the run was interrupted; its numbers are partial");
            interrupt::EXIT_SIGINT
        }
        None => 0,
    }
}
