//! Three models of one scenario side by side: the paper's closed form, its simplified
//! equations integrated in time, and the full multibody run (`rig compare`, `rig analytic`).

use crate::theory::analytic::{self, LoopModel, Rolling};
use crate::base::error::RigError;
use crate::experiment::{self, RunOptions};
use crate::config::scenario::{Mode, Scenario};
use crate::output::report::pct;
use crate::theory::simplified;
use crate::base::units::{deg, deg_per_h, rad, schuler_period_s};
use serde::Serialize;

/// The quantities every model gives.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelRow {
    pub drift_deg_per_h: Option<f64>,
    pub tilt_amplitude_deg: Option<f64>,
    pub azimuth_swing_deg: Option<f64>,
    pub velocity_estimate_m_s: Option<f64>,
}

/// `rig compare`'s result.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub scenario: String,
    pub mode: String,
    pub closed_form: ModelRow,
    pub simplified: ModelRow,
    pub multibody: ModelRow,
    pub multibody_summary: crate::output::report::Summary,
}

/// Closed-form values of a scenario (paper's model: ideal sensor).
pub fn closed_form(s: &Scenario) -> ModelRow {
    let m = LoopModel::from_scenario(s);
    let r = Rolling::from_scenario(s);
    ModelRow {
        drift_deg_per_h: Some(deg_per_h(analytic::scenario_drift_rad_s(s, &m))),
        tilt_amplitude_deg: Some(deg(analytic::tilt_amplitude_rad(&m, &r))),
        azimuth_swing_deg: Some(deg(analytic::azimuth_swing_rad(&m, &r))),
        // With the integrator aligned and Schuler-tuned, V̂_N follows the true North speed.
        velocity_estimate_m_s: s
            .correction
            .mode
            .has_integrator()
            .then(|| crate::motion::DeckMotion::from_scenario(s).north_speed_m_s(s.sim.duration_s)),
    }
}

/// The simplified ODE's values.
pub fn simplified_row(s: &Scenario) -> ModelRow {
    let out = simplified::run(s);
    ModelRow {
        drift_deg_per_h: out.estimates.map(|e| deg_per_h(e.drift_rad_s)),
        tilt_amplitude_deg: out.estimates.map(|e| deg(e.tilt_amplitude_rad)),
        azimuth_swing_deg: out.estimates.map(|e| deg(e.azimuth_swing_rad)),
        velocity_estimate_m_s: out.velocity_estimate_m_s,
    }
}

/// Runs all three models; the multibody run writes nothing.
pub fn compare(s: &Scenario) -> Result<Comparison, RigError> {
    let mb = experiment::run(s, &RunOptions::default())?;
    let ms = &mb.summary;
    Ok(Comparison {
        scenario: s.name.clone(),
        mode: s.correction.mode.as_str().into(),
        closed_form: closed_form(s),
        simplified: simplified_row(s),
        multibody: ModelRow {
            drift_deg_per_h: ms.drift_deg_per_h,
            tilt_amplitude_deg: ms.tilt_amplitude_deg,
            azimuth_swing_deg: ms.azimuth_swing_deg,
            velocity_estimate_m_s: ms.velocity_estimate_m_s,
        },
        multibody_summary: mb.summary,
    })
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.5}")).unwrap_or_else(|| "—".into())
}

impl Comparison {
    /// The three-way table.
    pub fn table(&self) -> String {
        let mut out = format!("scenario {} (mode {})\n", self.scenario, self.mode);
        out += &format!(
            "{:<22} {:>12} {:>12} {:>12} {:>10} {:>10}\n",
            "quantity", "closed form", "simplified", "multibody", "simp/cf", "mb/cf"
        );
        let rows: [(&str, fn(&ModelRow) -> Option<f64>); 4] = [
            ("drift (deg/h)", |r| r.drift_deg_per_h),
            ("tilt amplitude (deg)", |r| r.tilt_amplitude_deg),
            ("azimuth swing (deg)", |r| r.azimuth_swing_deg),
            ("velocity (m/s)", |r| r.velocity_estimate_m_s),
        ];
        for (name, get) in rows {
            let (c, s, m) = (get(&self.closed_form), get(&self.simplified), get(&self.multibody));
            if c.is_none() && s.is_none() && m.is_none() {
                continue;
            }
            out += &format!(
                "{name:<22} {:>12} {:>12} {:>12} {:>10} {:>10}\n",
                cell(c),
                cell(s),
                cell(m),
                pct(s, c),
                pct(m, c)
            );
        }
        out
    }
}

/// `rig analytic`: the closed forms alone.
pub fn analytic_report(s: &Scenario) -> serde_json::Value {
    let m = LoopModel::from_scenario(s);
    let r = Rolling::from_scenario(s);
    let row = closed_form(s);
    let (e, sg) = (m.eps_per_s, r.freq_rad_s);
    let positional = s.correction.mode == Mode::Positional;
    serde_json::json!({
        "scenario": s.name,
        "mode": s.correction.mode.as_str(),
        "drift_deg_per_h": row.drift_deg_per_h,
        "tilt_amplitude_deg": row.tilt_amplitude_deg,
        "azimuth_swing_deg": row.azimuth_swing_deg,
        "gamma1_deg": (positional && sg > 0.0).then(|| deg(analytic::positional_phase_rad(e, &r))),
        "drift_amplitude_a_deg_per_h": (positional && sg > 0.0)
            .then(|| deg_per_h(analytic::positional_drift_amplitude_rad_s(e, &r))),
        "positional_velocity_tilt_deg": (positional && e > 0.0).then(|| deg(
            analytic::positional_velocity_tilt_rad(s.vehicle.speed_m_s * rad(s.motion.heading_deg).cos(), e))),
        "earth_rate_drift_deg_per_h": deg_per_h(analytic::scenario_earth_rate_rad_s(s)),
        "schuler_period_s": schuler_period_s(),
        "schuler_period_min": schuler_period_s() / 60.0,
        "velocity_estimate_m_s": row.velocity_estimate_m_s,
        // The closed forms of the multibody effects on the simulated instrument (rectification,
        // what the loop makes of it, the gimbal error); absent when the model does not load.
        "multibody_effects": crate::physics::plant::Plant::new(s).ok().map(|p| experiment::analytic_summary(s, &p.gyro)),
    })
}
