//! Judging a test's runs against its criteria: the value (a run's field, or a statistic over
//! the runs), the limit or the closed form, the margin and the outcome. A value or closed
//! form the runs do not give is "not judged", never a pass.

use super::spec::{Check, Criterion, Kind, Statistic, Test};
use crate::tools::sweep::Statistic as Sample;
use serde::{Deserialize, Serialize};

/// How a criterion (or a test, or the programme) came out.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    Pass,
    /// Failed, and marked expected to fail: counts as passed.
    ExpectedFail,
    /// Runs of the test are missing (a shard, an interrupt): not evaluated.
    Incomplete,
    /// The value or its closed form does not exist for the run (null): "—, cannot judge".
    NotJudged,
    /// Passed, but marked expected to fail: counts as failed (what the rig finds changed).
    UnexpectedPass,
    Fail,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Pass => "pass",
            Outcome::ExpectedFail => "expected fail",
            Outcome::Incomplete => "incomplete",
            Outcome::NotJudged => "not judged",
            Outcome::UnexpectedPass => "unexpected pass",
            Outcome::Fail => "FAIL",
        }
    }

    /// Whether it counts as a failure of the programme.
    pub fn failed(self) -> bool {
        matches!(self, Outcome::Fail | Outcome::UnexpectedPass)
    }
}

/// One run as the judge sees it: its id, values, status and summary (JSON).
#[derive(Debug, Clone)]
pub struct RunView<'a> {
    pub id: &'a str,
    pub status: &'a str,
    pub summary: Option<&'a serde_json::Value>,
}

/// A criterion's result.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CriterionResult {
    pub criterion: Criterion,
    /// The judged value in the field's unit: the run's, the worst run's ("each"), or the
    /// statistic's.
    pub value: Option<f64>,
    /// The closed form it was compared with (closed-form criteria), same unit.
    pub reference: Option<f64>,
    /// Room left before the limit: positive inside, negative outside; in the field's unit, or
    /// in percentage points for a closed-form criterion.
    pub margin: Option<f64>,
    /// The run the value is from ("each": the worst), if one.
    pub run: Option<String>,
    pub outcome: Outcome,
    /// Why, in words (always set for not judged, failed and incomplete).
    pub reason: String,
}

pub use crate::instrument::summary::field;

/// A pass/fail and margin of `value` against a limit check.
fn against_limit(check: &Check, value: f64) -> (bool, f64) {
    let Check::Limit { comparison, limit, .. } = check else { unreachable!("limit checks only") };
    let x = if comparison.on_magnitude() { value.abs() } else { value };
    let margin = if comparison.upper() { limit - x } else { x - limit };
    use super::spec::Comparison::*;
    let pass = match comparison {
        Le | AbsLe => x <= *limit,
        Lt | AbsLt => x < *limit,
        Ge | AbsGe => x >= *limit,
        Gt | AbsGt => x > *limit,
    };
    (pass, margin)
}

/// Deviation of `value` from a non-zero closed form, in percent of it, against the allowed one.
fn against_closed_form(within_percent: f64, value: f64, cf: f64) -> (bool, f64) {
    let dev = 100.0 * (value - cf).abs() / cf.abs();
    (dev <= within_percent, within_percent - dev)
}

/// A statistic of the values in the runs' order (the same order in any sharding).
fn statistic(stat: Statistic, values: &[f64]) -> Option<f64> {
    let s = Sample::of(values)?;
    match stat {
        Statistic::Each => None,
        Statistic::Mean => Some(s.mean),
        Statistic::Min => values.iter().copied().reduce(f64::min),
        Statistic::Max => values.iter().copied().reduce(f64::max),
        Statistic::MaxAbs => values.iter().map(|v| v.abs()).reduce(f64::max),
        Statistic::Std => s.std,
        Statistic::Ci95Low => s.ci95.map(|c| c[0]),
        Statistic::Ci95High => s.ci95.map(|c| c[1]),
    }
}

