//! The gyro-compass's recording and plots (src/compass/record.rs, src/output/compass_record.rs,
//! compass_blueprint.rs, compass_plots.rs), read back through rerun's own decoder
//! (`record::read_back`): its entities at their rates, the logged series against the
//! summary's, the closed-form settle point beside them, the layout's panels, the plots, and
//! recording on by default from the command line.
//!
//! Runs: the short-period design of tests/gyrocompass.rs (600 s undamped period at 45° N,
//! the liquid's drag 2e-3 N·m·s/rad), 600 s at 5 ms (120 000 steps, ~1.5 s of CPU each).

mod common;
use common::{out_dir, rig_cmd, scenario};
use gyro_rig::instrument::RunOptions;
use gyro_rig::instruments::gyrocompass::paths as p;
use gyro_rig::instruments::gyrocompass::summary::CompassSummary as Summary;
use gyro_rig::output::rerun::{self as record, RrdContents};
use std::path::PathBuf;

const SHORT: [&str; 2] = ["compass.design_period_s=600", "compass.sphere_damping_n_m_s_rad=0.002"];
const DURATION_S: f64 = 600.0;
const RECORD_HZ: f64 = 2.0;
const TRANSFORM_HZ: f64 = 1.0;

/// The short design released 10° East for 600 s (a swing and most of a second), window
/// [300, 600] s, recorded at 2 Hz (3-D at 1 Hz) with its plots; `extra` further overrides.
fn recorded_run(name: &str, extra: &[&str]) -> (Summary, RrdContents, PathBuf) {
    let mut sets = SHORT.to_vec();
    sets.extend([
        "sim.duration_s=600",
        "sim.settle_s=300",
        "sim.record_hz=2",
        "sim.transform_hz=1",
    ]);
    sets.extend(extra);
    let s = scenario("gyrocompass-settle-45N", &sets);
    let dir = out_dir(name);
    let opts =
        RunOptions { out_dir: Some(dir.clone()), record: true, plots: true, ..Default::default() };
    let out = common::compass_run(&s, &opts).expect("run");
    assert!(!out.summary.head.diverged, "{:?}", out.summary.head.divergence_reason);
    let path = PathBuf::from(out.summary.head.recording.clone().expect("recording written"));
    assert_eq!(path, dir.join("gyrocompass-settle-45N.rrd"));
    assert!(!dir.join("gyrocompass-settle-45N.rrd.partial").exists(), "partial file left behind");
    assert!(
        out.summary.head.warnings.iter().all(|w| !w.contains("recording")),
        "{:?}",
        out.summary.head.warnings
    );
    let rrd = record::read_back(&path).expect("rerun decodes the file");
    (out.summary, rrd, dir)
}

/// One value per row of a one-line scalar entity: (t, v).
fn line(rrd: &RrdContents, e: &str) -> Vec<(f64, f64)> {
    let rows = rrd.scalars.get(e).unwrap_or_else(|| panic!("no scalars at {e}"));
    rows.iter()
        .map(|(t, v)| {
            assert_eq!(v.len(), 1, "{e}: {} lines", v.len());
            (*t, v[0])
        })
        .collect()
}

/// The mean over the window [a, b] of a logged line.
fn window_mean(rows: &[(f64, f64)], [a, b]: [f64; 2]) -> f64 {
    let w: Vec<f64> =
        rows.iter().filter(|(t, _)| *t >= a - 1e-9 && *t <= b + 1e-9).map(|r| r.1).collect();
    w.iter().sum::<f64>() / w.len() as f64
}

