//! The directional gyro's run behind its FMU (`crate::instrument::fmu_run`, docs/fmu.md), in
//! its own variables ([`super::fmu_ports`]): the gyro's pipeline stepped by the FMU itself.
//!
//! The run is set up through the rig's pipeline with `InputLaw` as the correction law — so
//! the torques the master sets meet the same digital layer (`correction.sample_hz`,
//! `correction.max_torque_n_m`) and sensor chain as a built-in law's. A communication step
//! takes whole rig steps ([`pipeline::step`]; the FMU's clock says how many), then takes the
//! coming control instant's sample ahead so that the outputs show the reading the law gets
//! next. Chosen over running the pipeline on a worker thread (as every other instrument's FMU
//! does): one thread, no hand-over per step, and a communication step that need not be a
//! multiple of the control period.
//!
//! FMU states (`canGetAndSetFMUstate`): the run's part of a state is the torques as they are
//! and every communication step taken so far with the inputs it was taken with. Setting a
//! state sets the run up afresh and replays those steps: the rig is deterministic (MuJoCo's
//! step, the sensor's noise from its seed), so the replayed run is the saved one bit for bit,
//! and every output after it is what it would have been. Chosen over a copy of the run's
//! memory (MuJoCo's data, the controller's, the sensor's and the observer's state, the kept
//! samples) because the replay needs nothing of the rig but its stepping interface; its cost
//! is the simulated time up to the state, at the rig's speed (a minute of a 300-Hz run, 18 000
//! steps, in 0.36 s on a loaded 2-core VM).

use super::fmu_ports::{INNER_TORQUE_VR, OUTER_TORQUE_VR, PORTS};
use crate::config::scenario::{MotionSource, Scenario};
use crate::instrument::fmu_run::{FmuRun, FmuStates, Log, MotionValues};
use crate::instruments::directional_gyro::physics::correction::{
    CorrectionLaw, LawInput, Torques, WithLaw,
};
use crate::instruments::directional_gyro::pipeline::{self, Rig, RunOptions, View};
use crate::motion::feed::{MotionFeed, MotionInputs};
use crate::motion::received::MotionSample;
use std::any::Any;
use std::sync::{Arc, Mutex};

/// The ship's motion the master set (`motion.source = "inputs"`), taken by the rig at each
/// communication step as the state at the step's end or start (`motion.inputs_at`).
struct InputMotion {
    values: Arc<Mutex<MotionValues>>,
    instance: String,
}

impl MotionFeed for InputMotion {
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String> {
        Ok(MotionSample { t_s, values: *self.values.lock().unwrap_or_else(|e| e.into_inner()) })
    }
    fn name(&self) -> String {
        format!("FMI 2.0 master (FMU instance \"{}\"): the motion_* input variables", self.instance)
    }
}

/// The torques the master set, read by the rig's digital layer at its control instants.
struct InputLaw {
    inputs: Arc<Mutex<Torques>>,
    instance: String,
}

impl CorrectionLaw for InputLaw {
    fn name(&self) -> &str {
        "fmu-input"
    }
    fn torques(&mut self, _: &LawInput) -> Torques {
        *self.inputs.lock().unwrap_or_else(|e| e.into_inner())
    }
    fn wants_state(&self) -> bool {
        true
    }
    fn provenance(&self) -> Option<String> {
        Some(format!("FMI 2.0 co-simulation master (FMU instance \"{}\")", self.instance))
    }
}

/// One communication step as taken: its rig steps, the torques and the motion inputs.
type Taken = (u64, Torques, MotionValues);

/// The gyro's run behind one FMU instance.
pub struct GyroFmuRun {
    /// Whether the scenario takes the deck's motion from the master.
    takes_motion: bool,
    /// The run (it owns its resolved inputs), from its set-up to its stop.
    rig: Option<Rig>,
    /// The torques the master set, which the law reads, and the motion inputs the feed reads.
    inputs: Arc<Mutex<Torques>>,
    motion: Arc<Mutex<MotionValues>>,
    view: View,
    timestep_s: f64,
    /// Drift (deg/h) and tilt amplitude (deg) once the run is complete.
    estimates: Option<(f64, f64)>,
    /// The run's communication steps so far (an FMU state is these, replayed).
    history: Vec<Taken>,
}

impl GyroFmuRun {
    /// The run of an FMU of scenario `s` (as packed), not yet set up.
    pub fn new(s: &Scenario) -> GyroFmuRun {
        GyroFmuRun {
            takes_motion: s.motion.source == MotionSource::Inputs,
            rig: None,
            inputs: Arc::new(Mutex::new(Torques::default())),
            motion: Arc::new(Mutex::new([0.0; crate::motion::received::N_INPUTS])),
            view: View::default(),
            timestep_s: 0.0,
            estimates: None,
            history: Vec::new(),
        }
    }

