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

/// The instruments' own folders: `src/instruments/<name>/` for every registered instrument,
/// and `python/src/instruments/<name>/` for those that take a Python law in their own terms.
fn instrument_folders() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for i in gyro_rig::instruments::ALL {
        let module = i.part().name.replace('-', "_");
        let core = repo(&format!("src/instruments/{module}"));
        assert!(core.is_dir(), "{} is not a folder", core.display());
        out.push(core);
        let python = repo(&format!("python/src/instruments/{module}"));
        if python.is_dir() {
            out.push(python);
        }
    }
    out
}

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

/// Outside the instruments' own folders ([`instrument_folders`]), no shipped code branches on
/// the instrument or reaches into one (the registries' own files, the library's and the Python
/// extension's, declare them and list them, one line each).
#[test]
fn no_branch_on_the_instrument_outside_its_folder() {
    let names = identities();
    let folders = instrument_folders();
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
        if rel == "src/instruments/mod.rs" || rel == "python/src/instruments/mod.rs" {
            // The registries: their `pub mod` lines and lists, one line per instrument.
            for l in code.iter_mut() {
                if l.starts_with("pub mod ")
                    || l.starts_with("pub static ALL")
                    || l.starts_with("pub static OWN_LAWS")
                {
                    l.clear();
                }
            }
        }
        for hit in branches(&code, &names, true) {
            found.push(format!("{rel}:{hit}"));
        }
    }
    assert!(
        found.is_empty(),
        "outside an instrument's folder, ask the registry and the Instrument trait instead:\n{}",
        found.join("\n")
    );
}

/// Where shipped code picks an instrument's dialect by which instrument it is, as `line: text`:
/// a path into an instrument's module, a particular instrument's interface (`…::INTERFACE`), or
/// a comparison of an interface's name.
fn picks_an_instrument(code: &[String], names: &[String]) -> Vec<String> {
    let mut found = Vec::new();
    for (i, l) in code.iter().enumerate() {
        let reached = names.iter().any(|n| l.contains(&format!("instruments::{n}")));
        let interface = l.contains("::INTERFACE");
        let compared = (l.contains("==") || l.contains("!="))
            && ["iface.name", "interface.name", ".interface"].iter().any(|s| l.contains(s));
        if reached || interface || compared {
            found.push(format!("{}: {}", i + 1, l.trim()));
        }
    }
    found
}