#[test]
fn the_compass_recording_holds_its_panels_at_their_rates() {
    let (_, rrd, dir) = recorded_run("compass-recording-contents", &[]);
    // Scalars and the spiral: one row per observation, t = 0 included: 600 s × 2 Hz + 1.
    let want = DURATION_S * RECORD_HZ + 1.0;
    let widths = [
        (p::HEADING_ERROR_PATH, 1),
        (p::SETTLE_POINT_PATH, 1),
        (p::TILT_PATH, 1),
        (p::SETTLE_TILT_PATH, 1),
        (p::DECK_PATH, 2),
        (p::SPEED_PATH, 1),
        (p::COURSE_PATH, 1),
    ];
    for (e, n) in widths {
        let rows = rrd.temporal_rows.get(e).copied().unwrap_or(0);
        assert_eq!(rows as f64, want, "{e}: {rows} rows");
        assert_eq!(rrd.scalars[e][0].1.len(), n, "{e}: lines");
        assert!(rrd.static_entities.contains(e), "{e}: no static series style");
    }
    let spiral = &rrd.points2d[p::SPIRAL_PATH];
    assert_eq!(spiral.len() as f64, want, "spiral rows");
    assert!(spiral.iter().all(|(_, v)| v.len() == 1));
    // At rest the closed-form settle point does not move: one mark.
    assert_eq!(rrd.points2d[p::SPIRAL_SETTLE_PATH].len(), 1);
    // 3-D: the deck and the sphere posed at 1 Hz (600 s + t = 0); the rotor's spin not drawn.
    for e in ["rig/deck", "rig/deck/instrument/sphere"] {
        let n = rrd.temporal_rows.get(e).copied().unwrap_or(0);
        assert_eq!(n as f64, DURATION_S * TRANSFORM_HZ + 1.0, "{e}: {n} frames");
    }
    assert!(!rrd.temporal_rows.contains_key("rig/deck/instrument/sphere/rotor"));
    let geometry_and_context = [
        "rig",
        "rig/deck/geoms/deck_plate",
        "rig/deck/instrument",
        "rig/deck/instrument/geoms/binnacle",
        "rig/deck/instrument/sphere/geoms/sphere_shell",
        "rig/deck/instrument/sphere/geoms/north_mark",
        "rig/deck/instrument/sphere/rotor",
        "rig/deck/instrument/sphere/rotor/geoms/rotor_disc",
        p::SPIRAL_PLANE,
        p::SPIRAL_PATH,
        p::SPIRAL_AXES_PATH,
        p::SPIRAL_AXIS_NAMES_PATH,
        "rig/deck/instrument/sphere/spin_axis",
        "context/scenario",
        "context/model",
        "context/summary",
    ];
    let trees = ["plots/", "spiral/", "rig", "context/", "__properties"];
    common::assert_entities(&rrd, &geometry_and_context, &trees);
    // The layout names its panels.
    for v in [
        "summary",
        "heading error: indication − true heading, and the closed-form settle point (deg)",
        "spin axis' tilt θ (North end up) and the closed-form settle tilt (deg)",
        "deck attitude (deg)",
        "vehicle speed over ground (m/s)",
        "vehicle true heading (deg)",
        "rig (level frame, z up, bow to the right)",
        "scenario",
        "model",
    ] {
        assert!(rrd.view_names.contains(v), "no view {v:?}: {:?}", rrd.view_names);
    }
    // The short design swings 203 times wider in azimuth than in tilt (ω_d/ω_N): drawn ×200.
    assert!(
        rrd.view_names.iter().any(|v| v.starts_with("settle spiral") && v.contains("×200")),
        "{:?}",
        rrd.view_names
    );
    // The plots: heading error, tilt, spiral, PNG and SVG.
    for f in ["heading-error", "tilt", "spiral"] {
        for ext in ["png", "svg"] {
            let path = dir.join(format!("gyrocompass-settle-45N-{f}.{ext}"));
            let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            assert!(len > 10_000, "{}: {len} bytes", path.display());
        }
    }
    let svg = std::fs::read_to_string(dir.join("gyrocompass-settle-45N-spiral.svg")).unwrap();
    assert!(svg.contains("settle spiral") && svg.contains("closed-form settle point"));
}

