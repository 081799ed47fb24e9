//! The deck's prescribed trajectory: pitch, roll, heave and heading about the rolling centre.
//!
//! Joint order everywhere in the rig: `[east, north, up, yaw, pitch, roll]` (the MJCF chain).
//! Attitude of the deck in the level frame (ENU): `R = Rz(−ψ)·Rx(θ)·Ry(φ)` — heading ψ
//! clockwise from North, pitch θ bow up about the ship's starboard axis, roll φ starboard down
//! about the bow axis (SPEC §2). Paper's law: `θ = θ_m sin σt`, `φ = φ_m sin(σt + Δ)`.

use crate::scenario::Scenario;
use crate::units::rad;
use nalgebra::{Rotation3, Vector3};

/// Number of driven deck joints.
pub const N_DECK: usize = 6;
pub const EAST: usize = 0;
pub const NORTH: usize = 1;
pub const UP: usize = 2;
pub const YAW: usize = 3;
pub const PITCH: usize = 4;
pub const ROLL: usize = 5;

/// Desired joint positions, velocities and accelerations of the deck chain at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DeckState {
    pub q: [f64; N_DECK],
    pub qd: [f64; N_DECK],
    pub qdd: [f64; N_DECK],
}

/// A sinusoid `a·sin(σt + φ0)` with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    pub freq_rad_s: f64,
    pub phase_rad: f64,
}

impl Harmonic {
    /// (value, first derivative, second derivative) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let arg = self.freq_rad_s * t + self.phase_rad;
        let (s, c) = arg.sin_cos();
        let a = self.amplitude;
        let w = self.freq_rad_s;
        (a * s, a * w * c, -a * w * w * s)
    }
}

/// Speed along the heading: initial speed plus piecewise-constant accelerations.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpeedProfile {
    pub initial_speed_m_s: f64,
    /// (start time, acceleration) sorted by time; each lasts until the next.
    pub segments: Vec<(f64, f64)>,
}

impl SpeedProfile {
    /// (distance, speed, acceleration) along the track at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (mut s, mut v, mut a, mut t_prev) = (0.0, self.initial_speed_m_s, 0.0, 0.0);
        for &(ts, acc) in &self.segments {
            if ts > t {
                break;
            }
            let dt = ts - t_prev;
            s += v * dt + 0.5 * a * dt * dt;
            v += a * dt;
            a = acc;
            t_prev = ts;
        }
        let dt = t - t_prev;
        (s + v * dt + 0.5 * a * dt * dt, v + a * dt, a)
    }
}

/// The deck motion law of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckMotion {
    pub pitch: Harmonic,
    pub roll: Harmonic,
    pub heave: Harmonic,
    pub heading_rad: f64,
    pub speed: SpeedProfile,
    /// Gimbal centre above the rolling centre, along the deck normal (m).
    pub offset_m: f64,
}

impl DeckMotion {
    pub fn from_scenario(s: &Scenario) -> DeckMotion {
        let m = &s.motion;
        let sigma = m.frequency_rad_s;
        DeckMotion {
            pitch: Harmonic { amplitude: rad(m.pitch_amplitude_deg), freq_rad_s: sigma, phase_rad: 0.0 },
            roll: Harmonic { amplitude: rad(m.roll_amplitude_deg), freq_rad_s: sigma, phase_rad: rad(m.roll_phase_deg) },
            heave: Harmonic { amplitude: m.heave_amplitude_m, freq_rad_s: sigma, phase_rad: rad(m.heave_phase_deg) },
            heading_rad: rad(m.heading_deg),
            speed: SpeedProfile {
                initial_speed_m_s: s.vehicle.speed_m_s,
                segments: s.vehicle.profile.iter().map(|g| (g.t_s, g.accel_m_s2)).collect(),
            },
            offset_m: m.offset_m,
        }
    }

    /// Rolling period 2π/σ (s), or `None` for a still deck.
    pub fn period_s(&self) -> Option<f64> {
        let w = self.pitch.freq_rad_s;
        (w > 0.0 && (self.pitch.amplitude > 0.0 || self.roll.amplitude > 0.0 || self.heave.amplitude > 0.0))
            .then(|| 2.0 * std::f64::consts::PI / w)
    }

    /// True North speed of the rolling centre at `t` (m/s).
    pub fn north_speed_m_s(&self, t: f64) -> f64 {
        self.speed.eval(t).1 * self.heading_rad.cos()
    }

    /// Desired deck joint state at time `t`.
    pub fn joints(&self, t: f64) -> DeckState {
        let mut s = DeckState::default();
        let (th, thd, thdd) = self.pitch.eval(t);
        let (ph, phd, phdd) = self.roll.eval(t);
        let (z, zd, zdd) = self.heave.eval(t);
        // Track along the heading (flat-Earth translation of the rolling centre).
        let (d, v, a) = self.speed.eval(t);
        let (se, ce) = self.heading_rad.sin_cos();
        s.q[EAST] = d * se;
        s.qd[EAST] = v * se;
        s.qdd[EAST] = a * se;
        s.q[NORTH] = d * ce;
        s.qd[NORTH] = v * ce;
        s.qdd[NORTH] = a * ce;
        s.q[UP] = z;
        s.qd[UP] = zd;
        s.qdd[UP] = zdd;
        s.q[YAW] = self.heading_rad;
        s.q[PITCH] = th;
        s.qd[PITCH] = thd;
        s.qdd[PITCH] = thdd;
        s.q[ROLL] = ph;
        s.qd[ROLL] = phd;
        s.qdd[ROLL] = phdd;
        s
    }
}

/// Deck attitude `Rz(−ψ)·Rx(θ)·Ry(φ)` from the three hinge angles of the chain.
pub fn deck_rotation(yaw: f64, pitch: f64, roll: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), -yaw)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), pitch)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), roll)
}

/// Angular velocity of the deck in the world frame for hinge angles and rates of the chain.
pub fn deck_angular_velocity(q: &[f64; N_DECK], qd: &[f64; N_DECK]) -> Vector3<f64> {
    let r_yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), -q[YAW]);
    let r_pitch = r_yaw * Rotation3::from_axis_angle(&Vector3::x_axis(), q[PITCH]);
    -Vector3::z() * qd[YAW] + r_yaw * Vector3::x() * qd[PITCH] + r_pitch * Vector3::y() * qd[ROLL]
}

/// Position of the gimbal centre relative to the world origin, its velocity and acceleration,
/// by finite-free closed form: p = p_rc + R(t)·(0, 0, z_c).
pub fn gimbal_centre_position(q: &[f64; N_DECK], offset_m: f64) -> Vector3<f64> {
    Vector3::new(q[EAST], q[NORTH], q[UP]) + deck_rotation(q[YAW], q[PITCH], q[ROLL]) * Vector3::new(0.0, 0.0, offset_m)
}
