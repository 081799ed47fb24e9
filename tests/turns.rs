//! The vehicle's turns: the steady-turn closed forms (docs/physics.md#turns) against the
//! multibody model at points they were not derived at — both turn directions, three loop
//! laws, the pendulum sensor, a flat and a banked turn, banks from 1° to 8° — and the
//! simplified equations; the shipped turn scenario through the binary.

mod common;
use common::{read_json, rel, rig_cmd, run, run_all, scenario};
use gyro_rig::instruments::directional_gyro::pipeline::GyroRun;
use gyro_rig::instruments::directional_gyro::theory::turn::TurnPlan;

/// A left turn (−1.5 deg/s at 8 m/s, bank 1.22°) under integral-positional correction with a
/// slow erection, ε = 0.03 1/s (the loop lags the turn: ε²/(ε² + r²) = 0.21), 440 s.
const LEFT: &[&str] = &[
    "correction.mode=\"integral-positional\"",
    "correction.epsilon_per_s=0.03",
    "vehicle.speed_m_s=8",
    "vehicle.profile=[{t_s=20.0,turn_rate_deg_s=-1.5}]",
    "sim.duration_s=440",
    "sim.settle_s=20",
];

/// A turn scenario: the shipped one with overrides.
fn turn(sets: &[&str]) -> gyro_rig::config::scenario::Scenario {
    scenario("turn-coordinated-positional", sets)
}

/// (multibody, closed form) of the turn's drift, tilt amplitude, tilt mean, gimbal-error mean
/// and amplitude, printed with their relative differences.
fn turn_numbers(what: &str, out: &GyroRun) -> [(f64, f64); 5] {
    let t = out.summary.turn.as_ref().expect("the run has a turn");
    let a = &t.analytic;
    let v = [
        (t.drift_deg_per_h.unwrap(), a.drift_deg_per_h.unwrap()),
        (t.tilt_amplitude_deg.unwrap(), a.tilt_amplitude_deg.unwrap()),
        (t.tilt_mean_deg.unwrap(), a.tilt_mean_deg.unwrap()),
        (t.gimbal_error_mean_deg.unwrap(), a.gimbal_error_mean_deg.unwrap()),
        (t.gimbal_error_amplitude_deg.unwrap(), a.gimbal_error_amplitude_deg.unwrap()),
    ];
    let names = [
        "drift deg/h",
        "tilt amplitude °",
        "tilt mean °",
        "gimbal error mean °",
        "gimbal error amplitude °",
    ];
    for (n, (mb, cf)) in names.iter().zip(v) {
        println!("{what}: {n}: multibody {mb:.6e}, closed form {cf:.6e} ({:.2e})", rel(mb, cf));
    }
    v
}

