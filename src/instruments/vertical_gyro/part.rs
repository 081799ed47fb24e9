//! The vertical gyro as a part (docs/vertical-gyro.md): its summary fields, their closed forms,
//! what a sweep tabulates, why the front ends it has no interface for refuse it, and what
//! `rig analytic` and the simplified model give from the resolved inputs alone (the plant built
//! for its H, inertias and bearings, not stepped).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::part::{Headline, Part, SweepColumn, TraceLabels};
use crate::instruments::vertical_gyro::forms::{Forms, Inputs, forms};
use crate::instruments::vertical_gyro::keys::{TABLE, Vertical};
use crate::instruments::vertical_gyro::pipeline::{plant, simplified_samples};
use crate::instruments::vertical_gyro::summary::{Measured, measure, model_summary};
use crate::motion::DeckMotion;

/// Measured fields of a run's summary (docs/vertical-gyro.md#summary): the turn's four errors
/// each after 90°, 180°, 270° and 360° (`.0` … `.3`), and the run's own that every instrument
/// has.
const FIELDS: &[&str] = &[
    "erection_time_s",
    "steady_tilt_deg",
    "steady_pitch_error_deg",
    "steady_roll_error_deg",
    "turn.pitch_error_deg.0",
    "turn.pitch_error_deg.1",
    "turn.pitch_error_deg.2",
    "turn.pitch_error_deg.3",
    "turn.roll_error_deg.0",
    "turn.roll_error_deg.1",
    "turn.roll_error_deg.2",
    "turn.roll_error_deg.3",
    "acceleration.pitch_error_deg",
    "rolling.tilt_deg",
    "rolling.pitch_error_deg",
    "rolling.roll_error_deg",
    "true_speed_m_s",
    "deck_tracking_error_rad",
    "deck_tracking_error_m",
    "sim_time_s",
];

/// Their closed forms.
const REFERENCES: &[&str] = &[
    "analytic.erection_time_s",
    "analytic.steady_tilt_deg",
    "analytic.steady_pitch_error_deg",
    "analytic.steady_roll_error_deg",
    "turn.analytic.pitch_error_deg.0",
    "turn.analytic.pitch_error_deg.1",
    "turn.analytic.pitch_error_deg.2",
    "turn.analytic.pitch_error_deg.3",
    "turn.analytic.roll_error_deg.0",
    "turn.analytic.roll_error_deg.1",
    "turn.analytic.roll_error_deg.2",
    "turn.analytic.roll_error_deg.3",
    "acceleration.analytic.pitch_error_deg",
    "rolling.analytic.tilt_deg",
    "rolling.analytic.pitch_error_deg",
    "rolling.analytic.roll_error_deg",
];

