//! One instrument as a part of the rig: a [`Part`] bundles what differs between instruments,
//! so that the tools (sweep, compare, analytic, programmes, bench, serve, fmu) ask the
//! scenario's instrument rather than know each one.

use crate::instruments::gyrocompass::config::Instrument;

/// What an instrument brings (docs/instruments.md).
#[derive(Debug, Clone, Copy)]
pub struct Part {
    pub instrument: Instrument,
    /// Its documentation page.
    pub docs: &'static str,
    /// The built-in model (`sim.model_path` default) and the names a model must have.
    pub model: &'static str,
    pub model_names: &'static [&'static str],
    /// What it reads and the laws that act on it (the loop), in words.
    pub sensor: &'static str,
    pub laws: &'static str,
    /// What its recording holds.
    pub recording: &'static str,
    /// The built-in scenario `rig run --instrument NAME` runs.
    pub reference_scenario: &'static str,
    /// The summary fields a programme's criterion may judge (dotted paths into the summary
    /// JSON), and the closed forms it may compare them with.
    pub fields: &'static [&'static str],
    pub references: &'static [&'static str],
    /// The summary fields a sweep tabulates, one column each in `sweep.csv` (dotted paths);
    /// empty for the directional gyro, whose columns are the sweep row's own
    /// (`tools::sweep::Row`: multibody, simplified and closed form of each quantity).
    pub sweep_columns: &'static [&'static str],
    /// The headline number and its closed form (summary paths), with its label and unit: what
    /// a sweep plots and prints.
    pub headline: (&'static str, &'static str, &'static str, &'static str),
    /// Commands that do not support it, each with the reason.
    pub refuses: &'static [(&'static str, &'static str)],
}

impl Part {
    /// Why `rig COMMAND` does not support this instrument, if it does not.
    pub fn refusal(&self, command: &str) -> Option<&'static str> {
        self.refuses.iter().find(|(c, _)| *c == command).map(|(_, why)| *why)
    }

    /// The closed form a field is compared with when a criterion names none: the same name
    /// under `analytic` (`turn.analytic` for the turn's fields), if the part has it.
    pub fn default_reference(&self, field: &str) -> Option<String> {
        let r = match field.strip_prefix("turn.") {
            Some(f) => format!("turn.analytic.{f}"),
            None if field == "drift_without_compensation_deg_per_h" => {
                "analytic.drift_deg_per_h".into()
            }
            None => format!("analytic.{field}"),
        };
        self.references.contains(&r.as_str()).then_some(r)
    }
}

/// The value at a dotted path of a summary (`turn.drift_deg_per_h`, `analytic.period_s`), if
/// a finite number.
pub fn field(summary: &serde_json::Value, path: &str) -> Option<f64> {
    let pointer = format!("/{}", path.replace('.', "/"));
    summary.pointer(&pointer).and_then(|v| v.as_f64()).filter(|v| v.is_finite())
}
