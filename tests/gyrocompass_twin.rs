//! The twin-gyro compass (models/gyrocompass_twin.xml, theory::twin,
//! docs/gyrocompass.md#the-twin-gyro-compass) against its closed forms: the linkage holds the
//! rotors equal and opposite and rings at its own mode; the swing on the type-approval rolling
//! deck has the quartic's period and damping with H_eff; the heading sweep on that deck shows
//! the residual rolling error of a finite linkage stiffness, below 0.1° where the single gyro
//! has 7.1°.
//!
//! Every run is the Schuler-tuned twin of `gyrocompass-rolling-intercardinal-twin` (H_eff =
//! 5 N·m·s, the linkage's spring 0.5 N·m/rad and dashpot 4 N·m·s/rad). A 5-ms step costs about
//! 2.5× the single gyro's (two more hinges, two rotors and the linkage's equality constraint:
//! 25–38 µs a step on the 2-core VM under load). Cost: the linkage's release 120 000 steps,
//! the damped swing 2.16 M, the sweep four runs of 1.01 M: about 6.4 M steps, 160–240 s of CPU.

mod common;

use common::{rel, scenario};
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::gyrocompass::summary::CompassSummary as Summary;
use gyro_rig::instruments::gyrocompass::theory::forms::CompassAnalytic;

const SCENARIO: &str = "gyrocompass-rolling-intercardinal-twin";

fn analytic(s: &Summary) -> &CompassAnalytic {
    &s.analytic
}

fn load(sets: &[String]) -> Scenario {
    let sets: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
    scenario(SCENARIO, &sets)
}

