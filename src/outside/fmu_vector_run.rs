//! The run behind the FMU of an instrument whose law from outside is a vector law over its
//! controller interface (an instrument without a dialect of its own, `Instrument::dialect`;
//! docs/fmu.md#any-instruments-interface), and which run an FMU of an instrument gets
//! ([`fmu_run`]). Its variables are [`super::fmi_vector`]'s.
//!
//! The instrument's own run (`crate::instruments::run`, the same pipeline as `rig run`) goes
//! on a worker thread, meeting `fmi2DoStep` at each communication point: that pipeline owns
//! its loop, so the FMU hands it a law (`ChannelLaw`) or a motion feed (`ChannelFeed`)
//! that, at the first control instant of each communication step, sends the FMU what the
//! master reads (the observations) and waits for what the master set (the actuations held
//! over the step, or the ship's motion at the step's end or start) and how far the step goes.
//! Between communication points it holds them. A rendezvous, not a queue: the run is never
//! ahead of the master, so each output is the run's at the communication point. When the run
//! ends, the worker sends the summary's fields. Dropping the worker (reset, free) ends the
//! exchange: the law or feed asks the run to stop, and the thread is joined.

use crate::config::scenario::{InputsAt, Scenario};
use crate::instrument::controller::{ControllerInterface, VectorLaw, vector_law};
use crate::instrument::fmu_run::{FmuRun, FmuStates, Log, MotionValues};
use crate::instrument::summary::field;
use crate::instrument::{Instrument, RunOptions};
use crate::motion::feed::{MotionFeed, MotionInputs};
use crate::motion::received::{MotionSample, N_INPUTS};
use crate::outside::fmi_vector::{self, Port, Takes, port};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// The run behind an FMU of scenario `s` (as packed) of the instrument `it`: its dialect's own
/// when it has one, else the vector run over its controller interface; why there is none (the
/// instrument takes no law from outside).
pub fn fmu_run(it: &dyn Instrument, s: &Scenario) -> Result<Box<dyn FmuRun>, String> {
    let iface = it.controller().map_err(|why| {
        format!("instrument = \"{}\" takes no law from outside: {why}", it.part().name)
    })?;
    Ok(match it.dialect() {
        Some(d) => d.fmu_run(s),
        None => Box::new(VectorRun::new(iface, it.part().fields, fmi_vector::takes(s))),
    })
}

/// Why the FMU of an instrument whose law runs over its controller interface has no states
/// (its model description says canGetAndSetFMUstate="false").
const NO_STATES: &str = "this instrument's FMU keeps no FMU states: its run owns its loop on \
     a worker thread, and a state would need that run replayed to a point \
     (canGetAndSetFMUstate=\"false\")";

/// What the master set for a communication step: the rig steps it goes to (from the start),
/// the actuations and the ship's motion.
struct Step {
    until: u64,
    actuations: Vec<f64>,
    motion: [f64; N_INPUTS],
}

/// What the run sends the FMU.
enum Report {
    /// At the first control instant of a communication step (`steps` taken): the observations.
    At { steps: u64, observations: Vec<f64> },
    /// The run is over: the summary fields (NaN where none), steps taken, and why it ended
    /// early if it did; or why it could not run.
    Done(Result<Finished, String>),
}

/// A finished run's numbers.
struct Finished {
    fields: Vec<f64>,
    steps: u64,
    early: Option<String>,
}

/// The run's side of the rendezvous: the steps granted so far.
struct Meeting {
    to_fmu: Sender<Report>,
    from_fmu: Receiver<Step>,
    granted: u64,
}

impl Meeting {
    /// At rig step `k` with `observations`: the master's next step when `k` is a communication
    /// point (the granted steps are taken), else `None`; `Err` when the FMU went away.
    fn at(&mut self, k: u64, observations: &[f64]) -> Result<Option<Step>, String> {
        if k < self.granted {
            return Ok(None);
        }
        let gone = || "the FMU instance was reset or freed".to_string();
        let report = Report::At { steps: k, observations: observations.to_vec() };
        self.to_fmu.send(report).map_err(|_| gone())?;
        let step = self.from_fmu.recv().map_err(|_| gone())?;
        self.granted = step.until;
        Ok(Some(step))
    }
}

/// The master's actuations as the instrument's law, which its instrument calls once per step
/// (at the step's start or its middle: the calls are counted, not timed).
struct ChannelLaw {
    meeting: Meeting,
    /// Calls so far: the rig step of the coming one.
    calls: u64,
    instance: String,
    stop: Option<String>,
}

