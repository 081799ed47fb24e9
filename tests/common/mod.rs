//! Helpers shared by the integration tests.
#![allow(dead_code)]

use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::directional_gyro::pipeline::{self, GyroRun, RunOptions};
use gyro_rig::instruments::gyrocompass::config::Compass;
use gyro_rig::instruments::gyrocompass::run::CompassRun;
use std::path::PathBuf;

pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Loads `scenarios/<name>.toml` with overrides, as the command line does (its paths by the
/// one rule, built-in models by name).
pub fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let file = repo(&format!("scenarios/{name}.toml"));
    gyro_rig::config::source::Source::named(file.to_str().unwrap())
        .and_then(|s| s.load(&sets))
        .expect("scenario loads")
}

/// Runs a directional gyro's scenario without writing anything.
pub fn run(s: &Scenario) -> GyroRun {
    pipeline::run(s, &RunOptions::default()).expect("run completes")
}

/// Runs a gyro-compass scenario without writing anything.
pub fn compass(s: &Scenario) -> CompassRun {
    compass_run(s, &RunOptions::default()).expect("run completes")
}

/// A gyro-compass scenario's run through its own pipeline, as `opts` say.
pub fn compass_run(s: &Scenario, opts: &RunOptions) -> Result<CompassRun, gyro_rig::RigError> {
    gyro_rig::instruments::gyrocompass::run::run(&s.resolve(), &Compass::of(s)?, opts)
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A fresh, empty output directory under target/.
pub fn out_dir(name: &str) -> PathBuf {
    let d = repo(&format!("target/test-out/{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs directional gyro scenarios on up to two threads (this machine has two cores), results
/// in input order.
pub fn run_all(scenarios: &[Scenario]) -> Vec<GyroRun> {
    on_two_threads(scenarios, run)
}

/// Runs gyro-compass scenarios on up to two threads, results in input order.
pub fn compass_all(scenarios: &[Scenario]) -> Vec<CompassRun> {
    on_two_threads(scenarios, compass)
}

/// `f` of each scenario on up to two threads, results in input order.
fn on_two_threads<T: Send>(scenarios: &[Scenario], f: fn(&Scenario) -> T) -> Vec<T> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let slots: Vec<std::sync::Mutex<Option<T>>> =
        scenarios.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    if i >= scenarios.len() {
                        break;
                    }
                    *slots[i].lock().unwrap() = Some(f(&scenarios[i]));
                }
            });
        }
    });
    slots.into_iter().map(|m| m.into_inner().unwrap().expect("ran")).collect()
}

/// The built-in model with the spin servo's gain replaced (kv in N·m·s/rad), written under
/// target/; returns the path for `sim.model_path`.
pub fn model_with_spin_servo(kv: f64) -> String {
    let servo = r#"<velocity name="spin_motor" joint="spin" kv="2e-3"/>"#;
    let model = gyro_rig::instruments::directional_gyro::physics::plant::BUILTIN_MODEL;
    assert!(model.contains(servo), "built-in model's spin servo changed");
    let dir = out_dir(&format!("model-kv-{kv}"));
    let path = dir.join("directional_gyro.xml");
    std::fs::write(
        &path,
        model.replace(servo, &format!(r#"<velocity name="spin_motor" joint="spin" kv="{kv}"/>"#)),
    )
    .unwrap();
    path.display().to_string()
}

/// The `rig` binary of this build, ready for arguments.
pub fn rig_cmd() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_rig"))
}

/// A JSON file, parsed.
pub fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A recording's static entities include `want`, and nothing is logged outside `trees` (entity
/// path prefixes).
pub fn assert_entities(rrd: &gyro_rig::output::rerun::RrdContents, want: &[&str], trees: &[&str]) {
    for e in want {
        assert!(
            rrd.static_entities.contains(*e),
            "no static entity {e}: {:?}",
            rrd.static_entities
        );
    }
    for e in rrd.temporal_rows.keys().chain(&rrd.static_entities) {
        assert!(trees.iter().any(|p| e.starts_with(p)), "unexpected entity {e}");
    }
}

/// The pages of the documentation site (mkdocs.yml): README.md, its home page, and every
/// Markdown file of docs/, as repository paths, sorted.
pub fn site_pages() -> Vec<String> {
    let mut docs: Vec<String> = std::fs::read_dir(repo("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .map(|p| format!("docs/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    docs.sort();
    std::iter::once("README.md".to_string()).chain(docs).collect()
}

/// The Markdown pages mkdocs.yml's `nav` lists, as repository paths in nav order: `index.md`
/// (the home page scripts/mkdocs_hooks.py makes of the top-level README.md) as `README.md`,
/// the others under docs/.
pub fn nav_pages() -> Vec<String> {
    let text = std::fs::read_to_string(repo("mkdocs.yml")).unwrap();
    let nav = text.split_once("\nnav:\n").expect("mkdocs.yml has a nav").1;
    nav.lines()
        .take_while(|l| l.starts_with(' ') || l.is_empty())
        .filter_map(|l| l.trim().strip_prefix("- "))
        .map(|entry| entry.rsplit_once(": ").map_or(entry, |(_, page)| page).trim())
        .filter(|page| page.ends_with(".md"))
        .map(|page| if page == "index.md" { "README.md".into() } else { format!("docs/{page}") })
        .collect()
}
