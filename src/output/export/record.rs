//! The run's own record of its samples: `<name>.samples.arrow` beside its summary, an Arrow
//! IPC file (the Arrow columnar format on disk; `pyarrow.ipc.open_file` reads it), one
//! float64 field per column with its unit and its series in the field's metadata, written
//! whole or not at all. Arrow is in the rig already (rerun's chunks are Arrow), so the file
//! costs no library of its own, and writing it is one copy of the samples the run holds.

use crate::base::error::RigError;
use crate::output::export::columns::Column;
use arrow::array::{Array, ArrayRef, Float64Array, RecordBatch};
use arrow::datatypes::{DataType, Field, Schema};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The samples file's name ending: `<name>.samples.arrow`.
pub const SUFFIX: &str = ".samples.arrow";
/// The field metadata key of a column's unit (in the samples file and in Parquet).
pub const UNIT: &str = "unit";
/// The field metadata key of the series a column belongs to.
pub const SERIES: &str = "series";

/// The samples file of the run named `name` in `dir`.
pub fn samples_file(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("{name}{SUFFIX}"))
}

/// The columns as one Arrow record batch: a non-nullable float64 field per column, its unit
/// and series in the field's metadata.
pub fn batch(cols: &[Column]) -> Result<RecordBatch, String> {
    let fields: Vec<Field> = cols
        .iter()
        .map(|c| {
            let meta = HashMap::from([
                (UNIT.to_string(), c.unit.clone()),
                (SERIES.to_string(), c.series.clone()),
            ]);
            Field::new(&c.name, DataType::Float64, false).with_metadata(meta)
        })
        .collect();
    let arrays: Vec<ArrayRef> =
        cols.iter().map(|c| Arc::new(Float64Array::from(c.values.clone())) as ArrayRef).collect();
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| e.to_string())
}

/// The columns of record batches of one schema (fields of another type than float64 are not
/// a run's samples: an error naming the field).
pub fn columns(schema: &Schema, batches: &[RecordBatch]) -> Result<Vec<Column>, String> {
    schema
        .fields()
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let meta = |k: &str| f.metadata().get(k).cloned().unwrap_or_default();
            let mut values = Vec::new();
            for b in batches {
                let a = b.column(i).as_any().downcast_ref::<Float64Array>().ok_or_else(|| {
                    format!("field {:?} is {}, not float64", f.name(), f.data_type())
                })?;
                if a.null_count() > 0 {
                    return Err(format!("field {:?} has missing values", f.name()));
                }
                values.extend_from_slice(a.values());
            }
            let series = Some(meta(SERIES)).filter(|s| !s.is_empty());
            Ok(Column {
                name: f.name().clone(),
                series: series.unwrap_or_else(|| f.name().clone()),
                unit: meta(UNIT),
                values,
            })
        })
        .collect()
}

/// Writes the columns to `path` (through `<file>.partial` and a rename).
pub fn write(path: &Path, cols: &[Column]) -> Result<(), RigError> {
    let bad =
        |e: String| RigError::other(format!("{}: cannot write the samples: {e}", path.display()));
    let b = batch(cols).map_err(bad)?;
    let mut bytes = Vec::new();
    let mut w = arrow::ipc::writer::FileWriter::try_new(&mut bytes, &b.schema())
        .map_err(|e| bad(e.to_string()))?;
    w.write(&b).map_err(|e| bad(e.to_string()))?;
    w.finish().map_err(|e| bad(e.to_string()))?;
    drop(w);
    crate::output::files::write_atomic(path, &bytes)
}

/// Reads a samples file back; bad input naming the file when it cannot be read or is not one.
pub fn read(path: &Path) -> Result<Vec<Column>, RigError> {
    let bad =
        |e: String| RigError::input(format!("{}: not a run's samples file: {e}", path.display()));
    let file = std::fs::File::open(path)
        .map_err(|e| RigError::input(format!("{}: cannot read: {e}", path.display())))?;
    let reader = arrow::ipc::reader::FileReader::try_new(std::io::BufReader::new(file), None)
        .map_err(|e| bad(e.to_string()))?;
    let schema = reader.schema();
    let batches: Vec<RecordBatch> =
        reader.collect::<Result<_, _>>().map_err(|e| bad(e.to_string()))?;
    columns(&schema, &batches).map_err(bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every bit comes back, NaN, infinities and −0 among them, with units and series.
    #[test]
    fn writes_and_reads_back_every_bit() {
        let dir = std::env::temp_dir().join(format!("gyro-rig-samples-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let odd = [f64::NAN, f64::INFINITY, -0.0, f64::MIN_POSITIVE / 3.0, 0.1 + 0.2, -1e300];
        let cols = vec![
            Column {
                name: "t_s".into(),
                series: "t_s".into(),
                unit: "s".into(),
                values: vec![0.0; 6],
            },
            Column {
                name: "v.x".into(),
                series: "v".into(),
                unit: "m/s".into(),
                values: odd.to_vec(),
            },
        ];
        let path = samples_file(&dir, "a");
        write(&path, &cols).unwrap();
        let back = read(&path).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(
            (back[1].name.as_str(), back[1].series.as_str(), back[1].unit.as_str()),
            ("v.x", "v", "m/s")
        );
        let bits = |c: &Column| c.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back[1]), bits(&cols[1]));
        std::fs::write(&path, b"not arrow").unwrap();
        let e = read(&path).unwrap_err().to_string();
        assert!(e.contains("a.samples.arrow") && e.contains("not a run's samples file"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
