//! A run's samples outside the rig (docs/export.md): every finished run with an output
//! directory keeps its samples — every series its instrument observes
//! (`Samples::series`), one column each with its unit — in `<name>.samples.arrow` beside its
//! summary ([`record`]); `rig export` converts that file to CSV ([`to_csv`]) or Parquet
//! ([`to_parquet`]) with the summary beside it ([`run`]); Python's `gyro_rig.load` reads it.
//!
//! Why a file of its own rather than the `.rrd` read back: the recording holds what the viewer
//! draws (the plots' lines in degrees, the scene), not the samples (the radians, the deck's
//! coordinates, the vectors), and a run may be made without one (`--no-record`).

pub mod columns;
pub mod record;
pub mod run;
pub mod to_csv;
pub mod to_parquet;

pub use columns::{Column, column_names, unit_of};
pub use run::{Exported, Format, export};
