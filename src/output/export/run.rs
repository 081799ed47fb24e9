//! `rig export RUN --format csv|parquet [--out PATH]`: a finished run's samples file
//! ([`crate::output::export::record`]) converted, with its summary beside it. RUN is named as
//! `rig diff` names a run ([`crate::output::history::resolve`]).

use crate::base::error::RigError;
use crate::output::export::{record, to_csv, to_parquet};
use crate::output::history;
use std::path::{Path, PathBuf};

/// The format of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// CSV: a header row of column names, a row of units, one row per observation; the summary
    /// JSON beside it.
    Csv,
    /// Parquet: the units in the fields' metadata, the summary in the file's.
    Parquet,
}

impl Format {
    /// The file name ending.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// The samples' file.
    pub data: PathBuf,
    /// The summary JSON beside a CSV (the run's own summary when the CSV is in its directory).
    pub summary: Option<PathBuf>,
    /// Rows (observations) and columns written.
    pub rows: usize,
    pub columns: usize,
}

/// A finished run's summary file and samples file, the run named as `rig diff` names one;
/// bad input when it has no samples file.
pub fn run_files(reference: &str, root: &Path) -> Result<(PathBuf, PathBuf), RigError> {
    let summary = history::resolve(reference, root)?;
    let name = summary.file_stem().unwrap_or_default().to_string_lossy().into_owned();
    let dir = summary.parent().unwrap_or(Path::new("."));
    let samples = record::samples_file(dir, &name);
    if !samples.is_file() {
        return Err(RigError::input(format!(
            "{reference:?}: the run {} keeps no samples ({} is missing: a run writes it beside its \
             summary since `rig export` exists; run the scenario again)",
            dir.display(),
            samples.display()
        )));
    }
    Ok((summary, samples))
}

/// Exports the run `reference` (under the history root `root`) as `format` to `out`, by
/// default `<name>.<csv|parquet>` in the run's directory. A CSV's summary goes beside it as
/// `<out without its extension>.json` (in the run's directory: the run's own summary).
pub fn export(
    reference: &str,
    root: &Path,
    format: Format,
    out: Option<&Path>,
) -> Result<Exported, RigError> {
    let (summary_path, samples) = run_files(reference, root)?;
    let cols = record::read(&samples)?;
    let summary = std::fs::read_to_string(&summary_path)
        .map_err(|e| RigError::input(format!("{}: cannot read: {e}", summary_path.display())))?;
    let data = match out {
        Some(p) => p.to_path_buf(),
        None => summary_path.with_extension(format.extension()),
    };
    if data.is_dir() {
        return Err(RigError::input(format!(
            "--out {}: a directory; name the file to write (e.g. {})",
            data.display(),
            data.join(summary_path.with_extension(format.extension()).file_name().unwrap())
                .display()
        )));
    }
    let beside = data.with_extension("json");
    if format == Format::Csv && beside == data {
        return Err(RigError::input(format!(
            "--out {}: the summary is written beside the CSV as <name>.json; give the CSV another name",
            data.display()
        )));
    }
    let unwritable = |p: &Path, e: &dyn std::fmt::Display| {
        RigError::input(format!("--out {}: cannot write there: {e}", p.display()))
    };
    let parent = data.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    crate::output::files::prepare_dir(parent).map_err(|e| unwritable(&data, &e))?;
    let summary_out = match format {
        Format::Csv => {
            to_csv::write(&data, &cols).map_err(|e| unwritable(&data, &e))?;
            if !same_file(&beside, &summary_path) {
                crate::output::files::write_atomic(&beside, summary.as_bytes())
                    .map_err(|e| unwritable(&beside, &e))?;
            }
            Some(beside)
        }
        Format::Parquet => {
            to_parquet::write(&data, &cols, &summary).map_err(|e| unwritable(&data, &e))?;
            None
        }
    };
    let rows = cols.first().map_or(0, |c| c.values.len());
    Ok(Exported { data, summary: summary_out, rows, columns: cols.len() })
}

/// Whether two paths name one file (both existing and the same once resolved).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
