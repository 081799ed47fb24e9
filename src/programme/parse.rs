//! Reading a programme file: the TOML as written, checked key by key into a [`Programme`],
//! every message naming the file, the test, the key and the value.

use super::spec::*;
use crate::base::error::RigError;
use crate::config::builtin;
use crate::tools::sweep::{Param, parse_values};
use serde::Deserialize;
use std::path::Path;

// ---- the file as written ------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileTop {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default, rename = "test")]
    tests: Vec<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileTest {
    name: String,
    #[serde(default)]
    description: String,
    scenario: String,
    #[serde(default)]
    set: toml::Table,
    sweep: Option<toml::Table>,
    monte_carlo: Option<toml::Table>,
    /// Applies to every criterion of the test.
    expected_to_fail: Option<String>,
    #[serde(default, rename = "criterion")]
    criteria: Vec<super::parse_criterion::FileCriterion>,
}

/// A bad-input error naming the file, the test, the key and the value.
pub(super) fn bad(origin: &str, test: &str, key: &str, value: &str, why: &str) -> RigError {
    RigError::input(format!("{origin}: test {test:?}: key {key} = {value}: {why}"))
}

pub(super) fn allowed<T: Copy>(list: &[(&str, T)]) -> String {
    list.iter().map(|(s, _)| *s).collect::<Vec<_>>().join(", ")
}

/// `KEY=VALUE` overrides from a table: nested tables are flattened to dotted keys, every other
/// value written as TOML.
fn flatten(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(inner) => flatten(&key, inner, out),
            other => out.push(format!("{key}={other}")),
        }
    }
}

/// Swept keys: each `KEY = [values]` or `KEY = "start:stop:step"` / `"a,b,c"`.
fn params(origin: &str, test: &str, what: &str, t: &toml::Table) -> Result<Vec<Param>, RigError> {
    let mut flat = Vec::new();
    flatten_values("", t, &mut flat);
    flat.into_iter()
        .map(|(key, v)| {
            let values = match &v {
                toml::Value::String(s) => parse_values(&key, s).map_err(|e| {
                    bad(origin, test, &format!("{what}.{key}"), &v.to_string(), &e.to_string())
                })?,
                toml::Value::Array(a) if !a.is_empty() => a.iter().map(|x| x.to_string()).collect(),
                _ => {
                    return Err(bad(
                        origin,
                        test,
                        &format!("{what}.{key}"),
                        &v.to_string(),
                        "expected a non-empty array of values or a \"start:stop:step\" string",
                    ));
                }
            };
            Ok(Param { key, values })
        })
        .collect()
}

fn flatten_values(prefix: &str, t: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(inner) => flatten_values(&key, inner, out),
            other => out.push((key, other.clone())),
        }
    }
}

/// The base scenario of `scenario = "…"`: a built-in scenario's name, or a file relative to the
/// programme file's directory.
fn base_scenario(
    origin: &str,
    test: &str,
    dir: &Path,
    name: &str,
) -> Result<(String, String), RigError> {
    if let Some(text) = builtin::scenario(name) {
        return Ok((builtin::origin(name), text.to_string()));
    }
    let path = dir.join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok((path.display().to_string(), text)),
        Err(e) => {
            let names = builtin::names();
            Err(bad(
                origin,
                test,
                "scenario",
                &format!("{name:?}"),
                &format!(
                    "not a built-in scenario ({}) and {} cannot be read: {e}",
                    names.join(", "),
                    path.display()
                ),
            ))
        }
    }
}

fn check_name(origin: &str, test: &str, key: &str, name: &str) -> Result<(), RigError> {
    let ok = !name.is_empty()
        && name.len() <= 80
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'));
    if ok {
        Ok(())
    } else {
        Err(bad(
            origin,
            test,
            key,
            &format!("{name:?}"),
            "must be 1–80 characters of A–Z, a–z, 0–9, '_', '-' (it names files)",
        ))
    }
}

