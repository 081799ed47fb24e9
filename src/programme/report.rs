//! What the reports share (each criterion's value, limit and margin in words; the instrument
//! and the scenario of a run as run) and `report.md`, the report for a repository.

use super::criteria::CriterionResult;
use super::results::{ProgrammeResult, TestResult};
use super::runner::RunRecord;
use super::spec::{Check, Statistic};
use crate::output::table::num;

/// The value judged, with its unit (`—` when there is none) and, for a test of several runs
/// judged run by run, the run it is from (the worst).
pub fn value_text(c: &CriterionResult) -> String {
    match (c.value, &c.run) {
        (Some(v), Some(run)) if c.criterion.statistic == Statistic::Each => {
            format!("{} {} (worst: {run})", num(Some(v)), c.criterion.unit)
        }
        (Some(v), _) => format!("{} {}", num(Some(v)), c.criterion.unit),
        (None, _) => "—".into(),
    }
}

/// The limit in words: `|x| <= 24 deg/h (4 deg/10min)`, `within 1% of closed form −5.2044 deg/h`.
pub fn limit_text(c: &CriterionResult) -> String {
    criterion_limit(&c.criterion, c.reference)
}

/// [`limit_text`] of a criterion, with the closed form's value when known.
pub fn criterion_limit(cr: &super::spec::Criterion, reference: Option<f64>) -> String {
    let stat = if cr.statistic == Statistic::Each {
        String::new()
    } else {
        format!("{} ", cr.statistic.as_str())
    };
    match &cr.check {
        Check::Limit { comparison, limit, given_limit, given_unit, from } => {
            let given = if given_unit != &cr.unit {
                format!(" ({} {given_unit})", num(Some(*given_limit)))
            } else {
                String::new()
            };
            let of = match from {
                Some(path) => {
                    let cf = reference
                        .map(|r| format!(" = {} {}", num(Some(r)), cr.unit))
                        .unwrap_or_default();
                    format!("deviation from {path}{cf}: ")
                }
                None => String::new(),
            };
            format!("{stat}{of}{} {} {}{given}", comparison.as_str(), num(Some(*limit)), cr.unit)
        }
        Check::ClosedForm { reference: path, within_percent } => {
            let cf =
                reference.map(|r| format!(" = {} {}", num(Some(r)), cr.unit)).unwrap_or_default();
            format!("{stat}within {within_percent}% of {path}{cf}")
        }
        Check::Near { target, within_percent, given_target, given_unit } => {
            let given = if given_unit != &cr.unit {
                format!(" ({} {given_unit})", num(Some(*given_target)))
            } else {
                String::new()
            };
            format!("{stat}within {within_percent}% of {} {}{given}", num(Some(*target)), cr.unit)
        }
    }
}

/// The margin: room left before the limit (negative: outside), in the field's unit or, for a
/// closed-form criterion, in percentage points.
pub fn margin_text(c: &CriterionResult) -> String {
    match (c.margin, &c.criterion.check) {
        (None, _) => "—".into(),
        (Some(m), Check::Limit { .. }) => format!("{:+} {}", Num(m), c.criterion.unit),
        (Some(m), Check::ClosedForm { .. } | Check::Near { .. }) => format!("{:+} pp", Num(m)),
    }
}

/// A number as [`num`] writes it, with a sign on request.
struct Num(f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = num(Some(self.0));
        if f.sign_plus() && self.0 >= 0.0 { write!(f, "+{s}") } else { write!(f, "{s}") }
    }
}

/// Where the limit comes from: `standard: IMO A.424 …`.
pub fn source_text(c: &CriterionResult) -> String {
    let kind = c.criterion.source.map(|s| s.as_str()).unwrap_or("not stated");
    if c.criterion.note.is_empty() {
        kind.to_string()
    } else {
        format!("{kind}: {}", c.criterion.note)
    }
}

/// The outcome with the reason where there is one.
pub fn outcome_text(c: &CriterionResult) -> String {
    if c.reason.is_empty() {
        c.outcome.as_str().to_string()
    } else {
        format!("{} — {}", c.outcome.as_str(), c.reason)
    }
}

/// The instrument as simulated as (name, value) rows: its model (the scenario's, or the
/// instrument's built-in one), the rows the run's instrument names (`Part::report_rows`), the
/// timestep and the simulated time.
pub fn instrument_rows(run: &RunRecord) -> Vec<(String, String)> {
    let Some(s) = &run.summary else {
        return Vec::new();
    };
    let f =
        |p: &str| super::criteria::field(s, p).map(|v| num(Some(v))).unwrap_or_else(|| "—".into());
    let text = |p: &str| s.pointer(p).and_then(|v| v.as_str()).unwrap_or("—").to_string();
    let it = s
        .pointer("/instrument")
        .and_then(|v| v.as_str())
        .map_or(Some(crate::instruments::default()), crate::instruments::named);
    let model = s
        .pointer("/provenance/scenario/sim/model_path")
        .and_then(|v| v.as_str())
        .map(str::to_string)
        .or_else(|| it.map(|i| builtin_model_text(i.part().model)))
        .unwrap_or_else(|| "—".into());
    let mut rows = vec![("model".to_string(), model)];
    for (label, path) in it.map_or(&[][..], |i| i.part().report_rows) {
        let value = if path.starts_with('/') { text(path) } else { f(path) };
        rows.push((label.to_string(), value));
    }
    rows.push(("timestep (s)".into(), f("timestep_s")));
    rows.push(("simulated (s)".into(), f("sim_time_s")));
    rows
}

