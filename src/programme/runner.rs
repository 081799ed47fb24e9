//! Running a programme: every run of every test on the sweep's work queue
//! ([`crate::tools::pool`]), longest first; each finished run written at once to
//! `DIR/runs/<id>.json` (whole or not at all), so an interrupt of any kind, SIGKILL included,
//! loses only the runs in progress, and `--resume` runs only the others. `--shard I/N` takes
//! every N-th run of the programme's run list; `merge` joins shard directories.

use super::spec::Programme;
use crate::base::error::RigError;
use crate::instrument::options::{Invocation, RunOptions};
use crate::output::files::write_atomic;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// One run of a test in the programme's run list.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PlannedRun {
    pub id: String,
    pub test: usize,
    pub member: usize,
    pub values: Vec<String>,
    /// The resolved scenario's hash: a finished run is kept by `--resume` only if it matches.
    pub scenario_hash: String,
    /// Steps to take (the queue's cost estimate: the longest runs go first).
    pub steps: f64,
    /// The id of an earlier run of the plan with the same resolved scenario (all but its
    /// name): this run is not run again but judged on that one's record.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub same_as: Option<String>,
}

impl PlannedRun {
    /// The id of the record this run is judged on (its own, or the shared run's).
    pub fn stored_as(&self) -> &str {
        self.same_as.as_deref().unwrap_or(&self.id)
    }
}

/// The record of a planned run, if it is there.
pub fn record<'a>(runs: &'a BTreeMap<String, RunRecord>, r: &PlannedRun) -> Option<&'a RunRecord> {
    runs.get(r.stored_as())
}

/// `DIR/plan.json`: the programme as resolved and its runs.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Plan {
    pub programme: Programme,
    pub runs: Vec<PlannedRun>,
}

/// The plotted series of a run (deg against s): the observations, or for a long run the
/// min/max band of 1000 time bins (pairs `(t_start, low), (t_end, high)`). The directional
/// gyro's are H's azimuth change α − α₀ and tilt β; the gyro-compass's its heading error and
/// the spin axis' tilt θ (`instrument`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Trace {
    pub band: bool,
    pub azimuth_deg: Vec<(f64, f64)>,
    pub tilt_deg: Vec<(f64, f64)>,
    /// The run's instrument as its scenario names it (absent: the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instrument: Option<String>,
}

/// Machine-dependent numbers of a run, kept apart from the results.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
pub struct RunTiming {
    pub cpu_s: f64,
    pub wall_s: f64,
}

/// `DIR/runs/<id>.json`: one finished run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunRecord {
    pub id: String,
    pub test: String,
    pub member: usize,
    pub values: Vec<String>,
    pub overrides: Vec<String>,
    pub scenario_hash: String,
    /// `ok`, `diverged at T s: …` or `error: …`.
    pub status: String,
    /// The run summary (docs/cli.md#summary-json) without `wall_time_s`, which is in `timing`.
    pub summary: Option<serde_json::Value>,
    pub trace: Trace,
    pub timing: RunTiming,
}

/// Bins of a stored trace (the plots are 1000 px wide).
const TRACE_BINS: usize = 1000;

