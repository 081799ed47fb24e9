//! A test programme file (TOML): named tests, each a base scenario with overrides, or a sweep
//! or Monte-Carlo set of them, each with criteria on the run summary's fields. Parsed and
//! validated here, every message naming the file, the test, the key and the value; the
//! format is documented in docs/programme.md.

use super::units;
use crate::base::error::RigError;
use crate::config::scenario::{BUILTIN, Scenario};
use crate::tools::sweep::{Param, SweepSpec, parse_values};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A programme, validated: its tests and where it came from.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Programme {
    pub name: String,
    pub description: String,
    /// The programme file as given.
    pub origin: String,
    /// FNV-1a 64-bit hash (16 hex digits) of the tests as resolved (base scenario texts,
    /// overrides, sets and criteria): equal hashes, same programme.
    pub hash: String,
    pub tests: Vec<Test>,
}

/// How a test's runs are made and judged.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// One run.
    Single,
    /// A grid over one or two keys; criteria judge every point unless a statistic is named.
    Sweep,
    /// Runs over one key (typically `motion.seed`); criteria judge the mean unless a
    /// statistic is named.
    MonteCarlo,
}

/// One named test.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Test {
    pub name: String,
    pub description: String,
    /// `scenario` as written: a built-in scenario's name or a file (relative to the programme).
    pub scenario: String,
    /// The base scenario's origin (its path, or `built-in scenario NAME`) and text.
    pub scenario_origin: String,
    pub base_toml: String,
    /// The overrides (`set`), as `KEY=VALUE`.
    pub sets: Vec<String>,
    pub kind: Kind,
    /// The swept keys and their values (empty for a single run).
    pub params: Vec<Param>,
    pub criteria: Vec<Criterion>,
}

impl Test {
    /// The runs of this test as a sweep of its base scenario (one point for a single run).
    pub fn sweep_spec(&self) -> SweepSpec {
        SweepSpec {
            base_toml: self.base_toml.clone(),
            origin: self.scenario_origin.clone(),
            base_sets: self.sets.clone(),
            params: self.params.clone(),
        }
    }

    /// Number of runs.
    pub fn members(&self) -> usize {
        self.sweep_spec().len()
    }

    /// The id of member `k`: the test's name, with `-pNNNN` when the test has several runs.
    pub fn run_id(&self, k: usize) -> String {
        if self.kind == Kind::Single { self.name.clone() } else { format!("{}-p{k:04}", self.name) }
    }

    /// The scenario of member `k`, named by its run id, and its overrides as `KEY=VALUE`.
    pub fn scenario(&self, k: usize) -> Result<(Scenario, Vec<String>), RigError> {
        let spec = self.sweep_spec();
        let values = spec.point(k);
        let mut s = spec.scenario(&values)?;
        s.name = self.run_id(k);
        let sets = spec.base_sets.iter().cloned().chain(spec.params.iter().zip(&values).map(|(p, v)| format!("{}={v}", p.key))).collect();
        Ok((s, sets))
    }
}

/// What a criterion compares.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Check {
    /// `value COMPARISON limit`, the limit in the field's unit (converted from `given`).
    Limit { comparison: Comparison, limit: f64, given_limit: f64, given_unit: String },
    /// |value − closed form| ≤ `within_percent`·|closed form|/100, the closed form read from
    /// the summary at `reference`.
    ClosedForm { reference: String, within_percent: f64 },
    /// |value − target| ≤ `within_percent`·|target|/100: a number such as a paper's, in the
    /// field's unit (converted from `given_target` in `given_unit`).
    Near { target: f64, within_percent: f64, given_target: f64, given_unit: String },
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
pub enum Comparison {
    #[serde(rename = "<=")]
    Le,
    #[serde(rename = "<")]
    Lt,
    #[serde(rename = ">=")]
    Ge,
    #[serde(rename = ">")]
    Gt,
    #[serde(rename = "abs<=")]
    AbsLe,
    #[serde(rename = "abs<")]
    AbsLt,
    #[serde(rename = "abs>=")]
    AbsGe,
    #[serde(rename = "abs>")]
    AbsGt,
}

