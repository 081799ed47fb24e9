//! What a run's results say about how they were made, and the rule that keeps them: the
//! provenance in the summary (versions, source revision, the resolved scenario and its hash) and
//! the overwrite check (no run silently replaces the results of a different run).

use crate::base::error::RigError;
use crate::config::resolve::Written;
use std::path::Path;

/// Provenance of a run of the scenario `written` back: versions, source revision, the resolved
/// scenario and its hash (origin and overrides are filled in by `pipeline::run`).
pub fn provenance(written: &Written) -> crate::instruments::directional_gyro::summary::Provenance {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated string.
    let mujoco = unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) };
    crate::instruments::directional_gyro::summary::Provenance {
        rig_version: env!("CARGO_PKG_VERSION").into(),
        mujoco_version: mujoco.to_string_lossy().into_owned(),
        source_revision: option_env!("RIG_SOURCE_REVISION").map(String::from),
        origin: None,
        overrides: Vec::new(),
        scenario_hash: written.hash.clone(),
        scenario: written.json.clone(),
        controller: None,
    }
}

/// No run silently replaces the results of a different run: when `<dir>/<name>.json` holds a
/// summary whose scenario hash differs from this run's (`hash`), refuse (bad input, nothing
/// written) unless `overwrite`. A summary without a hash (older rig) is replaced.
pub fn check_overwrite(
    dir: &Path,
    name: &str,
    hash: &str,
    overwrite: bool,
) -> Result<(), RigError> {
    let path = dir.join(format!("{name}.json"));
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(());
    };
    let old: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
    let Some(old_hash) = old.pointer("/provenance/scenario_hash").and_then(|v| v.as_str()) else {
        return Ok(());
    };
    if overwrite || old_hash == hash {
        return Ok(());
    }
    let old_sets =
        old.pointer("/provenance/overrides").map(|v| v.to_string()).unwrap_or_else(|| "[]".into());
    Err(RigError::input(format!(
        "{} holds the results of a different run of {} (scenario hash {old_hash}, overrides {old_sets}; this run: {hash}): \
         not replaced. Leave out --out to keep both in the run history (out/NAME/…), or use another --out, --set name=NEW, or --force to replace it",
        path.display(),
        name
    )))
}
