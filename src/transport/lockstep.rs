//! The lock-step law: a law whose actuations come from a client over TCP, the exchange every
//! instrument's law over `rig serve` is made of — a vector law over its controller interface
//! (`crate::outside::serve`), or the law of an instrument's own dialect
//! (`crate::instrument::dialect`), which sends its own observation frame and is answered by its
//! own frame ([`Answers`]).
//!
//! At each control instant it sends the observation (the interface's [`wire::Values`], or the
//! dialect's frame, [`Sending`]) and blocks until the client's answer for that instant
//! ([`wire::Actuations`], or the dialect's) arrives, so the rig steps only when the client has
//! answered (as the PX4 simulator's lock-step). With [`Pacing::Realtime`] the control instant
//! `t` is first held back until `t` on the wall clock (from the first instant), and an answer
//! that misses its deadline leaves the last actuations in force (counted as an overrun; the
//! late answer is dropped when it arrives).
//!
//! With [`Start::Free`] the run starts before there is a client: the plant runs with zero
//! actuations, paced to the wall clock, while the law looks for a connection and the
//! client's hello once per control instant; the client takes over with its first answer that
//! comes within its deadline (`first_answer_t_s` in the report), and from then on every miss
//! is an overrun.
//!
//! The law never panics on what the client sends: a closed connection, a malformed frame or
//! silence past the timeout make it ask the run to stop ([`LockStepLaw::failure_text`], which the
//! run's law polls), which keeps the partial results.

use crate::base::interrupt;
use crate::motion::feed::MotionFeed;
use crate::motion::received::MotionSample;
use crate::transport::link::{FrameReader, Greeted, Pending, Read1};
use crate::transport::realtime::{self, Granted, Series, Usage};
use crate::transport::wire::{self, Frame, OwnFrames};
use std::collections::VecDeque;
use std::io::Write;
use std::net::TcpStream;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How the rig keeps time with the client.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// As fast as the client answers.
    LockStep,
    /// Simulated time held to the wall clock; an answer later than `deadline_s` after its
    /// control instant is an overrun (the last actuations held).
    Realtime { deadline_s: f64 },
}

impl Pacing {
    /// Why a run whose deck moves as the client says (`client_moves_deck`) cannot be paced this
    /// way, if it cannot: the motion is exchanged in lock-step before each control instant.
    pub fn refuses_client_motion(self, client_moves_deck: bool) -> Option<&'static str> {
        match self {
            Pacing::Realtime { .. } if client_moves_deck => Some(
                "motion.source = \"inputs\" with --realtime: the deck's motion from the client is \
                 exchanged in lock-step (the rig waits for it before each control instant), and a \
                 paced run would need a deadline and a rule for a late motion, which it has not; \
                 run it without --realtime (docs/lockstep.md#the-decks-motion)",
            ),
            _ => None,
        }
    }
}

/// How a served run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// At t = 0 with its client, connected and greeted before the first step.
    Wait,
    /// At once, free-running with zero actuations until the client answers in time.
    Free,
}

impl Start {
    pub fn as_str(self) -> &'static str {
        match self {
            Start::Wait => "wait",
            Start::Free => "free",
        }
    }
}

/// Why the exchange ended before the run did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cause {
    Disconnected,
    Protocol,
    Timeout,
}

impl Cause {
    pub fn as_str(self) -> &'static str {
        match self {
            Cause::Disconnected => "disconnected",
            Cause::Protocol => "protocol error",
            Cause::Timeout => "timeout",
        }
    }
}

/// The connection a law is made with: a client already greeted (the run waits for it,
/// [`Start::Wait`]), or one still to come ([`Start::Free`]).
pub enum Connection {
    Greeted(Greeted),
    Pending(Pending),
}

/// The law's connection: starting (free start), or exchanging.
enum Link {
    Starting(Pending),
    Live { stream: TcpStream, reader: FrameReader },
}

/// One observation sent and not yet answered: its sample, due time (realtime), send time and
/// control instant.
#[derive(Debug, Clone, Copy)]
struct Sent {
    sample: u64,
    due: Option<Instant>,
    at: Instant,
    t_s: f64,
}

/// Room for an observation frame in the buffer it is sent from, allocated once: 16 + 8·n bytes
/// of a controller interface's values (n ≤ 50, the FMU's bound too), or an instrument's own.
const OUT_BYTES: usize = 1024;

/// Overruns listed by sample index in the report, at most.
const LISTED_OVERRUNS: usize = 32;

