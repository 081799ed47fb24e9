//! Writing results: every file appears whole or not at all.

use crate::base::error::RigError;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file and a rename (never half-written).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RigError> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, bytes).map_err(|e| RigError::other(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| RigError::other(format!("{}: {e}", path.display())))
}