impl Comparison {
    pub const ALL: [(&'static str, Comparison); 8] = [
        ("<=", Comparison::Le),
        ("<", Comparison::Lt),
        (">=", Comparison::Ge),
        (">", Comparison::Gt),
        ("abs<=", Comparison::AbsLe),
        ("abs<", Comparison::AbsLt),
        ("abs>=", Comparison::AbsGe),
        ("abs>", Comparison::AbsGt),
    ];

    pub fn as_str(self) -> &'static str {
        Self::ALL.iter().find(|(_, c)| *c == self).map(|(s, _)| *s).expect("listed")
    }

    /// Whether the comparison is on |value|.
    pub fn on_magnitude(self) -> bool {
        matches!(self, Comparison::AbsLe | Comparison::AbsLt | Comparison::AbsGe | Comparison::AbsGt)
    }

    /// Whether the value must stay below the limit (`<`, `<=`, and their `abs` forms).
    pub fn upper(self) -> bool {
        matches!(self, Comparison::Le | Comparison::Lt | Comparison::AbsLe | Comparison::AbsLt)
    }
}

/// Which number of a test's runs a criterion judges.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// Every run on its own (all must pass; the worst is reported).
    Each,
    Mean,
    Min,
    Max,
    MaxAbs,
    /// Sample standard deviation.
    Std,
    /// The ends of the Student-t 95% interval of the mean.
    Ci95Low,
    Ci95High,
}

impl Statistic {
    pub const ALL: [(&'static str, Statistic); 8] = [
        ("each", Statistic::Each),
        ("mean", Statistic::Mean),
        ("min", Statistic::Min),
        ("max", Statistic::Max),
        ("max_abs", Statistic::MaxAbs),
        ("std", Statistic::Std),
        ("ci95_low", Statistic::Ci95Low),
        ("ci95_high", Statistic::Ci95High),
    ];

    pub fn as_str(self) -> &'static str {
        Self::ALL.iter().find(|(_, c)| *c == self).map(|(s, _)| *s).expect("listed")
    }
}

/// Where a limit comes from.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SourceKind {
    /// A manufacturer's stated figure.
    Manufacturer,
    /// A standard (type approval, specification).
    Standard,
    /// The source paper's number.
    Paper,
    /// The rig's own choice (the reason in the note).
    Rig,
}

impl SourceKind {
    pub const ALL: [(&'static str, SourceKind); 4] = [
        ("manufacturer", SourceKind::Manufacturer),
        ("standard", SourceKind::Standard),
        ("paper", SourceKind::Paper),
        ("rig", SourceKind::Rig),
    ];

    pub fn as_str(self) -> &'static str {
        Self::ALL.iter().find(|(_, c)| *c == self).map(|(s, _)| *s).expect("listed")
    }
}

/// One criterion of a test.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Criterion {
    /// A short name, unique in its test (default: the field, with the statistic).
    pub name: String,
    /// The summary field judged, a dotted path (`drift_deg_per_h`, `turn.drift_deg_per_h`).
    pub field: String,
    /// The field's unit (from its name).
    pub unit: String,
    pub statistic: Statistic,
    pub check: Check,
    pub source: Option<SourceKind>,
    /// Where the limit comes from, or why it is what it is.
    pub note: String,
    /// Marked expected to fail, with the reason: the criterion then counts as passed while it
    /// fails, and as failed if it passes.
    pub expected_to_fail: Option<String>,
}

/// The summary fields a criterion may judge (dotted paths into the run summary).
pub const FIELDS: &[&str] = &[
    "drift_deg_per_h",
    "drift_std_error_deg_per_h",
    "tilt_amplitude_deg",
    "azimuth_swing_deg",
    "tilt_mean_deg",
    "tilt_rate_deg_per_h",
    "gimbal_error_mean_deg",
    "gimbal_error_amplitude_deg",
    "schuler_tilt_amplitude_deg",
    "drift_without_compensation_deg_per_h",
    "velocity_error_m_s",
    "velocity_estimate_m_s",
    "true_speed_m_s",
    "deck_tracking_error_rad",
    "deck_tracking_error_m",
    "sim_time_s",
    "turn.drift_deg_per_h",
    "turn.tilt_amplitude_deg",
    "turn.tilt_mean_deg",
    "turn.gimbal_error_mean_deg",
    "turn.gimbal_error_amplitude_deg",
    "turn.heading_change_deg",
    "turn.azimuth_change_deg",
];

