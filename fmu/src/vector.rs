//! The FMU of an instrument whose law from outside is a vector law over its controller
//! interface (every instrument but the directional gyro; docs/fmu.md#any-instruments-interface):
//! the instrument's own run (`gyro_rig::instruments::run`, the same pipeline as `rig run`) on a
//! worker thread, meeting `fmi2DoStep` at each communication point.
//!
//! The run owns its loop, so the FMU hands it a law ([`ChannelLaw`]) or a motion feed
//! ([`ChannelFeed`]) that, at the first control instant of each communication step, sends the
//! FMU what the master reads (the observations) and waits for what the master set (the
//! actuations held over the step, or the ship's motion at the step's end or start) and how far
//! the step goes. Between communication points it holds them. A rendezvous, not a queue: the
//! run is never ahead of the master, so each output is the run's at the communication point.
//! When the run ends, the worker sends the summary's fields. Dropping the worker (reset, free)
//! ends the exchange: the law or feed asks the run to stop, and the thread is joined.

use gyro_rig::config::scenario::{InputsAt, Scenario};
use gyro_rig::instrument::RunOptions;
use gyro_rig::instrument::controller::{ControllerInterface, VectorLaw, vector_law};
use gyro_rig::instrument::summary::field;
use gyro_rig::motion::feed::{MotionFeed, MotionInputs};
use gyro_rig::motion::received::{MotionSample, N_INPUTS};
use gyro_rig::outside::fmi_vector::{Port, Takes, port};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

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
pub(crate) struct Finished {
    pub fields: Vec<f64>,
    pub steps: u64,
    pub early: Option<String>,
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
pub(crate) struct Worker {
    to_run: Option<Sender<Step>>,
    from_run: Receiver<Report>,
    thread: Option<JoinHandle<()>>,
    /// Rig steps taken, and the observations at the last communication point.
    pub steps: u64,
    pub observations: Vec<f64>,
    pub finished: Option<Finished>,
}

impl Worker {
    /// Starts the run of `s` (its instrument's interface `iface`, its summary fields `fields`)
    /// taking `takes` from the master, the motion inputs' first values `motion`, and waits
    /// for its first communication point.
    pub fn start(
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
            let done =
                gyro_rig::instruments::run(&s, &opts).map_err(|e| e.to_string()).map(|out| {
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
                        fields: fields
                            .iter()
                            .map(|f| field(&json, f).unwrap_or(f64::NAN))
                            .collect(),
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
    pub fn over(&self) -> bool {
        self.finished.is_some()
    }

    /// One communication step to rig step `until` with the master's actuations and motion;
    /// `Err` when the run could not go on, or ended before `until`.
    pub fn step(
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

/// An instance's part when its instrument's law is a vector law: the interface, the summary
/// fields, what the master gives, the actuations it set, and the run once set up.
pub(crate) struct Vector {
    pub iface: &'static ControllerInterface,
    pub fields: &'static [&'static str],
    pub takes: Takes,
    pub actuations: Vec<f64>,
    pub worker: Option<Worker>,
}

impl Vector {
    /// For an instrument with the interface `iface` and the summary fields `fields`.
    pub fn new(
        iface: &'static ControllerInterface,
        fields: &'static [&'static str],
        takes: Takes,
    ) -> Vector {
        Vector { iface, fields, takes, actuations: vec![0.0; iface.actuations.len()], worker: None }
    }

    /// The port at value reference `vr`.
    pub fn port(&self, vr: u32) -> Option<Port> {
        port(vr, self.iface, self.fields.len(), self.takes)
    }

    /// An output or an actuation at `vr`; `None` when `vr` is none of them.
    pub fn real(&self, vr: u32) -> Option<f64> {
        let w = self.worker.as_ref();
        Some(match self.port(vr)? {
            Port::Observation(i) => w.map_or(0.0, |w| w.observations[i]),
            Port::Actuation(j) => self.actuations[j],
            Port::Summary(j) => w.and_then(|w| w.finished.as_ref()).map_or(0.0, |f| f.fields[j]),
        })
    }

    /// Whether the run has ended.
    pub fn complete(&self) -> bool {
        self.worker.as_ref().is_some_and(Worker::over)
    }

    /// Rig steps taken.
    pub fn steps(&self) -> u64 {
        self.worker.as_ref().map_or(0, |w| w.steps)
    }
}
