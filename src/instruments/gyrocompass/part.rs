//! The gyro-compass as a part (docs/gyrocompass.md): its summary fields, their closed forms,
//! what a sweep tabulates, and the closed forms `rig analytic` gives from the resolved inputs
//! alone (the plant is built for the design as simulated — H, P, D, the inertias and the
//! liquid's drag — but not stepped).

use crate::base::error::RigError;
use crate::base::units::{EARTH_RATE_RAD_S, deg, rad, schuler_period_s};
use crate::config::scenario::Scenario;
use crate::instrument::part::{Headline, Part, SweepColumn, TraceLabels};
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::plant::CompassPlant;
use crate::instruments::gyrocompass::run::{self, SETTLE_WITHIN_DEG};
use crate::instruments::gyrocompass::summary::CompassMeasured;
use crate::instruments::gyrocompass::theory::forms::CompassAnalytic;
use crate::motion::DeckMotion;

/// Measured fields of a compass run's summary (docs/gyrocompass.md#summary), and the run's own
/// that every instrument has.
const FIELDS: &[&str] = &[
    "heading_error_deg",
    "settle_heading_error_deg",
    "period_s",
    "damping_ratio",
    "swing_ratio",
    "settling_time_s",
    "settle_tilt_deg",
    "swing_fit_rms_deg",
    "true_speed_m_s",
    "deck_tracking_error_rad",
    "deck_tracking_error_m",
    "sim_time_s",
];

/// The closed forms of a compass run's summary (docs/gyrocompass.md#closed-forms).
const REFERENCES: &[&str] = &[
    "analytic.heading_error_deg",
    "analytic.rolling_error_deg",
    "analytic.speed_error_deg",
    "analytic.damping_error_deg",
    "analytic.vertical_error_deg",
    "analytic.period_s",
    "analytic.undamped_period_s",
    "analytic.damping_ratio",
    "analytic.swing_ratio",
    "analytic.settling_time_s",
    "analytic.settle_tilt_deg",
];

/// `sweep.csv`'s columns for a compass sweep: each measured field beside its closed form and,
/// `simplified.NAME`, the small-angle equations' (`gyrocompass::ode`).
pub const SWEEP_COLUMN_NAMES: &[&str] = &[
    "heading_error_deg",
    "analytic.heading_error_deg",
    "simplified.heading_error_deg",
    "settle_heading_error_deg",
    "simplified.settle_heading_error_deg",
    "analytic.speed_error_deg",
    "analytic.damping_error_deg",
    "analytic.vertical_error_deg",
    "analytic.rolling_error_deg",
    "period_s",
    "analytic.period_s",
    "simplified.period_s",
    "analytic.undamped_period_s",
    "damping_ratio",
    "analytic.damping_ratio",
    "simplified.damping_ratio",
    "swing_ratio",
    "analytic.swing_ratio",
    "settling_time_s",
    "analytic.settling_time_s",
    "settle_tilt_deg",
    "analytic.settle_tilt_deg",
    "swing_fit_rms_deg",
    "deck_tracking_error_rad",
];

/// A sweep's columns (all always written).
const SWEEP_COLUMNS: &[SweepColumn] = &{
    let mut c = [SweepColumn::always(""); SWEEP_COLUMN_NAMES.len()];
    let mut i = 0;
    while i < c.len() {
        c[i] = SweepColumn::always(SWEEP_COLUMN_NAMES[i]);
        i += 1;
    }
    c
};

/// The marine gyro-compass.
pub const PART: Part = Part {
    name: crate::instruments::gyrocompass::config::NAME,
    table: Some(crate::instruments::gyrocompass::config::TABLE),
    docs: "docs/gyrocompass.md",
    model: crate::instruments::gyrocompass::plant::BUILTIN_MODEL,
    model_names: &[
        "east",
        "north",
        "up",
        "yaw",
        "pitch",
        "roll",
        "sphere",
        "spin",
        "drive_east",
        "drive_north",
        "drive_up",
        "drive_yaw",
        "drive_pitch",
        "drive_roll",
    ],
    sensor: "the sphere's level pick-off (ideal: the spin axis' tilt above the level plane)",
    laws: "the damping torquer −D·θ about the vertical, the rotor's speed servo",
    recording: "the compass's rerun recording (docs/gyrocompass.md#recording): heading error and tilt with their closed-form settle point, the settle spiral, deck attitude, speed, heading, the rig in 3-D; heading-error, tilt and spiral plots",
    // Settling from 10° at 45° N.
    reference_scenario: "gyrocompass-settle-45N",
    fields: FIELDS,
    references: REFERENCES,
    headline: Headline {
        field: "heading_error_deg",
        reference: "analytic.heading_error_deg",
        label: "heading error",
        unit: "deg",
        stem: "sweep-heading-error",
        multibody: "heading_error_deg",
        simplified: "simplified.heading_error_deg",
        closed_form: "analytic.heading_error_deg",
        simplified_label: "small-angle equations",
    },
    runs_columns: &[
        ("heading err.", "(deg)", "heading_error_deg"),
        ("h. err. cf", "(deg)", "analytic.heading_error_deg"),
        ("period", "(s)", "period_s"),
        ("settle tilt", "(deg)", "settle_tilt_deg"),
    ],
    plots: &["tilt", "heading-error", "spiral"],
    trace: TraceLabels {
        files: ["azimuth", "tilt"],
        titles: ["heading error", "tilt"],
        y_labels: ["heading error (deg)", "tilt θ of the spin axis (deg)"],
        of: "the gyro-compass",
        drawn: [
            &[("heading_error_deg", false), ("settle_heading_error_deg", false)],
            &[("settle_tilt_deg", false)],
        ],
    },
    sweep_columns: SWEEP_COLUMNS,
    sweep_table: (
        "heading error (deg), period (s); all columns in sweep.csv",
        &[
            ("multibody", "heading_error_deg", 12),
            ("simplified", "simplified.heading_error_deg", 12),
            ("closed form", "analytic.heading_error_deg", 12),
            ("period", "period_s", 10),
            ("period cf", "analytic.period_s", 10),
        ],
    ),
    renamed_columns: &[],
    report_rows: &[
        ("design", "/compass_model/design"),
        ("H (N·m·s)", "compass_model.h_n_m_s"),
        ("pendulous moment P (N·m)", "compass_model.pendulous_moment_n_m"),
        ("damping torque D (N·m/rad)", "compass_model.damping_torque_n_m_per_rad"),
        ("pendulum length l (m)", "compass_model.pendulum_length_m"),
        ("nutation ω_n (rad/s)", "compass_model.nutation_rad_s"),
        ("pendulum about the spin axis (rad/s)", "compass_model.roll_pendulum_rad_s"),
        ("level filter τ (s)", "compass_model.level_filter_s"),
    ],
};

