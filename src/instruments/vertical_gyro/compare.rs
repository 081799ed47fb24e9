//! `rig compare` for the vertical gyro: its three models of one scenario side by side — the
//! closed forms from the resolved inputs (`forms`), the small-angle equations on the same
//! trajectory (`theory::simplified`, no bearings) and the multibody run, the last two measured
//! the same way (`summary::measure`).

use crate::base::error::RigError;
use crate::instrument::summary::field;
use crate::output::table::{DIFF_LEGEND, NA, diff, num, pct};
use serde::Serialize;
use std::collections::BTreeMap;

/// The quantities: (the measured field, its closed form, the table's label), dotted paths into
/// the summary (an array's element by its index).
pub const QUANTITIES: [(&str, &str, &str); 13] = [
    ("erection_time_s", "analytic.erection_time_s", "erection time (s)"),
    ("steady_tilt_deg", "analytic.steady_tilt_deg", "steady tilt (deg)"),
    ("turn.pitch_error_deg.0", "turn.analytic.pitch_error_deg.0", "turn 90°: pitch (deg)"),
    ("turn.roll_error_deg.0", "turn.analytic.roll_error_deg.0", "turn 90°: roll (deg)"),
    ("turn.pitch_error_deg.1", "turn.analytic.pitch_error_deg.1", "turn 180°: pitch (deg)"),
    ("turn.roll_error_deg.1", "turn.analytic.roll_error_deg.1", "turn 180°: roll (deg)"),
    ("turn.pitch_error_deg.2", "turn.analytic.pitch_error_deg.2", "turn 270°: pitch (deg)"),
    ("turn.roll_error_deg.2", "turn.analytic.roll_error_deg.2", "turn 270°: roll (deg)"),
    ("turn.pitch_error_deg.3", "turn.analytic.pitch_error_deg.3", "turn 360°: pitch (deg)"),
    ("turn.roll_error_deg.3", "turn.analytic.roll_error_deg.3", "turn 360°: roll (deg)"),
    (
        "acceleration.pitch_error_deg",
        "acceleration.analytic.pitch_error_deg",
        "acceleration: pitch (deg)",
    ),
    ("rolling.tilt_deg", "rolling.analytic.tilt_deg", "rolling deck: tilt (deg)"),
    ("rolling.pitch_error_deg", "rolling.analytic.pitch_error_deg", "rolling deck: pitch (deg)"),
];

/// One model's numbers, by the measured fields' names (null where the model has none).
pub type Row = BTreeMap<String, Option<f64>>;

/// The row of a summary-shaped value: the measured fields, or (`closed`) their closed forms.
pub fn row_of(v: &serde_json::Value, closed: bool) -> Row {
    QUANTITIES
        .iter()
        .map(|(m, c, _)| (m.to_string(), field(v, if closed { c } else { m })))
        .collect()
}

/// `rig compare`'s result for a vertical-gyro scenario.
#[derive(Debug, Clone, Serialize)]
pub struct VerticalComparison {
    pub scenario: String,
    pub instrument: String,
    pub closed_form: Row,
    pub simplified: Row,
    pub multibody: Row,
    /// Why a closed form is absent, as the summary says.
    pub reasons: Vec<String>,
    pub interrupted: bool,
    pub diverged: bool,
    pub warnings: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub multibody_from: Option<String>,
}

/// Every closed form's reason for being absent, from a summary's JSON.
pub fn reasons(v: &serde_json::Value) -> Vec<String> {
    let mut out = Vec::new();
    let mut text = |x: &serde_json::Value| {
        if let Some(s) = x.as_str() {
            out.push(s.to_string());
        }
    };
    text(&v["analytic"]["erection_time_reason"]);
    text(&v["analytic"]["steady_tilt_reason"]);
    if let Some(r) = v["turn"]["analytic"]["reasons"].as_array() {
        r.iter().for_each(&mut text);
    }
    text(&v["acceleration"]["analytic"]["reason"]);
    text(&v["rolling"]["analytic"]["reason"]);
    out
}

impl VerticalComparison {
    /// The three models of a scenario: its closed forms and the multibody run from the run's
    /// summary JSON, the simplified model's measured fields.
    pub fn new(
        (scenario, instrument): (&str, &str),
        run: &serde_json::Value,
        simplified: &serde_json::Value,
    ) -> Result<VerticalComparison, RigError> {
        let flag = |k: &str| run.get(k).and_then(serde_json::Value::as_bool).unwrap_or(false);
        Ok(VerticalComparison {
            scenario: scenario.into(),
            instrument: instrument.into(),
            closed_form: row_of(run, true),
            simplified: row_of(simplified, false),
            multibody: row_of(run, false),
            reasons: reasons(run),
            interrupted: flag("interrupted"),
            diverged: flag("diverged"),
            warnings: run["warnings"]
                .as_array()
                .map(|w| w.iter().filter_map(|x| x.as_str().map(String::from)).collect())
                .unwrap_or_default(),
            multibody_from: None,
        })
    }

    /// The three-way table: the models' values, simplified and multibody minus the closed
    /// form, and the multibody's relative difference; a quantity no model has is left out.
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
        for (name, _, label) in QUANTITIES {
            let get = |r: &Row| r.get(name).copied().flatten();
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
        for why in &self.reasons {
            out += &format!("{NA} {why}\n");
        }
        out += "closed form: docs/vertical-gyro.md (with the bearings' drag in the turn); \
simplified: the small-angle equations on the same trajectory (no bearings)\n";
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
