//! The rerun recording, read back through rerun's own decoder (`read_back`):
//! entity paths, sample counts, the logged drift against the summary, the 3-D transforms,
//! the layout, and the live-viewer error paths. Runs are short (≤ 60 s simulated, dt 2 ms).

mod common;
use common::{out_dir, scenario};
use gyro_rig::base::units::{deg, rad};
use gyro_rig::estimate::drift;
use gyro_rig::instruments::directional_gyro::pipeline::{self, GyroRun, RunOptions};
use gyro_rig::instruments::directional_gyro::record;
use gyro_rig::output::rerun::{Live, RrdContents, read_back};
use std::path::PathBuf;

const DURATION_S: f64 = 60.0;
const RECORD_HZ: f64 = 50.0;
const TRANSFORM_HZ: f64 = 25.0;

/// Paper case Δ = 0 for 60 s, settle 20 s, recorded; returns the run and the decoded file.
fn recorded_run(name: &str) -> (GyroRun, RrdContents, PathBuf) {
    let s = scenario(
        "paper-positional-phase0",
        &["sim.duration_s=60", "sim.settle_s=20", "sim.record_hz=50", "sim.transform_hz=25"],
    );
    let dir = out_dir(name);
    let out = pipeline::run(
        &s,
        &RunOptions { out_dir: Some(dir.clone()), record: true, live: None, ..Default::default() },
    )
    .expect("run");
    let path = PathBuf::from(out.summary.head.recording.clone().expect("recording written"));
    assert_eq!(path, dir.join("paper-positional-phase0.rrd"));
    assert!(!dir.join("paper-positional-phase0.rrd.partial").exists(), "partial file left behind");
    let rrd = read_back(&path).expect("rerun decodes the file");
    (out, rrd, path)
}

const SCALAR_ENTITIES: [&str; 8] = [
    "plots/azimuth/alpha_minus_alpha0_deg",
    "plots/tilt/beta_deg",
    "plots/gimbal/angles_deg",
    "plots/heading/errors_deg",
    "plots/sensor/tilt_reading_deg",
    "plots/torque/correction_n_m",
    "plots/velocity/north_m_s",
    "plots/deck/attitude_deg",
];
const MOVING_BODIES: [&str; 4] = [
    "rig/deck",
    "rig/deck/instrument/outer_gimbal",
    "rig/deck/instrument/outer_gimbal/housing",
    "rig/deck/instrument/outer_gimbal/housing/pendulum",
];

#[test]
fn recording_holds_plots_rig_context_and_layout_at_their_rates() {
    let (_, rrd, _) = recorded_run("recording-contents");
    // Scalars: one row per observation, t = 0 included: 60 s × 50 Hz + 1. "Within one sample"
    // (one sample per 1/record_hz): the only freedom is the t = 0 sample and a final sample off the grid.
    let want_scalars = DURATION_S * RECORD_HZ;
    for e in SCALAR_ENTITIES {
        let n = *rrd
            .temporal_rows
            .get(e)
            .unwrap_or_else(|| panic!("no temporal data at {e}: {:?}", rrd.temporal_rows.keys()));
        assert!((n as f64 - want_scalars).abs() <= 1.0, "{e}: {n} rows, want {want_scalars} ± 1");
        assert!(rrd.static_entities.contains(e), "{e}: no static series style");
    }
    // The lines per entity: (α − α₀), (β), (outer, inner), (heading error, gimbal error),
    // (pendulum, apparent vertical), (torque), (V̂, V), (pitch, roll).
    let widths: Vec<usize> = SCALAR_ENTITIES.iter().map(|e| rrd.scalars[*e][0].1.len()).collect();
    assert_eq!(widths, [1, 1, 2, 2, 2, 1, 2, 2]);
    // The closed-form line: every 1 s plus t = 0: 61 points.
    let line = &rrd.scalars[gyro_rig::instruments::directional_gyro::paths::ANALYTIC_PATH];
    assert!(
        (line.len() as f64 - (DURATION_S / record::ANALYTIC_LINE_EVERY_S + 1.0)).abs() <= 1.0,
        "{} line points",
        line.len()
    );

    // 3-D: every moving body posed at 25 Hz (60 s × 25 Hz, ± 1 for t = 0), and the arrows.
    let want_frames = DURATION_S * TRANSFORM_HZ;
    for e in MOVING_BODIES.iter().copied().chain(["rig/deck/instrument/arrows"]) {
        let n = *rrd
            .temporal_rows
            .get(e)
            .unwrap_or_else(|| panic!("no transforms at {e}: {:?}", rrd.temporal_rows.keys()));
        assert!((n as f64 - want_frames).abs() <= 1.0, "{e}: {n} frames, want {want_frames} ± 1");
    }
    // Geometry from the MJCF geoms (static), the fixed bodies' poses, view coordinates.
    let geometry = [
        "rig",
        "rig/deck/geoms/deck_plate",
        "rig/deck/geoms/mast",
        "rig/deck/instrument",
        "rig/deck/instrument/geoms/case_base",
        "rig/deck/instrument/outer_gimbal/geoms/outer_side_e",
        "rig/deck/instrument/outer_gimbal/housing/geoms/housing_case",
        "rig/deck/instrument/outer_gimbal/housing/H",
        "rig/deck/instrument/outer_gimbal/housing/rotor",
        "rig/deck/instrument/outer_gimbal/housing/rotor/geoms/rotor_disc",
        "rig/deck/instrument/outer_gimbal/housing/pendulum/geoms/pendulum_bob",
        "context/scenario",
        "context/model",
        "context/summary",
    ];
    // Nothing is logged outside the documented trees.
    common::assert_entities(&rrd, &geometry, &["plots/", "rig", "context/", "__properties"]);
    // The default layout travels in the file as a blueprint store.
    assert!(
        rrd.blueprint_entities.contains("viewport"),
        "no blueprint viewport: {:?}",
        rrd.blueprint_entities
    );
    assert!(rrd.blueprint_entities.iter().filter(|e| e.starts_with("view/")).count() >= 3);
}

