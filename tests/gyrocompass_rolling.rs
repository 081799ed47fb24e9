//! The gyro-compass's intercardinal rolling error (theory::rolling,
//! docs/gyrocompass.md#the-intercardinal-rolling-error) against the multibody model: the
//! heading sweep on the standard's rolling deck, another deck (roll and pitch out of phase at
//! another period) on a cardinal heading, and the electric design that removes the error.
//!
//! Every run is the Schuler-tuned compass of `gyrocompass-rolling-intercardinal`, undamped
//! (its settle point is then the rolling error alone), started at the closed-form settle point
//! and run for one closed-form swing period (about the rolling settle point, the rolling
//! torque's stiffness included): the residual swing about the true settle point,
//! x₀·cos ωt + (ẋ₀/ω)·sin ωt, averages out over a whole period, so the run's mean heading
//! error is the multibody's settle point. The damped swings run two
//! periods (10 800 s) and are fitted. Cost on the 2-core VM (~11 µs a 5-ms step): six runs
//! of ~5 060 s and two of 10 800 s, 10.4 M steps, ~115 s of CPU in all.

mod common;

use common::{rel, scenario};
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::gyrocompass::summary::CompassSummary as Summary;
use gyro_rig::instruments::gyrocompass::theory::forms::CompassAnalytic;

const SCENARIO: &str = "gyrocompass-rolling-intercardinal";

/// The undamped compass on the scenario's deck, with `sets` after.
fn sets(extra: &[String]) -> Vec<String> {
    let mut v = vec!["compass.damping_ratio=0".to_string(), "sim.settle_s=0".into()];
    v.extend(extra.iter().cloned());
    v
}

fn load(extra: &[String]) -> Scenario {
    let all = sets(extra);
    let all: Vec<&str> = all.iter().map(|s| s.as_str()).collect();
    scenario(SCENARIO, &all)
}

fn analytic(s: &Summary) -> &CompassAnalytic {
    &s.analytic
}

/// The run of `extra` started at its closed-form settle point (a 1-s run gives it) for one
/// closed-form period, sampled every 2 s.
fn from_settle_point(extra: &[&str]) -> Scenario {
    let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    let mut probe = extra.clone();
    probe.push("sim.duration_s=1".into());
    let forms = analytic(&common::compass(&load(&probe)).summary).clone();
    let mut full = extra;
    full.extend([
        format!("sim.duration_s={}", forms.period_s),
        "sim.record_hz=0.5".into(),
        format!("compass.initial_azimuth_deg={}", -forms.heading_error_deg),
        format!("compass.initial_tilt_deg={}", forms.settle_tilt_deg),
    ]);
    load(&full)
}

/// (measured settle point, closed form), heading error in degrees.
fn settle(s: &Summary) -> (f64, f64) {
    (s.measured.heading_error_deg.unwrap(), analytic(s).heading_error_deg)
}

/// The standard's deck (5° of roll at 8 s, 0.22 m/s² at the compass) on 000°, 045°, 090° and
/// 135°: no error on the cardinal headings, the largest on the intercardinal ones, of
/// opposite signs, as the closed form gives it.
#[test]
fn heading_sweep_on_the_standards_rolling_deck() {
    let headings = [0.0, 45.0, 90.0, 135.0];
    let runs: Vec<Scenario> =
        headings.iter().map(|h| from_settle_point(&[&format!("motion.heading_deg={h}")])).collect();
    let out = common::compass_all(&runs);
    let r: Vec<(f64, f64)> = out.iter().map(|o| settle(&o.summary)).collect();
    for (o, h) in out.iter().zip(headings) {
        assert!(!o.summary.head.diverged, "{h}°: {:?}", o.summary.head.divergence_reason);
        let a = analytic(&o.summary);
        let rolling = a.rolling_error_deg.unwrap();
        assert!((rolling - a.heading_error_deg).abs() < 1e-9, "{h}°: undamped, at rest: {a:?}");
        println!("{h:>5}°  multibody {:+.5}°  closed form {:+.5}°", settle(&o.summary).0, rolling);
    }
    let (p45, p135) = (r[1], r[3]);
    // The closed form: −7.162° on 045°, the other sign on 135° (sin 2(ψ − α)).
    assert!(p45.1 < -5.0 && (p45.1 + p135.1).abs() < 1e-9, "{r:?}");
    // Measured −7.1333° and +7.1334° against ∓7.1615°: −0.39 % both (the form leaves
    // out the pivot's path's curvature, (1 − φ_m²/8) in the acceleration, and the sphere's
    // swing's own nonlinearity): 1.2 % is 3× that.
    for (m, cf) in [p45, p135] {
        assert!(m * cf > 0.0 && rel(m, cf) < 0.012, "settle {m}° vs {cf}°");
    }
    // The cardinal headings: the closed form is zero; measured +1e-5° on 000° and +3e-5° on
    // 090° (the residual swing's share the period's average leaves): 1e-4° is 3× the larger.
    for (m, cf) in [r[0], r[2]] {
        assert!(cf.abs() < 1e-9 && m.abs() < 1e-4, "cardinal: settle {m}° vs {cf}°");
    }
}

