//! Controllers from outside the rig: the lock-step wire format ([`wire`]), the client's
//! connection ([`link`]), the law that talks it over TCP ([`lockstep`]) with its real-time
//! pacing ([`realtime`]) and `rig serve` ([`serve`]); the FMI 2.0 FMU's variables ([`fmi`])
//! and any other instrument's ([`fmi_vector`]), and `rig fmu` ([`pack`]), whose library is the
//! `fmu/` crate.

pub mod fmi;
pub mod fmi_vector;
pub mod link;
pub mod lockstep;
pub mod pack;
pub mod realtime;
pub mod serve;
pub mod wire;
