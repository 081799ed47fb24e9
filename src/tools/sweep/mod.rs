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
    /// Per output over the rows with status `ok` (e.g. `drift_multibody_deg_per_h`): mean,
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
        serde_json::from_str(&text)
            .map_err(|e| RigError::input(format!("{}: not a sweep result: {e}", path.display())))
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
            ("drift_multibody_deg_per_h", drift),
            ("drift_simplified_deg_per_h", drift.map(|d| d * 1.01)),
            ("drift_closed_form_deg_per_h", Some(-5.2)),
            ("tilt_multibody_deg", drift.map(|d| d.abs().sqrt())),
            ("tilt_simplified_deg", None),
            ("tilt_closed_form_deg", Some(0.058)),
            ("azimuth_swing_multibody_deg", drift.map(|d| d / 3.0)),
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
                set(&mut r, "drift_simplified_deg_per_h", 20.0 * u(next()) - 10.0);
                set(&mut r, "drift_closed_form_deg_per_h", -u(next()) * 1e-3);
                set(&mut r, "tilt_multibody_deg", u(next()) * 1e-5);
                set(&mut r, "azimuth_swing_multibody_deg", u(next()) * 0.1);
                let w = f64::from_bits(next()).abs();
                r.wall_time_s = if w.is_finite() { w } else { 0.5 };
                r
            })
            .collect();
        let sweep = SweepResult {
            scenario: "s".into(),
            base_toml: String::new(),
            base_sets: Vec::new(),
            params: vec![Param { key: "k".into(), values: Vec::new() }],
            total_points: rows.len(),
            statistics: statistics(&rows),
            rows,
            partial: false,
            instrument: None,
        };
        let back: SweepResult =
            serde_json::from_str(&serde_json::to_string_pretty(&sweep).unwrap()).unwrap();
        assert_eq!(back.csv(), sweep.csv());
        for (a, b) in back.rows.iter().zip(&sweep.rows) {
            for c in ["drift_multibody_deg_per_h", "tilt_multibody_deg"] {
                assert_eq!(a.get(c).map(f64::to_bits), b.get(c).map(f64::to_bits));
            }
        }
        assert_eq!(
            serde_json::to_string(&back.statistics).unwrap(),
            serde_json::to_string(&sweep.statistics).unwrap()
        );
    }
}
