//! Runs, comparisons, closed forms and sweeps: each one call into the rig's library, with the
//! GIL released while MuJoCo steps (a built-in law; a Python law needs the interpreter at every
//! control instant and keeps it) and a [`Monitor`] the Python side uses to stop the call
//! (Ctrl-C) and to draw progress. The results cross as JSON text (the command line's own
//! serialisation) and as raw little-endian float64 buffers that NumPy wraps without a copy.

use crate::errors::to_py_err;
use crate::law::law_for;
use crate::scenario::PyScenario;
use gyro_rig::base::monitor::Monitor;
use gyro_rig::config::scenario::with_origin;
use gyro_rig::instrument::{Invocation, RunOptions, Samples};
use gyro_rig::tools::sweep::{self as sweeps, Param, SweepSpec};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use std::path::PathBuf;
use std::sync::Arc;

/// A stop request and a progress count shared with a running call (`gyro_rig.base.monitor`).
#[pyclass(module = "gyro_rig._native", name = "Monitor", frozen)]
pub struct PyMonitor(pub Arc<Monitor>);

#[pymethods]
impl PyMonitor {
    #[new]
    fn new() -> PyMonitor {
        PyMonitor(Arc::new(Monitor::new()))
    }
    /// Asks the call to stop at its next observation, keeping what ran.
    fn stop(&self, reason: &str) {
        self.0.stop(reason)
    }
    /// Whole simulated seconds of a run, finished points of a sweep.
    #[getter]
    fn progress(&self) -> u64 {
        self.0.progress()
    }
}

/// The observed series of a run, its instrument's (`Samples::series`): name → (little-endian
/// float64 bytes, columns).
fn samples_dict<'py>(py: Python<'py>, s: &dyn Samples) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for series in s.series() {
        let bytes: Vec<u8> = series.values.iter().copied().flat_map(f64::to_le_bytes).collect();
        d.set_item(series.name, (PyByteArray::new(py, &bytes), series.columns))?;
    }
    Ok(d)
}

/// One run, as `rig run` makes it (its instrument's pipeline). Returns a dict: `summary` (the
/// JSON text `rig run --json` prints), `samples` ([`samples_dict`]), `headline` (the
/// instrument's headline: field, label, unit), `law_error` (the exception that stopped a
/// Python law, or None) and `motion_error` (the exception of the motion callable that stopped
/// the run, or None). A law or a motion the instrument cannot take is refused (ScenarioError);
/// the motion callable's exception before the run has started is raised as it is.
#[pyfunction]
#[pyo3(signature = (scenario, record, out, plots, force, law, monitor, motion=None))]
#[allow(clippy::too_many_arguments)] // the keywords of gyro_rig.run(), one to one
pub fn run<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    record: bool,
    out: Option<PathBuf>,
    plots: bool,
    force: bool,
    law: Option<&Bound<'py, PyAny>>,
    monitor: &PyMonitor,
    motion: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let origin = scenario.origin();
    let mut opts = RunOptions {
        out_dir: out,
        record,
        plots,
        invocation: Invocation {
            origin: Some(origin.clone()),
            overrides: scenario.sets.clone(),
            overwrite: force,
        },
        monitor: Some(monitor.0.clone()),
        ..RunOptions::default()
    };
    let s = &scenario.resolved;
    let it = gyro_rig::instruments::of(s).map_err(|e| to_py_err(with_origin(&origin, e)))?;
    let motion_error = match motion {
        None => None,
        Some(obj) => {
            let (m, error) = crate::motion::motion_for(obj)?;
            opts.motion = Some(m);
            Some(error)
        }
    };
    // Through the registry, which refuses a motion the instrument does not take.
    let run_it = |o: &RunOptions| gyro_rig::instruments::run(s, o);
    let (result, law_error) = match law {
        // The GIL stays held with a Python motion: it needs the interpreter at every instant.
        None if motion.is_some() => (run_it(&opts), None),
        None => (py.detach(|| run_it(&opts)), None),
        Some(obj) => {
            // The GIL stays held: the law needs the interpreter at every control instant.
            let (law, error) = law_for(obj, monitor.0.clone(), (it.part().name, it.controller()))?;
            let r = run_it(&RunOptions { law: Some(law), ..opts });
            let e = error.lock().ok().and_then(|mut e| e.take());
            (r, e)
        }
    };
    let motion_error = motion_error.and_then(|e| e.lock().ok().and_then(|mut e| e.take()));
    let run = match (result, motion_error) {
        (Ok(run), e) => (run, e),
        // Before the run started (its first sample): the callable's own exception.
        (Err(_), Some(e)) => return Err(e),
        (Err(e), None) => return Err(to_py_err(with_origin(&origin, e))),
    };
    let (run, motion_error) = run;
    let d = PyDict::new(py);
    d.set_item("summary", run.summary.to_json())?;
    d.set_item("samples", samples_dict(py, run.samples.as_ref())?)?;
    let h = &it.part().headline;
    d.set_item("headline", (h.field, h.label, h.unit))?;
    d.set_item("law_error", law_error.map(|e| e.into_value(py)))?;
    d.set_item("motion_error", motion_error.map(|e| e.into_value(py)))?;
    Ok(d)
}

