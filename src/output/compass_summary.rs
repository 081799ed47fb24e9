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
    /// The compass as simulated.
    pub compass_model: CompassModel,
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
    /// `"pendulous"` or `"electric"` (`compass.design`), and the electric design's level
    /// filter (s; null for the pendulous one).
    pub design: &'static str,
    pub level_filter_s: Option<f64>,
}
