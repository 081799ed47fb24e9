//! The composition matrix: every closed form the summary prints, on short runs over each motion
//! form (a still deck, single harmonic, several harmonics, an irregular sea, a recorded file) ×
//! the ideal and the pendulum sensor × each imperfection (none, a pendulous rotor, a pendulous
//! housing, a sensor bias, a 20-Hz digital controller) × straight and turning, the
//! Schuler-tuned integral-positional and integral loops on the single harmonic, and the settings
//! that take the loop out of its linear model (a torque limit, a sensor resolution, a slow
//! digital controller) on either side of their bounds. A closed form the run table prints is
//! held against the multibody value — the forms with the gimbals' dynamics (`analytic.gimbals`)
//! where the table takes them; the forms docs/cli.md#which-closed-forms-hold-where-the-composition-matrix
//! says do not hold for a case are checked to be null.

mod common;

use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::directional_gyro::summary::Summary;

/// Motion forms: scenario name and overrides (short runs; the sea with 8 components so that
/// it repeats every 31 s).
const MOTIONS: [(&str, &str, &[&str]); 5] = [
    (
        "still",
        "paper-positional-phase0",
        &["motion.pitch_amplitude_deg=0", "motion.roll_amplitude_deg=0"],
    ),
    ("single", "paper-positional-phase0", &["motion.roll_phase_deg=30"]),
    ("harmonics", "two-harmonic-positional", &[]),
    (
        "spectrum",
        "sea-state-moderate",
        &["motion.spectrum.harmonics=8", "sim.timestep_s=0.0033333333333333335"],
    ),
    ("recorded", "recorded-two-harmonic", &[]),
];

const SENSORS: [&str; 2] = ["ideal", "pendulum"];

const IMPERFECTIONS: [(&str, &[&str]); 5] = [
    ("none", &[]),
    ("rotor offset", &["gyro.rotor_offset_along_spin_m=1e-7"]),
    ("housing offset", &["gyro.housing_offset_along_normal_m=2e-4"]),
    ("sensor bias", &["sensor.bias_deg=0.02"]),
    ("20 Hz controller", &["correction.sample_hz=20"]),
];

/// The loops beside the positional one, on the single harmonic with the ideal sensor: the
/// Schuler-tuned integral-positional and pure integral loops (their velocity read-out and the
/// slow loop's mean tilt).
const LOOPS: [(&str, &[&str]); 2] = [
    ("integral-positional", &["correction.mode=\"integral-positional\""]),
    ("integral", &["correction.mode=\"integral\"", "correction.epsilon_per_s=0"]),
];

/// The straight runs: 60 s, estimated from 20 s. The turning runs: 4 deg/s at 5 m/s from the
/// start (bank 2.0°), one whole turn (90 s) after the ramp and five loop time constants (55 s).
fn legs(turning: bool) -> Vec<&'static str> {
    if turning {
        vec![
            "sim.duration_s=150",
            "sim.settle_s=20",
            "vehicle.speed_m_s=5",
            "vehicle.profile=[{ t_s = 0, turn_rate_deg_s = 4.0 }]",
        ]
    } else {
        vec!["sim.duration_s=60", "sim.settle_s=20"]
    }
}

