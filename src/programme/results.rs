//! A programme's result (`results.json`): every test's criteria judged over its runs, the
//! verdict, the exit code, the provenance, and — kept apart, in `timing` — what depends on
//! the machine. Everything outside `timing` depends only on the runs' inputs, so a merged
//! result equals one computed in a single process.

use super::criteria::{self, CriterionResult, Outcome, RunView};
use super::runner::{Plan, RunRecord, RunTiming, Session};
use super::spec::Kind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Exit code when a criterion failed (or an expected failure passed, or a run did not
/// finish): docs/cli.md#exit-codes.
pub const EXIT_FAILED: i32 = 4;
/// Exit code when nothing failed but a criterion could not be judged (a null value or closed
/// form).
pub const EXIT_NOT_JUDGED: i32 = 5;

/// One run, briefly.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunBrief {
    pub id: String,
    pub values: Vec<String>,
    /// `ok`, `diverged at …`, `error: …`, or `missing` (not run in this directory).
    pub status: String,
    pub scenario_hash: String,
    /// The run whose record this one is judged on (itself, or an earlier run of the same
    /// scenario in another test).
    pub stored_as: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TestResult {
    pub name: String,
    pub description: String,
    pub kind: Kind,
    pub scenario: String,
    pub scenario_origin: String,
    pub sets: Vec<String>,
    /// Swept keys (`KEY: v1, v2, …`).
    pub params: Vec<String>,
    pub runs: Vec<RunBrief>,
    pub criteria: Vec<CriterionResult>,
    pub outcome: Outcome,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Counts {
    pub criteria: usize,
    pub pass: usize,
    pub expected_fail: usize,
    pub fail: usize,
    pub unexpected_pass: usize,
    pub not_judged: usize,
    pub incomplete: usize,
}

/// Versions and revision of the rig that judged, and the programme's identity.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ProgrammeProvenance {
    pub rig_version: String,
    pub mujoco_version: String,
    pub source_revision: Option<String>,
    pub programme_hash: String,
}

/// CPU and wall time: the runs' own, and the invocation's when it ran them.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Timing {
    pub runs: BTreeMap<String, RunTiming>,
    /// Sum of the runs' CPU time (each run's thread).
    pub cpu_s: f64,
    pub session: Option<Session>,
    /// `wall / (CPU of the runs it ran / workers)`: 1 is perfect use of the workers.
    pub wall_over_cpu_per_worker: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ProgrammeResult {
    pub programme: String,
    pub description: String,
    pub origin: String,
    /// `pass`, `FAIL`, `not judged` or `incomplete`.
    pub verdict: Outcome,
    pub exit_code: i32,
    pub counts: Counts,
    pub tests: Vec<TestResult>,
    /// Runs of the programme not in this result (a shard, an interrupt).
    pub missing_runs: Vec<String>,
    /// `[i, n]` for a shard's own result.
    pub shard: Option<[usize; 2]>,
    pub provenance: ProgrammeProvenance,
    pub timing: Timing,
}

/// Judges every test whose runs are all present; the others are incomplete.
pub fn evaluate(
    plan: &Plan,
    runs: &BTreeMap<String, RunRecord>,
    shard: Option<(usize, usize)>,
    session: Option<Session>,
) -> ProgrammeResult {
    let prog = &plan.programme;
    let mut tests = Vec::new();
    for (i, t) in prog.tests.iter().enumerate() {
        let planned: Vec<_> = plan.runs.iter().filter(|r| r.test == i).collect();
        let briefs: Vec<RunBrief> = planned
            .iter()
            .map(|p| RunBrief {
                id: p.id.clone(),
                values: p.values.clone(),
                status: super::runner::record(runs, p)
                    .map(|r| r.status.clone())
                    .unwrap_or_else(|| "missing".into()),
                scenario_hash: p.scenario_hash.clone(),
                stored_as: p.stored_as().to_string(),
            })
            .collect();
        let present: Vec<(&str, &RunRecord)> = planned
            .iter()
            .filter_map(|p| Some((p.id.as_str(), super::runner::record(runs, p)?)))
            .collect();
        let criteria: Vec<CriterionResult> = if present.len() < planned.len() {
            t.criteria
                .iter()
                .map(|c| CriterionResult {
                    criterion: c.clone(),
                    value: None,
                    reference: None,
                    margin: None,
                    run: None,
                    outcome: Outcome::Incomplete,
                    reason: format!(
                        "{} of {} runs not in this result (another shard, or interrupted)",
                        planned.len() - present.len(),
                        planned.len()
                    ),
                })
                .collect()
        } else {
            let views: Vec<RunView> = present
                .iter()
                .map(|(id, r)| RunView { id, status: &r.status, summary: r.summary.as_ref() })
                .collect();
            t.criteria.iter().map(|c| criteria::judge(t, c, &views)).collect()
        };
        let outcome = criteria::combine(criteria.iter().map(|c| c.outcome));
        tests.push(TestResult {
            name: t.name.clone(),
            description: t.description.clone(),
            kind: t.kind,
            scenario: t.scenario.clone(),
            scenario_origin: t.scenario_origin.clone(),
            sets: t.sets.clone(),
            params: t
                .params
                .iter()
                .map(|p| format!("{}: {}", p.key, p.values.join(", ")))
                .collect(),
            runs: briefs,
            criteria,
            outcome,
        });
    }
    let mut counts = Counts::default();
    for c in tests.iter().flat_map(|t| &t.criteria) {
        counts.criteria += 1;
        match c.outcome {
            Outcome::Pass => counts.pass += 1,
            Outcome::ExpectedFail => counts.expected_fail += 1,
            Outcome::Fail => counts.fail += 1,
            Outcome::UnexpectedPass => counts.unexpected_pass += 1,
            Outcome::NotJudged => counts.not_judged += 1,
            Outcome::Incomplete => counts.incomplete += 1,
        }
    }
    let judged =
        criteria::combine(tests.iter().map(|t| t.outcome).filter(|o| *o != Outcome::Incomplete));
    let missing = super::runner::missing(plan, runs);
    let verdict =
        if !missing.is_empty() && !judged.failed() { Outcome::Incomplete } else { judged };
    // The exit code follows the tests judged here (a shard: its own), a failure first.
    let exit_code = match judged {
        o if o.failed() => EXIT_FAILED,
        Outcome::NotJudged => EXIT_NOT_JUDGED,
        _ => 0,
    };
    let p = crate::output::provenance::provenance(
        &crate::config::scenario::Scenario::default().resolve().written,
    );
    let timing_runs: BTreeMap<String, RunTiming> =
        runs.iter().map(|(id, r)| (id.clone(), r.timing)).collect();
    let wall_over = session
        .as_ref()
        .filter(|s| s.cpu_s > 0.0 && s.runs_run > 0)
        .map(|s| s.wall_s / (s.cpu_s / s.workers as f64));
    ProgrammeResult {
        programme: prog.name.clone(),
        description: prog.description.clone(),
        origin: prog.origin.clone(),
        verdict,
        exit_code,
        counts,
        tests,
        missing_runs: missing,
        shard: shard.map(|(i, n)| [i, n]),
        provenance: ProgrammeProvenance {
            rig_version: p.rig_version,
            mujoco_version: p.mujoco_version,
            source_revision: p.source_revision,
            programme_hash: prog.hash.clone(),
        },
        timing: Timing {
            cpu_s: timing_runs.values().map(|t| t.cpu_s).sum(),
            runs: timing_runs,
            session,
            wall_over_cpu_per_worker: wall_over,
        },
    }
}

impl ProgrammeResult {
    /// The verdict in words, first line of every report.
    pub fn verdict_line(&self) -> String {
        let c = &self.counts;
        let what = match self.verdict {
            Outcome::Pass => "PASS".to_string(),
            Outcome::Fail | Outcome::UnexpectedPass => "FAIL".to_string(),
            Outcome::NotJudged => "NOT JUDGED".to_string(),
            _ => "INCOMPLETE".to_string(),
        };
        format!(
            "{what} — {}: {} criteria in {} tests: {} pass, {} expected fail, {} fail, {} unexpected pass, {} not judged, {} incomplete",
            self.programme,
            c.criteria,
            self.tests.len(),
            c.pass,
            c.expected_fail,
            c.fail,
            c.unexpected_pass,
            c.not_judged,
            c.incomplete
        )
    }

    /// The timing in words: CPU, wall and the wall's ratio to CPU per worker.
    pub fn timing_line(&self) -> String {
        match (&self.timing.session, self.timing.wall_over_cpu_per_worker) {
            (Some(s), Some(r)) => format!(
                "CPU {:.2} s (sum over the {} runs run now{}), wall {:.2} s on {} workers: wall / (CPU / workers) = {r:.3}",
                s.cpu_s,
                s.runs_run,
                if s.runs_resumed > 0 {
                    format!("; {} resumed, not timed", s.runs_resumed)
                } else {
                    String::new()
                },
                s.wall_s,
                s.workers
            ),
            _ => format!(
                "CPU {:.2} s (sum over the runs, from their records); wall not measured (merged or nothing run)",
                self.timing.cpu_s
            ),
        }
    }
}