impl VectorLaw for ChannelLaw {
    fn name(&self) -> &str {
        "fmu-input"
    }
    fn actuate(&mut self, _: f64, observations: &[f64], actuations: &mut [f64]) {
        let k = self.calls;
        self.calls += 1;
        match self.meeting.at(k, observations) {
            Ok(Some(step)) => actuations.copy_from_slice(&step.actuations),
            Ok(None) => {}
            Err(why) => self.stop = Some(why),
        }
    }
    fn stop_request(&self) -> Option<String> {
        self.stop.clone()
    }
    fn provenance(&self) -> Option<String> {
        Some(format!("FMI 2.0 co-simulation master (FMU instance \"{}\")", self.instance))
    }
}

/// The master's motion inputs as the run's motion feed: asked once at set-up (t = 0, the
/// values set in initialization) and then at each step, for the step's end (or start, with
/// `motion.inputs_at = "start"`); within a communication step it repeats the step's one
/// sample, which the received motion takes as the same node.
struct ChannelFeed {
    meeting: Meeting,
    first: Option<[f64; N_INPUTS]>,
    at: InputsAt,
    dt_s: f64,
    /// Steps asked for so far, and the communication step's sample.
    asked: u64,
    sample: MotionSample,
    instance: String,
}

impl MotionFeed for ChannelFeed {
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String> {
        if let Some(values) = self.first.take() {
            return Ok(MotionSample { t_s, values });
        }
        let k = self.asked;
        self.asked += 1;
        if let Some(step) = self.meeting.at(k, &[])? {
            let t_s = match self.at {
                InputsAt::End => step.until as f64 * self.dt_s,
                InputsAt::Start => k as f64 * self.dt_s,
            };
            self.sample = MotionSample { t_s, values: step.motion };
        }
        Ok(self.sample)
    }
    fn name(&self) -> String {
        format!("FMI 2.0 master (FMU instance \"{}\"): the motion_* input variables", self.instance)
    }
}

/// The FMU's side: the run's thread and the rendezvous, and what the run last reported.
struct Worker {
    to_run: Option<Sender<Step>>,
    from_run: Receiver<Report>,
    thread: Option<JoinHandle<()>>,
    /// Rig steps taken, and the observations at the last communication point.
    steps: u64,
    observations: Vec<f64>,
    finished: Option<Finished>,
}

