//! The lock-step law: a [`CorrectionLaw`] whose torques come from a client over TCP.
//!
//! At each control instant it sends the [`wire::Observation`] and blocks until the client's
//! [`wire::Torques`] for that instant arrive, so the rig steps only when the client has
//! answered (as the PX4 simulator's lock-step). With [`Pacing::Realtime`] the control instant
//! `t` is first held back until `t` on the wall clock (from the first instant), and an answer
//! that misses its deadline leaves the last torques on the motors (counted as an overrun; the
//! late answer is dropped when it arrives). The law never panics on what the client sends:
//! a closed connection, a malformed frame or silence past the timeout make it ask the run to
//! stop ([`CorrectionLaw::stop_request`]), which keeps the partial results.

use crate::base::interrupt;
use crate::outside::wire::{self, Frame};
use crate::physics::correction::{CorrectionLaw, LawInput, Torques};
use std::io::{ErrorKind, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// How the rig keeps time with the client.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// As fast as the client answers.
    LockStep,
    /// Simulated time held to the wall clock; an answer later than `deadline_s` after its
    /// control instant is an overrun (the last torques held).
    Realtime { deadline_s: f64 },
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

/// Reads frames from a socket through a buffer, so that a read timeout never splits a frame.
pub struct FrameReader {
    buf: Vec<u8>,
    start: usize,
}

impl Default for FrameReader {
    fn default() -> Self {
        FrameReader { buf: Vec::with_capacity(4096), start: 0 }
    }
}

/// What one attempt to read a frame gave.
pub enum Read1 {
    Frame(Frame),
    /// Nothing complete before the socket's read timeout.
    Nothing,
    Closed,
    Bad(String),
}

impl FrameReader {
    /// The next frame: from the buffer if one is complete, else after one `read` of the socket
    /// (which waits at most its read timeout).
    pub fn next(&mut self, s: &mut TcpStream) -> Read1 {
        loop {
            match wire::decode(&self.buf[self.start..]) {
                Ok(Some((f, used))) => {
                    self.start += used;
                    if self.start == self.buf.len() {
                        self.buf.clear();
                        self.start = 0;
                    }
                    return Read1::Frame(f);
                }
                Ok(None) => {}
                Err(e) => return Read1::Bad(e.to_string()),
            }
            if self.start > 0 {
                self.buf.drain(..self.start);
                self.start = 0;
            }
            let mut chunk = [0u8; 4096];
            match s.read(&mut chunk) {
                Ok(0) => return Read1::Closed,
                Ok(n) => self.buf.extend_from_slice(&chunk[..n]),
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                    ) =>
                {
                    return Read1::Nothing;
                }
                Err(_) => return Read1::Closed,
            }
        }
    }
}

/// Lateness statistics (ms) by nearest rank.
pub fn percentile_ms(sorted_s: &[f64], q: f64) -> Option<f64> {
    if sorted_s.is_empty() {
        return None;
    }
    let rank = ((q * sorted_s.len() as f64).ceil() as usize).clamp(1, sorted_s.len());
    Some(sorted_s[rank - 1] * 1e3)
}

/// The lock-step law over one accepted connection (after the hello exchange).
pub struct LockStepLaw {
    stream: TcpStream,
    reader: FrameReader,
    name: String,
    client: String,
    peer: String,
    timestep_s: f64,
    pacing: Pacing,
    timeout_s: f64,
    sample: u64,
    held: Torques,
    /// Wall-clock origin: the instant t = 0 is due (realtime).
    origin: Option<Instant>,
    /// Seconds from the control instant (realtime) or from sending (lock-step) to the answer.
    lateness_s: Vec<f64>,
    answers: u64,
    overruns: u64,
    /// Control instants the rig itself reached after their deadline (realtime).
    rig_behind: u64,
    /// Control instants whose due time on the wall clock each sample had (realtime), for
    /// answers that come late.
    due: std::collections::VecDeque<(u64, Instant)>,
    last_heard: Instant,
    /// When the first observation went out and the last answer came (the exchange's span).
    first_sent: Option<Instant>,
    last_answer: Option<Instant>,
    failure: Option<(Cause, String)>,
    out: Vec<u8>,
    /// The scheduling the exchange runs under (realtime: SCHED_FIFO when the system allows).
    scheduling: String,
}

