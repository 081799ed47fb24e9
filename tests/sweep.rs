//! Parameter sweeps: deterministic in --jobs, shardable and mergeable, plots written, failing
//! points reported in their rows.

mod common;
use common::{out_dir, repo};
use gyro_rig::tools::sweep::{self, Param, SweepResult, SweepSpec};

fn spec(params: Vec<Param>) -> SweepSpec {
    let path = repo("scenarios/paper-positional-phase0.toml");
    SweepSpec {
        base_toml: std::fs::read_to_string(&path).unwrap(),
        origin: path.display().to_string(),
        base_sets: vec!["sim.duration_s=60".into(), "sim.settle_s=10".into()],
        params,
    }
}

fn phase_param() -> Param {
    Param {
        key: "motion.roll_phase_deg".into(),
        values: sweep::parse_values("k", "0:270:90").unwrap(),
    }
}

/// CSV rows without the wall-time column (the only field allowed to differ between runs).
fn rows_without_wall_time(r: &SweepResult) -> Vec<String> {
    r.csv().lines().map(|l| l.rsplit_once(',').unwrap().0.to_string()).collect()
}

/// Results do not depend on the number of threads: each point has its own MuJoCo model and
/// data and nothing is shared, so the rows are byte-identical apart from wall time.
#[test]
fn sweep_rows_identical_with_one_and_two_jobs() {
    let s = spec(vec![phase_param()]);
    let one = sweep::run(&s, 1, None, None, false);
    let two = sweep::run(&s, 2, None, None, false);
    assert_eq!(one.rows.len(), 4);
    assert!(one.rows.iter().all(|r| r.status == "ok"), "{:?}", one.rows);
    assert_eq!(rows_without_wall_time(&one), rows_without_wall_time(&two));

    // Shards 1/2 and 2/2, merged, equal the unsharded result.
    let a = sweep::run(&s, 1, Some((1, 2)), None, false);
    let b = sweep::run(&s, 2, Some((2, 2)), None, false);
    assert_eq!(a.rows.len() + b.rows.len(), 4);
    let merged = SweepResult::merge(vec![b, a]).unwrap();
    assert_eq!(rows_without_wall_time(&merged), rows_without_wall_time(&one));
    // Merging a shard twice, or shards of different sweeps, is refused.
    assert!(SweepResult::merge(vec![one.clone(), one.clone()]).is_err());
    let other = sweep::run(
        &spec(vec![Param { key: "motion.roll_phase_deg".into(), values: vec!["10".into()] }]),
        1,
        None,
        None,
        false,
    );
    assert!(SweepResult::merge(vec![one, other]).is_err());
}

/// A diverging point (|β| bound below the 0.058° tilt) and an invalid one (negative amplitude)
/// are reported in their rows; the other points still run.
#[test]
fn failing_points_are_reported_not_fatal() {
    let s = spec(vec![Param {
        key: "sim.max_tilt_deg".into(),
        values: vec!["10".into(), "0.001".into()],
    }]);
    let r = sweep::run(&s, 2, None, None, false);
    assert_eq!(r.rows[0].status, "ok");
    assert!(r.rows[1].status.starts_with("diverged at"), "{}", r.rows[1].status);
    let s = spec(vec![Param {
        key: "motion.pitch_amplitude_deg".into(),
        values: vec!["2.8".into(), "-1".into()],
    }]);
    let r = sweep::run(&s, 1, None, None, false);
    assert_eq!(r.rows[0].status, "ok");
    assert!(r.rows[1].status.contains("motion.pitch_amplitude_deg"), "{}", r.rows[1].status);
    assert!(r.rows[0].drift_multibody_deg_per_h.is_some());
}

fn assert_png(path: &std::path::Path) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
        u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
    );
    assert!(w >= 800 && h >= 500, "{w}×{h}");
    assert!(bytes.ends_with(&[0xAE, 0x42, 0x60, 0x82]), "PNG not terminated by IEND");
}

fn assert_svg(path: &std::path::Path) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(
        text.contains("<svg") && text.trim_end().ends_with("</svg>"),
        "{} is not an SVG",
        path.display()
    );
    assert!(text.contains("drift"), "axis label missing");
}

/// The CLI writes sweep.csv, sweep.json and valid PNG/SVG plots: a 1-D curve, and heat maps
/// for a 2-D grid; `rig sweep merge` rebuilds them from shard directories.
#[test]
fn cli_writes_csv_json_and_plots() {
    let scen = repo("scenarios/paper-positional-phase0.toml");
    let d1 = out_dir("sweep-1d");
    let st = common::rig_cmd()
        .args(["sweep", "--scenario"])
        .arg(&scen)
        .args(["--set", "sim.duration_s=40", "--set", "sim.settle_s=5"])
        .args(["--param", "motion.roll_phase_deg", "--values", "0,90", "--jobs", "2", "--out"])
        .arg(&d1)
        .status()
        .unwrap();
    assert!(st.success());
    let csv = std::fs::read_to_string(d1.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.starts_with("index,motion.roll_phase_deg,status,drift_multibody_deg_per_h"));
    assert_png(&d1.join("sweep-drift.png"));
    assert_svg(&d1.join("sweep-drift.svg"));

    let (sa, sb, merged) =
        (out_dir("sweep-2d-a"), out_dir("sweep-2d-b"), out_dir("sweep-2d-merged"));
    for (shard, dir) in [("1/2", &sa), ("2/2", &sb)] {
        let st = common::rig_cmd()
            .args(["sweep", "--scenario"])
            .arg(&scen)
            .args(["--set", "sim.duration_s=40", "--set", "sim.settle_s=5"])
            .args(["--param", "motion.roll_phase_deg", "--values", "0,90"])
            .args([
                "--param",
                "motion.offset_m",
                "--values",
                "1,2",
                "--shard",
                shard,
                "--json",
                "--out",
            ])
            .arg(dir)
            .output()
            .unwrap();
        assert!(st.status.success());
        let v: serde_json::Value =
            serde_json::from_slice(&st.stdout).expect("--json prints one JSON object");
        assert_eq!(v["rows"].as_array().unwrap().len(), 2);
    }
    let st = common::rig_cmd()
        .args(["sweep", "merge"])
        .arg(&sa)
        .arg(&sb)
        .arg("--out")
        .arg(&merged)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(std::fs::read_to_string(merged.join("sweep.csv")).unwrap().lines().count(), 5);
    assert_png(&merged.join("sweep-drift-multibody.png"));
    assert_svg(&merged.join("sweep-drift-multibody.svg"));
    assert_png(&merged.join("sweep-drift-closed-form.png"));
}

/// `rig run` writes the single-run plots beside the summary.
#[test]
fn run_writes_azimuth_and_tilt_plots() {
    let d = out_dir("run-plots");
    let st = common::rig_cmd()
        .args(["run", "--scenario"])
        .arg(repo("scenarios/paper-positional-phase0.toml"))
        .args([
            "--set",
            "sim.duration_s=40",
            "--set",
            "sim.settle_s=5",
            "--no-record",
            "--json",
            "--out",
        ])
        .arg(&d)
        .output()
        .unwrap();
    assert!(st.status.success());
    for f in ["paper-positional-phase0-azimuth.png", "paper-positional-phase0-tilt.png"] {
        assert_png(&d.join(f));
    }
    assert!(d.join("paper-positional-phase0-azimuth.svg").exists());
}