/// (quantity, multibody, closed form) of every closed-form row the summary's table prints: the
/// forms with the gimbals' dynamics (`analytic.gimbals`) where the table takes them, named
/// "… (gimbals)", else the paper's loop with the rectification.
fn rows(s: &Summary) -> Vec<(&'static str, Option<f64>, Option<f64>)> {
    let (drift_ref, tilt_ref, _) = s.reference();
    let a = &s.analytic;
    let finite = |v: f64| Some(v).filter(|x| x.is_finite());
    let mut v = match &a.gimbals {
        Some(g) => vec![
            ("drift (gimbals)", s.drift_deg_per_h, Some(g.drift_deg_per_h)),
            ("tilt amplitude (gimbals)", s.tilt_amplitude_deg, Some(g.tilt_amplitude_deg)),
            ("tilt mean (gimbals)", s.tilt_mean_deg, g.tilt_mean_deg),
            ("gimbal error mean (gimbals)", s.gimbal_error_mean_deg, Some(g.gimbal_error_mean_deg)),
            (
                "gimbal error amplitude (gimbals)",
                s.gimbal_error_amplitude_deg,
                Some(g.gimbal_error_amplitude_deg),
            ),
            ("velocity (gimbals)", s.velocity_estimate_m_s, g.velocity_estimate_m_s),
        ],
        None => vec![
            ("drift", s.drift_deg_per_h, finite(drift_ref)),
            ("tilt amplitude", s.tilt_amplitude_deg, finite(tilt_ref)),
            ("tilt mean", s.tilt_mean_deg, a.tilt_mean_deg),
            ("gimbal error mean", s.gimbal_error_mean_deg, finite(a.gimbal_error_mean_deg)),
            (
                "gimbal error amplitude",
                s.gimbal_error_amplitude_deg,
                finite(a.gimbal_error_amplitude_deg),
            ),
            ("velocity", s.velocity_estimate_m_s, a.velocity_estimate_m_s),
        ],
    };
    if let Some(t) = &s.turn {
        let ta = &t.analytic;
        v.extend([
            ("turn drift", t.drift_deg_per_h, ta.drift_deg_per_h),
            ("turn tilt amplitude", t.tilt_amplitude_deg, ta.tilt_amplitude_deg),
            ("turn tilt mean", t.tilt_mean_deg, ta.tilt_mean_deg),
            ("turn gimbal error mean", t.gimbal_error_mean_deg, ta.gimbal_error_mean_deg),
            (
                "turn gimbal error amplitude",
                t.gimbal_error_amplitude_deg,
                ta.gimbal_error_amplitude_deg,
            ),
        ]);
    }
    v
}

/// The error of a closed form against the multibody value: relative to the larger of |cf| and
/// the quantity's scale (below it a relative error says nothing: the drift in deg/h, the angles
/// in degrees).
fn error(q: &str, mb: f64, cf: f64) -> f64 {
    let floor = if q.contains("drift") {
        0.05
    } else if q.starts_with("velocity") {
        0.01
    } else {
        2e-3
    };
    (mb - cf).abs() / cf.abs().max(floor)
}

/// The bound of each quantity's error: about 3× the largest measured over the matrix (values in
/// the comments, measured on this machine).
fn bound(q: &str, c: &Case) -> f64 {
    // Just within a bound of the linear loop the loop's own model (the hold's delay at ω·T = 1)
    // sets the error, gimbals or not: the paper's loop's bounds.
    if c.nonlinear == Some(false) {
        return bound_paper(q.trim_end_matches(" (gimbals)"));
    }
    bound_paper(q)
}