/// The exchange's timings (s), each a [`Series`] allocated before the first instant.
struct Timing {
    /// From the control instant (realtime) or the send (lock-step) to the answer.
    lateness: Series,
    /// From the control instant to the observation's send (realtime): the pacing sleep's wake-up.
    send_late: Series,
    /// From the send to the answer: the client and both directions of the socket.
    round_trip: Series,
    /// From the law's return to its next call: the rig's own step, observation and recording.
    rig_work: Series,
}

/// The machine's state when the exchange started, to say how loaded the measurement was.
struct AtStart {
    usage: Option<Usage>,
    steal_s: Option<f64>,
    load_average: Option<f64>,
}

/// What is sent at one control instant.
pub enum Sending<'a> {
    /// The observations of a controller interface, as a values frame.
    Values(&'a [f64]),
    /// A frame of the instrument's own dialect, written by it into the buffer (cleared) for the
    /// sample index given.
    Own(&'a mut dyn FnMut(u64, &mut Vec<u8>)),
}

/// What the client answers each control instant with.
#[derive(Clone, Copy)]
pub enum Answers {
    /// Actuations frames of this many values (a controller interface's).
    Actuations(usize),
    /// The answer frame of an instrument's own dialect.
    Own(&'static dyn OwnFrames),
}

/// The rig's hello as a law's exchange is set up with it: the frame's bytes, and the timing the
/// exchange is sized and paced by.
#[derive(Debug, Clone)]
pub struct Greeting {
    pub frame: Vec<u8>,
    pub timestep_s: f64,
    pub control_period_s: f64,
    pub duration_s: f64,
}

/// The lock-step law over one connection.
pub struct LockStepLaw {
    link: Link,
    /// The rig's hello frame, for a client that connects during the run (free start).
    hello: Vec<u8>,
    /// A handle on the live connection for the end frame after the run.
    end: Arc<Mutex<Option<TcpStream>>>,
    name: String,
    client: Option<String>,
    peer: Option<String>,
    timestep_s: f64,
    pacing: Pacing,
    start: Start,
    timeout_s: f64,
    /// What the client answers with.
    expects: Answers,
    /// Control instants so far, and observations sent (the wire's sample index).
    instants: u64,
    sample: u64,
    /// The actuations in force (the answer's values).
    held: Vec<f64>,
    /// Wall-clock origin: the instant t = 0 is due (realtime), or the first instant.
    origin: Option<Instant>,
    timing: Timing,
    answers: u64,
    overruns: u64,
    overrun_samples: Vec<u64>,
    /// Control instants the rig itself reached after their deadline (realtime).
    rig_behind: u64,
    /// Observations not yet answered, oldest first.
    waiting: VecDeque<Sent>,
    last_heard: Instant,
    /// When the client connected (simulated time), and the control instant of its first answer
    /// in time (from then on the actuations are the client's).
    connected_t_s: Option<f64>,
    first_answer_t_s: Option<f64>,
    /// When the first observation went out and the last answer came (the exchange's span).
    first_sent: Option<Instant>,
    last_answer: Option<Instant>,
    /// When the law last returned (for the rig's own work between calls).
    returned: Option<Instant>,
    failure: Option<(Cause, String)>,
    /// Motion requests sent (a scenario whose deck moves as the client says).
    motion_requests: u64,
    out: Vec<u8>,
    granted: Option<Granted>,
    at_start: Option<AtStart>,
}

impl LockStepLaw {
    /// A law on `conn` for a run greeted with `greeting`, answered as `expects` says; `end`
    /// receives the live connection.
    pub fn new(
        conn: Connection,
        greeting: Greeting,
        expects: Answers,
        (pacing, timeout_s): (Pacing, f64),
        end: Arc<Mutex<Option<TcpStream>>>,
    ) -> LockStepLaw {
        // Every series sized for the whole run, so that the paced loop never reallocates.
        let periods = (greeting.duration_s / greeting.control_period_s).ceil() as usize + 2;
        let series = || Series::with_capacity(periods);
        let values = match expects {
            Answers::Actuations(n) => n,
            Answers::Own(own) => own.answer_values(),
        };
        let (link, client, start) = match conn {
            Connection::Greeted(g) => {
                (Link::Live { stream: g.stream, reader: g.reader }, Some(g.client), Start::Wait)
            }
            Connection::Pending(p) => (Link::Starting(p), None, Start::Free),
        };
        let mut law = LockStepLaw {
            link,
            hello: greeting.frame,
            end,
            name: "lock-step".into(),
            client,
            peer: None,
            timestep_s: greeting.timestep_s,
            pacing,
            start,
            timeout_s,
            expects,
            instants: 0,
            sample: 0,
            held: vec![0.0; values],
            origin: None,
            timing: Timing {
                lateness: series(),
                send_late: series(),
                round_trip: series(),
                rig_work: series(),
            },
            answers: 0,
            overruns: 0,
            overrun_samples: Vec::with_capacity(LISTED_OVERRUNS),
            rig_behind: 0,
            waiting: VecDeque::with_capacity(64),
            last_heard: Instant::now(),
            connected_t_s: None,
            first_answer_t_s: None,
            first_sent: None,
            last_answer: None,
            returned: None,
            failure: None,
            motion_requests: 0,
            out: Vec::with_capacity(OUT_BYTES),
            granted: None,
            at_start: None,
        };
        if let Link::Live { stream, .. } = &law.link {
            law.live(stream.try_clone().ok(), 0.0);
        }
        law
    }

    /// The client is live: its name and address, and the end frame's handle.
    fn live(&mut self, clone: Option<TcpStream>, t_s: f64) {
        if let Link::Live { stream, .. } = &self.link {
            self.peer =
                Some(stream.peer_addr().map(|a| a.to_string()).unwrap_or_else(|_| "?".into()));
        }
        *self.end.lock().unwrap_or_else(|e| e.into_inner()) = clone;
        self.connected_t_s = Some(t_s);
        self.last_heard = Instant::now();
    }

    fn fail(&mut self, cause: Cause, why: String) {
        if self.failure.is_none() {
            self.failure = Some((cause, why));
        }
    }

    /// The first control instant: the wall-clock origin, the real-time set-up and the
    /// machine's state.
    fn begin(&mut self, t_s: f64) -> Instant {
        if let Pacing::Realtime { .. } = self.pacing {
            self.granted = Some(realtime::enter());
        }
        self.at_start = Some(AtStart {
            usage: Usage::now(),
            steal_s: realtime::steal_s(),
            load_average: realtime::load_average(),
        });
        let origin = Instant::now() - Duration::from_secs_f64(t_s);
        self.origin = Some(origin);
        origin
    }

    /// One look at a starting connection (free start). Whether the client is live.
    fn connect(&mut self, t_s: f64) -> bool {
        let own = self.own();
        let Link::Starting(pending) = &mut self.link else { return true };
        match pending.poll(&self.hello, own, self.timeout_s) {
            Ok(Some(g)) => {
                let clone = g.stream.try_clone().ok();
                self.client = Some(g.client);
                self.link = Link::Live { stream: g.stream, reader: g.reader };
                self.live(clone, t_s);
                true
            }
            Ok(None) => {
                // Free start: paced, so the wall clock since the first instant is its time.
                if self.origin.is_some_and(|o| o.elapsed().as_secs_f64() > self.timeout_s) {
                    self.fail(
                        Cause::Timeout,
                        format!("no client within --timeout-s {} s of the start", self.timeout_s),
                    );
                }
                false
            }
            Err(why) => {
                self.fail(Cause::Protocol, why);
                false
            }
        }
    }

    /// The instrument's own frames, if it speaks a dialect of its own.
    fn own(&self) -> Option<&'static dyn OwnFrames> {
        match self.expects {
            Answers::Own(own) => Some(own),
            Answers::Actuations(_) => None,
        }
    }

    /// What the client answers with, in messages.
    fn answer_name(&self) -> &'static str {
        match self.expects {
            Answers::Own(own) => own.answer_name(),
            Answers::Actuations(_) => "actuations",
        }
    }

    /// A frame's kind in messages.
    fn kind_name(&self, f: &Frame) -> String {
        match f {
            Frame::ClientHello(_) => "a client hello",
            Frame::End(_) => "an end frame",
            Frame::MotionRequest(_) => "a motion request",
            Frame::Motion(_) => "a motion frame",
            Frame::InterfaceHello(_) => "an interface hello",
            Frame::Values(_) => "a values frame",
            Frame::Actuations(_) => "actuations",
            Frame::Own { kind, .. } => {
                return match self.own().and_then(|o| o.name(*kind)) {
                    Some(name) => name.to_string(),
                    None => format!("a frame of kind {kind}"),
                };
            }
        }
        .to_string()
    }

    /// Whether the client is in control: from the start when the run waited for it, else from
    /// its first answer in time (before that, its start-up: neither overruns nor timings).
    fn controlling(&self) -> bool {
        self.start == Start::Wait || self.first_answer_t_s.is_some()
    }

    /// An answer that missed its deadline: counted (and listed) when the client is in control.
    fn missed(&mut self, sample: u64) {
        if self.controlling() {
            self.overruns += 1;
            if self.overrun_samples.len() < LISTED_OVERRUNS {
                self.overrun_samples.push(sample);
            }
        }
    }

    /// A frame as the answer this law expects: its sample and values (the actuations, or the
    /// dialect's answer's); `Err` names a frame of another kind or size.
    fn answer(&self, f: Frame) -> Result<(u64, Vec<f64>), String> {
        match (self.expects, &f) {
            (Answers::Own(own), Frame::Own { kind, payload }) => {
                if let Some(a) = own.answer(*kind, payload) {
                    return Ok(a);
                }
            }
            (Answers::Actuations(n), Frame::Actuations(a)) => {
                if a.values.len() == n {
                    let Frame::Actuations(a) = f else { unreachable!("actuations") };
                    return Ok((a.sample, a.values));
                }
                return Err(format!(
                    "actuations for sample {} carry {} values, the interface has {n}",
                    a.sample,
                    a.values.len(),
                ));
            }
            _ => {}
        }
        Err(format!("expected {}, got {}", self.answer_name(), self.kind_name(&f)))
    }

    /// Waits for the answer to sample `n`: its values, or `None` (deadline, failure, signal).
    fn await_answer(&mut self, n: u64, deadline: Option<Instant>) -> Option<Vec<f64>> {
        loop {
            let read = {
                let Link::Live { stream, reader } = &mut self.link else { return None };
                if let Some(d) = deadline {
                    // Wait no longer than the deadline (at least 0.1 ms: zero means no timeout).
                    let left = d
                        .saturating_duration_since(Instant::now())
                        .clamp(Duration::from_micros(100), Duration::from_millis(50));
                    let _ = stream.set_read_timeout(Some(left));
                }
                reader.next(stream)
            };
            match read {
                Read1::Frame(f) => {
                    let (sample, values) = match self.answer(f) {
                        Ok(a) => a,
                        Err(why) => {
                            self.fail(Cause::Protocol, why);
                            return None;
                        }
                    };
                    let now = Instant::now();
                    self.last_heard = now;
                    if !values.iter().all(|v| v.is_finite()) {
                        self.fail(
                            Cause::Protocol,
                            format!(
                                "{} for sample {sample} are not finite: {}",
                                self.answer_name(),
                                values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ")
                            ),
                        );
                        return None;
                    }
                    if sample > n {
                        self.fail(
                            Cause::Protocol,
                            format!("an answer for sample {sample} before sample {n} was answered"),
                        );
                        return None;
                    }
                    while self.waiting.front().is_some_and(|w| w.sample < sample) {
                        self.waiting.pop_front();
                    }
                    let sent = self.waiting.front().copied().filter(|w| w.sample == sample);
                    let in_time = sample == n && deadline.is_none_or(|d| now <= d);
                    if in_time && self.first_answer_t_s.is_none() {
                        self.first_answer_t_s = sent.map(|w| w.t_s);
                    }
                    // Timings from the client's take-over on (its start-up is not its pace).
                    if let Some(w) = sent.filter(|_| self.controlling()) {
                        self.timing
                            .lateness
                            .push(now.saturating_duration_since(w.due.unwrap_or(w.at)));
                        self.timing.round_trip.push(now.saturating_duration_since(w.at));
                    }
                    self.answers += 1;
                    self.last_answer = Some(now);
                    if sample == n {
                        self.waiting.pop_front();
                        if !in_time {
                            // Too late for its control instant: the last actuations stay.
                            self.missed(n);
                            return None;
                        }
                        return Some(values);
                    }
                    // A late answer to an earlier sample: already counted as an overrun.
                }
                Read1::Bad(why) => {
                    self.fail(Cause::Protocol, why);
                    return None;
                }
                Read1::Closed => {
                    self.fail(Cause::Disconnected, "the client closed the connection".into());
                    return None;
                }
                Read1::Nothing => {}
            }
            if interrupt::requested().is_some() {
                return None;
            }
            let now = Instant::now();
            if deadline.is_some_and(|d| now >= d) {
                self.missed(n);
                return None;
            }
            if now.duration_since(self.last_heard).as_secs_f64() > self.timeout_s {
                self.fail(
                    Cause::Timeout,
                    format!("no answer within --timeout-s {} s", self.timeout_s),
                );
                return None;
            }
        }
    }

    /// One control instant at `t_s`: paced (realtime), the connection looked at (free start),
    /// the observation sent and the answer awaited; [`LockStepLaw::held`] the actuations then.
    fn exchange(&mut self, t_s: f64, sending: Sending<'_>, origin: Instant) {
        if self.failure.is_some() {
            return;
        }
        let due = match self.pacing {
            Pacing::LockStep => None,
            Pacing::Realtime { deadline_s } => {
                let due = origin + Duration::from_secs_f64(t_s);
                if Instant::now() >= due + Duration::from_secs_f64(deadline_s) {
                    self.rig_behind += 1;
                }
                realtime::sleep_until(due);
                Some((due, due + Duration::from_secs_f64(deadline_s)))
            }
        };
        if !self.connect(t_s) {
            return;
        }
        let n = self.sample;
        match sending {
            Sending::Own(write) => write(n, &mut self.out),
            Sending::Values(v) => {
                // The step the instant falls in (an instant may be a step's middle).
                let step = (t_s / self.timestep_s + 1e-6).floor() as u64;
                wire::encode_values_into(step, n, v, &mut self.out)
            }
        }
        let Link::Live { stream, .. } = &mut self.link else { return };
        let sent = Instant::now();
        if stream.write_all(&self.out).is_err() {
            self.fail(Cause::Disconnected, format!("the connection broke at sample {n}"));
            return;
        }
        self.first_sent.get_or_insert(sent);
        if let Some((d, _)) = due.filter(|_| self.controlling()) {
            self.timing.send_late.push(sent.saturating_duration_since(d));
        }
        self.waiting.push_back(Sent { sample: n, due: due.map(|d| d.0), at: sent, t_s });
        self.sample += 1;
        if let Some(v) = self.await_answer(n, due.map(|d| d.1)) {
            self.held = v;
        }
    }

    /// One control instant as the law's caller sees it: the rig's work since the last one
    /// timed, the wall-clock origin set at the first, the exchange; [`LockStepLaw::held`] the
    /// actuations then.
    pub fn instant(&mut self, t_s: f64, sending: Sending<'_>) {
        let entered = Instant::now();
        if let Some(r) = self.returned {
            self.timing.rig_work.push(entered.saturating_duration_since(r));
        }
        let origin = match self.origin {
            Some(o) => o,
            None => self.begin(t_s),
        };
        self.instants += 1;
        self.exchange(t_s, sending, origin);
        self.returned = Some(Instant::now());
    }

    /// The actuations in force: the last answer's values in time (zeros before the first).
    pub fn held(&self) -> &[f64] {
        &self.held
    }

    /// A short name for messages and the summary.
    pub fn name(&self) -> &str {
        &self.name
    }
}

