//! The bottom layer: physical constants and unit conversions, errors and exit codes, the
//! process's clocks, the interrupt flag and the run monitor, the seeded generator and the vehicle's speed and turn profile. Imports nothing
//! from the crate above it.

pub mod clock;
pub mod error;
pub mod hash;
pub mod interrupt;
pub mod monitor;
pub mod profile;
pub mod rng;
pub mod units;
