//! Parameter sweeps: one or two scenario keys over lists of values, every point run with its
//! instrument's multibody model, simplified model and closed form; parallel on threads (each
//! point its own MuJoCo model and data), shardable across a cluster, mergeable.
//!
//! Results depend only on the points, never on `--jobs` or the shard: rows are keyed by the
//! point's index in the full grid (first parameter outermost). The engine knows no instrument:
//! a point's columns are its instrument's (`Instrument::sweep_point`, `Part::sweep_columns`).
//!
//! value (`--values`, `--shard`) · row (one point's row) · stats (Student-t statistics) · spec
//! (the grid and each point's scenario) · points (running them) · resume (`--resume`, merging
//! shards) · csv (`sweep.csv`) · plots (the headline number's plots).

pub mod csv;
pub mod plots;
pub mod points;
pub mod resume;
pub mod row;
pub mod spec;
pub mod stats;
pub mod value;

use crate::base::error::RigError;
use crate::instrument::Instrument;
pub use crate::instrument::summary::INTERRUPTED;
use crate::output::files::write_atomic;
pub use points::{CHECKPOINT_EVERY_S, Settings, run, run_with};
pub use resume::{carry_over, difference, merge_named, missing_points, ranges};
pub use row::{Columns, Row, is_done};
use serde::{Deserialize, Serialize};
pub use spec::{Param, SweepSpec};
pub use stats::{Statistic, statistics, student_t_quantile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
pub use value::{parse_shard, parse_values};

/// A whole sweep (or a shard of one).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepResult {
    pub scenario: String,
    /// The base scenario's TOML text and the `--set` overrides applied to every point.
    pub base_toml: String,
    pub base_sets: Vec<String>,
    pub params: Vec<Param>,
    /// Total points in the full grid (all shards).
    pub total_points: usize,
    pub rows: Vec<Row>,
    /// Not every point asked for has finished (interrupted, or a merge with
    /// `--allow-partial`): rows with status `ok` or `diverged …` are done, the rest are not.
    #[serde(default)]
    pub partial: bool,
    /// Per output over the rows with status `ok` (e.g. the directional gyro's `drift_deg_per_h`): mean,
    /// sample standard deviation and the Student-t 95% interval of the mean. Recomputed from
    /// the rows by [`SweepResult::merge`], in index order, so a merged sweep carries the same
    /// bits as one run in a single process.
    #[serde(default)]
    pub statistics: BTreeMap<String, Statistic>,
    /// The base scenario's instrument as it names it (absent: the default instrument): whose
    /// columns the rows have.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instrument: Option<String>,
}