/// The file holds the run's series: the window's mean of the logged heading error and tilt
/// are the summary's, the spiral's points are the logged azimuth and tilt, and the
/// closed-form lines are the summary's closed forms (at rest: constant).
#[test]
fn logged_series_are_the_summarys() {
    let (sum, rrd, _) = recorded_run("compass-recording-series", &[]);
    let (m, a) = (&sum.measured, &sum.analytic);
    let window = sum.head.estimation_window_s.expect("a window");
    let he = line(&rrd, p::HEADING_ERROR_PATH);
    let tilt = line(&rrd, p::TILT_PATH);
    // The summary's mean is of the same f64 samples in radians, converted once; the file's
    // in degrees, each converted: the two differ by rounding, ~1e-16 relative per sample.
    let (he_mean, he_sum) = (window_mean(&he, window), m.heading_error_deg.unwrap());
    assert!((he_mean - he_sum).abs() <= 1e-12 * he_sum.abs(), "{he_mean} vs {he_sum}");
    let (tilt_mean, tilt_sum) = (window_mean(&tilt, window), m.settle_tilt_deg.unwrap());
    assert!((tilt_mean - tilt_sum).abs() <= 1e-12 * tilt_sum.abs(), "{tilt_mean} vs {tilt_sum}");
    // The release: 10° East, level; the heading error is −α.
    assert!(he[0].0 == 0.0 && (he[0].1 + 10.0).abs() < 1e-9, "{:?}", he[0]);
    // The spiral's points are (α, θ) = (−heading error, tilt) at every time (f32 in the file).
    let spiral = &rrd.points2d[p::SPIRAL_PATH];
    for ((t, pts), ((t1, h), (_, th))) in spiral.iter().zip(he.iter().zip(&tilt)) {
        assert!((t - t1).abs() < 1e-9);
        let [x, y] = pts[0];
        assert!((x as f64 + h).abs() <= 1e-6 * h.abs().max(1e-3), "α at {t}: {x} vs {}", -h);
        assert!((y as f64 - th).abs() <= 1e-6 * th.abs().max(1e-6), "θ at {t}: {y} vs {th}");
    }
    // At rest the closed forms are the same at every instant: the summary's (taken at the
    // window's middle). Not to the last bit: the specific force is taken from the trajectory
    // in the world and turned into the level frame of each instant, which leaves ~1e-15 m/s²
    // of rounding in f_N, and the settle tilt carries it as (P/H)·f_N/g against ω_U: measured
    // 6e-12 relative in the heading error; 1e-10 is well above it and far below any physics.
    for (t, v) in line(&rrd, p::SETTLE_POINT_PATH) {
        let want = a.heading_error_deg;
        assert!((v - want).abs() <= 1e-10 * want.abs(), "settle point at {t}: {v} vs {want}");
    }
    for (t, v) in line(&rrd, p::SETTLE_TILT_PATH) {
        let want = a.settle_tilt_deg;
        assert!((v - want).abs() <= 1e-10 * want.abs(), "θ_s at {t}: {v} vs {want}");
    }
    // The mark in the spiral is the same point.
    let mark = rrd.points2d[p::SPIRAL_SETTLE_PATH][0].1[0];
    assert!((mark[0] as f64 + a.heading_error_deg).abs() < 1e-6, "{mark:?}");
    // The deck is still and the vehicle at rest heading North.
    let deck = &rrd.scalars[p::DECK_PATH];
    assert!(deck.iter().all(|(_, v)| v.iter().all(|x| x.abs() < 1e-9)), "{:?}", deck[0]);
    assert!(line(&rrd, p::SPEED_PATH).iter().all(|r| r.1 == 0.0));
    assert!(line(&rrd, p::COURSE_PATH).iter().all(|r| r.1.abs() < 1e-9));
}

