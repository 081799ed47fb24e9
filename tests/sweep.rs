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
    assert!(r.rows[0].get("drift_deg_per_h").is_some());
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
    assert!(csv.starts_with("index,motion.roll_phase_deg,status,drift_deg_per_h"));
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

/// A sweep's row says what the point's run says: its quality warnings (σ = 0.02 rad/s in a 50-s
/// window is flagged, as `rig run` flags it; the row used to say only `ok`) and the summary's
/// other headline numbers, equal to those of the same point run on its own.
#[test]
fn rows_carry_warnings_and_the_headline_numbers_of_the_run() {
    let s = spec(vec![Param {
        key: "motion.frequency_rad_s".into(),
        values: vec!["1".into(), "0.02".into()],
    }]);
    let r = sweep::run(&s, 2, None, None, false);
    assert!(r.rows.iter().all(|x| x.status == "ok"), "{:?}", r.rows);
    assert!(r.rows[0].warnings.is_empty(), "{:?}", r.rows[0].warnings);
    assert!(r.rows[1].warnings.iter().any(|w| w.contains("period")), "{:?}", r.rows[1].warnings);
    for (row, v) in r.rows.iter().zip(["1", "0.02"]) {
        let alone = common::run(&s.scenario(&[v.to_string()]).unwrap()).summary;
        assert_eq!(row.warnings, alone.head.warnings);
        assert_eq!(row.get("tilt_mean_deg"), alone.tilt_mean_deg);
        assert_eq!(row.get("analytic.tilt_mean_deg"), alone.analytic.tilt_mean_deg);
        assert_eq!(row.get("gimbal_error_mean_deg"), alone.gimbal_error_mean_deg);
        assert_eq!(row.get("gimbal_error_amplitude_deg"), alone.gimbal_error_amplitude_deg);
        assert_eq!(row.get("velocity_estimate_m_s"), alone.velocity_estimate_m_s);
        assert!(row.get("tilt_mean_deg").is_some() && row.get("gimbal_error_mean_deg").is_some());
    }
    let csv = r.csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"wall_time_s"), "wall time stays last");
    for col in [
        "warnings",
        "tilt_mean_deg",
        "analytic.gimbal_error_amplitude_deg",
        "velocity_estimate_m_s",
    ] {
        assert!(header.contains(&col), "{col} in {header:?}");
    }
    assert!(csv.lines().nth(2).unwrap().contains("period"), "{csv}");
    assert!(r.statistics.contains_key("tilt_mean_deg"));
}

/// `rig` through the binary in `dir`.
fn rig_in(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    common::rig_cmd().current_dir(dir).args(args).output().expect("rig starts")
}

/// A sweep is extended with new values by `--resume` (it used to be refused: "2 values vs 3"):
/// the finished points are kept, not run again (their rows, wall time included, are the first
/// run's), only the new value runs; a descending range over the same values runs nothing new.
#[test]
fn resume_extends_a_sweep_keeping_finished_points() {
    let dir = out_dir("sweep-extend");
    let sweep = |values: &str| {
        let o = rig_in(
            &dir,
            &[
                "sweep",
                "--mode",
                "positional",
                "--set",
                "sim.duration_s=12",
                "--set",
                "sim.settle_s=2",
                "--param",
                "motion.roll_phase_deg",
                "--values",
                values,
                "--jobs",
                "1",
                "--out",
                "s",
                "--resume",
            ],
        );
        assert!(o.status.success(), "{values}: {}", String::from_utf8_lossy(&o.stderr));
        SweepResult::read(&dir.join("s")).unwrap()
    };
    let first = sweep("0,90");
    let more = sweep("0,90,180");
    assert_eq!(more.rows.len(), 3);
    assert_eq!(more.rows[..2], first.rows[..], "finished points kept as they were");
    assert_eq!(more.rows[2].values, ["180"]);
    let down = sweep("180:0:90");
    assert_eq!(down.params[0].values, ["180", "90", "0"]);
    let find = |r: &SweepResult, v: &str| r.rows.iter().find(|x| x.values == [v]).unwrap().clone();
    for v in ["0", "90", "180"] {
        let (a, b) = (find(&more, v), find(&down, v));
        assert_eq!(
            (a.wall_time_s, a.get("drift_deg_per_h")),
            (b.wall_time_s, b.get("drift_deg_per_h")),
            "{v} ran again"
        );
    }
    // Another key is another sweep: refused, naming it.
    let o = rig_in(
        &dir,
        &[
            "sweep",
            "--mode",
            "positional",
            "--param",
            "motion.pitch_amplitude_deg",
            "--values",
            "1",
            "--out",
            "s",
            "--resume",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("motion.pitch_amplitude_deg"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Merge refusals name the directories: a point in two shard directories (or one given twice)
/// and shards of different sweeps (it used to name the scenario twice and not say where).
#[test]
fn merge_refusals_name_the_directories() {
    let dir = out_dir("sweep-merge-names");
    let shard = |name: &str, duration: &str| {
        let o = rig_in(
            &dir,
            &[
                "sweep",
                "--mode",
                "positional",
                "--set",
                &format!("sim.duration_s={duration}"),
                "--set",
                "sim.settle_s=2",
                "--param",
                "motion.roll_phase_deg",
                "--values",
                "0,90",
                "--shard",
                "1/2",
                "--jobs",
                "1",
                "--out",
                name,
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    shard("a", "12");
    shard("b", "13");
    let o = rig_in(&dir, &["sweep", "merge", "a", "a", "--out", "m"]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("point 0 (0) is twice in a"), "{err}");
    let o = rig_in(&dir, &["sweep", "merge", "a", "b", "--out", "m"]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("a and b hold different sweeps") && err.contains("sim.duration_s=13"),
        "{err}"
    );
}