/// [`bound`] by quantity.
fn bound_paper(q: &str) -> f64 {
    match q {
        // 0.100 (recorded × pendulum × housing offset): finite-amplitude products of the
        // components and the housing's drift at the loop's mean tilt.
        "drift" => 0.3,
        // 0.048 (harmonics × pendulum × housing offset).
        "tilt amplitude" => 0.15,
        // 0.027 (single × ideal × 1-Hz controller: the hold's delay model at ω·T = 1, its
        // bound); 0.011 elsewhere (single × ideal × rotor offset).
        "tilt mean" => 0.08,
        // 0.022 (single × ideal × 0.5-Hz controller) and 0.011 (single × ideal × 0.5° resolution):
        // the exact Cardan forms with H level against H as the loop holds it.
        "gimbal error mean" => 0.065,
        "gimbal error amplitude" => 0.034,
        // 0.010 (single × ideal × rotor offset × turning): the rolling's drift averaged over the
        // heading against whole turns of a 90-s turn at 2° of bank (the slower harmonics' turns
        // are null, past validity::turn_rolling_residual).
        "turn drift" => 0.03,
        // The level deck's turn forms (still × … × turning): 1.7e-3, 3.3e-3, 1.3e-3, 2.2e-3 —
        // the loop's response at the turn's frequency to leading order in the bank.
        "turn tilt amplitude" => 5.2e-3,
        "turn tilt mean" => 0.01,
        "turn gimbal error mean" => 4e-3,
        "turn gimbal error amplitude" => 6.6e-3,
        // The forms with the gimbals' dynamics, one harmonic on a straight course (measured
        // worst): 1.3e-3 (pendulum × 20 Hz controller: the hold's delay to first order),
        // 1.0e-3 (ideal × 20 Hz), 5.4e-3 (pendulum × 20 Hz: the pendulum's gain for the slow
        // tilt is the paper's), 9.1e-5, 2.3e-3 (housing offset × integral).
        "drift (gimbals)" => 4e-3,
        "tilt amplitude (gimbals)" => 3.2e-3,
        "tilt mean (gimbals)" => 0.016,
        "gimbal error mean (gimbals)" => 3e-4,
        "gimbal error amplitude (gimbals)" => 7e-3,
        // 1.2e-2 (housing offset × integral-positional, V̂ = 0.014 m/s): the integrator's start
        // misses the third-order part of the gimbal centre's acceleration, about θ_m²·w/σ
        // (1e-5 rad·s, 2e-4 m/s in V̂ on these runs, docs/physics.md#the-slow-loop).
        "velocity (gimbals)" | "velocity" => 0.037,
        _ => 0.0,
    }
}

/// The loop outside its linear model, on the single harmonic (straight, ideal sensor): each
/// setting just past its bound (the loop's forms null) and within it (they hold). The paper's
/// case asks for a peak torque of 5.1e-5 N·m and reads 0.58° of swing.
const NONLINEAR: [(&str, &str, bool); 6] = [
    ("torque limit 1e-5 N·m", "correction.max_torque_n_m=1e-5", true),
    ("torque limit 8e-5 N·m", "correction.max_torque_n_m=8e-5", false),
    ("resolution 0.5°", "sensor.resolution_deg=0.5", true),
    ("resolution 0.05°", "sensor.resolution_deg=0.05", false),
    ("controller 0.5 Hz", "correction.sample_hz=0.5", true),
    ("controller 1 Hz", "correction.sample_hz=1", false),
];

/// One case of the matrix: its label, its scenario and what it is.
struct Case {
    label: String,
    scenario: Scenario,
    /// Several components (or a recorded motion), a still deck, a turning vehicle.
    several: bool,
    still: bool,
    turning: bool,
    housing: bool,
    /// Outside the linear loop (`Some(true)`), just within its bound (`Some(false)`).
    nonlinear: Option<bool>,
    /// A resolution coarse against the mean tilt (2% of a step over 5% of it).
    resolution: bool,
}

/// Whether docs/cli.md's matrix says the row `q` is null for `c`.
fn documented_null(c: &Case, q: &str) -> bool {
    if let Some(base) = q.strip_suffix(" (gimbals)") {
        // One harmonic on a straight course, the loop linear (docs/cli.md#summary-json).
        return c.several
            || c.still
            || c.turning
            || c.nonlinear == Some(true)
            || c.resolution
            || documented_null(c, base);
    }
    let loop_row = !q.starts_with("gimbal");
    if c.nonlinear == Some(true) && loop_row && !q.starts_with("turn gimbal") {
        return true;
    }
    if q.starts_with("turn") {
        let level_only = q != "turn drift";
        return (level_only && !c.still) || (q == "turn drift" && c.housing);
    }
    if c.turning {
        return true;
    }
    match q {
        "tilt mean" => c.several || c.resolution,
        "gimbal error mean" | "gimbal error amplitude" => c.several,
        "velocity" => c.several || c.resolution,
        _ => false,
    }
}

