//! The lock-step wire format, version [`VERSION`] (docs/lockstep.md): length-prefixed,
//! little-endian binary frames.
//!
//! Every frame is `u32 length` (bytes after this field), `u16 version`, `u16 kind`, then the
//! kind's payload: fixed-size fields (`u64` counters, IEEE-754 `f64`s) and, last, an optional
//! UTF-8 text that runs to the frame's end. Binary rather than JSON lines so that every float
//! crosses the socket bit for bit (a decimal round trip is exact only with a careful printer and
//! parser on both sides), the frames have fixed offsets a C client reads with `memcpy`, and a
//! malformed frame is found by its length and kind alone.
//!
//! This codec knows the frames every instrument shares (the client's hello, the end, the deck's
//! motion, a controller interface's hello, values and actuations). The kinds [`OWN_KINDS`] are
//! an instrument's own dialect's (`crate::instrument::dialect`): passed on as they came
//! ([`Frame::Own`]), their payloads checked and named by the dialect's [`OwnFrames`].
//!
//! [`decode`] never panics: any byte sequence is a frame, "need more bytes", or a [`WireError`].

use crate::motion::received::N_INPUTS;
use std::fmt;

/// Protocol version; a frame of another version is refused. Version 2 added the deck's motion
/// from the client ([`KIND_MOTION_REQUEST`], [`KIND_MOTION`]); version 3 the frames of any
/// instrument's controller interface ([`KIND_INTERFACE_HELLO`], [`KIND_VALUES`],
/// [`KIND_ACTUATIONS`]); the other frames are version 1's.
pub const VERSION: u16 = 3;
/// Largest frame accepted (bytes after the length field): a longer length is garbage.
pub const MAX_FRAME_BYTES: usize = 1 << 20;
/// `u32` length + `u16` version + `u16` kind.
pub const HEADER_BYTES: usize = 8;

/// Frame kinds.
pub const KIND_CLIENT_HELLO: u16 = 2;
pub const KIND_END: u16 = 5;
/// Version 2: the rig asks for the deck's motion (a scenario with `motion.source = "inputs"`),
/// the client answers with it.
pub const KIND_MOTION_REQUEST: u16 = 6;
pub const KIND_MOTION: u16 = 7;
/// Version 3: an instrument whose law is a vector law over its controller interface
/// (`crate::instrument::controller`): the rig's hello with the interface, the observations
/// each control instant, the client's actuations back.
pub const KIND_INTERFACE_HELLO: u16 = 8;
pub const KIND_VALUES: u16 = 9;
pub const KIND_ACTUATIONS: u16 = 10;
/// Version 1's kinds of an instrument's own dialect: its hello (rig → client), its observation
/// (rig → client, each control instant) and its answer (client → rig).
pub const OWN_KINDS: [u16; 3] = [1, 3, 4];
/// The kinds of this version, lowest and highest.
const KINDS: std::ops::RangeInclusive<u16> = 1..=KIND_ACTUATIONS;

/// An instrument's own frames (its dialect's, `crate::instrument::dialect`): the kinds of
/// [`OWN_KINDS`] it speaks, checked as they are read and named in messages.
pub trait OwnFrames: Sync {
    /// Whether `payload` is a frame of `kind` of the dialect: `Err` says why not (its size, its
    /// text).
    fn check(&self, kind: u16, payload: &[u8]) -> Result<(), WireError>;
    /// A kind's name in messages ("an observation"); `None` for a kind it does not speak.
    fn name(&self, kind: u16) -> Option<&'static str>;
    /// What the client answers each control instant, in messages ("torques"), and how many
    /// values an answer carries.
    fn answer_name(&self) -> &'static str;
    fn answer_values(&self) -> usize;
    /// A frame as the answer: its sample and values; `None` for a frame of another kind.
    fn answer(&self, kind: u16, payload: &[u8]) -> Option<(u64, Vec<f64>)>;
}

