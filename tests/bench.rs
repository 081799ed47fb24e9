//! Correctness of `rig bench`: what it measures and what it reports. No timing
//! assertions — speed is judged by the benchmark's own ratios, never by a timed test.

mod common;
use common::scenario;
use gyro_rig::tools::bench::{self, BenchOptions};
use gyro_rig::experiment::{self, RunOptions};
use serde_json::Value;

/// Shortest run the paper scenario allows: its settle_s is 30 s and must be < duration_s.
const SHORT_S: f64 = 31.0;

fn positive_finite(v: &Value, what: &str) -> f64 {
    let x = v.as_f64().unwrap_or_else(|| panic!("{what} is not a number: {v}"));
    assert!(x.is_finite() && x > 0.0, "{what} = {x} is not positive and finite");
    x
}

/// `rig bench --json` prints exactly one JSON object with the four measurements and the
/// top-level ratio keys the issue names.
#[test]
fn bench_json_has_required_keys_with_positive_finite_values() {
    let out = common::rig_cmd()
        .args(["bench", "--json", "--reps", "1", "--duration-s", &SHORT_S.to_string()])
        .output()
        .expect("rig runs");
    assert!(out.status.success(), "rig bench failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "stdout is not exactly one line: {text}");
    let j: Value = serde_json::from_str(text.trim()).expect("stdout is one JSON object");
    positive_finite(&j["ratio_rig_over_bare"], "ratio_rig_over_bare");
    positive_finite(&j["ratio_recording_over_bare"], "ratio_recording_over_bare");
    for v in ["bare", "rig", "recording"] {
        positive_finite(&j[v]["us_per_step"], &format!("{v}.us_per_step"));
        positive_finite(&j[v]["cpu_us_per_step"], &format!("{v}.cpu_us_per_step"));
        positive_finite(&j[v]["sim_s_per_wall_s"], &format!("{v}.sim_s_per_wall_s"));
        assert_eq!(j[v]["steps"].as_u64(), Some(15_500), "{v}: 31 s at dt = 2 ms");
    }
    // (d) is either measured like the others or reported missing with a reason — never faked.
    match &j["simplified"] {
        Value::Null => {
            assert!(j["simplified_missing"].as_str().is_some_and(|s| !s.is_empty()));
            assert!(j["ratio_simplified_over_bare"].is_null());
        }
        d => {
            positive_finite(&d["us_per_step"], "simplified.us_per_step");
            positive_finite(&j["ratio_simplified_over_bare"], "ratio_simplified_over_bare");
        }
    }
    positive_finite(&j["parallel"]["speedup"], "parallel.speedup");
    positive_finite(&j["budget"]["integral_run_projected_wall_s"], "budget.integral_run_projected_wall_s");
    assert_eq!(j["scenario"], "paper-positional-phase0", "default scenario is the paper's positional Δ = 0 case");
    assert_eq!(j["duration_s"].as_f64(), Some(SHORT_S));
}

/// The bare loop and the rig loops (with and without recording) step the same number of steps
/// over the same simulated time, on the same timestep: their µs per step compare like with like.
#[test]
fn bare_and_rig_loops_step_the_same_steps() {
    let s = bench::with_duration(&scenario("paper-positional-phase0", &[]), SHORT_S).unwrap();
    let a = bench::bare_loop(&s).unwrap();
    let b = bench::rig_loop(&s, false).unwrap();
    let c = bench::rig_loop(&s, true).unwrap();
    let run = experiment::run(&s, &RunOptions::default()).unwrap();
    assert_eq!(a.steps, 15_500);
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.steps, c.steps);
    assert_eq!(a.steps, run.summary.steps);
    // Same sim time: all accumulate the same 15 500 MuJoCo steps of 2 ms, so they agree to
    // rounding (≈ 1e-12 s); a single step more or less would differ by 2e-3 s.
    assert!((a.sim_s - b.sim_s).abs() < 1e-9 && (a.sim_s - c.sim_s).abs() < 1e-9, "{} {} {}", a.sim_s, b.sim_s, c.sim_s);
    assert!((a.sim_s - SHORT_S).abs() < 1e-6, "sim time {}", a.sim_s);
}

/// The bench honours --duration-s and refuses a duration the scenario cannot run (exit 2).
#[test]
fn bench_rejects_bad_duration() {
    let base = scenario("paper-positional-phase0", &[]);
    assert!(bench::with_duration(&base, 0.0).is_err());
    assert!(bench::with_duration(&base, f64::NAN).is_err());
    // settle_s = 30 s: a 20 s run would leave nothing to estimate.
    assert!(bench::with_duration(&base, 20.0).is_err());
    let out = common::rig_cmd()
        .args(["bench", "--duration-s", "-1"])
        .output()
        .expect("rig runs");
    assert_eq!(out.status.code(), Some(2), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(bench::run(&base, &BenchOptions { reps: 0, ..Default::default() }).is_err());
}

