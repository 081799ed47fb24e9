//! Three models of one scenario side by side: the paper's closed form, its simplified
//! equations integrated in time, and the full multibody run (`rig compare`, `rig analytic`).

use crate::base::error::RigError;
use crate::base::units::{deg, deg_per_h, rad, schuler_period_s};
use crate::config::scenario::{Mode, Scenario};
use crate::instruments::directional_gyro::pipeline::{self, RunOptions};
use crate::instruments::directional_gyro::theory::analytic::{self, LoopModel, Rolling};
use crate::instruments::directional_gyro::theory::simplified;
use crate::output::table::{DIFF_LEGEND, NA, diff, num, pct};
use serde::Serialize;

/// One number of a model's row, absent when the model has none.
type ModelValue = fn(&ModelRow) -> Option<f64>;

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
    /// The closed form with the pendulum's second-order lag (drift and tilt amplitude), the
    /// reference the multibody run is compared with when the sensor is the pendulum; else
    /// absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_form_with_sensor_lag: Option<ModelRow>,
    /// The multibody run stopped on SIGINT/SIGTERM: its numbers are partial.
    pub interrupted: bool,
    /// The multibody run diverged: its numbers are partial.
    pub diverged: bool,
    /// The multibody run's warnings (quality flags, MuJoCo, live view).
    pub warnings: Vec<String>,
    /// The multibody run's whole summary when it ran here (`None` with `rig compare --run`,
    /// whose summary is the finished run's file); not part of the JSON.
    #[serde(skip)]
    pub multibody_summary: Option<crate::instruments::directional_gyro::summary::Summary>,
    /// Where the multibody run stopped early: (simulated time reached, divergence time and
    /// reason); for the table.
    #[serde(skip)]
    pub stopped: (f64, Option<f64>, Option<String>),
    /// The finished run the multibody column comes from (`rig compare --run`), else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub multibody_from: Option<String>,
}

/// Closed-form values of a scenario (paper's model: ideal sensor).
pub fn closed_form(s: &Scenario) -> ModelRow {
    let r = s.resolve();
    let m = LoopModel::of(&r.correction);
    let parts = Rolling::components(&r.deck, r.span.window_s());
    ModelRow {
        drift_deg_per_h: Some(deg_per_h(analytic::resolved_drift_rad_s(&r, &m))),
        tilt_amplitude_deg: Some(deg(analytic::superposed_tilt_amplitude_rad(&m, &parts))),
        // The peak-to-peak of a sum of oscillations has no closed form; one component only.
        azimuth_swing_deg: match parts.as_slice() {
            [one] => Some(deg(analytic::azimuth_swing_rad(&m, one))),
            _ => None,
        },
        // With the integrator aligned and Schuler-tuned, V̂_N follows the true North speed.
        velocity_estimate_m_s: s
            .correction
            .mode
            .has_integrator()
            .then(|| crate::motion::DeckMotion::of(&r).north_speed_m_s(r.span.duration_s)),
    }
}

/// The simplified ODE's values.
pub fn simplified_row(s: &Scenario) -> ModelRow {
    let out = simplified::run(&s.resolve());
    ModelRow {
        drift_deg_per_h: out.estimates.map(|e| deg_per_h(e.drift_rad_s)),
        tilt_amplitude_deg: out.estimates.map(|e| deg(e.tilt_amplitude_rad)),
        azimuth_swing_deg: out.estimates.map(|e| deg(e.azimuth_swing_rad)),
        velocity_estimate_m_s: out.velocity_estimate_m_s,
    }
}

/// Runs all three models; the multibody run writes nothing.
pub fn compare(s: &Scenario) -> Result<Comparison, RigError> {
    compare_with(s, &RunOptions::default())
}

/// [`compare`] with the multibody run made as `opts` say (e.g. watched by a monitor).
pub fn compare_with(s: &Scenario, opts: &RunOptions) -> Result<Comparison, RigError> {
    let mb = pipeline::run(s, opts)?;
    let ms = &mb.summary;
    let closed = closed_form(s);
    let lagged = ms.analytic.drift_with_sensor_lag_deg_per_h.map(|d| ModelRow {
        drift_deg_per_h: Some(d),
        tilt_amplitude_deg: ms.analytic.tilt_amplitude_with_sensor_lag_deg,
        azimuth_swing_deg: None,
        velocity_estimate_m_s: closed.velocity_estimate_m_s,
    });
    Ok(Comparison {
        scenario: s.name.clone(),
        mode: s.correction.mode.as_str().into(),
        closed_form: closed,
        simplified: simplified_row(s),
        multibody: ModelRow {
            drift_deg_per_h: ms.drift_deg_per_h,
            tilt_amplitude_deg: ms.tilt_amplitude_deg,
            azimuth_swing_deg: ms.azimuth_swing_deg,
            velocity_estimate_m_s: ms.velocity_estimate_m_s,
        },
        closed_form_with_sensor_lag: lagged,
        interrupted: ms.head.interrupted,
        diverged: ms.head.diverged,
        warnings: ms.head.warnings.clone(),
        stopped: (ms.head.sim_time_s, ms.head.diverged_at_s, ms.head.divergence_reason.clone()),
        multibody_summary: Some(mb.summary),
        multibody_from: None,
    })
}

