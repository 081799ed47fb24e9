//! `rig serve`: one run whose law is a client over TCP (docs/lockstep.md).
//!
//! Listen → the client connects → hello (rig) → hello (client) → every control period an
//! observation out and the answer back ([`LockStepLaw`]) → the end frame with the exit code and
//! the summary JSON. The directional gyro's correction law exchanges its observation and
//! torques frames ([`serve`]); any other instrument's law, over its controller interface,
//! the interface's hello, values and actuations ([`serve_interface`]). With [`Start::Wait`] the run starts at t = 0 once the client's hello is
//! in; with [`Start::Free`] (`--realtime`'s default) it starts at once, the plant free-running
//! until the client answers. The run goes through the same pipeline as `rig run`: the digital
//! layer (`correction.sample_hz` is the control period, `correction.max_torque_n_m` clamps the
//! client's torques, the sensor's bias, noise and resolution come before the reading is sent),
//! the recording, the plots, the estimates and the summary, whose provenance names the client.

use crate::base::error::{EXIT_CONTROLLER, EXIT_DIVERGED, RigError};
use crate::base::interrupt;
use crate::config::scenario::Scenario;
use crate::instrument::controller::{ControllerInterface, Signal, vector_law};
use crate::instrument::summary::{Head, RunSummary};
use crate::instruments::directional_gyro::physics::correction;
use crate::instruments::directional_gyro::pipeline::{self, RunOptions};
use crate::motion::feed::{MotionFeed, MotionInputs};
use crate::outside::link::{self, NoClient, Pending};
use crate::outside::lockstep::{Connection, LinkFeed, LockStepLaw, Pacing, SharedLaw, Start};
use crate::outside::wire::{self, Frame};
use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::sync::{Arc, Mutex};

/// How `rig serve` talks to its client.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    pub pacing: Pacing,
    pub start: Start,
    /// Longest silence of the client (s) before the run ends (exit 4); with a free start also
    /// the longest the run goes on without a client.
    pub timeout_s: f64,
}

/// How a served run went.
pub enum Served {
    /// The run took place (maybe cut short): its summary and the exit code it ends with.
    Ran(Box<RunSummary>, i32),
    /// A signal came while the rig waited for its client, before the run started (nothing
    /// written): the signal's number.
    NotStarted(i32),
}

/// The exit code a finished run ends with (docs/cli.md#exit-codes): 3 diverged, 130/143
/// interrupted, 4 stopped by the outside controller or, after a free start, never taken over
/// by it ([`never_taken_over`]), else 0.
pub fn exit_code(s: &Head) -> i32 {
    if s.diverged {
        EXIT_DIVERGED
    } else if s.interrupted {
        interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT)
    } else if s.stopped_by_controller.is_some() || never_taken_over(s) {
        EXIT_CONTROLLER
    } else {
        0
    }
}

/// A free-running start that reached the run's end without the client's answer in time: the
/// run tested no controller.
pub fn never_taken_over(s: &Head) -> bool {
    s.controller.as_ref().is_some_and(|c| c["start"] == "free" && c["first_answer_t_s"].is_null())
}

/// Binds the listening socket (bad input, exit 2, when it cannot).
pub fn bind(listen: &str) -> Result<TcpListener, RigError> {
    TcpListener::bind(listen)
        .map_err(|e| RigError::input(format!("--listen {listen}: cannot listen there: {e}")))
}

