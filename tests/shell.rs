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

const SUBCOMMANDS: [&str; 8] =
    ["run", "bench", "compare", "analytic", "sweep", "check", "completions", "man"];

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

#[test]
fn man_page_in_roff() {
    let man = stdout(&rig(&["man"]));
    assert!(man.contains(".TH rig 1") && man.contains(".SH SUBCOMMANDS"), "{man}");
    for sub in SUBCOMMANDS {
        assert!(man.contains(&format!("rig\\-{sub}(1)")), "man page lacks {sub}");
    }
    // One page per subcommand, with its options.
    let dir = out_dir("shell-man");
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
