//! docs/instruments.md's section of the rate gyro lists what its part says (fields, closed
//! forms, sweep columns, reference scenario, the commands that refuse it), its MJCF has the
//! names the part says a model must have, and every `docs/…#anchor` the crate's comments name
//! exists. No simulation: milliseconds of CPU.

use gyro_rig::instrument::Instrument;
use std::path::{Path, PathBuf};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p)
}

/// A heading's anchor as GitHub renders it: lower case, spaces to hyphens, other punctuation
/// but `-` and `_` dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

#[test]
fn the_docs_section_is_the_part_and_the_model_has_its_names() {
    let it = rate_gyro::RateGyro;
    let p = it.part();
    let doc = std::fs::read_to_string(repo("docs/instruments.md")).unwrap();
    let section = doc
        .split("\n## ")
        .find(|s| s.lines().next().unwrap_or("").contains(&format!("`{}`)", p.name)))
        .expect("a section of the rate gyro");
    let columns = p.sweep_columns.iter().map(|c| &c.name);
    for name in p.fields.iter().chain(p.references).chain(columns) {
        assert!(section.contains(&format!("`{name}`")), "docs/instruments.md: {name}");
    }
    assert!(section.contains(&format!("`{}`", p.reference_scenario)));
    for command in ["serve", "fmu", "bench"] {
        assert!(section.contains(&format!("`rig {command}`")), "{command}");
    }
    assert!(it.controller().is_err() && it.bench().is_err());
    let b = it.builtins();
    assert!(b.scenarios.iter().any(|(n, _)| *n == p.reference_scenario));
    let mjcf = b.models.iter().find(|(n, _)| p.model.ends_with(n)).expect("its model").1;
    for name in p.model_names {
        assert!(mjcf.contains(&format!("name=\"{name}\"")), "{}: {name}", p.model);
    }
}

/// Every page of the rig's docs/ (and its anchor) that the crate's sources, model, scenario and
/// programme name exists, with that heading.
#[test]
fn every_docs_page_and_anchor_it_names_exists() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files =
        vec![here.join("models/rate_gyro.xml"), here.join("scenarios/rate-gyro-turn.toml")];
    files.push(here.join("programmes/turn-indicator-acceptance.toml"));
    for dir in ["src", "tests"] {
        for e in std::fs::read_dir(here.join(dir)).unwrap() {
            files.push(e.unwrap().path());
        }
    }
    let mut checked = 0;
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (i, _) in text.match_indices("docs/") {
            let rest = &text[i..];
            let end = rest
                .find(|c: char| {
                    !(c.is_ascii_alphanumeric() || matches!(c, '/' | '.' | '_' | '-' | '#'))
                })
                .unwrap_or(rest.len());
            let named = rest[..end].trim_end_matches(['.', '#']);
            if !named.contains(".md") {
                continue;
            }
            let (page, a) = named.split_once('#').unwrap_or((named, ""));
            let md = std::fs::read_to_string(repo(page))
                .unwrap_or_else(|_| panic!("{}: {named}: no such page", f.display()));
            if !a.is_empty() {
                let found = md
                    .lines()
                    .filter_map(|l| l.strip_prefix('#'))
                    .any(|h| anchor(h.trim_start_matches('#')) == a);
                assert!(found, "{}: {named}: no such heading", f.display());
            }
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} named");
}