fn result(
    c: &Criterion,
    value: Option<f64>,
    reference: Option<f64>,
    margin: Option<f64>,
    run: Option<String>,
    outcome: Outcome,
    reason: String,
) -> CriterionResult {
    // Expected to fail: a failure is what the rig finds (passes), a pass is news (fails).
    let (outcome, reason) = match (&c.expected_to_fail, outcome) {
        (Some(why), Outcome::Fail) => (Outcome::ExpectedFail, format!("{reason}; expected: {why}")),
        (Some(why), Outcome::Pass) => {
            (Outcome::UnexpectedPass, format!("passed, but marked expected to fail: {why}"))
        }
        (_, o) => (o, reason),
    };
    CriterionResult { criterion: c.clone(), value, reference, margin, run, outcome, reason }
}

/// Judges one criterion over the test's runs (all present and finished).
pub fn judge(test: &Test, c: &Criterion, runs: &[RunView]) -> CriterionResult {
    // A run that did not finish fails the criterion: the instrument did not complete the test.
    if let Some(r) = runs.iter().find(|r| r.status != "ok") {
        return result(
            c,
            None,
            None,
            None,
            Some(r.id.to_string()),
            Outcome::Fail,
            format!("run {} did not finish: {}", r.id, r.status),
        );
    }
    let get = |r: &RunView, path: &str| r.summary.and_then(|s| field(s, path));
    let reference_path = match &c.check {
        Check::ClosedForm { reference, .. } => Some(reference.as_str()),
        Check::Limit { from, .. } => from.as_deref(),
        Check::Near { .. } => None,
    };
    // A limit on the deviation from a closed form takes a closed form of 0 as it is.
    let deviation = matches!(&c.check, Check::Limit { from: Some(_), .. });
    // Every run's value, and closed form where there is one; a missing one cannot be judged.
    let mut values = Vec::new();
    let mut refs = Vec::new();
    for r in runs {
        let Some(v) = get(r, &c.field) else {
            return result(
                c,
                None,
                None,
                None,
                Some(r.id.to_string()),
                Outcome::NotJudged,
                format!("— cannot judge: run {} has no {} (null)", r.id, c.field),
            );
        };
        values.push(v);
        if let Some(path) = reference_path {
            match get(r, path) {
                Some(cf) if cf != 0.0 || deviation => refs.push(cf),
                Some(_) => {
                    return result(
                        c,
                        Some(v),
                        Some(0.0),
                        None,
                        Some(r.id.to_string()),
                        Outcome::NotJudged,
                        format!(
                            "— cannot judge: the closed form {path} of run {} is 0, and a percentage of 0 says nothing",
                            r.id
                        ),
                    );
                }
                None => {
                    return result(
                        c,
                        Some(v),
                        None,
                        None,
                        Some(r.id.to_string()),
                        Outcome::NotJudged,
                        format!("— cannot judge: run {} has no closed form {path} (null)", r.id),
                    );
                }
            }
        }
    }
    let judge_one = |v: f64, cf: Option<f64>| -> (bool, f64) {
        match (&c.check, cf) {
            (Check::Limit { .. }, cf) => against_limit(&c.check, v - cf.unwrap_or(0.0)),
            (Check::Near { target, within_percent, .. }, _) => {
                against_closed_form(*within_percent, v, *target)
            }
            (Check::ClosedForm { within_percent, .. }, Some(cf)) => {
                against_closed_form(*within_percent, v, cf)
            }
            (Check::ClosedForm { .. }, None) => unreachable!("closed forms gathered above"),
        }
    };
    if c.statistic == Statistic::Each {
        // The worst run: the smallest margin (the first of equals, in run order).
        let mut worst: Option<(usize, bool, f64)> = None;
        for (k, &v) in values.iter().enumerate() {
            let (pass, margin) = judge_one(v, refs.get(k).copied());
            if worst.is_none_or(|(_, _, m)| margin < m) {
                worst = Some((k, pass, margin));
            }
        }
        let (k, _, margin) = worst.expect("a test has runs");
        let all_pass =
            values.iter().enumerate().all(|(j, &v)| judge_one(v, refs.get(j).copied()).0);
        let failing = values
            .iter()
            .enumerate()
            .filter(|(j, v)| !judge_one(**v, refs.get(*j).copied()).0)
            .count();
        let (outcome, reason) = if all_pass {
            (Outcome::Pass, String::new())
        } else if runs.len() == 1 {
            (Outcome::Fail, "outside the limit".to_string())
        } else {
            (
                Outcome::Fail,
                format!(
                    "{failing} of {} runs outside the limit (worst: {})",
                    runs.len(),
                    runs[k].id
                ),
            )
        };
        let run = (test.kind != Kind::Single).then(|| runs[k].id.to_string());
        let reference = match &c.check {
            Check::Near { target, .. } => Some(*target),
            _ => refs.get(k).copied(),
        };
        return result(c, Some(values[k]), reference, Some(margin), run, outcome, reason);
    }
    // A limit on the deviation from a closed form judges the statistic of the runs'
    // deviations (a max_abs of them, not the difference of two statistics).
    let judged: Vec<f64> = if deviation {
        values.iter().zip(&refs).map(|(v, cf)| v - cf).collect()
    } else {
        values.clone()
    };
    let Some(v) = statistic(c.statistic, &judged) else {
        return result(
            c,
            None,
            None,
            None,
            None,
            Outcome::NotJudged,
            format!("— cannot judge: {} needs at least two runs", c.statistic.as_str()),
        );
    };
    let cf = match &c.check {
        Check::Near { target, .. } => Some(*target),
        _ if reference_path.is_some() && !deviation => statistic(c.statistic, &refs),
        _ => None,
    };
    if reference_path.is_some() && !deviation && cf.is_none_or(|x| x == 0.0) {
        return result(
            c,
            Some(v),
            cf,
            None,
            None,
            Outcome::NotJudged,
            "— cannot judge: the closed form's statistic is 0 or missing".to_string(),
        );
    }
    let (pass, margin) = judge_one(v, cf);
    let outcome = if pass { Outcome::Pass } else { Outcome::Fail };
    let reason = if pass {
        String::new()
    } else {
        format!("{} of {} runs outside the limit", c.statistic.as_str(), runs.len())
    };
    result(c, Some(v), cf, Some(margin), None, outcome, reason)
}