    fn torques(&self) -> Torques {
        *self.inputs.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn set_torques(&mut self, t: Torques) {
        *self.inputs.lock().unwrap_or_else(|e| e.into_inner()) = t;
    }
}

impl FmuRun for GyroFmuRun {
    fn set_up(&mut self, s: Scenario, motion: MotionValues, instance: &str) -> Result<(), String> {
        *self.motion.lock().unwrap_or_else(|e| e.into_inner()) = motion;
        let inputs = self.inputs.clone();
        let (values, name, instance) =
            (self.motion.clone(), instance.to_string(), instance.to_string());
        let mut opts = RunOptions::default()
            .with_law(move || InputLaw { inputs: inputs.clone(), instance: instance.clone() });
        if self.takes_motion {
            opts.motion = Some(MotionInputs {
                feed: Arc::new(move || {
                    Box::new(InputMotion { values: values.clone(), instance: name.clone() })
                        as Box<dyn MotionFeed>
                }),
                each_control_instant: false,
            });
        }
        let mut rig = pipeline::set_up(&s, &opts).map_err(|e| e.to_string())?;
        self.timestep_s = s.sim.timestep_s;
        pipeline::sample_ahead(&mut rig);
        self.view = pipeline::view(&rig);
        self.rig = Some(rig);
        self.history.clear();
        Ok(())
    }

    fn is_set_up(&self) -> bool {
        self.rig.is_some()
    }

    fn steps(&self) -> u64 {
        (self.view.t_s / self.timestep_s).round() as u64
    }

    fn t_s(&self) -> f64 {
        self.view.t_s
    }

    /// `k` rig steps with the inputs as they are, the coming sample taken ahead, the outputs
    /// and, at the run's end, the estimates.
    fn advance(&mut self, k: u64, motion: MotionValues, log: Log) -> Result<(), String> {
        let inputs = self.torques();
        *self.motion.lock().unwrap_or_else(|e| e.into_inner()) = motion;
        let done = self.steps();
        let Some(rig) = self.rig.as_mut() else { return Err("no run set up".into()) };
        // The ship's motion over this communication step, from the rig's steps (not the
        // master's rounded times).
        let dt = self.timestep_s;
        pipeline::motion_point(rig, done as f64 * dt, (done + k) as f64 * dt)
            .map_err(|why| format!("fmi2DoStep: the motion inputs: {why}"))?;
        self.history.push((k, inputs, motion));
        for _ in 0..k {
            match pipeline::step(rig) {
                Ok(false) => {}
                Ok(true) => break,
                Err(e) => return Err(e.to_string()),
            }
        }
        pipeline::sample_ahead(rig);
        self.view = pipeline::view(rig);
        if let Some(why) = pipeline::stop_reason(rig) {
            return Err(format!("the run ended early: {why}"));
        }
        if self.view.over && self.estimates.is_none() {
            let est = pipeline::estimate(rig);
            let sum = pipeline::summarise(rig, est.as_ref());
            self.estimates = Some((
                sum.drift_deg_per_h.unwrap_or(f64::NAN),
                sum.tilt_amplitude_deg.unwrap_or(f64::NAN),
            ));
            log(&format!("run complete: drift {:?} deg/h", sum.drift_deg_per_h));
        }
        Ok(())
    }

