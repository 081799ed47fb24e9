//! The paper's closed forms, its simplified equations and the multibody model held side by
//! side.

mod common;
use common::{rel, run, scenario};
use gyro_rig::instruments::directional_gyro::compare;

/// Multibody against closed form for positional Δ = 0 at the paper's parameters and at a
/// second set: ε = 0.2 1/s, σ = 0.7 rad/s, z_c = 3.5 m, amplitudes 0.04 rad. Bounds 3× the
/// largest difference measured (printed): drift 0.20%, tilt 0.44%.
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
        let (tm, tc) =
            (out.summary.tilt_amplitude_deg.unwrap(), out.summary.analytic.tilt_amplitude_deg);
        println!(
            "{sets:?}: drift multibody {mb}, closed form {cf} deg/h ({:.2e}); tilt {tm} vs {tc} ({:.2e})",
            rel(mb, cf),
            rel(tm, tc)
        );
        assert!(rel(mb, cf) < 0.006, "multibody {mb} vs closed form {cf}");
        assert!(rel(tm, tc) < 0.013, "tilt multibody {tm} vs closed form {tc}");
    }
}

/// The comparison serialises its three models, each with drift and tilt amplitude.
#[test]
fn compare_json_holds_three_models() {
    let s = scenario("paper-positional-phase90", &["sim.duration_s=120", "sim.settle_s=20"]);
    let c = compare::compare(&s).unwrap();
    let json = serde_json::to_value(&c).unwrap();
    for k in ["closed_form", "simplified", "multibody"] {
        assert!(json[k]["drift_deg_per_h"].is_number(), "{k}");
        assert!(json[k]["tilt_amplitude_deg"].is_number(), "{k}");
    }
}

/// `rig compare` and `rig analytic` through the binary, heading East (the paper's Δ = 0 case
/// with pitch and roll swapping roles): `rig compare --json` is one JSON object with keys
/// closed_form, simplified, multibody, each holding drift and tilt amplitude, and the closed
/// form and the multibody drift have the same sign and agree within 0.6% (measured 0.20%:
/// +5.2044 against +5.2148 deg/h; 3×); the table form names the three models; `rig analytic`
/// prints the closed forms.
#[test]
fn cli_compare_and_analytic() {
    let scen = common::repo("scenarios/paper-positional-phase0.toml");
    let east = ["--set", "motion.heading_deg=90"];
    let out = common::rig_cmd()
        .args(["compare", "--scenario"])
        .arg(&scen)
        .args(east)
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for k in ["closed_form", "simplified", "multibody"] {
        assert!(
            v[k]["drift_deg_per_h"].is_number() && v[k]["tilt_amplitude_deg"].is_number(),
            "{k}: {v}"
        );
    }
    let (cf, mb) = (
        v["closed_form"]["drift_deg_per_h"].as_f64().unwrap(),
        v["multibody"]["drift_deg_per_h"].as_f64().unwrap(),
    );
    println!("heading East: closed form {cf}, multibody {mb} deg/h");
    assert!(
        cf > 0.0 && mb > 0.0 && rel(mb, cf) < 0.006,
        "heading East: closed form {cf}, multibody {mb}"
    );
    let short = ["--set", "sim.duration_s=100", "--set", "sim.settle_s=10"];
    let out =
        common::rig_cmd().args(["compare", "--scenario"]).arg(&scen).args(short).output().unwrap();
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("closed form")
            && table.contains("simplified")
            && table.contains("multibody"),
        "{table}"
    );
    let out = common::rig_cmd().args(["analytic", "--scenario"]).arg(&scen).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in
        ["drift_deg_per_h", "tilt_amplitude_deg", "schuler_period_s", "earth_rate_drift_deg_per_h"]
    {
        assert!(v[k].is_number(), "rig analytic lacks {k}: {v}");
    }
}