/// The scan of the front ends from outside flags a planted choice of the gyro's dialect (the
/// comparison of interface names `rig serve` once made, a path into the gyro's folder, its
/// interface by name) and passes what picks none: the hook, a comment, the registry's check.
#[test]
fn the_scan_flags_a_planted_choice_of_dialect() {
    let names = identities();
    let planted = r#"
    if iface.name == correction::INTERFACE.name {
use crate::instruments::directional_gyro::physics::correction;
    let gyro = law.interface != "x";
    let i = crate::instruments::directional_gyro::physics::correction::INTERFACE;
"#;
    let found = picks_an_instrument(&shipped_code(planted, false), &names);
    assert_eq!(found.len(), 4, "{found:?}");
    let innocent = r#"
    match it.dialect() {
    // not iface.name == correction::INTERFACE.name
    if !crate::instruments::ALL.iter().any(|i| i.part().name == it.part().name) {
    let what = format!("{} ({})", part.name, iface.name);
"#;
    let found = picks_an_instrument(&shipped_code(innocent, false), &names);
    assert!(found.is_empty(), "{found:?}");
}

/// `rig serve` and `rig fmu` (`src/outside/`), the transport under them (`src/transport/`), the
/// FMU library (`fmu/src/`) and the Python extension (`python/src/`, but for the instruments'
/// own folders) name no instrument's folder and compare no interface's name: an instrument's
/// own dialect is reached through `Instrument::dialect` only, its own Python law by its
/// interface itself.
#[test]
fn the_front_ends_from_outside_know_no_instrument() {
    let names = identities();
    let mut scanned = Vec::new();
    for dir in ["src/outside", "src/transport", "fmu/src", "python/src"] {
        files(&repo(dir), "rs", &mut scanned);
    }
    let folders = instrument_folders();
    scanned.retain(|f| !folders.iter().any(|d| f.starts_with(d)));
    assert!(scanned.len() >= 18, "only {} files scanned", scanned.len());
    let mut found = Vec::new();
    for f in &scanned {
        let rel = f.strip_prefix(repo("")).unwrap_or(f).display().to_string();
        let text = std::fs::read_to_string(f).unwrap();
        for hit in picks_an_instrument(&shipped_code(&text, false), &names) {
            found.push(format!("{rel}:{hit}"));
        }
    }
    assert!(
        found.is_empty(),
        "the front ends from outside ask Instrument::dialect instead:\n{}",
        found.join("\n")
    );
}

/// A gyro-compass run's summary has the shared head and its own fields: no key of the
/// directional gyro's summary but the head's (not even as null), none of its closed forms; the
/// gyro's keeps its keys and names no instrument (it is the default). Two short runs: the gyro
/// 20 s at 300 Hz, the compass 120 s at 200 Hz.
#[test]
fn a_compass_summary_has_no_gyro_key() {
    let run = |name: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let s = gyro_rig::config::source::Source::named(name)
            .and_then(|src| src.load(&sets))
            .and_then(gyro_rig::instruments::checked)
            .unwrap();
        let out = gyro_rig::instruments::run(&s, &Default::default()).unwrap();
        assert!(!out.summary.head().diverged);
        out.summary.value()
    };
    let gyro = run("paper-positional-phase0", &["sim.duration_s=20", "sim.settle_s=5"]);
    let compass = run("gyrocompass-settle-45N", &["sim.duration_s=120", "sim.settle_s=60"]);
    let keys =
        |v: &serde_json::Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
    let head = [
        "scenario",
        "instrument",
        "sim_time_s",
        "steps",
        "wall_time_s",
        "timestep_s",
        "true_speed_m_s",
        "deck_tracking_error_rad",
        "deck_tracking_error_m",
        "estimation_window_s",
        "diverged",
        "diverged_at_s",
        "divergence_reason",
        "interrupted",
        "stopped_by_controller",
        "controller",
        "recording",
        "warnings",
        "provenance",
    ];
    let gyro_own: Vec<String> =
        keys(&gyro).into_iter().filter(|k| !head.contains(&k.as_str())).collect();
    assert!(gyro_own.iter().any(|k| k == "drift_deg_per_h"), "{gyro_own:?}");
    let shared: Vec<&String> =
        gyro_own.iter().filter(|k| compass.get(k.as_str()).is_some()).collect();
    // `analytic` is each instrument's own block, with none of the other's closed forms.
    assert_eq!(shared, ["analytic"], "the gyro's keys in a compass summary");
    for k in keys(&gyro["analytic"]) {
        assert!(compass["analytic"].get(&k).is_none(), "analytic.{k} in a compass summary");
    }
    assert_eq!(compass["instrument"], "gyrocompass");
    assert!(compass["heading_error_deg"].as_f64().is_some(), "{compass}");
    assert!(gyro.get("instrument").is_none(), "the default instrument's summary names none");
}

/// An instrument of a program's own: registered beside the rig's (as
/// `cli::main_with(&[&It])` does), found by its name, its own table read by it (canonical form
/// written back, bad keys refused), a table not its own refused; a name taken twice refused.
/// (The registry is the process's: this test registers the only program instrument of it.)
#[test]
fn a_programs_own_instrument_is_registered_and_reads_its_table() {
    use gyro_rig::RigError;
    use gyro_rig::config::scenario::Scenario;
    use gyro_rig::instrument::*;

    struct Toy;
    static TOY_PART: Part =
        Part { name: "toy", table: Some("toy"), ..gyro_rig::instruments::gyrocompass::part::PART };
    impl Instrument for Toy {
        fn part(&self) -> &Part {
            &TOY_PART
        }
        fn check_table(&self, t: &toml::Value) -> Result<Option<toml::Value>, String> {
            let k = t.get("k").and_then(|v| v.as_float()).ok_or("toy.k: a number, required")?;
            if !(0.0..=1.0).contains(&k) {
                return Err(format!("toy.k = {k} is out of range [0, 1]"));
            }
            // Written back with its value only.
            Ok(Some(toml::Value::Table(
                [("k".to_string(), toml::Value::Float(k))].into_iter().collect(),
            )))
        }
        fn check(&self, _: &Scenario) -> Result<String, RigError> {
            Ok("a toy".into())
        }
        fn model_problems(&self, _: &mujoco_rs::prelude::MjModel) -> Vec<String> {
            vec!["not a toy".into()]
        }
        fn run(&self, _: &Scenario, _: &RunOptions) -> Result<RunOutput, RigError> {
            Err(RigError::input("a toy does not run"))
        }
        fn analytic(&self, _: &Scenario) -> Result<String, RigError> {
            Ok("{}".into())
        }
        fn simplified(&self, _: &Scenario) -> Result<serde_json::Value, RigError> {
            Ok(serde_json::json!({}))
        }
        fn compare(
            &self,
            _: &Scenario,
            _: &RunOptions,
            _: Option<(&serde_json::Value, &str)>,
        ) -> Result<Comparison, RigError> {
            Err(RigError::input("a toy does not compare"))
        }
        fn sweep_point(&self, _: &Scenario, _: &RunOptions) -> SweepPoint {
            SweepPoint { values: Vec::new(), run: Err(RigError::input("a toy does not run")) }
        }
        fn headline_closed_form(&self, _: &Scenario) -> Option<f64> {
            None
        }
        fn controller(&self) -> Result<&'static ControllerInterface, &'static str> {
            Err("a toy has no controller")
        }
        fn bench(&self) -> Result<&dyn Bench, &'static str> {
            Err("a toy has no bench")
        }
    }
    static TOY: Toy = Toy;
    gyro_rig::instruments::register(&[&TOY]).unwrap();
    // Another with the same name (or the same again): refused.
    struct Twin;
    static TWIN: Twin = Twin;
    impl Instrument for Twin {
        fn part(&self) -> &Part {
            &TOY_PART
        }
        fn check(&self, _: &Scenario) -> Result<String, RigError> {
            unreachable!()
        }
        fn model_problems(&self, _: &mujoco_rs::prelude::MjModel) -> Vec<String> {
            unreachable!()
        }
        fn run(&self, _: &Scenario, _: &RunOptions) -> Result<RunOutput, RigError> {
            unreachable!()
        }
        fn analytic(&self, _: &Scenario) -> Result<String, RigError> {
            unreachable!()
        }
        fn simplified(&self, _: &Scenario) -> Result<serde_json::Value, RigError> {
            unreachable!()
        }
        fn compare(
            &self,
            _: &Scenario,
            _: &RunOptions,
            _: Option<(&serde_json::Value, &str)>,
        ) -> Result<Comparison, RigError> {
            unreachable!()
        }
        fn sweep_point(&self, _: &Scenario, _: &RunOptions) -> SweepPoint {
            unreachable!()
        }
        fn headline_closed_form(&self, _: &Scenario) -> Option<f64> {
            unreachable!()
        }
        fn controller(&self) -> Result<&'static ControllerInterface, &'static str> {
            unreachable!()
        }
        fn bench(&self) -> Result<&dyn Bench, &'static str> {
            unreachable!()
        }
    }
    let e = gyro_rig::instruments::register(&[&TWIN]).unwrap_err().to_string();
    assert!(e.contains("\"toy\"") && e.contains("twice"), "{e}");
    assert!(gyro_rig::instruments::names().contains(&"toy"));
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_toml("", "t.toml", &sets).and_then(gyro_rig::instruments::checked)
    };
    let s = load(&["instrument=toy", "toy.k=0.5"]).unwrap();
    assert_eq!(gyro_rig::instruments::of(&s).unwrap().part().name, "toy");
    assert_eq!(s.tables["toy"].get("k").and_then(|v| v.as_float()), Some(0.5));
    let (text, _) = gyro_rig::config::resolve::scenario_hash(&s);
    assert!(text.contains("instrument = \"toy\"") && text.contains("[toy]"), "{text}");
    let e = load(&["instrument=toy", "toy.k=2.0"]).unwrap_err().to_string();
    assert!(e.contains("toy.k = 2 is out of range [0, 1]"), "{e}");
    // Another instrument's table, and an unknown one, on the toy: refused, naming the key.
    let e = load(&["instrument=toy", "toy.k=0.5", "compass.damping_ratio=0.3"]).unwrap_err();
    assert!(
        e.to_string().contains("key compass: the table of instrument = \"gyrocompass\""),
        "{e}"
    );
    let e = load(&["instrument=toy", "toy.k=0.5", "zz.k=1"]).unwrap_err().to_string();
    assert!(e.contains("key zz: unknown field `zz`") && e.contains("`toy`"), "{e}");
    // The default instrument named explicitly is the default: the scenario writes none.
    let s = load(&["instrument=directional-gyro"]).unwrap();
    assert_eq!(s.instrument, None);
    let e = load(&["instrument=no-such"]).unwrap_err().to_string();
    assert!(e.contains("no such instrument") && e.contains("toy"), "{e}");
}

