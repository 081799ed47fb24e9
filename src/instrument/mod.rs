//! The instrument as a part: what each instrument on the deck brings and the tools ask it for
//! (docs/instruments.md) — its model and the names it must have, its sensor and its laws, its
//! reference scenario, the summary fields a sweep tabulates and a programme judges, their
//! closed forms, and the commands it does not support (with why).
//!
//! part (the concept, and which part an instrument is) · gyro (the directional gyro's) ·
//! compass (the gyro-compass's, with its closed forms for `rig analytic` and its sweep row).

pub mod compass;
pub mod gyro;
pub mod part;
