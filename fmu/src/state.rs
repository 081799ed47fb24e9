//! FMU states (`canGetAndSetFMUstate`): `fmi2GetFMUstate`, `fmi2SetFMUstate`,
//! `fmi2FreeFMUstate` (docs/fmu.md#fmu-state).
//!
//! A state is what determines the run: the parameters and stop time it was set up with, its
//! phase, the inputs as they are, and every communication step taken so far with the inputs it
//! was taken with. Setting a state sets the run up afresh and replays those steps: the rig is
//! deterministic (MuJoCo's step, the sensor's noise from its seed), so the replayed run is the
//! saved one bit for bit, and every output after it is what it would have been. Chosen over a
//! copy of the run's memory (MuJoCo's data, the controller's, the sensor's and the observer's
//! state, the kept samples) because the replay needs nothing of the rig but its stepping
//! interface; its cost is the simulated time up to the state, at the rig's speed (a minute of a
//! 300-Hz run, 18 000 steps, in 0.36 s on a loaded 2-core VM).

use crate::{ERROR, Instance, OK, Phase, Status, guard, inst};
use gyro_rig::instruments::directional_gyro::physics::correction::Torques;
use gyro_rig::motion::received::N_INPUTS;
use gyro_rig::transport::fmi::Value;
use std::ffi::c_void;

/// Why an FMU of another instrument than the directional gyro has no states (its model
/// description says canGetAndSetFMUstate="false").
const NO_STATES: &str = "FMU states are the directional gyro's only: this instrument's run \
     owns its loop on a worker thread, and a state would need that run replayed to a point \
     (canGetAndSetFMUstate=\"false\")";

/// One saved state.
struct Saved {
    values: Vec<Value>,
    stop_time_s: Option<f64>,
    phase: Phase,
    inputs: Torques,
    /// Whether the run was set up, and its communication steps.
    started: bool,
    history: Vec<(u64, Torques, [f64; N_INPUTS])>,
    /// The motion inputs as they are, and as they were when the run was set up.
    motion: [f64; N_INPUTS],
    motion_at_start: [f64; N_INPUTS],
}

impl Instance {
    fn save(&self) -> Saved {
        Saved {
            values: self.values.clone(),
            stop_time_s: self.stop_time_s,
            phase: self.phase,
            inputs: *self.inputs.lock().unwrap_or_else(|e| e.into_inner()),
            started: self.rig.is_some(),
            history: self.history.clone(),
            motion: *self.motion.lock().unwrap_or_else(|e| e.into_inner()),
            motion_at_start: self.motion_at_start,
        }
    }

    fn restore(&mut self, s: &Saved) -> Status {
        self.stop();
        self.values = s.values.clone();
        self.stop_time_s = s.stop_time_s;
        if s.started {
            *self.motion.lock().unwrap_or_else(|e| e.into_inner()) = s.motion_at_start;
            if let Err(e) = self.start() {
                return self.error(&format!("fmi2SetFMUstate: setting the run up again: {e}"));
            }
            for &(k, inputs, motion) in &s.history {
                *self.inputs.lock().unwrap_or_else(|e| e.into_inner()) = inputs;
                *self.motion.lock().unwrap_or_else(|e| e.into_inner()) = motion;
                if self.advance(k) != OK {
                    return self.error("fmi2SetFMUstate: replaying the run to the state failed");
                }
            }
        }
        *self.inputs.lock().unwrap_or_else(|e| e.into_inner()) = s.inputs;
        *self.motion.lock().unwrap_or_else(|e| e.into_inner()) = s.motion;
        self.phase = s.phase;
        OK
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    if state.is_null() {
        return i.error("fmi2GetFMUstate: no place for the state (FMUstate is NULL)");
    }
    if i.vector.is_some() {
        return i.error(NO_STATES);
    }
    guard(|| {
        let saved = Box::new(i.save());
        // SAFETY: `state` points at the master's FMUstate variable: a state of ours, or NULL.
        unsafe {
            let old = *state as *mut Saved;
            if old.is_null() {
                *state = Box::into_raw(saved) as *mut c_void;
            } else {
                // FMI 2.0: a state given back is updated in place.
                *old = *saved;
            }
        }
        OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    // SAFETY: a state fmi2GetFMUstate made and fmi2FreeFMUstate has not freed, or NULL.
    if i.vector.is_some() {
        return i.error(NO_STATES);
    }
    let Some(saved) = (unsafe { (state as *const Saved).as_ref() }) else {
        return i.error("fmi2SetFMUstate: the state is NULL");
    };
    guard(|| i.restore(saved))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    if unsafe { inst(c) }.is_none() {
        return ERROR;
    }
    if !state.is_null() {
        // SAFETY: made by Box::into_raw in fmi2GetFMUstate, freed once (then NULL).
        unsafe {
            let p = *state as *mut Saved;
            if !p.is_null() {
                drop(Box::from_raw(p));
            }
            *state = std::ptr::null_mut();
        }
    }
    OK
}