/// The closed forms a criterion may compare with (dotted paths into the run summary).
pub const REFERENCES: &[&str] = &[
    "analytic.drift_deg_per_h",
    "analytic.tilt_amplitude_deg",
    "analytic.earth_rate_drift_deg_per_h",
    "analytic.drift_with_sensor_lag_deg_per_h",
    "analytic.tilt_amplitude_with_sensor_lag_deg",
    "analytic.tilt_rate_deg_per_h",
    "analytic.tilt_mean_deg",
    "analytic.velocity_estimate_m_s",
    "analytic.velocity_limit_m_s",
    "analytic.schuler_tilt_amplitude_deg",
    "analytic.gimbal_error_mean_deg",
    "analytic.gimbal_error_amplitude_deg",
    "turn.analytic.drift_deg_per_h",
    "turn.analytic.tilt_amplitude_deg",
    "turn.analytic.tilt_mean_deg",
    "turn.analytic.gimbal_error_mean_deg",
    "turn.analytic.gimbal_error_amplitude_deg",
];

/// The closed form a field is compared with when `closed_form` is not given: the same name
/// under `analytic` (`turn.analytic` for the turn's fields), if there is one.
pub fn default_reference(field: &str) -> Option<String> {
    let r = match field.strip_prefix("turn.") {
        Some(f) => format!("turn.analytic.{f}"),
        None if field == "drift_without_compensation_deg_per_h" => "analytic.drift_deg_per_h".into(),
        None => format!("analytic.{field}"),
    };
    REFERENCES.contains(&r.as_str()).then_some(r)
}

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
    criteria: Vec<FileCriterion>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileCriterion {
    name: Option<String>,
    field: String,
    comparison: Option<String>,
    limit: Option<f64>,
    unit: Option<String>,
    within_percent: Option<f64>,
    closed_form: Option<String>,
    target: Option<f64>,
    statistic: Option<String>,
    source: Option<String>,
    #[serde(default)]
    note: String,
    expected_to_fail: Option<String>,
}

/// A bad-input error naming the file, the test, the key and the value.
fn bad(origin: &str, test: &str, key: &str, value: &str, why: &str) -> RigError {
    RigError::input(format!("{origin}: test {test:?}: key {key} = {value}: {why}"))
}

fn allowed<T: Copy>(list: &[(&str, T)]) -> String {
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
                toml::Value::String(s) => parse_values(&key, s).map_err(|e| bad(origin, test, &format!("{what}.{key}"), &v.to_string(), &e.to_string()))?,
                toml::Value::Array(a) if !a.is_empty() => a.iter().map(|x| x.to_string()).collect(),
                _ => return Err(bad(origin, test, &format!("{what}.{key}"), &v.to_string(), "expected a non-empty array of values or a \"start:stop:step\" string")),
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
fn base_scenario(origin: &str, test: &str, dir: &Path, name: &str) -> Result<(String, String), RigError> {
    if let Some((n, text)) = BUILTIN.iter().find(|(n, _)| *n == name) {
        return Ok((format!("built-in scenario {n}"), text.to_string()));
    }
    let path = dir.join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok((path.display().to_string(), text)),
        Err(e) => {
            let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            Err(bad(
                origin,
                test,
                "scenario",
                &format!("{name:?}"),
                &format!("not a built-in scenario ({}) and {} cannot be read: {e}", names.join(", "), path.display()),
            ))
        }
    }
}

fn check_name(origin: &str, test: &str, key: &str, name: &str) -> Result<(), RigError> {
    let ok = !name.is_empty() && name.len() <= 80 && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'));
    if ok {
        Ok(())
    } else {
        Err(bad(origin, test, key, &format!("{name:?}"), "must be 1–80 characters of A–Z, a–z, 0–9, '_', '-' (it names files)"))
    }
}

