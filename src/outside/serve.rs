//! `rig serve`: one run whose law is a client over TCP (docs/lockstep.md).
//!
//! Listen → the client connects → hello (rig) → hello (client) → every control period an
//! observation out and the answer back ([`LockStepLaw`]) → the end frame with the exit code and
//! the summary JSON. An instrument with a dialect of its own (`Instrument::dialect`) exchanges
//! its own hello, observation and answer frames, its run made by the dialect ([`serve_own`]);
//! any other instrument's law, over its controller interface, the interface's hello, values
//! and actuations ([`serve_interface`]). With [`Start::Wait`] the run starts at t = 0 once the
//! client's hello is in; with [`Start::Free`] (`--realtime`'s default) it starts at once, the
//! plant free-running until the client answers. The run goes through the same pipeline as
//! `rig run`: the instrument's digital layer and sensor chain, the recording, the plots, the
//! estimates and the summary, whose provenance names the client.

use crate::base::error::{EXIT_CONTROLLER, EXIT_DIVERGED, RigError};
use crate::base::interrupt;
use crate::config::scenario::MotionSource;
use crate::config::scenario::Scenario;
use crate::instrument::controller::{ControllerInterface, Signal, VectorLaw, vector_law};
use crate::instrument::dialect::Dialect;
use crate::instrument::summary::{Head, RunSummary};
use crate::instrument::{Instrument, RunOptions};
use crate::motion::feed::{MotionFeed, MotionInputs};
use crate::transport::link::{self, NoClient, Pending};
use crate::transport::lockstep::{
    Answers, Connection, Greeting, LinkFeed, LockStepLaw, Pacing, Sending, Start,
};
use crate::transport::wire::{self, Frame, OwnFrames};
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

/// Serves one run on `listener` of the instrument `it` with the controller interface `iface`:
/// in its own dialect when it has one ([`serve_own`]), else the interface's values and
/// actuations ([`serve_interface`]).
pub fn serve_any(
    scenario: &Scenario,
    it: &dyn Instrument,
    iface: &'static ControllerInterface,
    listener: TcpListener,
    serve_options: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    match it.dialect() {
        Some(dialect) => serve_own(scenario, dialect, listener, serve_options, opts),
        None => serve_interface(scenario, iface, listener, serve_options, opts),
    }
}

/// Serves one run on `listener` in an instrument's own dialect: the scenario with a client as
/// its law, which it waits for first or which comes during the run (`serve.start`), and the
/// end frame to it.
pub fn serve_own(
    scenario: &Scenario,
    dialect: &dyn Dialect,
    listener: TcpListener,
    serve: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    let greeting = dialect.hello(scenario, serve.pacing)?;
    let own = dialect.frames();
    let conn = match connect(listener, &greeting.frame, Some(own), serve)? {
        Ok(c) => c,
        Err(sig) => return Ok(Served::NotStarted(sig)),
    };
    let end: Arc<Mutex<Option<TcpStream>>> = Arc::default();
    let law = LockStepLaw::new(
        conn,
        greeting,
        Answers::Own(own),
        (serve.pacing, serve.timeout_s),
        end.clone(),
    );
    let summary = dialect.serve(scenario, law, opts)?;
    Ok(ended(summary, &end))
}

/// The connection a run starts with: a greeted client ([`Start::Wait`], `Err` with the
/// signal's number when one came first) or the listener ([`Start::Free`]).
fn connect(
    listener: TcpListener,
    hello: &[u8],
    own: Option<&'static dyn OwnFrames>,
    serve: &ServeOptions,
) -> Result<Result<Connection, i32>, RigError> {
    Ok(Ok(match serve.start {
        Start::Free => Connection::Pending(Pending::Listening(listener)),
        Start::Wait => match link::wait_for_client(listener, hello, own, serve.timeout_s) {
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
/// `iface` (an instrument without a dialect of its own): the client as that law, through the
/// instrument's own pipeline (`Instrument::run`), and the end frame. Its law runs every step,
/// so the control period is the timestep.
pub fn serve_interface(
    scenario: &Scenario,
    iface: &'static ControllerInterface,
    listener: TcpListener,
    serve: &ServeOptions,
    opts: &RunOptions,
) -> Result<Served, RigError> {
    let client_moves_deck = scenario.motion.source == MotionSource::Inputs;
    if let Some(why) = serve.pacing.refuses_client_motion(client_moves_deck) {
        return Err(RigError::input(why));
    }
    let hello = interface_hello(scenario, iface);
    let greeting = Greeting {
        timestep_s: hello.timestep_s,
        control_period_s: hello.control_period_s,
        duration_s: hello.duration_s,
        frame: wire::encode(&Frame::InterfaceHello(hello.clone())),
    };
    let conn = match connect(listener, &greeting.frame, None, serve)? {
        Ok(c) => c,
        Err(sig) => return Ok(Served::NotStarted(sig)),
    };
    let end: Arc<Mutex<Option<TcpStream>>> = Arc::default();
    let expects = Answers::Actuations(hello.actuations as usize);
    let law =
        LockStepLaw::new(conn, greeting, expects, (serve.pacing, serve.timeout_s), end.clone());
    // One connection, one run: the law and, when the deck moves as the client says, the motion
    // feed on the same link (the motion asked first at each step, then the values), each
    // handed over once.
    let shared = Arc::new(Mutex::new(law));
    let slot = Mutex::new(Some(InterfaceLaw::new(shared.clone())));
    let feed_slot = Mutex::new(Some(LinkFeed(shared)));
    let once = "a served connection runs once";
    let opts = RunOptions {
        law: Some(vector_law(iface, move || {
            slot.lock().unwrap_or_else(|e| e.into_inner()).take().expect(once)
        })),
        motion: client_moves_deck.then(|| MotionInputs {
            feed: Arc::new(move || {
                Box::new(feed_slot.lock().unwrap_or_else(|e| e.into_inner()).take().expect(once))
                    as Box<dyn MotionFeed>
            }),
            each_control_instant: true,
        }),
        ..opts.clone()
    };
    let out = crate::instruments::run(scenario, &opts)?;
    Ok(ended(out.summary, &end))
}

/// The lock-step law as a vector law over a controller interface: the observations out as a
/// values frame, the client's actuations back. Shared with the motion feed ([`LinkFeed`]) of a
/// deck the client moves.
struct InterfaceLaw {
    law: Arc<Mutex<LockStepLaw>>,
    name: String,
}

impl InterfaceLaw {
    fn new(law: Arc<Mutex<LockStepLaw>>) -> InterfaceLaw {
        let name = law.lock().unwrap_or_else(|e| e.into_inner()).name().to_string();
        InterfaceLaw { law, name }
    }

    fn with<R>(&self, f: impl FnOnce(&mut LockStepLaw) -> R) -> R {
        f(&mut self.law.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

impl VectorLaw for InterfaceLaw {
    fn name(&self) -> &str {
        &self.name
    }

    fn actuate(&mut self, t_s: f64, observations: &[f64], actuations: &mut [f64]) {
        self.with(|l| {
            l.instant(t_s, Sending::Values(observations));
            actuations.copy_from_slice(l.held());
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
