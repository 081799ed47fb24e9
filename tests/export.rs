//! `rig export` and the run's samples file, for every instrument of the rig (the rate-gyro
//! example's crate has its own, examples/rate_gyro/tests/export.rs): a short run through the
//! registry writes `<name>.samples.arrow` beside its summary; its CSV and its Parquet, read back
//! with the `csv` and `parquet` crates' readers, hold every value of the run's in-memory samples
//! to the last bit, each column with its unit; the Parquet file carries the summary, the CSV has
//! it beside it. Then the command line: a run named as `rig diff` names one, and bad input
//! (no such run, a run without samples, an unknown format, a path that cannot be written), each
//! a message naming it and exit 2. What it costs: three runs of 10–20 simulated seconds and two
//! of the binary's, about 2 s of CPU on the 2-core VM.

use gyro_rig::config::scenario::Scenario;
use gyro_rig::instrument::{RunOptions, RunOutput, options::columns};
use gyro_rig::output::export::{Column, Format, export, record, to_csv, to_parquet};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rig");

/// A fresh, empty directory under target/.
fn scratch(name: &str) -> PathBuf {
    let d =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("target/test-out/export-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A built-in scenario with overrides, as the command line loads it.
fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = gyro_rig::config::source::Source::named(name).and_then(|s| s.load(&sets)).unwrap();
    gyro_rig::instruments::checked(s).unwrap()
}

/// The run into `dir` through the registry (summary and samples file, no recording or plots).
fn run_into(s: &Scenario, dir: &Path) -> RunOutput {
    let o = RunOptions { out_dir: Some(dir.to_path_buf()), ..RunOptions::default() };
    let out = gyro_rig::instruments::run(s, &o).expect("the run");
    assert!(!out.summary.head().diverged, "{:?}", out.summary.head().divergence_reason);
    out
}

/// Same names, units and values bit for bit (NaN included), column by column.
fn assert_same(what: &str, got: &[Column], want: &[Column]) {
    let names =
        |c: &[Column]| c.iter().map(|c| (c.name.clone(), c.unit.clone())).collect::<Vec<_>>();
    assert_eq!(names(got), names(want), "{what}: names and units");
    for (g, w) in got.iter().zip(want) {
        let bits = |c: &Column| c.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(g), bits(w), "{what}: column {} differs", w.name);
    }
}

/// Exports the run in `dir` as CSV and Parquet and holds both, read back, to the in-memory
/// samples; every column has a unit, and the row count is the observations'.
fn round_trip(s: &Scenario, dir: &Path) {
    let out = run_into(s, dir);
    let want = columns(out.samples.as_ref());
    let series = out.samples.series();
    assert_eq!(want.len(), series.iter().map(|x| x.columns).sum::<usize>());
    assert_eq!(want[0].name, "t_s");
    assert!(want[0].values.len() > 10, "{} observations", want[0].values.len());
    for c in &want {
        assert!(!c.unit.is_empty(), "{}: column {} has no unit", s.name, c.name);
        assert_eq!(c.values.len(), want[0].values.len(), "{}", c.name);
    }
    let reference = dir.to_str().unwrap();
    let csv = export(reference, Path::new("unused"), Format::Csv, None).unwrap();
    assert_eq!(csv.data, dir.join(format!("{}.csv", s.name)));
    assert_eq!(csv.summary, Some(dir.join(format!("{}.json", s.name))), "the run's own summary");
    assert_eq!((csv.rows, csv.columns), (want[0].values.len(), want.len()));
    assert_same(&format!("{} CSV", s.name), &to_csv::read(&csv.data).unwrap(), &want);
    let pq = dir.join("elsewhere/samples.parquet");
    let e = export(reference, Path::new("unused"), Format::Parquet, Some(&pq)).unwrap();
    assert_eq!(e.data, pq);
    let (cols, summary) = to_parquet::read(&pq).unwrap();
    assert_same(&format!("{} Parquet", s.name), &cols, &want);
    let written = std::fs::read_to_string(dir.join(format!("{}.json", s.name))).unwrap();
    assert_eq!(summary.as_deref(), Some(written.as_str()), "the summary in the file's metadata");
    // A CSV elsewhere takes a copy of the summary beside it.
    let other = dir.join("elsewhere/run.csv");
    let e = export(reference, Path::new("unused"), Format::Csv, Some(&other)).unwrap();
    assert_eq!(e.summary, Some(dir.join("elsewhere/run.json")));
    assert_eq!(std::fs::read_to_string(dir.join("elsewhere/run.json")).unwrap(), written);
}

