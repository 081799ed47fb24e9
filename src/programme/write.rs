//! Writes a programme's report into its directory: `plots/`, `results.json`, `report.md`,
//! `report.html` and `junit.xml`, each whole or not at all.

use super::results::ProgrammeResult;
use super::runner::{Plan, RunRecord};
use crate::base::error::RigError;
use crate::output::files::write_atomic;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Writes every report file; returns their paths.
pub fn all(
    dir: &Path,
    plan: &Plan,
    runs: &BTreeMap<String, RunRecord>,
    result: &ProgrammeResult,
) -> Result<Vec<PathBuf>, RigError> {
    let plot_dir = dir.join("plots");
    let mut plots = BTreeMap::new();
    for (i, t) in result.tests.iter().enumerate() {
        let present: Vec<&RunRecord> = plan
            .runs
            .iter()
            .filter(|r| r.test == i)
            .filter_map(|r| super::runner::record(runs, r))
            .collect();
        if !present.is_empty() {
            plots.insert(t.name.clone(), super::plots::write(&plot_dir, t, &present)?);
        }
    }
    let files = [
        ("results.json", serde_json::to_string_pretty(result).expect("serialises")),
        ("report.md", super::report::markdown(result, runs)),
        ("report.html", super::html::page(result, runs, &plots)),
        ("junit.xml", super::junit::xml(result)),
    ];
    let mut out = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        write_atomic(&path, text.as_bytes())?;
        out.push(path);
    }
    Ok(out)
}
