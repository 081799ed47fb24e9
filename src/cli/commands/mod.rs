//! The command line's commands, one file each (main.rs only parses and dispatches, through
//! [`crate::cli::app::dispatch`]): every one reaches the scenario's instrument through the
//! registry and the `Instrument` trait.

pub mod bench;
pub mod check;
pub mod compare;
pub mod exit;
pub mod export;
pub mod history;
pub mod misc;
pub mod run;
pub mod serve;
pub mod shell;
pub mod sweep;
