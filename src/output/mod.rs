//! What a user looks at: the rerun recording and its layout, plots, the summary and its table,
//! result files (and the zip archive of an FMU), the progress bar.

pub mod blueprint;
pub mod compass_blueprint;
pub mod compass_plots;
pub mod compass_record;
pub mod compass_summary;
pub mod files;
pub mod history;
pub mod paths;
pub mod plot;
pub mod progress;
pub mod provenance;
pub mod record;
pub mod report;
pub mod run_plots;
pub mod scene;
pub mod scene_log;
pub mod zip;
