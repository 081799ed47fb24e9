//! The rig's errors as Python exceptions: bad input (a scenario key, value, file or model) is
//! `gyro_rig.ScenarioError` (a ValueError) with the message the command line prints after
//! `rig: bad input: `; anything else is `gyro_rig.RigError` (a RuntimeError).

use gyro_rig::RigError;
use pyo3::prelude::*;
use std::sync::Mutex;

pyo3::create_exception!(
    gyro_rig,
    ScenarioError,
    pyo3::exceptions::PyValueError,
    "Bad input: a scenario key, value, file or model, with the command line's message."
);
pyo3::create_exception!(
    gyro_rig,
    RigRunError,
    pyo3::exceptions::PyRuntimeError,
    "An error that stopped the rig (I/O while writing results, …)."
);

pub fn to_py_err(e: RigError) -> PyErr {
    match e {
        RigError::Input(m) => ScenarioError::new_err(m),
        RigError::Other(m) => RigRunError::new_err(m),
        // An outside controller (rig serve) that failed before its run: not reachable from
        // the package's calls, mapped as any other error that stopped the rig.
        RigError::Controller(m) => RigRunError::new_err(m),
    }
}

/// A user's Python callable (`who`, e.g. "the law relay") raised `e`: the first exception is
/// kept in `slot` for the caller, and what happened is returned as a sentence ("… raised
/// ValueError(…)", then `at`), for the run's stop.
pub fn keep_first(
    py: Python<'_>,
    slot: &Mutex<Option<PyErr>>,
    who: &str,
    at: &str,
    e: PyErr,
) -> String {
    let what = format!(
        "{who} raised {}{at}",
        e.value(py).repr().map(|r| r.to_string()).unwrap_or_default()
    );
    if let Ok(mut slot) = slot.lock()
        && slot.is_none()
    {
        *slot = Some(e);
    }
    what
}