fn criterion(origin: &str, test: &str, k: usize, c: FileCriterion, kind: Kind, test_xfail: &Option<String>) -> Result<Criterion, RigError> {
    let key = |s: &str| format!("criterion[{k}].{s}");
    if !FIELDS.contains(&c.field.as_str()) {
        return Err(bad(origin, test, &key("field"), &format!("{:?}", c.field), &format!("not a field a criterion can judge (allowed: {})", FIELDS.join(", "))));
    }
    let (field_unit, unit_name) = units::of_field(&c.field);
    let statistic = match c.statistic.as_deref() {
        None => if kind == Kind::MonteCarlo { Statistic::Mean } else { Statistic::Each },
        Some(s) => Statistic::ALL.iter().find(|(n, _)| *n == s).map(|(_, v)| *v).ok_or_else(|| {
            bad(origin, test, &key("statistic"), &format!("{s:?}"), &format!("unknown statistic (allowed: {})", allowed(&Statistic::ALL)))
        })?,
    };
    if kind == Kind::Single && statistic != Statistic::Each {
        return Err(bad(origin, test, &key("statistic"), &format!("{:?}", statistic.as_str()), "a test of one run has no statistics: give a sweep or monte_carlo set, or leave statistic out"));
    }
    let finite = |name: &str, v: f64| -> Result<f64, RigError> {
        if v.is_finite() { Ok(v) } else { Err(bad(origin, test, &key(name), &v.to_string(), "must be a finite number")) }
    };
    let unit_of = |given_unit: &str| -> Result<units::Unit, RigError> {
        let u = units::parse(given_unit).ok_or_else(|| {
            bad(origin, test, &key("unit"), &format!("{given_unit:?}"), &format!("unknown unit (accepted: {})", units::ACCEPTED))
        })?;
        if u.dimension != field_unit.dimension {
            return Err(bad(
                origin,
                test,
                &key("unit"),
                &format!("{given_unit:?}"),
                &format!("is {} but {} ({unit_name}) is {}", u.dimension.name(), c.field, field_unit.dimension.name()),
            ));
        }
        Ok(u)
    };
    let check = match (c.comparison, c.limit, c.within_percent) {
        (None, None, Some(pct)) if c.target.is_some() => {
            if !(pct.is_finite() && pct > 0.0) {
                return Err(bad(origin, test, &key("within_percent"), &pct.to_string(), "must be a finite number above 0"));
            }
            if c.closed_form.is_some() {
                return Err(bad(origin, test, &key("closed_form"), "…", "give target or closed_form, not both"));
            }
            let given_target = finite("target", c.target.expect("matched"))?;
            if given_target == 0.0 {
                return Err(bad(origin, test, &key("target"), "0", "a percentage of 0 says nothing: give comparison and limit instead"));
            }
            let given_unit = c.unit.clone().unwrap_or_else(|| unit_name.to_string());
            let u = unit_of(&given_unit)?;
            Check::Near { target: given_target * u.si / field_unit.si, within_percent: pct, given_target, given_unit }
        }
        (Some(cmp), Some(limit), None) => {
            let comparison = Comparison::ALL.iter().find(|(n, _)| *n == cmp.trim()).map(|(_, v)| *v).ok_or_else(|| {
                bad(origin, test, &key("comparison"), &format!("{cmp:?}"), &format!("unknown comparison (allowed: {})", allowed(&Comparison::ALL)))
            })?;
            let given_unit = c.unit.clone().unwrap_or_else(|| unit_name.to_string());
            let u = unit_of(&given_unit)?;
            let limit = finite("limit", limit)?;
            Check::Limit { comparison, limit: limit * u.si / field_unit.si, given_limit: limit, given_unit }
        }
        (None, None, Some(pct)) => {
            if !(pct.is_finite() && pct > 0.0) {
                return Err(bad(origin, test, &key("within_percent"), &pct.to_string(), "must be a finite number above 0"));
            }
            if c.unit.is_some() {
                return Err(bad(origin, test, &key("unit"), &format!("{:?}", c.unit.unwrap_or_default()), "a closed-form criterion is in percent of the closed form: no unit"));
            }
            let reference = match c.closed_form {
                Some(r) if REFERENCES.contains(&r.as_str()) => r,
                Some(r) => return Err(bad(origin, test, &key("closed_form"), &format!("{r:?}"), &format!("not a closed form of the summary (allowed: {})", REFERENCES.join(", ")))),
                None => default_reference(&c.field).ok_or_else(|| {
                    bad(origin, test, &key("field"), &format!("{:?}", c.field), "has no closed form of the same name: give closed_form = \"analytic.…\"")
                })?,
            };
            if units::of_field(&reference).0.dimension != field_unit.dimension {
                return Err(bad(origin, test, &key("closed_form"), &format!("{reference:?}"), &format!("is not in the unit of {} ({unit_name})", c.field)));
            }
            Check::ClosedForm { reference, within_percent: pct }
        }
        (cmp, limit, pct) => {
            let given: Vec<&str> = [(cmp.is_some(), "comparison"), (limit.is_some(), "limit"), (pct.is_some(), "within_percent")]
                .into_iter()
                .filter_map(|(b, n)| b.then_some(n))
                .collect();
            return Err(bad(
                origin,
                test,
                &format!("criterion[{k}]"),
                &format!("{{{}}}", given.join(", ")),
                "give either comparison and limit (and unit), or within_percent (against the closed form, or a target)",
            ));
        }
    };
    let source = c
        .source
        .map(|s| {
            SourceKind::ALL.iter().find(|(n, _)| *n == s).map(|(_, v)| *v).ok_or_else(|| {
                bad(origin, test, &key("source"), &format!("{s:?}"), &format!("unknown source (allowed: {})", allowed(&SourceKind::ALL)))
            })
        })
        .transpose()?;
    let expected_to_fail = c.expected_to_fail.or_else(|| test_xfail.clone());
    if expected_to_fail.as_deref().is_some_and(|r| r.trim().is_empty()) {
        return Err(bad(origin, test, &key("expected_to_fail"), "\"\"", "give the reason it is expected to fail"));
    }
    // A default name says what is compared; a given one is kept as written.
    let name = c.name.unwrap_or_else(|| {
        let base = if statistic == Statistic::Each { c.field.clone() } else { format!("{} {}", statistic.as_str(), c.field) };
        match &check {
            Check::ClosedForm { .. } => format!("{base} vs closed form"),
            Check::Near { given_target, given_unit, .. } => format!("{base} near {given_target} {given_unit}"),
            Check::Limit { .. } => base,
        }
    });
    Ok(Criterion { name, field: c.field, unit: unit_name.to_string(), statistic, check, source, note: c.note, expected_to_fail })
}