/// Rig → client, before the observation of each control instant of a scenario whose deck moves
/// as the client says (`motion.source = "inputs"`): the time the motion is wanted for (the
/// step's end, or with `motion.inputs_at = "start"` its start). Answered by [`Motion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionRequest {
    /// Request index, 0, 1, 2, …: the answer carries it back.
    pub request: u64,
    pub t_s: f64,
}

/// Client → rig: the ship's state at the time asked for — pitch, roll, heading, heave, the
/// vehicle's North and East position, each followed by its rate, in
/// [`crate::motion::received::INPUT_NAMES`]' order and units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub request: u64,
    pub t_s: f64,
    pub values: [f64; N_INPUTS],
}

/// Rig → client, once after the connection, for an instrument with a vector law
/// ([`KIND_INTERFACE_HELLO`]): the run's timing, how many observations and actuations a frame
/// carries, and as JSON the interface (its name, its signals' names, units and descriptions, in
/// order) and the resolved scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct InterfaceHello {
    pub timestep_s: f64,
    /// The control period (s): the instrument's law runs every step, so its timestep.
    pub control_period_s: f64,
    pub duration_s: f64,
    pub observations: u64,
    pub actuations: u64,
    /// `{"interface": {"name", "observations": [{"name", "unit", "description"}],
    /// "actuations": [...]}, "scenario": {...}}`.
    pub json: String,
}

/// Rig → client, once per control period of a vector law: the observations in the interface's
/// order ([`KIND_VALUES`]). Answered by [`Actuations`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Values {
    /// The rig step the control instant falls in.
    pub step: u64,
    /// Control-period index, 0, 1, 2, …: the answer carries it back.
    pub sample: u64,
    pub values: Vec<f64>,
}

/// Client → rig: the actuations for one control period, in the interface's order
/// ([`KIND_ACTUATIONS`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Actuations {
    pub sample: u64,
    pub values: Vec<f64>,
}

/// Rig → client, last: the exit code `rig serve` ends with and the run's summary JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    pub status: u32,
    pub summary_json: String,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    /// The client's name (for the provenance).
    ClientHello(String),
    End(End),
    MotionRequest(MotionRequest),
    Motion(Box<Motion>),
    InterfaceHello(InterfaceHello),
    Values(Values),
    Actuations(Actuations),
    /// A frame of an instrument's own dialect ([`OWN_KINDS`]): its kind and payload as they came.
    Own {
        kind: u16,
        payload: Vec<u8>,
    },
}

/// Why bytes are not a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum WireError {
    TooLong(usize),
    Version(u16),
    Kind(u16),
    /// The payload's size does not fit the kind.
    Size {
        kind: u16,
        bytes: usize,
    },
    Utf8(u16),
}

impl fmt::Display for WireError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WireError::TooLong(n) => {
                write!(f, "frame length {n} above the limit {MAX_FRAME_BYTES}")
            }
            WireError::Version(v) if *v < VERSION => write!(
                f,
                "protocol version {v}: an older client; this rig speaks version {VERSION}: \
                 version 2 added the deck's motion frames (kinds 6 and 7), version 3 the frames \
                 of any instrument's controller interface (kinds 8 to 10), the other frames \
                 unchanged: update the client's version field (docs/lockstep.md#versions)"
            ),
            WireError::Version(v) => write!(f, "protocol version {v}, this rig speaks {VERSION}"),
            WireError::Kind(k) => write!(f, "unknown frame kind {k}"),
            WireError::Size { kind, bytes } => {
                write!(f, "frame kind {kind} with a payload of {bytes} bytes")
            }
            WireError::Utf8(k) => write!(f, "frame kind {k}: text is not UTF-8"),
        }
    }
}

/// Payload bytes of each fixed-size kind.
pub const END_FIXED_BYTES: usize = 4;
pub const MOTION_REQUEST_BYTES: usize = 16;
pub const MOTION_BYTES: usize = 16 + N_INPUTS * 8;
pub const INTERFACE_HELLO_FIXED_BYTES: usize = 5 * 8;
/// The fixed part of a values or actuations frame (its counters), before its `f64`s.
pub const VALUES_FIXED_BYTES: usize = 16;
pub const ACTUATIONS_FIXED_BYTES: usize = 8;

