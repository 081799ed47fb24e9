//! Laws written in Python, run through the same pipeline as the built-in laws (the
//! instrument's digital layer, sensor imperfections, recording, estimates, summary). The law
//! follows the instrument's controller interface (`Instrument::controller`): in the
//! instrument's own terms when it has them (`crate::instruments`: the directional gyro's
//! correction law, any object with `torques(self, i) -> (outer_n_m, inner_n_m)`); for any other
//! interface (the electric gyro-compass's torquers, the vertical gyro's erection) an object with
//! `actuate(self, o)`, `o` the observations by name, returning the actuations in the
//! interface's order ([`PyVectorLaw`]); [`interface`] lists a scenario's signals.
//!
//! An exception in the law stops the run at its next observation: the rig keeps what ran (as
//! on Ctrl-C) and the exception, with its traceback, is handed back to the caller.

use gyro_rig::base::monitor::Monitor;
use gyro_rig::instrument::{ControllerInterface, Law, VectorLaw, vector_law};
use gyro_rig::motion::{DeckState as RustDeck, N_DECK};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// The deck's joint state at the middle of the coming step (`gyro_rig::motion::DeckState`):
/// positions `q`, rates `qd` and accelerations `qdd` of the six deck joints in the order east,
/// north, up (m, m/s, m/s²), yaw, pitch, roll (rad, rad/s, rad/s²).
#[pyclass(module = "gyro_rig", frozen, name = "DeckState")]
#[derive(Debug, Clone, Copy)]
pub struct DeckState {
    q: [f64; N_DECK],
    qd: [f64; N_DECK],
    qdd: [f64; N_DECK],
}

impl DeckState {
    /// The deck joints' state as the rig's `DeckState` has it.
    pub fn of(d: &RustDeck) -> DeckState {
        DeckState { q: d.q, qd: d.qd, qdd: d.qdd }
    }
}

#[pymethods]
impl DeckState {
    /// Positions: east, north, up (m), yaw, pitch, roll (rad).
    #[getter]
    fn q(&self) -> [f64; N_DECK] {
        self.q
    }
    /// Rates: east, north, up (m/s), yaw, pitch, roll (rad/s).
    #[getter]
    fn qd(&self) -> [f64; N_DECK] {
        self.qd
    }
    /// Accelerations: east, north, up (m/s²), yaw, pitch, roll (rad/s²).
    #[getter]
    fn qdd(&self) -> [f64; N_DECK] {
        self.qdd
    }
    /// The deck's angular velocity in the level frame (rad/s, east, north, up), what a rate gyro
    /// on the deck measures: `gyro_rig::motion::deck_angular_velocity`.
    fn angular_velocity_rad_s(&self) -> [f64; 3] {
        deck_angular_velocity(self.q, self.qd)
    }
    fn __repr__(&self) -> String {
        format!("DeckState(q={:?}, qd={:?}, qdd={:?})", self.q, self.qd, self.qdd)
    }
}

/// The deck's angular velocity in the level frame (rad/s; east, north, up) from the deck
/// joints' positions `q` and rates `qd` (6 each, `DeckState` order).
#[pyfunction]
pub fn deck_angular_velocity(q: [f64; N_DECK], qd: [f64; N_DECK]) -> [f64; 3] {
    let w = gyro_rig::motion::deck_angular_velocity(&q, &qd);
    [w.x, w.y, w.z]
}

/// A Python object as a [`VectorLaw`] over an instrument's controller interface: its method
/// `actuate(self, o)` gets the observations as a dict by signal name (the interface's
/// `observations`, in order) and returns the actuations, a sequence of floats in the
/// interface's order or a dict by name (a name left out holds its last value).
pub struct PyVectorLaw {
    actuate: Py<PyAny>,
    name: String,
    interface: &'static ControllerInterface,
    error: Arc<Mutex<Option<PyErr>>>,
    monitor: Arc<Monitor>,
}

