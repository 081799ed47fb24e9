//! The run history for people: `rig runs [NAME]` lists the runs kept under the history root
//! with their overrides and headline numbers; `rig diff RUN_A RUN_B` shows what differs between
//! two runs, in the scenario and in every number of the summary.

use crate::output::history;
use crate::output::table::{NA, num};
use serde_json::Value;
use std::path::Path;

/// The table of `rig runs`: one block per scenario name (all under `root`, or only `name`),
/// one line per run, oldest first, the newest marked `*`.
pub fn list(root: &Path, name: Option<&str>) -> Result<String, crate::RigError> {
    let names = match name {
        Some(n) => vec![n.to_string()],
        None => history::names(root),
    };
    if names.is_empty() {
        return Ok(format!(
            "no runs under {} (rig run without --out keeps each run there)\n",
            root.display()
        ));
    }
    let mut out = String::new();
    for n in names {
        let dir = root.join(&n);
        let runs = history::runs_of(&dir);
        if runs.is_empty() {
            return Err(crate::RigError::input(format!(
                "no runs of {n:?} under {} (known: {})",
                root.display(),
                history::names(root).join(", ")
            )));
        }
        let newest = history::latest(&dir);
        let summaries: Vec<Result<Value, crate::RigError>> =
            runs.iter().map(|r| history::read_summary(&r.join(format!("{n}.json")))).collect();
        // The columns are the instrument's of the name's newest readable run (its
        // `Part::runs_columns`); a run of another instrument under the same name says so.
        let instrument = summaries.iter().rev().find_map(|v| v.as_ref().ok()).map(instrument_of);
        let it = instrument.and_then(crate::instruments::named);
        let columns = it.map_or(&[][..], |i| i.part().runs_columns);
        out += &format!(
            "{n}  ({} run{}, in {})\n",
            runs.len(),
            if runs.len() == 1 { "" } else { "s" },
            dir.display()
        );
        let (heads, units): (String, String) =
            columns.iter().map(|(h, u, _)| (format!(" {h:>12}"), format!(" {u:>12}"))).unzip();
        out += &format!("  {:<40} {:>9}{heads}  overrides\n", "run", "status");
        out += &format!("  {:<40} {:>9}{units}\n", "", "");
        for (r, v) in runs.iter().zip(&summaries) {
            let mark = if newest.as_ref() == Some(r) { "*" } else { " " };
            let label = format!("{mark}{}", r.file_name().unwrap_or_default().to_string_lossy());
            let line = match v {
                Ok(v) if Some(instrument_of(v)) == instrument => headline(v, columns),
                Ok(v) => format!("a run of instrument {:?}", instrument_of(v)),
                Err(e) => format!("unreadable: {e}"),
            };
            out += &format!("  {label:<40} {line}\n");
        }
    }
    out += "*: the newest (latest); compare two with `rig diff NAME~1 NAME` or their directories\n";
    Ok(out)
}

/// The run's status: `ok`, `diverged` or `interrupted`.
fn status(v: &Value) -> &'static str {
    if v["diverged"].as_bool() == Some(true) {
        "diverged"
    } else if v["interrupted"].as_bool() == Some(true) {
        "interrupted"
    } else {
        "ok"
    }
}

/// The instrument a summary names (none: the default).
fn instrument_of(v: &Value) -> &str {
    v.get("instrument")
        .and_then(Value::as_str)
        .unwrap_or_else(|| crate::instruments::default().part().name)
}

/// Status, the instrument's headline columns (`Part::runs_columns`), overrides.
fn headline(v: &Value, columns: &[(&str, &str, &str)]) -> String {
    let sets: Vec<String> = v
        .pointer("/provenance/overrides")
        .and_then(Value::as_array)
        .map(|a| a.iter().map(plain).collect())
        .unwrap_or_default();
    let cells: String = columns
        .iter()
        .map(|(_, _, path)| {
            let pointer = format!("/{}", path.replace('.', "/"));
            format!(" {:>12}", num(v.pointer(&pointer).and_then(Value::as_f64)))
        })
        .collect();
    format!(
        "{:>9}{cells}  {}",
        status(v),
        if sets.is_empty() { NA.to_string() } else { sets.join(" ") }
    )
}

/// A JSON leaf as a person reads it: strings without quotes, numbers as written (a scenario's
/// keys are read back exactly).
fn plain(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => NA.to_string(),
        other => other.to_string(),
    }
}

/// Every leaf of a JSON value with its path (`sim.duration_s`, `warnings[0]`), in order.
pub fn leaves(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    let join = |k: &str| {
        if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") }
    };
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| leaves(&join(k), x, out)),
        Value::Array(a) if !a.is_empty() => {
            a.iter().enumerate().for_each(|(i, x)| leaves(&format!("{prefix}[{i}]"), x, out))
        }
        leaf => out.push((prefix.to_string(), leaf.clone())),
    }
}

/// The leaves that differ between `a` and `b` (a leaf only one has differs from absent), in
/// `a`'s order and then `b`'s new ones.
pub fn differences(a: &Value, b: &Value) -> Vec<(String, Option<Value>, Option<Value>)> {
    let (mut la, mut lb) = (Vec::new(), Vec::new());
    leaves("", a, &mut la);
    leaves("", b, &mut lb);
    let find =
        |l: &[(String, Value)], k: &str| l.iter().find(|(p, _)| p == k).map(|(_, v)| v.clone());
    let mut out: Vec<(String, Option<Value>, Option<Value>)> = la
        .iter()
        .map(|(k, x)| (k.clone(), Some(x.clone()), find(&lb, k)))
        .filter(|(_, x, y)| x != y)
        .collect();
    out.extend(
        lb.iter()
            .filter(|(k, _)| find(&la, k).is_none())
            .map(|(k, y)| (k.clone(), None, Some(y.clone()))),
    );
    out
}