/// `xs` appended to `v`, little-endian.
pub fn put(v: &mut Vec<u8>, xs: &[f64]) {
    for x in xs {
        v.extend_from_slice(&x.to_le_bytes());
    }
}

/// The head of a frame of `kind` into `v` (cleared first), its length left for [`finish`].
pub fn begin(kind: u16, v: &mut Vec<u8>) {
    v.clear();
    v.extend_from_slice(&[0; 4]);
    v.extend_from_slice(&VERSION.to_le_bytes());
    v.extend_from_slice(&kind.to_le_bytes());
}

/// The frame begun in `v` ([`begin`]) with its payload written: its length set.
pub fn finish(v: &mut [u8]) {
    let len = (v.len() - 4) as u32;
    v[..4].copy_from_slice(&len.to_le_bytes());
}

/// The bytes of a frame.
pub fn encode(f: &Frame) -> Vec<u8> {
    let mut v = Vec::new();
    encode_into(f, &mut v);
    v
}

/// The bytes of a frame, into `v` (cleared first): no allocation once `v` has room, so that
/// the paced loop sends every observation from one buffer.
pub fn encode_into(f: &Frame, v: &mut Vec<u8>) {
    let kind = match f {
        Frame::ClientHello(_) => KIND_CLIENT_HELLO,
        Frame::End(_) => KIND_END,
        Frame::MotionRequest(_) => KIND_MOTION_REQUEST,
        Frame::Motion(_) => KIND_MOTION,
        Frame::InterfaceHello(_) => KIND_INTERFACE_HELLO,
        Frame::Values(_) => KIND_VALUES,
        Frame::Actuations(_) => KIND_ACTUATIONS,
        Frame::Own { kind, .. } => *kind,
    };
    begin(kind, v);
    match f {
        Frame::ClientHello(name) => v.extend_from_slice(name.as_bytes()),
        Frame::End(e) => {
            v.extend_from_slice(&e.status.to_le_bytes());
            v.extend_from_slice(e.summary_json.as_bytes());
        }
        Frame::MotionRequest(m) => {
            v.extend_from_slice(&m.request.to_le_bytes());
            put(v, &[m.t_s]);
        }
        Frame::Motion(m) => {
            v.extend_from_slice(&m.request.to_le_bytes());
            put(v, &[m.t_s]);
            put(v, &m.values);
        }
        Frame::InterfaceHello(h) => {
            put(v, &[h.timestep_s, h.control_period_s, h.duration_s]);
            v.extend_from_slice(&h.observations.to_le_bytes());
            v.extend_from_slice(&h.actuations.to_le_bytes());
            v.extend_from_slice(h.json.as_bytes());
        }
        Frame::Values(o) => values_payload(o.step, o.sample, &o.values, v),
        Frame::Actuations(a) => {
            v.extend_from_slice(&a.sample.to_le_bytes());
            put(v, &a.values);
        }
        Frame::Own { payload, .. } => v.extend_from_slice(payload),
    }
    finish(v);
}

/// A values frame's bytes into `v` (cleared first), from the observations as they are.
pub fn encode_values_into(step: u64, sample: u64, values: &[f64], v: &mut Vec<u8>) {
    v.clear();
    v.extend_from_slice(&((4 + VALUES_FIXED_BYTES + 8 * values.len()) as u32).to_le_bytes());
    v.extend_from_slice(&VERSION.to_le_bytes());
    v.extend_from_slice(&KIND_VALUES.to_le_bytes());
    values_payload(step, sample, values, v);
}

fn values_payload(step: u64, sample: u64, values: &[f64], v: &mut Vec<u8>) {
    v.extend_from_slice(&step.to_le_bytes());
    v.extend_from_slice(&sample.to_le_bytes());
    put(v, values);
}

