//! The vertical gyro's simplified model: the small-angle equations of a massless-gimbal gyro
//! erected by its law, on a prescribed trajectory (docs/vertical-gyro.md#the-small-angle-equations).
//!
//! State: the spin axis' lean `U = u_E + i·u_N` (rad) in the level frame. With the heading ψ,
//! the lean in the heading frame is `W = U·e^{iψ}` (real part towards starboard, imaginary
//! towards the bow), and
//!
//! - the sensed tilt is `t = W − X`, X the apparent vertical's lean (each gimbal plane's angle
//!   of the specific force at the gimbal centre, [`crate::instruments::vertical_gyro::erection::sensed_tilt`]),
//!   read through the level's lag, `Ẏ = (t − Y)/T`;
//! - the law commands the rate `v(Y)` of the spin axis' tip in the case's axes, which for an
//!   erect gyro are the heading frame's;
//! - `U̇ = v·e^{−iψ} + D − i·ω_U·U`: a spin axis fixed in space leans in the turning level
//!   frame at `D = −ω_N + i·ω_E`, ω the level frame's rate (the Earth's and the transport's),
//!   and turns with its vertical component ω_U;
//! - indicated minus true: pitch `e_θ = Im W`, roll `e_φ = −Re W / cos θ` (θ the deck's pitch).
//!
//! It leaves out what the multibody model adds: the gimbals' inertia and nutation, the
//! bearings' drag, the finite size of the gyro's own error (the sensing and the precession
//! kinematics are linear in it), the case's small yaw on a pitched deck.

use crate::instruments::vertical_gyro::erection::{Erection, Gates, sensed_tilt};
use crate::motion::DeckMotion;
use crate::physics::specific_force::specific_force_at;
use nalgebra::{Complex, Vector3};

/// Integration step (s): RK4 on the rolling (σ ≤ 1.5 rad/s) and a turn (ψ̇ ≤ 0.1 rad/s) at
/// σ·dt ≤ 0.015 has a local error ~(σ·dt)⁵/120 below 1e-11 of the swing; the relay's switches
/// cost O(ε·dt) = 4e-6 rad each at the default 2.5 °/min.
pub const DT_S: f64 = 0.01;

/// What the trajectory gives the gyro at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Heading ψ (rad, clockwise from North).
    pub heading_rad: f64,
    /// The deck's pitch θ (rad), for the roll error's 1/cos θ.
    pub pitch_rad: f64,
    /// The apparent vertical's lean X in the heading frame (rad): starboard (re), bow (im).
    pub apparent: Complex<f64>,
    /// The lean rate D of a spin axis fixed in space, level frame (rad/s), plus any torque
    /// the model is given (a bearing's drag, per unit H).
    pub drift: Complex<f64>,
    /// The level frame's rate about its vertical, ω_U (rad/s).
    pub vertical_rate_rad_s: f64,
    /// What the cut-outs watch.
    pub gates: Gates,
    /// The gimbal bearings' viscous damping over H, c/H (equal on both axes), which turns every
    /// rate of the lean relative to the deck by −c/H; 0 for the simplified model, which has no
    /// bearings (docs/vertical-gyro.md#bearing-drag).
    pub drag: f64,
}

impl Drive {
    /// `e^{iψ}`: level-frame lean → heading-frame lean.
    #[inline]
    pub fn to_heading(&self) -> Complex<f64> {
        Complex::from_polar(1.0, self.heading_rad)
    }
}

/// The drive of the prescribed trajectory at `t`: the specific force at the gimbal centre
/// (the deck's exact kinematics over the Earth), the level frame's rates and the heading.
pub fn drive_at(motion: &DeckMotion, t: f64) -> Drive {
    let (deck, gravity) = motion.joints_and_gravity(t);
    let level = motion.level(t);
    let to_level = level.r_level.inverse();
    let f = to_level * specific_force_at(&deck, &gravity, motion.offset_m);
    let (psi, psi_rate, _) = motion.heading_at(t);
    let w = to_level * level.omega_rad_s;
    Drive {
        heading_rad: psi,
        pitch_rad: motion.coordinates(t)[0].0,
        apparent: apparent_lean(&f, psi),
        drift: Complex::new(-w.y, w.x),
        vertical_rate_rad_s: w.z,
        gates: Gates::new(psi_rate, &f),
        drag: 0.0,
    }
}

/// The apparent vertical's lean in the heading frame for a specific force `f_level` (level
/// frame, m/s²): the lean of a spin axis that the sensor reads as erect.
#[inline]
pub fn apparent_lean(f_level: &Vector3<f64>, heading_rad: f64) -> Complex<f64> {
    let (s, c) = heading_rad.sin_cos();
    // Heading frame: x starboard (cos ψ, −sin ψ, 0), y bow (sin ψ, cos ψ, 0).
    let f_h = Vector3::new(f_level.x * c - f_level.y * s, f_level.x * s + f_level.y * c, f_level.z);
    -sensed_tilt(&f_h)
}

/// The model's state: the lean (level frame) and the sensor's reading (case axes), rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub lean: Complex<f64>,
    pub reading: Complex<f64>,
}

impl State {
    /// The lean `u` with the sensor settled on the tilt it shows under `d`.
    pub fn settled(u: Complex<f64>, d: &Drive) -> State {
        State { lean: u, reading: u * d.to_heading() - d.apparent }
    }

    fn plus(self, k: State, h: f64) -> State {
        State { lean: self.lean + k.lean * h, reading: self.reading + k.reading * h }
    }
}

