//! Correctness of `rig bench`: what it measures and what it reports. No timing
//! assertions — speed is judged by the benchmark's own ratios, never by a timed test.

mod common;
use common::scenario;
use gyro_rig::instrument::bench::BenchOptions;
use gyro_rig::instruments::directional_gyro::bench;
use gyro_rig::instruments::directional_gyro::pipeline::{self, RunOptions};
use serde_json::Value;

/// Shortest run the paper scenario allows: its settle_s is 30 s and must be < duration_s.
const SHORT_S: f64 = 31.0;
/// Steps of a SHORT_S run at the shipped paper timestep, 1/300 s.
const SHORT_STEPS: u64 = 9_300;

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
        assert_eq!(j[v]["steps"].as_u64(), Some(SHORT_STEPS), "{v}: 31 s at dt = 1/300 s");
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
    positive_finite(&j["parallel"]["efficiency"], "parallel.efficiency");
    positive_finite(&j["ratio_recording_over_rig"], "ratio_recording_over_rig");
    // The main job in the reference configuration against the rig's: both timed, both drifts.
    positive_finite(&j["speedup_vs_reference"], "speedup_vs_reference");
    assert_eq!(
        j["speedup"]["scenario"], "paper-integral",
        "the reference is the main job's scenario"
    );
    assert_eq!(
        j["speedup"]["reference"]["timestep_s"].as_f64(),
        Some(0.0025),
        "reference: RK4 at 2.5 ms"
    );
    for k in ["reference", "new"] {
        positive_finite(&j["speedup"][k]["wall_s"], &format!("speedup.{k}.wall_s"));
        assert!(
            j["speedup"][k]["drift_deg_per_h"].as_f64().is_some_and(f64::is_finite),
            "speedup.{k} drift"
        );
    }
    assert!(j["frontier"].is_null(), "the frontier only with --frontier (it takes a minute)");
    positive_finite(
        &j["budget"]["integral_run_projected_wall_s"],
        "budget.integral_run_projected_wall_s",
    );
    assert_eq!(
        j["scenario"], "paper-positional-phase0",
        "default scenario is the paper's positional Δ = 0 case"
    );
    assert_eq!(j["duration_s"].as_f64(), Some(SHORT_S));
}

/// The bare loop and the rig loops (with and without recording) step the same number of steps
/// over the same simulated time, on the same timestep: their µs per step compare like with like.
/// Each rig loop is timed twice, its stepping loop (as the run times it) inside its whole run
/// call: the loop steps every step of the run and takes less time than the call around it.
#[test]
fn bare_and_rig_loops_step_the_same_steps() {
    let s = bench::with_duration(&scenario("paper-positional-phase0", &[]), SHORT_S).unwrap();
    let a = bench::bare_loop(&s).unwrap();
    let (b, b_run) = bench::rig_loop(&s, false).unwrap();
    let (c, c_run) = bench::rig_loop(&s, true).unwrap();
    let run = pipeline::run(&s, &RunOptions::default()).unwrap();
    assert_eq!(a.steps, SHORT_STEPS);
    for x in [&b, &b_run, &c, &c_run] {
        assert_eq!(a.steps, x.steps);
    }
    assert_eq!(a.steps, run.summary.head.steps);
    // Same sim time: all accumulate the same 9 300 MuJoCo steps of 1/300 s, so they agree to
    // rounding (≈ 1e-12 s); a single step more or less would differ by 3.3e-3 s.
    assert!(
        (a.sim_s - b.sim_s).abs() < 1e-9 && (a.sim_s - c.sim_s).abs() < 1e-9,
        "{} {} {}",
        a.sim_s,
        b.sim_s,
        c.sim_s
    );
    assert!((a.sim_s - SHORT_S).abs() < 1e-9, "sim time {}", a.sim_s);
    // The call adds at least the plant's set-up (a model compile, ~1 ms) to its loop.
    for (stepping, call) in [(&b, &b_run), (&c, &c_run)] {
        assert!(stepping.cpu_s > 0.0 && stepping.wall_s > 0.0, "{stepping:?}");
        assert!(stepping.wall_s < call.wall_s, "loop {stepping:?} inside the call {call:?}");
    }
}