/// The directional gyro: 15 scalars, the deck's 6 coordinates and rates, two 3-vectors.
#[test]
fn the_directional_gyro_round_trips() {
    let s = scenario("paper-integral", &["sim.duration_s=10", "sim.settle_s=5"]);
    round_trip(&s, &scratch("gyro"));
}

#[test]
fn the_gyrocompass_round_trips() {
    let s = scenario(
        "gyrocompass-settle-45N",
        &["sim.duration_s=20", "sim.settle_s=10", "sim.record_hz=5"],
    );
    round_trip(&s, &scratch("compass"));
}

/// The twin-gyro compass: its linkage's scissor angle and common turn are columns too.
#[test]
fn the_twin_gyro_compass_round_trips_with_its_linkage() {
    let s = scenario(
        "gyrocompass-rolling-intercardinal-twin",
        &["sim.duration_s=20", "sim.settle_s=10", "sim.record_hz=5"],
    );
    let dir = scratch("twin");
    round_trip(&s, &dir);
    let (cols, _) = to_parquet::read(&dir.join("elsewhere/samples.parquet")).unwrap();
    let names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["t_s", "azimuth_rad", "tilt_rad", "heading_error_rad", "scissor_rad", "common_rad"]
    );
    let (scissor, common) = (&cols[4], &cols[5]);
    assert_eq!((scissor.unit.as_str(), common.unit.as_str()), ("rad", "rad"));
    // The rolling works the scissor against its spring: up to 8.75e-4 rad measured over these
    // 20 s (bound 3×, and a tenth of it: the column is the linkage's, not zeros); the linkage
    // holds the two frames' common turn at 1.45e-7 rad (bound 3×).
    let max = |c: &Column| c.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(max(scissor) < 2.6e-3 && max(scissor) > 8.75e-5, "scissor {}", max(scissor));
    assert!(max(common) < 4.5e-7, "common {}", max(common));
}

#[test]
fn the_vertical_gyro_round_trips() {
    let s = scenario("vertical-acceleration-0-60", &["sim.duration_s=10", "sim.record_hz=10"]);
    round_trip(&s, &scratch("vertical"));
}

/// Runs `rig ARGS` in `dir`: exit code, stdout, stderr.
fn rig(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).current_dir(dir).output().expect("the binary runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.code().unwrap_or(-1), text(&o.stdout), text(&o.stderr))
}

/// A run of the history named by its scenario's name exports into its own directory; bad input
/// is named, exit 2.
#[test]
fn the_command_exports_a_named_run_and_names_bad_input() {
    let d = scratch("cli");
    let name = "paper-integral";
    let run = ["run", "--scenario", name, "--set", "sim.duration_s=5", "--set", "sim.settle_s=2"];
    let (code, out, err) = rig(&d, &[&run[..], &["--no-record", "--no-plots"]].concat());
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains(&format!("{name}{}", record::SUFFIX)), "the files line names it: {out}");
    let (code, out, err) = rig(&d, &["export", name, "--format", "parquet"]);
    assert_eq!(code, 0, "{out}{err}");
    let latest = d.join(format!("out/{name}/latest"));
    assert!(latest.join(format!("{name}.parquet")).is_file(), "{out}");
    assert!(out.contains("rows ×") && out.contains(".parquet"), "{out}");

    let bad = |args: &[&str], says: &[&str]| {
        let (code, out, err) = rig(&d, args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        for s in says {
            assert!(err.contains(s), "{args:?}: {s:?} not in {err}");
        }
    };
    bad(&["export", "no-such-run", "--format", "csv"], &["no-such-run", "no such"]);
    bad(&["export", name, "--format", "xlsx"], &["xlsx", "csv", "parquet"]);
    bad(&["export", name, "--format", "csv", "--out", "/proc/rig.csv"], &["/proc/rig.csv"]);
    bad(&["export", name, "--format", "csv", "--out", "out"], &["a directory"]);
    std::fs::remove_file(latest.join(format!("{name}{}", record::SUFFIX))).unwrap();
    bad(&["export", name, "--format", "csv"], &["keeps no samples", record::SUFFIX]);
}
