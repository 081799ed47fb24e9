//! The command line's shared pieces, for `rig` and for programs built on the rig (the relay
//! example): the flags that choose a scenario and where a run's results go, and `rig serve`'s.

pub mod args;
pub mod serve;
