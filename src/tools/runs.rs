//! The run history for people: `rig runs [NAME]` lists the runs kept under the history root
//! with their overrides and headline numbers; `rig diff RUN_A RUN_B` shows what differs between
//! two runs, in the scenario and in every number of the summary.

use crate::output::history;
use crate::output::table::{NA, ROUNDING, num};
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
        let kinds: Vec<history::Kind> =
            runs.iter().map(|r| history::kind_of(r, &n).unwrap_or(history::Kind::Run)).collect();
        let records: Vec<Result<Value, crate::RigError>> = runs
            .iter()
            .zip(&kinds)
            .map(|(r, k)| history::read_summary(&r.join(k.record(&n))))
            .collect();
        // The columns are the instrument's of the name's newest readable run (its
        // `Part::runs_columns`); a run of another instrument under the same name says so.
        let instrument = records
            .iter()
            .zip(&kinds)
            .rev()
            .find_map(|(v, k)| v.as_ref().ok().filter(|_| *k == history::Kind::Run))
            .map(instrument_of);
        let it = instrument.and_then(crate::instruments::named);
        let columns = it.map_or(&[][..], |i| i.part().runs_columns);
        out += &format!(
            "{n}  ({} entr{}, in {})\n",
            runs.len(),
            if runs.len() == 1 { "y" } else { "ies" },
            dir.display()
        );
        let (heads, units): (String, String) =
            columns.iter().map(|(h, u, _)| (format!(" {h:>12}"), format!(" {u:>12}"))).unzip();
        out += &format!("  {:<40} {:<9} {:>9}{heads}  overrides\n", "run", "kind", "status");
        out += &format!("  {:<40} {:<9} {:>9}{units}\n", "", "", "");
        for ((r, v), k) in runs.iter().zip(&records).zip(&kinds) {
            let mark = if newest.as_ref() == Some(r) { "*" } else { " " };
            let label = format!("{mark}{}", r.file_name().unwrap_or_default().to_string_lossy());
            let line = match (v, k) {
                (Ok(v), history::Kind::Sweep) => sweep_line(v),
                (Ok(v), history::Kind::Programme) => programme_line(v),
                (Ok(v), history::Kind::Run) if Some(instrument_of(v)) == instrument => {
                    headline(v, columns)
                }
                (Ok(v), history::Kind::Run) => {
                    format!("a run of instrument {:?}", instrument_of(v))
                }
                (Err(e), _) => format!("unreadable: {e}"),
            };
            out += &format!("  {label:<40} {:<9} {line}\n", k.as_str());
        }
    }
    out += "*: the newest (latest); compare two with `rig diff NAME~1 NAME` or their directories\n";
    Ok(out)
}

/// A sweep's line: `ok` or `partial`, its points done and what it sweeps, the overrides of
/// every point.
fn sweep_line(v: &Value) -> String {
    let rows = v["rows"].as_array().map_or(&[][..], |r| r.as_slice());
    let done = rows
        .iter()
        .filter(|r| r["status"].as_str().is_some_and(|s| s == "ok" || s.starts_with("diverged")))
        .count();
    let over: Vec<String> = v["params"]
        .as_array()
        .map_or(&[][..], |p| p.as_slice())
        .iter()
        .map(|p| {
            let n = p["values"].as_array().map_or(0, Vec::len);
            format!("{} ({n})", p["key"].as_str().unwrap_or(NA))
        })
        .collect();
    let sets: Vec<String> =
        v["base_sets"].as_array().map_or(&[][..], |a| a.as_slice()).iter().map(plain).collect();
    let status = if v["partial"].as_bool() == Some(true) { "partial" } else { "ok" };
    format!(
        "{status:>9}  {done} of {} points over {}  {}",
        v["total_points"].as_u64().unwrap_or(0),
        over.join(" × "),
        if sets.is_empty() { NA.to_string() } else { sets.join(" ") }
    )
}

