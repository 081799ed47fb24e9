//! Seas beyond the paper's single sinusoid: several harmonics (closed forms by superposition
//! against the multibody model), recorded motion replayed from a CSV.

mod common;
use common::{rel, repo, run, scenario};
use gyro_rig::config::scenario::Scenario;
use std::process::Command;

const H1: &str = "{frequency_rad_s = 1.0, pitch_amplitude_deg = 2.864789, roll_amplitude_deg = 2.864789, roll_phase_deg = 30.0}";
const H2_06: &str = "{frequency_rad_s = 0.6, pitch_amplitude_deg = 4.5, roll_amplitude_deg = 3.5, pitch_phase_deg = 40.0, roll_phase_deg = 10.0}";

fn harmonics(list: &[&str]) -> String {
    format!("motion.harmonics=[{}]", list.join(", "))
}

fn drifts(s: &Scenario) -> (f64, f64) {
    let out = run(s);
    (out.summary.drift_deg_per_h.unwrap(), out.summary.analytic.drift_deg_per_h)
}

/// The shipped two-harmonic case (σ = 1 and 0.5 rad/s, unequal amplitudes and phases, with
/// heave): multibody drift against the sum of the two harmonics' closed forms.
///
/// Measured: −6.7147 against −6.6250 deg/h (−1.4%). Each harmonic alone is within 0.5% of its
/// closed form (−4.770 / −4.767 and −1.867 / −1.858); the rest comes from the 2:1 ratio, at
/// which third-order products such as heave(σ₂)·pitch(σ₁)·roll(σ₂) have a constant part
/// (σ₁ − 2σ₂ = 0) that the linear closed form leaves out. Bound 4.2%: 3× the measured error
/// (and inside the 5% the superposition is required to meet).
#[test]
fn two_harmonic_drift_is_the_sum_of_closed_forms() {
    let s = scenario("two-harmonic-positional", &[]);
    assert_eq!(s.motion.harmonics.len(), 2);
    let parts = gyro_rig::theory::analytic::Rolling::components(&s);
    let m = gyro_rig::theory::analytic::LoopModel::from_scenario(&s);
    let each: Vec<f64> = parts.iter().map(|r| gyro_rig::base::units::deg_per_h(gyro_rig::theory::analytic::drift_rad_s(&m, r))).collect();
    // Both harmonics matter: the slower one carries more than a fifth of the sum, so a model
    // that dropped either would miss by far more than the tolerance.
    assert!(each.iter().all(|d| d.abs() > 0.2 * each.iter().sum::<f64>().abs()), "{each:?}");
    let (mb, cf) = drifts(&s);
    assert!((cf - each.iter().sum::<f64>()).abs() < 1e-12);
    println!("two harmonics: multibody {mb:.4}, summed closed forms {cf:.4} ({:+.2}%), parts {each:?}", 100.0 * (mb / cf - 1.0));
    assert!(rel(mb, cf) < 0.042, "multibody {mb} against summed closed forms {cf}");
}

/// Superposition in the multibody model itself: at σ = 1 and 0.6 rad/s (5:3, no low-order
/// product with a constant part) the drift of both harmonics together equals the sum of the
/// drifts of each alone, run separately. Measured: −7.54584 together against −4.76985 +
/// −2.77675 = −7.54660 (1.0e-4 relative; bound 3e-4), and −7.53298 summed closed forms
/// (0.17%, the single harmonics' own finite-amplitude errors; bound 6e-3).
#[test]
fn multibody_drifts_superpose_for_incommensurate_pairs() {
    let base = "two-harmonic-positional";
    let (both, cf) = drifts(&scenario(base, &[&harmonics(&[H1, H2_06])]));
    let (a, _) = drifts(&scenario(base, &[&harmonics(&[H1])]));
    let (b, _) = drifts(&scenario(base, &[&harmonics(&[H2_06])]));
    println!("σ = 1 and 0.6: together {both:.6}, alone {a:.6} + {b:.6} = {:.6}, closed form {cf:.6}", a + b);
    assert!(rel(both, a + b) < 3e-4, "together {both} against {a} + {b}");
    assert!(rel(both, cf) < 6e-3, "multibody {both} against closed form {cf}");
}

/// `[[motion.harmonics]]` with a single-harmonic key is bad input: exit 2, keys named.
#[test]
fn harmonics_and_single_keys_do_not_mix() {
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .arg("check")
        .arg(repo("scenarios/two-harmonic-positional.toml"))
        .args(["--set", "motion.roll_phase_deg=10", "--set", "motion.pitch_amplitude_deg=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("motion.harmonics") && err.contains("motion.roll_phase_deg") && err.contains("motion.pitch_amplitude_deg"), "{err}");
    // Written back, a harmonic scenario parses again (no single-harmonic keys in it).
    let s = scenario("two-harmonic-positional", &[]);
    let text = toml::to_string(&s).unwrap();
    assert_eq!(Scenario::from_toml(&text, "round trip", &[]).unwrap(), s);
}
