//! The directional gyro over `rig serve` (docs/lockstep.md): its hello with H and the gains,
//! its correction law as the lock-step exchange ([`SharedLaw`]: the observation frame out, the
//! client's torques back, through the shared `crate::transport::lockstep`), and its run with
//! that law — and, when the deck moves as the client says, the motion feed on the same link.
//! The run goes through the same pipeline as `rig run`: the digital layer
//! (`correction.sample_hz` is the control period, `correction.max_torque_n_m` clamps the
//! client's torques, the sensor's bias, noise and resolution come before the reading is sent),
//! the recording, the plots, the estimates and the summary, whose provenance names the client.

use super::wire::{self, GyroFrame, Hello, Observation};
use crate::base::error::RigError;
use crate::config::scenario::{MotionSource, Scenario};
use crate::instrument::{RunOptions, RunSummary};
use crate::instruments::directional_gyro::physics::correction::{
    self, CorrectionLaw, LawInput, Torques,
};
use crate::instruments::directional_gyro::physics::plant::Plant;
use crate::instruments::directional_gyro::pipeline;
use crate::motion::feed::{MotionFeed, MotionInputs};
use crate::transport::lockstep::{Greeting, LinkFeed, LockStepLaw, Pacing, Sending};
use std::sync::{Arc, Mutex};

/// The hello for a scenario: timing, gains, torque limit and the resolved scenario.
pub fn hello(s: &Scenario, h_n_m_s: f64) -> Hello {
    let (eps, kih) = s.correction.specific_gains();
    Hello {
        timestep_s: s.sim.timestep_s,
        control_period_s: s.correction.sample_hz.map_or(s.sim.timestep_s, |hz| 1.0 / hz),
        duration_s: s.sim.duration_s,
        h_n_m_s,
        epsilon_per_s: eps,
        integral_gain_per_s2: kih,
        max_torque_n_m: s.correction.max_torque_n_m.unwrap_or(f64::NAN),
        scenario_json: serde_json::to_string(s).expect("a scenario serialises"),
    }
}

/// The greeting of a served run of `s` paced as `pacing` says: bad input for a deck moved by the
/// client under real-time pacing.
pub fn greeting(s: &Scenario, pacing: Pacing) -> Result<Greeting, RigError> {
    if let Some(why) = pacing.refuses_client_motion(s.motion.source == MotionSource::Inputs) {
        return Err(RigError::input(why));
    }
    // H for the hello: the configured plant's (the run builds its own from the same scenario).
    let h = Plant::new(&s.resolve().plant)?.gyro.h_n_m_s;
    let hello = hello(s, h);
    Ok(Greeting {
        timestep_s: hello.timestep_s,
        control_period_s: hello.control_period_s,
        duration_s: hello.duration_s,
        frame: wire::encode(&GyroFrame::Hello(hello)),
    })
}

/// The observation frame's fields of a law's input at sample `sample` of a run stepped every
/// `timestep_s`.
fn observation(i: &LawInput, sample: u64, timestep_s: f64) -> Observation {
    Observation {
        step: (i.t_s / timestep_s).round() as u64,
        sample,
        t_s: i.t_s,
        dt_s: i.dt_s,
        reading_rad: i.reading_rad,
        raw_rad: i.raw_rad,
        h_n_m_s: i.h_n_m_s,
        state: i.state.copied().unwrap_or_default(),
        deck_q: i.deck.q,
        deck_qd: i.deck.qd,
        deck_qdd: i.deck.qdd,
    }
}

/// One lock-step connection as both the run's correction law and its motion feed
/// ([`LinkFeed`]): the two take turns on the link within each control instant (the motion
/// first, then the observation and the torques).
pub struct SharedLaw {
    law: Arc<Mutex<LockStepLaw>>,
    name: String,
    timestep_s: f64,
}

impl SharedLaw {
    /// The law over `law`, a run stepped every `timestep_s`.
    pub fn new(law: Arc<Mutex<LockStepLaw>>, timestep_s: f64) -> SharedLaw {
        let name = law.lock().unwrap_or_else(|e| e.into_inner()).name().to_string();
        SharedLaw { law, name, timestep_s }
    }

    fn with<R>(&self, f: impl FnOnce(&mut LockStepLaw) -> R) -> R {
        f(&mut self.law.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

impl CorrectionLaw for SharedLaw {
    fn name(&self) -> &str {
        &self.name
    }
    fn wants_state(&self) -> bool {
        true
    }
    fn torques(&mut self, input: &LawInput) -> Torques {
        let timestep_s = self.timestep_s;
        self.with(|l| {
            let mut write = |sample: u64, out: &mut Vec<u8>| {
                wire::encode_observation_into(&observation(input, sample, timestep_s), out)
            };
            l.instant(input.t_s, Sending::Own(&mut write));
            let held = l.held();
            Torques { outer_n_m: held[0], inner_n_m: held[1] }
        })
    }
    fn stop_request(&self) -> Option<String> {
        self.with(|l| l.failure_text())
    }
    fn provenance(&self) -> Option<String> {
        self.with(|l| Some(l.provenance_text()))
    }
    fn report(&self) -> Option<serde_json::Value> {
        self.with(|l| Some(l.report_json()))
    }
}

/// The run of `s` with `law` as the correction law (and, when the deck moves as the client says,
/// the motion feed), through the gyro's pipeline.
pub fn serve(s: &Scenario, law: LockStepLaw, opts: &RunOptions) -> Result<RunSummary, RigError> {
    let inputs = s.motion.source == MotionSource::Inputs;
    // One connection, one run: the law (and, when the deck moves as the client says, the
    // motion feed on the same link) is handed over once.
    let shared = Arc::new(Mutex::new(law));
    let slot = Mutex::new(Some(SharedLaw::new(shared.clone(), s.sim.timestep_s)));
    let feed_slot = Mutex::new(Some(LinkFeed(shared)));
    let opts = RunOptions {
        law: Some(correction::law(move || {
            slot.lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .expect("a served connection runs once")
        })),
        motion: inputs.then(|| MotionInputs {
            feed: Arc::new(move || {
                Box::new(
                    feed_slot
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .take()
                        .expect("a served connection runs once"),
                ) as Box<dyn MotionFeed>
            }),
            each_control_instant: true,
        }),
        ..opts.clone()
    };
    let run = pipeline::run(s, &opts)?;
    Ok(RunSummary::new(run.summary))
}
