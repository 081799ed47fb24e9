//! Where a scenario comes from, through the real binary: every command takes `--mode` and
//! built-in scenario names wherever it takes `--scenario`; `rig scenarios` lists the built-ins;
//! `rig check --print` writes a file that reads back; one path rule (a path in a file is
//! relative to that file, a path on the command line to the current directory, built-in
//! models by name), so copied and installed scenarios keep working.

mod common;
use common::{out_dir, repo, rig_cmd};
use std::path::Path;
use std::process::Output;

fn rig_in(cwd: &Path, args: &[&str]) -> Output {
    rig_cmd().current_dir(cwd).args(args).output().expect("rig starts")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), text(&o.stderr));
    text(&o.stdout)
}

/// Short runs: a few rolling periods (the numbers are not what is tested here).
const SHORT: [&str; 4] = ["--set", "sim.duration_s=16", "--set", "sim.settle_s=4"];

/// `--mode` and `--scenario NAME` reach analytic, compare, motion, sweep, check and bench (they
/// used to reach `rig run` only: "unexpected argument '--mode'").
#[test]
fn every_command_takes_mode_and_builtin_names() {
    let cwd = out_dir("sources-every-command");
    let a: serde_json::Value =
        serde_json::from_str(&ok(&rig_in(&cwd, &["analytic", "--mode", "positional"]))).unwrap();
    assert_eq!(a["scenario"], "paper-positional-phase0");
    let a: serde_json::Value = serde_json::from_str(&ok(&rig_in(
        &cwd,
        &["analytic", "--scenario", "paper-positional-phase90"],
    )))
    .unwrap();
    assert_eq!(a["scenario"], "paper-positional-phase90");
    let mut args = vec!["compare", "--mode", "positional", "--json"];
    args.extend(SHORT);
    let c: serde_json::Value = serde_json::from_str(&ok(&rig_in(&cwd, &args))).unwrap();
    assert!(c["multibody"]["drift_deg_per_h"].as_f64().is_some(), "{c}");
    let csv = ok(&rig_in(
        &cwd,
        &[
            "motion",
            "--scenario",
            "two-harmonic-positional",
            "--set",
            "sim.duration_s=2",
            "--set",
            "sim.settle_s=1",
            "--rate-hz",
            "10",
        ],
    ));
    assert_eq!(
        csv.lines().filter(|l| l.chars().next().is_some_and(|c| c.is_ascii_digit())).count(),
        21,
        "{csv}"
    );
    let mut args = vec![
        "sweep",
        "--scenario",
        "paper-positional-phase0",
        "--param",
        "motion.roll_phase_deg",
        "--values",
        "0,90",
    ];
    args.extend(SHORT);
    args.extend(["--jobs", "1", "--out", "sw"]);
    ok(&rig_in(&cwd, &args));
    assert_eq!(common::read_json(&cwd.join("sw/sweep.json"))["rows"].as_array().unwrap().len(), 2);
    for args in [
        &["check", "--mode", "none"][..],
        &["check", "paper-integral"],
        &["check", "--scenario", "sea-state-rough"],
    ] {
        ok(&rig_in(&cwd, args));
    }
    // Completions and parsing know the allowed modes: a wrong one is a usage error naming them.
    let o = rig_in(&cwd, &["bench", "--mode", "gyrocompass"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("integral-positional"), "{}", text(&o.stderr));
    let o = rig_in(&cwd, &["analytic", "--scenario", "no-such-case"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("no built-in scenario")
            && text(&o.stderr).contains("paper-integral"),
        "{}",
        text(&o.stderr)
    );
    let o = rig_in(&cwd, &["analytic"]);
    assert_eq!(o.status.code(), Some(2), "a command other than run needs a scenario");
}

/// `rig scenarios` lists every built-in with its description; every one of them prints with
/// `rig check NAME --print` to a file (the "ok" line on stderr) that `rig check` accepts from
/// another directory and that is the same scenario (same hash).
#[test]
fn every_builtin_prints_to_a_file_that_reads_back() {
    let cwd = out_dir("sources-print");
    let list = ok(&rig_in(&cwd, &["scenarios"]));
    let names = gyro_rig::config::builtin::names();
    // The binary carries every shipped scenario: one built-in per TOML in scenarios/, by name.
    let mut shipped: Vec<String> =
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios"))
            .unwrap()
            .filter_map(|e| {
                let p = e.unwrap().path();
                let stem = p.file_stem()?.to_str()?.to_string();
                (p.extension()? == "toml").then_some(stem)
            })
            .collect();
    shipped.sort();
    let mut carried: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    carried.sort();
    assert_eq!(carried, shipped, "built-in scenarios against scenarios/*.toml");
    for n in &names {
        assert!(list.lines().any(|l| l == *n), "{n} not listed:\n{list}");
    }
    std::fs::create_dir_all(cwd.join("elsewhere")).unwrap();
    for n in names {
        let o = rig_in(&cwd, &["check", n, "--print"]);
        let printed = ok(&o);
        assert!(
            text(&o.stderr).contains(": ok ("),
            "{n}: the ok line goes to stderr: {}",
            text(&o.stderr)
        );
        let file = cwd.join("elsewhere").join(format!("{n}.toml"));
        std::fs::write(&file, &printed).unwrap();
        let back = ok(&rig_in(&cwd.join("elsewhere"), &["check", &format!("{n}.toml"), "--print"]));
        let hash =
            |t: &str| t.lines().next().unwrap().split("scenario hash ").nth(1).map(str::to_string);
        assert_eq!(hash(&back), hash(&printed), "{n}: read back as another scenario:\n{printed}");
    }
}

/// A copy of `scenarios/` elsewhere keeps working: the marine model is named `builtin:marine_dg`
/// (it was `../models/marine_dg.xml`, which the copy does not have), the recorded motion is
/// beside its scenario.
#[test]
fn a_copied_scenarios_folder_keeps_working() {
    let cwd = out_dir("sources-copied");
    let copy = cwd.join("my-scenarios");
    std::fs::create_dir_all(&copy).unwrap();
    for e in std::fs::read_dir(repo("scenarios")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, copy.join(p.file_name().unwrap())).unwrap();
    }
    for e in std::fs::read_dir(&copy).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let rel = format!("my-scenarios/{}", p.file_name().unwrap().to_string_lossy());
            ok(&rig_in(&cwd, &["check", &rel]));
        }
    }
}