/// Steaming at 20 kn on 045° on a rolling deck (5°, 8 s): the deck, speed and heading
/// panels show the motion, and the closed-form settle point, which follows the latitude along
/// the track, is the summary's at the window's middle.
#[test]
fn steaming_on_a_rolling_deck_is_recorded() {
    let extra = [
        "vehicle.speed_m_s=10.289",
        "motion.heading_deg=45",
        "motion.roll_amplitude_deg=5",
        "motion.frequency_rad_s=0.7853981634",
        "sim.record_hz=4",
    ];
    let (sum, rrd, _) = recorded_run("compass-recording-steaming", &extra);
    let a = &sum.analytic;
    let speed = line(&rrd, p::SPEED_PATH);
    assert!(speed.iter().all(|r| (r.1 - 10.289).abs() < 1e-9), "{:?}", speed[0]);
    assert!(line(&rrd, p::COURSE_PATH).iter().all(|r| (r.1 - 45.0).abs() < 1e-9));
    // Roll sampled 32 times a period: its largest sample is within cos(π/32) = 0.5 % of 5°.
    let roll_max = rrd.scalars[p::DECK_PATH].iter().map(|(_, v)| v[1].abs()).fold(0.0f64, f64::max);
    assert!((roll_max - 5.0).abs() < 0.03, "roll amplitude {roll_max}°");
    let [w0, w1] = sum.head.estimation_window_s.unwrap();
    let mid = 0.5 * (w0 + w1);
    let settle = line(&rrd, p::SETTLE_POINT_PATH);
    let at_mid =
        settle.iter().find(|(t, _)| (t - mid).abs() < 1e-9).expect("a sample at the middle");
    assert!(
        (at_mid.1 - a.heading_error_deg).abs() <= 1e-12 * a.heading_error_deg.abs(),
        "{} vs {}",
        at_mid.1,
        a.heading_error_deg
    );
    // The speed error is there (tan δ of 7.3 m/s North, ≈ 1.27° at 45° N) and the line moves
    // with the latitude, a little (0.04° of latitude in 600 s).
    assert!(a.speed_error_deg > 1.0, "{a:?}");
    let (first, last) = (settle[0].1, settle[settle.len() - 1].1);
    assert!(first != last && (first - last).abs() < 1e-2, "{first} → {last}");
}

/// A speed change: the closed-form settle point is a steady course's, so the file has a gap
/// in it (NaN) while the vehicle accelerates, and after it the settle point of the new speed,
/// the summary's (its window lies after the change).
#[test]
fn a_speed_change_leaves_a_gap_in_the_closed_form() {
    // From rest, 0.05 m/s² North over [100, 200] s: 5 m/s from then on.
    let profile = "vehicle.profile=[{t_s = 100, accel_m_s2 = 0.05}, {t_s = 200, accel_m_s2 = 0}]";
    let (sum, rrd, _) = recorded_run("compass-recording-speed-change", &[profile]);
    let a = &sum.analytic;
    let settle = line(&rrd, p::SETTLE_POINT_PATH);
    let tilt = line(&rrd, p::SETTLE_TILT_PATH);
    assert_eq!(settle.len() as f64, DURATION_S * RECORD_HZ + 1.0);
    for ((t, v), (_, th)) in settle.iter().zip(&tilt) {
        let accelerating = (100.0..200.0).contains(t);
        assert_eq!(v.is_nan(), accelerating, "settle point at {t} s: {v}");
        assert_eq!(th.is_nan(), accelerating, "settle tilt at {t} s: {th}");
    }
    // Before: at rest, the damping error alone; after: the speed error added (5 m/s North:
    // the indication high), and at the window's middle the summary's closed form.
    let at = |t0: f64| settle.iter().find(|(t, _)| (t - t0).abs() < 1e-9).unwrap().1;
    let mid =
        0.5 * (sum.head.estimation_window_s.unwrap()[0] + sum.head.estimation_window_s.unwrap()[1]);
    assert!(at(50.0) < 0.0 && at(250.0) > at(50.0) + 0.5, "{} → {}", at(50.0), at(250.0));
    let want = a.heading_error_deg;
    assert!((at(mid) - want).abs() <= 1e-12 * want.abs(), "{} vs {want}", at(mid));
    // The spiral marks the settle point at rest and after the change: two marks.
    assert_eq!(rrd.points2d[p::SPIRAL_SETTLE_PATH].len(), 2);
    // The speed panel shows the ramp: 5 m/s from 200 s on.
    let speed = line(&rrd, p::SPEED_PATH);
    assert!(speed.iter().all(|(t, v)| *t < 200.0 || (v - 5.0).abs() < 1e-9), "{:?}", speed.last());
}