/// The bench honours --duration-s and refuses a duration the scenario cannot run (exit 2).
#[test]
fn bench_rejects_bad_duration() {
    let base = scenario("paper-positional-phase0", &[]);
    assert!(bench::with_duration(&base, 0.0).is_err());
    assert!(bench::with_duration(&base, f64::NAN).is_err());
    // settle_s = 30 s: a 20 s run would leave nothing to estimate.
    assert!(bench::with_duration(&base, 20.0).is_err());
    let out = common::rig_cmd().args(["bench", "--duration-s", "-1"]).output().expect("rig runs");
    assert_eq!(out.status.code(), Some(2), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(bench::run(&base, &BenchOptions { reps: 0, ..Default::default() }).is_err());
}

/// Each engine switch that should not touch the physics does not: stepping the model without
/// its display geoms, and without MuJoCo's sensor stage, give the same summary to the last bit
/// (geoms carry no mass here and take no part in contacts; the sensor stage only writes
/// `sensordata`, which the lean controller does not read). The stale sensor does change it.
#[test]
fn engine_switches_leave_the_summary_unchanged() {
    use gyro_rig::instruments::directional_gyro::physics::plant::Engine;
    let s = scenario("paper-positional-phase90", &["sim.duration_s=45", "sim.settle_s=10"]);
    let summary = |engine: Engine| {
        let out = pipeline::run_with_engine(&s, &RunOptions::default(), engine).expect("run");
        let mut j = serde_json::to_value(&out.summary).unwrap();
        j["wall_time_s"] = Value::Null;
        j
    };
    let lean = summary(Engine::LEAN);
    assert!(lean["drift_deg_per_h"].as_f64().is_some(), "the run estimates a drift");
    let with_geoms = summary(Engine { display_geoms: true, ..Engine::LEAN });
    assert_eq!(lean, with_geoms, "display geoms changed the physics");
    let with_sensors = summary(Engine { sensor_stage: true, ..Engine::LEAN });
    assert_eq!(lean, with_sensors, "the sensor stage changed the physics");
    // The reference differs from the lean engine only through its stale reading.
    let reference = summary(Engine::REFERENCE);
    let stale_lean_model = summary(Engine { display_geoms: false, ..Engine::REFERENCE });
    assert_eq!(reference, stale_lean_model, "display geoms changed the reference's physics");
    assert_ne!(
        reference["drift_deg_per_h"], lean["drift_deg_per_h"],
        "the stale reading must change the drift"
    );
}

/// The frontier on a small grid: the reference point, one RK4 timestep inside the ω·dt bound and
/// one past it, each with finite drifts, errors and cost; the chosen timestep is inside the bound.
#[test]
fn frontier_reports_errors_costs_and_the_bound() {
    use gyro_rig::config::scenario::Integrator;
    let s = scenario("paper-positional-phase0", &["sim.duration_s=30", "sim.settle_s=10"]);
    let f = bench::frontier(&s, &[(Integrator::Rk4, 0.002), (Integrator::Rk4, 0.005)], 0.001)
        .expect("frontier");
    assert_eq!(f.points.len(), 2);
    assert!(
        f.reference_drift_deg_per_h.iter().all(|d| d.is_finite() && *d < 0.0),
        "{:?}",
        f.reference_drift_deg_per_h
    );
    assert!(
        f.points[0].within_bound && !f.points[1].within_bound,
        "2 ms is inside ω_n·dt ≤ 0.5, 5 ms past it"
    );
    for p in &f.points {
        assert!(p.cpu_s_per_sim_s > 0.0 && p.cpu_s_per_sim_s.is_finite());
        for e in p.drift_error_rel {
            let e = e.expect("RK4 stays stable at 2 and 5 ms (its limit is ω·dt = 2.83)");
            assert!(e.is_finite() && e >= 0.0);
        }
    }
    if let Some(dt) = f.chosen_timestep_s {
        assert_eq!(dt, 0.002, "the chosen timestep must lie inside the bound");
    }
}
/// The table's ratio column is the ratio of the per-step columns beside it (they used to
/// disagree: 21.1 and 19.0 µs/step beside ratios 1.091 and 1.287, the ratios being the paired
/// medians), the paired ratios are labelled as such, and the budget line says "limit" instead
/// of a "<" that read as true when it was over ("72.2 s < 60 s OVER").
#[test]
fn bench_table_ratios_match_its_columns() {
    let out = common::rig_cmd()
        .args([
            "bench",
            "--reps",
            "1",
            "--duration-s",
            &SHORT_S.to_string(),
            "--no-parallel",
            "--speedup-duration-s",
            &SHORT_S.to_string(),
        ])
        .output()
        .expect("rig runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    println!("{table}");
    let cols = |prefix: &str| -> Vec<f64> {
        let line =
            table.lines().find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("{prefix} row"));
        line[30..].split_whitespace().filter_map(|x| x.parse().ok()).collect()
    };
    let bare = cols("(a)")[0];
    for v in ["(b)", "(c)"] {
        let c = cols(v);
        // Printed to 3 decimals: the ratio of the printed per-step values agrees to rounding.
        assert!(
            (c[0] / bare - c[1]).abs() < 2e-3 * c[1].max(1.0),
            "{v}: {} / {bare} vs {}",
            c[0],
            c[1]
        );
    }
    assert!(table.contains("paired: median over the repetitions"), "{table}");
    let budget = table.lines().find(|l| l.starts_with("budget:")).unwrap();
    assert!(!budget.contains(" < ") && budget.contains("(limit"), "{budget}");
}

/// `rig bench --instrument NAME --json` for the instruments that bench through the shared bench:
/// one JSON object, the instrument's own scenario and name, its three variants each stepping
/// `round(duration / dt)` steps of its own timestep, and positive finite ratios.
#[test]
fn every_instrument_benches_its_rig_loop_against_its_bare_step() {
    // (instrument, its reference scenario, steps of 10 s at its shipped timestep: 5 ms, 1/260 s)
    for (name, scn, steps) in [
        ("gyrocompass", "gyrocompass-settle-45N", 2_000u64),
        ("vertical-gyro", "vertical-erection-5deg", 2_600),
    ] {
        let out = common::rig_cmd()
            .args(["bench", "--instrument", name, "--json", "--reps", "1", "--duration-s", "10"])
            .args(["--no-parallel"])
            .output()
            .expect("rig runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "rig bench --instrument {name} failed: {err}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(text.trim().lines().count(), 1, "stdout is not exactly one line: {text}");
        let j: Value = serde_json::from_str(text.trim()).expect("stdout is one JSON object");
        assert_eq!(j["instrument"], name);
        assert_eq!(j["scenario"], scn);
        for v in ["bare", "rig", "recording"] {
            assert_eq!(j[v]["steps"].as_u64(), Some(steps), "{name} {v}: 10 s of its timestep");
            positive_finite(&j[v]["cpu_us_per_step"], &format!("{name} {v}.cpu_us_per_step"));
        }
        for k in ["ratio_rig_over_bare", "ratio_recording_over_bare", "fastest_omega_dt"] {
            positive_finite(&j[k], &format!("{name} {k}"));
        }
        // The scenario's window starts after 10 s; the bench moves it to half the duration.
        assert_eq!(j["settle_s"].as_f64(), Some(5.0), "{name}");
        assert!(j["fastest_omega_dt"].as_f64().unwrap() <= 0.5, "{name}: inside the bound");
        assert!(j["frontier"].is_null() && j["parallel"].is_null(), "{name}: not asked for");
    }
}

/// The compass's and the vertical gyro's bare loops step the same steps over the same simulated
/// time as their rig loops (their `Instrument::run`'s stepping loop, as the shared runner times
/// it, inside the whole call).
#[test]
fn each_instruments_bare_and_rig_loops_step_the_same_steps() {
    use gyro_rig::instrument::bench::{LoopBench, bench_scenario, n_steps};
    use gyro_rig::instruments::{gyrocompass, vertical_gyro};
    let cases: [(&LoopBench, &str); 2] = [
        (&gyrocompass::bench::BENCH, "gyrocompass-settle-45N"),
        (&vertical_gyro::bench::BENCH, "vertical-erection-5deg"),
    ];
    for (b, name) in cases {
        let s = bench_scenario(&scenario(name, &[]), 4.0, true).unwrap();
        let bare = (b.bare)(&s).unwrap();
        let (rig, call) = b.rig_loop(&s, false).unwrap();
        assert_eq!(bare.steps, n_steps(&s), "{name}");
        assert_eq!(bare.steps, rig.steps, "{name}");
        assert_eq!(rig.steps, call.steps, "{name}");
        assert!(rig.wall_s > 0.0 && rig.wall_s < call.wall_s, "{name}: {rig:?} in {call:?}");
        // Both accumulate the same steps of the same dt: equal to rounding (1e-12 s), where one
        // step more or less would differ by dt ≥ 3.8e-3 s.
        assert!((bare.sim_s - rig.sim_s).abs() < 1e-9, "{name}: {} {}", bare.sim_s, rig.sim_s);
    }
}

/// The shared timestep frontier on a tiny grid of the vertical gyro: one timestep inside the
/// bound, with finite errors and cost, and one past it, refused by the instrument's own check;
/// the chosen timestep is the one inside, limited by the bound.
#[test]
fn the_shared_frontier_reports_errors_costs_and_the_bound() {
    use gyro_rig::instrument::bench::{FrontierSpec, frontier};
    use gyro_rig::instruments::vertical_gyro::VerticalGyro;
    let s = scenario("vertical-erection-5deg", &["sim.duration_s=20", "sim.settle_s=15"]);
    let spec = FrontierSpec {
        fields: &["erection_time_s"],
        timesteps_s: &[1.0 / 260.0, 0.0045],
        reference_dt_s: 0.002,
        duration_s: None,
        tolerance_rel: 1e-3,
    };
    let f = frontier(&VerticalGyro, &s, &spec).expect("frontier");
    assert_eq!(f.points.len(), 2);
    assert!(f.reference_values[0] > 1.0 && f.reference_values[0] < 20.0, "{f:?}");
    let (inside, past) = (&f.points[0], &f.points[1]);
    assert!(inside.within_bound && !past.within_bound, "{f:?}");
    assert!(inside.cpu_s_per_sim_s.is_some_and(|c| c > 0.0 && c.is_finite()));
    assert!(inside.error_rel[0].is_some_and(|e| e.is_finite() && e >= 0.0), "{f:?}");
    assert!(past.values[0].is_none() && past.status.contains("ω·dt"), "{}", past.status);
    if let Some(dt) = f.chosen_timestep_s {
        assert_eq!(dt, 1.0 / 260.0, "the chosen timestep must lie inside the bound");
        assert!(f.limited_by.contains("bound"), "{}", f.limited_by);
    }
}
