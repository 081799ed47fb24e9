//! The crate's layers keep to their order and to their inputs, read from the sources
//! themselves: a module imports only from its own layer and those below it in `src/lib.rs`'s
//! diagram (the instruments' folder above the shared rig, below the tools and the command line);
//! and a scenario is resolved once (`config::resolve`, `Scenario::resolve`): no stage of the
//! shared rig below the instruments' contract, and no stage of an instrument (its `physics/`
//! and `theory/`), takes — or so much as names — the `Scenario` type, so none can read a key
//! meant for another stage (such as the single-harmonic keys of a motion given otherwise).

use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The layers of `src/lib.rs`'s diagram (one line per layer, top to bottom, each starting with
/// the layer's folder).
fn layers() -> Vec<String> {
    let lib = std::fs::read_to_string(repo("src/lib.rs")).unwrap();
    lib.lines()
        .filter_map(|l| l.strip_prefix("//!  "))
        .filter(|l| !l.starts_with(' '))
        .filter_map(|l| l.split_whitespace().next())
        .map(|w| w.trim_end_matches('/').to_string())
        .collect()
}

/// The layers below the instruments' contract (`instrument/`), less `config/`, where the
/// scenario is defined and resolved.
fn layers_below_the_contract() -> Vec<String> {
    let names = layers();
    let at = names.iter().position(|n| n == "instrument").expect("instrument/ in the diagram");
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

/// The layers shipped code reaches by `crate::LAYER` paths.
fn layers_named(code: &str) -> Vec<String> {
    code.match_indices("crate::")
        .map(|(i, _)| {
            code[i + "crate::".len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect::<String>()
        })
        .collect()
}

/// The imports of `code` that go up the diagram from the layer at `own` (an index of
/// `layers`), as `line: layer`.
fn imports_above(code: &str, own: usize, layers: &[String]) -> Vec<String> {
    code.lines()
        .enumerate()
        .flat_map(|(i, l)| {
            layers_named(l)
                .into_iter()
                .filter(|name| layers.iter().position(|x| x == name).is_some_and(|at| at < own))
                .map(move |name| format!("{}: {name}", i + 1))
        })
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

/// The source files of a layer: its folder, or its single file.
fn files_of(layer: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let dir = repo(&format!("src/{layer}"));
    if dir.is_dir() {
        rust_files(&dir, &mut files);
    } else {
        files.push(repo(&format!("src/{layer}.rs")));
    }
    // A file that is itself a unit-test module (`#[cfg(test)] mod tests;`).
    files.retain(|f| f.file_name().is_some_and(|n| n != "tests.rs"));
    files
}

/// The scanners find what they are for and pass what they must: a signature taking the
/// scenario is flagged, a comment, a test module and a longer name are not; an import from a
/// layer above is flagged, one from below and one in a comment are not.
#[test]
fn the_scans_flag_what_they_are_for_in_shipped_code_only() {
    let bad = "use crate::config::scenario::Scenario;\npub fn f(s: &Scenario) {}\n";
    assert_eq!(mentions_scenario(&shipped_code(bad)).len(), 2);
    let good = "// takes no Scenario\npub fn g(s: &ScenarioLike) {}\n#[cfg(test)]\nfn t(s: &Scenario) {}\n";
    assert!(mentions_scenario(&shipped_code(good)).is_empty());
    let layers: Vec<String> = ["cli", "instruments", "output", "base"].map(String::from).into();
    let planted = "use crate::base::units;\n// crate::cli::main\nuse crate::instruments::ALL;\n";
    assert_eq!(imports_above(&shipped_code(planted), 2, &layers), ["3: instruments"]);
    assert!(imports_above(&shipped_code(planted), 1, &layers).is_empty());
}

/// Every module imports only from its own layer and those below it (`src/lib.rs`'s diagram):
/// the shared rig below the instruments never names them, an instrument never names the tools
/// or the command line.
#[test]
fn imports_only_go_down_the_layers() {
    let layers = layers();
    for must in ["cli", "tools", "instruments", "instrument", "output", "physics", "config", "base"]
    {
        assert!(layers.iter().any(|l| l == must), "{must} missing from {layers:?}");
    }
    let at = |n: &str| layers.iter().position(|x| x == n).unwrap();
    assert!(at("tools") < at("instruments") && at("instruments") < at("instrument"));
    assert!(at("instrument") < at("output"));
    let mut found = Vec::new();
    let mut scanned = 0;
    for (own, layer) in layers.iter().enumerate() {
        for f in files_of(layer) {
            scanned += 1;
            let text = std::fs::read_to_string(&f).unwrap();
            for hit in imports_above(&shipped_code(&text), own, &layers) {
                found.push(format!("{}:{hit}", f.strip_prefix(repo("")).unwrap_or(&f).display()));
            }
        }
    }
    assert!(scanned > 100, "only {scanned} files scanned");
    assert!(found.is_empty(), "imports up the layers (src/lib.rs):\n{}", found.join("\n"));
}

/// No function of the shared rig below the instruments' contract but those of `config/`, and
/// none of an instrument's stages (its `physics/` and `theory/`), takes a `Scenario`.
#[test]
fn no_stage_below_the_pipeline_takes_the_scenario() {
    let layers = layers_below_the_contract();
    for must in ["output", "physics", "estimate", "motion", "base"] {
        assert!(layers.iter().any(|l| l == must), "{must} missing from {layers:?}");
    }
    let mut files: Vec<PathBuf> = layers.iter().flat_map(|l| files_of(l)).collect();
    for e in std::fs::read_dir(repo("src/instruments")).unwrap() {
        let dir = e.unwrap().path();
        for stage in ["physics", "theory"] {
            if dir.join(stage).is_dir() {
                rust_files(&dir.join(stage), &mut files);
            }
        }
    }
    let mut found = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for hit in mentions_scenario(&shipped_code(&text)) {
            found.push(format!("{}:{hit}", f.strip_prefix(repo("")).unwrap_or(f).display()));
        }
    }
    assert!(files.len() > 30, "only {} files scanned", files.len());
    assert!(
        found.is_empty(),
        "below the pipeline, take the resolved inputs (config::resolve) instead of the scenario:\n{}",
        found.join("\n")
    );
}