#[test]
fn logged_azimuth_is_the_runs_samples_and_its_trend_is_the_summary_drift() {
    let (out, rrd, _) = recorded_run("recording-drift");
    let s = &out.summary;
    let alpha = &rrd.scalars[gyro_rig::instruments::directional_gyro::paths::ALPHA_PATH];
    let alpha0 = out.samples.alpha_rad[0];
    // The file holds exactly the run's samples: same times (ns resolution of the timeline:
    // 1e-9 s) and values (f64 degrees: 1e-12 deg is ~1e4 ulps at 0.1°, far above rounding).
    assert_eq!(alpha.len(), out.samples.t_s.len());
    for ((t, v), (t_run, a_run)) in
        alpha.iter().zip(out.samples.t_s.iter().zip(&out.samples.alpha_rad))
    {
        assert!((t - t_run).abs() < 1e-9, "time {t} vs {t_run}");
        assert!(
            (v[0] - deg(a_run - alpha0)).abs() < 1e-12,
            "α − α₀ at {t}: {} vs {}",
            v[0],
            deg(a_run - alpha0)
        );
    }

    // What is comparable with the summary's drift × time: drift is the slope of the trend
    // fitted to α over the estimation window (drift::estimate: line + rolling harmonics σ, 2σ),
    // not α itself — α(t) = trend + a periodic swing, and at 60 s the swing is ~15% of ω·t.
    // So fit the *logged* α − α₀ with the same window and frequencies and compare the fitted
    // line's rise ω_file·t_last with drift × t_last. A plot read off by eye needs 1%; since the file holds
    // the same numbers (checked above), the only difference is deg↔rad rounding, so 1e-9
    // relative is asserted (well inside 1%).
    // Times: the run's f64 times, shown above to equal the file's (which the timeline stores
    // in whole ns); using the ns-rounded ones could move a sample across a window edge
    // (t = 20 s is 20.000000000000004 in the run) and change the fit by ~1e-7.
    let t = out.samples.t_s.clone();
    let a: Vec<f64> = alpha.iter().map(|(_, v)| rad(v[0])).collect();
    let w = s.head.estimation_window_s.expect("window");
    let sigma = 1.0; // motion.frequency_rad_s of the paper scenario
    let fit = drift::fit_trend(&t, &a, w[0], w[1], &[sigma, 2.0 * sigma]).expect("fit");
    let t_last = *t.last().unwrap();
    let drift_deg_per_h = s.drift_deg_per_h.unwrap();
    let rise_file_deg = deg(fit.slope) * t_last;
    let rise_summary_deg = drift_deg_per_h / 3600.0 * t_last;
    println!(
        "fitted rise {rise_file_deg}°, summary drift × t {rise_summary_deg}° at t = {t_last} s"
    );
    assert!(
        (rise_file_deg - rise_summary_deg).abs() <= 1e-9 * rise_summary_deg.abs(),
        "logged trend {rise_file_deg}° vs summary drift × t {rise_summary_deg}°"
    );
    // And the last logged value is that trend line plus the swing: its distance from the
    // fitted line is at most the swing (peak-to-peak of α about the line, which bounds
    // |residual| because least-squares residuals with an offset term straddle zero).
    let last = alpha.last().unwrap().1[0];
    let line_at_last = deg(fit.offset + fit.slope * t_last);
    let swing = s.azimuth_swing_deg.unwrap();
    assert!(
        (last - line_at_last).abs() <= swing,
        "last α − α₀ {last}° is {}° from the trend line (swing {swing}°)",
        last - line_at_last
    );

    // The closed-form line ends at the last sample time with ω_analytic·t (exact closed form;
    // 1e-9 relative covers f64 rounding of rate × time).
    let (t_line, v_line) = rrd.scalars
        [gyro_rig::instruments::directional_gyro::paths::ANALYTIC_PATH]
        .last()
        .unwrap()
        .clone();
    assert!((t_line - t_last).abs() < 1e-9, "line ends at {t_line}, samples at {t_last}");
    let want = s.analytic.drift_deg_per_h / 3600.0 * t_last;
    assert!(
        (v_line[0] - want).abs() <= 1e-9 * want.abs(),
        "line {} vs ω_analytic·t {want}",
        v_line[0]
    );
}

