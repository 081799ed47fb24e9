//! The command line, for `rig` and for programs built on the rig: the flags that choose a
//! scenario and where a run's results go ([`args`]), `rig serve`'s ([`serve`]), the commands'
//! definitions ([`definition`]), their dispatch ([`app`]) and the commands themselves
//! ([`commands`]).
//!
//! A program with an instrument of its own runs the whole command line with it registered
//! beside the rig's: `fn main() -> ExitCode { gyro_rig::cli::main_with(&[&MyInstrument]) }`.

pub mod app;
pub mod args;
pub mod commands;
pub mod definition;
pub mod serve;

use crate::instrument::Instrument;
use clap::Parser;
use std::process::ExitCode;

/// `rig` with the rig's own instruments (`crate::instruments::ALL`).
pub fn main() -> ExitCode {
    main_with(&[])
}

/// `rig` with `extra` instruments registered beside the rig's own: parses the command line,
/// runs the command, and exits with its code (docs/cli.md#exit-codes).
pub fn main_with(extra: &[&'static dyn Instrument]) -> ExitCode {
    // Output piped into a reader that stops early (`rig sweep … | head`): end quietly as
    // other command-line tools do (SIGPIPE), not with a panic.
    // SAFETY: restoring a signal's default disposition before any thread is started.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    let result =
        crate::instruments::register(extra).and_then(|()| app::dispatch(app::Cli::parse()));
    match result {
        Ok(code) => ExitCode::from(code as u8),
        Err(e) => {
            eprintln!("rig: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
