//! What the binary carries: every shipped scenario and the files they name (models, recorded
//! motion), so `--scenario NAME` and `sim.model_path = "builtin:marine_dg"` work from any
//! directory, in a copied `scenarios/` folder and in an installed `rig`. A program built on the
//! rig adds its own instrument's scenarios and models to these ([`register`], which the
//! instrument registry calls with what `Instrument::builtins` gives), so they work the same way.

use std::sync::RwLock;

/// The prefix of a built-in file's name in a scenario (`builtin:marine_dg`).
pub const PREFIX: &str = "builtin:";

// SCENARIOS, MODELS and DATA: every file of scenarios/ and models/, listed by build.rs
// (`builtin_files`), so that the shared code names no instrument's scenario or model.
include!(concat!(env!("OUT_DIR"), "/builtin_files.rs"));

/// Files a program built on the rig carries for its own instruments: scenarios and models, by
/// name, after the rig's own ([`register`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct Builtins {
    /// Scenarios by name (`--scenario NAME`), their TOML text.
    pub scenarios: &'static [(&'static str, &'static str)],
    /// Models by the name after [`PREFIX`] (`sim.model_path = "builtin:NAME"`), their MJCF.
    pub models: &'static [(&'static str, &'static str)],
}

/// What [`register`] added.
static EXTRA: RwLock<Vec<Builtins>> = RwLock::new(Vec::new());

/// Adds a program's own scenarios and models to the built-in ones; a name the rig (or an
/// earlier registration) already carries is refused, naming it.
pub fn register(b: Builtins) -> Result<(), String> {
    for (n, _) in b.scenarios {
        if scenario(n).is_some() {
            return Err(format!("built-in scenario {n:?} is registered twice"));
        }
    }
    for (n, _) in b.models {
        if model(n).is_some() {
            return Err(format!("built-in model {PREFIX}{n} is registered twice"));
        }
    }
    EXTRA.write().expect("no panics while holding the lock").push(b);
    Ok(())
}

/// Every built-in scenario: the rig's, then the registered ones.
fn all_scenarios() -> Vec<(&'static str, &'static str)> {
    let extra = EXTRA.read().expect("no panics while holding the lock");
    SCENARIOS
        .iter()
        .copied()
        .chain(extra.iter().flat_map(|b| b.scenarios.iter().copied()))
        .collect()
}

/// Every built-in model: the rig's, then the registered ones.
fn all_models() -> Vec<(&'static str, &'static str)> {
    let extra = EXTRA.read().expect("no panics while holding the lock");
    MODELS.iter().copied().chain(extra.iter().flat_map(|b| b.models.iter().copied())).collect()
}

/// The text of a built-in scenario.
pub fn scenario(name: &str) -> Option<&'static str> {
    all_scenarios().into_iter().find(|(n, _)| *n == name).map(|(_, t)| t)
}

/// The MJCF text of `builtin:NAME` (`name` with or without the prefix).
pub fn model(name: &str) -> Option<&'static str> {
    let name = name.strip_prefix(PREFIX).unwrap_or(name);
    all_models().into_iter().find(|(n, _)| *n == name).map(|(_, t)| t)
}

/// A data file of the built-in scenarios (`recorded-two-harmonic.csv`).
pub fn data(name: &str) -> Option<&'static str> {
    let name = name.strip_prefix(PREFIX).unwrap_or(name);
    DATA.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of the built-in models, for messages (`builtin:directional_gyro, builtin:marine_dg`).
pub fn model_names() -> String {
    all_models().iter().map(|(n, _)| format!("{PREFIX}{n}")).collect::<Vec<_>>().join(", ")
}

/// The origin of a built-in scenario in messages and provenance.
pub fn origin(name: &str) -> String {
    format!("built-in scenario {name}")
}

/// The built-in scenario an origin string names (the inverse of [`origin`]).
pub fn named_by_origin(origin: &str) -> Option<&'static str> {
    let name = origin.strip_prefix("built-in scenario ")?;
    all_scenarios().into_iter().find(|(n, _)| *n == name).map(|(n, _)| n)
}

/// The names of the built-in scenarios (the rig's, then the registered ones).
pub fn names() -> Vec<&'static str> {
    all_scenarios().into_iter().map(|(n, _)| n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Every shipped scenario file is built in under its file stem, and every built-in is one.
    #[test]
    fn every_shipped_scenario_is_built_in() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        let mut stems: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        stems.sort();
        assert_eq!(stems, names(), "scenarios/ and the built-in list differ");
    }
}
