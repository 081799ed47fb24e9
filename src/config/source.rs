//! Where a command takes a scenario it takes `--mode MODE` (the paper's case for a correction
//! mode), `--scenario FILE` or `--scenario NAME` (a built-in scenario): [`Source`] is that
//! choice before it is parsed, [`Source::load`] the scenario it gives.

use crate::base::error::RigError;
use crate::config::builtin::{self, names, origin, scenario};
use crate::config::scenario::Scenario;
use std::path::{Path, PathBuf};

/// The name of `--mode none`'s scenario (the positional case's deck with the correction off),
/// also a name `--scenario` takes.
pub const NONE_NAME: &str = "paper-none-phase0";

/// A scenario before it is parsed: its text, where it came from (for messages and for the
/// paths in it) and overrides that make it what was asked for (`--mode none`).
#[derive(Debug, Clone)]
pub struct Source {
    pub text: String,
    /// The file name, or `built-in scenario NAME`.
    pub origin: String,
    /// The file, when it came from one (its directory anchors the paths written in it).
    pub file: Option<PathBuf>,
    /// Overrides applied before the user's `--set` (empty but for `--mode none`).
    pub pre_sets: Vec<String>,
}

impl Source {
    /// The scenario a command was given: `--mode MODE`, `--scenario FILE|NAME` (a file when one
    /// exists at that path, else a built-in name), or `default_mode` when neither is given
    /// (`None`: one of them is required, bad input naming both).
    pub fn choose(
        mode: Option<&str>,
        scenario: Option<&str>,
        default_mode: Option<&str>,
    ) -> Result<Source, RigError> {
        match (mode, scenario) {
            (_, Some(s)) => Source::named(s),
            (Some(m), None) => Source::mode(m),
            (None, None) => match default_mode {
                Some(m) => Source::mode(m),
                None => Err(RigError::input(format!(
                    "give a scenario: --scenario FILE, --scenario NAME (built-in: {}) or --mode MODE",
                    names().join(", ")
                ))),
            },
        }
    }

    /// `--scenario FILE|NAME`.
    pub fn named(s: &str) -> Result<Source, RigError> {
        let path = Path::new(s);
        if path.is_file() {
            let text = std::fs::read_to_string(path)
                .map_err(|e| RigError::input(format!("{s}: cannot read scenario: {e}")))?;
            return Ok(Source {
                text,
                origin: s.to_string(),
                file: Some(path.to_path_buf()),
                pre_sets: Vec::new(),
            });
        }
        if s == NONE_NAME {
            // The name `--mode none` gives its run, so that a run's name is a scenario name.
            return Source::mode("none");
        }
        match scenario(s) {
            Some(text) => Ok(Source {
                text: text.to_string(),
                origin: origin(s),
                file: None,
                pre_sets: Vec::new(),
            }),
            None if path.exists() => Err(RigError::input(format!("{s}: not a scenario file"))),
            None => Err(RigError::input(format!(
                "--scenario {s}: no such file, and no built-in scenario of that name (built-in: {})",
                names().join(", ")
            ))),
        }
    }

    /// `--mode MODE`: the paper's scenario for a correction mode; `none` runs the positional
    /// case's deck with the correction off, named `paper-none-phase0` so it does not mix with
    /// the positional results.
    pub fn mode(m: &str) -> Result<Source, RigError> {
        use crate::config::scenario::Mode;
        let mode = Mode::parse(m).ok_or_else(|| {
            let allowed: Vec<&str> = Mode::ALL.iter().map(|m| m.as_str()).collect();
            RigError::input(format!(
                "--mode {m:?}: unknown mode (allowed: {})",
                allowed.join(" | ")
            ))
        })?;
        let name = match mode {
            Mode::Positional | Mode::None => "paper-positional-phase0",
            Mode::IntegralPositional => "paper-integral-positional-phase90",
            Mode::Integral => "paper-integral",
        };
        let mut s = Source::named(name)?;
        if mode == Mode::None {
            s.pre_sets = vec!["correction.mode=none".to_string(), format!("name={NONE_NAME}")];
        }
        Ok(s)
    }

    /// The overrides to apply, in order: [`Source::pre_sets`], then `sets`.
    pub fn all_sets(&self, sets: &[String]) -> Vec<String> {
        self.pre_sets.iter().chain(sets).cloned().collect()
    }

