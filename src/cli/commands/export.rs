//! `rig export RUN --format csv|parquet [--out PATH]`: a finished run's samples out of the rig
//! (crate::output::export).

use crate::base::error::RigError;
use crate::cli::definition::ExportFormat;
use crate::output::export::{Format, export};
use std::path::Path;

/// `rig export`: writes the file(s) and says where, with the rows and columns written.
pub fn export_cmd(
    run: &str,
    format: ExportFormat,
    out: Option<&Path>,
    runs_dir: &Path,
) -> Result<i32, RigError> {
    let format = match format {
        ExportFormat::Csv => Format::Csv,
        ExportFormat::Parquet => Format::Parquet,
    };
    let e = export(run, runs_dir, format, out)?;
    println!("samples {} ({} rows × {} columns)", e.data.display(), e.rows, e.columns);
    if let Some(s) = &e.summary {
        println!("summary {}", s.display());
    }
    Ok(0)
}