impl LockStepLaw {
    /// `client` is the name the client gave in its hello; `peer` its address.
    pub fn new(
        stream: TcpStream,
        reader: FrameReader,
        client: String,
        timestep_s: f64,
        pacing: Pacing,
        timeout_s: f64,
    ) -> LockStepLaw {
        let peer = stream.peer_addr().map(|a| a.to_string()).unwrap_or_else(|_| "?".into());
        // Short read timeouts: the law looks at the interrupt flag and its deadlines between them.
        let _ = stream.set_read_timeout(Some(Duration::from_millis(50)));
        LockStepLaw {
            stream,
            reader,
            name: "lock-step".into(),
            client,
            peer,
            timestep_s,
            pacing,
            timeout_s,
            sample: 0,
            held: Torques::default(),
            origin: None,
            lateness_s: Vec::new(),
            answers: 0,
            overruns: 0,
            rig_behind: 0,
            due: std::collections::VecDeque::new(),
            last_heard: Instant::now(),
            first_sent: None,
            last_answer: None,
            failure: None,
            out: Vec::with_capacity(512),
            scheduling: match pacing {
                Pacing::LockStep => "normal".into(),
                Pacing::Realtime { .. } => realtime_scheduling(),
            },
        }
    }

    fn fail(&mut self, cause: Cause, why: String) {
        if self.failure.is_none() {
            self.failure = Some((cause, why));
        }
    }

    fn observation(&self, i: &LawInput) -> wire::Observation {
        let s = i.state.copied().unwrap_or_default();
        wire::Observation {
            step: (i.t_s / self.timestep_s).round() as u64,
            sample: self.sample,
            t_s: i.t_s,
            dt_s: i.dt_s,
            reading_rad: i.reading_rad,
            raw_rad: i.raw_rad,
            h_n_m_s: i.h_n_m_s,
            alpha_rad: s.alpha_rad,
            beta_rad: s.beta_rad,
            outer_rad: s.outer_rad,
            inner_rad: s.inner_rad,
            pendulum_rad: s.pendulum_rad,
            spin_rate_rad_s: s.spin_rate_rad_s,
            vehicle_position_m: s.vehicle_position_m,
            vehicle_velocity_m_s: s.vehicle_velocity_m_s,
            deck_q: i.deck.q,
            deck_qd: i.deck.qd,
            deck_qdd: i.deck.qdd,
        }
    }