/// A compass scenario set up for its closed forms: resolved, its plant (not stepped), its
/// trajectory, and the estimation window a run of it samples.
struct Prepared {
    r: crate::config::resolve::Resolved,
    c: Compass,
    plant: CompassPlant,
    motion: DeckMotion,
    window: Option<[f64; 2]>,
}

fn prepare(s: &Scenario) -> Result<Prepared, RigError> {
    let r = s.resolve();
    let c = Compass::of(s)?;
    let plant = CompassPlant::new(&r.plant, &c)?;
    let motion = DeckMotion::new(&r.deck, &r.vehicle, r.span.duration_s);
    let window = run::planned_window(&r, plant.timestep_s);
    Ok(Prepared { r, c, plant, motion, window })
}

/// The closed forms a run of the scenario gets in its summary, bit for bit: the same function
/// (`gyrocompass::run::closed_forms`) on the compass as simulated (its design from the model's H
/// and inertias) at the same estimation window, planned from the sampling.
pub fn closed_forms(s: &Scenario) -> Result<CompassAnalytic, RigError> {
    let p = prepare(s)?;
    Ok(run::closed_forms((&p.r, &p.c), &p.plant.params, &p.motion, p.window))
}

/// `rig analytic` for a compass scenario: the closed forms with what they were computed from.
pub fn analytic_report(s: &Scenario) -> Result<serde_json::Value, RigError> {
    let p = prepare(s)?;
    let forms = run::closed_forms((&p.r, &p.c), &p.plant.params, &p.motion, p.window);
    let t_mid = p.window.map_or(0.0, |[a, b]| 0.5 * (a + b));
    let w = run::level_rates(&p.r, &p.motion, t_mid);
    let d = p.plant.params.design;
    let lat = p.motion.latitude_rad(t_mid).unwrap_or(rad(p.r.vehicle.latitude_deg));
    let mut v = serde_json::json!({
        "scenario": s.name,
        "instrument": PART.name,
        // The classic formula T = 2π·√(H/(P·Ω·cos φ)) at the window's latitude, beside the
        // full equations' undamped period (undamped_period_s).
        "classic_undamped_period_s": 2.0 * std::f64::consts::PI
            * (d.h_n_m_s / (d.pendulous_n_m * EARTH_RATE_RAD_S * lat.cos())).sqrt(),
        "schuler_period_s": schuler_period_s(),
        "settle_within_deg": SETTLE_WITHIN_DEG,
        "estimation_window_s": p.window,
        "at": {
            "t_s": t_mid,
            "latitude_deg": deg(lat),
            "level_rates_rad_s": [w.east_rad_s, w.north_rad_s, w.up_rad_s],
            "specific_force_m_s2": [w.east_specific_force_m_s2, w.north_specific_force_m_s2],
        },
        "design": {
            "h_n_m_s": d.h_n_m_s,
            "pendulous_moment_n_m": d.pendulous_n_m,
            "damping_torque_n_m_per_rad": d.damping_n_m_rad,
            "pendulum_length_m": p.plant.params.pendulum_length_m,
            "tilt_inertia_kg_m2": d.tilt_inertia_kg_m2,
            "azimuth_inertia_kg_m2": d.azimuth_inertia_kg_m2,
            "sphere_damping_n_m_s_rad": d.viscous_n_m_s_rad,
            "nutation_rad_s": p.plant.params.nutation_rad_s,
        },
    });
    // The twin-gyro's rotors and linkage as simulated (absent for one rotor).
    if let Some(l) = run::model_summary(&p.plant.params).linkage {
        v["design"]["linkage"] = serde_json::to_value(l).expect("the linkage serialises");
    }
    let f = serde_json::to_value(&forms).expect("closed forms serialise");
    if let (Some(o), Some(f)) = (v.as_object_mut(), f.as_object()) {
        o.extend(f.iter().map(|(k, x)| (k.clone(), x.clone())));
    }
    Ok(v)
}

/// The compass's small-angle equations integrated on the scenario's trajectory
/// (`gyrocompass::ode`), measured as the multibody run is: the fields of a run's summary.
pub fn simplified(s: &Scenario) -> Result<CompassMeasured, RigError> {
    let r = s.resolve();
    let c = Compass::of(s)?;
    let plant = CompassPlant::new(&r.plant, &c)?;
    let smp = crate::instruments::gyrocompass::ode::run(&r, &c, &plant.params, plant.timestep_s);
    let sea_period_s = DeckMotion::new(&r.deck, &r.vehicle, r.span.duration_s).period_s();
    Ok(run::measure(&smp, (r.span.settle_s, sea_period_s), run::model_summary(&plant.params)).0)
}