/// The closed form and the simplified equations of `s` beside the multibody numbers of a
/// finished run of it (its summary JSON `run`, which recorded `s` as its scenario): nothing
/// is simulated but the simplified equations.
pub fn compare_finished(s: &Scenario, run: &serde_json::Value) -> Result<Comparison, RigError> {
    let f = |p: &str| run.pointer(p).and_then(serde_json::Value::as_f64);
    let closed = closed_form(s);
    let lagged = f("/analytic/drift_with_sensor_lag_deg_per_h").map(|d| ModelRow {
        drift_deg_per_h: Some(d),
        tilt_amplitude_deg: f("/analytic/tilt_amplitude_with_sensor_lag_deg"),
        azimuth_swing_deg: None,
        velocity_estimate_m_s: closed.velocity_estimate_m_s,
    });
    let flag = |k: &str| run.get(k).and_then(serde_json::Value::as_bool).unwrap_or(false);
    Ok(Comparison {
        scenario: s.name.clone(),
        mode: s.correction.mode.as_str().into(),
        closed_form: closed,
        simplified: simplified_row(s),
        multibody: ModelRow {
            drift_deg_per_h: f("/drift_deg_per_h"),
            tilt_amplitude_deg: f("/tilt_amplitude_deg"),
            azimuth_swing_deg: f("/azimuth_swing_deg"),
            velocity_estimate_m_s: f("/velocity_estimate_m_s"),
        },
        closed_form_with_sensor_lag: lagged,
        interrupted: flag("interrupted"),
        diverged: flag("diverged"),
        warnings: run["warnings"]
            .as_array()
            .map(|w| w.iter().filter_map(|x| x.as_str().map(String::from)).collect())
            .unwrap_or_default(),
        stopped: (
            f("/sim_time_s").unwrap_or(f64::NAN),
            f("/diverged_at_s"),
            run["divergence_reason"].as_str().map(String::from),
        ),
        multibody_summary: None,
        multibody_from: None,
    })
}

impl Comparison {
    /// The three-way table: the models' values, then simplified and multibody minus the
    /// closed form and the multibody's relative difference; marks a partial multibody run.
    /// For a pendulum sensor a `cf, lag` column holds the closed form with the pendulum's lag,
    /// the multibody's reference; the simplified equations (ideal sensor, like the paper's
    /// closed form) are still compared with the ideal closed form.
    pub fn table(&self) -> String {
        let lag = self.closed_form_with_sensor_lag.as_ref();
        let mut out = format!("scenario {} (mode {})\n", self.scenario, self.mode);
        let lag_head = if lag.is_some() { format!(" {:>12}", "cf, lag") } else { String::new() };
        out += &format!(
            "{:<22} {:>12}{lag_head} {:>12} {:>12} {:>12} {:>12} {:>14}\n",
            "quantity",
            "closed form",
            "simplified",
            "multibody",
            "simp − cf",
            "mb − cf",
            "(mb − cf)/|cf|"
        );
        let rows: [(&str, ModelValue); 4] = [
            ("drift (deg/h)", |r| r.drift_deg_per_h),
            ("tilt amplitude (deg)", |r| r.tilt_amplitude_deg),
            ("azimuth swing (deg)", |r| r.azimuth_swing_deg),
            ("velocity (m/s)", |r| r.velocity_estimate_m_s),
        ];
        for (name, get) in rows {
            let (c, s, m) = (get(&self.closed_form), get(&self.simplified), get(&self.multibody));
            // The multibody's reference: lag-corrected where that model gives the quantity.
            let c_mb = lag.and_then(get).or(c);
            if c.is_none() && s.is_none() && m.is_none() {
                continue;
            }
            let lag_cell = if lag.is_some() {
                format!(" {:>12}", num(lag.and_then(get)))
            } else {
                String::new()
            };
            out += &format!(
                "{name:<22} {:>12}{lag_cell} {:>12} {:>12} {:>12} {:>12} {:>14}\n",
                num(c),
                num(s),
                num(m),
                diff(s, c),
                diff(m, c_mb),
                pct(m, c_mb)
            );
        }
        if lag.is_some() {
            out += "reference: mb − cf against cf, lag (the closed form with the pendulum's lag) where it is given; simp − cf against the ideal closed form\n";
        } else {
            out += "reference: closed form, ideal sensor\n";
        }
        out += &format!("{DIFF_LEGEND}; simp − cf likewise; {NA}: not applicable\n");
        for w in &self.warnings {
            out += &format!("warning: {w}\n");
        }
        let (sim_time_s, diverged_at_s, reason) = &self.stopped;
        if self.diverged {
            out += &format!(
                "DIVERGED at t = {} s: {}: the multibody column is partial\n",
                num(*diverged_at_s),
                reason.as_deref().unwrap_or("")
            );
        }
        if self.interrupted {
            out += &format!(
                "INTERRUPTED at t = {} s: the multibody column is partial, not the scenario's numbers\n",
                num(Some(*sim_time_s))
            );
        }
        if let Some(from) = &self.multibody_from {
            out += &format!("multibody: the finished run {from} (not run again)\n");
        }
        out
    }
}

