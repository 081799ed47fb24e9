//! FMU states (`canGetAndSetFMUstate`): `fmi2GetFMUstate`, `fmi2SetFMUstate`,
//! `fmi2FreeFMUstate` (docs/fmu.md#fmu-state).
//!
//! A state is what determines the run: the parameters and stop time it was set up with, its
//! phase, the motion inputs as they are and as they were at its set-up, and the run's own part
//! (`FmuStates`: its inputs, and how it is brought back to the state). Setting a state sets the
//! run up afresh with those parameters and hands it its part. A run without states (its
//! `FmuRun::states` says why) refuses both calls with its reason.

use crate::{ERROR, Instance, OK, Phase, Status, guard, inst};
use gyro_rig::instrument::fmu_run::MotionValues;
use gyro_rig::transport::fmi::Value;
use std::any::Any;
use std::ffi::c_void;

/// One saved state.
struct Saved {
    values: Vec<Value>,
    stop_time_s: Option<f64>,
    phase: Phase,
    /// Whether the run was set up, and its own part.
    started: bool,
    run: Box<dyn Any>,
    /// The motion inputs as they are, and as they were when the run was set up.
    motion: MotionValues,
    motion_at_start: MotionValues,
}

impl Instance {
    fn save(&mut self) -> Result<Saved, &'static str> {
        let started = self.set_up();
        let run = self.run.states()?.save();
        Ok(Saved {
            values: self.values.clone(),
            stop_time_s: self.stop_time_s,
            phase: self.phase,
            started,
            run,
            motion: self.motion,
            motion_at_start: self.motion_at_start,
        })
    }

    fn restore(&mut self, s: &Saved) -> Status {
        self.run.stop();
        self.values = s.values.clone();
        self.stop_time_s = s.stop_time_s;
        if s.started {
            self.motion = s.motion_at_start;
            if let Err(e) = self.start() {
                return self.error(&format!("fmi2SetFMUstate: setting the run up again: {e}"));
            }
        }
        let logging = &self.logging;
        let restored = match self.run.states() {
            Ok(states) => states.restore(&*s.run, &|m| logging.info(m)),
            Err(why) => return self.error(why),
        };
        if let Err(why) = restored {
            self.error(&why);
            return self.error("fmi2SetFMUstate: replaying the run to the state failed");
        }
        self.motion = s.motion;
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
    guard(|| {
        let saved = match i.save() {
            Ok(s) => Box::new(s),
            Err(why) => return i.error(why),
        };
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
    if let Err(why) = i.run.states() {
        return i.error(why);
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
