//! The directional gyro's own frames on the lock-step wire (docs/lockstep.md): the rig's hello
//! with H and the gains ([`Hello`], kind 1), the observation of each control instant with the
//! law's state ([`Observation`], kind 3), and the client's correction torques ([`Torques`],
//! kind 4) — version 1's frames, which the shared codec (`crate::transport::wire`) passes on as
//! its own kinds, checked and named here ([`FRAMES`]).

use crate::instruments::directional_gyro::physics::correction::LawState;
use crate::transport::wire::{self, Fields, Frame, OwnFrames, WireError};

pub const KIND_HELLO: u16 = wire::OWN_KINDS[0];
pub const KIND_OBSERVATION: u16 = wire::OWN_KINDS[1];
pub const KIND_TORQUES: u16 = wire::OWN_KINDS[2];

/// Rig → client, once after the connection: the run's timing, gains and resolved scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Hello {
    pub timestep_s: f64,
    /// The control period (s): `1/correction.sample_hz`, or the timestep.
    pub control_period_s: f64,
    pub duration_s: f64,
    pub h_n_m_s: f64,
    /// The scenario's ε = k/H (1/s) and k_i/H (1/s²), for a client that applies its law.
    pub epsilon_per_s: f64,
    pub integral_gain_per_s2: f64,
    /// Torque limit per axis (N·m), NaN: none.
    pub max_torque_n_m: f64,
    /// The resolved scenario as JSON.
    pub scenario_json: String,
}

/// Rig → client, once per control period: what the law sees. Answered by [`Torques`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Observation {
    /// Rig step index of the control instant (t = step·timestep).
    pub step: u64,
    /// Control-period index, 0, 1, 2, …: the answer carries it back.
    pub sample: u64,
    pub t_s: f64,
    /// Time since the previous control instant (s).
    pub dt_s: f64,
    /// The sensor reading after bias, noise and resolution, and before them (rad).
    pub reading_rad: f64,
    pub raw_rad: f64,
    pub h_n_m_s: f64,
    /// α, β, the gimbals, the pendulum, the spin and the vehicle, on the wire in the order of
    /// [`LawState`]'s fields ([`STATE_F64S`] numbers).
    pub state: LawState,
    /// The six deck joints (East, North, Up slides; yaw, pitch, roll hinges) at mid-step:
    /// positions, rates, accelerations.
    pub deck_q: [f64; 6],
    pub deck_qd: [f64; 6],
    pub deck_qdd: [f64; 6],
}

/// [`LawState`] as it crosses the wire, field by field in declaration order.
pub const STATE_F64S: usize = 12;

fn state_of(v: [f64; STATE_F64S]) -> LawState {
    LawState {
        alpha_rad: v[0],
        beta_rad: v[1],
        outer_rad: v[2],
        inner_rad: v[3],
        pendulum_rad: v[4],
        spin_rate_rad_s: v[5],
        vehicle_position_m: [v[6], v[7], v[8]],
        vehicle_velocity_m_s: [v[9], v[10], v[11]],
    }
}

/// Client → rig: the torques for one control period (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torques {
    pub sample: u64,
    pub outer_n_m: f64,
    pub inner_n_m: f64,
}

/// One of the directional gyro's frames.
#[derive(Debug, Clone, PartialEq)]
pub enum GyroFrame {
    Hello(Hello),
    Observation(Box<Observation>),
    Torques(Torques),
}

const OBS_F64S: usize = 5 + STATE_F64S + 18;
/// Payload bytes of each kind (the hello's before its text).
pub const HELLO_FIXED_BYTES: usize = 7 * 8;
pub const OBSERVATION_BYTES: usize = 16 + OBS_F64S * 8;
pub const TORQUES_BYTES: usize = 24;

/// The bytes of a frame.
pub fn encode(f: &GyroFrame) -> Vec<u8> {
    let mut v = Vec::new();
    match f {
        GyroFrame::Hello(h) => {
            wire::begin(KIND_HELLO, &mut v);
            wire::put(&mut v, &h.fixed());
            v.extend_from_slice(h.scenario_json.as_bytes());
            wire::finish(&mut v);
        }
        GyroFrame::Observation(o) => encode_observation_into(o, &mut v),
        GyroFrame::Torques(t) => {
            wire::begin(KIND_TORQUES, &mut v);
            v.extend_from_slice(&t.sample.to_le_bytes());
            wire::put(&mut v, &[t.outer_n_m, t.inner_n_m]);
            wire::finish(&mut v);
        }
    }
    v
}

