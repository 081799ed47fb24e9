//! `rig serve`: one run whose correction law is a client over TCP (docs/lockstep.md).
//!
//! Listen → accept one client → hello (rig) → hello (client) → the run, every control period
//! an observation out and torques back ([`LockStepLaw`]) → the end frame with the exit code and
//! the summary JSON. The run goes through the same pipeline as `rig run`: the digital layer
//! (`correction.sample_hz` is the control period, `correction.max_torque_n_m` clamps the
//! client's torques, the sensor's bias, noise and resolution come before the reading is sent),
//! the recording, the plots, the estimates and the summary, whose provenance names the client.

use crate::base::error::{EXIT_CONTROLLER, EXIT_DIVERGED, RigError};
use crate::base::interrupt;
use crate::config::scenario::Scenario;
use crate::experiment::{self, RunOptions, RunOutput};
use crate::output::report::Summary;
use crate::outside::lockstep::{FrameReader, LockStepLaw, Pacing, Read1};
use crate::outside::wire::{self, Frame};
use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::time::{Duration, Instant};

/// How `rig serve` talks to its client.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// Address to listen on, `HOST:PORT` (port 0: any free port, printed on stderr).
    pub listen: String,
    pub pacing: Pacing,
    /// Longest silence of the client (s) before the run ends (exit 4).
    pub timeout_s: f64,
}

/// The exit code a finished run ends with (docs/cli.md#exit-codes): 3 diverged, 130/143
/// interrupted, 4 stopped by the outside controller, else 0.
pub fn exit_code(s: &Summary) -> i32 {
    if s.diverged {
        EXIT_DIVERGED
    } else if s.interrupted {
        interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT)
    } else if s.stopped_by_controller.is_some() {
        EXIT_CONTROLLER
    } else {
        0
    }
}

/// Binds the listening socket (bad input, exit 2, when it cannot).
pub fn bind(listen: &str) -> Result<TcpListener, RigError> {
    TcpListener::bind(listen)
        .map_err(|e| RigError::input(format!("--listen {listen}: cannot listen there: {e}")))
}

/// Waits for one client (polling the interrupt flag), then exchanges the hellos.
fn accept(
    listener: &TcpListener,
    hello: &wire::Hello,
    timeout_s: f64,
) -> Result<(TcpStream, FrameReader, String), RigError> {
    listener.set_nonblocking(true).map_err(|e| RigError::other(format!("listen socket: {e}")))?;
    let stream = loop {
        match listener.accept() {
            Ok((s, _)) => break s,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                if let Some(sig) = interrupt::requested() {
                    return Err(RigError::Controller(format!(
                        "{} before a client connected",
                        interrupt::signal_name(sig)
                    )));
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(e) => return Err(RigError::other(format!("accept: {e}"))),
        }
    };
    let mut stream = stream;
    let setup = |e: std::io::Error| {
        RigError::Controller(format!("setting up the client's connection: {e}"))
    };
    stream.set_nonblocking(false).map_err(setup)?;
    stream.set_nodelay(true).map_err(setup)?;
    stream.set_read_timeout(Some(Duration::from_millis(50))).map_err(setup)?;
    stream
        .write_all(&wire::encode(&Frame::Hello(hello.clone())))
        .map_err(|e| RigError::Controller(format!("the client went away before the hello: {e}")))?;
    let mut reader = FrameReader::default();
    let since = Instant::now();
    loop {
        match reader.next(&mut stream) {
            Read1::Frame(Frame::ClientHello(name)) => return Ok((stream, reader, name)),
            Read1::Frame(_) => {
                return Err(RigError::Controller(
                    "the client's first frame is not its hello (kind 2)".into(),
                ));
            }
            Read1::Bad(why) => {
                return Err(RigError::Controller(format!("the client's hello: {why}")));
            }
            Read1::Closed => {
                return Err(RigError::Controller(
                    "the client closed the connection before its hello".into(),
                ));
            }
            Read1::Nothing if since.elapsed().as_secs_f64() > timeout_s => {
                return Err(RigError::Controller(format!(
                    "no hello from the client within --timeout-s {timeout_s} s"
                )));
            }
            Read1::Nothing => {}
        }
    }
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

/// Serves one run on `listener`: accepts a client, runs the scenario with it as the correction
/// law, and sends it the end frame. Returns the run and its exit code.
pub fn serve(
    scenario: &Scenario,
    listener: &TcpListener,
    serve: &ServeOptions,
    opts: &RunOptions,
) -> Result<(RunOutput, i32), RigError> {
    // H for the hello: the configured plant's (the run builds its own from the same scenario).
    let h = crate::physics::plant::Plant::new(&scenario.resolve().plant)?.gyro.h_n_m_s;
    let (stream, reader, client) = accept(listener, &hello(scenario, h), serve.timeout_s)?;
    let mut end_stream =
        stream.try_clone().map_err(|e| RigError::other(format!("client socket: {e}")))?;
    let law = LockStepLaw::new(
        stream,
        reader,
        client,
        scenario.sim.timestep_s,
        serve.pacing,
        serve.timeout_s,
    );
    // One connection, one run: the law is handed over once.
    let slot = std::sync::Mutex::new(Some(law));
    let opts = RunOptions {
        law: Some(std::sync::Arc::new(move || {
            let law = slot
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .expect("a served connection runs once");
            Box::new(law) as Box<dyn crate::physics::correction::CorrectionLaw>
        })),
        ..opts.clone()
    };
    let run = experiment::run(scenario, &opts)?;
    let code = exit_code(&run.summary);
    let end = wire::End {
        status: code as u32,
        summary_json: serde_json::to_string(&run.summary).expect("summary serialises"),
    };
    // The client may be gone (that may be why the run ended): nothing to do then.
    let _ = end_stream.write_all(&wire::encode(&Frame::End(end)));
    let _ = end_stream.shutdown(std::net::Shutdown::Write);
    Ok((run, code))
}
