//! Writing results: every file appears whole or not at all.

use crate::base::error::RigError;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary `<file name>.partial` beside it and a rename
/// (never half-written).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RigError> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    std::fs::write(&tmp, bytes).map_err(|e| RigError::other(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| RigError::other(format!("{}: {e}", path.display())))
}

/// Creates `dir` if needed and checks that a file can be written in it, before any
/// computation: a directory that cannot be written is bad input (exit 2) naming the path.
pub fn prepare_dir(dir: &Path) -> Result<(), RigError> {
    let bad = |e: std::io::Error| {
        RigError::input(format!("output directory {}: cannot write there: {e}", dir.display()))
    };
    std::fs::create_dir_all(dir).map_err(bad)?;
    let probe = dir.join(format!(".rig-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(bad)?;
    std::fs::remove_file(&probe).map_err(bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The file appears whole under its own name; no temporary file is left beside it.
    #[test]
    fn writes_whole_file_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("gyro-rig-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("run.json");
        write_atomic(&path, b"{}").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"{}");
        assert!(!dir.join("run.json.partial").exists());
        assert!(
            write_atomic(&dir.join("missing/x.json"), b"{}").is_err(),
            "a missing directory is an error"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