/// The shipped scenario through the binary: the summary's `turn` block holds the closed forms
/// of a 1.02° coordinated turn at 1 deg/s. Measured: drift 0.0145%, tilt amplitude 0.018%,
/// tilt mean 0.0055% (0.37% when the tilt was fitted at the heading's rate instead of the rate
/// relative to H), gimbal-error mean 0.032% and amplitude 0.020%; bounds about 3× those:
/// 0.05%, 0.06%, 0.02%, 0.1%, 0.06%. The drift is positive (with the turn) and the instrument keeps
/// the α the turn left after the roll-out.
#[test]
fn shipped_turn_scenario_matches_its_closed_forms() {
    let dir = common::out_dir("turn-shipped");
    let o = rig_cmd()
        .args([
            "run",
            "--scenario",
            common::repo("scenarios/turn-coordinated-positional.toml").to_str().unwrap(),
        ])
        .args(["--out", dir.to_str().unwrap(), "--no-record", "--no-plots"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = read_json(&dir.join("turn-coordinated-positional.json"));
    let t = &j["turn"];
    let pair = |k: &str| (t[k].as_f64().unwrap(), t["analytic"][k].as_f64().unwrap());
    let bounds = [
        ("drift_deg_per_h", 5e-4),
        ("tilt_amplitude_deg", 6e-4),
        ("tilt_mean_deg", 2e-4),
        ("gimbal_error_mean_deg", 1e-3),
        ("gimbal_error_amplitude_deg", 6e-4),
    ];
    for (k, bound) in bounds {
        let (mb, cf) = pair(k);
        println!("{k}: multibody {mb}, closed form {cf} ({:.2e})", rel(mb, cf));
        assert!(rel(mb, cf) < bound, "{k}: multibody {mb} vs closed form {cf}");
    }
    assert!(pair("drift_deg_per_h").0 > 0.0);
    assert_eq!(t["window_s"][1].as_f64().unwrap(), 900.0);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("turn drift (deg/h)") && text.contains("bank 1.0193°"), "{text}");
    // `rig analytic` gives the same closed forms without running the model.
    let a = rig_cmd()
        .args([
            "analytic",
            "--scenario",
            common::repo("scenarios/turn-coordinated-positional.toml").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let a: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(a["turn"]["analytic"], t["analytic"]);
    assert_eq!(a["turn"]["bank_deg"], t["bank_deg"]);
}

/// Other points: a left turn under integral-positional correction with a slow erection
/// (ε = 0.03 1/s, so the loop lags the turn: ε²/(ε² + r²) = 0.21), and a faster coordinated
/// turn of 8.1° bank (40 m/s at 2 deg/s) where the leading order starts to show.
/// Measured: left turn drift 0.076%, tilt amplitude 0.040%, tilt mean 0.99%, gimbal mean 0.17%,
/// amplitude 0.43%; 8° bank: 0.61%, 0.69%, 0.20%, 1.14%, 0.54%. Bounds about 3× each. The 8°
/// turn's tilt mean holds only since the tilt is fitted at the heading's rate relative to H,
/// r − ω: fitted at r, its 7.6° swing leaked −0.064° into the mean (a term "of higher order in
/// the bank", ∝ ω/r·φ_c), 80% of the drag's −0.080°.
#[test]
fn turn_closed_forms_hold_at_other_points() {
    let left = turn(LEFT);
    let steep = turn(&[
        "vehicle.speed_m_s=40",
        "vehicle.profile=[{t_s=20.0,turn_rate_deg_s=2.0}]",
        "sim.duration_s=450",
        "sim.settle_s=20",
    ]);
    let outs = run_all(&[left, steep]);
    let l = turn_numbers("left, integral-positional", &outs[0]);
    assert!(l[0].0 < 0.0, "a left turn drifts anticlockwise");
    for (k, bound) in [(0, 2.5e-3), (1, 1.2e-3), (2, 0.03), (3, 5e-3), (4, 0.013)] {
        assert!(rel(l[k].0, l[k].1) < bound, "left turn, quantity {k}: {:?}", l[k]);
    }
    let s = turn_numbers("8° bank, positional", &outs[1]);
    for (k, bound) in [(0, 0.018), (1, 0.021), (2, 0.006), (3, 0.034), (4, 0.016)] {
        assert!(rel(s[k].0, s[k].1) < bound, "8° bank, quantity {k}: {:?}", s[k]);
    }
}

/// A flat turn (no bank) with the pendulum sensor: the correction torque stays about the
/// vertical, so only the tilt's coupling with the level frame's turn about North drifts H,
/// −(V/2R)·Re β̂ = −0.0028 deg/h against the coordinated turn's 0.55: measured 0.91% of it,
/// bound 3%; the tilt follows the turn's apparent vertical through the pendulum's lag:
/// measured 0.011%, bound 0.035%; the gimbal error vanishes with the bank (measured 1.6e-10°,
/// bound 1e-9°).
#[test]
fn a_flat_turn_tilts_the_gyro_and_barely_drifts_it() {
    let out = run(&turn(&[
        "vehicle.bank=\"none\"",
        "sensor.kind=\"pendulum\"",
        "vehicle.profile=[{t_s=20.0,turn_rate_deg_s=1.0}]",
        "sim.duration_s=440",
        "sim.settle_s=20",
    ]));
    let v = turn_numbers("flat turn, pendulum", &out);
    assert!(rel(v[0].0, v[0].1) < 0.03, "drift {:?}", v[0]);
    assert!(rel(v[1].0, v[1].1) < 3.5e-4, "tilt {:?}", v[1]);
    assert!(v[4].0 < 1e-9, "gimbal error {:?}", v[4]);
}

/// The simplified equations (the paper's loop, the deck banked and turning, the vehicle's
/// North acceleration) integrated through the left turn against the steady-turn closed form:
/// they share the small-angle loop, so they agree to the fit's resolution — measured 0.088%,
/// bound 0.26% — and the multibody model holds against both (previous tests).
#[test]
fn simplified_equations_in_a_turn_match_the_closed_form() {
    let s = turn(LEFT);
    let s = s.resolve();
    let plan = TurnPlan::new(&s.vehicle, &s.correction, s.span.duration_s, 0.0).unwrap();
    let (a, b) = plan.window_s.unwrap();
    let lm =
        gyro_rig::instruments::directional_gyro::theory::analytic::LoopModel::of(&s.correction);
    let cf = gyro_rig::instruments::directional_gyro::theory::turn::steady_turn(&lm, &plan.turn)
        .unwrap()
        .drift_rad_s;
    let sim = gyro_rig::instruments::directional_gyro::theory::simplified::run(&s);
    let r = plan.turn.rate_rad_s.abs();
    let fit = gyro_rig::estimate::drift::fit_trend(&sim.t_s, &sim.alpha_rad, a, b, &[r, 2.0 * r])
        .unwrap();
    println!("simplified {:e} vs closed form {cf:e} rad/s ({:.2e})", fit.slope, rel(fit.slope, cf));
    assert!(rel(fit.slope, cf) < 2.6e-3, "simplified {} vs closed form {cf}", fit.slope);
}

/// A sweep of a turning vehicle's speed: the CSV carries the turn's drift (multibody and
/// closed form) in two more columns, with statistics; the closed form grows as φ_c·φ_b ≈ V²
/// (ratio 4 less atan's cubic term and the V/R terms: 3.9997 here, bound 0.1%), and each
/// multibody value holds against it as in the shipped test (measured 9e-6 and 2.9e-5, bound
/// 1e-4).
#[test]
fn a_turn_sweep_reports_the_turn_drift() {
    let dir = common::out_dir("turn-sweep");
    let o = rig_cmd()
        .args([
            "sweep",
            "--scenario",
            common::repo("scenarios/turn-coordinated-positional.toml").to_str().unwrap(),
        ])
        .args([
            "--set",
            "sim.duration_s=500",
            "--param",
            "vehicle.speed_m_s",
            "--values",
            "5,10",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}: {header:?}"))
    };
    let (mb, cf) = (col("turn.drift_deg_per_h"), col("turn.analytic.drift_deg_per_h"));
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            vec![f[mb].parse().unwrap(), f[cf].parse().unwrap()]
        })
        .collect();
    for r in &rows {
        println!(
            "turn drift: multibody {} vs closed form {} ({:.2e})",
            r[0],
            r[1],
            rel(r[0], r[1])
        );
        assert!(rel(r[0], r[1]) < 1e-4, "{r:?}");
    }
    assert!(
        (rows[1][1] / rows[0][1] - 4.0).abs() < 1e-3 * 4.0,
        "closed-form ratio {}",
        rows[1][1] / rows[0][1]
    );
    let j = read_json(&dir.join("sweep.json"));
    assert_eq!(j["statistics"]["turn.drift_deg_per_h"]["n"], 2);
}

/// The Schuler-tuned loop (integral, ε = 0) is not tilted by a turn: û = −Vr/g and the level
/// frame's turn d̂ = iV/R cancel in β̂ exactly, leaving the drift −φ_b·V/(2R) of the bank acting
/// on the torque that holds H in the turning level frame. With the outer bearing frictionless
/// (its drag would tilt the undamped loop) at 12 m/s and 1.2 deg/s: measured drift 0.80% from
/// the closed form (bound 2.5%), tilt amplitude 6.9e-6° where positional correction gives 1.5°
/// (bound 2e-5°); the gimbal error is then the Cardan term alone (0.15%, not asserted).
#[test]
fn a_schuler_tuned_loop_is_not_tilted_by_a_turn() {
    let out = run(&turn(&[
        "correction.mode=\"integral\"",
        "gyro.outer_damping_n_m_s_rad=0",
        "vehicle.speed_m_s=12",
        "vehicle.profile=[{t_s=20.0,turn_rate_deg_s=1.2}]",
        "sim.duration_s=700",
        "sim.settle_s=20",
    ]));
    let v = turn_numbers("Schuler, frictionless outer bearing", &out);
    assert!(rel(v[0].0, v[0].1) < 0.025, "drift {:?}", v[0]);
    assert!(v[0].1 < 0.0 && v[1].1 < 1e-12, "closed form {:?} {:?}", v[0], v[1]);
    assert!(v[1].0 < 2e-5, "tilt amplitude {:?}", v[1]);
}

/// A turn on the rotating Earth (30° S, left turn at 9 m/s): the turn's closed form plus the
/// Earth's Ω_E·sin(lat), which the instrument shows as drift, and the Earth's rate about North
/// acting on the drag's mean tilt. Measured: drift −8.2855 vs −8.2900 deg/h, 0.054% (bound
/// 0.16%; of the turn's own part, −0.765 vs −0.769 beside the Earth's −7.521, 0.58%). The tilt
/// amplitude and mean move by −0.36% and −1.4% (the Coriolis part of the turn's acceleration,
/// 2Ω_E·sin(lat)·V, 0.35% of the centripetal, is not in the closed form): printed, not asserted.
#[test]
fn a_turn_on_the_rotating_earth() {
    let out = run(&turn(&[
        "vehicle.earth_rotation=true",
        "vehicle.latitude_deg=-30",
        "vehicle.speed_m_s=9",
        "vehicle.profile=[{t_s=20.0,turn_rate_deg_s=-1.2}]",
        "sim.duration_s=700",
        "sim.settle_s=20",
    ]));
    let v = turn_numbers("30° S, rotating Earth", &out);
    assert!(rel(v[0].0, v[0].1) < 1.6e-3, "drift {:?}", v[0]);
}
