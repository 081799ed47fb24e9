//! The gyro-compass's run summary (docs/gyrocompass.md#summary): the shared head, its measured
//! fields and its closed forms (`analytic`), in the rig's standard layout
//! (crate::instrument::summary::standard_json); a table for people.

use crate::instrument::summary::{Head, InstrumentSummary, standard_json};
use crate::instruments::gyrocompass::theory::forms::CompassAnalytic;
use crate::instruments::gyrocompass::theory::manoeuvre::ManoeuvreForms;
use crate::output::table::{DIFF_LEGEND, NA, at_resolution, quantity_row, table_header};
use serde::Serialize;

/// A gyro-compass run's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct CompassSummary {
    pub head: Head,
    /// Measured by the multibody run.
    pub measured: CompassMeasured,
    /// The closed forms at the middle of the estimation window (docs/gyrocompass.md#closed-forms).
    pub analytic: CompassAnalytic,
}

/// The compass's own part of the JSON: its measured fields at the top level, its closed forms
/// under `analytic`.
#[derive(Serialize)]
struct Body<'a> {
    #[serde(flatten)]
    measured: &'a CompassMeasured,
    analytic: &'a CompassAnalytic,
}

impl CompassSummary {
    /// The table `rig run` prints: its measured fields next to their closed forms.
    pub fn table(&self) -> String {
        let (c, a) = (&self.measured, &self.analytic);
        let mut s =
            format!("scenario  {}  (instrument {})\n", self.head.scenario, self.head.instrument);
        s += &self.head.timing_line();
        let row = |name: &str, mb: Option<f64>, cf: Option<f64>| quantity_row(28, name, mb, cf);
        s += &table_header(28);
        s += &row("heading error (deg)", c.heading_error_deg, Some(a.heading_error_deg));
        s +=
            &row("settle point error (deg)", c.settle_heading_error_deg, Some(a.heading_error_deg));
        // The heading error's parts: rounding beside their sum's largest term is 0 (a still
        // deck's apparent-vertical error is zero by construction).
        let parts = [a.speed_error_deg, a.damping_error_deg, a.vertical_error_deg];
        let scale = parts.iter().chain(a.rolling_error_deg.iter()).fold(0.0, |m, x| x.abs().max(m));
        let part = |v: f64| Some(at_resolution(v, scale));
        s += &row("  speed error (deg)", None, part(a.speed_error_deg));
        s += &row("  damping error (deg)", None, part(a.damping_error_deg));
        s += &row("  app. vertical error (deg)", None, part(a.vertical_error_deg));
        s += &row("  rolling error (deg)", None, a.rolling_error_deg.and_then(part));
        s += &row("period (s)", c.period_s, Some(a.period_s));
        s += &row("undamped period (s)", None, Some(a.undamped_period_s));
        s += &row("damping ratio", c.damping_ratio, Some(a.damping_ratio));
        s += &row("swing ratio", c.swing_ratio, Some(a.swing_ratio));
        let settle = format!("settling to {}° (s)", c.settle_within_deg);
        s += &row(&settle, c.settling_time_s, a.settling_time_s);
        s += &row("settle tilt (deg)", c.settle_tilt_deg, Some(a.settle_tilt_deg));
        if let Some(l) = &a.linkage {
            let m = c.linkage.as_ref();
            s += &row(
                "scissor at rest (deg)",
                m.and_then(|m| m.scissor_deg),
                Some(l.rest_scissor_deg),
            );
            s += &row("linkage period (s)", m.and_then(|m| m.period_s), l.period_s);
            s += &row("linkage damping ratio", m.and_then(|m| m.damping_ratio), l.damping_ratio);
        }
        s += &manoeuvre_rows(c.manoeuvre.as_ref(), a.manoeuvre.as_ref());
        s += &format!("{DIFF_LEGEND}; {NA}: not applicable\n");
        s += &self.head.footer();
        s
    }
}

