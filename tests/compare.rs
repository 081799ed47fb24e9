//! The paper's closed forms, its simplified equations and the multibody model held side by
//! side.

mod common;
use common::{rel, run, scenario};
use gyro_rig::tools::compare;



/// Multibody against closed form within 10% (the unmodelled terms of tests/positional.rs) for positional Δ = 0 at the paper's
/// parameters and at a second set: ε = 0.2 1/s, σ = 0.7 rad/s, z_c = 3.5 m, amplitudes 0.04 rad.
#[test]
fn multibody_matches_closed_form_two_parameter_sets() {
    let sets: [&[&str]; 2] = [
        &[],
        &[
            "correction.epsilon_per_s=0.2",
            "motion.frequency_rad_s=0.7",
            "motion.offset_m=3.5",
            "motion.pitch_amplitude_deg=2.2918312",
            "motion.roll_amplitude_deg=2.2918312",
        ],
    ];
    for sets in sets {
        let s = scenario("paper-positional-phase0", sets);
        let out = run(&s);
        let (mb, cf) = (out.summary.drift_deg_per_h.unwrap(), out.summary.analytic.drift_deg_per_h);
        println!("{sets:?}: multibody {mb}, closed form {cf} deg/h");
        assert!(rel(mb, cf) < 0.10, "multibody {mb} vs closed form {cf}");
        let (tm, tc) = (out.summary.tilt_amplitude_deg.unwrap(), out.summary.analytic.tilt_amplitude_deg);
        assert!(rel(tm, tc) < 0.10, "tilt multibody {tm} vs closed form {tc}");
    }
}

/// The compare command's closed-form row is the run summary's `analytic`, and the simplified
/// model is deterministic and fast enough to be run for every scenario.
#[test]
fn compare_rows_are_consistent() {
    let s = scenario("paper-positional-phase90", &["sim.duration_s=120", "sim.settle_s=20"]);
    let c = compare::compare(&s).unwrap();
    assert_eq!(c.closed_form.drift_deg_per_h, Some(c.multibody_summary.analytic.drift_deg_per_h));
    assert_eq!(compare::simplified_row(&s), compare::simplified_row(&s));
    let json = serde_json::to_value(&c).unwrap();
    for k in ["closed_form", "simplified", "multibody"] {
        assert!(json[k]["drift_deg_per_h"].is_number(), "{k}");
        assert!(json[k]["tilt_amplitude_deg"].is_number(), "{k}");
    }
}

/// `rig compare` and `rig analytic` through the binary: `rig compare --json` is one JSON object with
/// keys closed_form, simplified, multibody, each holding drift and tilt amplitude; the table
/// form names the three models; `rig analytic` prints the closed forms (Schuler period).
#[test]
fn cli_compare_and_analytic() {
    let scen = common::repo("scenarios/paper-positional-phase90.toml");
    let short = ["--set", "sim.duration_s=100", "--set", "sim.settle_s=10"];
    let out = common::rig_cmd().args(["compare", "--scenario"]).arg(&scen).args(short).arg("--json").output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for k in ["closed_form", "simplified", "multibody"] {
        assert!(v[k]["drift_deg_per_h"].is_number() && v[k]["tilt_amplitude_deg"].is_number(), "{k}: {v}");
    }
    assert!(rel(v["closed_form"]["drift_deg_per_h"].as_f64().unwrap(), -0.5204) < 1e-3);
    let out = common::rig_cmd().args(["compare", "--scenario"]).arg(&scen).args(short).output().unwrap();
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains("closed form") && table.contains("simplified") && table.contains("multibody"), "{table}");
    let out = common::rig_cmd().args(["analytic", "--scenario"]).arg(&scen).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(rel(v["schuler_period_min"].as_f64().unwrap(), 84.39) < 1e-3);
    assert!(rel(v["gamma1_deg"].as_f64().unwrap(), 84.29) < 1e-3, "γ₁ = atan(σ/ε) = 84.29°");
}