/// The hello for a scenario: timing, gains, torque limit and the resolved scenario.
pub fn hello(s: &Scenario, h_n_m_s: f64) -> wire::Hello {
    let (eps, kih) = s.correction.specific_gains();
    wire::Hello {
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

/// Serves one run on `listener` of an instrument with the controller interface `iface`: the
/// directional gyro's correction law exchanges its own frames ([`serve`]), every other
/// interface's law the interface's values and actuations ([`serve_interface`]).
pub fn serve_any(
    scenario: &Scenario,
    iface: &'static ControllerInterface,
    listener: TcpListener,
    serve_options: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    if iface.name == correction::INTERFACE.name {
        serve(scenario, listener, serve_options, opts)
    } else {
        serve_interface(scenario, iface, listener, serve_options, opts)
    }
}

/// Serves one run on `listener`: the scenario with a client as the correction law, which it
/// waits for first or which comes during the run (`serve.start`), and the end frame to it.
pub fn serve(
    scenario: &Scenario,
    listener: TcpListener,
    serve: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    let inputs = scenario.motion.source == crate::config::scenario::MotionSource::Inputs;
    if inputs && let Pacing::Realtime { .. } = serve.pacing {
        return Err(RigError::input(
            "motion.source = \"inputs\" with --realtime: the deck's motion from the client is \
             exchanged in lock-step (the rig waits for it before each control instant), and a \
             paced run would need a deadline and a rule for a late motion, which it has not; run \
             it without --realtime (docs/lockstep.md#the-decks-motion)",
        ));
    }
    // H for the hello: the configured plant's (the run builds its own from the same scenario).
    let h = crate::instruments::directional_gyro::physics::plant::Plant::new(
        &scenario.resolve().plant,
    )?
    .gyro
    .h_n_m_s;
    let hello = hello(scenario, h);
    let conn = match connect(listener, &Frame::Hello(hello.clone()), serve)? {
        Ok(c) => c,
        Err(sig) => return Ok(Served::NotStarted(sig)),
    };
    let end: Arc<Mutex<Option<TcpStream>>> = Arc::default();
    let law = LockStepLaw::new(conn, &hello, serve.pacing, serve.timeout_s, end.clone());
    // One connection, one run: the law (and, when the deck moves as the client says, the
    // motion feed on the same link) is handed over once.
    let shared = Arc::new(Mutex::new(law));
    let slot = Mutex::new(Some(SharedLaw::new(shared.clone())));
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
    let run = pipeline::run(scenario, &opts)?;
    Ok(ended(RunSummary::new(run.summary), &end))
}

/// The connection a run starts with: a greeted client ([`Start::Wait`], `Err` with the
/// signal's number when one came first) or the listener ([`Start::Free`]).
fn connect(
    listener: TcpListener,
    hello: &Frame,
    serve: &ServeOptions,
) -> Result<Result<Connection, i32>, RigError> {
    Ok(Ok(match serve.start {
        Start::Free => Connection::Pending(Pending::Listening(listener)),
        Start::Wait => match link::wait_for_client(listener, &wire::encode(hello), serve.timeout_s)
        {
            Ok(g) => Connection::Greeted(g),
            Err(NoClient::Signal(sig)) => return Ok(Err(sig)),
            Err(NoClient::Failed(why)) => return Err(RigError::Controller(why)),
        },
    }))
}

/// The signals of an interface as the interface hello's JSON lists them.
fn signals(s: &[Signal]) -> serde_json::Value {
    s.iter()
        .map(|s| serde_json::json!({"name": s.name, "unit": s.unit, "description": s.description}))
        .collect()
}

/// The interface hello for a scenario of an instrument with the controller interface `iface`:
/// timing, the signals' counts, the interface and the resolved scenario.
pub fn interface_hello(s: &Scenario, iface: &ControllerInterface) -> wire::InterfaceHello {
    let json = serde_json::json!({
        "interface": {
            "name": iface.name,
            "observations": signals(iface.observations),
            "actuations": signals(iface.actuations),
        },
        "scenario": s,
    });
    wire::InterfaceHello {
        timestep_s: s.sim.timestep_s,
        control_period_s: s.sim.timestep_s,
        duration_s: s.sim.duration_s,
        observations: iface.observations.len() as u64,
        actuations: iface.actuations.len() as u64,
        json: json.to_string(),
    }
}

/// Serves one run of an instrument whose law is a vector law over its controller interface
/// `iface` (every instrument but the directional gyro, whose law is [`serve`]'s): the client
/// as that law, through the instrument's own pipeline (`Instrument::run`), and the end frame.
/// Its law runs every step, so the control period is the timestep.
pub fn serve_interface(
    scenario: &Scenario,
    iface: &'static ControllerInterface,
    listener: TcpListener,
    serve: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    let hello = interface_hello(scenario, iface);
    let conn = match connect(listener, &Frame::InterfaceHello(hello.clone()), serve)? {
        Ok(c) => c,
        Err(sig) => return Ok(Served::NotStarted(sig)),
    };
    let end: Arc<Mutex<Option<TcpStream>>> = Arc::default();
    let law = LockStepLaw::new_vector(conn, &hello, serve.pacing, serve.timeout_s, end.clone());
    let slot = Mutex::new(Some(law));
    let opts = RunOptions {
        law: Some(vector_law(iface, move || {
            slot.lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .expect("a served connection runs once")
        })),
        ..opts.clone()
    };
    let out = crate::instruments::run(scenario, &opts)?;
    Ok(ended(out.summary, &end))
}

/// The end of a served run: its exit code, and the end frame with it and the summary to the
/// client if it is still there.
fn ended(summary: RunSummary, end: &Mutex<Option<TcpStream>>) -> Served {
    let code = exit_code(summary.head());
    if let Some(mut stream) = end.lock().unwrap_or_else(|e| e.into_inner()).take() {
        let end = wire::End { status: code as u32, summary_json: summary.to_json() };
        // The client may be gone (that may be why the run ended): nothing to do then.
        let _ = stream.write_all(&wire::encode(&Frame::End(end)));
        let _ = stream.shutdown(std::net::Shutdown::Write);
        // Read what the client still sends (late answers) until it closes, for at most 1 s:
        // closing with unread bytes would reset the connection, and the client could lose
        // the end frame.
        let _ = stream.set_read_timeout(Some(std::time::Duration::from_millis(100)));
        let until = std::time::Instant::now() + std::time::Duration::from_secs(1);
        let mut sink = [0u8; 4096];
        while std::time::Instant::now() < until {
            match std::io::Read::read(&mut stream, &mut sink) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(_) => break,
            }
        }
    }
    Served::Ran(Box::new(summary), code)
}
