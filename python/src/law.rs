//! Laws written in Python, run through the same pipeline as the built-in laws (for the
//! directional gyro: the digital layer, sensor imperfections, recording, estimates, summary).
//! The law follows the instrument's controller interface (`Instrument::controller`): for the
//! directional gyro's correction torques any object with `torques(self, i) -> (outer_n_m,
//! inner_n_m)`, run as a `CorrectionLaw`; for any other interface (the electric gyro-compass's
//! torquers, the vertical gyro's erection) an object with `actuate(self, o)`, `o` the
//! observations by name, returning the actuations in the interface's order ([`PyVectorLaw`]);
//! [`interface`] lists a scenario's signals.
//!
//! `i` is a [`LawInput`] with the Rust `LawInput`'s fields under the same names. Optional
//! methods, called when the class defines them: `align_velocity(self, north_speed_m_s)`,
//! `integral_rad_s(self)` and `velocity_estimate_m_s(self)` (each returning a float or None);
//! the law's `name` attribute (default: the class name) is the summary's `mode`.
//!
//! An exception in the law stops the run at its next observation: the rig keeps what ran (as
//! on Ctrl-C) and the exception, with its traceback, is handed back to the caller.

use gyro_rig::base::monitor::Monitor;
use gyro_rig::instrument::{ControllerInterface, Law, VectorLaw, vector_law};
use gyro_rig::instruments::directional_gyro::physics::correction::{
    self, CorrectionLaw, LawInput as RustInput, Torques,
};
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

/// What a law sees at one control instant (`gyro_rig::instruments::directional_gyro::physics::correction::LawInput`), under
/// the Rust fields' names.
#[pyclass(module = "gyro_rig", frozen, name = "LawInput")]
#[derive(Debug, Clone)]
pub struct LawInput {
    t_s: f64,
    dt_s: f64,
    reading_rad: f64,
    raw_rad: f64,
    deck: DeckState,
    h_n_m_s: f64,
}

#[pymethods]
impl LawInput {
    /// Time of the sample (s).
    #[getter]
    fn t_s(&self) -> f64 {
        self.t_s
    }
    /// Time since the previous call (s): the timestep, or the sample period of a sampled
    /// controller (`correction.sample_hz`; the first call gets the same value).
    #[getter]
    fn dt_s(&self) -> f64 {
        self.dt_s
    }
    /// The configured sensor's reading after its bias, noise and resolution (rad): the tilt s
    /// of H above the apparent horizontal.
    #[getter]
    fn reading_rad(&self) -> f64 {
        self.reading_rad
    }
    /// The same sensor's raw reading (rad), before bias, noise and resolution.
    #[getter]
    fn raw_rad(&self) -> f64 {
        self.raw_rad
    }
    /// The deck's joint state at the middle of the coming step (a `DeckState`).
    #[getter]
    fn deck(&self) -> DeckState {
        self.deck
    }
    /// H = J·Ω of the instrument (N·m·s), for laws written per unit H.
    #[getter]
    fn h_n_m_s(&self) -> f64 {
        self.h_n_m_s
    }
    fn __repr__(&self) -> String {
        format!(
            "LawInput(t_s={}, dt_s={}, reading_rad={}, raw_rad={}, h_n_m_s={})",
            self.t_s, self.dt_s, self.reading_rad, self.raw_rad, self.h_n_m_s
        )
    }
}

/// A Python object as a `CorrectionLaw`.
pub struct PyLaw {
    torques: Py<PyAny>,
    obj: Py<PyAny>,
    name: String,
    align: bool,
    integral: bool,
    velocity: bool,
    /// The exception that stopped the run, for the caller.
    pub error: Arc<Mutex<Option<PyErr>>>,
    monitor: Arc<Monitor>,
}

