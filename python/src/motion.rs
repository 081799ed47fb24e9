//! The deck's motion from a Python callable (`gyro_rig.run(scenario, motion=…)`, a scenario with
//! `motion.source = "inputs"`): `motion(t)` returns the ship's state at the time `t` the rig asks
//! for (the step's end, or with `motion.inputs_at = "start"` its start, at each control
//! instant), as a dict of the motion inputs by name (`pitch_rad`, `pitch_rate_rad_s`, …; a key
//! left out is 0) or a sequence of all twelve in their order
//! (`gyro_rig::motion::received::INPUT_NAMES`). It feeds the deck as the FMU's inputs and the
//! lock-step link's motion frames do.
//!
//! An exception in the callable, or a value it returns that is not such a state, stops the run
//! at that control instant (the rig keeps what ran) and is handed back to the caller.

use gyro_rig::motion::feed::{MotionFeed, MotionInputs};
use gyro_rig::motion::received::{INPUT_NAMES, MotionSample, N_INPUTS};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex};

/// A Python callable as a [`MotionFeed`].
struct PyMotion {
    obj: Py<PyAny>,
    name: String,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl PyMotion {
    /// The state `r` returned for `t_s`, or why it is none.
    fn state(&self, py: Python<'_>, t_s: f64, r: &Bound<'_, PyAny>) -> PyResult<[f64; N_INPUTS]> {
        let mut values = [0.0; N_INPUTS];
        if let Ok(d) = r.cast::<PyDict>() {
            for (k, v) in d.iter() {
                let key: String = k.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{}({t_s}): a key {k} that is not a string",
                        self.name
                    ))
                })?;
                let Some(i) = INPUT_NAMES.iter().position(|n| *n == key) else {
                    return Err(PyValueError::new_err(format!(
                        "{}({t_s}) returned the key {key:?}: not a motion input (they are {})",
                        self.name,
                        INPUT_NAMES.join(", ")
                    )));
                };
                values[i] = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{}({t_s})[{key:?}] = {v} is not a float",
                        self.name
                    ))
                })?;
            }
            return Ok(values);
        }
        let seq: Vec<f64> = r.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}({t_s}) must return a dict of the motion inputs by name or a sequence of all {N_INPUTS} floats; it returned {}",
                self.name,
                r.repr().map(|s| s.to_string()).unwrap_or_default()
            ))
        })?;
        let _ = py;
        seq.try_into().map_err(|s: Vec<f64>| {
            PyValueError::new_err(format!(
                "{}({t_s}) returned {} floats; the motion inputs are {N_INPUTS}: {}",
                self.name,
                s.len(),
                INPUT_NAMES.join(", ")
            ))
        })
    }
}

impl MotionFeed for PyMotion {
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String> {
        Python::attach(|py| {
            let r = self.obj.call1(py, (t_s,)).and_then(|r| self.state(py, t_s, r.bind(py)));
            match r {
                Ok(values) => Ok(MotionSample { t_s, values }),
                Err(e) => {
                    let who = format!("the motion callable {}", self.name);
                    Err(crate::errors::keep_first(
                        py,
                        &self.error,
                        &who,
                        &format!(" at t = {t_s} s"),
                        e,
                    ))
                }
            }
        })
    }

    fn name(&self) -> String {
        format!("Python callable {}", self.name)
    }
}

/// The run's motion from the callable `obj`, and where its exception is kept.
pub fn motion_for(obj: &Bound<'_, PyAny>) -> PyResult<(MotionInputs, Arc<Mutex<Option<PyErr>>>)> {
    if !obj.is_callable() {
        return Err(PyTypeError::new_err(
            "run(motion=…) takes a callable motion(t) returning the ship's state at t",
        ));
    }
    let name = match obj.getattr("__qualname__") {
        Ok(n) => n.extract::<String>()?,
        Err(_) => obj.get_type().name()?.to_string(),
    };
    let error = Arc::new(Mutex::new(None));
    let (slot, obj) = (error.clone(), obj.clone().unbind());
    let feed = Arc::new(move || {
        Python::attach(|py| {
            Box::new(PyMotion { obj: obj.clone_ref(py), name: name.clone(), error: slot.clone() })
                as Box<dyn MotionFeed>
        })
    });
    Ok((MotionInputs { feed, each_control_instant: true }, error))
}
