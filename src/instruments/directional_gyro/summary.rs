//! The directional gyro's run summary (docs/cli.md#summary-json): JSON for machines, a table
//! for people.

use crate::instrument::summary::{Head, InstrumentSummary};
use crate::output::provenance::Provenance;
use crate::output::table::{DIFF_LEGEND, NA, RESOLUTION_LEGEND, num, resolved_row, table_header};
use serde::Serialize;

pub use crate::instruments::directional_gyro::theory::closed_forms::{
    AnalyticSummary, TurnAnalytic,
};
pub use crate::instruments::directional_gyro::theory::gimbal_forms::GimbalForms;

/// Instrument parameters as simulated.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelSummary {
    pub h_n_m_s: f64,
    pub rotor_speed_rad_s: f64,
    pub nutation_rad_s: f64,
    pub nutation_dt: f64,
    pub pendulum_freq_rad_s: f64,
    pub pendulum_damping_ratio: f64,
    pub outer_damping_n_m_s_rad: f64,
    pub inner_damping_n_m_s_rad: f64,
}

/// The directional gyro's summary of one run: the shared head and its own fields. Fields may
/// be added, none removed or renamed: scripts depend on them. Its JSON keeps the order the
/// gyro's summaries have always had, the head's keys among its own ([`Summary::serialize`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// What every instrument's summary says: scenario, times, steps, deck, how it ended,
    /// warnings, provenance (crate::instrument::summary::Head).
    pub head: Head,
    /// The correction law's name (`correction.mode`, or a law of the caller's) and the sensor.
    pub mode: String,
    pub sensor: String,
    pub drift_deg_per_h: Option<f64>,
    /// Standard error of the fitted drift (deg/h): from the fit's residuals, a lower bound
    /// since they are correlated from sample to sample (docs/cli.md#summary-json).
    pub drift_std_error_deg_per_h: Option<f64>,
    pub tilt_amplitude_deg: Option<f64>,
    /// Standard error of `tilt_amplitude_deg` from the fit's residuals (deg), where it is a
    /// fitted amplitude: the resolution the run table prints beside it.
    pub tilt_amplitude_std_error_deg: Option<f64>,
    pub azimuth_swing_deg: Option<f64>,
    pub tilt_mean_deg: Option<f64>,
    /// The resolution of `tilt_mean_deg` (deg): the RMS of β's fit residuals over √n.
    pub tilt_mean_std_error_deg: Option<f64>,
    /// Slope of β over the estimation window (deg/h), rolling harmonics fitted alongside.
    pub tilt_rate_deg_per_h: Option<f64>,
    /// Gimbal (Cardan) error e = outer-gimbal heading minus the heading a level instrument
    /// with the same H shows: mean and half peak-to-peak over the estimation window (deg).
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
    /// Amplitude of β's Schuler-period oscillation (deg), integral modes over ≥ 1 period.
    pub schuler_tilt_amplitude_deg: Option<f64>,
    /// Its standard error from the fit's residuals (deg).
    pub schuler_tilt_amplitude_std_error_deg: Option<f64>,
    /// Drift with the latitude-compensation torque's precession removed (deg/h): what the
    /// instrument would show without compensation. Equal to the drift when it is off.
    pub drift_without_compensation_deg_per_h: Option<f64>,
    /// Velocity estimate minus true North speed at the end (m/s), integral modes.
    pub velocity_error_m_s: Option<f64>,
    pub velocity_estimate_m_s: Option<f64>,
    pub analytic: AnalyticSummary,
    pub model: ModelSummary,
    /// The vehicle's turn, when its profile turns (docs/cli.md#summary-json).
    pub turn: Option<TurnSummary>,
}

