//! `rate-gyro compare`: the three models of one scenario side by side — the closed forms
//! (`theory`), the gimbal's one equation integrated on the same trajectory (`ode`) and the
//! multibody run, the last two measured the same way (`measure`).

use crate::part::QUANTITIES;
use gyro_rig::instrument::summary::field;
use gyro_rig::output::table::{DIFF_LEGEND, NA, diff, num, pct};
use serde::Serialize;
use std::collections::BTreeMap;

/// One model's numbers, by the summary's names (null where it has none).
pub type Row = BTreeMap<String, Option<f64>>;

/// The row of a summary's fields under `prefix` ("" measured, "analytic." closed forms).
pub fn row_of(v: &serde_json::Value, prefix: &str) -> Row {
    QUANTITIES.iter().map(|(n, _)| (n.to_string(), field(v, &format!("{prefix}{n}")))).collect()
}

/// `rate-gyro compare`'s result.
#[derive(Debug, Clone, Serialize)]
pub struct RateGyroComparison {
    pub scenario: String,
    pub instrument: String,
    pub closed_form: Row,
    pub simplified: Row,
    pub multibody: Row,
    /// The multibody run was stopped or diverged: its numbers are partial.
    pub interrupted: bool,
    pub diverged: bool,
    pub warnings: Vec<String>,
    /// The finished run the multibody column comes from (`compare --run`), else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub multibody_from: Option<String>,
}

impl RateGyroComparison {
    /// The table: each quantity in the three models, and the simplified model's and the
    /// multibody run's difference from the closed form.
    pub fn table(&self) -> String {
        let mut s = format!("scenario  {}  (instrument {})\n", self.scenario, self.instrument);
        if let Some(from) = &self.multibody_from {
            s += &format!("multibody from {from}\n");
        }
        s += &format!(
            "{:<28} {:>12} {:>12} {:>12} {:>12} {:>13}\n",
            "quantity", "closed form", "simplified", "multibody", "mb − cf", "(mb − cf)/|cf|"
        );
        for (name, label) in QUANTITIES {
            let (c, o, m) = (self.closed_form[name], self.simplified[name], self.multibody[name]);
            s += &format!(
                "{label:<28} {:>12} {:>12} {:>12} {:>12} {:>13}\n",
                num(c),
                num(o),
                num(m),
                diff(m, c),
                pct(m, c)
            );
        }
        s += &format!(
            "{DIFF_LEGEND}; {NA}: not applicable; settling's closed form is the envelope's bound\n"
        );
        for w in &self.warnings {
            s += &format!("warning: {w}\n");
        }
        if self.diverged || self.interrupted {
            s += "the multibody run ended early: its numbers are partial\n";
        }
        s
    }
}
