//! `gyro_rig.Scenario`: a scenario as the command line makes it — a source (a built-in
//! scenario, a file, TOML text or a dict) and `--set` overrides, resolved and validated by the
//! rig's own `config::scenario` after every change, so keys, defaults, checks and messages are
//! the command line's.

use crate::convert::{py_to_toml, toml_to_py};
use crate::errors::to_py_err;
use gyro_rig::config::builtin;
use gyro_rig::config::scenario::Scenario;
use gyro_rig::config::source::{Source, resolved_set};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A scenario: what to simulate. Made by `Scenario.builtin`, `Scenario.load`,
/// `Scenario.from_toml` or `Scenario.from_dict`; changed by `set` with the keys of `--set`.
#[pyclass(module = "gyro_rig", name = "Scenario")]
#[derive(Debug, Clone)]
pub struct PyScenario {
    /// Where it comes from, as the command line's `--mode` / `--scenario` make it.
    pub source: Source,
    /// The overrides, as `--set KEY=VALUE` strings, in order.
    pub sets: Vec<String>,
    pub resolved: Scenario,
}

/// The scenario of `source` with `sets`, validated as the command line validates it (its
/// instrument's own table by its instrument).
fn checked(source: &Source, sets: &[String]) -> Result<Scenario, gyro_rig::RigError> {
    gyro_rig::instruments::checked(source.load(sets)?)
        .map_err(|e| gyro_rig::config::scenario::with_origin(&source.origin, e))
}

impl PyScenario {
    fn make(source: Source, sets: Vec<String>) -> PyResult<PyScenario> {
        let resolved = checked(&source, &sets).map_err(to_py_err)?;
        Ok(PyScenario { source, sets, resolved })
    }

    /// The origin as the command line names it in messages and the provenance.
    pub fn origin(&self) -> String {
        self.source.origin.clone()
    }

    /// The base TOML text (paths resolved), its origin, and every override (the built-in
    /// `none` case's own first), as `rig sweep` builds its base: what a sweep varies.
    pub fn base(&self) -> Result<(String, String, Vec<String>), gyro_rig::RigError> {
        let sets = self.source.all_sets(&self.sets).iter().map(|s| resolved_set(s)).collect();
        Ok((self.source.resolved_text()?, self.source.origin.clone(), sets))
    }
}

/// Names of the modes `rig run --mode` takes.
fn mode_names() -> Vec<&'static str> {
    gyro_rig::config::scenario::Mode::ALL.iter().map(|m| m.as_str()).collect()
}

/// The VALUE of `--set KEY=VALUE` for a Python value (what `Scenario.set` and `sweep` write).
#[pyfunction]
pub fn _literal(value: &Bound<'_, PyAny>) -> PyResult<String> {
    set_literal(value)
}

/// A literal for `--set KEY=VALUE` from a Python value: a word the command line would read as
/// a string is written bare (as a user types it), anything else as its TOML literal.
fn set_literal(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(text) = value.extract::<String>() {
        let bare_is_string =
            format!("v = {text}").parse::<toml::Table>().is_err() && text.parse::<f64>().is_err();
        let plain = !text.is_empty()
            && text.chars().all(|c| c.is_ascii_alphanumeric() || "-_./".contains(c));
        return Ok(if bare_is_string && plain {
            text
        } else {
            toml::Value::String(text).to_string()
        });
    }
    if value.is_instance_of::<pyo3::types::PyFloat>() {
        // Python's repr is the shortest text that reads back to the same float.
        return Ok(value.repr()?.to_string());
    }
    Ok(py_to_toml(value)?.to_string())
}