impl Plan {
    /// Resolves every run (scenario, hash, cost) and checks each against its model (the
    /// timestep bound, the MJCF): bad input before anything runs.
    pub fn new(programme: Programme) -> Result<Plan, RigError> {
        let mut runs = Vec::new();
        // Scenario (without its name) → the first run of it: the model is checked once, and a
        // run repeated in another test (a claim judged twice on one motion) runs once.
        let mut first: BTreeMap<String, String> = BTreeMap::new();
        for (i, k) in programme.runs() {
            let t = &programme.tests[i];
            let (s, _) = t.scenario(k)?;
            let (_, hash) = crate::config::resolve::scenario_hash(&s);
            let mut key = s.clone();
            key.name = String::new();
            let (_, model_key) = crate::config::resolve::scenario_hash(&key);
            let same_as = first.get(&model_key).cloned();
            if same_as.is_none() {
                first.insert(model_key, t.run_id(k));
                let checked = crate::instruments::of(&s).and_then(|it| it.check(&s));
                checked.map_err(|e| match e {
                    RigError::Input(m) => RigError::input(format!(
                        "{}: test {:?}, run {}: {m}",
                        programme.origin,
                        t.name,
                        t.run_id(k)
                    )),
                    other => other,
                })?;
            }
            runs.push(PlannedRun {
                id: t.run_id(k),
                test: i,
                member: k,
                values: t.sweep_spec().point(k),
                scenario_hash: hash,
                steps: s.sim.duration_s / s.sim.timestep_s,
                same_as,
            });
        }
        Ok(Plan { programme, runs })
    }

    /// The runs of shard `(i, n)`: every n-th of the runs to run (those not sharing another's),
    /// starting at the i-th.
    pub fn shard(&self, shard: Option<(usize, usize)>) -> Vec<&PlannedRun> {
        self.runs
            .iter()
            .filter(|r| r.same_as.is_none())
            .enumerate()
            .filter(|(j, _)| shard.is_none_or(|(i, n)| j % n == i - 1))
            .map(|(_, r)| r)
            .collect()
    }

    pub fn read(dir: &Path) -> Result<Plan, RigError> {
        let path = dir.join("plan.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| RigError::input(format!("{}: {e}", path.display())))?;
        serde_json::from_str(&text)
            .map_err(|e| RigError::input(format!("{}: not a programme plan: {e}", path.display())))
    }

    pub fn write(&self, dir: &Path) -> Result<(), RigError> {
        write_atomic(
            &dir.join("plan.json"),
            serde_json::to_string_pretty(self).expect("serialises").as_bytes(),
        )
    }
}

/// The stored series of a run: its instrument's two plotted ones (`Samples::trace`), and the
/// instrument as its scenario names it (none: the default).
fn trace(out: &crate::instrument::RunOutput, instrument: Option<String>) -> Trace {
    let [a, b] = out.samples.trace();
    Trace { instrument, ..banded(a, b) }
}

/// The two series, as min/max bands when they are long.
fn banded(a: Vec<(f64, f64)>, b: Vec<(f64, f64)>) -> Trace {
    match (
        crate::output::plot::min_max_band(&a, TRACE_BINS),
        crate::output::plot::min_max_band(&b, TRACE_BINS),
    ) {
        (Some(a), Some(b)) => Trace { band: true, azimuth_deg: a, tilt_deg: b, ..Trace::default() },
        _ => Trace { band: false, azimuth_deg: a, tilt_deg: b, ..Trace::default() },
    }
}

/// Runs one member of a test; `None` when it was interrupted (not done: `--resume` runs it).
fn run_one(plan: &Plan, run: &PlannedRun) -> Option<RunRecord> {
    let test = &plan.programme.tests[run.test];
    let (cpu0, wall0) = (crate::tools::pool::thread_cpu_s(), Instant::now());
    let mut rec = RunRecord {
        id: run.id.clone(),
        test: test.name.clone(),
        member: run.member,
        values: run.values.clone(),
        overrides: Vec::new(),
        scenario_hash: run.scenario_hash.clone(),
        status: "ok".into(),
        summary: None,
        trace: Trace::default(),
        timing: RunTiming::default(),
    };
    let outcome = test.scenario(run.member).and_then(|(s, sets)| {
        rec.overrides = sets.clone();
        let opts = RunOptions {
            invocation: Invocation {
                origin: Some(test.scenario_origin.clone()),
                overrides: sets,
                overwrite: true,
            },
            ..RunOptions::default()
        };
        crate::instruments::run(&s, &opts).map(|out| {
            let t = trace(&out, s.instrument.clone());
            (out.summary, t)
        })
    });
    match outcome {
        Ok((summary, run_trace)) => {
            if summary.head().interrupted {
                return None;
            }
            if summary.head().diverged {
                rec.status = summary.status();
            }
            let mut v = summary.value();
            if let Some(o) = v.as_object_mut() {
                o.remove("wall_time_s");
            }
            rec.summary = Some(v);
            rec.trace = run_trace;
        }
        Err(e) => rec.status = format!("error: {e}"),
    }
    rec.timing = RunTiming {
        cpu_s: crate::tools::pool::thread_cpu_s() - cpu0,
        wall_s: wall0.elapsed().as_secs_f64(),
    };
    Some(rec)
}

/// Whether a stored run is finished work (`ok` or diverged: a divergence is a result).
pub fn is_done(r: &RunRecord) -> bool {
    r.status == "ok" || r.status.starts_with("diverged")
}

fn runs_dir(dir: &Path) -> PathBuf {
    dir.join("runs")
}

/// The finished runs stored in `dir` that belong to `plan` (same id and scenario hash).
pub fn stored_runs(dir: &Path, plan: &Plan) -> BTreeMap<String, RunRecord> {
    let mut out = BTreeMap::new();
    for r in plan.runs.iter().filter(|r| r.same_as.is_none()) {
        let path = runs_dir(dir).join(format!("{}.json", r.id));
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let Ok(rec) = serde_json::from_str::<RunRecord>(&text) else {
            continue;
        };
        if rec.scenario_hash == r.scenario_hash && is_done(&rec) {
            out.insert(rec.id.clone(), rec);
        }
    }
    out
}

/// How to run a programme.
#[derive(Debug, Clone, Default)]
pub struct Settings {
    pub jobs: usize,
    pub shard: Option<(usize, usize)>,
    /// Keep the finished runs in the directory and run only the others.
    pub resume: bool,
    /// Replace a different programme's results in the directory.
    pub force: bool,
    pub progress: bool,
}

/// What a `run` did, for the report's timing.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Session {
    pub workers: usize,
    pub wall_s: f64,
    /// CPU time of the runs this invocation ran (each on its worker thread).
    pub cpu_s: f64,
    pub runs_run: usize,
    pub runs_resumed: usize,
}

