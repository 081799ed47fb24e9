//! The laws an instrument takes from Python in its own terms rather than over its controller
//! interface's signals ([`crate::law::PyVectorLaw`]): one folder per such instrument, listed in
//! [`OWN_LAWS`] with one line each. Nothing outside these folders knows which instrument has
//! one: [`own_law`] finds it by the interface itself.

use gyro_rig::base::monitor::Monitor;
use gyro_rig::instrument::{ControllerInterface, Law};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

pub mod directional_gyro;

/// A law an instrument takes from Python in its own terms: for a run of `interface`, `law` makes
/// the run's law of a Python object (and the slot its exception is kept in); `register` adds
/// the Python classes it hands the object to the module.
pub struct OwnLaw {
    pub interface: &'static ControllerInterface,
    #[allow(clippy::type_complexity)]
    pub law: fn(&Bound<'_, PyAny>, Arc<Monitor>) -> PyResult<(Law, Arc<Mutex<Option<PyErr>>>)>,
    pub register: fn(&Bound<'_, PyModule>) -> PyResult<()>,
}

/// Every instrument's own Python law, one line each.
pub static OWN_LAWS: &[&OwnLaw] = &[&directional_gyro::OWN_LAW];

/// The own law of the instrument whose controller interface is `iface` (the same static), if it
/// has one.
pub fn own_law(iface: &'static ControllerInterface) -> Option<&'static OwnLaw> {
    OWN_LAWS.iter().copied().find(|o| std::ptr::eq(o.interface, iface))
}