#[test]
fn every_printed_closed_form_holds_or_is_null() {
    let mut cases: Vec<Case> = Vec::new();
    for (motion, name, msets) in MOTIONS {
        for sensor in SENSORS {
            for (imp, isets) in IMPERFECTIONS {
                for turning in [false, true] {
                    let sensor_set = format!("sensor.kind={sensor}");
                    let mut sets: Vec<&str> = msets.to_vec();
                    sets.extend(isets);
                    sets.push(&sensor_set);
                    sets.extend(legs(turning));
                    cases.push(Case {
                        label: format!(
                            "{motion} × {sensor} × {imp} × {}",
                            if turning { "turning" } else { "straight" }
                        ),
                        scenario: common::scenario(name, &sets),
                        several: !matches!(motion, "single" | "still"),
                        still: motion == "still",
                        turning,
                        housing: imp == "housing offset",
                        nonlinear: None,
                        resolution: false,
                    });
                }
            }
        }
    }
    for (lp, lsets) in LOOPS {
        for (imp, isets) in IMPERFECTIONS {
            let mut sets = vec!["motion.roll_phase_deg=30"];
            sets.extend(lsets.iter().copied());
            sets.extend(isets.iter().copied());
            sets.extend(legs(false));
            cases.push(Case {
                label: format!("single × ideal × {imp} × {lp} × straight"),
                scenario: common::scenario("paper-positional-phase0", &sets),
                several: false,
                still: false,
                turning: false,
                housing: imp == "housing offset",
                nonlinear: None,
                resolution: false,
            });
        }
    }
    for (what, set, past) in NONLINEAR {
        let mut sets = vec!["motion.roll_phase_deg=30", set];
        sets.extend(legs(false));
        cases.push(Case {
            label: format!("single × ideal × {what} × straight"),
            scenario: common::scenario("paper-positional-phase0", &sets),
            several: false,
            still: false,
            turning: false,
            housing: false,
            nonlinear: Some(past),
            resolution: set.starts_with("sensor.resolution"),
        });
    }
    let scenarios: Vec<Scenario> = cases.iter().map(|c| c.scenario.clone()).collect();
    let outs = common::run_all(&scenarios);
    let mut worst: std::collections::BTreeMap<&str, (f64, String)> = Default::default();
    let mut failures = Vec::new();
    let mut held = std::collections::BTreeSet::new();
    for (c, out) in cases.iter().zip(&outs) {
        let label = &c.label;
        for (q, mb, cf) in rows(&out.summary) {
            let Some(cf) = cf else {
                println!("{label}: {q}: closed form null (multibody {mb:?})");
                continue;
            };
            if documented_null(c, q) {
                failures.push(format!("{label}: {q}: closed form {cf}, documented as null"));
                continue;
            }
            let mb = mb
                .unwrap_or_else(|| panic!("{label}: {q}: a closed form without a multibody value"));
            let e = error(q, mb, cf);
            println!("{label}: {q}: multibody {mb:.6e}, closed form {cf:.6e}, error {e:.3e}");
            held.insert((q.trim_end_matches(" (gimbals)"), c.turning, c.nonlinear));
            let w = worst.entry(q).or_insert((0.0, String::new()));
            if e > w.0 {
                *w = (e, label.clone());
            }
            let b = bound(q, c);
            if e > b {
                failures.push(format!(
                    "{label}: {q}: multibody {mb}, closed form {cf}, error {e:.3e} > {b}"
                ));
            }
        }
    }
    for (q, (e, label)) in &worst {
        println!("worst {q}: {e:.3e} ({label})");
    }
    // The matrix checks what it should: the straight and the turning forms, and the linear
    // loop's within its bounds, were held somewhere (not null everywhere).
    for q in ["drift", "tilt amplitude", "tilt mean", "gimbal error mean"] {
        assert!(held.contains(&(q, false, None)), "{q}: held in no straight case");
        assert!(held.contains(&(q, false, Some(false))), "{q}: held in no case within a bound");
    }
    for q in ["turn drift", "turn tilt amplitude", "turn tilt mean", "turn gimbal error mean"] {
        assert!(held.contains(&(q, true, None)), "{q}: held in no turning case");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The gyro's former discrepancies, each beside the measurement that isolates its mechanism
/// (docs/physics.md#the-gimbals-in-the-loop). Six 300-s positional runs, about 8 s CPU.
///
/// - The positional mean tilt 2.1% beyond the paper's loop's b/ε: the outer bearing's drag by
///   the drift, c_o·ω/H. With the bearing's damping switched off the paper's loop holds it
///   (measured 2.9e-4), with it on the gimbals' form does (1.7e-4) while the paper's loop
///   misses by 2.06%. Bounds 1e-3 of the value: 3× the measured errors is below the mean's
///   resolution, its standard error 1.1e-3 of it (`tilt_mean_std_error_deg`).
/// - The pendulous housing's drift at Δ = 90°, 10% off the leading-order form (which takes its
///   weight with the mean tilt alone): its own torque at σ swings H in azimuth, and that swing
///   drifts H as the inner bearing's does. The housing's part of the drift (the run with it
///   less the run without: the term switched on) against the gimbals' form's: measured 0.16% at
///   d = 1 mm, and 0.17% at a point no form was derived at (d = −2 mm, σ = 0.8 rad/s, 2°/3.5°
///   at Δ = 60°, heading 30°); bounds 5e-3. The leading-order form's 10% is asserted too.
#[test]
fn former_discrepancies_close_with_their_mechanism() {
    let far = [
        "motion.frequency_rad_s=0.8",
        "motion.pitch_amplitude_deg=2",
        "motion.roll_amplitude_deg=3.5",
        "motion.roll_phase_deg=60",
        "motion.heading_deg=30",
    ];
    let with = |base: &[&'static str], more: &[&'static str]| {
        let mut v = base.to_vec();
        v.extend_from_slice(more);
        common::scenario("paper-positional-phase0", &v)
    };
    let scenarios = vec![
        with(&[], &[]),
        with(&[], &["gyro.outer_damping_n_m_s_rad=0"]),
        with(&["motion.roll_phase_deg=90"], &[]),
        with(&["motion.roll_phase_deg=90"], &["gyro.housing_offset_along_normal_m=1e-3"]),
        with(&far, &[]),
        with(&far, &["gyro.housing_offset_along_normal_m=-2e-3"]),
    ];
    let outs: Vec<Summary> = common::run_all(&scenarios).into_iter().map(|o| o.summary).collect();
    let g = |s: &Summary| s.analytic.gimbals.clone().expect("one harmonic, straight: the forms");
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();

    let (on, off) = (&outs[0], &outs[1]);
    let mean = |s: &Summary| s.tilt_mean_deg.unwrap();
    let paper = |s: &Summary| s.analytic.tilt_mean_deg.unwrap();
    println!(
        "positional mean tilt: c_o on {} (paper's loop {}, gimbals {:?}); c_o = 0 {} (paper's loop {})",
        mean(on),
        paper(on),
        g(on).tilt_mean_deg,
        mean(off),
        paper(off)
    );
    assert!(rel(mean(on), paper(on)) > 0.01, "the drag's 2.1% is there: {}", mean(on));
    assert!(rel(mean(on), g(on).tilt_mean_deg.unwrap()) < 1e-3, "gimbals' mean tilt");
    assert!(rel(mean(off), paper(off)) < 1e-3, "without the outer bearing's drag");

    for (what, plain, housing) in
        [("d = 1 mm, Δ = 90°", 2, 3), ("d = −2 mm, σ = 0.8, Δ = 60°, ψ = 30°", 4, 5)]
    {
        let (p, h) = (&outs[plain], &outs[housing]);
        let drift = h.drift_deg_per_h.unwrap() - p.drift_deg_per_h.unwrap();
        let cf = g(h).drift_deg_per_h - g(p).drift_deg_per_h;
        let leading = h.analytic.drift_deg_per_h - p.analytic.drift_deg_per_h;
        println!("housing's drift, {what}: {drift} (gimbals {cf}, leading order {leading}) deg/h");
        assert!(rel(drift, cf) < 5e-3, "{what}: {drift} vs {cf}");
        if plain == 2 {
            assert!(rel(drift, leading) > 0.05, "{what}: the leading order's 10%: {leading}");
        }
    }
}
