//! The client's connection to `rig serve`: frames read through a buffer ([`FrameReader`]), and
//! the connection's start — accepting the one client and exchanging the hellos — as a state
//! polled without waiting ([`Pending::poll`]: once per control instant while the plant
//! free-runs) or waited for ([`wait_for_client`]: before a run that starts with its client).

use crate::base::interrupt;
use crate::transport::wire::{self, Frame, OwnFrames};
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::{Duration, Instant};

/// Reads frames from a socket through a buffer, so that a read timeout never splits a frame;
/// an instrument's own frames checked by its dialect's [`OwnFrames`], if it speaks one.
pub struct FrameReader {
    buf: Vec<u8>,
    start: usize,
    own: Option<&'static dyn OwnFrames>,
}

impl FrameReader {
    pub fn new(own: Option<&'static dyn OwnFrames>) -> FrameReader {
        FrameReader { buf: Vec::with_capacity(4096), start: 0, own }
    }
}

/// What one attempt to read a frame gave.
pub enum Read1 {
    Frame(Frame),
    /// Nothing complete before the socket's read timeout (or at once, on a non-blocking one).
    Nothing,
    Closed,
    Bad(String),
}

impl FrameReader {
    /// The next frame: from the buffer if one is complete, else after one `read` of the socket
    /// (which waits at most its read timeout).
    pub fn next(&mut self, s: &mut TcpStream) -> Read1 {
        loop {
            match wire::decode(&self.buf[self.start..], self.own) {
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

/// A client whose hello has come: the connection, its reader, the name it gave.
pub struct Greeted {
    pub stream: TcpStream,
    pub reader: FrameReader,
    pub client: String,
}

/// The connection's start, one step at a time.
pub enum Pending {
    /// No client yet.
    Listening(TcpListener),
    /// Connected, the rig's hello sent; the client's not yet in.
    Greeting { stream: TcpStream, reader: FrameReader, since: Instant },
    /// Handed over (or failed): nothing more to do.
    Done,
}

impl Pending {
    /// One look at the connection, without waiting: the client once its hello is in, `None`
    /// while there is none yet, or why the client failed (a connection that broke, a first
    /// frame that is not its hello, no hello within `hello_timeout_s` of connecting). `own`:
    /// the instrument's own frames, if it speaks a dialect of its own.
    pub fn poll(
        &mut self,
        hello: &[u8],
        own: Option<&'static dyn OwnFrames>,
        hello_timeout_s: f64,
    ) -> Result<Option<Greeted>, String> {
        if let Pending::Listening(listener) = self {
            let _ = listener.set_nonblocking(true);
            match listener.accept() {
                Ok((stream, _)) => {
                    let mut stream = stream;
                    set_up(&stream)
                        .and_then(|()| stream.write_all(hello))
                        .and_then(|()| stream.set_nonblocking(true))
                        .map_err(|e| format!("the client's connection, before the hellos: {e}"))?;
                    *self = Pending::Greeting {
                        stream,
                        reader: FrameReader::new(own),
                        since: Instant::now(),
                    };
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(None),
                Err(e) => return Err(format!("accepting the client: {e}")),
            }
        }
        let Pending::Greeting { stream, reader, since } = self else { return Ok(None) };
        let failed = |why: String| Err(why);
        match reader.next(stream) {
            Read1::Frame(Frame::ClientHello(client)) => {
                let Pending::Greeting { stream, reader, .. } =
                    std::mem::replace(self, Pending::Done)
                else {
                    unreachable!("greeting")
                };
                stream
                    .set_nonblocking(false)
                    .map_err(|e| format!("the client's connection, after the hellos: {e}"))?;
                Ok(Some(Greeted { stream, reader, client }))
            }
            Read1::Frame(_) => failed("the client's first frame is not its hello (kind 2)".into()),
            Read1::Bad(why) => failed(format!("the client's hello: {why}")),
            Read1::Closed => failed("the client closed the connection before its hello".into()),
            Read1::Nothing if since.elapsed().as_secs_f64() > hello_timeout_s => {
                failed(format!("no hello from the client within --timeout-s {hello_timeout_s} s"))
            }
            Read1::Nothing => Ok(None),
        }
    }
}

/// A connection's set-up: TCP_NODELAY (each frame leaves at once instead of waiting, by Nagle's
/// algorithm, for the acknowledgement of the one before: in a lock-step exchange that wait is
/// the peer's delayed ACK, up to 40 ms) and short read timeouts (the rig looks at its deadlines
/// and the interrupt flag between them).
pub fn set_up(stream: &TcpStream) -> std::io::Result<()> {
    stream.set_nodelay(true)?;
    stream.set_read_timeout(Some(Duration::from_millis(50)))
}

/// Why [`wait_for_client`] ended without one.
#[derive(Debug)]
pub enum NoClient {
    /// SIGINT or SIGTERM (the signal's number).
    Signal(i32),
    /// The client failed before its hello was in.
    Failed(String),
}

/// Waits for one client and its hello (as long as it takes to connect, `hello_timeout_s` for
/// the hello), looking at the interrupt flag in between; `own` as [`Pending::poll`].
pub fn wait_for_client(
    listener: TcpListener,
    hello: &[u8],
    own: Option<&'static dyn OwnFrames>,
    hello_timeout_s: f64,
) -> Result<Greeted, NoClient> {
    let mut pending = Pending::Listening(listener);
    loop {
        match pending.poll(hello, own, hello_timeout_s) {
            Ok(Some(g)) => return Ok(g),
            Ok(None) => {}
            Err(why) => return Err(NoClient::Failed(why)),
        }
        if let Some(sig) = interrupt::requested() {
            return Err(NoClient::Signal(sig));
        }
        std::thread::sleep(Duration::from_millis(match pending {
            Pending::Listening(_) => 20,
            _ => 1,
        }));
    }
}