/// Another deck the sweep was not run on: roll 5° and pitch 2.5° at 12 s, roll 60° ahead of
/// pitch, on 000°, with ten times the model's liquid drag. On a cardinal heading the pure
/// roll's error vanishes, but the in-phase part of roll and pitch accelerates the pivot
/// diagonally (the form's −cos 2ψ·mean(φ̈·θ̈) part), the sphere's swing has another resonance
/// factor (1.24 at 12 s, 1.77 at 8 s), and the case's coning (its rate about the vertical,
/// φ̇·sin θ, has a mean with the 60° phase) drags the sphere round: about half of the error.
#[test]
fn roll_and_pitch_out_of_phase_on_a_cardinal_heading() {
    let s = from_settle_point(&[
        "motion.heading_deg=0",
        "motion.pitch_amplitude_deg=2.5",
        "motion.roll_phase_deg=60",
        "motion.frequency_rad_s=0.5235987756",
        "compass.sphere_damping_n_m_s_rad=0.003",
    ]);
    let out = common::compass(&s);
    let (m, cf) = settle(&out.summary);
    println!("roll and pitch on 000°: multibody {m:+.5}°  closed form {cf:+.5}°");
    // Closed form −1.1473°, measured −1.1452°: −0.18 %; 0.6 % is 3× that.
    assert!(cf < -1.0 && rel(m, cf) < 0.006, "settle {m}° vs {cf}°");
}

/// The electric design on the standard's deck on 045°: the balanced sphere has no pendulum
/// about its spin axis, so its closed-form rolling error is zero, and the multibody's settle
/// point is the closed form's damping error (the filter's lag needs a damping torque
/// D ≈ τ·P·ω_N for the swing to be undamped: −0.173°), not the pendulous −7.16°.
#[test]
fn the_electric_design_removes_the_rolling_error() {
    let s = from_settle_point(&["motion.heading_deg=45", "compass.design=electric"]);
    let out = common::compass(&s);
    let (m, cf) = settle(&out.summary);
    let a = analytic(&out.summary);
    println!("electric on 045°: multibody {m:+.5}°  closed form {cf:+.5}°");
    assert_eq!(a.rolling_error_deg, Some(0.0));
    assert!(a.damping_error_deg < -0.1, "{a:?}");
    // Measured −0.17384° against −0.17341°: 4.3e-4°, 0.006 % of the pendulous design's error
    // there; 0.0012° is 3× that.
    assert!((m - cf).abs() < 1.2e-3, "settle {m}° vs {cf}°");
}