impl LockStepLaw {
    /// The deck's motion at `t_s` from the client (docs/lockstep.md#the-decks-motion): a motion
    /// request out, the client's motion for it back, as the rig's own lock-step (no deadline: a
    /// run whose motion comes from the client is never paced). `Err` (and the run stops, its
    /// partial results kept) when the client has failed, sends another frame, a motion for
    /// another request or time, or is silent past the timeout.
    pub fn motion(&mut self, t_s: f64) -> Result<MotionSample, String> {
        if let Some((c, why)) = &self.failure {
            return Err(format!("outside controller {}: {why}", c.as_str()));
        }
        let n = self.motion_requests;
        let Link::Live { stream, .. } = &mut self.link else {
            return Err("no client connected to send the deck's motion".into());
        };
        let req = wire::encode(&Frame::MotionRequest(wire::MotionRequest { request: n, t_s }));
        if stream.write_all(&req).is_err() {
            self.fail(Cause::Disconnected, format!("the connection broke at motion request {n}"));
        }
        self.motion_requests += 1;
        while self.failure.is_none() {
            let read = {
                let Link::Live { stream, reader } = &mut self.link else { break };
                let _ = stream.set_read_timeout(Some(Duration::from_millis(50)));
                reader.next(stream)
            };
            match read {
                Read1::Frame(Frame::Motion(m)) => {
                    self.last_heard = Instant::now();
                    if m.request != n || m.t_s.to_bits() != t_s.to_bits() {
                        self.fail(
                            Cause::Protocol,
                            format!(
                                "a motion for request {} at t = {} s, asked for request {n} at t = {t_s} s",
                                m.request, m.t_s
                            ),
                        );
                        break;
                    }
                    return Ok(MotionSample { t_s, values: m.values });
                }
                Read1::Frame(other) => {
                    let got = self.kind_name(&other);
                    self.fail(
                        Cause::Protocol,
                        format!("expected the motion for request {n}, got {got}"),
                    )
                }
                Read1::Bad(why) => self.fail(Cause::Protocol, why),
                Read1::Closed => {
                    self.fail(Cause::Disconnected, "the client closed the connection".into())
                }
                Read1::Nothing => {
                    if interrupt::requested().is_some() {
                        return Err("interrupted while waiting for the deck's motion".into());
                    }
                    if self.last_heard.elapsed().as_secs_f64() > self.timeout_s {
                        self.fail(
                            Cause::Timeout,
                            format!("no motion within --timeout-s {} s", self.timeout_s),
                        );
                    }
                }
            }
        }
        let (c, why) = self.failure.as_ref().expect("the loop ends on a failure");
        Err(format!("outside controller {}: {why}", c.as_str()))
    }
}

