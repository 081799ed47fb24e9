//! What a run's results say about how they were made, and the rule that keeps them: the
//! provenance in the summary (versions, source revision, the resolved scenario and its hash) and
//! the overwrite check (no run silently replaces the results of a different run).

use crate::base::error::RigError;
use crate::config::resolve::Written;
use serde::Serialize;
use std::path::Path;

/// What was run and by what: enough to tell two results apart and to run one again.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct Provenance {
    /// The rig's version (Cargo.toml).
    pub rig_version: String,
    /// MuJoCo's version, as the linked library reports it.
    pub mujoco_version: String,
    /// `git rev-parse HEAD` of the source at build time (the commit; changes not yet
    /// committed are not marked), null when built outside a git checkout.
    pub source_revision: Option<String>,
    /// The scenario file, or the built-in scenario, as given on the command line.
    pub origin: Option<String>,
    /// The `--set KEY=VALUE` overrides (and `--record-hz`) as typed, in order.
    pub overrides: Vec<String>,
    /// FNV-1a 64-bit hash (hex) of the resolved scenario's TOML: equal hashes, same run.
    pub scenario_hash: String,
    /// The resolved scenario: every key, after overrides and defaults.
    pub scenario: serde_json::Value,
    /// Who computed the correction torques when that was not the rig: an outside controller
    /// (`rig serve`'s client, an FMU's master), as the law describes it. Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
}

/// Provenance of a run of the scenario `written` back: versions, source revision, the resolved
/// scenario and its hash (origin and overrides are filled in by `pipeline::run`).
pub fn provenance(written: &Written) -> Provenance {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated string.
    let mujoco = unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) };
    Provenance {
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