/// The summary JSON as the gyro's has always been laid out: its fields with the head's among
/// them.
#[derive(Serialize)]
struct View<'a> {
    scenario: &'a str,
    mode: &'a str,
    sensor: &'a str,
    sim_time_s: f64,
    steps: u64,
    wall_time_s: f64,
    timestep_s: f64,
    drift_deg_per_h: Option<f64>,
    drift_std_error_deg_per_h: Option<f64>,
    tilt_amplitude_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_amplitude_std_error_deg: Option<f64>,
    azimuth_swing_deg: Option<f64>,
    tilt_mean_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_mean_std_error_deg: Option<f64>,
    tilt_rate_deg_per_h: Option<f64>,
    gimbal_error_mean_deg: Option<f64>,
    gimbal_error_amplitude_deg: Option<f64>,
    schuler_tilt_amplitude_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    schuler_tilt_amplitude_std_error_deg: Option<f64>,
    drift_without_compensation_deg_per_h: Option<f64>,
    velocity_error_m_s: Option<f64>,
    velocity_estimate_m_s: Option<f64>,
    true_speed_m_s: f64,
    deck_tracking_error_rad: f64,
    deck_tracking_error_m: f64,
    estimation_window_s: Option<[f64; 2]>,
    analytic: &'a AnalyticSummary,
    model: &'a ModelSummary,
    diverged: bool,
    diverged_at_s: Option<f64>,
    divergence_reason: &'a Option<String>,
    interrupted: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    stopped_by_controller: &'a Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    controller: &'a Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    motion_inputs: &'a Option<serde_json::Value>,
    recording: &'a Option<String>,
    warnings: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    turn: &'a Option<TurnSummary>,
    provenance: &'a Provenance,
}

impl Serialize for Summary {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let h = &self.head;
        View {
            scenario: &h.scenario,
            mode: &self.mode,
            sensor: &self.sensor,
            sim_time_s: h.sim_time_s,
            steps: h.steps,
            wall_time_s: h.wall_time_s,
            timestep_s: h.timestep_s,
            drift_deg_per_h: self.drift_deg_per_h,
            drift_std_error_deg_per_h: self.drift_std_error_deg_per_h,
            tilt_amplitude_deg: self.tilt_amplitude_deg,
            tilt_amplitude_std_error_deg: self.tilt_amplitude_std_error_deg,
            azimuth_swing_deg: self.azimuth_swing_deg,
            tilt_mean_deg: self.tilt_mean_deg,
            tilt_mean_std_error_deg: self.tilt_mean_std_error_deg,
            tilt_rate_deg_per_h: self.tilt_rate_deg_per_h,
            gimbal_error_mean_deg: self.gimbal_error_mean_deg,
            gimbal_error_amplitude_deg: self.gimbal_error_amplitude_deg,
            schuler_tilt_amplitude_deg: self.schuler_tilt_amplitude_deg,
            schuler_tilt_amplitude_std_error_deg: self.schuler_tilt_amplitude_std_error_deg,
            drift_without_compensation_deg_per_h: self.drift_without_compensation_deg_per_h,
            velocity_error_m_s: self.velocity_error_m_s,
            velocity_estimate_m_s: self.velocity_estimate_m_s,
            true_speed_m_s: h.true_speed_m_s,
            deck_tracking_error_rad: h.deck_tracking_error_rad,
            deck_tracking_error_m: h.deck_tracking_error_m,
            estimation_window_s: h.estimation_window_s,
            analytic: &self.analytic,
            model: &self.model,
            diverged: h.diverged,
            diverged_at_s: h.diverged_at_s,
            divergence_reason: &h.divergence_reason,
            interrupted: h.interrupted,
            stopped_by_controller: &h.stopped_by_controller,
            controller: &h.controller,
            motion_inputs: &h.motion_inputs,
            recording: &h.recording,
            warnings: &h.warnings,
            turn: &self.turn,
            provenance: &h.provenance,
        }
        .serialize(ser)
    }
}

