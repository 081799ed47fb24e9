//! Robustness through the real binary and the library: a live viewer that is not there or
//! does not answer costs a bounded delay; sweeps keep finished work on SIGTERM and resume;
//! `sweep merge` refuses missing points; an interrupted `rig compare` says so and exits 130;
//! long-run plots draw nothing outside their axes; messages name what the user typed;
//! quality flags, provenance and the overwrite guard; a run monitor stops only its own run.

mod common;
use common::{out_dir, repo, scenario};
use gyro_rig::instruments::directional_gyro::pipeline::{self, RunOptions, Samples};
use gyro_rig::output::plot;
use gyro_rig::output::rerun::{self as record, Live};
use serde_json::Value;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const RIG: &str = env!("CARGO_BIN_EXE_rig");

fn rig(args: &[&str]) -> Output {
    Command::new(RIG).args(args).output().expect("rig starts")
}

fn spawn(args: &[&str]) -> Child {
    Command::new(RIG)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("rig starts")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn phase0() -> String {
    repo("scenarios/paper-positional-phase0.toml").display().to_string()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(
        &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

fn signal(child: &Child, sig: i32) {
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, sig) }, 0);
}

/// Waits for a child at most `limit`; kills it and fails when it takes longer.
fn wait_at_most(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().ok();
            panic!("rig still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// Bound on what a missing or silent viewer may add to a run: the connection check (1 s) plus
/// the final flush (3 s) of src/output/record.rs, well inside the 10 s the tool promises.
const VIEWER_EXTRA_S: f64 = 10.0;

/// `--connect` to a port nothing listens on: the run finishes with its summary, recording and
/// plots, a warning in the JSON, and at most 10 s later than without a viewer.
#[test]
fn unreachable_viewer_costs_at_most_ten_seconds_and_loses_nothing() {
    let base = out_dir("robust-viewer-none");
    let live = out_dir("robust-viewer-unreachable");
    let args = |out: &Path| -> Vec<String> {
        [
            "run",
            "--mode",
            "positional",
            "--set",
            "sim.duration_s=60",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let t = Instant::now();
    let o = Command::new(RIG).args(args(&base)).output().unwrap();
    let without = t.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut a = args(&live);
    a.extend(["--connect".into(), "rerun+http://127.0.0.1:9/proxy".into()]);
    let t = Instant::now();
    let child =
        Command::new(RIG).args(&a).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let o = wait_at_most(child, Duration::from_secs(120));
    let with = t.elapsed().as_secs_f64();
    println!(
        "without a viewer {without:.2} s, with an unreachable one {with:.2} s: {}",
        stderr(&o)
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        with - without <= VIEWER_EXTRA_S,
        "the unreachable viewer cost {:.2} s",
        with - without
    );
    let name = "paper-positional-phase0";
    for f in [
        format!("{name}.json"),
        format!("{name}.rrd"),
        format!("{name}-azimuth.png"),
        format!("{name}-tilt.png"),
    ] {
        assert!(live.join(&f).exists(), "{f} missing");
    }
    let j = read_json(&live.join(format!("{name}.json")));
    let w = j["warnings"].to_string();
    assert!(w.contains("not reachable") && w.contains("127.0.0.1:9"), "{w}");
    assert!(stderr(&o).contains("warning: live viewer"), "{}", stderr(&o));
    // The numbers do not depend on the viewer.
    assert_eq!(
        j["drift_deg_per_h"],
        read_json(&base.join(format!("{name}.json")))["drift_deg_per_h"]
    );
}

/// A viewer that accepts the connection and never answers (the kernel completes the TCP
/// handshake on a listening socket nobody reads): the run is not held up beyond the flush
/// bound, the recording is complete and decodes, and the summary says the viewer missed data.
#[test]
fn silent_viewer_does_not_block_the_run_or_the_file() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let s = scenario("paper-positional-phase0", &["sim.duration_s=30", "sim.settle_s=10"]);
    let dir = out_dir("robust-viewer-silent");
    let t = Instant::now();
    pipeline::run(
        &s,
        &RunOptions { out_dir: Some(dir.clone()), record: true, ..Default::default() },
    )
    .unwrap();
    let without = t.elapsed().as_secs_f64();
    let opts = RunOptions {
        out_dir: Some(dir.clone()),
        record: true,
        live: Some(Live::Connect(format!("rerun+http://127.0.0.1:{port}/proxy"))),
        ..Default::default()
    };
    let t = Instant::now();
    let out = pipeline::run(&s, &opts).unwrap();
    let with = t.elapsed().as_secs_f64();
    println!(
        "without {without:.2} s, with a silent viewer {with:.2} s; warnings {:?}",
        out.summary.head.warnings
    );
    assert!(with - without <= VIEWER_EXTRA_S, "the silent viewer cost {:.2} s", with - without);
    assert!(
        out.summary.head.warnings.iter().any(|w| w.contains("did not take all data")),
        "{:?}",
        out.summary.head.warnings
    );
    let rrd =
        record::read_back(&dir.join("paper-positional-phase0.rrd")).expect("the file is complete");
    // 30 s at 50 Hz plus t = 0.
    assert_eq!(
        rrd.temporal_rows.get(gyro_rig::instruments::directional_gyro::paths::ALPHA_PATH).copied(),
        Some(1501)
    );
    drop(listener);
}

/// SIGTERM after the first points: those points are in sweep.csv and sweep.json with their
/// status, the sweep is marked partial, exit 143; `--resume` runs only the others and
/// leaves the finished rows as they were.
#[test]
fn sigterm_keeps_finished_sweep_points_and_resume_finishes_them() {
    let dir = out_dir("robust-sweep-sigterm");
    let args = [
        "sweep",
        "--scenario",
        &phase0(),
        "--set",
        "sim.duration_s=60",
        "--set",
        "sim.settle_s=10",
        "--param",
        "motion.roll_phase_deg",
        "--values",
        "0:345:15",
        "--jobs",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ];
    let child = spawn(&args);
    // Wait for a checkpoint with at least two finished points (written every 2 s of wall time).
    let start = Instant::now();
    let done = |v: &Value| {
        v["rows"].as_array().map_or(0, |r| r.iter().filter(|r| r["status"] == "ok").count())
    };
    loop {
        if let Ok(t) = std::fs::read_to_string(dir.join("sweep.json"))
            && let Ok(v) = serde_json::from_str::<Value>(&t)
            && done(&v) >= 2
        {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint with two points");
        std::thread::sleep(Duration::from_millis(50));
    }
    signal(&child, libc::SIGTERM);
    let o = wait_at_most(child, Duration::from_secs(30));
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("interrupted by SIGTERM") && stderr(&o).contains("--resume"),
        "{}",
        stderr(&o)
    );
    let j = read_json(&dir.join("sweep.json"));
    assert_eq!(j["partial"], true);
    let rows = j["rows"].as_array().unwrap();
    let ok: Vec<&Value> = rows.iter().filter(|r| r["status"] == "ok").collect();
    assert!(ok.len() >= 2 && ok.len() < 24, "{} points done", ok.len());
    for r in rows {
        let st = r["status"].as_str().unwrap();
        assert!(st == "ok" || st.starts_with("interrupted at"), "{st}");
    }
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + rows.len(), "{csv}");
    assert!(
        csv.lines().skip(1).all(|l| l.contains(",ok,") || l.contains(",interrupted at")),
        "{csv}"
    );

    let mut resume: Vec<&str> = args.to_vec();
    resume.push("--resume");
    let o = rig(&resume);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let all = read_json(&dir.join("sweep.json"));
    assert_eq!(all["partial"], false);
    let rows2 = all["rows"].as_array().unwrap();
    assert_eq!(rows2.len(), 24);
    assert!(rows2.iter().all(|r| r["status"] == "ok"));
    for r in &ok {
        let again = &rows2[r["index"].as_u64().unwrap() as usize];
        // Kept, not run again: the same wall time to the last digit.
        assert_eq!(again["wall_time_s"], r["wall_time_s"], "point {} was run again", r["index"]);
    }
}

/// Shards 1/3 and 3/3 without 2/3: merge exits 2 naming points 1, 4, 7; with --allow-partial
/// the result is written and marked partial; a shard of a different sweep is refused naming
/// the --set that differs.
#[test]
fn merge_refuses_a_missing_shard_and_names_what_differs() {
    let root = out_dir("robust-merge");
    let shard = |i: usize, duration: &str| {
        let d = root.join(format!("s{i}-{duration}"));
        let o = rig(&[
            "sweep",
            "--scenario",
            &phase0(),
            "--set",
            &format!("sim.duration_s={duration}"),
            "--set",
            "sim.settle_s=2",
            "--param",
            "motion.roll_phase_deg",
            "--values",
            "0:320:40",
            "--shard",
            &format!("{i}/3"),
            "--out",
            d.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        d
    };
    let (a, c) = (shard(1, "12"), shard(3, "12"));
    let merged = root.join("merged");
    let o = rig(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        c.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("3 of 9 points missing") && stderr(&o).contains(": 1, 4, 7 "),
        "{}",
        stderr(&o)
    );
    assert!(!merged.join("sweep.json").exists(), "nothing written");
    let o = rig(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        c.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
        "--allow-partial",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("PARTIAL: points not done: 1, 4, 7"), "{}", stdout(&o));
    assert_eq!(read_json(&merged.join("sweep.json"))["partial"], true);
    let other = shard(2, "13");
    let o = rig(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        other.to_str().unwrap(),
        c.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--set differs") && stderr(&o).contains("sim.duration_s=13"),
        "{}",
        stderr(&o)
    );
}

/// `rig compare` stopped by SIGINT: exit 130, the table and stderr say the numbers are partial.
#[test]
fn interrupted_compare_exits_130_and_says_so() {
    let child = spawn(&["compare", "--scenario", &phase0(), "--set", "sim.duration_s=3000"]);
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, libc::SIGINT);
    let o = wait_at_most(child, Duration::from_secs(30));
    println!("{}{}", stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stdout(&o).contains("INTERRUPTED at t = "), "{}", stdout(&o));
    assert!(stderr(&o).contains("compare: interrupted by SIGINT"), "{}", stderr(&o));
}

/// `(r, g, b)` is a data colour of the plots (the blue of the multibody
/// series or its band), not the grey of the grid, the black of text or the red dashed line.
fn data_colour(p: &[u8]) -> bool {
    let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
    b - r > 60 && b - g > 20
}

/// Counts data-coloured pixels inside and outside the axes of an x–y chart PNG with one note
/// line; the first legend swatch (in the header, left of the first label) is allowed.
fn pixels_inside_outside(png_path: &Path) -> (usize, usize, Vec<(u32, u32)>) {
    let decoder =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "plotters writes RGB");
    let (l, t, r, b) = plot::xy_axes_px(1);
    let (mut inside, mut outside, mut where_out) = (0, 0, Vec::new());
    for y in 0..info.height {
        for x in 0..info.width {
            let i = 3 * (y * info.width + x) as usize;
            if !data_colour(&buf[i..i + 3]) {
                continue;
            }
            let swatch = x < 45 && y < t;
            // One pixel of slack for the edge of a filled rectangle on the axis line.
            if x + 1 >= l && x <= r + 1 && y + 1 >= t && y <= b + 1 {
                inside += 1;
            } else if !swatch {
                outside += 1;
                if where_out.len() < 5 {
                    where_out.push((x, y));
                }
            }
        }
    }
    (inside, outside, where_out)
}

/// The main job's plots at its length: 10 200 s at 50 Hz (510 000 samples, drawn as the min/max
/// band) of the rolling swing plus a Schuler oscillation, and a short real run (drawn as a
/// line): no data pixel outside the axes, and the data is there.
#[test]
fn long_run_plots_draw_nothing_outside_their_axes() {
    let dir = out_dir("robust-plots");
    let s = scenario("paper-integral", &["sim.duration_s=40", "sim.settle_s=10"]);
    let short = pipeline::run(
        &s,
        &RunOptions { out_dir: Some(dir.clone()), plots: true, ..Default::default() },
    )
    .unwrap();
    let name = "paper-integral";
    for f in ["azimuth", "tilt"] {
        let (inside, outside, at) = pixels_inside_outside(&dir.join(format!("{name}-{f}.png")));
        println!("short run {f}: {inside} data pixels inside, {outside} outside {at:?}");
        assert_eq!(outside, 0, "{f}: data drawn outside the axes at {at:?}");
        assert!(inside > 1000, "{f}: the series is not drawn");
    }
    // The main job's length and shapes (amplitudes as in the README's main-job table):
    // α swings ±0.0115° at σ = 1 rad/s about a Schuler-period trend, β ±0.21° at the Schuler
    // period with the 1e-4° rolling ripple.
    let n = 510_001;
    let ws = 2.0 * std::f64::consts::PI / gyro_rig::base::units::schuler_period_s();
    let mut samples = Samples::default();
    for i in 0..n {
        let t = i as f64 * 0.02;
        samples.t_s.push(t);
        samples.alpha_rad.push((0.0115 * t.sin() - 0.012 * (1.0 - (ws * t).cos())).to_radians());
        samples.beta_rad.push((-0.21 * (ws * t).sin() + 1.3e-4 * t.sin()).to_radians());
    }
    let long_dir = out_dir("robust-plots-long");
    let r = s.resolve();
    let ctx = gyro_rig::instruments::directional_gyro::record::Context {
        alpha0_rad: 0.0,
        analytic_drift_rad_s: short.summary.reference().0 / 3600f64.to_degrees(),
        turn_drift: None,
    };
    gyro_rig::instruments::directional_gyro::plots::write_plots(
        &long_dir,
        &r.name,
        &r.deck,
        &samples,
        &ctx,
        &short.summary,
    )
    .unwrap();
    for f in ["azimuth", "tilt"] {
        let (inside, outside, at) =
            pixels_inside_outside(&long_dir.join(format!("{name}-{f}.png")));
        println!("main-job length {f}: {inside} data pixels inside, {outside} outside {at:?}");
        assert_eq!(outside, 0, "{f}: data drawn outside the axes at {at:?}");
        // The series spans the whole time axis: at least one data pixel per pixel column.
        let (l, _, r, _) = plot::xy_axes_px(1);
        assert!(inside as u32 > r - l, "{f}: the band is not drawn ({inside} pixels)");
    }
    let svg = std::fs::read_to_string(long_dir.join(format!("{name}-azimuth.svg"))).unwrap();
    assert!(
        svg.contains("drift: multibody") && svg.contains("closed form"),
        "the azimuth plot states the drifts"
    );
    let svg = std::fs::read_to_string(long_dir.join(format!("{name}-tilt.svg"))).unwrap();
    assert!(
        svg.contains("amplitude at σ") && svg.contains("closed form"),
        "the tilt plot states the amplitude"
    );
}

/// An output directory that cannot be written is found before any computation: exit 2 naming
/// the path, for run and sweep alike. The scenario would take minutes to simulate, so a check
/// after the computation would hit the time limit.
#[test]
fn unwritable_out_exits_2_before_any_computation() {
    let scratch = out_dir("robust-bad-out");
    let file = scratch.join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    let bad = file.join("sub");
    let bad = bad.to_str().unwrap();
    for args in [
        vec![
            "run",
            "--mode",
            "positional",
            "--set",
            "sim.duration_s=100000",
            "--no-record",
            "--out",
            bad,
        ],
        vec![
            "sweep",
            "--scenario",
            &phase0(),
            "--set",
            "sim.duration_s=100000",
            "--param",
            "motion.roll_phase_deg",
            "--values",
            "0,90",
            "--out",
            bad,
        ],
    ] {
        let o = wait_at_most(spawn(&args), Duration::from_secs(20));
        println!("{}", stderr(&o));
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(bad) && stderr(&o).contains("cannot write there"),
            "{}",
            stderr(&o)
        );
    }
}

/// Messages name what was typed: a bad --record-hz is reported as --record-hz (never as a
/// --set nobody typed); a number beyond a 64-bit float is "out of range", not a type error.
#[test]
fn messages_name_what_the_user_typed() {
    let o = rig(&[
        "run",
        "--mode",
        "positional",
        "--record-hz",
        "nan",
        "--out",
        out_dir("robust-msg").to_str().unwrap(),
    ]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--record-hz NaN") && !stderr(&o).contains("--set"),
        "{}",
        stderr(&o)
    );
    let o = rig(&["check", &phase0(), "--set", "sim.duration_s=1e400"]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("1e400 is out of range") && !stderr(&o).contains("invalid type"),
        "{}",
        stderr(&o)
    );
    let o = rig(&["check", &phase0(), "--set", "sim.duration_s=long"]);
    assert!(stderr(&o).contains("expected a number, got the text \"long\""), "{}", stderr(&o));
}

/// Quality flags: a window shorter than two rolling periods and the amplitudes of a manoeuvre
/// on a still deck are flagged in the summary's warnings and under the table; the paper's
/// case is not.
#[test]
fn doubtful_estimates_carry_warnings() {
    let short = common::run(&scenario(
        "paper-positional-phase0",
        &["sim.duration_s=36", "sim.settle_s=30"],
    ))
    .summary;
    assert!(
        short.head.warnings.iter().any(|w| w.contains("shorter than two periods of the rolling")),
        "{:?}",
        short.head.warnings
    );
    assert!(short.table().contains("warning: estimation window"), "{}", short.table());
    let still =
        common::run(&scenario("acceleration-maneuver-positional", &["sim.duration_s=90"])).summary;
    assert!(
        still.head.warnings.iter().any(|w| w.contains("not of an oscillation")),
        "{:?}",
        still.head.warnings
    );
    let paper = common::run(&scenario("paper-positional-phase0", &["sim.duration_s=60"])).summary;
    assert!(paper.head.warnings.is_empty(), "{:?}", paper.head.warnings);
}

/// A pendulum-sensor run's table compares with the lag-corrected closed form: its closed-form
/// column holds the forms with the gimbals' dynamics taken with the pendulum's lag (or, where
/// those do not apply, `drift_with_sensor_lag_deg_per_h`), and says so.
#[test]
fn pendulum_run_is_compared_with_the_lag_corrected_closed_form() {
    let sum = common::run(&scenario(
        "paper-positional-phase0",
        &["sim.duration_s=60", "sensor.kind=\"pendulum\""],
    ))
    .summary;
    let lag = sum.analytic.drift_with_sensor_lag_deg_per_h.expect("pendulum run has the lag form");
    let table = sum.table();
    println!("{table}");
    assert!(table.contains("with the pendulum's lag"), "{table}");
    // quantity, unit, multibody, resolution, closed form, …
    let drift_line = table.lines().find(|l| l.starts_with("drift (deg/h)")).unwrap();
    let cols: Vec<&str> = drift_line.split_whitespace().collect();
    let cf = sum.analytic.gimbals.as_ref().map_or(lag, |g| g.drift_deg_per_h);
    assert_eq!(cols[4], gyro_rig::output::table::num(Some(cf)), "{drift_line}");
    assert_ne!(
        cols[4],
        gyro_rig::output::table::num(Some(sum.analytic.drift_deg_per_h)),
        "ideal and lag forms differ here"
    );
}

/// Provenance: the summary holds versions, origin, overrides and the resolved scenario; a run
/// of a different scenario does not replace it (exit 2, file untouched) unless --force;
/// `rig check --print` prints the resolved scenario, which reads back to the same scenario.
#[test]
fn provenance_recorded_and_different_runs_not_overwritten() {
    let dir = out_dir("robust-provenance");
    let d = dir.to_str().unwrap();
    let run = |sets: &[&str]| {
        let mut a = vec!["run", "--mode", "positional", "--no-record", "--no-plots", "--out", d];
        for s in sets {
            a.extend(["--set", s]);
        }
        rig(&a)
    };
    let o = run(&["sim.duration_s=40"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let path = dir.join("paper-positional-phase0.json");
    let first = std::fs::read_to_string(&path).unwrap();
    let j: Value = serde_json::from_str(&first).unwrap();
    let p = &j["provenance"];
    assert_eq!(p["overrides"], serde_json::json!(["sim.duration_s=40"]));
    assert_eq!(p["scenario"]["sim"]["duration_s"], 40.0);
    assert_eq!(p["rig_version"], env!("CARGO_PKG_VERSION"));
    assert!(p["mujoco_version"].as_str().unwrap().starts_with("3."), "{}", p["mujoco_version"]);
    assert_eq!(p["origin"], "built-in scenario paper-positional-phase0");
    assert_eq!(p["scenario_hash"].as_str().unwrap().len(), 16);

    let o = run(&["sim.duration_s=41"]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("different run") && stderr(&o).contains("--force"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        first,
        "the first run's summary was touched"
    );
    let o = run(&["sim.duration_s=40"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "the same run again replaces its own results: {}",
        stderr(&o)
    );
    let o = rig(&[
        "run",
        "--mode",
        "positional",
        "--no-record",
        "--no-plots",
        "--out",
        d,
        "--set",
        "sim.duration_s=41",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(read_json(&path)["provenance"]["scenario"]["sim"]["duration_s"], 41.0);

    let o = rig(&["check", &phase0(), "--print", "--set", "motion.roll_phase_deg=45"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let toml_part = &text[text.find("name = ").unwrap()..];
    let back = gyro_rig::config::scenario::Scenario::from_toml(toml_part, "printed", &[]).unwrap();
    assert_eq!(back, scenario("paper-positional-phase0", &["motion.roll_phase_deg=45"]));
}

/// SIGTERM while a silent viewer holds the stream: the run still stops at its next
/// observation, waits at most the short flush bound for the viewer, writes its partial
/// results and exits 143.
#[test]
fn sigterm_is_honoured_with_a_stuck_viewer() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("rerun+http://127.0.0.1:{}/proxy", listener.local_addr().unwrap().port());
    let dir = out_dir("robust-viewer-sigterm");
    let child = spawn(&[
        "run",
        "--mode",
        "positional",
        "--set",
        "sim.duration_s=3000",
        "--connect",
        &url,
        "--out",
        dir.to_str().unwrap(),
    ]);
    std::thread::sleep(Duration::from_millis(1500));
    let t = Instant::now();
    signal(&child, libc::SIGTERM);
    let o = wait_at_most(child, Duration::from_secs(30));
    let took = t.elapsed().as_secs_f64();
    println!("stopped {took:.2} s after SIGTERM: {}", stderr(&o));
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(took < VIEWER_EXTRA_S, "took {took:.2} s to stop");
    let j = read_json(&dir.join("paper-positional-phase0.json"));
    assert_eq!(j["interrupted"], true);
    record::read_back(&dir.join("paper-positional-phase0.rrd")).expect("the recording is complete");
    drop(listener);
}

/// A sweep with a diverging point exits 3 and names the point on stderr; the rows are written.
#[test]
fn sweep_with_diverged_points_exits_3_and_says_which() {
    let dir = out_dir("robust-sweep-diverged");
    let o = rig(&[
        "sweep",
        "--scenario",
        &phase0(),
        "--set",
        "sim.duration_s=12",
        "--set",
        "sim.settle_s=2",
        "--param",
        "sim.max_tilt_deg",
        "--values",
        "10,0.001",
        "--out",
        dir.to_str().unwrap(),
    ]);
    println!("{}", stderr(&o));
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1 of 2 points diverged") && stderr(&o).contains("partial): 1"),
        "{}",
        stderr(&o)
    );
    let j = read_json(&dir.join("sweep.json"));
    assert_eq!(j["rows"][0]["status"], "ok");
    assert!(j["rows"][1]["status"].as_str().unwrap().starts_with("diverged at"));
}

/// A run handed a monitor stops when asked (from another thread), at its next observation,
/// and keeps what ran as on a signal: interrupted, the reason among the warnings, the summary
/// and samples of the part that ran; a run beside it without the monitor goes on to its end.
#[test]
fn a_monitor_stops_its_run_only_and_keeps_the_partial_result() {
    use gyro_rig::base::monitor::Monitor;
    use std::sync::Arc;
    let long = scenario("paper-positional-phase0", &["sim.duration_s=3000"]);
    let short = scenario("paper-positional-phase0", &["sim.duration_s=40", "sim.settle_s=10"]);
    let m = Arc::new(Monitor::new());
    let dir = out_dir("robust-monitor");
    let opts =
        RunOptions { out_dir: Some(dir.clone()), monitor: Some(m.clone()), ..Default::default() };
    let (stopped, other) = std::thread::scope(|scope| {
        let stopper = scope.spawn(|| {
            // Until the run has simulated 5 s (the monitor's progress), then ask it to stop.
            while m.progress() < 5 {
                std::thread::sleep(Duration::from_millis(10));
            }
            m.stop("asked by the test");
        });
        let other = scope.spawn(|| pipeline::run(&short, &RunOptions::default()).unwrap());
        let stopped = pipeline::run(&long, &opts).unwrap();
        stopper.join().unwrap();
        (stopped, other.join().unwrap())
    });
    let s = &stopped.summary;
    println!("stopped at {} s; warnings {:?}", s.head.sim_time_s, s.head.warnings);
    assert!(s.head.interrupted && !s.head.diverged);
    assert!(s.head.sim_time_s >= 5.0 && s.head.sim_time_s < 3000.0, "{}", s.head.sim_time_s);
    assert!(
        s.head.warnings.iter().any(|w| w.contains("asked by the test")),
        "{:?}",
        s.head.warnings
    );
    // One sample at t = 0 and one per 1/50 s up to where it stopped.
    assert_eq!(stopped.samples.t_s.len() as f64, (s.head.sim_time_s * 50.0).round() + 1.0);
    assert_eq!(
        read_json(&dir.join("paper-positional-phase0.json"))["interrupted"],
        Value::Bool(true)
    );
    assert!(!other.summary.head.interrupted && other.summary.head.sim_time_s == 40.0);
}
