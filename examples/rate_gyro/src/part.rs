//! The rate gyro as a part: its names, words and columns (`gyro_rig::instrument::Part`), which
//! the rig's tools lay out without knowing the instrument.

use gyro_rig::instrument::part::{Headline, Part, SweepColumn, TraceLabels};

/// The measured fields a programme may judge (docs/instruments.md#8-the-summary), and the run's
/// own that every instrument has.
pub const FIELDS: &[&str] = &[
    "steady_deflection_deg",
    "overshoot",
    "peak_time_s",
    "settling_time_s",
    "natural_frequency_rad_s",
    "damping_ratio",
    "true_speed_m_s",
    "deck_tracking_error_rad",
    "deck_tracking_error_m",
    "sim_time_s",
];

/// The closed forms (docs/instruments.md#5-the-closed-forms).
pub const REFERENCES: &[&str] = &[
    "analytic.input_rate_deg_s",
    "analytic.fore_aft_rate_deg_s",
    "analytic.steady_deflection_deg",
    "analytic.steady_deflection_small_angle_deg",
    "analytic.natural_frequency_rad_s",
    "analytic.damping_ratio",
    "analytic.overshoot",
    "analytic.peak_time_s",
    "analytic.settling_time_s",
];

/// The quantities each of the three models gives (`rate-gyro compare`, a sweep's columns),
/// with the table's labels.
pub const QUANTITIES: [(&str, &str); 6] = [
    ("steady_deflection_deg", "steady deflection (deg)"),
    ("overshoot", "overshoot"),
    ("peak_time_s", "peak time (s)"),
    ("natural_frequency_rad_s", "natural frequency (rad/s)"),
    ("damping_ratio", "damping ratio"),
    ("settling_time_s", "settling to 2 % (s)"),
];

/// `sweep.csv`'s columns: each quantity measured, by the simplified model and in closed form.
pub const SWEEP_COLUMN_NAMES: &[&str] = &[
    "steady_deflection_deg",
    "simplified.steady_deflection_deg",
    "analytic.steady_deflection_deg",
    "analytic.steady_deflection_small_angle_deg",
    "overshoot",
    "simplified.overshoot",
    "analytic.overshoot",
    "peak_time_s",
    "simplified.peak_time_s",
    "analytic.peak_time_s",
    "natural_frequency_rad_s",
    "simplified.natural_frequency_rad_s",
    "analytic.natural_frequency_rad_s",
    "damping_ratio",
    "simplified.damping_ratio",
    "analytic.damping_ratio",
    "settling_time_s",
    "analytic.settling_time_s",
    "analytic.input_rate_deg_s",
];

const SWEEP_COLUMNS: &[SweepColumn] = &{
    let mut c = [SweepColumn::always(""); SWEEP_COLUMN_NAMES.len()];
    let mut i = 0;
    while i < c.len() {
        c[i] = SweepColumn::always(SWEEP_COLUMN_NAMES[i]);
        i += 1;
    }
    c
};

/// Why the rate gyro takes no law from outside.
pub const NO_CONTROLLER: &str = "the rate gyro is an open-loop instrument: its gimbal is held by a spring and a damper, with no torquer for a law to drive";

/// Why `rig bench` refuses it.
pub const NO_BENCH: &str =
    "the rate gyro has no bench of its own (its runs are a few simulated seconds)";

/// The turn indicator's rate gyro.
pub const PART: Part = Part {
    name: crate::config::NAME,
    table: Some(crate::config::TABLE),
    docs: "docs/instruments.md",
    model: crate::plant::BUILTIN_MODEL,
    model_names: &[
        "east",
        "north",
        "up",
        "yaw",
        "pitch",
        "roll",
        "drive_east",
        "drive_north",
        "drive_up",
        "drive_yaw",
        "drive_pitch",
        "drive_roll",
        "instrument",
        "gimbal",
        "rotor",
        "spin",
        "rotor_speed_rad_s",
    ],
    sensor: "the gimbal's deflection θ (the indicator's needle)",
    laws: "none: a spring k and a damper c on the gimbal axis",
    recording: "the gimbal's deflection with its closed-form steady value, and the input rate (examples/rate_gyro/src/record.rs); the deflection plot",
    reference_scenario: "rate-gyro-turn",
    fields: FIELDS,
    references: REFERENCES,
    headline: Headline {
        field: "steady_deflection_deg",
        reference: "analytic.steady_deflection_deg",
        label: "steady deflection",
        unit: "deg",
        stem: "sweep-deflection",
        multibody: "steady_deflection_deg",
        simplified: "simplified.steady_deflection_deg",
        closed_form: "analytic.steady_deflection_deg",
        simplified_label: "one-DOF equation",
    },
    runs_columns: &[
        ("deflection", "(deg)", "steady_deflection_deg"),
        ("defl. cf", "(deg)", "analytic.steady_deflection_deg"),
        ("overshoot", "", "overshoot"),
        ("ω_n", "(rad/s)", "natural_frequency_rad_s"),
    ],
    plots: &["deflection"],
    trace: TraceLabels {
        files: ["deflection", "rate"],
        titles: ["gimbal deflection", "input rate"],
        y_labels: ["deflection θ (deg)", "input rate (deg/s)"],
        of: "the rate gyro",
        drawn: [&[("steady_deflection_deg", false)], &[]],
    },
    sweep_columns: SWEEP_COLUMNS,
    sweep_table: (
        "steady deflection (deg), overshoot; all columns in sweep.csv",
        &[
            ("multibody", "steady_deflection_deg", 12),
            ("simplified", "simplified.steady_deflection_deg", 12),
            ("closed form", "analytic.steady_deflection_deg", 12),
            ("overshoot", "overshoot", 10),
            ("ov. cf", "analytic.overshoot", 10),
        ],
    ),
    renamed_columns: &[],
    report_rows: &[
        ("H (N·m·s)", "rate_gyro_model.h_n_m_s"),
        ("spring k (N·m/rad)", "rate_gyro_model.stiffness_n_m_rad"),
        ("damper c (N·m·s/rad)", "rate_gyro_model.damping_n_m_s_rad"),
        ("inertia about the gimbal axis I (kg·m²)", "rate_gyro_model.inertia_kg_m2"),
    ],
};
