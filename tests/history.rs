//! Runs kept as a history, through the real binary: the edit-run loop (edit, run, edit, run,
//! `rig runs`, `rig diff`, `rig compare --run`) without `--force`, keeping both runs; and
//! `--out DIR`, which never leaves the files of two runs of one name mixed.

mod common;
use common::{out_dir, read_json, repo, rig_cmd};
use std::path::Path;
use std::process::Output;

/// `rig ARGS` run in `cwd`.
fn rig_in(cwd: &Path, args: &[&str]) -> Output {
    rig_cmd().current_dir(cwd).args(args).output().expect("rig starts")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A short positional case (40 s, settled after 10 s: a few rolling periods, enough for the
/// fit; the numbers are not what is tested here).
fn ship(epsilon: f64) -> String {
    let base = std::fs::read_to_string(repo("scenarios/paper-positional-phase0.toml")).unwrap();
    let mut doc: toml::Table = base.parse().unwrap();
    doc.insert("name".into(), "ship".into());
    doc["sim"].as_table_mut().unwrap().insert("duration_s".into(), 40.0.into());
    doc["sim"].as_table_mut().unwrap().insert("settle_s".into(), 10.0.into());
    doc["correction"].as_table_mut().unwrap().insert("epsilon_per_s".into(), epsilon.into());
    toml::to_string(&doc).unwrap()
}

/// The ship loop: two runs of an edited scenario file, no --force, both kept; `rig runs`
/// lists both with the newest marked; `rig diff ship~1 ship` names the edited key and the
/// drift that changed; `rig compare --run ship` takes the multibody column from the newest
/// run without running again.
#[test]
fn edit_run_edit_run_keeps_both_runs_and_diffs_them() {
    let cwd = out_dir("history-ship-loop");
    std::fs::write(cwd.join("ship.toml"), ship(0.1)).unwrap();
    let o = rig_in(&cwd, &["run", "--scenario", "ship.toml", "--no-record"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let first = common::read_json(&cwd.join("out/ship/latest/ship.json"));
    std::fs::write(cwd.join("ship.toml"), ship(0.2)).unwrap();
    let o = rig_in(&cwd, &["run", "--scenario", "ship.toml", "--no-record"]);
    assert!(o.status.success(), "the edited scenario runs without --force: {}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("run out/ship/") && stdout.contains("out/ship/latest"), "{stdout}");

    let runs = gyro_rig::output::history::runs_of(&cwd.join("out/ship"));
    assert_eq!(runs.len(), 2, "both runs kept: {runs:?}");
    let second = read_json(&runs[1].join("ship.json"));
    assert_eq!(read_json(&runs[0].join("ship.json")), first, "the first run is untouched");
    assert_eq!(
        std::fs::canonicalize(cwd.join("out/ship/latest")).unwrap(),
        std::fs::canonicalize(&runs[1]).unwrap()
    );
    for (r, v) in runs.iter().zip([&first, &second]) {
        let name = r.file_name().unwrap().to_string_lossy().into_owned();
        let hash = v["provenance"]["scenario_hash"].as_str().unwrap();
        assert!(
            name.ends_with(&format!("-{hash}")) && name.len() == "20261217T172541.123Z-".len() + 16,
            "{name}"
        );
    }

    let o = rig_in(&cwd, &["runs"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let list = text(&o.stdout);
    println!("{list}");
    let dir_name = |r: &std::path::PathBuf| r.file_name().unwrap().to_string_lossy().into_owned();
    let lines: Vec<&str> = runs
        .iter()
        .map(|r| list.lines().find(|l| l.contains(&dir_name(r))).expect("run listed"))
        .collect();
    assert!(
        lines[1].trim_start().starts_with('*') && !lines[0].trim_start().starts_with('*'),
        "newest marked: {list}"
    );
    let drift = gyro_rig::output::table::num(second["drift_deg_per_h"].as_f64());
    assert!(lines[1].contains(&drift), "headline drift {drift}: {list}");

    let o = rig_in(&cwd, &["diff", "ship~1", "ship"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let d = text(&o.stdout);
    println!("{d}");
    let key = d
        .lines()
        .find(|l| l.trim_start().starts_with("correction.epsilon_per_s"))
        .expect("the edited key");
    assert!(key.contains("0.1") && key.contains("0.2"), "{key}");
    let drift_line = d
        .lines()
        .find(|l| l.trim_start().starts_with("drift_deg_per_h "))
        .expect("the drift differs");
    let (a, b) =
        (first["drift_deg_per_h"].as_f64().unwrap(), second["drift_deg_per_h"].as_f64().unwrap());
    assert!(drift_line.contains(&gyro_rig::output::table::num(Some(b - a))), "{drift_line}");
    assert!(!d.contains("scenario: identical"), "{d}");

    let o = rig_in(&cwd, &["compare", "--run", "ship", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        c["multibody"]["drift_deg_per_h"], second["drift_deg_per_h"],
        "the run's own number, not a rerun"
    );
    assert!(c["multibody_from"].as_str().unwrap().ends_with("ship.json"), "{c}");
    let o = rig_in(&cwd, &["compare", "--run", "nothing-of-that-name"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("rig runs"), "{}", text(&o.stderr));
}

/// `--out DIR` writes exactly there, and a rerun never leaves an earlier run's files beside its
/// own: `--no-record --no-plots --force` after a run with recording and plots removes the old
/// recording and plots (they used to stay, their headers saying another drift than the summary).
#[test]
fn a_rerun_into_out_leaves_no_file_of_the_earlier_run() {
    let dir = out_dir("history-out-rerun");
    let d = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec![
            "run",
            "--mode",
            "positional",
            "--set",
            "sim.duration_s=20",
            "--set",
            "sim.settle_s=5",
            "--out",
            d,
        ];
        a.extend_from_slice(extra);
        rig_in(&dir, &a)
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files.len(), 7, "summary, recording, samples, four plot files: {files:?}");
    let o = run(&["--no-record", "--no-plots", "--force", "--set", "motion.roll_phase_deg=90"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let want = ["paper-positional-phase0.json", "paper-positional-phase0.samples.arrow"];
    assert_eq!(left, want, "only the new run's summary and samples");
    assert_eq!(
        read_json(&dir.join("paper-positional-phase0.json"))["provenance"]["scenario"]["motion"]["roll_phase_deg"],
        90.0
    );
    assert!(!dir.join("paper-positional-phase0").exists(), "--out does not make a history");
    // --force only means something with --out.
    let o = rig_in(&dir, &["run", "--mode", "positional", "--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}

/// Sweeps and programme runs are kept in the history as runs are: two different sweeps of one
/// scenario without --out both kept (each says where it wrote), `rig runs` lists them as
/// sweeps beside a programme run, `rig diff` of the two names the swept values that differ,
/// and `--resume` without --out finishes the newest. About 2 s of CPU (six 20-s runs).
#[test]
fn sweeps_and_programmes_are_kept_in_the_history() {
    let cwd = out_dir("history-sweeps");
    let scen = repo("scenarios/paper-positional-phase0.toml").display().to_string();
    let sweep = |values: &str, extra: &[&str]| {
        let mut args = vec!["sweep", "--scenario", &scen, "--set", "sim.duration_s=20"];
        args.extend(["--set", "sim.settle_s=5", "--param", "motion.roll_phase_deg"]);
        args.extend(["--values", values, "--jobs", "1"]);
        args.extend(extra);
        rig_in(&cwd, &args)
    };
    let (a, b) = (sweep("0,90", &[]), sweep("0,45", &[]));
    for o in [&a, &b] {
        assert!(o.status.success(), "{}", text(&o.stderr));
        let stdout = text(&o.stdout);
        assert!(stdout.contains("files out/sweep-paper-positional-phase0/"), "{stdout}");
    }
    let name_dir = cwd.join("out/sweep-paper-positional-phase0");
    let dirs: Vec<_> = std::fs::read_dir(&name_dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_type().unwrap().is_dir())
        .map(|e| e.path())
        .collect();
    assert_eq!(dirs.len(), 2, "two sweeps, two directories: {dirs:?}");
    assert!(dirs.iter().all(|d| d.join("sweep.json").is_file() && d.join("sweep.csv").is_file()));
    let newest = name_dir.join("latest").join("sweep.json");
    assert_eq!(read_json(&newest)["params"][0]["values"][1], "45", "latest is the newest");

    let programme = cwd.join("p.toml");
    std::fs::write(
        &programme,
        format!(
            "name = \"p\"\n[[test]]\nname = \"t\"\nscenario = \"{scen}\"\nset = {{ \"sim.duration_s\" = 20.0, \"sim.settle_s\" = 5.0 }}\n\
             [[test.criterion]]\nfield = \"drift_deg_per_h\"\ncomparison = \"abs<=\"\nlimit = 100.0\nsource = \"rig\"\nnote = \"any drift: the history is tested\"\n"
        ),
    )
    .unwrap();
    let p = rig_in(&cwd, &["programme", "run", "p.toml", "--jobs", "1"]);
    assert_eq!(p.status.code(), Some(0), "{}{}", text(&p.stdout), text(&p.stderr));
    assert!(cwd.join("out/programme-p/latest/results.json").is_file());

    let o = rig_in(&cwd, &["runs"]);
    let list = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let kinds = |k: &str| list.lines().filter(|l| l.split_whitespace().nth(1) == Some(k)).count();
    assert_eq!((kinds("sweep"), kinds("programme")), (2, 1), "{list}");

    let o =
        rig_in(&cwd, &["diff", "sweep-paper-positional-phase0~1", "sweep-paper-positional-phase0"]);
    let d = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        d.contains("params[0].values[1]: a 90 · b 45") && d.contains("rows[1].drift_deg_per_h"),
        "{d}"
    );

    // --resume without --out: the newest sweep, its points all finished, runs nothing again.
    let r = sweep("0,45", &["--resume", "--json"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let dirs_after = std::fs::read_dir(&name_dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_type().unwrap().is_dir())
        .count();
    assert_eq!(dirs_after, 2, "resumed into the newest, not a new directory");
}
