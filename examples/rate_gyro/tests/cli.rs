//! The rate gyro through the rig's whole command line, as its one line in `main.rs` registers it:
//! `run` (summary, recording, plot), `analytic`, `compare` (its closed forms against the
//! multibody run at points no scenario or test was tuned on), `sweep`, a `programme` with its
//! report, the history (`runs`), `check`, bad input, and the commands that cannot serve it.
//! Every run is 4 simulated seconds of 1-ms steps (about 0.1 s of CPU each); the whole file
//! took 1.3 s of CPU (user and system, the binary's runs included) on the 2-core VM.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rate-gyro");

/// A fresh directory for one test (the history goes under its `out/`).
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rate-gyro-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `rate-gyro ARGS` in `dir`: exit code, stdout, stderr.
fn rg(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).current_dir(dir).output().expect("the binary runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.code().unwrap_or(-1), text(&o.stdout), text(&o.stderr))
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

fn num(v: &Value, path: &str) -> f64 {
    v.pointer(path).and_then(Value::as_f64).unwrap_or_else(|| panic!("no number at {path}: {v}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// `run --instrument rate-gyro` runs its reference scenario (which the crate carries) and
/// writes its summary (its own fields, none of the directional gyro's), its recording (read back
/// through rerun's decoder: every sample, ending at the steady deflection) and its plot; `runs`
/// lists it with its own columns.
#[test]
fn a_run_writes_its_summary_recording_and_plot_and_the_history_lists_it() {
    let d = scratch("run");
    let (code, out, err) = rg(&d, &["run", "--instrument", "rate-gyro", "--out", "o"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("steady deflection (deg)") && out.contains("natural frequency"), "{out}");
    let s = json(&std::fs::read_to_string(d.join("o/rate-gyro-turn.json")).unwrap());
    assert_eq!(s["instrument"], "rate-gyro");
    assert!(s.get("drift_deg_per_h").is_none() && s.get("heading_error_deg").is_none(), "{s}");
    assert_eq!(s["steps"], 4000);
    let steady = num(&s, "/steady_deflection_deg");
    // A standard-rate turn to starboard deflects the gimbal negatively by about 12°.
    assert!((-12.5..-11.0).contains(&steady), "{steady}");
    let rrd = gyro_rig::output::rerun::read_back(&d.join("o/rate-gyro-turn.rrd")).unwrap();
    let rows = &rrd.scalars[rate_gyro::record::DEFLECTION];
    // Every sample: 0 and every 1-ms step to 4 s.
    assert_eq!(rows.len(), 4001);
    // The recording's last deflection is the steady one: the window's mean of a response
    // settled to 1e-5 of the step (e^(−ζ·ω_n·2.5 s)), up to the summary's float32 display.
    let last = rows.last().unwrap().1[0];
    assert!(rel(last, steady) < 1e-4, "last {last} vs steady {steady}");
    assert!(rrd.scalars.contains_key(rate_gyro::record::STEADY));
    assert!(rrd.view_names.contains("gimbal deflection (deg)"), "{:?}", rrd.view_names);
    let png = std::fs::File::open(d.join("o/rate-gyro-turn-deflection.png")).unwrap();
    let info = png::Decoder::new(std::io::BufReader::new(png)).read_info().unwrap();
    assert!(info.info().width >= 600, "plot {}×{}", info.info().width, info.info().height);
    // Into the history twice (no --out), then listed with its own columns.
    for _ in 0..2 {
        let (code, out, err) = rg(&d, &["run", "--scenario", "rate-gyro-turn"]);
        assert_eq!(code, 0, "{out}{err}");
    }
    let (code, out, err) = rg(&d, &["runs"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("rate-gyro-turn  (2 entries"), "{out}");
    assert!(out.contains("deflection") && out.contains("defl. cf") && out.contains("ω_n"), "{out}");
    assert!(!out.contains("drift"), "the gyro's columns on a rate-gyro run:\n{out}");
}

/// The three models at one scenario, from `compare --json`: (closed form, simplified,
/// multibody) of each quantity.
fn compare(d: &Path, sets: &[&str]) -> Value {
    let mut args = vec!["compare", "--scenario", "rate-gyro-turn", "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (code, out, err) = rg(d, &args);
    assert_eq!(code, 0, "{out}{err}");
    json(&out)
}

/// Checks the closed forms and the simplified model against the multibody run at one point.
/// `steady`: the bound on the steady deflection's relative error; `dynamic`: on ω_n, ζ, the
/// overshoot and the peak time; `ode`: on the simplified model's, every quantity.
fn judge(c: &Value, steady: f64, dynamic: f64, ode: f64) {
    let q = |model: &str, k: &str| num(c, &format!("/{model}/{k}"));
    let mb = |k: &str| q("multibody", k);
    let e = rel(mb("steady_deflection_deg"), q("closed_form", "steady_deflection_deg"));
    assert!(e < steady, "steady deflection {e:.3e} off the closed form: {c}");
    for k in ["natural_frequency_rad_s", "damping_ratio", "overshoot", "peak_time_s"] {
        let e = rel(mb(k), q("closed_form", k));
        assert!(e < dynamic, "{k} {e:.3e} off the closed form: {c}");
    }
    for k in [
        "steady_deflection_deg",
        "natural_frequency_rad_s",
        "damping_ratio",
        "overshoot",
        "peak_time_s",
    ] {
        let e = rel(mb(k), q("simplified", k));
        assert!(e < ode, "{k} {e:.3e} off the simplified model: {c}");
    }
    // The spring's balance stiffens as the gimbal swings (k + H·ω·sin θ): the multibody
    // gimbal swings faster and so less damped than √(k/I) and c/(2·√(k·I)) say.
    assert!(mb("natural_frequency_rad_s") > q("closed_form", "natural_frequency_rad_s"), "{c}");
    assert!(mb("damping_ratio") < q("closed_form", "damping_ratio"), "{c}");
    // The 2 % settling is within the envelope's bound (one 1-ms sample of resolution).
    assert!(mb("settling_time_s") <= q("closed_form", "settling_time_s") + 1e-3, "{c}");
}

/// A slow turn to port with a stiffer spring (4.0° of deflection): the linear closed forms
/// hold to the swing's stiffening, second order in θ.
#[test]
fn closed_forms_hold_in_a_slow_turn_to_port_with_a_stiffer_spring() {
    let d = scratch("slow");
    let c = compare(
        &d,
        &["vehicle.profile=[{t_s=0.5,turn_rate_deg_s=-1.5}]", "rate_gyro.stiffness_n_m_rad=0.015"],
    );
    assert!((3.9..4.1).contains(&num(&c, "/multibody/steady_deflection_deg")), "{c}");
    // Measured: steady deflection 2.0e-6 off its closed form (the bodies' products of rates,
    // which k·θ = H·(ω·cos θ − ω_y·sin θ) leaves out); ω_n +1.8e-3, ζ −6.0e-4, overshoot
    // +7.3e-4, peak time −1.9e-3 (the stiffening at 4°); the simplified model within 2.0e-6
    // (the same products of rates and the case's angular acceleration). About 3× each.
    judge(&c, 6e-6, 5.5e-3, 6e-6);
}

/// A fast turn (4.5 deg/s, 14.5° of deflection) with another spring and damper: the stiffening
/// grows as θ², the simplified model keeps it.
#[test]
fn closed_forms_hold_in_a_fast_turn_with_another_spring_and_damper() {
    let d = scratch("fast");
    let c = compare(
        &d,
        &[
            "vehicle.profile=[{t_s=0.5,turn_rate_deg_s=4.5}]",
            "rate_gyro.stiffness_n_m_rad=0.012",
            "rate_gyro.damping_n_m_s_rad=0.0009",
        ],
    );
    assert!((-14.6..-14.4).contains(&num(&c, "/multibody/steady_deflection_deg")), "{c}");
    // Measured: steady deflection 2.3e-5 off (products of rates, growing with ω²); ω_n +2.4e-2,
    // ζ −2.0e-2, overshoot +4.8e-2, peak time −3.0e-2 (the stiffening at 14.5°); the simplified
    // model within 2.3e-5. About 3× each.
    judge(&c, 7e-5, 0.15, 7e-5);
}

/// `analytic` gives the closed forms a run is judged against, bit for bit, and the gyro as
/// simulated: I is the gimbal's inertia about its axis plus the rotor's transverse inertia.
#[test]
fn analytic_gives_the_closed_forms_of_the_run() {
    let d = scratch("analytic");
    let sets = ["--set", "rate_gyro.rotor_speed_rad_s=300"];
    let (code, out, err) =
        rg(&d, &[&["analytic", "--scenario", "rate-gyro-turn"][..], &sets].concat());
    assert_eq!(code, 0, "{out}{err}");
    let a = json(&out);
    let (code, out, err) = rg(
        &d,
        &[&["run", "--scenario", "rate-gyro-turn", "--json", "--out", "o"][..], &sets].concat(),
    );
    assert_eq!(code, 0, "{out}{err}");
    let s = json(&out);
    for k in [
        "steady_deflection_deg",
        "natural_frequency_rad_s",
        "damping_ratio",
        "overshoot",
        "peak_time_s",
        "settling_time_s",
        "input_rate_deg_s",
    ] {
        assert_eq!(a[k], s["analytic"][k], "{k}");
    }
    // models/rate_gyro.xml: gimbal 2e-5 kg·m² about x, rotor 5e-5 transverse; H = 1e-4 × 300.
    assert!(rel(num(&a, "/rate_gyro_model/inertia_kg_m2"), 7e-5) < 1e-12, "{a}");
    assert!(rel(num(&a, "/rate_gyro_model/h_n_m_s"), 0.03) < 1e-12, "{a}");
}

/// A sweep over the spring tabulates the three models per point, with its plot.
#[test]
fn a_sweep_over_the_spring_tabulates_the_three_models() {
    let d = scratch("sweep");
    let args = [
        "sweep",
        "--scenario",
        "rate-gyro-turn",
        "--param",
        "rate_gyro.stiffness_n_m_rad",
        "--values",
        "0.008,0.02",
        "--jobs",
        "1",
        "--out",
        "sw",
    ];
    let (code, out, err) = rg(&d, &args);
    assert_eq!(code, 0, "{out}{err}");
    let csv = std::fs::read_to_string(d.join("sw/sweep.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        header.iter().position(|h| *h == n).unwrap_or_else(|| panic!("no {n} in {header:?}"))
    };
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    for r in &rows {
        let v = |n: &str| r[col(n)].parse::<f64>().unwrap_or_else(|_| panic!("{n}: {r:?}"));
        // Measured: 1.6e-5 (k = 0.008, 14.5°) and 6.5e-6 (k = 0.02, 6.0°) off the closed form
        // and 1.5e-5 and 6.7e-6 off the simplified model, the products of rates both leave
        // out; 3× the larger.
        let e = rel(v("steady_deflection_deg"), v("analytic.steady_deflection_deg"));
        assert!(e < 5e-5, "{e:.3e}: {r:?}");
        let e = rel(v("steady_deflection_deg"), v("simplified.steady_deflection_deg"));
        assert!(e < 5e-5, "{e:.3e}: {r:?}");
    }
    assert!(d.join("sw/sweep-deflection.png").is_file(), "{out}");
}

/// The acceptance programme passes and writes its report with the instrument's plots.
#[test]
fn the_acceptance_programme_passes_with_its_report() {
    let d = scratch("programme");
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/programmes/turn-indicator-acceptance.toml");
    let (code, out, err) = rg(&d, &["programme", "run", file, "--jobs", "1", "--out", "p"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.starts_with("PASS"), "{out}");
    let html = std::fs::read_to_string(d.join("p/report.html")).unwrap();
    assert!(html.contains("turn-indicator-acceptance") && html.contains("natural frequency"));
    assert!(d.join("p/plots/standard-rate-turn-deflection.png").is_file());
    let r = json(&std::fs::read_to_string(d.join("p/results.json")).unwrap());
    assert_eq!(r["verdict"], "pass");
}

/// `check` holds the scenario and a model to the rate gyro's contract; a breach is bad input
/// naming it.
#[test]
fn check_holds_a_model_to_its_contract() {
    let d = scratch("check");
    let (code, out, err) = rg(&d, &["check", "--scenario", "rate-gyro-turn"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("instrument rate-gyro, ω_n·dt = 0.012"), "{out}");
    let own = concat!(env!("CARGO_MANIFEST_DIR"), "/models/rate_gyro.xml");
    let (code, out, err) = rg(&d, &["check", "--model", own]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("meets the rate-gyro model contract"), "{out}");
    // The gimbal about the bow instead of the lateral axis: not a rate gyro of the yaw rate.
    let bad =
        rate_gyro::plant::MODEL_XML.replace("axis=\"1 0 0\" stiffness", "axis=\"0 1 0\" stiffness");
    std::fs::write(d.join("bad.xml"), bad).unwrap();
    let (code, out, err) = rg(&d, &["check", "--model", "bad.xml"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("joint \"gimbal\" must be a hinge about the case's x"), "{err}");
    let (code, _, err) = rg(
        &d,
        &[
            "check",
            "--scenario",
            "rate-gyro-turn",
            "--set",
            "sim.timestep_s=0.01",
            "--set",
            "sim.record_hz=50",
        ],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("sim.timestep_s = 0.01 is too long for the deck drive's PD bandwidth"),
        "{err}"
    );
}

/// Bad input in its table names the key, the value and the range; a front end that cannot
/// serve it refuses with its reason.
#[test]
fn bad_input_and_refusals_name_the_reason() {
    let d = scratch("bad");
    let run =
        |set: &str| rg(&d, &["run", "--scenario", "rate-gyro-turn", "--out", "o", "--set", set]);
    let (code, _, err) = run("rate_gyro.stiffness_n_m_rad=-1");
    assert_eq!(code, 2);
    assert!(err.contains("rate_gyro.stiffness_n_m_rad = -1 is out of range (0, 100]"), "{err}");
    let (code, _, err) = run("rate_gyro.spring=1");
    assert_eq!(code, 2);
    assert!(err.contains("key rate_gyro.spring: unknown field `spring`"), "{err}");
    let (code, _, err) = run("compass.damping_ratio=0.3");
    assert_eq!(code, 2);
    assert!(err.contains("key compass: the table of instrument = \"gyrocompass\""), "{err}");
    assert!(!d.join("o").exists(), "bad input wrote results");
    let (code, _, err) = rg(&d, &["fmu", "--scenario", "rate-gyro-turn", "--out", "x.fmu"]);
    assert_eq!(code, 2);
    assert!(err.contains(rate_gyro::part::NO_CONTROLLER), "{err}");
    let (code, _, err) = rg(&d, &["bench", "--scenario", "rate-gyro-turn"]);
    assert_eq!(code, 2);
    assert!(err.contains(rate_gyro::part::NO_BENCH), "{err}");
}
