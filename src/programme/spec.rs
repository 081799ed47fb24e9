//! A test programme: named tests, each a base scenario with overrides, or a sweep or
//! Monte-Carlo set of them, each with criteria on the run summary's fields (read from its
//! file by [`super::parse`]; the format is documented in docs/programme.md).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::tools::sweep::{Param, SweepSpec};
use serde::{Deserialize, Serialize};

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
        let sets = spec
            .base_sets
            .iter()
            .cloned()
            .chain(spec.params.iter().zip(&values).map(|(p, v)| format!("{}={v}", p.key)))
            .collect();
        Ok((s, sets))
    }
}

/// What a criterion compares.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Check {
    /// `value COMPARISON limit`, the limit in the field's unit (converted from `given`); with
    /// `from` (a closed form's path) the value is the field's deviation from that closed form,
    /// `value − closed form` (e.g. a settle point less the damping error a compass's latitude
    /// corrector removes).
    Limit {
        comparison: Comparison,
        limit: f64,
        given_limit: f64,
        given_unit: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        from: Option<String>,
    },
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
        matches!(
            self,
            Comparison::AbsLe | Comparison::AbsLt | Comparison::AbsGe | Comparison::AbsGt
        )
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

impl Programme {
    /// Every run: (test index, member index), in programme order.
    pub fn runs(&self) -> Vec<(usize, usize)> {
        self.tests
            .iter()
            .enumerate()
            .flat_map(|(i, t)| (0..t.members()).map(move |k| (i, k)))
            .collect()
    }
}
