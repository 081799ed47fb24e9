//! The directional gyro's correction law written in Python: any object with `torques(self, i)
//! -> (outer_n_m, inner_n_m)`, run as the gyro's `CorrectionLaw` through its pipeline (its
//! digital layer, sensor imperfections, recording, estimates, summary).
//!
//! `i` is a [`LawInput`] with the Rust `LawInput`'s fields under the same names. Optional
//! methods, called when the class defines them: `align_velocity(self, north_speed_m_s)`,
//! `integral_rad_s(self)` and `velocity_estimate_m_s(self)` (each returning a float or None);
//! the law's `name` attribute (default: the class name) is the summary's `mode`.

use crate::instruments::OwnLaw;
use crate::law::DeckState;
use gyro_rig::base::monitor::Monitor;
use gyro_rig::instrument::Law;
use gyro_rig::instruments::directional_gyro::physics::correction::{
    self, CorrectionLaw, LawInput as RustInput, Torques,
};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// The gyro's correction law in its own terms, for a run of its interface.
pub static OWN_LAW: OwnLaw = OwnLaw { interface: &correction::INTERFACE, law, register };

/// A Python object with `torques(self, i)` as the run's correction law, and where its exception
/// is kept.
fn law(
    obj: &Bound<'_, PyAny>,
    monitor: Arc<Monitor>,
) -> PyResult<(Law, Arc<Mutex<Option<PyErr>>>)> {
    let law = PyLaw::new(obj, monitor)?;
    let error = law.error.clone();
    Ok((correction::law(move || Python::attach(|py| law.clone_ref(py))), error))
}

/// The Python classes of the gyro's law (`LawInput`).
fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<LawInput>()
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
        let who = format!("the correction law {}", self.name);
        self.monitor.stop(&crate::errors::keep_first(py, &self.error, &who, "", e));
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
                    deck: DeckState::of(i.deck),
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