fn test(origin: &str, dir: &Path, value: toml::Value, index: usize) -> Result<Test, RigError> {
    let label = value.get("name").and_then(|v| v.as_str()).map(String::from).unwrap_or_else(|| format!("#{}", index + 1));
    let t: FileTest = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        RigError::input(format!("{origin}: test {label:?}: key {path}: {}", e.into_inner().message().trim()))
    })?;
    check_name(origin, &label, "name", &t.name)?;
    let (scenario_origin, base_toml) = base_scenario(origin, &t.name, dir, &t.scenario)?;
    let mut sets = Vec::new();
    flatten("", &t.set, &mut sets);
    let (kind, params) = match (&t.sweep, &t.monte_carlo) {
        (None, None) => (Kind::Single, Vec::new()),
        (Some(s), None) => (Kind::Sweep, params(origin, &t.name, "sweep", s)?),
        (None, Some(m)) => (Kind::MonteCarlo, params(origin, &t.name, "monte_carlo", m)?),
        (Some(_), Some(_)) => return Err(bad(origin, &t.name, "sweep", "…", "give sweep or monte_carlo, not both")),
    };
    if (kind == Kind::Sweep && !(1..=2).contains(&params.len())) || (kind == Kind::MonteCarlo && params.len() != 1) {
        let what = if kind == Kind::Sweep { "sweep" } else { "monte_carlo" };
        let want = if kind == Kind::Sweep { "one or two keys" } else { "one key (e.g. motion.seed)" };
        return Err(bad(origin, &t.name, what, &format!("{} keys", params.len()), &format!("expected {want}")));
    }
    if t.criteria.is_empty() {
        return Err(bad(origin, &t.name, "criterion", "[]", "a test needs at least one [[test.criterion]]"));
    }
    let criteria = t
        .criteria
        .into_iter()
        .enumerate()
        .map(|(k, c)| criterion(origin, &t.name, k, c, kind, &t.expected_to_fail))
        .collect::<Result<Vec<_>, _>>()?;
    for (k, c) in criteria.iter().enumerate() {
        if criteria[..k].iter().any(|d| d.name == c.name) {
            return Err(bad(origin, &t.name, &format!("criterion[{k}].name"), &format!("{:?}", c.name), "another criterion of this test has that name"));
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
    // Every run's scenario, before anything runs (as a sweep checks its points).
    for k in 0..test.members() {
        test.scenario(k).map_err(|e| match e {
            RigError::Input(m) => {
                let values = test.sweep_spec().point(k).join(", ");
                let member = if test.kind == Kind::Single { String::new() } else { format!(" run {k} ({values})") };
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
        let text = std::fs::read_to_string(path).map_err(|e| RigError::input(format!("{origin}: cannot read programme: {e}")))?;
        Self::parse(&text, &origin, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses programme text; scenario files are relative to `dir`.
    pub fn parse(text: &str, origin: &str, dir: &Path) -> Result<Programme, RigError> {
        let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| RigError::input(crate::config::scenario::toml_syntax_message(origin, text, &e)))?;
        let top: FileTop = serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
            let path = e.path().to_string();
            RigError::input(format!("{origin}: key {path}: {}", e.into_inner().message().trim()))
        })?;
        if top.tests.is_empty() {
            return Err(RigError::input(format!("{origin}: no [[test]]: a programme needs at least one test")));
        }
        let tests = top.tests.into_iter().enumerate().map(|(i, v)| test(origin, dir, v, i)).collect::<Result<Vec<_>, _>>()?;
        for (k, t) in tests.iter().enumerate() {
            if tests[..k].iter().any(|u| u.name == t.name) {
                return Err(bad(origin, &t.name, "name", &format!("{:?}", t.name), "another test has that name"));
            }
        }
        let hash = format!(
            "{:016x}",
            crate::output::report::fnv1a64(serde_json::to_string(&(&top.name, &tests)).expect("serialises").as_bytes())
        );
        Ok(Programme { name: top.name, description: top.description, origin: origin.to_string(), hash, tests })
    }

    /// Every run: (test index, member index), in programme order.
    pub fn runs(&self) -> Vec<(usize, usize)> {
        self.tests.iter().enumerate().flat_map(|(i, t)| (0..t.members()).map(move |k| (i, k))).collect()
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
        assert_eq!(p.tests[1].criteria[0].check, Check::ClosedForm { reference: "analytic.drift_deg_per_h".into(), within_percent: 1.0 });
        let (s, sets) = p.tests[1].scenario(2).unwrap();
        assert_eq!((s.name.as_str(), s.sensor.seed), ("seeds-p0002", 3));
        assert_eq!(sets, ["sensor.seed=3"]);
        assert_eq!(p.runs().len(), 4);
    }

    /// Each mistake is named with the file, the test, the key and the value.
    #[test]
    fn bad_input_names_file_test_key_and_value() {
        let cases: [(&str, &str, &[&str]); 9] = [
            ("comparison = \"abs<=\"", "comparison = \"=<\"", &["p.toml", "\"still\"", "criterion[0].comparison", "\"=<\"", "allowed"]),
            ("unit = \"deg/10min\"", "unit = \"m/s\"", &["criterion[0].unit", "\"m/s\"", "angular rate"]),
            ("unit = \"deg/10min\"", "unit = \"furlong\"", &["criterion[0].unit", "\"furlong\""]),
            ("field = \"drift_deg_per_h\"\ncomparison", "field = \"drift\"\ncomparison", &["criterion[0].field", "\"drift\""]),
            ("\"sim.duration_s\" = 60", "\"sim.duration_s\" = -60", &["p.toml", "\"still\"", "duration_s"]),
            ("scenario = \"paper-positional-phase0\"\nset", "scenario = \"nowhere.toml\"\nset", &["\"still\"", "key scenario", "\"nowhere.toml\""]),
            ("limit = 4\n", "limit = 4\nlimmit = 5\n", &["\"still\"", "limmit"]),
            ("\"1:3:1\"", "\"3:1:1\"", &["\"seeds\"", "monte_carlo.sensor.seed"]),
            ("source = \"rig\"", "source = \"folklore\"", &["criterion[0].source", "\"folklore\"", "manufacturer"]),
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
        let both = GOOD.replace("within_percent = 1", "within_percent = 1\ncomparison = \"<\"\nlimit = 1");
        assert!(parse(&both).unwrap_err().to_string().contains("give either comparison and limit"));
    }
}
