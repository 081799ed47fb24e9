//! Helpers shared by the integration tests.
#![allow(dead_code)]

use gyro_rig::experiment::{self, RunOptions, RunOutput};
use gyro_rig::config::scenario::Scenario;
use std::path::PathBuf;

pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Loads `scenarios/<name>.toml` with overrides.
pub fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&repo(&format!("scenarios/{name}.toml")), &sets).expect("scenario loads")
}

/// Runs without writing anything.
pub fn run(s: &Scenario) -> RunOutput {
    experiment::run(s, &RunOptions::default()).expect("run completes")
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A fresh, empty output directory under target/.
pub fn out_dir(name: &str) -> PathBuf {
    let d = repo(&format!("target/test-out/{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The `rig` binary of this build, ready for arguments.
pub fn rig_cmd() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_rig"))
}

/// A JSON file, parsed.
pub fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}
