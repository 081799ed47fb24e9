//! What a user looks at, shared by every instrument: the 3-D scene of a MuJoCo model and its
//! logging, plots, result files (and the zip archive of an FMU), the run history, provenance,
//! the progress bar.

pub mod blueprint;
pub mod export;
pub mod files;
pub mod history;
pub mod plot;
pub mod progress;
pub mod provenance;
pub mod rerun;
pub mod scene;
pub mod scene_log;
pub mod table;
pub mod zip;