/// `rig analytic`: the closed forms alone.
pub fn analytic_report(s: &Scenario) -> serde_json::Value {
    let r = s.resolve();
    let m = LoopModel::of(&r.correction);
    let row = closed_form(s);
    let e = m.eps_per_s;
    // γ₁ and A belong to eq. (5): one harmonic, positional correction, and H along the pitch
    // axis (heading North or South, θ' = ±θ, φ' = ±φ); at any other heading the tilts across
    // and about H mix pitch and roll and the drift is not −(A/2)·sin(Δ + γ₁) (docs/cli.md).
    let one = Rolling::single(&r.deck).filter(|r| r.freq_rad_s > 0.0);
    let along_pitch = |r: &Rolling| r.heading_rad.sin().abs() < 1e-12;
    let eq5 = one.filter(|r| s.correction.mode == Mode::Positional && along_pitch(r));
    let why_not = if s.correction.mode != Mode::Positional {
        Some("eq. (5) is the positional loop's")
    } else if one.is_none() {
        Some("eq. (5) is one harmonic's; this motion has several components (or none)")
    } else if eq5.is_none() {
        Some("eq. (5) holds heading North or South; at this heading see drift_deg_per_h")
    } else {
        None
    };
    let plant = crate::instruments::directional_gyro::physics::plant::Plant::new(&r.plant).ok();
    serde_json::json!({
        "scenario": s.name,
        "mode": s.correction.mode.as_str(),
        "drift_deg_per_h": row.drift_deg_per_h,
        "tilt_amplitude_deg": row.tilt_amplitude_deg,
        "azimuth_swing_deg": row.azimuth_swing_deg,
        "gamma1_deg": eq5.map(|r| deg(analytic::positional_phase_rad(e, &r))),
        "drift_amplitude_a_deg_per_h": eq5
            .map(|r| deg_per_h(analytic::positional_drift_amplitude_rad_s(e, &r))),
        "eq5_not_applicable": why_not,
        "positional_velocity_tilt_deg": (s.correction.mode == Mode::Positional && e > 0.0).then(|| deg(
            analytic::positional_velocity_tilt_rad(s.vehicle.speed_m_s * rad(s.motion.heading_deg).cos(), e))),
        "earth_rate_drift_deg_per_h": deg_per_h(analytic::course_level_rate_rad_s(&r.vehicle, r.deck.heading_deg)),
        "schuler_period_s": schuler_period_s(),
        "schuler_period_min": schuler_period_s() / 60.0,
        "velocity_estimate_m_s": row.velocity_estimate_m_s,
        // The closed forms of the multibody effects on the simulated instrument (rectification,
        // what the loop makes of it, the gimbal error); absent when the model does not load.
        "multibody_effects": plant.as_ref().map(|p| crate::instruments::directional_gyro::theory::closed_forms::analytic_summary(&r, &p.instrument())),
        // The vehicle's longest turn: its steady-turn closed forms (docs/physics.md#turns).
        "turn": plant.as_ref().and_then(|p| crate::instruments::directional_gyro::theory::closed_forms::turn_closed_form(&r, &p.instrument())).map(|(plan, a)| serde_json::json!({
            "segment": plan.segment,
            "turn_rate_deg_s": s.vehicle.profile[plan.segment].turn_rate_deg_s,
            "speed_m_s": plan.turn.speed_m_s,
            "bank_deg": deg(plan.turn.bank_rad),
            "deflection_deg": deg(plan.turn.deflection_rad()),
            "analytic": a,
        })),
    })
}
