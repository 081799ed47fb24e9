//! `rig compare` for the gyro-compass: its three models of one scenario side by side, as the
//! directional gyro's — the closed forms from the resolved inputs
//! (`theory::forms`, the quartic's slow pair with the inertias and the liquid's drag, the
//! exact speed error and the apparent vertical), the small-angle equations integrated on the
//! same trajectory (`gyrocompass::ode`, the gyroscopic limit) and the multibody run, each measured
//! the same way (the swing fitted, the heading error's window mean).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::options::RunOptions;
use crate::instrument::summary::{InstrumentSummary, field};
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::part::{self, PART};
use crate::instruments::gyrocompass::summary::CompassSummary;
use crate::output::table::{DIFF_LEGEND, NA, diff, num, pct};
use serde::Serialize;
use std::collections::BTreeMap;

/// The quantities each model gives, by the run summary's names, with the table's labels.
const QUANTITIES: [(&str, &str); 7] = [
    ("heading_error_deg", "heading error (deg)"),
    ("settle_heading_error_deg", "settle point (deg)"),
    ("period_s", "period (s)"),
    ("damping_ratio", "damping ratio"),
    ("swing_ratio", "swing ratio"),
    ("settling_time_s", "settling time (s)"),
    ("settle_tilt_deg", "settle tilt (deg)"),
];

/// One model's numbers, by the summary's names (null where the model has none).
pub type CompassRow = BTreeMap<String, Option<f64>>;

/// The row of a summary's fields (`prefix` "" for the measured ones, "analytic." for the
/// closed forms, whose settle point is the heading error's form).
fn row_of(summary: &serde_json::Value, prefix: &str) -> CompassRow {
    QUANTITIES
        .iter()
        .map(|(name, _)| {
            let path = match (*name, prefix) {
                ("settle_heading_error_deg", "analytic.") => "analytic.heading_error_deg".into(),
                _ => format!("{prefix}{name}"),
            };
            (name.to_string(), field(summary, &path))
        })
        .collect()
}

/// `rig compare`'s result for a compass scenario.
#[derive(Debug, Clone, Serialize)]
pub struct CompassComparison {
    pub scenario: String,
    pub instrument: String,
    pub closed_form: CompassRow,
    pub simplified: CompassRow,
    pub multibody: CompassRow,
    /// The multibody run stopped on SIGINT/SIGTERM, or diverged: its numbers are partial.
    pub interrupted: bool,
    pub diverged: bool,
    pub warnings: Vec<String>,
    /// The finished run the multibody column comes from (`rig compare --run`), else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub multibody_from: Option<String>,
    /// The multibody run's summary when it ran here; not part of the JSON.
    #[serde(skip)]
    pub multibody_summary: Option<CompassSummary>,
}

/// The closed forms (as `rig analytic`) and the small-angle equations of `s`.
fn theory(s: &Scenario) -> Result<(CompassRow, CompassRow), RigError> {
    let forms = part::closed_forms(s)?;
    let closed = row_of(&serde_json::json!({ "analytic": forms }), "analytic.");
    let simplified = serde_json::to_value(part::simplified(s)?).expect("fields serialise");
    Ok((closed, row_of(&simplified, "")))
}

/// All three models; the multibody run made as `opts` say (writes nothing by default).
pub fn compare_with(s: &Scenario, opts: &RunOptions) -> Result<CompassComparison, RigError> {
    let (closed_form, simplified) = theory(s)?;
    let run = crate::instruments::gyrocompass::run::run(&s.resolve(), &Compass::of(s)?, opts)?;
    let json: serde_json::Value =
        serde_json::from_str(&run.summary.json(false)).expect("the summary reads back");
    Ok(CompassComparison {
        scenario: s.name.clone(),
        instrument: PART.name.into(),
        closed_form,
        simplified,
        multibody: row_of(&json, ""),
        interrupted: run.summary.head.interrupted,
        diverged: run.summary.head.diverged,
        warnings: run.summary.head.warnings.clone(),
        multibody_from: None,
        multibody_summary: Some(run.summary),
    })
}

/// The closed forms and the small-angle equations of `s` beside the multibody numbers of a
/// finished run of it (its summary JSON `run`): nothing is stepped in MuJoCo.
pub fn compare_finished(
    s: &Scenario,
    run: &serde_json::Value,
) -> Result<CompassComparison, RigError> {
    let (closed_form, simplified) = theory(s)?;
    let flag = |k: &str| run.get(k).and_then(serde_json::Value::as_bool).unwrap_or(false);
    Ok(CompassComparison {
        scenario: s.name.clone(),
        instrument: PART.name.into(),
        closed_form,
        simplified,
        multibody: row_of(run, ""),
        interrupted: flag("interrupted"),
        diverged: flag("diverged"),
        warnings: run["warnings"]
            .as_array()
            .map(|w| w.iter().filter_map(|x| x.as_str().map(String::from)).collect())
            .unwrap_or_default(),
        multibody_from: None,
        multibody_summary: None,
    })
}

impl CompassComparison {
    /// The three-way table, as the gyro's: the models' values, simplified and multibody minus
    /// the closed form, and the multibody's relative difference.
    pub fn table(&self) -> String {
        let mut out = format!("scenario {} (instrument {})\n", self.scenario, self.instrument);
        out += &format!(
            "{:<26} {:>12} {:>12} {:>12} {:>12} {:>12} {:>14}\n",
            "quantity",
            "closed form",
            "simplified",
            "multibody",
            "simp − cf",
            "mb − cf",
            "(mb − cf)/|cf|"
        );
        for (name, label) in QUANTITIES {
            let get = |r: &CompassRow| r.get(name).copied().flatten();
            let (c, s, m) = (get(&self.closed_form), get(&self.simplified), get(&self.multibody));
            if c.is_none() && s.is_none() && m.is_none() {
                continue;
            }
            out += &format!(
                "{label:<26} {:>12} {:>12} {:>12} {:>12} {:>12} {:>14}\n",
                num(c),
                num(s),
                num(m),
                diff(s, c),
                diff(m, c),
                pct(m, c)
            );
        }
        out += "closed form: the quartic's slow pair (inertias, liquid drag), the exact speed error and the apparent vertical; \
simplified: the small-angle equations (gyroscopic limit) on the same trajectory; \
the settle point's closed form is the heading error's\n";
        out += &format!("{DIFF_LEGEND}; simp − cf likewise; {NA}: not applicable\n");
        for w in &self.warnings {
            out += &format!("warning: {w}\n");
        }
        if self.diverged {
            out += "DIVERGED: the multibody column is partial\n";
        }
        if self.interrupted {
            out += "INTERRUPTED: the multibody column is partial, not the scenario's numbers\n";
        }
        if let Some(from) = &self.multibody_from {
            out += &format!("multibody: the finished run {from} (not run again)\n");
        }
        out
    }
}