/// From the command line a compass run records by default, as the gyro's does, and
/// `--no-record` leaves no recording (and says so in the summary: `recording` null).
#[test]
fn rig_run_records_the_compass_by_default() {
    let dir = out_dir("compass-recording-cli");
    let args = |d: &std::path::Path, more: &[&str]| {
        let mut a: Vec<String> = vec!["run".into(), "--instrument".into(), "gyrocompass".into()];
        for s in SHORT.iter().chain(&["sim.duration_s=60", "sim.settle_s=30", "sim.record_hz=1"]) {
            a.extend(["--set".into(), s.to_string()]);
        }
        a.extend(["--out".into(), d.display().to_string(), "--json".into()]);
        a.extend(more.iter().map(|s| s.to_string()));
        a
    };
    let on = rig_cmd().args(args(&dir.join("on"), &[])).output().unwrap();
    assert!(on.status.success(), "{}", String::from_utf8_lossy(&on.stderr));
    let sum: serde_json::Value = serde_json::from_slice(&on.stdout).unwrap();
    let rrd = dir.join("on/gyrocompass-settle-45N.rrd");
    assert_eq!(sum["recording"].as_str(), Some(rrd.display().to_string().as_str()));
    let rows = record::read_back(&rrd).unwrap().temporal_rows[p::HEADING_ERROR_PATH];
    assert_eq!(rows, 61);
    assert!(dir.join("on/gyrocompass-settle-45N-spiral.png").is_file());
    // A gyro run of the same name replacing it there (--force) leaves no compass plot behind.
    let gyro = rig_cmd()
        .args(["run", "--scenario", "paper-positional-phase0", "--set"])
        .args(["name=gyrocompass-settle-45N", "--set", "sim.duration_s=10", "--set"])
        .args(["sim.settle_s=5", "--force", "--json", "--out"])
        .arg(dir.join("on"))
        .output()
        .unwrap();
    assert!(gyro.status.success(), "{}", String::from_utf8_lossy(&gyro.stderr));
    let mut files: Vec<_> = std::fs::read_dir(dir.join("on"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    let want = [
        "-azimuth.png",
        "-azimuth.svg",
        "-tilt.png",
        "-tilt.svg",
        ".json",
        ".rrd",
        ".samples.arrow",
    ]
    .map(|f| format!("gyrocompass-settle-45N{f}"));
    assert_eq!(files, want, "{files:?}");
    let off =
        rig_cmd().args(args(&dir.join("off"), &["--no-record", "--no-plots"])).output().unwrap();
    assert!(off.status.success(), "{}", String::from_utf8_lossy(&off.stderr));
    let sum: serde_json::Value = serde_json::from_slice(&off.stdout).unwrap();
    assert!(sum["recording"].is_null(), "{}", sum["recording"]);
    let mut files: Vec<_> =
        std::fs::read_dir(dir.join("off")).unwrap().map(|e| e.unwrap().file_name()).collect();
    files.sort();
    let want = ["gyrocompass-settle-45N.json", "gyrocompass-settle-45N.samples.arrow"];
    assert_eq!(files, want, "{files:?}");
}