/// An observation frame's bytes into `v` (cleared first): no allocation once `v` has room, so
/// that the paced loop sends every observation from one buffer.
pub fn encode_observation_into(o: &Observation, v: &mut Vec<u8>) {
    wire::begin(KIND_OBSERVATION, v);
    v.extend_from_slice(&o.step.to_le_bytes());
    v.extend_from_slice(&o.sample.to_le_bytes());
    wire::put(v, &[o.t_s, o.dt_s, o.reading_rad, o.raw_rad, o.h_n_m_s]);
    let st = &o.state;
    wire::put(v, &[st.alpha_rad, st.beta_rad, st.outer_rad, st.inner_rad, st.pendulum_rad]);
    wire::put(v, &[st.spin_rate_rad_s]);
    wire::put(v, &st.vehicle_position_m);
    wire::put(v, &st.vehicle_velocity_m_s);
    wire::put(v, &o.deck_q);
    wire::put(v, &o.deck_qd);
    wire::put(v, &o.deck_qdd);
    wire::finish(v);
}

impl Hello {
    /// The fixed-size fields in their order on the wire.
    fn fixed(&self) -> [f64; 7] {
        [
            self.timestep_s,
            self.control_period_s,
            self.duration_s,
            self.h_n_m_s,
            self.epsilon_per_s,
            self.integral_gain_per_s2,
            self.max_torque_n_m,
        ]
    }

    fn of_fixed(f: [f64; 7], scenario_json: String) -> Hello {
        Hello {
            timestep_s: f[0],
            control_period_s: f[1],
            duration_s: f[2],
            h_n_m_s: f[3],
            epsilon_per_s: f[4],
            integral_gain_per_s2: f[5],
            max_torque_n_m: f[6],
            scenario_json,
        }
    }
}

/// The frame of `kind` with `payload`, or why it is none of the gyro's (its kind, its size, its
/// text).
pub fn decode(kind: u16, payload: &[u8]) -> Result<GyroFrame, WireError> {
    let size = |want: bool| {
        if want { Ok(()) } else { Err(WireError::Size { kind, bytes: payload.len() }) }
    };
    let mut r = Fields(payload);
    Ok(match kind {
        KIND_HELLO => {
            size(payload.len() >= HELLO_FIXED_BYTES)?;
            let scenario_json = wire::text(kind, &payload[HELLO_FIXED_BYTES..])?;
            GyroFrame::Hello(Hello::of_fixed(r.arr(), scenario_json))
        }
        KIND_OBSERVATION => {
            size(payload.len() == OBSERVATION_BYTES)?;
            let (step, sample) = (r.u64(), r.u64());
            let [t_s, dt_s, reading_rad, raw_rad, h_n_m_s] = r.arr::<5>();
            GyroFrame::Observation(Box::new(Observation {
                step,
                sample,
                t_s,
                dt_s,
                reading_rad,
                raw_rad,
                h_n_m_s,
                state: state_of(r.arr()),
                deck_q: r.arr(),
                deck_qd: r.arr(),
                deck_qdd: r.arr(),
            }))
        }
        KIND_TORQUES => {
            size(payload.len() == TORQUES_BYTES)?;
            GyroFrame::Torques(Torques { sample: r.u64(), outer_n_m: r.f64(), inner_n_m: r.f64() })
        }
        k => return Err(WireError::Kind(k)),
    })
}

/// A decoded frame as one of the gyro's, if it is one (and well formed).
pub fn of(f: &Frame) -> Option<GyroFrame> {
    match f {
        Frame::Own { kind, payload } => decode(*kind, payload).ok(),
        _ => None,
    }
}

/// The gyro's frames as the shared codec checks and names them.
pub struct Frames;

/// [`Frames`], for the shared codec and the lock-step law.
pub static FRAMES: Frames = Frames;

impl OwnFrames for Frames {
    fn check(&self, kind: u16, payload: &[u8]) -> Result<(), WireError> {
        decode(kind, payload).map(|_| ())
    }

