//! Sweep statistics and exact merges: `rig sweep` writes `statistics` into sweep.json and a
//! histogram; shards merged by `rig sweep merge` carry exactly the bits of the shards' rows and
//! of a single-process sweep of the same points.

mod common;
use common::{out_dir, repo};
use std::path::Path;
use std::process::Command;

fn sweep(args: &[&str], out: &Path) {
    let st = Command::new(env!("CARGO_BIN_EXE_rig"))
        .args(["sweep", "--scenario"])
        .arg(repo("scenarios/paper-positional-phase0.toml"))
        .args(["--set", "sim.duration_s=20", "--set", "sim.settle_s=5"])
        .args(["--param", "motion.roll_phase_deg", "--values", "0,45,90,135,180"])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
}

fn json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap()
}

fn csv_rows(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("sweep.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(String::from)
        .collect()
}

/// CSV line without its last column (wall_time_s, the one field that depends on the load).
fn without_wall(line: &str) -> &str {
    line.rsplit_once(',').unwrap().0
}

#[test]
fn merged_shards_equal_single_sweep_bit_for_bit() {
    let (one, a, b, c, merged) = (
        out_dir("mc-one"),
        out_dir("mc-shard-1"),
        out_dir("mc-shard-2"),
        out_dir("mc-shard-3"),
        out_dir("mc-merged"),
    );
    sweep(&["--jobs", "2"], &one);
    for (k, d) in [&a, &b, &c].into_iter().enumerate() {
        sweep(&["--jobs", "1", "--shard", &format!("{}/3", k + 1)], d);
    }
    let st = Command::new(env!("CARGO_BIN_EXE_rig"))
        .args(["sweep", "merge"])
        .args([&c, &a, &b])
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));

    // The merge copies rows: every CSV line of the merged sweep, wall time included, is a
    // shard's line byte for byte, in index order.
    let mut from_shards: Vec<String> = [&a, &b, &c].iter().flat_map(|d| csv_rows(d)).collect();
    from_shards.sort_by_key(|l| l.split(',').next().unwrap().parse::<usize>().unwrap());
    assert_eq!(csv_rows(&merged), from_shards);
    // The JSON rows too (as text: serde_json's Value compares numbers as f64 already parsed).
    let rows_text = |d: &Path| -> Vec<String> {
        json(d)["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| serde_json::to_string(r).unwrap())
            .collect()
    };
    let mut shard_json: Vec<String> = [&a, &b, &c].iter().flat_map(|d| rows_text(d)).collect();
    shard_json.sort_by_key(|r| {
        serde_json::from_str::<serde_json::Value>(r).unwrap()["index"].as_u64().unwrap()
    });
    assert_eq!(rows_text(&merged), shard_json);

    // Against the single-process sweep: identical in every column but wall time, and the
    // statistics (which never use wall time) identical to the last bit.
    let single: Vec<String> = csv_rows(&one).iter().map(|l| without_wall(l).to_string()).collect();
    let merged_rows: Vec<String> =
        csv_rows(&merged).iter().map(|l| without_wall(l).to_string()).collect();
    assert_eq!(merged_rows, single);
    let stats = |d: &Path| serde_json::to_string(&json(d)["statistics"]).unwrap();
    assert_eq!(stats(&merged), stats(&one));
}

/// `statistics` for each output: mean, std, Student-t 95% interval and n over the five points,
/// checked against the rows themselves; and the histogram is written.
#[test]
fn sweep_json_has_statistics_and_histogram() {
    let d = out_dir("mc-stats");
    sweep(&["--jobs", "2"], &d);
    let v = json(&d);
    let drift: Vec<f64> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["drift_deg_per_h"].as_f64().unwrap())
        .collect();
    assert_eq!(drift.len(), 5);
    let s = &v["statistics"]["drift_deg_per_h"];
    let n = drift.len() as f64;
    let mean = drift.iter().sum::<f64>() / n;
    let std = (drift.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert_eq!(s["n"].as_u64(), Some(5));
    // Same sums in the same order: equal to rounding of the last operation.
    assert!((s["mean"].as_f64().unwrap() - mean).abs() <= 1e-12 * mean.abs());
    assert!((s["std"].as_f64().unwrap() - std).abs() <= 1e-12 * std);
    // t₀.₉₇₅ with 4 degrees of freedom, from the table: 2.776445105.
    let half = 2.776445105 * std / n.sqrt();
    let ci = s["ci95"].as_array().unwrap();
    assert!(
        (ci[0].as_f64().unwrap() - (mean - half)).abs() < 1e-8
            && (ci[1].as_f64().unwrap() - (mean + half)).abs() < 1e-8
    );
    for key in [
        "simplified.drift_deg_per_h",
        "analytic.drift_deg_per_h",
        "tilt_amplitude_deg",
        "simplified.tilt_amplitude_deg",
        "analytic.tilt_amplitude_deg",
        "azimuth_swing_deg",
    ] {
        assert_eq!(v["statistics"][key]["n"].as_u64(), Some(5), "{key}");
    }
    let png = std::fs::read(d.join("sweep-histogram.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(
        std::fs::read_to_string(d.join("sweep-histogram.svg")).unwrap().contains("drift (deg/h)")
    );
}
