//! An instrument from outside the rig keeps its samples as the rig's own do: a run of the rate
//! gyro through the registry writes `<name>.samples.arrow`, whose CSV and Parquet exports, read
//! back with the `csv` and `parquet` crates' readers, hold the run's in-memory samples to the
//! last bit, each column with its unit; and its own binary (`cli::main_with`) has `export`.
//! One 4-s run of 1-ms steps and one of the binary's: about 0.3 s of CPU.

use gyro_rig::instrument::{RunOptions, options::columns};
use gyro_rig::output::export::{Column, Format, export, to_csv, to_parquet};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rate-gyro-export-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bits(cols: &[Column]) -> Vec<(String, String, Vec<u64>)> {
    cols.iter()
        .map(|c| (c.name.clone(), c.unit.clone(), c.values.iter().map(|v| v.to_bits()).collect()))
        .collect()
}

#[test]
fn its_samples_round_trip_through_csv_and_parquet() {
    gyro_rig::instruments::register(&[&rate_gyro::RateGyro]).unwrap();
    let s = gyro_rig::config::source::Source::named("rate-gyro-turn")
        .and_then(|s| s.load(&[]))
        .and_then(gyro_rig::instruments::checked)
        .unwrap();
    let dir = scratch("lib");
    let o = RunOptions { out_dir: Some(dir.clone()), ..RunOptions::default() };
    let out = gyro_rig::instruments::run(&s, &o).unwrap();
    let want = columns(out.samples.as_ref());
    let names: Vec<_> = want.iter().map(|c| (c.name.as_str(), c.unit.as_str())).collect();
    assert_eq!(names, [("t_s", "s"), ("deflection_rad", "rad"), ("input_rate_rad_s", "rad/s")]);
    assert!(want[0].values.len() > 10);
    let reference = dir.to_str().unwrap();
    let csv = export(reference, Path::new("out"), Format::Csv, None).unwrap();
    assert_eq!(bits(&to_csv::read(&csv.data).unwrap()), bits(&want));
    let pq = export(reference, Path::new("out"), Format::Parquet, None).unwrap();
    let (cols, summary) = to_parquet::read(&pq.data).unwrap();
    assert_eq!(bits(&cols), bits(&want));
    let summary: serde_json::Value = serde_json::from_str(&summary.unwrap()).unwrap();
    assert_eq!(summary["instrument"], "rate-gyro", "the summary in the file's metadata");

    let d = scratch("bin");
    let bin = env!("CARGO_BIN_EXE_rate-gyro");
    let rg = |args: &[&str]| std::process::Command::new(bin).args(args).current_dir(&d).output();
    let o = rg(&["run", "--instrument", "rate-gyro", "--out", "o", "--no-record", "--no-plots"]);
    assert!(o.unwrap().status.success());
    let o = rg(&["export", "o", "--format", "csv"]).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(bits(&to_csv::read(&d.join("o/rate-gyro-turn.csv")).unwrap()), bits(&want));
}
