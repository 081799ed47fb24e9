//! `rig completions SHELL` and `rig man`: generated from the command-line definitions, so
//! they name every subcommand and option the binary accepts.

mod common;
use common::out_dir;
use std::process::{Command, Output};

fn rig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rig")).args(args).output().expect("rig starts")
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const SUBCOMMANDS: [&str; 12] = [
    "run",
    "runs",
    "diff",
    "scenarios",
    "bench",
    "compare",
    "analytic",
    "sweep",
    "motion",
    "check",
    "completions",
    "man",
];

#[test]
fn completions_for_bash_zsh_and_fish() {
    let bash = stdout(&rig(&["completions", "bash"]));
    assert!(
        bash.contains("complete -F _rig")
            && bash.contains("--scenario")
            && bash.contains("--record-hz"),
        "{bash}"
    );
    for sub in SUBCOMMANDS {
        assert!(
            bash.contains(&format!("rig__{sub}")) || bash.contains(&format!("rig,{sub}")),
            "bash lacks {sub}"
        );
    }
    // The script is valid bash.
    let dir = out_dir("shell-completions");
    let file = dir.join("rig.bash");
    std::fs::write(&file, &bash).unwrap();
    let o = Command::new("bash").arg("-n").arg(&file).output().unwrap();
    assert!(o.status.success(), "bash -n: {}", String::from_utf8_lossy(&o.stderr));

    // --mode completes to its allowed values, not to file names.
    let modes = "none positional integral-positional integral";
    let at_mode =
        bash.split("--mode)").nth(1).map(|t| &t[..t.find(";;").unwrap()]).unwrap_or_default();
    assert!(at_mode.contains(modes) && !at_mode.contains("compgen -f"), "bash --mode: {at_mode}");
    let zsh = stdout(&rig(&["completions", "zsh"]));
    assert!(zsh.starts_with("#compdef rig") && zsh.contains("--mode"), "{zsh}");
    let fish = stdout(&rig(&["completions", "fish"]));
    for sub in SUBCOMMANDS {
        assert!(fish.contains(&format!("-a \"{sub}\"")), "fish lacks {sub}");
    }
    // An unknown shell is a usage error that lists the known ones.
    let o = rig(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bash"), "{o:?}");
}

/// `rig man > rig.1` (docs/install.md's recipe) is the whole manual: one section per subcommand with
/// its options, and no reference to a page it does not write (it used to list `rig-run(1)` …);
/// `rig man --out-dir DIR` writes a page per subcommand.
#[test]
fn man_page_in_roff() {
    let man = stdout(&rig(&["man"]));
    assert!(man.contains(".TH rig 1"), "{man}");
    for sub in SUBCOMMANDS {
        assert!(
            man.contains(&format!(".SH \"RIG {}\"", sub.to_uppercase())),
            "man page lacks a section for {sub}"
        );
        assert!(
            !man.contains(&format!("rig\\-{sub}(1)")),
            "rig.1 refers to rig-{sub}(1), which it does not write"
        );
    }
    for flag in
        ["\\-\\-runs\\-dir", "\\-\\-no\\-record", "\\-\\-allow\\-partial", "\\-\\-rate\\-hz"]
    {
        assert!(man.contains(flag), "man page lacks {flag}");
    }
    // groff renders it without a warning (-k: through preconv, as man(1) does).
    let dir = out_dir("shell-man");
    std::fs::write(dir.join("rig.1"), &man).unwrap();
    if let Ok(o) = Command::new("groff")
        .args(["-k", "-man", "-Tutf8", "-ww", "-z"])
        .arg(dir.join("rig.1"))
        .output()
    {
        assert!(o.stderr.is_empty(), "groff: {}", String::from_utf8_lossy(&o.stderr));
    }
    // One page per subcommand, with its options.
    stdout(&rig(&["man", "--out-dir", dir.to_str().unwrap()]));
    let run = std::fs::read_to_string(dir.join("rig-run.1")).expect("rig-run.1 written");
    assert!(
        run.contains(".TH rig-run 1")
            && run.contains("\\-\\-scenario")
            && run.contains("\\-\\-no\\-record"),
        "{run}"
    );
    for sub in SUBCOMMANDS {
        assert!(dir.join(format!("rig-{sub}.1")).is_file(), "rig-{sub}.1");
    }
}

/// Every flag and argument of every command has a help text in `rig COMMAND -h` (`--scenario`
/// and `--set` had none under compare, analytic, check, motion and bench).
#[test]
fn every_flag_has_help() {
    let mut commands: Vec<Vec<&str>> = SUBCOMMANDS.iter().map(|s| vec![*s]).collect();
    commands.push(vec!["sweep", "merge"]);
    commands.push(vec![]);
    for cmd in commands {
        let mut args = cmd.clone();
        args.push("-h");
        let help = stdout(&rig(&args));
        let mut section = false;
        let lines: Vec<&str> = help.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            if line.ends_with(':') && !line.starts_with(' ') {
                section = matches!(*line, "Options:" | "Arguments:");
                continue;
            }
            let t = line.trim_start();
            if !section || !(t.starts_with('-') || t.starts_with('<') || t.starts_with('[')) {
                continue;
            }
            // "  --flag <V>  help" on one line, or the help on the next, further indented.
            let same_line = t.split("  ").skip(1).any(|p| !p.trim().is_empty());
            let next_line = lines.get(i + 1).is_some_and(|n| {
                let nt = n.trim_start();
                n.len() - nt.len() > line.len() - t.len() && !nt.is_empty() && !nt.starts_with('-')
            });
            assert!(same_line || next_line, "rig {}: no help for {t:?}\n{help}", cmd.join(" "));
        }
    }
}
