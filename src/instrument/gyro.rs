//! The directional gyro as a part (docs/physics.md): its model, loop, summary fields and
//! closed forms. Its sweep columns are the sweep row's own (`tools::sweep::Row`), its closed
//! forms for `rig analytic` and `rig compare` those of `tools::compare`, unchanged.

use crate::config::instrument::Instrument;
use crate::instrument::part::Part;

/// The summary fields a criterion may judge (dotted paths into the run summary).
pub const FIELDS: &[&str] = &[
    "drift_deg_per_h",
    "drift_std_error_deg_per_h",
    "tilt_amplitude_deg",
    "tilt_amplitude_std_error_deg",
    "azimuth_swing_deg",
    "tilt_mean_deg",
    "tilt_mean_std_error_deg",
    "tilt_rate_deg_per_h",
    "gimbal_error_mean_deg",
    "gimbal_error_amplitude_deg",
    "schuler_tilt_amplitude_deg",
    "schuler_tilt_amplitude_std_error_deg",
    "drift_without_compensation_deg_per_h",
    "velocity_error_m_s",
    "velocity_estimate_m_s",
    "true_speed_m_s",
    "deck_tracking_error_rad",
    "deck_tracking_error_m",
    "sim_time_s",
    "turn.drift_deg_per_h",
    "turn.tilt_amplitude_deg",
    "turn.tilt_mean_deg",
    "turn.gimbal_error_mean_deg",
    "turn.gimbal_error_amplitude_deg",
    "turn.heading_change_deg",
    "turn.azimuth_change_deg",
];

/// The closed forms a criterion may compare with (dotted paths into the run summary).
pub const REFERENCES: &[&str] = &[
    "analytic.drift_deg_per_h",
    "analytic.tilt_amplitude_deg",
    "analytic.earth_rate_drift_deg_per_h",
    "analytic.drift_with_sensor_lag_deg_per_h",
    "analytic.tilt_amplitude_with_sensor_lag_deg",
    "analytic.tilt_rate_deg_per_h",
    "analytic.tilt_mean_deg",
    "analytic.velocity_estimate_m_s",
    "analytic.velocity_limit_m_s",
    "analytic.schuler_tilt_amplitude_deg",
    "analytic.gimbal_error_mean_deg",
    "analytic.gimbal_error_amplitude_deg",
    "analytic.gimbals.drift_deg_per_h",
    "analytic.gimbals.tilt_amplitude_deg",
    "analytic.gimbals.tilt_mean_deg",
    "analytic.gimbals.schuler_tilt_amplitude_deg",
    "analytic.gimbals.velocity_estimate_m_s",
    "analytic.gimbals.gimbal_error_mean_deg",
    "analytic.gimbals.gimbal_error_amplitude_deg",
    "turn.analytic.drift_deg_per_h",
    "turn.analytic.tilt_amplitude_deg",
    "turn.analytic.tilt_mean_deg",
    "turn.analytic.gimbal_error_mean_deg",
    "turn.analytic.gimbal_error_amplitude_deg",
];

/// The directional gyro with horizontal correction.
pub const PART: Part = Part {
    instrument: Instrument::DirectionalGyro,
    docs: "docs/physics.md",
    model: "builtin:directional_gyro",
    model_names: &[
        "east",
        "north",
        "up",
        "yaw",
        "pitch",
        "roll",
        "outer",
        "inner",
        "spin",
        "correction_motor",
        "latitude_motor",
    ],
    sensor: "the gimbal angles, and the tilt of H by an ideal level sensor or the pendulum (sensor.kind)",
    laws: "the horizontal correction (correction.mode: positional, integral, integral-positional, relay), latitude compensation, or an outside controller's (rig serve, the FMU)",
    recording: "the gyro's rerun recording (docs/recording.md): deck, gimbals, H, the correction torques, the closed forms beside",
    // The paper's integral loop: what `rig run` runs without arguments.
    reference_scenario: "paper-integral",
    fields: FIELDS,
    references: REFERENCES,
    sweep_columns: &[],
    headline: ("drift_deg_per_h", "analytic.drift_deg_per_h", "drift", "deg/h"),
    refuses: &[],
};