/// One path rule for `motion.file` and `sim.model_path`: in a file, relative to the file; in a
/// `--set`, relative to the current directory (`--set motion.file=local.csv` used to resolve
/// against the scenario's folder while `--set sim.model_path=` resolved against the current
/// directory).
#[test]
fn paths_in_files_are_relative_to_the_file_and_on_the_command_line_to_the_directory() {
    let cwd = out_dir("sources-paths");
    std::fs::create_dir_all(cwd.join("sub")).unwrap();
    let csv = std::fs::read_to_string(repo("scenarios/recorded-two-harmonic.csv")).unwrap();
    let xml = std::fs::read_to_string(repo("models/directional_gyro.xml")).unwrap();
    // In the file: both beside it, in sub/.
    std::fs::write(cwd.join("sub/m.csv"), &csv).unwrap();
    std::fs::write(cwd.join("sub/g.xml"), &xml).unwrap();
    let scen = "name = \"p\"\n[sim]\nduration_s = 20\nsettle_s = 5\nrecord_hz = 50\ntimestep_s = 0.0033333333333333335\nmodel_path = \"g.xml\"\n[motion]\nfile = \"m.csv\"\n";
    std::fs::write(cwd.join("sub/s.toml"), scen).unwrap();
    ok(&rig_in(&cwd, &["check", "sub/s.toml"]));
    // On the command line: relative to the current directory, not to sub/.
    std::fs::write(cwd.join("here.csv"), &csv).unwrap();
    std::fs::write(cwd.join("here.xml"), &xml).unwrap();
    ok(&rig_in(
        &cwd,
        &[
            "check",
            "sub/s.toml",
            "--set",
            "motion.file=here.csv",
            "--set",
            "sim.model_path=here.xml",
        ],
    ));
    let o = rig_in(&cwd, &["check", "sub/s.toml", "--set", "motion.file=m.csv"]);
    assert_eq!(o.status.code(), Some(2), "m.csv is in sub/, not in the current directory");
    assert!(text(&o.stderr).contains("m.csv"), "{}", text(&o.stderr));
    // The resolved scenario names the files so that it reads back from anywhere.
    let printed = ok(&rig_in(&cwd, &["check", "sub/s.toml", "--print"]));
    std::fs::create_dir_all(cwd.join("other/deeper")).unwrap();
    std::fs::write(cwd.join("other/deeper/r.toml"), &printed).unwrap();
    ok(&rig_in(&cwd.join("other"), &["check", "deeper/r.toml"]));
    // An unknown built-in model is named with the known ones.
    let o =
        rig_in(&cwd, &["check", "--mode", "positional", "--set", "sim.model_path=builtin:nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("builtin:marine_dg"), "{}", text(&o.stderr));
}
