//! Running a sweep's points: each point's scenario run by its instrument
//! (`Instrument::sweep_point`: the closed form, the simplified model and the multibody run), on
//! the work queue's threads, checkpointed as points finish, stopped as a run is.

use crate::base::monitor::Monitor;
use crate::instrument::options::{Invocation, RunOptions};
use crate::tools::sweep::SweepResult;
use crate::tools::sweep::row::{Columns, Row, is_done};
use crate::tools::sweep::spec::SweepSpec;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// One point: its scenario, its instrument's columns (in its order: a column written only for
/// some sweeps left out where the point has no value) and how its run ended.
fn run_point(
    spec: &SweepSpec,
    index: usize,
    record_dir: Option<&Path>,
    monitor: Option<&Arc<Monitor>>,
) -> Row {
    let values = spec.point(index);
    let mut row = Row { index, values: values.clone(), status: "ok".into(), ..Row::default() };
    let mut sc = match spec.scenario(&values) {
        Ok(s) => s,
        Err(e) => {
            row.status = format!("error: {e}");
            return row;
        }
    };
    sc.name = format!("{}-p{index:04}", sc.name);
    let it = match crate::instruments::of(&sc) {
        Ok(it) => it,
        Err(e) => {
            row.status = format!("error: {e}");
            return row;
        }
    };
    let point = it.sweep_point(&sc, &point_options(spec, &values, record_dir, monitor));
    row.columns = Columns(
        it.part()
            .sweep_columns
            .iter()
            .filter_map(|c| {
                let v = point.values.iter().find(|(n, _)| *n == c.name).and_then(|(_, v)| *v);
                (c.when.is_none() || v.is_some()).then(|| (c.name.to_string(), v))
            })
            .collect(),
    );
    match point.run {
        Ok(s) => {
            row.warnings = s.head().warnings.clone();
            row.steps = s.head().steps;
            row.wall_time_s = s.head().wall_time_s;
            row.status = s.status();
        }
        Err(e) => row.status = format!("error: {e}"),
    }
    row
}

/// How a point's run is asked for: its provenance (the sweep's origin and the point's
/// overrides) and where it writes. The sweep itself refuses to replace a different sweep's
/// results, so a point may replace its own files in points/.
fn point_options(
    spec: &SweepSpec,
    values: &[String],
    record_dir: Option<&Path>,
    monitor: Option<&Arc<Monitor>>,
) -> RunOptions {
    let invocation = Invocation {
        origin: Some(spec.origin.clone()),
        overrides: spec
            .base_sets
            .iter()
            .cloned()
            .chain(spec.params.iter().zip(values).map(|(p, v)| format!("{}={v}", p.key)))
            .collect(),
        overwrite: true,
    };
    RunOptions {
        out_dir: record_dir.map(Path::to_path_buf),
        record: record_dir.is_some(),
        invocation,
        monitor: monitor.cloned(),
        ..RunOptions::default()
    }
}

/// How to run a sweep (not what: that is the [`SweepSpec`]).
#[derive(Debug, Clone, Default)]
pub struct Settings<'a> {
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// `(i, n)`: every n-th point starting at i−1; all when `None`.
    pub shard: Option<(usize, usize)>,
    /// Write each point's recording and summary here.
    pub record_dir: Option<&'a Path>,
    pub progress: bool,
    /// Rows already done (`--resume`): kept, their points not run again.
    pub done: Vec<Row>,
    /// Write `sweep.csv` and `sweep.json` here as points finish (at most every
    /// [`CHECKPOINT_EVERY_S`]), so a killed sweep keeps its finished points.
    pub checkpoint: Option<&'a Path>,
    /// Watched by the caller ([`Monitor`]): a stop request acts as SIGINT does (no new point
    /// starts, running points stop and are kept as interrupted); the progress count is the
    /// number of finished points.
    pub monitor: Option<Arc<Monitor>>,
}

/// Least interval between checkpoint writes (s of wall time).
pub const CHECKPOINT_EVERY_S: f64 = 2.0;

/// Runs the points of `shard` (`(i, n)`: every n-th point starting at i−1; all when `None`)
/// on `jobs` threads.
pub fn run(
    spec: &SweepSpec,
    jobs: usize,
    shard: Option<(usize, usize)>,
    record_dir: Option<&Path>,
    progress: bool,
) -> SweepResult {
    run_with(spec, &Settings { jobs, shard, record_dir, progress, ..Settings::default() })
}

/// Runs the points of the shard not already done, on threads. On SIGINT/SIGTERM
/// ([`crate::base::interrupt`]) no new point starts, running points stop at their next
/// observation and are kept with status `interrupted at T s`; the result is `partial`.
pub fn run_with(spec: &SweepSpec, set: &Settings) -> SweepResult {
    let base = spec.base().map(|s| s.name).unwrap_or_default();
    let done: std::collections::BTreeMap<usize, Row> =
        set.done.iter().filter(|r| is_done(r)).map(|r| (r.index, r.clone())).collect();
    let indices: Vec<usize> = (0..spec.len())
        .filter(|i| match set.shard {
            Some((k, n)) => i % n == k - 1,
            None => true,
        })
        .filter(|i| !done.contains_key(i))
        .collect();
    let rows = Mutex::new(vec![None; indices.len()]);
    let last_checkpoint = Mutex::new(std::time::Instant::now());
    let bar = crate::output::progress::progress_bar(indices.len() as u64, "points", set.progress);
    let collect = |rows: &[Option<Row>]| -> SweepResult {
        let mut all: Vec<Row> =
            done.values().cloned().chain(rows.iter().flatten().cloned()).collect();
        all.sort_by_key(|r| r.index);
        let partial = rows.iter().any(|r| r.as_ref().is_none_or(|r| !is_done(r)));
        spec.result(base.clone(), all, partial)
    };
    crate::tools::pool::run_queue(
        indices.len(),
        set.jobs,
        || set.monitor.as_ref().is_some_and(|m| m.stop_requested()),
        |k| run_point(spec, indices[k], set.record_dir, set.monitor.as_ref()),
        |k, row| {
            if let Some(m) = &set.monitor {
                m.add_progress(1);
            }
            let mut guard = rows.lock().expect("no panics while holding the lock");
            guard[k] = Some(row);
            if let Some(dir) = set.checkpoint {
                let mut last = last_checkpoint.lock().expect("no panics while holding the lock");
                if last.elapsed().as_secs_f64() >= CHECKPOINT_EVERY_S {
                    // Best effort: the final write reports errors.
                    let _ = collect(&guard).write_tables(dir);
                    *last = std::time::Instant::now();
                }
            }
            drop(guard);
            if let Some(b) = &bar {
                b.inc(1);
            }
        },
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    collect(&rows.into_inner().expect("lock"))
}