fn test(origin: &str, dir: &Path, value: toml::Value, index: usize) -> Result<Test, RigError> {
    let label = value
        .get("name")
        .and_then(|v| v.as_str())
        .map(String::from)
        .unwrap_or_else(|| format!("#{}", index + 1));
    let t: FileTest = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        RigError::input(format!(
            "{origin}: test {label:?}: key {path}: {}",
            e.into_inner().message().trim()
        ))
    })?;
    check_name(origin, &label, "name", &t.name)?;
    let (scenario_origin, base_toml) = base_scenario(origin, &t.name, dir, &t.scenario)?;
    let mut sets = Vec::new();
    flatten("", &t.set, &mut sets);
    let (kind, params) = match (&t.sweep, &t.monte_carlo) {
        (None, None) => (Kind::Single, Vec::new()),
        (Some(s), None) => (Kind::Sweep, params(origin, &t.name, "sweep", s)?),
        (None, Some(m)) => (Kind::MonteCarlo, params(origin, &t.name, "monte_carlo", m)?),
        (Some(_), Some(_)) => {
            return Err(bad(origin, &t.name, "sweep", "…", "give sweep or monte_carlo, not both"));
        }
    };
    if (kind == Kind::Sweep && !(1..=2).contains(&params.len()))
        || (kind == Kind::MonteCarlo && params.len() != 1)
    {
        let what = if kind == Kind::Sweep { "sweep" } else { "monte_carlo" };
        let want =
            if kind == Kind::Sweep { "one or two keys" } else { "one key (e.g. motion.seed)" };
        return Err(bad(
            origin,
            &t.name,
            what,
            &format!("{} keys", params.len()),
            &format!("expected {want}"),
        ));
    }
    if t.criteria.is_empty() {
        return Err(bad(
            origin,
            &t.name,
            "criterion",
            "[]",
            "a test needs at least one [[test.criterion]]",
        ));
    }
    // The instrument of the base scenario with the test's overrides says which fields a
    // criterion may judge.
    let base = crate::config::scenario::Scenario::from_toml(&base_toml, &scenario_origin, &sets)
        .and_then(crate::instruments::checked)
        .map_err(|e| match e {
            RigError::Input(m) => RigError::input(format!("{origin}: test {:?}: {m}", t.name)),
            other => other,
        })?;
    let instrument = crate::instruments::of(&base)?;
    let criteria = t
        .criteria
        .into_iter()
        .enumerate()
        .map(|(k, c)| {
            super::parse_criterion::criterion(
                origin,
                &t.name,
                k,
                c,
                (kind, instrument),
                &t.expected_to_fail,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (k, c) in criteria.iter().enumerate() {
        if criteria[..k].iter().any(|d| d.name == c.name) {
            return Err(bad(
                origin,
                &t.name,
                &format!("criterion[{k}].name"),
                &format!("{:?}", c.name),
                "another criterion of this test has that name",
            ));
        }
    }
    let test = Test {
        name: t.name,
        description: t.description,
        scenario: t.scenario,
        scenario_origin,
        base_toml,
        sets,
        kind,
        params,
        criteria,
    };
    // Every run's scenario, before anything runs (as a sweep checks its points), and of the
    // instrument the criteria were read for.
    for k in 0..test.members() {
        let run = test.scenario(k).and_then(|(s, _)| {
            let it = crate::instruments::of(&s)?;
            if it.part().name == instrument.part().name {
                Ok(())
            } else {
                Err(RigError::input(format!(
                    "instrument = \"{}\", not the test's \"{}\": a test's runs are of one instrument",
                    it.part().name,
                    instrument.part().name
                )))
            }
        });
        run.map_err(|e| match e {
            RigError::Input(m) => {
                let values = test.sweep_spec().point(k).join(", ");
                let member = if test.kind == Kind::Single {
                    String::new()
                } else {
                    format!(" run {k} ({values})")
                };
                RigError::input(format!("{origin}: test {:?}{member}: {m}", test.name))
            }
            other => other,
        })?;
    }
    Ok(test)
}

impl Programme {
    /// Reads and validates a programme file.
    pub fn load(path: &Path) -> Result<Programme, RigError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| RigError::input(format!("{origin}: cannot read programme: {e}")))?;
        Self::parse(&text, &origin, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses programme text; scenario files are relative to `dir`.
    pub fn parse(text: &str, origin: &str, dir: &Path) -> Result<Programme, RigError> {
        let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            RigError::input(crate::config::messages::toml_syntax_message(origin, text, &e))
        })?;
        let top: FileTop =
            serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
                let path = e.path().to_string();
                RigError::input(format!(
                    "{origin}: key {path}: {}",
                    e.into_inner().message().trim()
                ))
            })?;
        if top.tests.is_empty() {
            return Err(RigError::input(format!(
                "{origin}: no [[test]]: a programme needs at least one test"
            )));
        }
        let tests = top
            .tests
            .into_iter()
            .enumerate()
            .map(|(i, v)| test(origin, dir, v, i))
            .collect::<Result<Vec<_>, _>>()?;
        for (k, t) in tests.iter().enumerate() {
            if tests[..k].iter().any(|u| u.name == t.name) {
                return Err(bad(
                    origin,
                    &t.name,
                    "name",
                    &format!("{:?}", t.name),
                    "another test has that name",
                ));
            }
        }
        let hash = format!(
            "{:016x}",
            crate::base::hash::fnv1a64(
                serde_json::to_string(&(&top.name, &tests)).expect("serialises").as_bytes()
            )
        );
        Ok(Programme {
            name: top.name,
            description: top.description,
            origin: origin.to_string(),
            hash,
            tests,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Programme, RigError> {
        Programme::parse(text, "p.toml", Path::new("."))
    }

    const GOOD: &str = r#"
name = "p"
[[test]]
name = "still"
scenario = "paper-positional-phase0"
set = { "sim.duration_s" = 60, motion = { pitch_amplitude_deg = 0 } }
[[test.criterion]]
field = "drift_deg_per_h"
comparison = "abs<="
limit = 4
unit = "deg/10min"
source = "rig"
[[test]]
name = "seeds"
scenario = "paper-positional-phase0"
monte_carlo = { "sensor.seed" = "1:3:1" }
[[test.criterion]]
field = "drift_deg_per_h"
within_percent = 1
"#;

    /// Overrides flatten to dotted keys, limits convert to the field's unit, a Monte-Carlo set
    /// has one run per value and judges the mean unless told.
    #[test]
    fn a_programme_parses() {
        let p = parse(GOOD).unwrap();
        assert_eq!(p.tests[0].sets, ["motion.pitch_amplitude_deg=0", "sim.duration_s=60"]);
        match &p.tests[0].criteria[0].check {
            Check::Limit { limit, comparison, .. } => {
                assert!((limit - 24.0).abs() < 1e-12);
                assert_eq!(*comparison, Comparison::AbsLe);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(p.tests[1].members(), 3);
        assert_eq!(p.tests[1].criteria[0].statistic, Statistic::Mean);
        assert_eq!(
            p.tests[1].criteria[0].check,
            Check::ClosedForm { reference: "analytic.drift_deg_per_h".into(), within_percent: 1.0 }
        );
        let (s, sets) = p.tests[1].scenario(2).unwrap();
        assert_eq!((s.name.as_str(), s.sensor.seed), ("seeds-p0002", 3));
        assert_eq!(sets, ["sensor.seed=3"]);
        assert_eq!(p.runs().len(), 4);
    }

    /// Each mistake is named with the file, the test, the key and the value.
    #[test]
    fn bad_input_names_file_test_key_and_value() {
        let cases: [(&str, &str, &[&str]); 9] = [
            (
                "comparison = \"abs<=\"",
                "comparison = \"=<\"",
                &["p.toml", "\"still\"", "criterion[0].comparison", "\"=<\"", "allowed"],
            ),
            (
                "unit = \"deg/10min\"",
                "unit = \"m/s\"",
                &["criterion[0].unit", "\"m/s\"", "angular rate"],
            ),
            ("unit = \"deg/10min\"", "unit = \"furlong\"", &["criterion[0].unit", "\"furlong\""]),
            (
                "field = \"drift_deg_per_h\"\ncomparison",
                "field = \"drift\"\ncomparison",
                &["criterion[0].field", "\"drift\""],
            ),
            (
                "\"sim.duration_s\" = 60",
                "\"sim.duration_s\" = -60",
                &["p.toml", "\"still\"", "duration_s"],
            ),
            (
                "scenario = \"paper-positional-phase0\"\nset",
                "scenario = \"nowhere.toml\"\nset",
                &["\"still\"", "key scenario", "\"nowhere.toml\""],
            ),
            ("limit = 4\n", "limit = 4\nlimmit = 5\n", &["\"still\"", "limmit"]),
            ("\"1:3:1\"", "\"1:3:0\"", &["\"seeds\"", "monte_carlo.sensor.seed"]),
            (
                "source = \"rig\"",
                "source = \"folklore\"",
                &["criterion[0].source", "\"folklore\"", "manufacturer"],
            ),
        ];
        for (from, to, want) in cases {
            assert!(GOOD.contains(from), "{from}");
            let err = parse(&GOOD.replacen(from, to, 1)).unwrap_err();
            assert_eq!(err.exit_code(), 2);
            let msg = err.to_string();
            for w in want {
                assert!(msg.contains(w), "{to}: {msg:?} lacks {w:?}");
            }
        }
        let twice = GOOD.replace("name = \"seeds\"", "name = \"still\"");
        assert!(parse(&twice).unwrap_err().to_string().contains("another test has that name"));
        let both =
            GOOD.replace("within_percent = 1", "within_percent = 1\ncomparison = \"<\"\nlimit = 1");
        assert!(parse(&both).unwrap_err().to_string().contains("give either comparison and limit"));
    }
}
