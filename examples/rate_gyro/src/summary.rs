//! The rate gyro's run summary (docs/instruments.md#8-the-summary): the rig's shared head, its
//! measured fields, the gyro as simulated (`rate_gyro_model`) and its closed forms
//! (`analytic`), in the rig's standard layout (`gyro_rig::instrument::summary::standard_json`);
//! and the table `rate-gyro run` prints.

use crate::measure::Measured;
use crate::plant::Params;
use crate::theory::Analytic;
use gyro_rig::instrument::summary::{Head, InstrumentSummary, standard_json};
use gyro_rig::output::table::{DIFF_LEGEND, NA, num, quantity_row, table_header};
use serde::Serialize;

/// A rate-gyro run's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RateGyroSummary {
    /// What every run's summary says.
    pub head: Head,
    /// Measured by the multibody run.
    pub measured: Measured,
    /// The gyro as simulated.
    pub model: Params,
    /// Its closed forms.
    pub analytic: Analytic,
}

/// The gyro's own part of the JSON: measured fields at the top level, the model and the closed
/// forms in their blocks.
#[derive(Serialize)]
struct Body<'a> {
    #[serde(flatten)]
    measured: &'a Measured,
    rate_gyro_model: &'a Params,
    analytic: &'a Analytic,
}

impl InstrumentSummary for RateGyroSummary {
    fn head(&self) -> &Head {
        &self.head
    }
    fn head_mut(&mut self) -> &mut Head {
        &mut self.head
    }
    fn json(&self, pretty: bool) -> String {
        let body = Body {
            measured: &self.measured,
            rate_gyro_model: &self.model,
            analytic: &self.analytic,
        };
        standard_json(&self.head, &body, pretty)
    }
    /// The measured fields beside their closed forms, the head's timing and footer around them.
    fn table(&self) -> String {
        let (m, a) = (&self.measured, &self.analytic);
        let mut s =
            format!("scenario  {}  (instrument {})\n", self.head.scenario, self.head.instrument);
        s += &self.head.timing_line();
        let p = &self.model;
        s += &format!(
            "input rate {} deg/s; H = {} N·m·s, k = {} N·m/rad, c = {} N·m·s/rad, I = {} kg·m²\n",
            num(Some(a.input_rate_deg_s)),
            num(Some(p.h_n_m_s)),
            num(Some(p.stiffness_n_m_rad)),
            num(Some(p.damping_n_m_s_rad)),
            num(Some(p.inertia_kg_m2))
        );
        let row = |name: &str, mb: Option<f64>, cf: Option<f64>| quantity_row(28, name, mb, cf);
        s += &table_header(28);
        s +=
            &row("steady deflection (deg)", m.steady_deflection_deg, Some(a.steady_deflection_deg));
        s += &row("  small-angle H·ω/k (deg)", None, Some(a.steady_deflection_small_angle_deg));
        s += &row(
            "natural frequency (rad/s)",
            m.natural_frequency_rad_s,
            Some(a.natural_frequency_rad_s),
        );
        s += &row("damping ratio", m.damping_ratio, Some(a.damping_ratio));
        s += &row("overshoot", m.overshoot, a.overshoot);
        s += &row("peak time (s)", m.peak_time_s, a.peak_time_s);
        s += &row("settling to 2 % (s)", m.settling_time_s, a.settling_time_s);
        s += &format!(
            "{DIFF_LEGEND}; {NA}: not applicable; settling's closed form is the envelope's bound\n"
        );
        s += &self.head.footer();
        s
    }
    fn clone_summary(&self) -> Box<dyn InstrumentSummary> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
