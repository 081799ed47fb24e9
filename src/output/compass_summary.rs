//! The gyro-compass's measured fields of a run's summary (flattened into its top level; the
//! closed forms, `theory::compass::CompassAnalytic`, into `analytic`). Absent from a
//! directional gyro's summary.

use serde::Serialize;

/// Measured by the multibody run (docs/gyrocompass.md#summary).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CompassMeasured {
    /// `"gyrocompass"`.
    pub instrument: String,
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
/// latitude: `theory::compass_ballistic::settle_point`), so that the settle point's slow drift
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
