//! `rig compare` for the gyro-compass: its three models of one scenario side by side, as the
//! directional gyro's (`tools::compare`) — the closed forms from the resolved inputs
//! (`theory::compass`, the quartic's slow pair with the inertias and the liquid's drag, the
//! exact speed error and the apparent vertical), the small-angle equations integrated on the
//! same trajectory (`compass::ode`, the gyroscopic limit) and the multibody run, each measured
//! the same way (the swing fitted, the heading error's window mean).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::experiment::{self, RunOptions};
use crate::instrument::compass;
use crate::instrument::part::field;
use crate::output::report::{DIFF_LEGEND, NA, Summary, diff, num, pct};
use serde::Serialize;

/// The quantities each model gives, named as in the run summary (docs/gyrocompass.md#summary).
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct CompassRow {
    pub heading_error_deg: Option<f64>,
    pub settle_heading_error_deg: Option<f64>,
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub swing_ratio: Option<f64>,
    pub settling_time_s: Option<f64>,
    pub settle_tilt_deg: Option<f64>,
}

impl CompassRow {
    /// The row of a summary's fields (`prefix` "" for the measured ones, "analytic." for the
    /// closed forms, whose settle point is the heading error's form).
    fn of(summary: &serde_json::Value, prefix: &str) -> CompassRow {
        let f = |name: &str| field(summary, &format!("{prefix}{name}"));
        let settle =
            if prefix.is_empty() { f("settle_heading_error_deg") } else { f("heading_error_deg") };
        CompassRow {
            heading_error_deg: f("heading_error_deg"),
            settle_heading_error_deg: settle,
            period_s: f("period_s"),
            damping_ratio: f("damping_ratio"),
            swing_ratio: f("swing_ratio"),
            settling_time_s: f("settling_time_s"),
            settle_tilt_deg: f("settle_tilt_deg"),
        }
    }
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
    pub multibody_summary: Option<Summary>,
}

/// The closed forms (as `rig analytic`) and the small-angle equations of `s`.
fn theory(s: &Scenario) -> Result<(CompassRow, CompassRow), RigError> {
    let forms = compass::closed_forms(s)?;
    let closed = CompassRow::of(&serde_json::json!({ "analytic": forms }), "analytic.");
    let m = compass::simplified(s)?;
    let simplified = CompassRow {
        heading_error_deg: m.heading_error_deg,
        settle_heading_error_deg: m.settle_heading_error_deg,
        period_s: m.period_s,
        damping_ratio: m.damping_ratio,
        swing_ratio: m.swing_ratio,
        settling_time_s: m.settling_time_s,
        settle_tilt_deg: m.settle_tilt_deg,
    };
    Ok((closed, simplified))
}

/// All three models; the multibody run made as `opts` say (writes nothing by default).
pub fn compare_with(s: &Scenario, opts: &RunOptions) -> Result<CompassComparison, RigError> {
    let (closed_form, simplified) = theory(s)?;
    let run = experiment::run(s, opts)?;
    let json = serde_json::to_value(&run.summary).expect("summary serialises");
    Ok(CompassComparison {
        scenario: s.name.clone(),
        instrument: s.instrument.as_str().into(),
        closed_form,
        simplified,
        multibody: CompassRow::of(&json, ""),
        interrupted: run.summary.interrupted,
        diverged: run.summary.diverged,
        warnings: run.summary.warnings.clone(),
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
        instrument: s.instrument.as_str().into(),
        closed_form,
        simplified,
        multibody: CompassRow::of(run, ""),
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
        type Get = fn(&CompassRow) -> Option<f64>;
        let rows: [(&str, Get); 7] = [
            ("heading error (deg)", |r| r.heading_error_deg),
            ("settle point (deg)", |r| r.settle_heading_error_deg),
            ("period (s)", |r| r.period_s),
            ("damping ratio", |r| r.damping_ratio),
            ("swing ratio", |r| r.swing_ratio),
            ("settling time (s)", |r| r.settling_time_s),
            ("settle tilt (deg)", |r| r.settle_tilt_deg),
        ];
        for (name, get) in rows {
            let (c, s, m) = (get(&self.closed_form), get(&self.simplified), get(&self.multibody));
            if c.is_none() && s.is_none() && m.is_none() {
                continue;
            }
            out += &format!(
                "{name:<26} {:>12} {:>12} {:>12} {:>12} {:>12} {:>14}\n",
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