#[pymethods]
impl PyScenario {
    /// The paper's scenario for a correction mode, as `rig run --mode NAME` (`none`,
    /// `positional`, `integral-positional`, `integral`), or a built-in scenario by name, as
    /// `rig run --scenario NAME` (`Scenario.builtins()` lists them), e.g. `"sea-state-moderate"`.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<PyScenario> {
        if mode_names().contains(&name) {
            return Self::make(Source::mode(name).map_err(to_py_err)?, Vec::new());
        }
        match builtin::scenario(name) {
            Some(text) => Self::make(
                Source {
                    text: text.to_string(),
                    origin: builtin::origin(name),
                    file: None,
                    pre_sets: Vec::new(),
                },
                Vec::new(),
            ),
            None => Err(to_py_err(gyro_rig::RigError::input(format!(
                "no built-in scenario named {name:?} (built-in: {})",
                Self::builtins().join(", ")
            )))),
        }
    }

    /// The names `builtin` takes: the modes, then the built-in scenarios.
    #[staticmethod]
    fn builtins() -> Vec<String> {
        mode_names().into_iter().chain(builtin::names()).map(String::from).collect()
    }

    /// Reads a scenario file (TOML), as `rig run --scenario PATH`; a relative `sim.model_path`
    /// or `motion.file` in it is relative to the file.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyScenario> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            to_py_err(gyro_rig::RigError::input(format!("{origin}: cannot read scenario: {e}")))
        })?;
        Self::make(Source { text, origin, file: Some(path), pre_sets: Vec::new() }, Vec::new())
    }

    /// A scenario from TOML text; `origin` names it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: String, origin: &str) -> PyResult<PyScenario> {
        Self::make(
            Source { text, origin: origin.to_string(), file: None, pre_sets: Vec::new() },
            Vec::new(),
        )
    }

    /// A scenario from a dict of sections (`{"motion": {"heading_deg": 90}}`); a dotted key
    /// (`{"motion.heading_deg": 90}`) is an override as `set` makes it. Keys left out take
    /// their defaults.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<PyScenario> {
        let mut table = toml::Table::new();
        let mut sets = Vec::new();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            if key.contains('.') {
                sets.push(format!("{key}={}", set_literal(&v)?));
            } else {
                table.insert(key, py_to_toml(&v)?);
            }
        }
        let text = toml::to_string(&table)
            .map_err(|e| to_py_err(gyro_rig::RigError::input(format!("dict: {e}"))))?;
        Self::make(Source { text, origin: "dict".into(), file: None, pre_sets: Vec::new() }, sets)
    }

    /// Overrides a key as `--set KEY=VALUE` does and returns the scenario (so calls chain):
    /// `s.set("motion.heading_deg", 90)`, or `s.set("motion.heading_deg=90")`; a dict sets
    /// several keys at once, checked together as several `--set` are
    /// (`s.set({"sim.duration_s": 20, "sim.settle_s": 5})`), and so does a list of `KEY=VALUE`
    /// strings (`s.set(["sim.duration_s=20", "sim.settle_s=5"])`). A bad key or value raises
    /// ScenarioError with the command line's message and leaves `s` unchanged.
    #[pyo3(signature = (key, value = None))]
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &Bound<'py, PyAny>,
        value: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let mut sets = slf.sets.clone();
        if let (Ok(list), None) = (key.cast::<pyo3::types::PyList>(), value) {
            for item in list.iter() {
                sets.push(item.extract::<String>()?);
            }
        } else {
            match (key.cast::<PyDict>(), value) {
                (Ok(d), None) => {
                    for (k, v) in d.iter() {
                        sets.push(format!("{}={}", k.extract::<String>()?, set_literal(&v)?));
                    }
                }
                (Ok(_), Some(_)) => {
                    return Err(pyo3::exceptions::PyTypeError::new_err(
                        "set(dict) takes no second argument",
                    ));
                }
                (Err(_), Some(v)) => {
                    sets.push(format!("{}={}", key.extract::<String>()?, set_literal(v)?))
                }
                (Err(_), None) => sets.push(key.extract::<String>()?),
            }
        }
        let resolved = checked(&slf.source, &sets).map_err(to_py_err)?;
        slf.sets = sets;
        slf.resolved = resolved;
        Ok(slf)
    }

    /// An independent copy.
    fn copy(&self) -> PyScenario {
        self.clone()
    }

    /// The resolved scenario (every key, after overrides and defaults) as TOML, as
    /// `rig check FILE --print` prints it; `Scenario.from_toml` reads it back.
    fn to_toml(&self) -> String {
        gyro_rig::config::resolve::scenario_hash(&self.resolved).0
    }

    /// The resolved scenario as a dict of sections.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let value = toml::Value::try_from(&self.resolved)
            .map_err(|e| to_py_err(gyro_rig::RigError::other(e.to_string())))?;
        toml_to_py(py, &value)
    }

    /// The value of one key of the resolved scenario (`"motion.heading_deg"`).
    fn get(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let mut value = toml::Value::try_from(&self.resolved)
            .map_err(|e| to_py_err(gyro_rig::RigError::other(e.to_string())))?;
        for part in key.split('.') {
            value = match value {
                toml::Value::Table(mut t) => t.remove(part),
                _ => None,
            }
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(key.to_string()))?;
        }
        toml_to_py(py, &value)
    }

    /// The scenario's name (the stem of its output files).
    #[getter]
    fn name(&self) -> String {
        self.resolved.name.clone()
    }

    /// Where it came from, as the command line names it (a file, `built-in scenario …`).
    #[getter(origin)]
    fn py_origin(&self) -> String {
        self.origin()
    }

    /// The overrides applied, as `KEY=VALUE` strings (the summary's `provenance.overrides`).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The instrument on the deck (`instrument`; the default when the scenario names none).
    #[getter]
    fn instrument(&self) -> PyResult<String> {
        let it = gyro_rig::instruments::of(&self.resolved).map_err(to_py_err)?;
        Ok(it.part().name.to_string())
    }

    /// Simulated time (s), `sim.duration_s`.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.resolved.sim.duration_s
    }

    fn __repr__(&self) -> String {
        let sets = if self.sets.is_empty() {
            String::new()
        } else {
            format!(", overrides {:?}", self.sets)
        };
        format!("Scenario({:?} from {}{sets})", self.resolved.name, self.origin())
    }
}
