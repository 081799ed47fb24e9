//! The instrument as a part: what each instrument on the deck brings and the tools ask it for
//! (docs/instruments.md) — its model and the names it must have, its sensor and its laws, its
//! reference scenario, the summary fields a sweep tabulates and a programme judges, their
//! closed forms, and the commands it does not support (with why).
//!
//! part (the concept) · parts (which part an instrument is).

pub mod part;
pub mod parts;