/// On a still deck at 45° N, the scissor released 0.1° from its rest: the two frames turn
/// equally and oppositely (their common turn stays at the soft equality's 1e-7 of the
/// scissor), the scissor rings at the linkage's own mode — the slow pair of
/// (B·s² + c·s + P)·(2·J_f·s² + b·s + K) + H_s²·s² = 0 — and settles where the spring holds
/// the Earth's rate about the sphere's North axis, ε_s = 2·H·sin α·ω_N/K. 600 s: five
/// periods of the mode (117.9 s), the scissor's window [500, 600] s, its ring e^(−5.8) down.
#[test]
fn the_linkage_rings_at_its_own_mode() {
    let s = load(&[
        "motion.roll_amplitude_deg=0".into(),
        "compass.initial_scissor_deg=0.1".into(),
        "sim.duration_s=600".into(),
        "sim.settle_s=500".into(),
        "sim.record_hz=1".into(),
    ]);
    let sum = common::compass(&s).summary;
    let m = sum.measured.linkage.as_ref().expect("the linkage measured");
    let a = analytic(&sum).linkage.expect("the linkage's forms");
    println!("linkage: {m:?}\n{a:?}");
    let (period, zeta) = (a.period_s.unwrap(), a.damping_ratio.unwrap());
    assert!((period - 117.9).abs() < 0.1 && (zeta - 0.218).abs() < 1e-3, "{a:?}");
    // Measured 117.88 s against 117.89 s (−0.011 %) and ζ 0.21781 against 0.21776 (+0.02 %):
    // the fit of five decaying periods sampled every second; 0.05 % and 0.1 % are 3× each
    // (the mode's own nonlinearity, H_s = 2·H·sin(α − ε) with ε swinging 0.1°, is 1e-5).
    assert!(rel(m.period_s.unwrap(), period) < 5e-4, "{m:?} vs {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), zeta) < 1e-3, "{m:?} vs {a:?}");
    // The rest: measured 0.029491° against 0.029528° (−0.12 %: the ring's last 0.3 % of 0.1°
    // in the window's mean); 0.4 %.
    let rest = m.scissor_deg.unwrap();
    assert!(rel(rest, a.rest_scissor_deg) < 4e-3, "scissor {rest}° vs {a:?}");
    // Equal and opposite: measured 3.7e-6° at most (the roll's start), 1e-4 of the release.
    assert!(m.common_max_deg < 1e-4, "the frames' common turn {}°", m.common_max_deg);
}

/// The scenario itself, damped (ζ = 0.33) and released on the meridian on the standard's
/// rolling deck (5° at 8 s, 0.22 m/s², course 045°): its swing has the quartic's period and
/// damping with H_eff = 2·H·cos(α − ε_s) and the sphere's composite inertias, and it settles
/// at the damping error plus the twin's small rolling error. Two damped periods (10 800 s), as
/// the single gyro's damped rolling run.
#[test]
fn the_twin_swings_and_settles_as_its_closed_forms_on_the_rolling_deck() {
    let s = load(&["sim.duration_s=10800".into(), "sim.settle_s=5400".into()]);
    let sum = common::compass(&s).summary;
    let (m, a) = (&sum.measured, analytic(&sum));
    println!("twin, damped on 045°: {m:?}\n{a:?}");
    assert!(!sum.head.diverged, "{:?}", sum.head.divergence_reason);
    // Measured over 16 200 s: period 5364.8 s against 5364.1 s (+0.012 %), ζ 0.33048 against
    // 0.33044 (+0.011 %); the bar is 1 %, the 10° swing's nonlinearity (α₀²/16, the
    // single gyro's +0.07 % and +0.18 %) sets 3× the single's: 0.25 % and 0.6 %.
    assert!(rel(m.period_s.unwrap(), a.period_s) < 2.5e-3, "{m:?} vs {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), a.damping_ratio) < 6e-3, "{m:?} vs {a:?}");
    // The settle point: measured −1.5461° against −1.5460° (the damping error −1.5692° and
    // the rolling error +0.0232°): 0.06 % of it is 1e-3°, 4 % of the rolling error and 3× the
    // single gyro's settle-point agreement.
    let settle = m.settle_heading_error_deg.unwrap();
    assert!((settle - a.heading_error_deg).abs() < 1e-3, "settle {settle}° vs {a:?}");
    let rolling = a.rolling_error_deg.unwrap();
    assert!(rolling > 0.0 && rolling < 0.1, "the twin's rolling error {rolling}°");
}

/// The standard's deck on 000°, 045°, 090° and 135°, the twin undamped (its settle point is
/// then its rolling error alone), started at the closed-form settle point and run one
/// closed-form swing period, as the single gyro's sweep (tests/gyrocompass_rolling.rs): the
/// run's mean heading error is the multibody's settle point. The linkage's gyroscopic
/// stiffness cuts the sphere's swing about its North axis from 1.77·P·f_x/(g·P) to
/// −(K − 2·J_f·ω²)/(H_s²·ω²)·P·f_x/g, and the rolling error from ∓7.16° to ±0.023°, of the
/// other sign (the swing is now above the linkage's resonance).
#[test]
fn heading_sweep_of_the_twin_on_the_standards_rolling_deck() {
    let headings = [0.0, 45.0, 90.0, 135.0];
    let undamped =
        |h: f64| vec![format!("motion.heading_deg={h}"), "compass.damping_ratio=0".into()];
    let runs: Vec<Scenario> = headings
        .iter()
        .map(|&h| {
            let mut probe = undamped(h);
            probe.extend(["sim.duration_s=1".into(), "sim.settle_s=0".into()]);
            let forms = analytic(&common::compass(&load(&probe)).summary).clone();
            let mut sets = undamped(h);
            sets.extend([
                format!("sim.duration_s={}", forms.period_s),
                "sim.settle_s=0".into(),
                format!("compass.initial_azimuth_deg={}", -forms.heading_error_deg),
                format!("compass.initial_tilt_deg={}", forms.settle_tilt_deg),
            ]);
            load(&sets)
        })
        .collect();
    let out = common::compass_all(&runs);
    let r: Vec<(f64, f64)> = out
        .iter()
        .map(|o| {
            let m = o.summary.measured.heading_error_deg.unwrap();
            (m, analytic(&o.summary).rolling_error_deg.unwrap())
        })
        .collect();
    for ((m, cf), h) in r.iter().zip(headings) {
        println!("{h:>5}°  twin: multibody {m:+.6}°  closed form {cf:+.6}°");
    }
    let (p45, p135) = (r[1], r[3]);
    // The closed form: +0.02316° on 045°, the other sign on 135°, 300 times below the single
    // gyro's 7.16° (tests/gyrocompass_rolling.rs), below the 0.1°.
    assert!(p45.1 > 0.01 && p45.1 < 0.1 && (p45.1 + p135.1).abs() < 1e-9, "{r:?}");
    // Measured +0.023248° on 045° against +0.023185° (+0.27 %), −0.023138° on 135° (−0.20 %) — the sphere's tilt through its
    // azimuth inertia, (P/g)·θ·f_x, is 19 % of it here (of the single gyro's form, 3e-4;
    // without it the form would be 0.0188°): 1 % is 3× the agreement.
    for (m, cf) in [p45, p135] {
        assert!(m * cf > 0.0 && rel(m, cf) < 0.01, "settle {m}° vs {cf}°");
        assert!(m.abs() < 0.1, "the twin's rolling error {m}°");
    }
    // The cardinal headings: the closed form is zero; measured +3.8e-5° on 000° and +5.7e-5°
    // on 090° (the single gyro's sweep 1e-5° and 3e-5°: the residual swing's share the
    // period's average leaves, and the same ~5e-5° offset is in the intercardinal pair's sum):
    // 2e-4° is 3× the larger.
    for (m, cf) in [r[0], r[2]] {
        assert!(cf.abs() < 1e-9 && m.abs() < 2e-4, "cardinal: settle {m}° vs {cf}°");
    }
}

/// Bad twin-gyro input names the key, the value and what to do.
#[test]
fn bad_twin_input_is_named() {
    let load = |sets: &[&str]| {
        let sets: Vec<String> =
            ["instrument=gyrocompass"].iter().chain(sets).map(|s| s.to_string()).collect();
        Scenario::from_toml("", "t.toml", &sets)
            .and_then(gyro_rig::instruments::checked)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let e = load(&["compass.linkage_stiffness_n_m_rad=0.5"]);
    assert!(e.contains("compass.linkage_stiffness_n_m_rad") && e.contains("twin-gyro"), "{e}");
    let e = load(&["compass.design=twin-gyro", "compass.linkage_stiffness_n_m_rad=1000"]);
    assert!(
        e.contains("compass.linkage_stiffness_n_m_rad = 1000") && e.contains("[0.01, 100]"),
        "{e}"
    );
    let e = load(&["compass.design=twin-gyro", "compass.initial_scissor_deg=20"]);
    assert!(e.contains("compass.initial_scissor_deg = 20") && e.contains("[-5, 5]"), "{e}");
    // The single-gyro model has no linkage.
    let s = scenario(
        SCENARIO,
        &["sim.model_path=builtin:gyrocompass", "sim.duration_s=1", "sim.settle_s=0"],
    );
    let e = common::compass_run(&s, &Default::default()).unwrap_err().to_string();
    assert!(e.contains("builtin:gyrocompass") && e.contains("twin-gyro"), "{e}");
}
