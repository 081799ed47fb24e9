//! `./install.sh PREFIX` gives a `rig` that runs from PREFIX alone: the binary loads
//! PREFIX/lib's MuJoCo (its first run-time search path is `<bin>/../lib`), and runs from a
//! directory outside the checkout with nothing of the checkout on its command line.

mod common;
use common::{out_dir, repo};
use std::process::Command;

#[test]
fn installed_rig_runs_from_its_prefix() {
    let scratch = out_dir("install");
    let prefix = scratch.join("prefix");
    // --no-build: the test's own build of target/release/rig (cargo holds the build lock).
    let o = Command::new("bash")
        .arg(repo("install.sh"))
        .arg("--no-build")
        .arg(&prefix)
        .output()
        .expect("bash runs");
    assert!(o.status.success(), "install.sh: {}", String::from_utf8_lossy(&o.stderr));
    let rig = prefix.join("bin/rig");
    assert!(rig.is_file());

    #[cfg(target_os = "linux")]
    {
        // The dynamic loader resolves MuJoCo from the prefix, not from the checkout.
        let o = Command::new("ldd").arg(&rig).output().expect("ldd runs");
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let line = text
            .lines()
            .find(|l| l.contains("libmujoco"))
            .unwrap_or_else(|| panic!("no MuJoCo in:\n{text}"));
        let resolved = line
            .split("=>")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .expect("resolved path");
        let resolved = std::fs::canonicalize(resolved).expect("resolved file exists");
        let expected = std::fs::canonicalize(prefix.join("lib/libmujoco.so.3.17.0")).unwrap();
        assert_eq!(resolved, expected, "{line}");
    }

    // Outside the checkout, by absolute path, with no library path in the environment.
    let elsewhere = scratch.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let run = |args: &[&str]| {
        Command::new(&rig)
            .args(args)
            .current_dir(&elsewhere)
            .env_remove("LD_LIBRARY_PATH")
            .env_remove("DYLD_LIBRARY_PATH")
            .output()
            .expect("installed rig starts")
    };
    let o = run(&["--version"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).starts_with("rig "), "{o:?}");
    // The built-in model and scenario are in the binary: a short run, nothing written.
    let o = run(&[
        "run",
        "--mode",
        "positional",
        "--set",
        "sim.duration_s=40",
        "--no-record",
        "--no-plots",
        "--json",
        "--out",
        "o",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(v["drift_deg_per_h"].as_f64().is_some_and(f64::is_finite), "{v}");
}