/// "1 key differs", "3 keys differ".
fn differ(n: usize, what: &str) -> String {
    if n == 1 { format!("1 {what} differs") } else { format!("{n} {what}s differ") }
}

/// `rig diff`'s report of two summaries `a` and `b` (named `name_a`, `name_b`): the scenario's
/// keys that differ (resolved scenarios, so defaults count), the overrides and origins, then
/// every number of the summary that differs with b − a and (b − a)/|a|, and every other field
/// that differs (status, warnings). Equal runs say so.
pub fn diff(name_a: &str, a: &Value, name_b: &str, b: &Value) -> String {
    let mut out = format!("a: {name_a}\nb: {name_b}\n");
    let scen = |v: &Value| v.pointer("/provenance/scenario").cloned().unwrap_or(Value::Null);
    let sd = differences(&scen(a), &scen(b));
    let cell = |v: &Option<Value>| v.as_ref().map(plain).unwrap_or_else(|| "(absent)".into());
    if sd.is_empty() {
        out += "scenario: identical";
        let h = |v: &Value| {
            v.pointer("/provenance/scenario_hash").and_then(Value::as_str).unwrap_or(NA).to_string()
        };
        out += &format!(" (hash {})\n", h(a));
    } else {
        out += &format!("scenario: {}\n", differ(sd.len(), "key"));
        out += &format!("  {:<44} {:>24} {:>24}\n", "key", "a", "b");
        for (k, x, y) in &sd {
            out += &format!("  {k:<44} {:>24} {:>24}\n", cell(x), cell(y));
        }
    }
    for key in ["origin", "overrides", "rig_version", "source_revision", "mujoco_version"] {
        let p = format!("/provenance/{key}");
        let (x, y) = (
            a.pointer(&p).cloned().unwrap_or(Value::Null),
            b.pointer(&p).cloned().unwrap_or(Value::Null),
        );
        if x != y {
            out += &format!("{key}: a {x} · b {y}\n");
        }
    }
    let body = |v: &Value| {
        let mut v = v.clone();
        v.as_object_mut().map(|o| o.remove("provenance"));
        v
    };
    let d = differences(&body(a), &body(b));
    let (numbers, others): (Vec<_>, Vec<_>) = d.into_iter().partition(|(_, x, y)| {
        x.as_ref().is_some_and(Value::is_number) && y.as_ref().is_some_and(Value::is_number)
    });
    if numbers.is_empty() && others.is_empty() {
        out += "summary: every field equal\n";
        return out;
    }
    if !numbers.is_empty() {
        out += &format!("summary: {}\n", differ(numbers.len(), "number"));
        out += &format!(
            "  {:<44} {:>12} {:>12} {:>12} {:>10}\n",
            "field", "a", "b", "b − a", "(b − a)/|a|"
        );
        for (k, x, y) in &numbers {
            let (x, y) = (
                x.as_ref().and_then(Value::as_f64).unwrap(),
                y.as_ref().and_then(Value::as_f64).unwrap(),
            );
            let rel = if x != 0.0 {
                format!("{:+.2}%", 100.0 * (y - x) / x.abs())
            } else {
                NA.to_string()
            };
            out += &format!(
                "  {k:<44} {:>12} {:>12} {:>12} {rel:>10}\n",
                num(Some(x)),
                num(Some(y)),
                num(Some(y - x))
            );
        }
    }
    if !others.is_empty() {
        out += &format!("summary: {}\n", differ(others.len(), "other field"));
        for (k, x, y) in &others {
            out += &format!("  {k}: a {} · b {}\n", cell(x), cell(y));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Nested keys, arrays and keys only one side has are all found; equal leaves are not.
    #[test]
    fn differences_name_every_leaf_that_differs() {
        let a = json!({"sim": {"duration_s": 40.0, "model_path": null}, "w": ["x"], "same": 1});
        let b = json!({"sim": {"duration_s": 41.0, "model_path": null}, "w": ["x", "y"], "same": 1, "new": true});
        let d = differences(&a, &b);
        let keys: Vec<&str> = d.iter().map(|(k, _, _)| k.as_str()).collect();
        assert_eq!(keys, ["sim.duration_s", "new", "w[1]"], "a's leaves, then those only b has");
    }

    /// The report gives b − a and the relative change for numbers, and the scenario's keys.
    #[test]
    fn diff_reports_numbers_and_keys() {
        let run = |d: f64, drift: f64| {
            json!({"drift_deg_per_h": drift, "diverged": false,
                   "provenance": {"scenario": {"sim": {"duration_s": d}}, "overrides": [format!("sim.duration_s={d}")]}})
        };
        let text = diff("A", &run(40.0, -5.0), "B", &run(41.0, -5.5));
        assert!(
            text.contains("sim.duration_s") && text.contains("40") && text.contains("41"),
            "{text}"
        );
        assert!(
            text.contains("drift_deg_per_h") && text.contains("-0.5") && text.contains("-10.00%"),
            "{text}"
        );
        assert!(text.contains("overrides"), "{text}");
        let same = diff("A", &run(40.0, -5.0), "B", &run(40.0, -5.0));
        assert!(
            same.contains("scenario: identical") && same.contains("every field equal"),
            "{same}"
        );
    }
}
