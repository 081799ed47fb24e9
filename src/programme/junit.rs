//! `junit.xml`: one `<testsuite>` per test, one `<testcase>` per criterion, so a CI system
//! shows each: a failure (or an expected failure that passed) is a `<failure>`, a criterion
//! that cannot be judged or is incomplete is `<skipped>` with the reason; value, limit and
//! margin are in `<system-out>`.

use super::criteria::Outcome;
use super::html::escape;
use super::report::{limit_text, margin_text, value_text};
use super::results::ProgrammeResult;

pub fn xml(r: &ProgrammeResult) -> String {
    let cases = r.counts.criteria;
    let failures = r.counts.fail + r.counts.unexpected_pass;
    let skipped = r.counts.not_judged + r.counts.incomplete;
    let wall = r.timing.session.as_ref().map(|s| s.wall_s).unwrap_or(r.timing.cpu_s);
    let mut x = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"{}\" tests=\"{cases}\" failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\" time=\"{wall:.3}\">\n",
        escape(&r.programme)
    );
    for t in &r.tests {
        let f = t.criteria.iter().filter(|c| c.outcome.failed()).count();
        let s = t
            .criteria
            .iter()
            .filter(|c| matches!(c.outcome, Outcome::NotJudged | Outcome::Incomplete))
            .count();
        let cpu: f64 = t
            .runs
            .iter()
            .filter(|b| b.stored_as == b.id)
            .filter_map(|b| r.timing.runs.get(&b.id))
            .map(|t| t.cpu_s)
            .sum();
        let suite = format!("{}.{}", r.programme, t.name);
        x += &format!(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\" errors=\"0\" skipped=\"{s}\" time=\"{cpu:.3}\">\n",
            escape(&suite),
            t.criteria.len()
        );
        for c in &t.criteria {
            let detail = format!(
                "value {} · limit {} · margin {} · {}",
                value_text(c),
                limit_text(c),
                margin_text(c),
                c.outcome.as_str()
            );
            x += &format!(
                "    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\">\n",
                escape(&suite),
                escape(&c.criterion.name),
                cpu / t.criteria.len() as f64
            );
            match c.outcome {
                o if o.failed() => {
                    x += &format!(
                        "      <failure message=\"{}\" type=\"{}\">{}</failure>\n",
                        escape(&c.reason),
                        o.as_str(),
                        escape(&detail)
                    );
                }
                Outcome::NotJudged | Outcome::Incomplete => {
                    x += &format!("      <skipped message=\"{}\"/>\n", escape(&c.reason))
                }
                _ => {}
            }
            let why =
                if c.reason.is_empty() { String::new() } else { format!(" — {}", c.reason) };
            x += &format!(
                "      <system-out>{}</system-out>\n    </testcase>\n",
                escape(&format!("{detail}{why}"))
            );
        }
        x += "  </testsuite>\n";
    }
    x += "</testsuites>\n";
    x
}