/// Reads little-endian fields in order from a payload whose size was checked.
pub struct Fields<'a>(pub &'a [u8]);

impl Fields<'_> {
    pub fn u64(&mut self) -> u64 {
        let (a, b) = self.0.split_at(8);
        self.0 = b;
        u64::from_le_bytes(a.try_into().expect("8 bytes"))
    }
    pub fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
    pub fn arr<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.f64())
    }
    /// The rest, as `f64`s (its length a multiple of 8, checked).
    pub fn rest(&mut self) -> Vec<f64> {
        (0..self.0.len() / 8).map(|_| self.f64()).collect()
    }
}

/// The text of a frame of `kind`: `Err` when it is not UTF-8.
pub fn text(kind: u16, b: &[u8]) -> Result<String, WireError> {
    String::from_utf8(b.to_vec()).map_err(|_| WireError::Utf8(kind))
}

/// The first frame of `buf`: `Ok(Some((frame, bytes used)))`, `Ok(None)` when more bytes are
/// needed, or why the bytes are not a frame of this version. A frame of [`OWN_KINDS`] is
/// checked by `own`, the dialect spoken (unchecked without one).
pub fn decode(
    buf: &[u8],
    own: Option<&dyn OwnFrames>,
) -> Result<Option<(Frame, usize)>, WireError> {
    if buf.len() < 4 {
        return Ok(None);
    }
    let len = u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as usize;
    if len > MAX_FRAME_BYTES {
        return Err(WireError::TooLong(len));
    }
    if len < 4 {
        return Err(WireError::Size { kind: 0, bytes: len });
    }
    if buf.len() < 4 + len {
        // Version and kind are checked as soon as they are here: garbage fails early.
        if buf.len() >= HEADER_BYTES {
            check_header(buf)?;
        }
        return Ok(None);
    }
    let kind = check_header(buf)?;
    let payload = &buf[HEADER_BYTES..4 + len];
    let size = |want: bool| {
        if want { Ok(()) } else { Err(WireError::Size { kind, bytes: payload.len() }) }
    };
    let mut r = Fields(payload);
    let f = match kind {
        KIND_CLIENT_HELLO => Frame::ClientHello(text(kind, payload)?),
        KIND_END => {
            size(payload.len() >= END_FIXED_BYTES)?;
            let status = u32::from_le_bytes(payload[..4].try_into().expect("4 bytes"));
            Frame::End(End { status, summary_json: text(kind, &payload[4..])? })
        }
        KIND_MOTION_REQUEST => {
            size(payload.len() == MOTION_REQUEST_BYTES)?;
            Frame::MotionRequest(MotionRequest { request: r.u64(), t_s: r.f64() })
        }
        KIND_MOTION => {
            size(payload.len() == MOTION_BYTES)?;
            Frame::Motion(Box::new(Motion { request: r.u64(), t_s: r.f64(), values: r.arr() }))
        }
        KIND_INTERFACE_HELLO => {
            size(payload.len() >= INTERFACE_HELLO_FIXED_BYTES)?;
            let [timestep_s, control_period_s, duration_s] = r.arr::<3>();
            let (observations, actuations) = (r.u64(), r.u64());
            let json = text(kind, &payload[INTERFACE_HELLO_FIXED_BYTES..])?;
            Frame::InterfaceHello(InterfaceHello {
                timestep_s,
                control_period_s,
                duration_s,
                observations,
                actuations,
                json,
            })
        }
        KIND_VALUES => {
            let n = payload.len().wrapping_sub(VALUES_FIXED_BYTES);
            size(payload.len() >= VALUES_FIXED_BYTES && n.is_multiple_of(8))?;
            Frame::Values(Values { step: r.u64(), sample: r.u64(), values: r.rest() })
        }
        KIND_ACTUATIONS => {
            let n = payload.len().wrapping_sub(ACTUATIONS_FIXED_BYTES);
            size(payload.len() >= ACTUATIONS_FIXED_BYTES && n.is_multiple_of(8))?;
            Frame::Actuations(Actuations { sample: r.u64(), values: r.rest() })
        }
        k if OWN_KINDS.contains(&k) => {
            if let Some(own) = own {
                own.check(k, payload)?;
            }
            Frame::Own { kind: k, payload: payload.to_vec() }
        }
        k => return Err(WireError::Kind(k)),
    };
    Ok(Some((f, 4 + len)))
}