    fn real(&self, vr: u32) -> Option<f64> {
        let v = &self.view;
        let s = &v.state;
        let inputs = self.torques();
        let (yaw, pitch, roll) = (crate::motion::YAW, crate::motion::PITCH, crate::motion::ROLL);
        let p = s.vehicle_velocity_m_s;
        Some(match vr {
            0 => inputs.outer_n_m,
            1 => inputs.inner_n_m,
            2 => v.reading_rad,
            3 => v.raw_rad,
            4 => s.alpha_rad,
            5 => s.beta_rad,
            6 => v.h_n_m_s,
            7 => s.outer_rad,
            8 => s.inner_rad,
            9 => s.pendulum_rad,
            10 => s.spin_rate_rad_s,
            11 => v.deck_q[yaw],
            12 => v.deck_q[pitch],
            13 => v.deck_q[roll],
            14 => v.deck_qd[yaw],
            15 => v.deck_qd[pitch],
            16 => v.deck_qd[roll],
            17 => s.vehicle_position_m[0],
            18 => s.vehicle_position_m[1],
            19 => s.vehicle_position_m[2],
            20 => (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt(),
            21 => self.estimates.map_or(0.0, |e| e.0),
            22 => self.estimates.map_or(0.0, |e| e.1),
            _ => return None,
        })
    }

    fn is_output(&self, vr: u32) -> bool {
        (2..=22).contains(&vr)
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Option<Result<(), String>> {
        if vr != OUTER_TORQUE_VR && vr != INNER_TORQUE_VR {
            return None;
        }
        if !v.is_finite() {
            return Some(Err(format!(
                "fmi2SetReal: torque {v} N.m (value reference {vr}) is not finite"
            )));
        }
        let mut t = self.inputs.lock().unwrap_or_else(|e| e.into_inner());
        if vr == OUTER_TORQUE_VR {
            t.outer_n_m = v
        } else {
            t.inner_n_m = v
        }
        Some(Ok(()))
    }

    fn boolean(&self, vr: u32) -> Option<bool> {
        let run_complete = PORTS.iter().find(|p| p.boolean).map(|p| p.vr);
        (Some(vr) == run_complete).then_some(self.estimates.is_some())
    }

    fn over(&self) -> bool {
        self.view.over
    }

    fn stop(&mut self) {
        self.rig = None;
        self.estimates = None;
        self.view = View::default();
        self.history.clear();
    }

    fn clear_inputs(&mut self) {
        self.set_torques(Torques::default());
    }

    fn states(&mut self) -> Result<&mut dyn FmuStates, &'static str> {
        Ok(self)
    }
}

/// The run's part of a saved state.
struct Saved {
    inputs: Torques,
    history: Vec<Taken>,
}

impl FmuStates for GyroFmuRun {
    fn save(&self) -> Box<dyn Any> {
        Box::new(Saved { inputs: self.torques(), history: self.history.clone() })
    }

    fn restore(&mut self, saved: &dyn Any, log: Log) -> Result<(), String> {
        let Some(s) = saved.downcast_ref::<Saved>() else {
            return Err("fmi2SetFMUstate: the state is not one of this FMU's".into());
        };
        if self.is_set_up() {
            for &(k, inputs, motion) in &s.history {
                self.set_torques(inputs);
                self.advance(k, motion, log)?;
            }
        }
        self.set_torques(s.inputs);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Before its set-up, the gyro's run holds the torques the master sets (a non-finite one
    /// refused with its value reference), reads `run_complete` as false, steps nowhere, and a
    /// state of a run that was not set up restores the torques alone.
    #[test]
    fn the_gyros_run_before_its_set_up() {
        let s = Scenario::from_toml("", "test", &[]).unwrap();
        let mut run = GyroFmuRun::new(&s);
        assert_eq!(run.set_real(INNER_TORQUE_VR, 0.5), Some(Ok(())));
        assert_eq!((run.real(OUTER_TORQUE_VR), run.real(INNER_TORQUE_VR)), (Some(0.0), Some(0.5)));
        let refused = run.set_real(OUTER_TORQUE_VR, f64::INFINITY).unwrap().unwrap_err();
        assert_eq!(refused, "fmi2SetReal: torque inf N.m (value reference 0) is not finite");
        assert_eq!(run.set_real(2, 1.0), None, "sensor_rad is an output");
        let outputs: Vec<u32> =
            PORTS.iter().filter(|p| !p.input && !p.boolean).map(|p| p.vr).collect();
        assert!(outputs.iter().all(|&vr| run.is_output(vr) && run.real(vr).is_some()));
        assert!(!run.is_output(OUTER_TORQUE_VR));
        let complete = PORTS.iter().find(|p| p.boolean).unwrap().vr;
        assert_eq!((run.boolean(complete), run.boolean(complete + 1)), (Some(false), None));
        assert_eq!(run.real(complete + 1), None);
        assert!(!run.is_set_up() && !run.over() && run.steps() == 0);
        assert_eq!(
            run.advance(1, [0.0; crate::motion::received::N_INPUTS], &|_| panic!("nothing to log")),
            Err("no run set up".into())
        );
        let states = run.states().unwrap();
        let saved = states.save();
        states.restore(&(), &|_| {}).unwrap_err();
        run.clear_inputs();
        assert_eq!(run.real(INNER_TORQUE_VR), Some(0.0));
        run.states().unwrap().restore(&*saved, &|_| panic!("nothing to replay")).unwrap();
        assert_eq!(run.real(INNER_TORQUE_VR), Some(0.5));
    }
}
