//! What to simulate: scenario files and `--set` overrides, validated against their ranges.

pub mod motion_file;
pub mod harmonic;
pub mod scenario;
pub mod spectrum;
