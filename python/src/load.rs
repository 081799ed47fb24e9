//! `gyro_rig.load(RUN)`: a finished run's summary and samples, read back from its directory
//! (its summary and `<name>.samples.arrow`, crate gyro_rig::output::export), for any instrument.

use crate::errors::to_py_err;
use gyro_rig::output::export::{record, run::run_files};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use std::path::PathBuf;

/// A finished run named as `rig export` names it (its directory, its summary file, NAME or
/// NAME~K under `runs_dir`). Returns a dict: `summary` (its JSON text), `samples` (per series,
/// in the run's order: its values row after row as little-endian float64 bytes and its columns
/// per row, as `run` gives them), `columns` (per column, in order: name, series, unit) and
/// `directory`. A run without samples, or none at all, is ScenarioError naming it.
#[pyfunction]
pub fn load<'py>(py: Python<'py>, run: &str, runs_dir: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let (summary_path, samples_path) = run_files(run, &runs_dir).map_err(to_py_err)?;
    let summary = std::fs::read_to_string(&summary_path).map_err(|e| {
        crate::errors::ScenarioError::new_err(format!(
            "{}: cannot read: {e}",
            summary_path.display()
        ))
    })?;
    let cols = record::read(&samples_path).map_err(to_py_err)?;
    let samples = PyDict::new(py);
    let mut at = 0;
    while at < cols.len() {
        let series = &cols[at].series;
        let n = cols[at..].iter().take_while(|c| &c.series == series).count();
        let group = &cols[at..at + n];
        let rows = group[0].values.len();
        let bytes: Vec<u8> = (0..rows)
            .flat_map(|i| group.iter().map(move |c| c.values[i]))
            .flat_map(f64::to_le_bytes)
            .collect();
        samples.set_item(series, (PyByteArray::new(py, &bytes), n))?;
        at += n;
    }
    let d = PyDict::new(py);
    d.set_item("summary", summary)?;
    d.set_item("samples", samples)?;
    let columns: Vec<(&str, &str, &str)> =
        cols.iter().map(|c| (c.name.as_str(), c.series.as_str(), c.unit.as_str())).collect();
    d.set_item("columns", columns)?;
    let dir = summary_path.parent().map(|p| p.display().to_string()).unwrap_or_default();
    d.set_item("directory", dir)?;
    Ok(d)
}