impl InstrumentSummary for Summary {
    fn head(&self) -> &Head {
        &self.head
    }
    fn head_mut(&mut self) -> &mut Head {
        &mut self.head
    }
    fn json(&self, pretty: bool) -> String {
        if pretty { serde_json::to_string_pretty(self) } else { serde_json::to_string(self) }
            .expect("summary serialises")
    }
    fn table(&self) -> String {
        Summary::table(self)
    }
    fn clone_summary(&self) -> Box<dyn InstrumentSummary> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// The longest turn of the vehicle profile: multibody fits over its steady part (whole turns
/// after the ramp and five loop time constants) next to the closed forms of the steady turn
/// (docs/physics.md#turns).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TurnSummary {
    /// Index of the segment in `vehicle.profile`.
    pub segment: usize,
    /// The segment from its start to the next one's (or the run's end) (s).
    pub span_s: [f64; 2],
    pub turn_rate_deg_s: f64,
    /// Speed at the middle of the window (m/s).
    pub speed_m_s: f64,
    /// The deck's bank from the turn (deg): atan(V·ψ̇/g) when coordinated, 0 when flat.
    pub bank_deg: f64,
    /// The apparent vertical's lean V·ψ̇/g towards the turn's centre (deg).
    pub deflection_deg: f64,
    /// The fitted window (s); `null` when less than one whole turn is steady.
    pub window_s: Option<[f64; 2]>,
    /// Multibody: α's slope, β's amplitude at the turn's frequency, the gimbal error's mean
    /// and half peak-to-peak, over the window.
    pub drift_deg_per_h: Option<f64>,
    pub tilt_amplitude_deg: Option<f64>,
    /// Multibody: β's mean over the window (the fitted line at the window's middle) (deg).
    pub tilt_mean_deg: Option<f64>,
    pub gimbal_error_mean_deg: Option<f64>,
    pub gimbal_error_amplitude_deg: Option<f64>,
    /// Multibody: the change of the heading ψ and of H's azimuth α over the whole segment,
    /// entry and exit included (deg): α's change is what the turn leaves on the instrument.
    pub heading_change_deg: Option<f64>,
    pub azimuth_change_deg: Option<f64>,
    pub analytic: TurnAnalytic,
}

impl Summary {
    /// The closed-form reference a run is compared with: with the pendulum's lag for a
    /// pendulum-sensor run (the drift and the tilt amplitude), else the ideal-sensor closed form.
    pub fn reference(&self) -> (f64, f64, &'static str) {
        self.analytic.reference()
    }

