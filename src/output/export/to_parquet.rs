//! A run's samples as Parquet (the `parquet` crate's Arrow writer): one float64 column per
//! column of the samples, its unit in the field's metadata (`unit`), the run's summary JSON in
//! the file's key-value metadata (`gyro_rig.summary`); uncompressed, plain floats, so every
//! bit is kept.

use crate::base::error::RigError;
use crate::output::export::columns::Column;
use crate::output::export::record;
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::path::Path;

/// The key-value metadata key of the run's summary (its JSON text, as the run wrote it).
pub const SUMMARY_KEY: &str = "gyro_rig.summary";

/// The Parquet bytes of the columns with the summary's text in the metadata.
pub fn bytes(cols: &[Column], summary: &str) -> Result<Vec<u8>, String> {
    let b = record::batch(cols)?;
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(vec![KeyValue::new(SUMMARY_KEY.into(), summary.to_string())]))
        .set_dictionary_enabled(false)
        .build();
    let mut out = Vec::new();
    let mut w =
        ArrowWriter::try_new(&mut out, b.schema(), Some(props)).map_err(|e| e.to_string())?;
    w.write(&b).map_err(|e| e.to_string())?;
    w.close().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes the columns and the summary as Parquet to `path` (whole or not at all).
pub fn write(path: &Path, cols: &[Column], summary: &str) -> Result<(), RigError> {
    let b =
        bytes(cols, summary).map_err(|e| RigError::other(format!("{}: {e}", path.display())))?;
    crate::output::files::write_atomic(path, &b)
}

/// Reads a Parquet file the rig wrote back: its columns and the summary's text.
pub fn read(path: &Path) -> Result<(Vec<Column>, Option<String>), RigError> {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let bad = |e: String| RigError::input(format!("{}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| bad(e.to_string()))?;
    let summary = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == SUMMARY_KEY))
        .and_then(|k| k.value.clone());
    let schema = builder.schema().clone();
    let batches: Vec<_> = builder
        .build()
        .map_err(|e| bad(e.to_string()))?
        .collect::<Result<_, _>>()
        .map_err(|e| bad(e.to_string()))?;
    Ok((record::columns(&schema, &batches).map_err(bad)?, summary))
}