/// Refuses (bad input) a directory that holds another programme's results, unless `force`
/// or `resume`: with `resume` a stored run is kept only if its id and resolved scenario are
/// those of a run of this programme, so a programme whose limits changed is judged again
/// without running anything.
fn check_dir(dir: &Path, plan: &Plan, set: &Settings) -> Result<(), RigError> {
    if set.resume || set.force || !dir.join("plan.json").exists() {
        return Ok(());
    }
    let old = Plan::read(dir)?;
    if old.programme.hash == plan.programme.hash {
        return Ok(());
    }
    Err(RigError::input(format!(
        "--out {} holds the results of a different programme ({}, hash {}): not replaced. Use another --out, --resume to keep \
         its runs that are unchanged, or --force to replace them",
        dir.display(),
        old.programme.name,
        old.programme.hash
    )))
}

/// Runs the shard's runs not already done (with `resume`) and returns every finished run now
/// in `dir` (for the report) and what this invocation did.
pub fn run(
    plan: &Plan,
    dir: &Path,
    set: &Settings,
) -> Result<(BTreeMap<String, RunRecord>, Session), RigError> {
    check_dir(dir, plan, set)?;
    crate::output::files::prepare_dir(dir)?;
    std::fs::create_dir_all(runs_dir(dir))
        .map_err(|e| RigError::other(format!("{}: {e}", runs_dir(dir).display())))?;
    let kept = if set.resume { stored_runs(dir, plan) } else { BTreeMap::new() };
    if !set.resume {
        // A fresh run: no result of an earlier one may stay behind in the report.
        for r in &plan.runs {
            let _ = std::fs::remove_file(runs_dir(dir).join(format!("{}.json", r.id)));
        }
    }
    plan.write(dir)?;
    let mut todo: Vec<&PlannedRun> = plan
        .shard(set.shard)
        .into_iter()
        .filter(|r| r.same_as.is_none() && !kept.contains_key(&r.id))
        .collect();
    // Longest first: the queue then ends with short runs, and the cores finish together.
    todo.sort_by(|a, b| b.steps.total_cmp(&a.steps).then(a.id.cmp(&b.id)));
    let workers = set.jobs.max(1).min(todo.len().max(1));
    let done = Mutex::new(kept.clone());
    let error = Mutex::new(None);
    let bar = crate::output::progress::progress_bar(todo.len() as u64, "runs", set.progress);
    let wall = Instant::now();
    crate::tools::pool::run_queue(
        todo.len(),
        workers,
        || false,
        |k| run_one(plan, todo[k]),
        |_, rec| {
            let Some(rec) = rec else { return };
            let path = runs_dir(dir).join(format!("{}.json", rec.id));
            if let Err(e) =
                write_atomic(&path, serde_json::to_string(&rec).expect("serialises").as_bytes())
            {
                *error.lock().expect("lock") = Some(e);
            }
            done.lock().expect("lock").insert(rec.id.clone(), rec);
            if let Some(b) = &bar {
                b.inc(1);
            }
        },
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(e) = error.into_inner().expect("lock") {
        return Err(e);
    }
    let done = done.into_inner().expect("lock");
    let ran: Vec<&RunRecord> = done.values().filter(|r| !kept.contains_key(&r.id)).collect();
    let inv = Session {
        workers,
        wall_s: wall.elapsed().as_secs_f64(),
        cpu_s: ran.iter().map(|r| r.timing.cpu_s).sum(),
        runs_run: ran.len(),
        runs_resumed: kept.len(),
    };
    Ok((done, inv))
}

/// Joins shard directories of the same programme: their plans must be equal; the runs are
/// the union (a run given twice must be the same run). Returns the plan and the runs.
pub fn merge(dirs: &[PathBuf]) -> Result<(Plan, BTreeMap<String, RunRecord>), RigError> {
    let first =
        dirs.first().ok_or_else(|| RigError::input("programme merge: no directories given"))?;
    let plan = Plan::read(first)?;
    let mut runs = BTreeMap::new();
    for d in dirs {
        let p = Plan::read(d)?;
        if p.programme.hash != plan.programme.hash {
            return Err(RigError::input(format!(
                "programme merge: {} holds a different programme ({}, hash {}) than {} ({}, hash {})",
                d.display(),
                p.programme.name,
                p.programme.hash,
                first.display(),
                plan.programme.name,
                plan.programme.hash
            )));
        }
        for (id, rec) in stored_runs(d, &plan) {
            if let Some(old) = runs.get(&id)
                && (old as &RunRecord).summary != rec.summary
            {
                return Err(RigError::input(format!(
                    "programme merge: run {id} is in two directories with different results"
                )));
            }
            runs.entry(id).or_insert(rec);
        }
    }
    Ok((plan, runs))
}

/// The runs of the plan not among `runs`, by id.
pub fn missing(plan: &Plan, runs: &BTreeMap<String, RunRecord>) -> Vec<String> {
    plan.runs.iter().filter(|r| record(runs, r).is_none()).map(|r| r.id.clone()).collect()
}

/// Copies the stored runs into `dir/runs` (a merge's output).
pub fn store(dir: &Path, runs: &BTreeMap<String, RunRecord>) -> Result<(), RigError> {
    std::fs::create_dir_all(runs_dir(dir))
        .map_err(|e| RigError::other(format!("{}: {e}", runs_dir(dir).display())))?;
    for rec in runs.values() {
        write_atomic(
            &runs_dir(dir).join(format!("{}.json", rec.id)),
            serde_json::to_string(rec).expect("serialises").as_bytes(),
        )?;
    }
    Ok(())
}