impl SweepResult {
    /// The sweep's instrument (`None` when it is not registered).
    pub fn instrument(&self) -> Option<&'static dyn Instrument> {
        match &self.instrument {
            None => Some(crate::instruments::default()),
            Some(name) => crate::instruments::named(name),
        }
    }

    /// Writes `sweep.csv` and `sweep.json` into `dir` (a checkpoint; [`Self::write`] adds the
    /// plots).
    pub fn write_tables(&self, dir: &Path) -> Result<(), RigError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| RigError::other(format!("{}: {e}", dir.display())))?;
        write_atomic(&dir.join("sweep.csv"), self.csv().as_bytes())?;
        let json = serde_json::to_string_pretty(self).expect("sweep serialises");
        write_atomic(&dir.join("sweep.json"), json.as_bytes())
    }

    /// Writes `sweep.csv`, `sweep.json` and the plots into `dir`; returns the plot paths.
    pub fn write(&self, dir: &Path, spec: &SweepSpec) -> Result<Vec<PathBuf>, RigError> {
        self.write_tables(dir)?;
        self.plots(dir, spec)
    }

    /// Reads `sweep.json` from a result directory.
    pub fn read(dir: &Path) -> Result<SweepResult, RigError> {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| RigError::input(format!("{}: {e}", path.display())))?;
        let sweep: SweepResult = serde_json::from_str(&text)
            .map_err(|e| RigError::input(format!("{}: not a sweep result: {e}", path.display())))?;
        Ok(sweep.with_current_names(&path))
    }

    /// The sweep with columns written under an old name ([`crate::instrument::Part::renamed_columns`])
    /// renamed, in its rows and its statistics, and a deprecation note on stderr naming `path`
    /// and the names; unchanged when it has none (values untouched: a renamed sweep carries the
    /// same bits).
    pub fn with_current_names(mut self, path: &Path) -> SweepResult {
        let Some(part) = self.instrument().map(|it| it.part()) else { return self };
        let mut renamed = std::collections::BTreeSet::new();
        for row in &mut self.rows {
            for (name, _) in &mut row.columns.0 {
                if let Some(new) = part.renamed_column(name) {
                    renamed.insert(format!("{name} → {new}"));
                    *name = new.to_string();
                }
            }
        }
        let statistics = std::mem::take(&mut self.statistics);
        self.statistics = statistics
            .into_iter()
            .map(|(name, s)| match part.renamed_column(&name) {
                Some(new) => {
                    renamed.insert(format!("{name} → {new}"));
                    (new.to_string(), s)
                }
                None => (name, s),
            })
            .collect();
        if !renamed.is_empty() {
            eprintln!(
                "note: {}: read its columns under their new names ({}); the old names are read \
                 for one release only (docs/results.md#renamed-fields)",
                path.display(),
                renamed.into_iter().collect::<Vec<_>>().join(", ")
            );
        }
        self
    }

    /// The spec that produced this result (for plots after a merge).
    pub fn spec(&self) -> SweepSpec {
        SweepSpec {
            base_toml: self.base_toml.clone(),
            origin: format!("sweep base scenario {}", self.scenario),
            base_sets: self.base_sets.clone(),
            params: self.params.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: usize, drift: Option<f64>, status: &str) -> Row {
        let cols = [
            ("drift_deg_per_h", drift),
            ("simplified.drift_deg_per_h", drift.map(|d| d * 1.01)),
            ("analytic.drift_deg_per_h", Some(-5.2)),
            ("tilt_amplitude_deg", drift.map(|d| d.abs().sqrt())),
            ("simplified.tilt_amplitude_deg", None),
            ("analytic.tilt_amplitude_deg", Some(0.058)),
            ("azimuth_swing_deg", drift.map(|d| d / 3.0)),
        ];
        Row {
            index,
            values: vec![format!("{index}")],
            status: status.into(),
            columns: Columns(cols.iter().map(|(n, v)| (n.to_string(), *v)).collect()),
            steps: 1000,
            wall_time_s: 0.1 * index as f64,
            warnings: Vec::new(),
        }
    }

    /// A whole sweep of the default instrument over one key with these rows.
    fn sweep_of(rows: Vec<Row>) -> SweepResult {
        SweepResult {
            scenario: "s".into(),
            base_toml: String::new(),
            base_sets: Vec::new(),
            params: vec![Param { key: "k".into(), values: Vec::new() }],
            total_points: rows.len(),
            statistics: statistics(&rows),
            rows,
            partial: false,
            instrument: None,
        }
    }

    fn set(r: &mut Row, name: &str, v: f64) {
        r.columns.0.iter_mut().find(|(n, _)| n == name).expect("a column").1 = Some(v);
    }

    /// sweep.json read back gives the same bits (serde_json's `float_roundtrip`: its default
    /// parser may be off by one ulp): 2000 rows of full-precision values from a fixed-seed
    /// generator (outputs of the size a sweep gives; wall time over the whole f64 range),
    /// through the JSON of a sweep, to identical CSV bytes and statistics.
    #[test]
    fn sweep_json_round_trips_every_bit() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let u = |b: u64| (b >> 11) as f64 / (1u64 << 53) as f64;
        let rows: Vec<Row> = (0..2000)
            .map(|i| {
                let mut r = row(i, Some(20.0 * u(next()) - 10.0), "ok");
                set(&mut r, "simplified.drift_deg_per_h", 20.0 * u(next()) - 10.0);
                set(&mut r, "analytic.drift_deg_per_h", -u(next()) * 1e-3);
                set(&mut r, "tilt_amplitude_deg", u(next()) * 1e-5);
                set(&mut r, "azimuth_swing_deg", u(next()) * 0.1);
                let w = f64::from_bits(next()).abs();
                r.wall_time_s = if w.is_finite() { w } else { 0.5 };
                r
            })
            .collect();
        let sweep = sweep_of(rows);
        let back: SweepResult =
            serde_json::from_str(&serde_json::to_string_pretty(&sweep).unwrap()).unwrap();
        assert_eq!(back.csv(), sweep.csv());
        for (a, b) in back.rows.iter().zip(&sweep.rows) {
            for c in ["drift_deg_per_h", "tilt_amplitude_deg"] {
                assert_eq!(a.get(c).map(f64::to_bits), b.get(c).map(f64::to_bits));
            }
        }
        assert_eq!(
            serde_json::to_string(&back.statistics).unwrap(),
            serde_json::to_string(&sweep.statistics).unwrap()
        );
    }

    /// A sweep written under the directional gyro's old column names reads back under the new
    /// ones, every value and statistic the same bits, and a sweep under the new names as it is.
    #[test]
    fn an_old_sweep_reads_under_the_new_names() {
        let rows: Vec<Row> = (0..3).map(|i| row(i, Some(-5.0 - 0.1 * i as f64), "ok")).collect();
        let new = sweep_of(rows);
        let part = new.instrument().expect("the default instrument").part();
        let mut old = new.clone();
        for r in &mut old.rows {
            for (name, _) in &mut r.columns.0 {
                let was = part.renamed_columns.iter().find(|(_, n)| n == name).expect("renamed");
                *name = was.0.to_string();
            }
        }
        old.statistics = old
            .statistics
            .into_iter()
            .map(|(k, s)| {
                (part.renamed_columns.iter().find(|(_, n)| *n == k).expect("renamed").0.into(), s)
            })
            .collect();
        assert!(old.rows[0].get("drift_multibody_deg_per_h").is_some());
        let dir = std::env::temp_dir().join(format!("rig-old-sweep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("sweep.json"), serde_json::to_string(&old).unwrap()).unwrap();
        let back = SweepResult::read(&dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(back.csv(), new.csv());
        assert_eq!(
            serde_json::to_string(&back.statistics).unwrap(),
            serde_json::to_string(&new.statistics).unwrap()
        );
        assert_eq!(new.clone().with_current_names(Path::new("new")), new);
    }
}