/// The state's rate at `t` (the equations above); with no lag (T = 0) the law reads the tilt
/// itself.
#[inline]
pub fn rates(e: &Erection, t: f64, s: &State, d: &Drive) -> State {
    let rot = d.to_heading();
    let tilt = s.lean * rot - d.apparent;
    let lag = e.level_time_constant_s;
    let reading = if lag > 0.0 { s.reading } else { tilt };
    let v = e.command(t, reading, &d.gates);
    // The bearings' drag: the lean's rate relative to the deck, Ẇ₀ = i(ψ̇ − ω_U)·W + v + D_W,
    // becomes (1 − i·c/H)·Ẇ₀, so U̇ = (1 − i·c/H)·(v·e^{−iψ} + D) + (c/H)·(ψ̇ − ω_U)·U − i·ω_U·U.
    let (c, w_u) = (d.drag, d.vertical_rate_rad_s);
    let k = Complex::new(1.0, -c);
    State {
        lean: k * (v * rot.conj() + d.drift) + s.lean * (c * (d.gates.turn_rate_rad_s - w_u))
            - Complex::i() * w_u * s.lean,
        reading: if lag > 0.0 { (tilt - s.reading) / lag } else { Complex::new(0.0, 0.0) },
    }
}

/// Indicated minus true pitch and roll (rad) for a level-frame lean `u` under a drive.
#[inline]
pub fn errors(u: Complex<f64>, d: &Drive) -> (f64, f64) {
    let w = u * d.to_heading();
    (w.im, -w.re / d.pitch_rad.cos())
}

/// One RK4 step from `t` over `dt` under the drive `drive(t)`.
pub fn step(e: &Erection, drive: &dyn Fn(f64) -> Drive, t: f64, dt: f64, s: State) -> State {
    let (d0, dh, d1) = (drive(t), drive(t + 0.5 * dt), drive(t + dt));
    let k1 = rates(e, t, &s, &d0);
    let k2 = rates(e, t + 0.5 * dt, &s.plus(k1, 0.5 * dt), &dh);
    let k3 = rates(e, t + 0.5 * dt, &s.plus(k2, 0.5 * dt), &dh);
    let k4 = rates(e, t + dt, &s.plus(k3, dt), &d1);
    let k = State {
        lean: k1.lean + k2.lean * 2.0 + k3.lean * 2.0 + k4.lean,
        reading: k1.reading + k2.reading * 2.0 + k3.reading * 2.0 + k4.reading,
    };
    s.plus(k, dt / 6.0)
}

/// The state from `s0` at `t0` to `t1` in steps of at most `dt_max` under `drive`.
pub fn integrate(
    e: &Erection,
    drive: &dyn Fn(f64) -> Drive,
    (t0, t1): (f64, f64),
    s0: State,
    dt_max: f64,
) -> State {
    if t1 <= t0 {
        return s0;
    }
    let n = ((t1 - t0) / dt_max).ceil().max(1.0) as usize;
    let dt = (t1 - t0) / n as f64;
    let mut s = s0;
    for k in 0..n {
        s = step(e, drive, t0 + k as f64 * dt, dt, s);
    }
    s
}

/// A run of the simplified model: samples every `record_s` of the lean and the errors.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    pub t_s: Vec<f64>,
    /// The spin axis' lean in the level frame (rad).
    pub lean: Vec<Complex<f64>>,
    /// Indicated minus true pitch and roll (rad).
    pub pitch_error_rad: Vec<f64>,
    pub roll_error_rad: Vec<f64>,
}

impl Series {
    /// The sample nearest to `t` (s).
    pub fn at(&self, t: f64) -> usize {
        let k = self.t_s.partition_point(|&x| x < t);
        if k == 0 {
            return 0;
        }
        if k >= self.t_s.len() || (self.t_s[k] - t).abs() > (t - self.t_s[k - 1]).abs() {
            k - 1
        } else {
            k
        }
    }

    /// The spin axis' tilt from the true vertical (rad) at sample `k`.
    pub fn tilt_rad(&self, k: usize) -> f64 {
        self.lean[k].norm()
    }
}

/// Runs the simplified model on `motion` from the lean `u0` over `duration_s`, recording every
/// `record_s` (a whole number of [`DT_S`] steps, at least one).
pub fn run(
    motion: &DeckMotion,
    e: &Erection,
    u0: Complex<f64>,
    duration_s: f64,
    record_s: f64,
) -> Series {
    let per = (record_s / DT_S).round().max(1.0) as usize;
    let n = (duration_s / DT_S).round() as usize;
    let drive = |t: f64| drive_at(motion, t);
    let mut out = Series::default();
    let mut s = State::settled(u0, &drive(0.0));
    let push = |t: f64, u: Complex<f64>, out: &mut Series| {
        let (p, r) = errors(u, &drive(t));
        out.t_s.push(t);
        out.lean.push(u);
        out.pitch_error_rad.push(p);
        out.roll_error_rad.push(r);
    };
    push(0.0, s.lean, &mut out);
    for k in 0..n {
        let t = k as f64 * DT_S;
        s = step(e, &drive, t, DT_S, s);
        if (k + 1) % per == 0 || k + 1 == n {
            push((k + 1) as f64 * DT_S, s.lean, &mut out);
        }
    }
    out
}

/// The lean at `t = 0` for an initial tilt `tilt_rad` towards `azimuth_rad` clockwise from
/// the bow (0: towards the bow, a nose-up error; π/2: towards starboard) at heading ψ₀.
pub fn initial_lean(tilt_rad: f64, azimuth_rad: f64, heading_rad: f64) -> Complex<f64> {
    let (s, c) = azimuth_rad.sin_cos();
    Complex::new(s, c) * tilt_rad * Complex::from_polar(1.0, -heading_rad)
}