/// A TCP port nothing listens on (bound and released).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

#[test]
fn spawn_without_a_viewer_fails_with_a_clear_input_error_and_writes_nothing() {
    let s = scenario("paper-positional-phase0", &["sim.duration_s=1", "sim.settle_s=0.5"]);
    let dir = out_dir("recording-spawn-fails");
    let opts = RunOptions {
        out_dir: Some(dir.clone()),
        record: true,
        // A port of its own: a viewer someone runs on the default port would otherwise be
        // taken for the spawned one.
        live: Some(Live::Spawn {
            executable: Some("/nonexistent/rerun".into()),
            port: Some(free_port()),
        }),
        ..Default::default()
    };
    let err = pipeline::run(&s, &opts).expect_err("spawning a missing viewer must fail");
    let msg = err.to_string();
    println!("{msg}");
    assert!(msg.contains("--spawn") && msg.contains("cannot start the rerun viewer"), "{msg}");
    assert!(msg.contains("pip install rerun-sdk==0.36.3"), "{msg}");
    assert_eq!(err.exit_code(), 2);
    assert!(
        !dir.join("paper-positional-phase0.rrd").exists()
            && !dir.join("paper-positional-phase0.rrd.partial").exists()
    );
}

#[test]
fn connect_with_a_malformed_url_is_an_input_error() {
    let s = scenario("paper-positional-phase0", &["sim.duration_s=1", "sim.settle_s=0.5"]);
    let opts = RunOptions {
        out_dir: Some(out_dir("recording-bad-url")),
        record: true,
        live: Some(Live::Connect("localhost:9876".into())),
        ..Default::default()
    };
    let err = pipeline::run(&s, &opts).expect_err("malformed URL");
    println!("{err}");
    assert!(err.to_string().contains("--connect \"localhost:9876\""), "{err}");
    assert_eq!(err.exit_code(), 2);
}

/// `--record-hz 10` (below the default transform_hz = 25) works: frames are capped at the
/// scalar rate (every sample is a frame). 10 s × 10 Hz, ± 1 for t = 0.
#[test]
fn transform_rate_is_capped_at_the_scalar_rate() {
    let s = scenario(
        "paper-positional-phase0",
        &["sim.duration_s=10", "sim.settle_s=1", "sim.record_hz=10"],
    );
    let dir = out_dir("recording-capped");
    let out = pipeline::run(
        &s,
        &RunOptions { out_dir: Some(dir), record: true, live: None, ..Default::default() },
    )
    .expect("run");
    let rrd = read_back(std::path::Path::new(&out.summary.head.recording.unwrap())).unwrap();
    for e in [MOVING_BODIES[0], SCALAR_ENTITIES[0]] {
        let n = rrd.temporal_rows[e] as f64;
        assert!((n - 100.0).abs() <= 1.0, "{e}: {n} rows at 10 Hz for 10 s");
    }
    let bad = gyro_rig::config::scenario::Scenario::load(
        &common::repo("scenarios/paper-positional-phase0.toml"),
        &["sim.transform_hz=0".into()],
    );
    let msg = bad.expect_err("transform_hz = 0").to_string();
    assert!(msg.contains("sim.transform_hz = 0 must be > 0"), "{msg}");
}

/// A one-hour run at the default rates is ≤ 50 MB (a recording one can mail and open on a laptop). Two short runs (20 s and 60 s,
/// one chunk per entity each) give the file's growth per simulated second, which is
/// constant (fixed logging rates, one chunk per 5000 samples); one hour is extrapolated from it.
/// Integral mode is the worst case: its velocity/integrator line is not constant (positional
/// logs NaN there, which compresses away). Measured directly: a 3600-s integral run wrote
/// 47.0 MB; this extrapolation gave 47.2 MB (printed).
#[test]
fn one_hour_at_default_rates_extrapolates_to_at_most_50_mb() {
    let size = |secs: f64, name: &str| {
        let s = scenario(
            "paper-positional-phase0",
            &[&format!("sim.duration_s={secs}"), "sim.settle_s=1", "correction.mode=integral"],
        );
        assert_eq!((s.sim.record_hz, s.sim.transform_hz), (50.0, 25.0), "not the default rates");
        let dir = out_dir(name);
        let out = pipeline::run(
            &s,
            &RunOptions { out_dir: Some(dir), record: true, live: None, ..Default::default() },
        )
        .expect("run");
        std::fs::metadata(out.summary.head.recording.unwrap()).unwrap().len() as f64
    };
    let (s20, s60) = (size(20.0, "recording-size-20"), size(60.0, "recording-size-60"));
    let per_s = (s60 - s20) / 40.0;
    let hour_bytes = s20 + per_s * (3600.0 - 20.0);
    println!(
        "20 s: {s20} B, 60 s: {s60} B, {per_s:.0} B/s → one hour ≈ {:.1} MB",
        hour_bytes / 1e6
    );
    assert!(hour_bytes <= 50e6, "one hour would be {:.1} MB", hour_bytes / 1e6);
}
