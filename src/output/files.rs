//! Writing results: every file appears whole or not at all.

use crate::base::error::RigError;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file and a rename (never half-written).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RigError> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, bytes).map_err(|e| RigError::other(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| RigError::other(format!("{}: {e}", path.display())))
}

/// Creates `dir` if needed and checks that a file can be written in it, before any
/// computation: a directory that cannot be written is bad input (exit 2) naming the path.
pub fn prepare_dir(dir: &Path) -> Result<(), RigError> {
    let bad = |e: std::io::Error| RigError::input(format!("output directory {}: cannot write there: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(bad)?;
    let probe = dir.join(format!(".rig-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(bad)?;
    std::fs::remove_file(&probe).map_err(bad)
}