/// What one instrument's folder reaches into of another's, as `line: text` (the instruments'
/// module names: `gyrocompass`, `directional_gyro`, …).
fn reaches_another(code: &[String], own: &str, modules: &[String]) -> Vec<String> {
    let others: Vec<&String> = modules.iter().filter(|m| *m != own).collect();
    code.iter()
        .enumerate()
        .filter(|(_, l)| others.iter().any(|m| l.contains(&format!("instruments::{m}"))))
        .map(|(i, l)| format!("{}: {}", i + 1, l.trim()))
        .collect()
}

/// No instrument's folder uses another's code: what two instruments share (the specific force
/// on the deck, the level frame's rate) lives in the shared rig below them, so an instrument
/// can be removed or changed without touching another. The scan flags a planted import.
#[test]
fn no_instrument_reaches_into_another() {
    let modules: Vec<String> =
        gyro_rig::instruments::ALL.iter().map(|i| i.part().name.replace('-', "_")).collect();
    let planted = "use crate::instruments::directional_gyro::physics::sensor::specific_force_at;\n";
    assert_eq!(
        reaches_another(&shipped_code(planted, false), "gyrocompass", &modules).len(),
        1,
        "the scan must flag a planted import"
    );
    assert!(
        reaches_another(&shipped_code(planted, false), "directional_gyro", &modules).is_empty()
    );
    let mut found = Vec::new();
    for own in &modules {
        let mut scanned = Vec::new();
        files(&repo(&format!("src/instruments/{own}")), "rs", &mut scanned);
        assert!(!scanned.is_empty(), "src/instruments/{own} has no source");
        for f in scanned {
            let text = std::fs::read_to_string(&f).unwrap();
            for hit in reaches_another(&shipped_code(&text, false), own, &modules) {
                found.push(format!("{}:{hit}", f.strip_prefix(repo("")).unwrap().display()));
            }
        }
    }
    assert!(found.is_empty(), "an instrument reaches into another's folder:\n{}", found.join("\n"));
}