    fn name(&self, kind: u16) -> Option<&'static str> {
        match kind {
            KIND_HELLO => Some("a hello"),
            KIND_OBSERVATION => Some("an observation"),
            KIND_TORQUES => Some("torques"),
            _ => None,
        }
    }

    fn answer_name(&self) -> &'static str {
        "torques"
    }

    fn answer_values(&self) -> usize {
        2
    }

    /// The torques, outer then inner.
    fn answer(&self, kind: u16, payload: &[u8]) -> Option<(u64, Vec<f64>)> {
        match decode(kind, payload) {
            Ok(GyroFrame::Torques(t)) => Some((t.sample, vec![t.outer_n_m, t.inner_n_m])),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::wire::{HEADER_BYTES, VERSION};

    /// A frame of `kind` around any payload, as the shared codec writes one.
    fn frame(kind: u16, payload: &[u8]) -> Vec<u8> {
        wire::encode(&Frame::Own { kind, payload: payload.to_vec() })
    }

    /// Every kind survives encode → the shared decode → decode bit for bit, also split byte by
    /// byte; the observation's offsets are docs/lockstep.md's table's.
    #[test]
    fn frames_round_trip() {
        let mut o = Observation {
            step: 7,
            sample: 3,
            t_s: 0.1,
            reading_rad: -1.5e-300,
            ..Observation::default()
        };
        o.state.alpha_rad = f64::MIN_POSITIVE;
        o.state.vehicle_velocity_m_s[2] = -7.0;
        o.deck_qdd[5] = 1.0 / 3.0;
        let frames = [
            GyroFrame::Hello(Hello {
                timestep_s: 1.0 / 300.0,
                control_period_s: 0.1,
                duration_s: 300.0,
                h_n_m_s: 0.05,
                epsilon_per_s: 0.1,
                integral_gain_per_s2: 0.0,
                max_torque_n_m: f64::NAN,
                scenario_json: "{\"name\":\"π\"}".into(),
            }),
            GyroFrame::Observation(Box::new(o)),
            GyroFrame::Torques(Torques { sample: 3, outer_n_m: -2.5e-6, inner_n_m: 0.0 }),
        ];
        for f in &frames {
            let bytes = encode(f);
            for cut in 0..bytes.len() {
                assert_eq!(wire::decode(&bytes[..cut], Some(&FRAMES)), Ok(None), "cut at {cut}");
            }
            let (g, used) = wire::decode(&bytes, Some(&FRAMES)).unwrap().unwrap();
            assert_eq!(used, bytes.len());
            // NaN != NaN: compare the encodings, through the shared codec's too.
            assert_eq!(wire::encode(&g), bytes);
            assert_eq!(encode(&of(&g).expect("a gyro frame")), bytes);
        }
        assert_eq!(encode(&frames[2]).len(), HEADER_BYTES + TORQUES_BYTES);
        // The paced loop's encoder writes the same bytes into a buffer it reuses.
        let mut v = vec![0xaa; 3];
        encode_observation_into(&o, &mut v);
        assert_eq!(v, encode(&frames[1]));
        // Offsets of docs/lockstep.md's table (payload offset + the 8-byte header): α at 56,
        // the vehicle's Up velocity at 128 + 16, the deck's last acceleration at 248 + 40.
        let at = |off: usize| f64::from_le_bytes(v[8 + off..16 + off].try_into().unwrap());
        assert_eq!(at(56), f64::MIN_POSITIVE);
        assert_eq!(at(144), -7.0);
        assert_eq!(at(288), 1.0 / 3.0);
        // The torques as the answer: its sample and values, outer then inner.
        let t = encode(&frames[2]);
        assert_eq!(FRAMES.answer(KIND_TORQUES, &t[HEADER_BYTES..]), Some((3, vec![-2.5e-6, 0.0])));
        assert_eq!(FRAMES.answer(KIND_OBSERVATION, &v[HEADER_BYTES..]), None);
    }

    /// A frame of the gyro's of the wrong size, or with a text that is not UTF-8, is refused as
    /// it is read.
    #[test]
    fn malformed_frames_are_refused() {
        let short = frame(KIND_TORQUES, &[0; 23]);
        assert_eq!(
            wire::decode(&short, Some(&FRAMES)),
            Err(WireError::Size { kind: KIND_TORQUES, bytes: 23 })
        );
        let long = frame(KIND_OBSERVATION, &[0; OBSERVATION_BYTES + 8]);
        assert!(matches!(wire::decode(&long, Some(&FRAMES)), Err(WireError::Size { .. })));
        let mut hello = vec![0; HELLO_FIXED_BYTES];
        hello.push(0xff);
        assert_eq!(
            wire::decode(&frame(KIND_HELLO, &hello), Some(&FRAMES)),
            Err(WireError::Utf8(KIND_HELLO))
        );
    }

    /// No byte sequence panics through the gyro's dialect: 20 000 random buffers with valid
    /// headers of its kinds and random payloads.
    #[test]
    fn random_bytes_never_panic() {
        let mut g = crate::base::rng::SplitMix64::new(26);
        for _ in 0..20_000 {
            let n = HEADER_BYTES + (g.next_u64() % 400) as usize;
            let mut b: Vec<u8> = (0..n).map(|_| g.next_u64() as u8).collect();
            b[..4].copy_from_slice(&((n - 4) as u32).to_le_bytes());
            b[4..6].copy_from_slice(&VERSION.to_le_bytes());
            let kind = wire::OWN_KINDS[(g.next_u64() % 3) as usize];
            b[6..8].copy_from_slice(&kind.to_le_bytes());
            let _ = wire::decode(&b, Some(&FRAMES));
        }
    }
}