/// A programme run's line: its verdict and its tests' counts.
fn programme_line(v: &Value) -> String {
    let counts = v["counts"]
        .as_object()
        .map(|c| {
            c.iter()
                .filter(|(_, n)| n.as_u64().is_some_and(|n| n > 0))
                .map(|(k, n)| format!("{n} {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    format!("{:>9}  {counts}", v["verdict"].as_str().unwrap_or(NA))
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

/// A history entry as `rig diff` compares it: a run's summary as it is; a sweep's
/// `sweep.json` with its base scenario (parsed) and overrides where a run has its scenario and
/// overrides (`provenance`), so that the keys of the scenario that differ are named as for two
/// runs; anything else (a programme's `results.json`) as it is.
pub fn comparable(v: Value) -> Value {
    let (Some(text), Some(sets)) = (v["base_toml"].as_str(), v.get("base_sets")) else {
        return v;
    };
    let Ok(scenario) = toml::from_str::<Value>(text) else { return v };
    let sets = sets.clone();
    let mut v = v;
    if let Some(o) = v.as_object_mut() {
        o.remove("base_toml");
        o.remove("base_sets");
        o.insert("provenance".into(), serde_json::json!({"scenario": scenario, "overrides": sets}));
    }
    v
}

/// The units a summary field's name may end in, longest first.
const UNITS: &[&str] =
    &["_deg_per_h", "_deg_s", "_rad_s", "_m_s2", "_m_s", "_n_m_s", "_deg", "_rad", "_s", "_m"];

/// The resolution of the summary number at `key` among every number of both summaries (`all`):
/// the largest standard error either gives for it (`X_std_error_UNIT` beside `X_UNIT`), else
/// [`ROUNDING`] of the largest number of its unit in either — below it a number is rounding.
pub fn resolution(key: &str, all: &[(String, f64)]) -> f64 {
    let unit = UNITS.iter().find(|u| key.ends_with(*u));
    let Some(unit) = unit else { return 0.0 };
    let error = format!("{}_std_error{unit}", &key[..key.len() - unit.len()]);
    let stated = all.iter().filter(|(k, _)| *k == error).map(|(_, x)| x.abs()).fold(0.0, f64::max);
    if stated > 0.0 {
        return stated;
    }
    let scale = all
        .iter()
        .filter(|(k, _)| k.ends_with(unit) && UNITS.iter().find(|u| k.ends_with(*u)) == Some(unit))
        .map(|(_, x)| x.abs())
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    ROUNDING * scale
}

/// The legend of `rig diff`'s numbers.
const RESOLUTION_NOTE: &str = "  resolution: the field's standard error where a summary gives one, else 1e-12 of the largest number of its unit in either (rounding); (b − a)/|a| is — where a or b is at or below it\n";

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
        let mut all = Vec::new();
        leaves("", &body(a), &mut all);
        leaves("", &body(b), &mut all);
        let all: Vec<(String, f64)> =
            all.into_iter().filter_map(|(k, v)| v.as_f64().map(|x| (k, x))).collect();
        out += &format!("summary: {}\n", differ(numbers.len(), "number"));
        out += &format!(
            "  {:<44} {:>12} {:>12} {:>12} {:>11} {:>11}\n",
            "field", "a", "b", "b − a", "resolution", "(b − a)/|a|"
        );
        for (k, x, y) in &numbers {
            let (x, y) = (
                x.as_ref().and_then(Value::as_f64).unwrap(),
                y.as_ref().and_then(Value::as_f64).unwrap(),
            );
            let res = resolution(k, &all).max(ROUNDING * x.abs().max(y.abs()));
            let rel = if x.abs() > res && y.abs() > res {
                format!("{:+.2}%", 100.0 * (y - x) / x.abs())
            } else {
                NA.to_string()
            };
            out += &format!(
                "  {k:<44} {:>12} {:>12} {:>12} {:>11} {rel:>11}\n",
                num(Some(x)),
                num(Some(y)),
                num(Some(y - x)),
                num(Some(res))
            );
        }
        out += RESOLUTION_NOTE;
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
        // Two values zero by construction (rounding beside a number of their unit 1e15 times
        // larger) get no relative difference; a standard error beside a field is its
        // resolution: drifts within it neither.
        let zero = |e: f64, drift: f64, sd: f64| {
            json!({"analytic": {"vertical_error_deg": e, "heading_error_deg": -1.57}, "drift_deg_per_h": drift,
                   "drift_std_error_deg_per_h": sd, "provenance": {}})
        };
        let text = diff("A", &zero(5.17e-15, 0.05, 0.1), "B", &zero(-1.2e-15, -0.08, 0.1));
        assert!(line_of(&text, "vertical_error_deg").ends_with(NA), "{text}");
        assert!(line_of(&text, "drift_deg_per_h").ends_with(NA), "{text}");
        let text = diff("A", &zero(5.17e-15, 0.05, 1e-3), "B", &zero(-1.2e-15, -0.08, 1e-3));
        assert!(line_of(&text, "drift_deg_per_h").ends_with("-260.00%"), "{text}");
        let same = diff("A", &run(40.0, -5.0), "B", &run(40.0, -5.0));
        assert!(
            same.contains("scenario: identical") && same.contains("every field equal"),
            "{same}"
        );
    }

    fn line_of(text: &str, name: &str) -> String {
        text.lines().find(|l| l.contains(name)).unwrap_or("").to_string()
    }
}
