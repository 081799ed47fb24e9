//! The rig's errors as Python exceptions: bad input (a scenario key, value, file or model) is
//! `gyro_rig.ScenarioError` (a ValueError) with the message the command line prints after
//! `rig: bad input: `; anything else is `gyro_rig.RigError` (a RuntimeError).

use gyro_rig::RigError;
use pyo3::prelude::*;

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
    }
}