impl Worker {
    /// Starts the run of `s` (its instrument's interface `iface`, its summary fields `fields`)
    /// taking `takes` from the master, the motion inputs' first values `motion`, and waits
    /// for its first communication point.
    fn start(
        s: Scenario,
        iface: &'static ControllerInterface,
        fields: &'static [&'static str],
        takes: Takes,
        motion: [f64; N_INPUTS],
        instance: String,
    ) -> Result<Worker, String> {
        let (to_run, from_fmu) = channel();
        let (to_fmu, from_run) = channel();
        let meeting = Meeting { to_fmu: to_fmu.clone(), from_fmu, granted: 0 };
        let dt_s = s.sim.timestep_s;
        let mut opts = RunOptions::default();
        match takes {
            Takes::Law => {
                let law = Mutex::new(Some(ChannelLaw { meeting, calls: 0, instance, stop: None }));
                opts.law = Some(vector_law(iface, move || {
                    law.lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .take()
                        .expect("an FMU instance's run runs once")
                }));
            }
            Takes::Motion => {
                let feed = Mutex::new(Some(ChannelFeed {
                    meeting,
                    first: Some(motion),
                    at: s.motion.inputs_at,
                    dt_s,
                    asked: 0,
                    sample: MotionSample { t_s: 0.0, values: motion },
                    instance,
                }));
                opts.motion = Some(MotionInputs {
                    feed: Arc::new(move || {
                        Box::new(
                            feed.lock()
                                .unwrap_or_else(|e| e.into_inner())
                                .take()
                                .expect("an FMU instance's run runs once"),
                        ) as Box<dyn MotionFeed>
                    }),
                    each_control_instant: true,
                });
            }
        }
        let thread = std::thread::spawn(move || {
            let done = crate::instruments::run(&s, &opts).map_err(|e| e.to_string()).map(|out| {
                let json = out.summary.value();
                let head = out.summary.head();
                let early = if head.diverged {
                    Some(format!(
                        "diverged: {}",
                        head.divergence_reason.clone().unwrap_or_default()
                    ))
                } else {
                    head.stopped_by_controller.clone()
                };
                Finished {
                    fields: fields.iter().map(|f| field(&json, f).unwrap_or(f64::NAN)).collect(),
                    steps: head.steps,
                    early,
                }
            });
            // The FMU may be gone (reset, freed): nothing to tell then.
            let _ = to_fmu.send(Report::Done(done));
        });
        let mut w = Worker {
            to_run: Some(to_run),
            from_run,
            thread: Some(thread),
            steps: 0,
            observations: vec![0.0; iface.observations.len()],
            finished: None,
        };
        w.wait()?;
        Ok(w)
    }

    /// Whether the run is over.
    fn over(&self) -> bool {
        self.finished.is_some()
    }

    /// One communication step to rig step `until` with the master's actuations and motion;
    /// `Err` when the run could not go on, or ended before `until`.
    fn step(
        &mut self,
        until: u64,
        actuations: &[f64],
        motion: [f64; N_INPUTS],
    ) -> Result<(), String> {
        let step = Step { until, actuations: actuations.to_vec(), motion };
        let sent = self.to_run.as_ref().is_some_and(|t| t.send(step).is_ok());
        if !sent {
            return Err("the run is not going on (it ended, or could not start)".into());
        }
        self.wait()?;
        match &self.finished {
            Some(f) if f.steps < until => Err(format!(
                "the run ended early at step {}: {}",
                f.steps,
                f.early.clone().unwrap_or_else(|| "interrupted".into())
            )),
            _ => Ok(()),
        }
    }

    /// The run's next report: a communication point, or its end.
    fn wait(&mut self) -> Result<(), String> {
        match self.from_run.recv() {
            Ok(Report::At { steps, observations }) => {
                self.steps = steps;
                if !observations.is_empty() {
                    self.observations = observations;
                }
                Ok(())
            }
            Ok(Report::Done(Ok(f))) => {
                self.steps = f.steps;
                self.finished = Some(f);
                Ok(())
            }
            Ok(Report::Done(Err(why))) => Err(why),
            Err(_) => Err("the run's thread ended without a summary (it panicked)".into()),
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // Closing the channel makes the law or feed ask the run to stop at its next meeting.
        self.to_run = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The run behind an FMU of an instrument whose law is a vector law: the interface, the
/// summary fields, what the master gives, the actuations it set, and the run once set up.
pub struct VectorRun {
    iface: &'static ControllerInterface,
    fields: &'static [&'static str],
    takes: Takes,
    actuations: Vec<f64>,
    worker: Option<Worker>,
    /// The set-up scenario's `motion.inputs_at` and `sim.timestep_s`.
    inputs_at: InputsAt,
    dt_s: f64,
}

impl VectorRun {
    /// For an instrument with the interface `iface` and the summary fields `fields`, its FMU
    /// taking `takes` from the master.
    pub fn new(
        iface: &'static ControllerInterface,
        fields: &'static [&'static str],
        takes: Takes,
    ) -> VectorRun {
        VectorRun {
            iface,
            fields,
            takes,
            actuations: vec![0.0; iface.actuations.len()],
            worker: None,
            inputs_at: InputsAt::End,
            dt_s: 0.0,
        }
    }

    /// The port at value reference `vr`.
    fn port(&self, vr: u32) -> Option<Port> {
        port(vr, self.iface, self.fields.len(), self.takes)
    }

    /// Whether the run has ended.
    fn complete(&self) -> bool {
        self.worker.as_ref().is_some_and(Worker::over)
    }
}

impl FmuRun for VectorRun {
    fn set_up(&mut self, s: Scenario, motion: MotionValues, instance: &str) -> Result<(), String> {
        self.inputs_at = s.motion.inputs_at;
        self.dt_s = s.sim.timestep_s;
        let (iface, fields, takes) = (self.iface, self.fields, self.takes);
        self.worker = Some(Worker::start(s, iface, fields, takes, motion, instance.to_string())?);
        Ok(())
    }

    fn is_set_up(&self) -> bool {
        self.worker.is_some()
    }

    fn steps(&self) -> u64 {
        self.worker.as_ref().map_or(0, |w| w.steps)
    }

    fn t_s(&self) -> f64 {
        self.steps() as f64 * self.dt_s
    }

