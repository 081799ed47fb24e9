//! The directional gyro as a part (docs/physics.md): its name, model, loop, summary fields,
//! closed forms, headline, plots and the columns of its sweeps.

use crate::instrument::part::{Headline, Part, SweepColumn, TraceLabels};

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
    name: "directional-gyro",
    // Its keys are the scenario's own sections [correction], [sensor] and [gyro].
    table: None,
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
    headline: Headline {
        field: "drift_deg_per_h",
        reference: "analytic.drift_deg_per_h",
        label: "drift",
        unit: "deg/h",
        stem: "sweep-drift",
        multibody: "drift_deg_per_h",
        simplified: "simplified.drift_deg_per_h",
        closed_form: "analytic.drift_deg_per_h",
        simplified_label: "simplified ODE",
    },
    runs_columns: &[
        ("drift", "(deg/h)", "drift_deg_per_h"),
        ("drift cf", "(deg/h)", "analytic.drift_deg_per_h"),
        ("tilt ampl.", "(deg)", "tilt_amplitude_deg"),
        ("gimbal err.", "(deg)", "gimbal_error_amplitude_deg"),
    ],
    plots: &["azimuth", "tilt"],
    trace: TraceLabels {
        files: ["azimuth", "tilt"],
        titles: ["azimuth", "tilt"],
        y_labels: ["α − α₀ (deg)", "β (deg)"],
        of: "H",
        drawn: [
            &[("drift_deg_per_h", true)],
            &[
                ("tilt_amplitude_deg", false),
                ("tilt_mean_deg", false),
                ("schuler_tilt_amplitude_deg", false),
            ],
        ],
    },
    sweep_columns: SWEEP_COLUMNS,
    sweep_table: (
        "drift (deg/h)",
        &[
            ("multibody", "drift_deg_per_h", 12),
            ("simplified", "simplified.drift_deg_per_h", 12),
            ("closed form", "analytic.drift_deg_per_h", 12),
        ],
    ),
    renamed_columns: RENAMED_COLUMNS,
    report_rows: &[
        ("correction mode", "/mode"),
        ("sensor", "/sensor"),
        ("H (N·m·s)", "model.h_n_m_s"),
        ("rotor speed Ω (rad/s)", "model.rotor_speed_rad_s"),
        ("nutation ω_n (rad/s)", "model.nutation_rad_s"),
        ("ω_n·dt", "model.nutation_dt"),
        ("pendulum ω_p (rad/s)", "model.pendulum_freq_rad_s"),
        ("pendulum ζ", "model.pendulum_damping_ratio"),
        ("outer bearing damping (N·m·s/rad)", "model.outer_damping_n_m_s_rad"),
        ("inner bearing damping (N·m·s/rad)", "model.inner_damping_n_m_s_rad"),
    ],
};

/// The columns of a sweep of the directional gyro: multibody, simplified and closed form of
/// each quantity; the turn's only for a sweep of a turning vehicle.
pub const SWEEP_COLUMNS: &[SweepColumn] = &[
    SweepColumn::always("drift_deg_per_h"),
    SweepColumn::always("simplified.drift_deg_per_h"),
    SweepColumn::always("analytic.drift_deg_per_h"),
    SweepColumn::always("tilt_amplitude_deg"),
    SweepColumn::always("simplified.tilt_amplitude_deg"),
    SweepColumn::always("analytic.tilt_amplitude_deg"),
    SweepColumn::always("azimuth_swing_deg"),
    SweepColumn { name: "turn.drift_deg_per_h", when: Some(TURN) },
    SweepColumn { name: "turn.analytic.drift_deg_per_h", when: Some(TURN) },
    SweepColumn::always("tilt_mean_deg"),
    SweepColumn::always("analytic.tilt_mean_deg"),
    SweepColumn::always("gimbal_error_mean_deg"),
    SweepColumn::always("analytic.gimbal_error_mean_deg"),
    SweepColumn::always("gimbal_error_amplitude_deg"),
    SweepColumn::always("analytic.gimbal_error_amplitude_deg"),
    SweepColumn::always("velocity_estimate_m_s"),
    SweepColumn::always("analytic.velocity_estimate_m_s"),
];

/// The column whose presence says that a sweep's vehicle turns.
const TURN: &str = "turn.analytic.drift_deg_per_h";

/// The sweep columns as they were named before the one naming scheme (`X` multibody,
/// `analytic.X` closed form, `simplified.X` simplified model, each `X` the summary's field):
/// (old, new), read under the old name for one release (docs/results.md#renamed-fields).
pub const RENAMED_COLUMNS: &[(&str, &str)] = &[
    ("drift_multibody_deg_per_h", "drift_deg_per_h"),
    ("drift_simplified_deg_per_h", "simplified.drift_deg_per_h"),
    ("drift_closed_form_deg_per_h", "analytic.drift_deg_per_h"),
    ("tilt_multibody_deg", "tilt_amplitude_deg"),
    ("tilt_simplified_deg", "simplified.tilt_amplitude_deg"),
    ("tilt_closed_form_deg", "analytic.tilt_amplitude_deg"),
    ("azimuth_swing_multibody_deg", "azimuth_swing_deg"),
    ("turn_drift_multibody_deg_per_h", "turn.drift_deg_per_h"),
    ("turn_drift_closed_form_deg_per_h", "turn.analytic.drift_deg_per_h"),
    ("tilt_mean_multibody_deg", "tilt_mean_deg"),
    ("tilt_mean_closed_form_deg", "analytic.tilt_mean_deg"),
    ("gimbal_error_mean_multibody_deg", "gimbal_error_mean_deg"),
    ("gimbal_error_mean_closed_form_deg", "analytic.gimbal_error_mean_deg"),
    ("gimbal_error_amplitude_multibody_deg", "gimbal_error_amplitude_deg"),
    ("gimbal_error_amplitude_closed_form_deg", "analytic.gimbal_error_amplitude_deg"),
    ("velocity_estimate_multibody_m_s", "velocity_estimate_m_s"),
    ("velocity_estimate_closed_form_m_s", "analytic.velocity_estimate_m_s"),
];
