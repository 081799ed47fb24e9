//! What a sweep is: its keys and values over a base scenario, the points of its grid (first key
//! outermost) and each point's scenario.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::tools::sweep::SweepResult;
use crate::tools::sweep::row::Row;
use crate::tools::sweep::stats::statistics;
use serde::{Deserialize, Serialize};

/// One swept key and its values (as TOML literals, e.g. `15`, `"pendulum"`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Param {
    pub key: String,
    pub values: Vec<String>,
}

impl Param {
    /// Numeric values, when every value is a number.
    pub fn numeric(&self) -> Option<Vec<f64>> {
        self.values.iter().map(|v| v.parse::<f64>().ok()).collect()
    }
}

/// What to sweep.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub base_toml: String,
    pub origin: String,
    pub base_sets: Vec<String>,
    pub params: Vec<Param>,
}

impl SweepSpec {
    /// Number of points of the full grid.
    pub fn len(&self) -> usize {
        self.params.iter().map(|p| p.values.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Values of point `index` (first parameter outermost).
    pub fn point(&self, mut index: usize) -> Vec<String> {
        let mut out = vec![String::new(); self.params.len()];
        for (k, p) in self.params.iter().enumerate().rev() {
            out[k] = p.values[index % p.values.len()].clone();
            index /= p.values.len();
        }
        out
    }

    /// The scenario of a point.
    pub fn scenario(&self, values: &[String]) -> Result<Scenario, RigError> {
        let mut sets = self.base_sets.clone();
        sets.extend(self.params.iter().zip(values).map(|(p, v)| format!("{}={v}", p.key)));
        let s = Scenario::from_toml(&self.base_toml, &self.origin, &sets)?;
        let mut s = crate::instruments::checked(s)
            .map_err(|e| crate::config::scenario::with_origin(&self.origin, e))?;
        // The origin is the base scenario's file: a model path in it is relative to it (a
        // built-in model's name is not a path).
        if !s
            .sim
            .model_path
            .as_deref()
            .is_some_and(|m| m.starts_with(crate::config::builtin::PREFIX))
        {
            s.resolve_model_path(std::path::Path::new(&self.origin), &sets);
        }
        Ok(s)
    }

    /// The base scenario, checked.
    pub fn base(&self) -> Result<Scenario, RigError> {
        let s = Scenario::from_toml(&self.base_toml, &self.origin, &self.base_sets)?;
        crate::instruments::checked(s)
            .map_err(|e| crate::config::scenario::with_origin(&self.origin, e))
    }

    /// The base scenario's instrument as it names it (`None`: the default; also when the base
    /// does not load, which [`Self::check`] refuses).
    pub fn instrument(&self) -> Option<String> {
        self.base().ok().and_then(|s| s.instrument)
    }

    /// A result of this sweep holding `rows`.
    pub fn result(&self, scenario: String, rows: Vec<Row>, partial: bool) -> SweepResult {
        SweepResult {
            instrument: self.instrument(),
            scenario,
            base_toml: self.base_toml.clone(),
            base_sets: self.base_sets.clone(),
            params: self.params.clone(),
            total_points: self.len(),
            statistics: statistics(&rows),
            rows,
            partial,
        }
    }

    /// Checks the base scenario and every point's scenario (bad input: exit 2).
    pub fn check(&self) -> Result<Scenario, RigError> {
        if self.params.is_empty() || self.params.len() > 2 {
            return Err(RigError::input(
                "sweep: give one or two --param KEY --values VALUES pairs",
            ));
        }
        let base = self.base()?;
        // Every point, before any is computed: a bad value is bad input (exit 2), not a
        // failed row found hours later; and of the base's instrument (its columns are the
        // sweep's).
        for index in 0..self.len() {
            let point = self.scenario(&self.point(index)).and_then(|s| {
                if s.instrument == base.instrument {
                    Ok(())
                } else {
                    let name = |i: &Option<String>| {
                        i.clone().unwrap_or_else(|| crate::instruments::default().part().name.into())
                    };
                    Err(RigError::input(format!(
                        "instrument = {:?}, not the base scenario's {:?}: a sweep's points are of one instrument",
                        name(&s.instrument),
                        name(&base.instrument)
                    )))
                }
            });
            point.map_err(|e| match e {
                RigError::Input(m) => RigError::input(format!(
                    "sweep point {index} ({}): {m}",
                    self.point(index).join(", ")
                )),
                other => other,
            })?;
        }
        Ok(base)
    }
}
