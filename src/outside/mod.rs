//! Controllers from outside the rig: the lock-step wire format ([`wire`]), the law that
//! talks it over TCP ([`lockstep`]) and `rig serve` ([`serve`]); the FMI 2.0 FMU's variables
//! ([`fmi`]) and `rig fmu` ([`pack`]), whose library is the `fmu/` crate.

pub mod fmi;
pub mod lockstep;
pub mod pack;
pub mod serve;
pub mod wire;