    /// Waits for the answer to sample `n`: its torques, or `None` (deadline, failure, signal).
    fn await_answer(
        &mut self,
        n: u64,
        sent: Instant,
        deadline: Option<Instant>,
    ) -> Option<Torques> {
        loop {
            if let Some(d) = deadline {
                // Wait no longer than the deadline (at least 0.1 ms: a zero timeout means none).
                let left = d
                    .saturating_duration_since(Instant::now())
                    .clamp(Duration::from_micros(100), Duration::from_millis(50));
                let _ = self.stream.set_read_timeout(Some(left));
            }
            match self.reader.next(&mut self.stream) {
                Read1::Frame(Frame::Torques(t)) => {
                    let now = Instant::now();
                    self.last_heard = now;
                    if !(t.outer_n_m.is_finite() && t.inner_n_m.is_finite()) {
                        self.fail(
                            Cause::Protocol,
                            format!(
                                "torques for sample {} are not finite: {} {}",
                                t.sample, t.outer_n_m, t.inner_n_m
                            ),
                        );
                        return None;
                    }
                    if t.sample > n {
                        self.fail(
                            Cause::Protocol,
                            format!(
                                "torques for sample {} before sample {} was answered",
                                t.sample, n
                            ),
                        );
                        return None;
                    }
                    // The due time of this answer's sample (realtime), else when it was sent.
                    while self.due.front().is_some_and(|&(k, _)| k < t.sample) {
                        self.due.pop_front();
                    }
                    let from = match self.due.front() {
                        Some(&(k, at)) if k == t.sample => at,
                        _ => sent,
                    };
                    self.lateness_s.push(now.saturating_duration_since(from).as_secs_f64());
                    self.answers += 1;
                    self.last_answer = Some(now);
                    if t.sample == n {
                        self.due.pop_front();
                        if deadline.is_some_and(|d| now > d) {
                            // Too late for its control instant: the last torques stay.
                            self.overruns += 1;
                            return None;
                        }
                        return Some(Torques { outer_n_m: t.outer_n_m, inner_n_m: t.inner_n_m });
                    }
                    // A late answer to an earlier sample: already counted as an overrun.
                }
                Read1::Frame(other) => {
                    self.fail(
                        Cause::Protocol,
                        format!("expected torques, got {}", kind_name(&other)),
                    );
                    return None;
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
                self.overruns += 1;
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
}

fn kind_name(f: &Frame) -> &'static str {
    match f {
        Frame::Hello(_) => "a hello",
        Frame::ClientHello(_) => "a client hello",
        Frame::Observation(_) => "an observation",
        Frame::Torques(_) => "torques",
        Frame::End(_) => "an end frame",
    }
}

/// Puts the calling thread (the run's) under SCHED_FIFO, priority 10, so that other work on the
/// machine does not delay its control instants; says what it got (normal scheduling, with
/// the reason, when the system refuses: that needs root or CAP_SYS_NICE).
fn realtime_scheduling() -> String {
    let param = libc::sched_param { sched_priority: 10 };
    // SAFETY: a valid sched_param for the calling thread (pid 0).
    if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
        "SCHED_FIFO 10".into()
    } else {
        format!("normal (SCHED_FIFO refused: {})", std::io::Error::last_os_error())
    }
}

/// Sleeps until `at` (the last 0.2 ms spun, for a sharp start).
fn sleep_until(at: Instant) {
    let spin = Duration::from_micros(200);
    let now = Instant::now();
    if at > now + spin {
        std::thread::sleep(at - now - spin);
    }
    while Instant::now() < at {
        std::hint::spin_loop();
    }
}

impl CorrectionLaw for LockStepLaw {
    fn name(&self) -> &str {
        &self.name
    }

    fn wants_state(&self) -> bool {
        true
    }

    fn torques(&mut self, input: &LawInput) -> Torques {
        if self.failure.is_some() {
            return self.held;
        }
        let n = self.sample;
        let deadline = match self.pacing {
            Pacing::LockStep => None,
            Pacing::Realtime { deadline_s } => {
                let origin = *self
                    .origin
                    .get_or_insert_with(|| Instant::now() - Duration::from_secs_f64(input.t_s));
                let due = origin + Duration::from_secs_f64(input.t_s);
                let deadline = due + Duration::from_secs_f64(deadline_s);
                if Instant::now() >= deadline {
                    self.rig_behind += 1;
                }
                sleep_until(due);
                self.due.push_back((n, due));
                Some(deadline)
            }
        };
        let obs = self.observation(input);
        self.out.clear();
        self.out.extend_from_slice(&wire::encode(&Frame::Observation(Box::new(obs))));
        let sent = Instant::now();
        self.first_sent.get_or_insert(sent);
        if self.stream.write_all(&self.out).is_err() {
            self.fail(Cause::Disconnected, format!("the connection broke at sample {n}"));
            return self.held;
        }
        self.sample += 1;
        if let Some(t) = self.await_answer(n, sent, deadline) {
            self.held = t;
        }
        self.held
    }

    fn stop_request(&self) -> Option<String> {
        self.failure.as_ref().map(|(c, why)| format!("outside controller {}: {why}", c.as_str()))
    }

    fn provenance(&self) -> Option<String> {
        Some(format!(
            "lock-step client \"{}\" at {} (protocol {})",
            self.client,
            self.peer,
            wire::VERSION
        ))
    }

    fn report(&self) -> Option<serde_json::Value> {
        let mut sorted = self.lateness_s.clone();
        sorted.sort_by(f64::total_cmp);
        let (realtime, deadline_ms) = match self.pacing {
            Pacing::LockStep => (false, None),
            Pacing::Realtime { deadline_s } => (true, Some(deadline_s * 1e3)),
        };
        let span_s = self
            .first_sent
            .zip(self.last_answer)
            .map(|(a, b)| b.saturating_duration_since(a).as_secs_f64());
        Some(serde_json::json!({
            "kind": "lock-step",
            "protocol_version": wire::VERSION,
            "client": self.client,
            "peer": self.peer,
            "realtime": realtime,
            "deadline_ms": deadline_ms,
            "control_periods": self.sample,
            "answers": self.answers,
            "overruns": self.overruns,
            "rig_behind_wall_clock": self.rig_behind,
            "scheduling": self.scheduling,
            "exchange_wall_s": span_s,
            "periods_per_s": span_s.filter(|&s| s > 0.0).map(|s| self.answers as f64 / s),
            "lateness_ms": {
                "p50": percentile_ms(&sorted, 0.5),
                "p99": percentile_ms(&sorted, 0.99),
                "max": sorted.last().map(|v| v * 1e3),
            },
            "ended": self.failure.as_ref().map(|(c, why)| serde_json::json!({"cause": c.as_str(), "reason": why})),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nearest rank: of 1..=100 ms the 50th and 99th values, and the one value of one.
    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(|i| i as f64 * 1e-3).collect();
        assert!((percentile_ms(&v, 0.5).unwrap() - 50.0).abs() < 1e-9);
        assert!((percentile_ms(&v, 0.99).unwrap() - 99.0).abs() < 1e-9);
        assert!((percentile_ms(&[2e-3], 0.99).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(percentile_ms(&[], 0.5), None);
    }
}