    /// The step to rig step `steps() + k`, with the actuations and the motion as the master
    /// set them.
    fn advance(&mut self, k: u64, motion: MotionValues, log: Log) -> Result<(), String> {
        let dt = self.dt_s;
        if self.takes == Takes::Motion && k > 1 && self.inputs_at == InputsAt::Start {
            return Err(format!(
                "fmi2DoStep of {k} rig steps with motion.inputs_at = \"start\": the deck follows the received motion one rig step late, so a communication step longer than one step (sim.timestep_s = {dt} s) would need the ship's motion past its last sample"
            ));
        }
        let done = self.steps();
        let result = match self.worker.as_mut() {
            Some(w) => w.step(done + k, &self.actuations, motion),
            None => Err("no run set up".into()),
        };
        let complete = self.complete();
        result.map_err(|why| format!("fmi2DoStep: {why}"))?;
        if complete {
            log("run complete: its summary fields are set");
        }
        Ok(())
    }

    /// An output or an actuation at `vr`; `None` when `vr` is none of them.
    fn real(&self, vr: u32) -> Option<f64> {
        let w = self.worker.as_ref();
        Some(match self.port(vr)? {
            Port::Observation(i) => w.map_or(0.0, |w| w.observations[i]),
            Port::Actuation(j) => self.actuations[j],
            Port::Summary(j) => w.and_then(|w| w.finished.as_ref()).map_or(0.0, |f| f.fields[j]),
        })
    }

    fn is_output(&self, vr: u32) -> bool {
        matches!(self.port(vr), Some(Port::Observation(_) | Port::Summary(_)))
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Option<Result<(), String>> {
        let Some(Port::Actuation(j)) = self.port(vr) else { return None };
        if !v.is_finite() {
            let name = self.iface.actuations[j].name;
            return Some(Err(format!("fmi2SetReal: {name} = {v} is not finite")));
        }
        self.actuations[j] = v;
        Some(Ok(()))
    }

    fn boolean(&self, vr: u32) -> Option<bool> {
        (vr == fmi_vector::RUN_COMPLETE_VR).then(|| self.complete())
    }

    fn over(&self) -> bool {
        self.complete()
    }

    fn stop(&mut self) {
        self.worker = None;
    }

    fn clear_inputs(&mut self) {
        self.actuations.iter_mut().for_each(|a| *a = 0.0);
    }

    fn states(&mut self) -> Result<&mut dyn FmuStates, &'static str> {
        Err(NO_STATES)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outside::fmi_vector::{FIRST_ACTUATION_VR, FIRST_OBSERVATION_VR, FIRST_SUMMARY_VR};

    /// Before its set-up, every instrument's vector run holds the actuations the master sets
    /// (a non-finite one refused, naming it), reads its outputs as 0 and `run_complete` as
    /// false, steps nowhere, and has no FMU states.
    #[test]
    fn a_vector_run_before_its_set_up() {
        let mut seen = 0;
        for it in crate::instruments::ALL.iter().filter(|it| it.dialect().is_none()) {
            let Ok(iface) = it.controller() else { continue };
            let Some(first) = iface.actuations.first() else { continue };
            seen += 1;
            let mut run = VectorRun::new(iface, it.part().fields, Takes::Law);
            let a = FIRST_ACTUATION_VR;
            assert_eq!(run.set_real(a, 0.25), Some(Ok(())));
            assert_eq!(run.real(a), Some(0.25));
            let refused = run.set_real(a, f64::NAN).unwrap().unwrap_err();
            assert_eq!(refused, format!("fmi2SetReal: {} = NaN is not finite", first.name));
            assert_eq!(run.set_real(FIRST_OBSERVATION_VR, 1.0), None, "an output is no input");
            assert!(run.is_output(FIRST_OBSERVATION_VR) && run.is_output(FIRST_SUMMARY_VR));
            assert!(!run.is_output(a));
            assert_eq!(run.real(FIRST_OBSERVATION_VR), Some(0.0));
            assert_eq!(run.boolean(fmi_vector::RUN_COMPLETE_VR), Some(false));
            assert_eq!(run.boolean(fmi_vector::RUN_COMPLETE_VR - 1), None);
            run.clear_inputs();
            assert_eq!(run.real(a), Some(0.0));
            assert!(!run.is_set_up() && !run.over() && run.steps() == 0 && run.t_s() == 0.0);
            let step = run.advance(1, [0.0; N_INPUTS], &|_| panic!("nothing to log"));
            assert_eq!(step, Err("fmi2DoStep: no run set up".into()));
            assert_eq!(run.states().err(), Some(NO_STATES));
        }
        assert!(seen > 0, "no instrument with a vector law and actuations");
    }
}