impl PyVectorLaw {
    fn new(
        obj: &Bound<'_, PyAny>,
        interface: &'static ControllerInterface,
        monitor: Arc<Monitor>,
    ) -> PyResult<PyVectorLaw> {
        let names = |s: &[gyro_rig::instrument::Signal]| {
            s.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
        };
        let actuate = obj.getattr("actuate").map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "a law for the interface {:?} needs a method actuate(self, o) -> ({}), o a dict \
                 of {}",
                interface.name,
                names(interface.actuations),
                names(interface.observations)
            ))
        })?;
        let name = match obj.getattr("name") {
            Ok(n) => n.extract::<String>()?,
            Err(_) => obj.get_type().name()?.to_string(),
        };
        Ok(PyVectorLaw {
            actuate: actuate.unbind(),
            name,
            interface,
            error: Arc::new(Mutex::new(None)),
            monitor,
        })
    }

    fn clone_ref(&self, py: Python<'_>) -> PyVectorLaw {
        PyVectorLaw {
            actuate: self.actuate.clone_ref(py),
            name: self.name.clone(),
            interface: self.interface,
            error: self.error.clone(),
            monitor: self.monitor.clone(),
        }
    }

    /// The actuations `r` returned, into `a`.
    fn read(&self, r: &Bound<'_, PyAny>, a: &mut [f64]) -> PyResult<()> {
        let acts = self.interface.actuations;
        if let Ok(d) = r.cast::<pyo3::types::PyDict>() {
            for (k, v) in d.iter() {
                let k: String = k.extract()?;
                let i = self.interface.actuation(&k).ok_or_else(|| {
                    pyo3::exceptions::PyKeyError::new_err(format!(
                        "{}.actuate returned {k:?}, which is not an actuation of {:?} ({})",
                        self.name,
                        self.interface.name,
                        acts.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
                    ))
                })?;
                a[i] = v.extract()?;
            }
            return Ok(());
        }
        let v: Vec<f64> = r.extract().ok().filter(|v: &Vec<f64>| v.len() == a.len()).ok_or_else(|| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "{}.actuate must return ({}), {} floats, or a dict of them by name; it returned {}",
                self.name,
                acts.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
                a.len(),
                r.repr().map(|s| s.to_string()).unwrap_or_default()
            ))
        })?;
        a.copy_from_slice(&v);
        Ok(())
    }
}

impl VectorLaw for PyVectorLaw {
    fn name(&self) -> &str {
        &self.name
    }

    fn actuate(&mut self, _t_s: f64, o: &[f64], a: &mut [f64]) {
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return;
        }
        Python::attach(|py| {
            let mut call = || -> PyResult<()> {
                let d = pyo3::types::PyDict::new(py);
                for (s, v) in self.interface.observations.iter().zip(o) {
                    d.set_item(s.name, *v)?;
                }
                let r = self.actuate.call1(py, (d,))?;
                self.read(r.bind(py), a)
            };
            if let Err(e) = call() {
                let who = format!("the law {}", self.name);
                self.monitor.stop(&crate::errors::keep_first(py, &self.error, &who, "", e));
            }
        })
    }
}

/// A Python law for a run of an instrument with the controller interface `interface`: in the
/// instrument's own terms when it has them (`crate::instruments::OWN_LAWS`: the directional
/// gyro's correction law, an object with `torques(self, i)`), else an object with
/// `actuate(self, o)` over the interface ([`PyVectorLaw`]). An instrument without an interface
/// (`why`) refuses it with `ScenarioError`, so a law is never dropped. Returns the run's law and
/// where the law's exception is kept.
pub fn law_for(
    obj: &Bound<'_, PyAny>,
    monitor: Arc<Monitor>,
    (instrument, interface): (&str, Result<&'static ControllerInterface, &str>),
) -> PyResult<(Law, Arc<Mutex<Option<PyErr>>>)> {
    let iface = interface.map_err(|why| {
        crate::errors::to_py_err(gyro_rig::RigError::input(format!(
            "run(law=…): instrument = \"{instrument}\" cannot take a Python law: {why}"
        )))
    })?;
    if let Some(own) = crate::instruments::own_law(iface) {
        return (own.law)(obj, monitor);
    }
    let law = PyVectorLaw::new(obj, iface, monitor)?;
    let error = law.error.clone();
    Ok((vector_law(iface, move || Python::attach(|py| law.clone_ref(py))), error))
}

/// The controller interface of a scenario's instrument (`gyro_rig.interface`): its name and
/// its observations and actuations as (name, unit, description), in the order a law gets and
/// gives them; `ScenarioError` with the reason when it has none.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn interface(
    scenario: &crate::scenario::PyScenario,
) -> PyResult<(String, Vec<(String, String, String)>, Vec<(String, String, String)>)> {
    let it = gyro_rig::instruments::of(&scenario.resolved).map_err(crate::errors::to_py_err)?;
    let iface = it.controller().map_err(|why| {
        crate::errors::to_py_err(gyro_rig::RigError::input(format!(
            "instrument = \"{}\" has no controller interface: {why}",
            it.part().name
        )))
    })?;
    let rows = |s: &[gyro_rig::instrument::Signal]| {
        s.iter()
            .map(|s| (s.name.to_string(), s.unit.to_string(), s.description.to_string()))
            .collect()
    };
    Ok((iface.name.to_string(), rows(iface.observations), rows(iface.actuations)))
}