/// `sweep.csv`'s columns: each measured field, its closed form and (`simplified.NAME`) the
/// small-angle equations' value.
pub const SWEEP_COLUMN_NAMES: &[&str] = &[
    "erection_time_s",
    "analytic.erection_time_s",
    "simplified.erection_time_s",
    "steady_tilt_deg",
    "analytic.steady_tilt_deg",
    "simplified.steady_tilt_deg",
    "turn.pitch_error_deg.1",
    "turn.analytic.pitch_error_deg.1",
    "simplified.turn.pitch_error_deg.1",
    "turn.roll_error_deg.0",
    "turn.analytic.roll_error_deg.0",
    "simplified.turn.roll_error_deg.0",
    "turn.pitch_error_deg.3",
    "turn.analytic.pitch_error_deg.3",
    "simplified.turn.pitch_error_deg.3",
    "turn.roll_error_deg.3",
    "turn.analytic.roll_error_deg.3",
    "simplified.turn.roll_error_deg.3",
    "acceleration.pitch_error_deg",
    "acceleration.analytic.pitch_error_deg",
    "simplified.acceleration.pitch_error_deg",
    "rolling.tilt_deg",
    "rolling.analytic.tilt_deg",
    "simplified.rolling.tilt_deg",
    "deck_tracking_error_rad",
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

/// The vertical gyro.
pub const PART: Part = Part {
    name: crate::instruments::vertical_gyro::keys::NAME,
    table: Some(TABLE),
    docs: "docs/vertical-gyro.md",
    model: crate::instruments::vertical_gyro::plant::BUILTIN_MODEL,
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
        "outer_torquer",
        "inner_torquer",
        "spin_motor",
        "drive_east",
        "drive_north",
        "drive_up",
        "drive_yaw",
        "drive_pitch",
        "drive_roll",
    ],
    sensor: "the erection sensor on the rotor's case: the apparent vertical at the gimbal centre in the case's axes, through a level's first-order lag",
    laws: "constant-rate (a relay outside a dead band) or proportional erection, fast erection, the turn-rate and specific-force cut-outs; the rotor's speed servo",
    recording: "the vertical gyro's rerun recording (docs/vertical-gyro.md#recording): indicated against true pitch and roll, the errors beside their closed forms, the spin axis' lean seen from above, the rig in 3-D; attitude, error and lean plots",
    reference_scenario: "vertical-erection-5deg",
    fields: FIELDS,
    references: REFERENCES,
    headline: Headline {
        field: "steady_tilt_deg",
        reference: "analytic.steady_tilt_deg",
        label: "steady tilt",
        unit: "deg",
        stem: "sweep-steady-tilt",
        multibody: "steady_tilt_deg",
        simplified: "simplified.steady_tilt_deg",
        closed_form: "analytic.steady_tilt_deg",
        simplified_label: "small-angle equations",
    },
    runs_columns: &[
        ("erection", "(s)", "erection_time_s"),
        ("erection cf", "(s)", "analytic.erection_time_s"),
        ("steady tilt", "(deg)", "steady_tilt_deg"),
        ("s. tilt cf", "(deg)", "analytic.steady_tilt_deg"),
    ],
    plots: crate::instruments::vertical_gyro::plots::KINDS,
    trace: TraceLabels {
        files: ["pitch-error", "roll-error"],
        titles: ["pitch error", "roll error"],
        y_labels: ["indicated − true pitch (deg)", "indicated − true roll (deg)"],
        of: "the vertical gyro",
        drawn: [
            &[("steady_pitch_error_deg", false), ("acceleration.pitch_error_deg", false)],
            &[("steady_roll_error_deg", false)],
        ],
    },
    sweep_columns: SWEEP_COLUMNS,
    sweep_table: (
        "steady tilt (deg), erection time (s); all columns in sweep.csv",
        &[
            ("multibody", "steady_tilt_deg", 12),
            ("simplified", "simplified.steady_tilt_deg", 12),
            ("closed form", "analytic.steady_tilt_deg", 12),
            ("erection", "erection_time_s", 10),
            ("erection cf", "analytic.erection_time_s", 12),
        ],
    ),
    renamed_columns: &[],
    report_rows: &[
        ("erection law", "/vertical_model/erection"),
        ("H (N·m·s)", "vertical_model.h_n_m_s"),
        ("nutation ω_n (rad/s)", "vertical_model.nutation_rad_s"),
        ("bearing drag", "vertical_model.bearing_drag"),
        ("erection rate (deg/min)", "vertical_model.erection_rate_deg_per_min"),
        ("erection time constant (s)", "vertical_model.erection_time_constant_s"),
    ],
};

/// The closed forms of a scenario, as a run of it gets them in its summary.
pub fn closed_forms(s: &Scenario) -> Result<Forms, RigError> {
    let r = s.resolve();
    let v = Vertical::of(s)?;
    let e = v.erection();
    let p = plant(&r, &e)?;
    let motion = DeckMotion::of(&r);
    Ok(forms(&Inputs { r: &r, v: &v, e, params: &p.params, motion: &motion }))
}

/// `rig analytic`: the closed forms with what they were computed from.
pub fn analytic_report(s: &Scenario) -> Result<serde_json::Value, RigError> {
    let r = s.resolve();
    let v = Vertical::of(s)?;
    let e = v.erection();
    let p = plant(&r, &e)?;
    let motion = DeckMotion::of(&r);
    let f = forms(&Inputs { r: &r, v: &v, e, params: &p.params, motion: &motion });
    Ok(serde_json::json!({
        "scenario": s.name,
        "instrument": PART.name,
        "vertical_model": model_summary(&p.params, &e),
        "analytic": f.analytic,
        "turn": f.turn.map(|t| serde_json::json!({ "analytic": t })),
        "acceleration": f.acceleration.map(|a| serde_json::json!({ "analytic": a })),
        "rolling": f.rolling.map(|x| serde_json::json!({ "analytic": x })),
    }))
}

/// The small-angle equations on the scenario's trajectory, measured as the multibody run is:
/// the fields of a run's summary.
pub fn simplified(s: &Scenario) -> Result<Measured, RigError> {
    let r = s.resolve();
    let v = Vertical::of(s)?;
    let f = closed_forms(s)?;
    Ok(measure(&simplified_samples(&r, &v), &r, &v, &f).0)
}