/// The deck's motion from the lock-step client ([`LockStepLaw::motion`]).
pub struct LinkFeed(pub Arc<Mutex<LockStepLaw>>);

impl MotionFeed for LinkFeed {
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).motion(t_s)
    }
    fn name(&self) -> String {
        let law = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match (&law.client, &law.peer) {
            (Some(c), Some(p)) => {
                format!("lock-step client \"{c}\" at {p} (protocol {})", wire::VERSION)
            }
            _ => format!("lock-step (protocol {})", wire::VERSION),
        }
    }
}

impl LockStepLaw {
    /// Why the run should stop now (the exchange failed), if it should.
    pub fn failure_text(&self) -> Option<String> {
        self.failure.as_ref().map(|(c, why)| format!("outside controller {}: {why}", c.as_str()))
    }

    /// Who computes the actuations, for the summary's provenance.
    pub fn provenance_text(&self) -> String {
        match (&self.client, &self.peer) {
            (Some(c), Some(p)) => {
                format!("lock-step client \"{c}\" at {p} (protocol {})", wire::VERSION)
            }
            _ => format!("lock-step, no client connected (protocol {})", wire::VERSION),
        }
    }

    /// The exchange's report for the summary (`controller` in the summary JSON).
    pub fn report_json(&self) -> serde_json::Value {
        let (realtime, deadline_ms) = match self.pacing {
            Pacing::LockStep => (false, None),
            Pacing::Realtime { deadline_s } => (true, Some(deadline_s * 1e3)),
        };
        let span_s = self
            .first_sent
            .zip(self.last_answer)
            .map(|(a, b)| b.saturating_duration_since(a).as_secs_f64());
        let at_start = self.at_start.as_ref();
        let usage = at_start.and_then(|s| s.usage).zip(Usage::now()).map(|(a, b)| b.since(&a));
        let steal = at_start.and_then(|s| s.steal_s).zip(realtime::steal_s()).map(|(a, b)| b - a);
        let (scheduling, memory) = match &self.granted {
            Some(g) => (g.scheduling.clone(), g.memory.clone()),
            None => ("normal".into(), "not locked (lock-step: not paced)".into()),
        };
        let t = &self.timing;
        serde_json::json!({
            "kind": "lock-step",
            "protocol_version": wire::VERSION,
            "client": self.client,
            "peer": self.peer,
            "realtime": realtime,
            "deadline_ms": deadline_ms,
            "start": self.start.as_str(),
            "connected_t_s": self.connected_t_s,
            "first_answer_t_s": self.first_answer_t_s,
            "control_periods": self.instants,
            "observations": self.sample,
            "motion_requests": self.motion_requests,
            "answers": self.answers,
            "overruns": self.overruns,
            "overrun_samples": self.overrun_samples,
            "rig_behind_wall_clock": self.rig_behind,
            "scheduling": scheduling,
            "memory": memory,
            "exchange_wall_s": span_s,
            "periods_per_s": span_s.filter(|&s| s > 0.0).map(|s| self.answers as f64 / s),
            "lateness_ms": t.lateness.summary_ms(),
            "send_late_ms": t.send_late.summary_ms(),
            "round_trip_ms": t.round_trip.summary_ms(),
            "rig_work_ms": t.rig_work.summary_ms(),
            "thread": usage,
            "machine": {
                "load_average_at_start": at_start.and_then(|s| s.load_average),
                "steal_s": steal,
            },
            "ended": self.failure.as_ref().map(|(c, why)| serde_json::json!({"cause": c.as_str(), "reason": why})),
        })
    }
}
