//! What to simulate: scenario files and `--set` overrides, validated against their ranges.

pub mod builtin;
pub mod harmonic;
pub mod limits;
pub mod messages;
pub mod motion_file;
pub mod motion_form;
pub mod ranges;
pub mod resolve;
pub mod scenario;
pub mod set;
pub mod source;
pub mod spectrum;
pub mod validate;
