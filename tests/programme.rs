//! Test programmes through the binary: exit codes (0 pass, 4 a limit failed, 5 not judged,
//! 2 bad input), the JUnit failure, a SIGKILL and `--resume` against an uninterrupted run,
//! two shards merged against one process, and the shipped programmes.

mod common;
use common::{out_dir, read_json, repo, rig_cmd};
use std::path::{Path, PathBuf};
use std::process::Output;

fn programme_file(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("programme.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut c = rig_cmd();
    c.args(["programme", "run"]).arg(file).arg("--out").arg(out).args(extra);
    c.output().unwrap()
}

/// `results.json` without `timing`, the only part that depends on the machine.
fn results_without_timing(dir: &Path) -> serde_json::Value {
    let mut v = read_json(&dir.join("results.json"));
    v.as_object_mut().unwrap().remove("timing");
    v
}

/// A still deck (no Earth): the closed-form drift is 0, so a percentage of it cannot judge.
const SMALL: &str = r#"
name = "small"
[[test]]
name = "rolling"
scenario = "paper-positional-phase0"
set = { "sim.duration_s" = 60.0, "sim.settle_s" = 20.0 }
[[test.criterion]]
name = "passes"
field = "drift_deg_per_h"
comparison = "abs<="
limit = 4.0
unit = "deg/10min"
[[test.criterion]]
name = "fails"
field = "drift_deg_per_h"
comparison = "abs<="
limit = 1.0
unit = "deg/h"
"#;

/// 24 deg/h passes, 1 deg/h fails (the paper's deck drifts at −5.2 deg/h): exit 4, a
/// `<failure>` for that criterion alone in junit.xml, the verdict first in the report, plots
/// embedded; the limit changed to pass and resumed, exit 0 with nothing run again; a closed
/// form of 0 gives exit 5 and a `<skipped>`; a different programme in the directory is
/// refused without --force or --resume.
#[test]
fn a_failed_limit_exits_4_with_a_junit_failure() {
    let dir = out_dir("programme-fail");
    let file = programme_file(&dir, SMALL);
    let out = dir.join("report");
    let o = run(&file, &out, &["--jobs", "1"]);
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert_eq!(junit.matches("<failure").count(), 1, "{junit}");
    assert!(junit.contains("name=\"fails\"") && junit.contains("failures=\"1\""), "{junit}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let verdict = html.find("id=\"verdict\"").unwrap();
    assert!(verdict < html.find("id=\"results\"").unwrap(), "verdict before the table");
    assert!(html[verdict..].starts_with("id=\"verdict\">FAIL"), "{}", &html[verdict..verdict + 80]);
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        2,
        "azimuth and tilt embedded"
    );
    assert!(!html.contains("src=\"http") && !html.contains("<script"), "self-contained, no script");
    let r = read_json(&out.join("results.json"));
    assert_eq!(r["verdict"], "fail");
    let value = r["tests"][0]["criteria"][1]["value"].as_f64().unwrap();
    let margin = r["tests"][0]["criteria"][1]["margin"].as_f64().unwrap();
    assert_eq!(margin, 1.0 - value.abs(), "margin = limit − |value|");

    // The limit changed: judged again on the stored run (--resume keeps runs whose scenario is
    // unchanged), without running anything.
    let passing = programme_file(&dir, &SMALL.replace("limit = 1.0", "limit = 10.0"));
    let refused = run(&passing, &out, &["--jobs", "1"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr)
            .contains("holds the results of a different programme")
    );
    let o = run(&passing, &out, &["--jobs", "1", "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read_json(&out.join("results.json"))["timing"]["session"]["runs_run"], 0);
    assert_eq!(
        std::fs::read_to_string(out.join("junit.xml")).unwrap().matches("<failure").count(),
        0
    );

    let still = SMALL
        .replace("\"sim.settle_s\" = 20.0 }", "\"sim.settle_s\" = 20.0, \"motion.pitch_amplitude_deg\" = 0.0, \"motion.roll_amplitude_deg\" = 0.0 }")
        .replace("comparison = \"abs<=\"\nlimit = 1.0\nunit = \"deg/h\"", "within_percent = 1.0");
    let o = run(&programme_file(&dir, &still), &out, &["--jobs", "1", "--force"]);
    assert_eq!(o.status.code(), Some(5), "{}", String::from_utf8_lossy(&o.stderr));
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(junit.contains("<skipped message=\"— cannot judge"), "{junit}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("not judged"));
}

/// Bad input: exit 2, the message names the file, the test, the key and the value, and
/// nothing is written.
#[test]
fn bad_programmes_exit_2_naming_what_is_wrong() {
    let dir = out_dir("programme-bad");
    for (from, to, want) in [
        (
            "comparison = \"abs<=\"\nlimit = 1.0",
            "comparison = \"=<\"\nlimit = 1.0",
            "criterion[1].comparison = \"=<\"",
        ),
        ("\"sim.duration_s\" = 60.0", "\"sim.duration_s\" = -1.0", "duration_s"),
        ("unit = \"deg/h\"", "unit = \"deg/fortnight\"", "criterion[1].unit = \"deg/fortnight\""),
        (
            "scenario = \"paper-positional-phase0\"",
            "scenario = \"missing.toml\"",
            "key scenario = \"missing.toml\"",
        ),
    ] {
        assert!(SMALL.contains(from), "{from}");
        let file = programme_file(&dir, &SMALL.replacen(from, to, 1));
        let out = dir.join("never");
        let o = run(&file, &out, &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        for w in [file.display().to_string().as_str(), "test \"rolling\"", want] {
            assert!(err.contains(w), "{to}: {err:?} lacks {w:?}");
        }
        assert!(!out.exists(), "nothing written for bad input");
    }
}

/// Six runs of 300 s: killed with SIGKILL after the first finished run, resumed, the result
/// equals an uninterrupted run's field for field (all but `timing`), and so do two shards
/// merged; the plots are the same bytes.
#[test]
fn sigkill_then_resume_and_merged_shards_equal_one_run() {
    let dir = out_dir("programme-resume");
    let text = r#"
name = "resume"
[[test]]
name = "phases"
scenario = "paper-positional-phase0"
sweep = { "motion.roll_phase_deg" = [0.0, 60.0, 120.0, 180.0, 240.0] }
[[test.criterion]]
field = "drift_deg_per_h"
comparison = "abs<="
limit = 6.0
[[test]]
name = "seeds"
scenario = "paper-positional-phase90"
set = { "sensor.noise_deg_rms" = 0.01 }
monte_carlo = { "sensor.seed" = [1, 2] }
[[test.criterion]]
field = "drift_deg_per_h"
within_percent = 5.0
"#;
    let file = programme_file(&dir, text);
    let whole = dir.join("whole");
    let o = run(&file, &whole, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));

    let killed = dir.join("killed");
    let mut child = rig_cmd()
        .args(["programme", "run"])
        .arg(&file)
        .arg("--out")
        .arg(&killed)
        .args(["--jobs", "1"])
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    let count = || {
        std::fs::read_dir(killed.join("runs"))
            .map(|d| {
                d.filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "json"))
                    .count()
            })
            .unwrap_or(0)
    };
    while count() == 0 {
        assert!(t0.elapsed().as_secs() < 120, "no run finished");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGKILL) }, 0);
    child.wait().unwrap();
    let finished = count();
    assert!((1..7).contains(&finished), "{finished} runs finished before the kill");
    assert!(!killed.join("results.json").exists(), "killed before the report");
    let o = run(&file, &killed, &["--jobs", "2", "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let resumed = read_json(&killed.join("results.json"));
    assert_eq!(
        resumed["timing"]["session"]["runs_resumed"].as_u64(),
        Some(finished as u64),
        "finished runs are not rerun"
    );
    assert_eq!(results_without_timing(&killed), results_without_timing(&whole));

    for i in 1..=2 {
        let o = run(
            &file,
            &dir.join(format!("shard-{i}")),
            &["--jobs", "1", "--shard", &format!("{i}/2")],
        );
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = dir.join("merged");
    let o = rig_cmd()
        .args(["programme", "merge"])
        .arg(dir.join("shard-1"))
        .arg(dir.join("shard-2"))
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(results_without_timing(&merged), results_without_timing(&whole));
    for plot in ["phases-azimuth.png", "phases-tilt.png", "seeds-azimuth.png", "seeds-tilt.png"] {
        assert_eq!(
            std::fs::read(merged.join("plots").join(plot)).unwrap(),
            std::fs::read(whole.join("plots").join(plot)).unwrap(),
            "{plot}"
        );
    }
    // One shard alone is refused, naming the runs missing.
    let o = rig_cmd()
        .args(["programme", "merge"])
        .arg(dir.join("shard-1"))
        .arg("--out")
        .arg(dir.join("half"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("3 of 7 runs missing"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The shipped acceptance programme passes on the rig as it is and writes the whole report.
#[test]
fn dg_acceptance_passes() {
    let out = out_dir("programme-dg-acceptance");
    let o = run(&repo("programmes/dg-acceptance.toml"), &out, &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    for f in ["report.html", "report.md", "results.json", "junit.xml"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let r = read_json(&out.join("results.json"));
    assert_eq!(r["verdict"], "pass");
    assert_eq!(r["counts"]["not_judged"], 0);
}

/// The paper's claims: passes while the rig finds what it finds (confirmed claims pass,
/// refuted ones fail as expected).
#[test]
fn paper_claims_pass_with_their_expected_failures() {
    let out = out_dir("programme-paper-claims");
    let o = run(&repo("programmes/paper-claims.toml"), &out, &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let r = read_json(&out.join("results.json"));
    assert!(r["counts"]["expected_fail"].as_u64().unwrap() >= 5, "{}", r["counts"]);
    assert_eq!(r["counts"]["unexpected_pass"], 0);
    let list = rig_cmd()
        .args(["programme", "list"])
        .arg(repo("programmes/paper-claims.toml"))
        .output()
        .unwrap();
    assert_eq!(list.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&list.stdout).contains("expected to fail: refuted at Δ = 90°"));
}
