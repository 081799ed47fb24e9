//! The rig knows no instrument: no code outside an instrument's own folder
//! (`src/instruments/<name>/`) branches on which instrument it has, or reaches into one. The
//! shared rig, the tools, programmes, the command line, the Python extension and package and
//! the FMU find a scenario's instrument in the registry and use it through the `Instrument`
//! trait only. Read from the sources themselves, as tests/layers.rs reads the layers; the
//! scanner is shown to flag a planted branch.

use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Where the outside-controller transports and the Python law binding reach into the
/// directional gyro, and why: they speak its controller interface (its correction torques),
/// the one interface an outside law has today; an instrument without it is refused through
/// `Instrument::controller` before any of them runs. Nothing here branches on an instrument.
const SPEAKS_THE_GYRO_INTERFACE: &[&str] = &["src/outside/", "fmu/src/", "python/src/law.rs"];

/// The names that say which instrument: each registered instrument's name, its module's
/// spelling, and its table's name.
fn identities() -> Vec<String> {
    let mut out = Vec::new();
    for i in gyro_rig::instruments::all() {
        let p = i.part();
        out.push(p.name.to_string());
        out.push(p.name.replace('-', "_"));
        out.extend(p.table.map(String::from));
    }
    out.sort();
    out.dedup();
    out
}

/// The code of a source file that ships: comments dropped, and everything from the first
/// `#[cfg(test)]` on (Rust's unit tests); for Python, `#` comments and docstring lines.
fn shipped_code(text: &str, python: bool) -> Vec<String> {
    if python {
        return text
            .lines()
            .map(|l| {
                let l = l.split('#').next().unwrap_or("");
                if l.trim_start().starts_with("\"\"\"") { "" } else { l }.to_string()
            })
            .collect();
    }
    let end = text.find("#[cfg(test)]").unwrap_or(text.len());
    text[..end].lines().map(|l| l.split("//").next().unwrap_or("").to_string()).collect()
}

/// The string literals of a line (`"…"` and, for Python, `'…'`), with what follows each.
fn literals(line: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for quote in ['"', '\''] {
        let parts: Vec<&str> = line.split(quote).collect();
        for k in (1..parts.len().saturating_sub(1)).step_by(2) {
            out.push((parts[k].to_string(), parts[k + 1..].join(&quote.to_string())));
        }
    }
    out
}

/// Where shipped code decides by instrument, as `line: text`: an instrument's name or table as
/// a literal (compared, matched, looked up: the registry does that, by each instrument's own
/// `Part`), or a path into a particular instrument's module. A built-in file's name in the
/// binary's table (`("gyrocompass", include_str!(…))`) is data, not a branch. `reaches`:
/// whether a path into an instrument's module counts.
fn branches(code: &[String], names: &[String], reaches: bool) -> Vec<String> {
    let mut found = Vec::new();
    for (i, l) in code.iter().enumerate() {
        let named = literals(l).into_iter().any(|(lit, after)| {
            names.contains(&lit) && !after.trim_start().starts_with(", include_str!")
        });
        let reached = reaches
            && names.iter().any(|n| {
                l.contains(&format!("instruments::{n}")) || l.contains(&format!("instruments.{n}"))
            });
        if named || reached {
            found.push(format!("{}: {}", i + 1, l.trim()));
        }
    }
    found
}

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

/// The scanner flags a planted branch on the instrument (a comparison, a match arm, a path
/// into an instrument's module, a Python test of the name) and passes what is no branch: a
/// comment, a built-in file's name in the binary's table, a longer name.
#[test]
fn the_scan_flags_a_planted_branch() {
    let names = identities();
    assert!(names.contains(&"gyrocompass".to_string()), "{names:?}");
    assert!(names.contains(&"directional-gyro".to_string()), "{names:?}");
    let planted = r#"
pub fn f(s: &Scenario) -> u32 {
    if s.instrument.as_deref() == Some("gyrocompass") { return 1 }
    match s.instrument.as_deref().unwrap_or("") { "directional-gyro" => 2, _ => 3 }
}
use crate::instruments::gyrocompass::run;
"#;
    let found = branches(&shipped_code(planted, false), &names, true);
    assert_eq!(found.len(), 3, "{found:?}");
    let python = "if scenario.instrument == 'gyrocompass':\n    pass\n";
    assert_eq!(branches(&shipped_code(python, true), &names, true).len(), 1);
    let innocent = r#"
// the gyrocompass's "gyrocompass" table
("gyrocompass", include_str!("../../models/gyrocompass.xml")),
let s = "gyrocompass-settle-45N";
#[cfg(test)]
mod tests { const N: &str = "gyrocompass"; }
"#;
    assert!(branches(&shipped_code(innocent, false), &names, true).is_empty());
}

/// Outside the instruments' own folders, no shipped code branches on the instrument or reaches
/// into one (the registry's own file declares them and lists them, one line each; the
/// outside-controller transports speak the directional gyro's interface:
/// [`SPEAKS_THE_GYRO_INTERFACE`]).
#[test]
fn no_branch_on_the_instrument_outside_its_folder() {
    let names = identities();
    let folders: Vec<PathBuf> = gyro_rig::instruments::ALL
        .iter()
        .map(|i| repo(&format!("src/instruments/{}", i.part().name.replace('-', "_"))))
        .collect();
    for f in &folders {
        assert!(f.is_dir(), "{} is not a folder", f.display());
    }
    let mut scanned = Vec::new();
    for dir in ["src", "python/src", "fmu/src"] {
        files(&repo(dir), "rs", &mut scanned);
    }
    files(&repo("python/gyro_rig"), "py", &mut scanned);
    scanned.retain(|f| !folders.iter().any(|d| f.starts_with(d)));
    assert!(scanned.len() > 80, "only {} files scanned", scanned.len());
    let mut found = Vec::new();
    for f in &scanned {
        let rel = f.strip_prefix(repo("")).unwrap_or(f).display().to_string();
        let text = std::fs::read_to_string(f).unwrap();
        let python = rel.ends_with(".py");
        let mut code = shipped_code(&text, python);
        if rel == "src/instruments/mod.rs" {
            // The registry: its `pub mod` lines and `ALL`, one line per instrument.
            for l in code.iter_mut() {
                if l.starts_with("pub mod ") || l.starts_with("pub static ALL") {
                    l.clear();
                }
            }
        }
        let reaches = !SPEAKS_THE_GYRO_INTERFACE.iter().any(|p| rel.starts_with(p));
        for hit in branches(&code, &names, reaches) {
            found.push(format!("{rel}:{hit}"));
        }
    }
    assert!(
        found.is_empty(),
        "outside an instrument's folder, ask the registry and the Instrument trait instead:\n{}",
        found.join("\n")
    );
}