/// The outcome of a set of criteria (a test) or of tests (a programme): any failure fails;
/// else anything not judged or incomplete says so; else pass.
pub fn combine(outcomes: impl IntoIterator<Item = Outcome>) -> Outcome {
    let mut worst = Outcome::Pass;
    for o in outcomes {
        let o = if o == Outcome::ExpectedFail { Outcome::Pass } else { o };
        let o = if o == Outcome::UnexpectedPass { Outcome::Fail } else { o };
        worst = worst.max(o);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::programme::spec::Programme;
    use std::path::Path;

    fn programme(criterion: &str, monte_carlo: bool) -> Programme {
        let set = if monte_carlo { "monte_carlo = { \"sensor.seed\" = [1, 2, 3] }\n" } else { "" };
        let text = format!(
            "name = \"p\"\n[[test]]\nname = \"t\"\nscenario = \"paper-positional-phase0\"\n{set}[[test.criterion]]\nfield = \"drift_deg_per_h\"\n{criterion}\n"
        );
        Programme::parse(&text, "p.toml", Path::new(".")).unwrap()
    }

    fn summary(drift: Option<f64>, cf: f64) -> serde_json::Value {
        serde_json::json!({ "drift_deg_per_h": drift, "analytic": { "drift_deg_per_h": cf } })
    }

    fn judge_with(p: &Programme, sums: &[serde_json::Value]) -> CriterionResult {
        let ids: Vec<String> = (0..sums.len()).map(|k| format!("r{k}")).collect();
        let runs: Vec<RunView> = sums
            .iter()
            .zip(&ids)
            .map(|(s, id)| RunView { id, status: "ok", summary: Some(s) })
            .collect();
        judge(&p.tests[0], &p.tests[0].criteria[0], &runs)
    }

    /// |−5.2| ≤ 24 deg/h (4° per 10 min) passes with 18.8 deg/h to spare; ≥ 6 fails by 0.8.
    #[test]
    fn limits_and_margins() {
        let p = programme("comparison = \"abs<=\"\nlimit = 4\nunit = \"deg/10min\"", false);
        let r = judge_with(&p, &[summary(Some(-5.2), -5.0)]);
        assert_eq!(r.outcome, Outcome::Pass);
        assert!((r.margin.unwrap() - 18.8).abs() < 1e-12);
        let p = programme("comparison = \">=\"\nlimit = 6", false);
        let r = judge_with(&p, &[summary(Some(5.2), -5.0)]);
        assert_eq!(r.outcome, Outcome::Fail);
        assert!((r.margin.unwrap() + 0.8).abs() < 1e-12);
    }

    /// Against the closed form: 2% off passes within 5% (3 points to spare); a null or zero
    /// closed form is "not judged", never a pass; a null value likewise.
    #[test]
    fn closed_form_and_what_cannot_be_judged() {
        let p = programme("within_percent = 5", false);
        let r = judge_with(&p, &[summary(Some(-5.1), -5.0)]);
        assert_eq!(r.outcome, Outcome::Pass);
        assert!((r.margin.unwrap() - 3.0).abs() < 1e-9);
        let zero = judge_with(&p, &[summary(Some(-5.1), 0.0)]);
        assert_eq!(zero.outcome, Outcome::NotJudged);
        assert!(zero.reason.contains("cannot judge"));
        let null_cf = judge_with(
            &p,
            &[
                serde_json::json!({ "drift_deg_per_h": 1.0, "analytic": { "drift_deg_per_h": null } }),
            ],
        );
        assert_eq!(null_cf.outcome, Outcome::NotJudged);
        let null_value = judge_with(&p, &[summary(None, -5.0)]);
        assert_eq!(null_value.outcome, Outcome::NotJudged);
    }

    /// Monte-Carlo: the mean of −5, −6, −7 is −6; "each" reports the worst run.
    #[test]
    fn statistics_over_runs() {
        let p = programme("comparison = \"abs<=\"\nlimit = 6.5", true);
        let sums =
            [summary(Some(-5.0), -5.0), summary(Some(-6.0), -5.0), summary(Some(-7.0), -5.0)];
        let r = judge_with(&p, &sums);
        assert_eq!((r.outcome, r.value), (Outcome::Pass, Some(-6.0)));
        let p = programme("comparison = \"abs<=\"\nlimit = 6.5\nstatistic = \"each\"", true);
        let r = judge_with(&p, &sums);
        assert_eq!((r.outcome, r.value, r.run.as_deref()), (Outcome::Fail, Some(-7.0), Some("r2")));
    }

    /// A limit on the deviation from a closed form: the runs' deviations −0, −1, −2 from −5
    /// judged each (the worst, r2, 1.5 outside 0.5) or by their max_abs (2, not the
    /// difference of the statistics); a closed form of 0 is judged as it is.
    #[test]
    fn limits_on_the_deviation_from_a_closed_form() {
        let c = "closed_form = \"analytic.drift_deg_per_h\"\ncomparison = \"abs<=\"\nlimit = 0.5";
        let sums =
            [summary(Some(-5.0), -5.0), summary(Some(-6.0), -5.0), summary(Some(-7.0), -5.0)];
        let p = programme(&format!("{c}\nstatistic = \"each\""), true);
        let r = judge_with(&p, &sums);
        assert_eq!(
            (r.outcome, r.run.as_deref(), r.reference),
            (Outcome::Fail, Some("r2"), Some(-5.0))
        );
        assert!((r.margin.unwrap() + 1.5).abs() < 1e-12, "{r:?}");
        let p = programme(&format!("{c}\nstatistic = \"max_abs\""), true);
        let r = judge_with(&p, &sums);
        assert_eq!((r.outcome, r.value), (Outcome::Fail, Some(2.0)));
        let p = programme(c, false);
        let r = judge_with(&p, &[summary(Some(0.3), 0.0)]);
        assert_eq!(r.outcome, Outcome::Pass, "{r:?}");
    }

    /// Expected to fail: a failure counts as passed, a pass as failed.
    #[test]
    fn expected_failures() {
        let p = programme(
            "comparison = \"<\"\nlimit = 0\nexpected_to_fail = \"the rig finds a positive drift\"",
            false,
        );
        assert_eq!(judge_with(&p, &[summary(Some(1.0), 1.0)]).outcome, Outcome::ExpectedFail);
        assert_eq!(judge_with(&p, &[summary(Some(-1.0), 1.0)]).outcome, Outcome::UnexpectedPass);
        assert_eq!(combine([Outcome::Pass, Outcome::ExpectedFail]), Outcome::Pass);
        assert_eq!(combine([Outcome::NotJudged, Outcome::UnexpectedPass]), Outcome::Fail);
        assert_eq!(combine([Outcome::Pass, Outcome::NotJudged]), Outcome::NotJudged);
    }
}