impl PyLaw {
    pub fn new(obj: &Bound<'_, PyAny>, monitor: Arc<Monitor>) -> PyResult<PyLaw> {
        let torques = obj.getattr("torques").map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "a correction law needs a method torques(self, i) -> (outer_n_m, inner_n_m)",
            )
        })?;
        let name = match obj.getattr("name") {
            Ok(n) => n.extract::<String>()?,
            Err(_) => obj.get_type().name()?.to_string(),
        };
        Ok(PyLaw {
            torques: torques.unbind(),
            name,
            align: obj.hasattr("align_velocity")?,
            integral: obj.hasattr("integral_rad_s")?,
            velocity: obj.hasattr("velocity_estimate_m_s")?,
            obj: obj.clone().unbind(),
            error: Arc::new(Mutex::new(None)),
            monitor,
        })
    }

    /// Another handle on the same Python object, error slot and monitor (what a run's law
    /// factory hands out).
    pub fn clone_ref(&self, py: Python<'_>) -> PyLaw {
        PyLaw {
            torques: self.torques.clone_ref(py),
            obj: self.obj.clone_ref(py),
            name: self.name.clone(),
            align: self.align,
            integral: self.integral,
            velocity: self.velocity,
            error: self.error.clone(),
            monitor: self.monitor.clone(),
        }
    }

    fn failed(&self) -> bool {
        self.error.lock().map(|e| e.is_some()).unwrap_or(true)
    }

    /// Keeps the first exception and asks the run to stop.
    fn fail(&self, py: Python<'_>, e: PyErr) {
        let what = format!(
            "the correction law {} raised {}",
            self.name,
            e.value(py).repr().map(|r| r.to_string()).unwrap_or_default()
        );
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(e);
        }
        self.monitor.stop(&what);
    }

    /// Calls an optional method returning a float or None; an exception stops the run.
    fn optional_f64(&self, method: &str) -> Option<f64> {
        if self.failed() {
            return None;
        }
        Python::attach(|py| {
            match self.obj.call_method0(py, method).and_then(|r| r.extract::<Option<f64>>(py)) {
                Ok(v) => v,
                Err(e) => {
                    self.fail(py, e);
                    None
                }
            }
        })
    }
}

impl CorrectionLaw for PyLaw {
    fn name(&self) -> &str {
        &self.name
    }

    fn torques(&mut self, i: &RustInput) -> Torques {
        if self.failed() {
            return Torques::default();
        }
        Python::attach(|py| {
            let call = || -> PyResult<Torques> {
                let input = LawInput {
                    t_s: i.t_s,
                    dt_s: i.dt_s,
                    reading_rad: i.reading_rad,
                    raw_rad: i.raw_rad,
                    deck: deck_of(i.deck),
                    h_n_m_s: i.h_n_m_s,
                };
                let r = self.torques.call1(py, (input,))?;
                let (outer_n_m, inner_n_m): (f64, f64) = r.extract(py).map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "{}.torques must return (outer_n_m, inner_n_m), two floats; it returned {}",
                        self.name,
                        r.bind(py).repr().map(|s| s.to_string()).unwrap_or_default()
                    ))
                })?;
                Ok(Torques { outer_n_m, inner_n_m })
            };
            call().unwrap_or_else(|e| {
                self.fail(py, e);
                Torques::default()
            })
        })
    }

    fn align_velocity(&mut self, north_speed_m_s: f64) {
        if self.align && !self.failed() {
            Python::attach(|py| {
                if let Err(e) = self.obj.call_method1(py, "align_velocity", (north_speed_m_s,)) {
                    self.fail(py, e);
                }
            });
        }
    }

    fn integral_rad_s(&self) -> Option<f64> {
        if self.integral { self.optional_f64("integral_rad_s") } else { None }
    }

    fn velocity_estimate_m_s(&self) -> Option<f64> {
        if self.velocity { self.optional_f64("velocity_estimate_m_s") } else { None }
    }
}

fn deck_of(d: &RustDeck) -> DeckState {
    DeckState { q: d.q, qd: d.qd, qdd: d.qdd }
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
                let what = format!(
                    "the law {} raised {}",
                    self.name,
                    e.value(py).repr().map(|r| r.to_string()).unwrap_or_default()
                );
                if let Ok(mut slot) = self.error.lock()
                    && slot.is_none()
                {
                    *slot = Some(e);
                }
                self.monitor.stop(&what);
            }
        })
    }
}

/// A Python law for a run of an instrument with the controller interface `interface`: for the
/// directional gyro's correction torques (`correction::INTERFACE`) an object with
/// `torques(self, i)` ([`PyLaw`]); for any other interface an object with `actuate(self, o)`
/// ([`PyVectorLaw`]). An instrument without an interface (`why`) refuses it with
/// `ScenarioError`, so a law is never dropped. Returns the run's law and where the law's
/// exception is kept.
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
    if iface.name == correction::INTERFACE.name {
        let law = PyLaw::new(obj, monitor)?;
        let error = law.error.clone();
        return Ok((correction::law(move || Python::attach(|py| law.clone_ref(py))), error));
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
