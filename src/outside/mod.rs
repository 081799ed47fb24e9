//! Controllers from outside the rig, for any instrument with a controller interface: `rig serve`
//! ([`serve`]: a lock-step client over TCP) and `rig fmu` ([`pack`]: an FMI 2.0 FMU, whose
//! library is the `fmu/` crate), with the FMU variables of a controller interface
//! ([`fmi_vector`]) and the run behind such an FMU ([`fmu_vector_run`], which also picks the
//! run an FMU library's instance gets). An instrument with a dialect of its own
//! (`Instrument::dialect`) is served in it; the transport they share is `crate::transport`.

pub mod fmi_vector;
pub mod fmu_vector_run;
pub mod pack;
pub mod serve;