/// The electric design's swing, Schuler-tuned, ζ = 0.33 at 45° N, released 10° East on a
/// still deck: its period and damping ratio are the filtered quintic's slow pair, not the
/// pendulous design's (5 362 s: the 60-s filter and the larger damping torque it needs
/// shorten the damped period by 2.6 %). Two damped periods (10 800 s) as the pendulous
/// reference case.
#[test]
fn the_electric_designs_swing_is_the_filtered_quintics() {
    let s = scenario(
        "gyrocompass-settle-45N",
        &["compass.design=electric", "sim.duration_s=10800", "sim.settle_s=5400"],
    );
    let sum = common::compass(&s).summary;
    let (m, a) = (&sum.measured, analytic(&sum));
    println!(
        "electric swing: period {:?} s vs {} s, ζ {:?} vs {}",
        m.period_s, a.period_s, m.damping_ratio, a.damping_ratio
    );
    // The pendulous design's damped period (tests/gyrocompass.rs), which this one is not.
    assert!(rel(m.period_s.unwrap(), 5362.0) > 0.02, "{m:?}");
    // Measured: period 5231.7 s against 5224.0 s (+0.15 %), ζ 0.33103 against 0.33000
    // (+0.31 %) (the 10° swing's nonlinearity, as the pendulous reference's +0.07 % and
    // +0.18 %, and the filter's share, below): 0.45 % and 0.9 %.
    assert!(rel(m.period_s.unwrap(), a.period_s) < 4.5e-3, "{m:?} vs {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), a.damping_ratio) < 9e-3, "{m:?} vs {a:?}");
    assert!(rel(a.damping_ratio, 0.33) < 1e-6, "D tuned to the design's ζ: {a:?}");
}

/// Bad electric input names key, value and what to do.
#[test]
fn bad_electric_input_is_named() {
    // The [compass] table is its instrument's: checked with instrument = "gyrocompass".
    let compass = |set: &str| vec!["instrument=gyrocompass".to_string(), set.to_string()];
    let e = Scenario::from_toml("", "t.toml", &compass("compass.level_filter_s=0.5"))
        .and_then(gyro_rig::instruments::checked)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("compass.level_filter_s = 0.5") && e.contains("[1, 3600]"), "{e}");
    let e = Scenario::from_toml("", "t.toml", &compass("compass.design=gimballed"))
        .and_then(gyro_rig::instruments::checked)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("gimballed") && e.contains("electric"), "{e}");
    let s = scenario(
        "gyrocompass-settle-45N",
        &[
            "compass.design=electric",
            "compass.design_period_s=600",
            "sim.duration_s=1",
            "sim.settle_s=0",
        ],
    );
    let e = common::compass_run(&s, &Default::default()).unwrap_err().to_string();
    assert!(e.contains("compass.level_filter_s = 60") && e.contains("damping"), "{e}");
}

/// `gyrocompass-rolling-intercardinal` itself, damped (ζ = 0.33) and released on the
/// meridian: it swings to its settle point, the damping error plus the rolling error, and the
/// swing about it is faster than on a still deck by the rolling torque's slope (the restoring
/// rate ω_N·cos α_s + τ̄'(α_s)/H in the quartic): period 5 176 s against 5 362 s still. Two
/// damped periods (10 800 s), as the still-deck reference.
#[test]
fn the_damped_swing_on_the_rolling_deck() {
    let s = scenario(SCENARIO, &["sim.duration_s=10800", "sim.settle_s=5400"]);
    let sum = common::compass(&s).summary;
    let (m, a) = (&sum.measured, analytic(&sum));
    println!("rolling deck, damped: {m:?}\n{a:?}");
    assert!(rel(a.period_s, 5362.0) > 0.03, "the rolling stiffness: {a:?}");
    // Measured: settle point −8.6106° against −8.6413° (+0.36 %), period 5170.9 s against
    // 5176.2 s (−0.10 %), ζ 0.32156 against 0.32027 (+0.40 %), settling to 1° at 5292 s
    // against 5256.4 s (+0.68 %, samples every 2 s): tolerances about 3× each.
    let settle = m.settle_heading_error_deg.unwrap();
    assert!(rel(settle, a.heading_error_deg) < 0.01, "settle {settle}° vs {a:?}");
    assert!(rel(m.period_s.unwrap(), a.period_s) < 4e-3, "{m:?} vs {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), a.damping_ratio) < 0.012, "{m:?} vs {a:?}");
    let (ts, ta) = (m.settling_time_s.unwrap(), a.settling_time_s.unwrap());
    assert!(rel(ts, ta) < 0.025, "settling {ts} s vs {ta} s");
}
