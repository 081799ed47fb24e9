//! The bottom layer: physical constants and unit conversions, errors and exit codes, and the
//! interrupt flag. Imports nothing from the crate.

pub mod error;
pub mod interrupt;
pub mod rng;
pub mod units;