    /// The human-readable table printed by `rig run`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let (drift_ref, tilt_ref, ref_name) = self.reference();
        // The forms with the gimbals' dynamics where they apply (one harmonic, straight course),
        // else the paper's loop with the free gyro's rectification.
        let g = self.analytic.gimbals.as_ref();
        let with_g =
            |f: fn(&GimbalForms) -> Option<f64>, otherwise: Option<f64>| g.map_or(otherwise, f);
        s += &format!(
            "scenario  {}  (mode {}, sensor {})\n",
            self.head.scenario, self.mode, self.sensor
        );
        s += &self.head.timing_line();
        let row = |name: &str, mb: Option<f64>, res: Option<f64>, cf: Option<f64>| {
            resolved_row(26, name, mb, res, cf)
        };
        s += &table_header(26);
        s += &row(
            "drift (deg/h)",
            self.drift_deg_per_h,
            self.drift_std_error_deg_per_h,
            with_g(|g| Some(g.drift_deg_per_h), Some(drift_ref)),
        );
        s += &row(
            "tilt amplitude (deg)",
            self.tilt_amplitude_deg,
            self.tilt_amplitude_std_error_deg,
            with_g(|g| Some(g.tilt_amplitude_deg), Some(tilt_ref)),
        );
        s += &row("azimuth swing (deg)", self.azimuth_swing_deg, None, None);
        // The free gyro's tilt rate is the closed form of an uncorrected loop; a corrected one
        // holds a mean tilt instead (its closed form null where it does not hold).
        let corrected =
            self.head.provenance.scenario.pointer("/correction/mode").and_then(|m| m.as_str())
                != Some("none");
        let tilt_mean = with_g(|g| g.tilt_mean_deg, self.analytic.tilt_mean_deg);
        let mean_res = self.tilt_mean_std_error_deg;
        match tilt_mean {
            Some(a) => s += &row("tilt mean (deg)", self.tilt_mean_deg, mean_res, Some(a)),
            None if corrected => s += &row("tilt mean (deg)", self.tilt_mean_deg, mean_res, None),
            None => {
                s += &row(
                    "tilt rate (deg/h)",
                    self.tilt_rate_deg_per_h,
                    None,
                    with_g(
                        |g| Some(g.tilt_rate_deg_per_h),
                        Some(self.analytic.tilt_rate_deg_per_h),
                    ),
                )
            }
        }
        if self.schuler_tilt_amplitude_deg.is_some() {
            s += &row(
                "Schuler tilt ampl. (deg)",
                self.schuler_tilt_amplitude_deg,
                self.schuler_tilt_amplitude_std_error_deg,
                with_g(|g| g.schuler_tilt_amplitude_deg, self.analytic.schuler_tilt_amplitude_deg),
            );
        }
        if self.gimbal_error_amplitude_deg.is_some_and(|g| g > 0.0) {
            let finite = |v: f64| Some(v).filter(|v| v.is_finite());
            s += &row(
                "gimbal error mean (deg)",
                self.gimbal_error_mean_deg,
                None,
                with_g(
                    |g| Some(g.gimbal_error_mean_deg),
                    finite(self.analytic.gimbal_error_mean_deg),
                ),
            );
            s += &row(
                "gimbal error ampl. (deg)",
                self.gimbal_error_amplitude_deg,
                None,
                with_g(
                    |g| Some(g.gimbal_error_amplitude_deg),
                    finite(self.analytic.gimbal_error_amplitude_deg),
                ),
            );
        }
        if let Some(v) = self.velocity_estimate_m_s {
            s += &row(
                "velocity V̂_N (m/s)",
                Some(v),
                None,
                with_g(|g| g.velocity_estimate_m_s, self.analytic.velocity_estimate_m_s),
            );
            s += &format!("{:<26} {:>12}\n", "true V_N (m/s)", num(Some(self.head.true_speed_m_s)));
        }
        if let Some(t) = &self.turn {
            s += &format!(
                "turn: vehicle.profile[{}], {} deg/s at {} m/s, bank {}°, fitted {}\n",
                t.segment,
                num(Some(t.turn_rate_deg_s)),
                num(Some(t.speed_m_s)),
                num(Some(t.bank_deg)),
                t.window_s.map_or(format!("{NA} (less than one steady turn)"), |[a, b]| format!(
                    "over {a:.0}–{b:.0} s"
                ))
            );
            let a = &t.analytic;
            s += &row("turn drift (deg/h)", t.drift_deg_per_h, None, a.drift_deg_per_h);
            s += &row("turn tilt ampl. (deg)", t.tilt_amplitude_deg, None, a.tilt_amplitude_deg);
            s += &row(
                "turn tilt mean (deg)",
                t.tilt_mean_deg,
                None,
                a.tilt_mean_deg.filter(|v| v.is_finite()),
            );
            s += &row(
                "turn gimbal err. mean",
                t.gimbal_error_mean_deg,
                None,
                a.gimbal_error_mean_deg,
            );
            s += &row(
                "turn gimbal err. ampl.",
                t.gimbal_error_amplitude_deg,
                None,
                a.gimbal_error_amplitude_deg,
            );
            s += &row("turn: α change (deg)", t.azimuth_change_deg, None, None);
        }
        let reference = match g {
            Some(_) => format!("with the gimbals' dynamics (analytic.gimbals), {ref_name}"),
            None => ref_name.to_string(),
        };
        s += &format!(
            "reference: closed form, {reference}\n{DIFF_LEGEND}; {NA}: not applicable\n{RESOLUTION_LEGEND}\n"
        );
        s += &self.head.footer();
        s
    }
}