/// A built-in model as a report names it: `builtin:NAME` is the file NAME.xml of the models
/// folder the binary carries (the rig's own, or that of the program's crate that registered it).
fn builtin_model_text(model: &str) -> String {
    match model.strip_prefix(crate::config::builtin::PREFIX) {
        Some(name) => format!("built-in models/{name}.xml"),
        None => model.to_string(),
    }
}

/// The scenario of a run as run (every key, after overrides and defaults), as TOML.
pub fn scenario_text(run: &RunRecord) -> String {
    let Some(v) = run.summary.as_ref().and_then(|s| s.pointer("/provenance/scenario")) else {
        return "—".into();
    };
    match serde_json::from_value::<crate::config::scenario::Scenario>(v.clone()) {
        Ok(s) => crate::config::resolve::scenario_hash(&s).0,
        Err(_) => serde_json::to_string_pretty(v).unwrap_or_default(),
    }
}

/// Provenance rows of the programme.
pub fn provenance_rows(r: &ProgrammeResult) -> Vec<(String, String)> {
    let p = &r.provenance;
    vec![
        ("programme file".into(), r.origin.clone()),
        ("programme hash".into(), p.programme_hash.clone()),
        ("rig version".into(), p.rig_version.clone()),
        ("MuJoCo version".into(), p.mujoco_version.clone()),
        (
            "source revision".into(),
            p.source_revision.clone().unwrap_or_else(|| "— (built without git)".into()),
        ),
    ]
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The runs of a test: id, values, status, scenario hash.
fn runs_md(t: &TestResult) -> String {
    let mut out =
        String::from("| run | values | status | scenario hash |\n| --- | --- | --- | --- |\n");
    for r in &t.runs {
        out += &format!(
            "| {} | {} | {} | `{}` |\n",
            r.id,
            md_cell(&r.values.join(", ")),
            md_cell(&super::html::status(r)),
            r.scenario_hash
        );
    }
    out
}

/// `report.md`: the verdict, the pass/fail table, each test with its plots (files beside it),
/// instrument, scenario and runs, and the provenance.
pub fn markdown(
    r: &ProgrammeResult,
    runs: &std::collections::BTreeMap<String, RunRecord>,
) -> String {
    let mut out = format!(
        "# Test programme {}\n\n**{}**\n\n{}\n\n",
        r.programme,
        r.verdict_line(),
        r.timing_line()
    );
    if !r.description.is_empty() {
        out += &format!("{}\n\n", r.description);
    }
    if !r.missing_runs.is_empty() {
        out += &format!("Runs not in this result: {}\n\n", r.missing_runs.join(", "));
    }
    out += "| test | criterion | value | limit | margin | outcome | source of the limit |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for t in &r.tests {
        for c in &t.criteria {
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                t.name,
                md_cell(&c.criterion.name),
                md_cell(&value_text(c)),
                md_cell(&limit_text(c)),
                md_cell(&margin_text(c)),
                md_cell(&outcome_text(c)),
                md_cell(&source_text(c))
            );
        }
    }
    for t in &r.tests {
        out += &format!("\n## {} — {}\n\n", t.name, t.outcome.as_str());
        if !t.description.is_empty() {
            out += &format!("{}\n\n", t.description);
        }
        out += &format!(
            "Base scenario: {} ({}); overrides: {}\n\n",
            t.scenario,
            t.scenario_origin,
            if t.sets.is_empty() { "none".into() } else { format!("`{}`", t.sets.join("` `")) }
        );
        if !t.params.is_empty() {
            out += &format!("Runs over {}\n\n", t.params.join("; "));
        }
        for c in &t.criteria {
            if let Some(why) = &c.criterion.expected_to_fail {
                out += &format!("- {} is expected to fail: {why}\n", c.criterion.name);
            }
        }
        let first = t.runs.iter().find_map(|b| runs.get(&b.stored_as));
        if first.is_some() {
            out += &format!(
                "\n![{0} azimuth](plots/{0}-azimuth.png)\n![{0} tilt](plots/{0}-tilt.png)\n\n",
                t.name
            );
        }
        out += &runs_md(t);
        if let Some(run) = first {
            out += "\nInstrument (as simulated):\n\n| | |\n| --- | --- |\n";
            for (k, v) in instrument_rows(run) {
                out += &format!("| {k} | {v} |\n");
            }
            out +=
                &format!("\nScenario as run ({}):\n\n```toml\n{}```\n", run.id, scenario_text(run));
        }
    }
    out += "\n## Provenance\n\n| | |\n| --- | --- |\n";
    for (k, v) in provenance_rows(r) {
        out += &format!("| {k} | {} |\n", md_cell(&v));
    }
    out
}