    /// The scenario, with the user's overrides `sets` (after [`Source::pre_sets`]), validated,
    /// its paths resolved by the one rule ([`Self::resolved_text`], [`resolved_set`]).
    pub fn load(&self, sets: &[String]) -> Result<Scenario, RigError> {
        let all: Vec<String> = self.all_sets(sets).iter().map(|s| resolved_set(s)).collect();
        let s = Scenario::from_toml(&self.resolved_text()?, &self.origin, &all)?;
        Ok(s)
    }

    /// The scenario's text with every relative path in it made absolute against the file's
    /// directory (a built-in scenario's `motion.file` becomes the data file carried beside it,
    /// `builtin:NAME`); `builtin:` names stay. Malformed TOML is left for the scenario's own
    /// parser to report (with its line and column).
    pub fn resolved_text(&self) -> Result<String, RigError> {
        let Ok(mut doc) = self.text.parse::<toml::Table>() else {
            return Ok(self.text.clone());
        };
        let mut changed = false;
        for key in PATH_KEYS {
            let (section, name) = key.split_once('.').expect("section.key");
            let Some(toml::Value::String(p)) = doc.get_mut(section).and_then(|t| t.get_mut(name))
            else {
                continue;
            };
            let resolved = match &self.file {
                _ if p.starts_with(builtin::PREFIX) || Path::new(p.as_str()).is_absolute() => {
                    continue;
                }
                Some(f) => absolute(&f.parent().unwrap_or(Path::new("")).join(p.as_str())),
                None if builtin::data(p).is_some() => format!("{}{p}", builtin::PREFIX),
                None => continue,
            };
            *p = resolved;
            changed = true;
        }
        if !changed {
            return Ok(self.text.clone());
        }
        toml::to_string(&doc).map_err(|e| RigError::other(format!("{}: {e}", self.origin)))
    }
}

/// The keys that hold a path (a file the scenario reads).
pub const PATH_KEYS: [&str; 2] = ["sim.model_path", "motion.file"];

/// `path` made absolute against the current directory (without touching the file system).
fn absolute(path: &Path) -> String {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()).display().to_string()
}

/// A `--set` of a path key (`--set motion.file=local.csv`) with its relative path made absolute
/// against the current directory, like any path on the command line; other `--set`s as given.
pub fn resolved_set(set: &str) -> String {
    let Some((key, raw)) = set.split_once('=') else {
        return set.to_string();
    };
    if !PATH_KEYS.contains(&key.trim()) {
        return set.to_string();
    }
    let raw = raw.trim();
    // The value as `apply_set` reads it: TOML (a quoted string), else the bare word.
    let value =
        match format!("v = {raw}").parse::<toml::Table>().ok().and_then(|mut t| t.remove("v")) {
            Some(toml::Value::String(v)) => v,
            Some(_) => return set.to_string(),
            None => raw.to_string(),
        };
    if value.is_empty() || value.starts_with(builtin::PREFIX) || Path::new(&value).is_absolute() {
        return set.to_string();
    }
    format!("{}={}", key.trim(), toml::Value::String(absolute(Path::new(&value))))
}

impl Source {}

/// The scenario a run summary records (`provenance.scenario`, the resolved scenario), parsed
/// and validated again; `origin` (the summary's file) names it in messages.
pub fn from_summary(summary: &serde_json::Value, origin: &str) -> Result<Scenario, RigError> {
    let Some(recorded) = summary.pointer("/provenance/scenario") else {
        return Err(RigError::input(format!(
            "{origin}: no provenance.scenario (written by an older rig?)"
        )));
    };
    // TOML has no null: an absent optional key is what null stands for.
    fn without_nulls(v: &serde_json::Value) -> Option<serde_json::Value> {
        use serde_json::Value;
        match v {
            Value::Null => None,
            Value::Object(m) => Some(Value::Object(
                m.iter().filter_map(|(k, x)| without_nulls(x).map(|x| (k.clone(), x))).collect(),
            )),
            Value::Array(a) => Some(Value::Array(a.iter().filter_map(without_nulls).collect())),
            other => Some(other.clone()),
        }
    }
    let clean = without_nulls(recorded).unwrap_or_default();
    let text = toml::to_string(&clean).map_err(|e| {
        RigError::input(format!("{origin}: provenance.scenario is not a scenario: {e}"))
    })?;
    Scenario::from_toml(&text, &format!("{origin} (provenance.scenario)"), &[])
}
