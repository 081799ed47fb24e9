//! The crate's layers keep to their inputs: a scenario is resolved once
//! (`config::resolve`, `Scenario::resolve`), and no stage below `experiment` takes — or so much
//! as names — the `Scenario` type, so none can read a key meant for another stage (such as the
//! single-harmonic keys of a motion given otherwise). Read from the sources themselves.

use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The layers below `experiment`, from the layer diagram in `src/lib.rs` (one line per layer,
/// top to bottom, each starting with the layer's folder), less `config/`, where the scenario is
/// defined and resolved.
fn layers_below_experiment() -> Vec<String> {
    let lib = std::fs::read_to_string(repo("src/lib.rs")).unwrap();
    let names: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!  "))
        .filter(|l| !l.starts_with(' '))
        .filter_map(|l| l.split_whitespace().next())
        .map(|w| w.trim_end_matches('/').to_string())
        .collect();
    let at = names.iter().position(|n| n == "experiment").expect("experiment in the diagram");
    names[at + 1..].iter().filter(|n| *n != "config").cloned().collect()
}

/// The code of a source file that ships: comments dropped, and everything from the first
/// `#[cfg(test)]` on (the unit tests, which may build a scenario to resolve it).
fn shipped_code(text: &str) -> String {
    let end = text.find("#[cfg(test)]").unwrap_or(text.len());
    text[..end].lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// Where shipped code names the type `Scenario` (a whole word), as `line: text`.
fn mentions_scenario(code: &str) -> Vec<String> {
    code.lines()
        .enumerate()
        .filter(|(_, l)| {
            l.match_indices("Scenario").any(|(i, _)| {
                let before = l[..i].chars().next_back();
                let after = l[i + "Scenario".len()..].chars().next();
                let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
                !word(before) && !word(after)
            })
        })
        .map(|(i, l)| format!("{}: {}", i + 1, l.trim()))
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The scanner itself finds what it is for and passes what it must: a signature taking the
/// scenario is flagged, a comment, a test module and a longer name are not.
#[test]
fn the_scan_flags_the_scenario_type_only_in_shipped_code() {
    let bad = "use crate::config::scenario::Scenario;\npub fn f(s: &Scenario) {}\n";
    assert_eq!(mentions_scenario(&shipped_code(bad)).len(), 2);
    let good = "// takes no Scenario\npub fn g(s: &ScenarioLike) {}\n#[cfg(test)]\nfn t(s: &Scenario) {}\n";
    assert!(mentions_scenario(&shipped_code(good)).is_empty());
}

/// No function below `experiment` but those of `config/` takes a `Scenario`: every file of the
/// layers under it (`src/lib.rs`'s diagram) is free of the type in its shipped code.
#[test]
fn no_stage_below_the_pipeline_takes_the_scenario() {
    let layers = layers_below_experiment();
    for must in ["output", "physics", "theory", "estimate", "motion", "base"] {
        assert!(layers.iter().any(|l| l == must), "{must} missing from {layers:?}");
    }
    let mut files = Vec::new();
    for l in &layers {
        let dir = repo(&format!("src/{l}"));
        if dir.is_dir() {
            rust_files(&dir, &mut files);
        } else {
            files.push(repo(&format!("src/{l}.rs")));
        }
    }
    let mut found = Vec::new();
    for f in &files {
        // A file that is itself a unit-test module (`#[cfg(test)] mod tests;`).
        if f.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        for hit in mentions_scenario(&shipped_code(&text)) {
            found.push(format!("{}:{hit}", f.strip_prefix(repo("")).unwrap_or(f).display()));
        }
    }
    assert!(files.len() > 20, "only {} files scanned", files.len());
    assert!(
        found.is_empty(),
        "below experiment, take the resolved inputs (config::resolve) instead of the scenario:\n{}",
        found.join("\n")
    );
}
