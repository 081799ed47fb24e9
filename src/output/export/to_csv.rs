//! A run's samples as CSV (the `csv` crate): a header row of the column names, a second row
//! of their units, then one row per observation; every number in Rust's shortest form that
//! parses back to the same float (`{:?}`: `0.1`, `1e-7`, `NaN`, `inf`, `-0.0`).

use crate::base::error::RigError;
use crate::output::export::columns::Column;
use std::path::Path;

/// The CSV text of the columns (all of one length).
pub fn text(cols: &[Column]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(cols.iter().map(|c| c.name.as_str())).map_err(|e| e.to_string())?;
    w.write_record(cols.iter().map(|c| c.unit.as_str())).map_err(|e| e.to_string())?;
    let rows = cols.first().map_or(0, |c| c.values.len());
    let mut cells = Vec::with_capacity(cols.len());
    for i in 0..rows {
        cells.clear();
        cells.extend(cols.iter().map(|c| format!("{:?}", c.values[i])));
        w.write_record(&cells).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

/// Writes the columns as CSV to `path` (whole or not at all).
pub fn write(path: &Path, cols: &[Column]) -> Result<(), RigError> {
    let bytes = text(cols).map_err(|e| RigError::other(format!("{}: {e}", path.display())))?;
    crate::output::files::write_atomic(path, &bytes)
}

/// Reads a CSV the rig wrote back: its columns (names, units, values).
pub fn read(path: &Path) -> Result<Vec<Column>, RigError> {
    let bad = |e: String| RigError::input(format!("{}: {e}", path.display()));
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(path)
        .map_err(|e| bad(e.to_string()))?;
    let mut rows = r.records();
    let mut next = || rows.next().transpose().map_err(|e| bad(e.to_string()));
    let names = next()?.ok_or_else(|| bad("no header row".into()))?;
    let units = next()?.ok_or_else(|| bad("no unit row".into()))?;
    let mut cols: Vec<Column> = names
        .iter()
        .zip(units.iter())
        .map(|(n, u)| Column { name: n.into(), series: n.into(), unit: u.into(), values: vec![] })
        .collect();
    while let Some(row) = next()? {
        for (c, cell) in cols.iter_mut().zip(row.iter()) {
            c.values.push(cell.parse().map_err(|e| bad(format!("{cell:?} in {}: {e}", c.name)))?);
        }
    }
    Ok(cols)
}