impl InstrumentSummary for CompassSummary {
    fn head(&self) -> &Head {
        &self.head
    }
    fn head_mut(&mut self) -> &mut Head {
        &mut self.head
    }
    fn json(&self, pretty: bool) -> String {
        standard_json(
            &self.head,
            &Body { measured: &self.measured, analytic: &self.analytic },
            pretty,
        )
    }
    fn table(&self) -> String {
        CompassSummary::table(self)
    }
    fn clone_summary(&self) -> Box<dyn InstrumentSummary> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Measured by the multibody run (docs/gyrocompass.md#summary).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CompassMeasured {
    /// Indication minus true heading, mean over the estimation window (deg).
    pub heading_error_deg: Option<f64>,
    /// The settle point of the swing fitted to the whole run, as indication minus true
    /// heading (deg).
    pub settle_heading_error_deg: Option<f64>,
    /// The fitted swing's period (s), damping ratio and the ratio of one swing's extreme to
    /// the one before (half a period earlier, on the other side).
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub swing_ratio: Option<f64>,
    /// Last time the azimuth was more than `settle_within_deg` off the fitted settle point (s);
    /// null when it was still off at the end.
    pub settling_time_s: Option<f64>,
    pub settle_within_deg: f64,
    /// Mean tilt of the spin axis over the estimation window (deg, North end up).
    pub settle_tilt_deg: Option<f64>,
    /// RMS of the fit's residual (deg).
    pub swing_fit_rms_deg: Option<f64>,
    /// The twin-gyro design's linkage; absent for one rotor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linkage: Option<LinkageMeasured>,
    /// The compass as simulated.
    pub compass_model: CompassModel,
    /// After the run's manoeuvre (a speed or course change); null without one.
    pub manoeuvre: Option<ManoeuvreMeasured>,
}

/// Measured around the run's manoeuvre (docs/gyrocompass.md#after-a-manoeuvre), in heading
/// error (indication minus true heading, deg). The offset from the settle point is the heading
/// error less the settle point where the ship is at that sample (its speed, course and
/// latitude: `theory::ballistic::settle_point`), so that the settle point's slow drift
/// along the track is not counted as swing.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ManoeuvreMeasured {
    /// The manoeuvre: from the first profile segment that accelerates or turns to the end of
    /// the last (its turn-rate ramp included) (s).
    pub start_s: f64,
    pub end_s: f64,
    /// The heading error's change from the last sample before the start to the first after
    /// the end.
    pub deflection_deg: Option<f64>,
    /// The offset from the settle point at the first sample after the end.
    pub residual_deg: Option<f64>,
    /// The largest offset (signed) from the end on.
    pub max_departure_deg: Option<f64>,
    /// The swing fitted to the offset from the end on (`estimate::swing`): its envelope at the
    /// end, its first extreme (offset, time after the end), period (s), damping ratio; the
    /// settle point found (the track's at the end plus the fit's constant). Null when there
    /// is no swing to fit (less than one swing).
    pub swing_amplitude_deg: Option<f64>,
    pub first_extreme_deg: Option<f64>,
    pub first_extreme_after_s: Option<f64>,
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub settle_heading_error_deg: Option<f64>,
}

/// The design as simulated (docs/gyrocompass.md#the-design).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CompassModel {
    pub h_n_m_s: f64,
    pub pendulous_moment_n_m: f64,
    pub damping_torque_n_m_per_rad: f64,
    pub pendulum_length_m: f64,
    pub nutation_rad_s: f64,
    pub roll_pendulum_rad_s: f64,
    /// `"pendulous"`, `"electric"` or `"twin-gyro"` (`compass.design`), and the electric
    /// design's level filter (s; null for the others).
    pub design: &'static str,
    pub level_filter_s: Option<f64>,
    /// The twin-gyro design's rotors and linkage; absent for one rotor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linkage: Option<LinkageModel>,
}

/// The twin-gyro's linkage as measured (docs/gyrocompass.md#the-twin-gyro-compass).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct LinkageMeasured {
    /// The scissor angle (each rotor's turn towards the sphere's North axis), its mean over the
    /// estimation window (deg).
    pub scissor_deg: Option<f64>,
    /// The frames' common turn (link_east + link_west)/2, its largest over the run (deg): how
    /// far the soft equality constraint lets the linkage give.
    pub common_max_deg: f64,
    /// The linkage's own mode fitted to the scissor angle over the run (`estimate::swing`): its
    /// period (s) and damping ratio; null unless `compass.initial_scissor_deg` released it.
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
}

/// The twin-gyro's rotors and linkage as simulated (docs/gyrocompass.md#the-twin-gyro-compass).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct LinkageModel {
    /// Each rotor's H (N·m·s) and the half angle α between the spin axes (deg).
    pub rotor_h_n_m_s: f64,
    pub half_angle_deg: f64,
    /// The two frames' inertia about their hinges, 2·J_f (kg·m²).
    pub scissor_inertia_kg_m2: f64,
    /// The spring's stiffness K (N·m/rad) and its dashpot b (N·m·s/rad), on the scissor angle.
    pub stiffness_n_m_rad: f64,
    pub damping_n_m_s_rad: f64,
}

/// A compass run's rows for its manoeuvre (docs/gyrocompass.md#after-a-manoeuvre): none
/// without one.
fn manoeuvre_rows(m: Option<&ManoeuvreMeasured>, a: Option<&ManoeuvreForms>) -> String {
    let Some(m) = m else { return String::new() };
    let row = |name: &str, mb: Option<f64>, cf: Option<f64>| quantity_row(28, name, mb, cf);
    let f = |g: fn(&ManoeuvreForms) -> f64| a.map(g);
    let mut s = format!("manoeuvre {} – {} s\n", m.start_s, m.end_s);
    s += &row("  deflection (deg)", m.deflection_deg, f(|a| a.deflection_deg));
    s += &row("    short form (deg)", None, f(|a| a.ballistic_deflection_deg));
    s += &row("  settle point move (deg)", None, f(|a| a.settle_change_deg));
    s += &row("  offset at the end (deg)", m.residual_deg, f(|a| a.residual_deg));
    s += &row("  largest offset after (deg)", m.max_departure_deg, f(|a| a.max_departure_deg));
    s += &row("  swing envelope (deg)", m.swing_amplitude_deg, f(|a| a.swing_amplitude_deg));
    s += &row("  first extreme (deg)", m.first_extreme_deg, f(|a| a.first_extreme_deg));
    s += &row("  first extreme after (s)", m.first_extreme_after_s, f(|a| a.first_extreme_after_s));
    s
}