/// `rig compare --json`: the closed form, the simplified equations and the multibody run (the
/// JSON text, with the multibody run's whole summary under `multibody_summary`).
#[pyfunction]
pub fn compare(py: Python<'_>, scenario: &PyScenario, monitor: &PyMonitor) -> PyResult<String> {
    let opts = RunOptions { monitor: Some(monitor.0.clone()), ..RunOptions::default() };
    let origin = scenario.origin();
    let s = &scenario.resolved;
    let c = py
        .detach(|| gyro_rig::instruments::of(s)?.compare(s, &opts, None))
        .map_err(|e| to_py_err(with_origin(&origin, e)))?;
    Ok(c.json)
}

/// `rig analytic`: the scenario's instrument's closed forms alone (JSON text).
#[pyfunction]
pub fn analytic(scenario: &PyScenario) -> PyResult<String> {
    let s = &scenario.resolved;
    gyro_rig::instruments::of(s)
        .and_then(|it| it.analytic(s))
        .map_err(|e| to_py_err(with_origin(&scenario.origin(), e)))
}

/// `rig sweep`: `params` is a list of (key, [TOML literals]); one or two keys. Returns the
/// JSON text of `sweep.json` and the instrument's columns of `sweep.csv` (comma-separated). With `out`, writes `sweep.csv`, `sweep.json` and the plots there
/// as the command line does (and each point's recording in `out/points/` with `record`).
#[pyfunction]
#[pyo3(signature = (scenario, params, jobs, out, record, monitor))]
pub fn sweep(
    py: Python<'_>,
    scenario: &PyScenario,
    params: Vec<(String, Vec<String>)>,
    jobs: usize,
    out: Option<PathBuf>,
    record: bool,
    monitor: &PyMonitor,
) -> PyResult<(String, String)> {
    let (base_toml, origin, base_sets) = scenario.base().map_err(to_py_err)?;
    let spec = SweepSpec {
        base_toml,
        origin: origin.clone(),
        base_sets,
        params: params.into_iter().map(|(key, values)| Param { key, values }).collect(),
    };
    spec.check().map_err(to_py_err)?;
    if jobs == 0 {
        return Err(to_py_err(gyro_rig::RigError::input(
            "jobs = 0: need at least one worker thread",
        )));
    }
    if record && out.is_none() {
        return Err(to_py_err(gyro_rig::RigError::input(
            "record=True needs out=DIR for the points' recordings",
        )));
    }
    if let Some(dir) = &out {
        gyro_rig::output::files::prepare_dir(dir).map_err(to_py_err)?;
    }
    let points = out.as_ref().map(|d| d.join("points"));
    let result = py.detach(|| {
        let settings = sweeps::Settings {
            jobs,
            record_dir: points.as_deref().filter(|_| record),
            checkpoint: out.as_deref(),
            monitor: Some(monitor.0.clone()),
            ..sweeps::Settings::default()
        };
        let r = sweeps::run_with(&spec, &settings);
        match &out {
            Some(dir) => r.write(dir, &spec).map(|_| r),
            None => Ok(r),
        }
    });
    let r = result.map_err(|e| to_py_err(with_origin(&origin, e)))?;
    let columns: Vec<&str> = r.columns();
    Ok((serde_json::to_string(&r).expect("sweep serialises"), columns.join(",")))
}

/// The sweep columns an instrument renamed, (old, new) (`Part::renamed_columns`): what
/// `gyro_rig.Sweep` still answers under the old name for one release. `instrument`: its name,
/// `None` for the default one; an unknown name has none.
#[pyfunction]
#[pyo3(signature = (instrument))]
pub fn renamed_columns(instrument: Option<&str>) -> Vec<(&'static str, &'static str)> {
    let it = match instrument {
        None => Some(gyro_rig::instruments::default()),
        Some(name) => gyro_rig::instruments::named(name),
    };
    it.map_or_else(Vec::new, |it| it.part().renamed_columns.to_vec())
}

/// `tools::sweep::parse_values`: `start:stop:step` or a comma list, as `rig sweep --values`.
#[pyfunction]
pub fn parse_values(key: &str, spec: &str) -> PyResult<Vec<String>> {
    sweeps::parse_values(key, spec).map_err(to_py_err)
}
