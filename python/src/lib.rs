//! `gyro_rig._native`: the Rust side of the `gyro_rig` Python package (python/gyro_rig/ wraps
//! it): scenarios with the command line's keys and checks, runs with built-in or Python
//! correction laws, comparisons, closed forms, sweeps and finished runs read back, all through the rig's library.

mod convert;
mod errors;
mod instruments;
mod law;
mod load;
mod motion;
mod run;
mod scenario;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<scenario::PyScenario>()?;
    for own in instruments::OWN_LAWS {
        (own.register)(m)?;
    }
    m.add_class::<law::DeckState>()?;
    m.add_class::<run::PyMonitor>()?;
    m.add_function(wrap_pyfunction!(scenario::_literal, m)?)?;
    m.add_function(wrap_pyfunction!(law::deck_angular_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(law::interface, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::compare, m)?)?;
    m.add_function(wrap_pyfunction!(run::analytic, m)?)?;
    m.add_function(wrap_pyfunction!(run::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run::parse_values, m)?)?;
    m.add_function(wrap_pyfunction!(load::load, m)?)?;
    m.add_function(wrap_pyfunction!(run::renamed_columns, m)?)?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("RigError", py.get_type::<errors::RigRunError>())?;
    m.add("rig_version", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