fn check_header(buf: &[u8]) -> Result<u16, WireError> {
    let version = u16::from_le_bytes([buf[4], buf[5]]);
    if version != VERSION {
        return Err(WireError::Version(version));
    }
    let kind = u16::from_le_bytes([buf[6], buf[7]]);
    if !KINDS.contains(&kind) {
        return Err(WireError::Kind(kind));
    }
    Ok(kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame of `kind` around any payload.
    fn frame(kind: u16, payload: &[u8]) -> Vec<u8> {
        let mut v = ((4 + payload.len()) as u32).to_le_bytes().to_vec();
        v.extend_from_slice(&VERSION.to_le_bytes());
        v.extend_from_slice(&kind.to_le_bytes());
        v.extend_from_slice(payload);
        v
    }

    /// Every kind survives encode → decode bit for bit, also split byte by byte.
    #[test]
    fn frames_round_trip() {
        let frames = [
            Frame::ClientHello("client ü".into()),
            Frame::End(End { status: 4, summary_json: "{}".into() }),
            Frame::MotionRequest(MotionRequest { request: 9, t_s: 0.02 }),
            Frame::Motion(Box::new(Motion {
                request: 9,
                t_s: 0.02,
                values: std::array::from_fn(|i| (i as f64 - 5.5) / 7.0),
            })),
            Frame::InterfaceHello(InterfaceHello {
                timestep_s: 0.005,
                control_period_s: 0.005,
                duration_s: 120.0,
                observations: 7,
                actuations: 2,
                json: "{\"interface\":{}}".into(),
            }),
            Frame::Values(Values { step: 4, sample: 4, values: vec![0.02, -1e-300, f64::NAN] }),
            Frame::Actuations(Actuations { sample: 4, values: vec![-3.5, 0.0] }),
            Frame::Actuations(Actuations { sample: 5, values: vec![] }),
            Frame::Own { kind: OWN_KINDS[2], payload: vec![1, 2, 3] },
        ];
        for f in &frames {
            let bytes = encode(f);
            for cut in 0..bytes.len() {
                assert_eq!(decode(&bytes[..cut], None), Ok(None), "{f:?} cut at {cut}");
            }
            let (g, used) = decode(&bytes, None).unwrap().unwrap();
            assert_eq!(used, bytes.len());
            // NaN != NaN: compare the encodings.
            assert_eq!(encode(&g), bytes);
        }
        // The motion's: request at 0, t at 8, the East velocity (the last input) at 16 + 88.
        let m = encode(&frames[3]);
        assert_eq!(m.len(), HEADER_BYTES + MOTION_BYTES);
        let at = |off: usize| f64::from_le_bytes(m[8 + off..16 + off].try_into().unwrap());
        assert_eq!((at(8), at(104)), (0.02, 5.5 / 7.0));
        // A values frame: step at 0, sample at 8, the observations from 16; its reused buffer.
        let mut w = vec![0x55; 9];
        encode_values_into(4, 4, &[0.02, -1e-300, f64::NAN], &mut w);
        assert_eq!(w, encode(&frames[5]));
        assert_eq!(w.len(), HEADER_BYTES + VALUES_FIXED_BYTES + 3 * 8);
    }

    /// A values or actuations frame whose `f64`s do not come whole is a size error.
    #[test]
    fn vector_frames_come_in_whole_numbers() {
        for (kind, fixed) in [(KIND_VALUES, VALUES_FIXED_BYTES), (KIND_ACTUATIONS, 8)] {
            for bad in [fixed - 1, fixed + 7, fixed + 9] {
                assert_eq!(
                    decode(&frame(kind, &vec![0; bad]), None),
                    Err(WireError::Size { kind, bytes: bad })
                );
            }
            assert!(decode(&frame(kind, &vec![0; fixed + 16]), None).unwrap().is_some());
        }
    }

    /// A dialect's frame is checked by the dialect spoken, and passed on unchecked without one.
    #[test]
    fn own_frames_are_the_dialects_to_check() {
        struct Sixteen;
        impl OwnFrames for Sixteen {
            fn check(&self, kind: u16, payload: &[u8]) -> Result<(), WireError> {
                let bytes = payload.len();
                if bytes == 16 { Ok(()) } else { Err(WireError::Size { kind, bytes }) }
            }
            fn name(&self, _: u16) -> Option<&'static str> {
                None
            }
            fn answer_name(&self) -> &'static str {
                "sixteen"
            }
            fn answer_values(&self) -> usize {
                0
            }
            fn answer(&self, _: u16, _: &[u8]) -> Option<(u64, Vec<f64>)> {
                None
            }
        }
        let short = frame(OWN_KINDS[1], &[0; 15]);
        assert_eq!(decode(&short, Some(&Sixteen)), Err(WireError::Size { kind: 3, bytes: 15 }));
        assert!(matches!(decode(&short, None), Ok(Some((Frame::Own { kind: 3, .. }, 23)))));
        assert!(decode(&frame(OWN_KINDS[1], &[0; 16]), Some(&Sixteen)).unwrap().is_some());
    }

    /// Bad versions, kinds, sizes and lengths are named errors, found from the header alone.
    #[test]
    fn garbage_is_refused() {
        let mut t = encode(&Frame::MotionRequest(MotionRequest { request: 0, t_s: 0.0 }));
        t[4] = 9;
        assert_eq!(decode(&t[..HEADER_BYTES], None), Err(WireError::Version(9)));
        // A version-1 client is told what changed.
        t[4] = 1;
        let old = decode(&t, None).unwrap_err().to_string();
        assert!(
            old.contains("protocol version 1: an older client")
                && old.contains("kinds 6 and 7")
                && old.contains("kinds 8 to 10"),
            "{old}"
        );
        let mut k = encode(&Frame::ClientHello(String::new()));
        k[6] = 77;
        assert_eq!(decode(&k, None), Err(WireError::Kind(77)));
        k[6] = 0;
        assert_eq!(decode(&k, None), Err(WireError::Kind(0)));
        assert!(matches!(decode(&[0xff, 0xff, 0xff, 0xff], None), Err(WireError::TooLong(_))));
        let short = frame(KIND_MOTION_REQUEST, &[0; 15]);
        assert_eq!(
            decode(&short, None),
            Err(WireError::Size { kind: KIND_MOTION_REQUEST, bytes: 15 })
        );
        assert_eq!(
            decode(&frame(KIND_CLIENT_HELLO, &[0xff]), None),
            Err(WireError::Utf8(KIND_CLIENT_HELLO))
        );
    }

    /// No byte sequence panics: 20 000 random buffers (random lengths, and valid headers with
    /// random payloads) decode to a frame, "more", or an error.
    #[test]
    fn random_bytes_never_panic() {
        let mut g = crate::base::rng::SplitMix64::new(25);
        for i in 0..20_000 {
            let n = (g.next_u64() % 300) as usize;
            let mut b: Vec<u8> = (0..n).map(|_| g.next_u64() as u8).collect();
            if i % 2 == 0 && n >= HEADER_BYTES {
                b[..4].copy_from_slice(&((n - 4) as u32).to_le_bytes());
                b[4..6].copy_from_slice(&VERSION.to_le_bytes());
                b[6..8].copy_from_slice(&(1 + (g.next_u64() % 10) as u16).to_le_bytes());
            }
            let _ = decode(&b, None);
        }
    }
}
