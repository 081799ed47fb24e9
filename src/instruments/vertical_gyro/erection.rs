//! The erection system: what the sensor on the rotor's case reads, and the law that turns the
//! reading into a precession of the spin axis (docs/vertical-gyro.md#the-erection-laws).
//!
//! Vectors in the case's plane are complex numbers `x + i·y`: x along the case's x axis
//! (≈ starboard), y along its y axis (≈ bow). A tilt `t` is the lean of the spin axis away
//! from the apparent vertical (x: towards starboard, y: towards the bow), in radians; a rate
//! is the commanded motion of the spin axis' tip in the same axes, in rad/s. The laws and the
//! reading are shared by the multibody plant and the simplified model, so both erect alike.

use crate::base::units::{G_M_S2, rad};
use nalgebra::{Complex, Vector3};

/// Which law drives the torquers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// A relay: the spin axis precesses at the constant rate ε towards the apparent vertical
    /// while the sensed tilt is outside the dead band (pendulous vanes, levelling switches).
    ConstantRate,
    /// Rate = tilt/τ (a torque motor driven by a level pick-off).
    Proportional,
}

/// Default normal erection rate of the constant-rate law (deg/min): the rate of an electric
/// attitude indicator's erection system, 2–4 °/min; 2.5 °/min equals the proportional law's
/// default at a 5° tilt (5°/120 s).
pub const DEFAULT_RATE_DEG_PER_MIN: f64 = 2.5;
/// Default time constant of the proportional law (s).
pub const DEFAULT_TIME_CONSTANT_S: f64 = 120.0;
/// Default dead band of the constant-rate law (deg): the switching threshold of a levelling
/// switch, 0.1–0.25°.
pub const DEFAULT_DEAD_BAND_DEG: f64 = 0.1;
/// Default fast-erection rate of the constant-rate law (deg/min): above the 15 °/min that
/// MIL-S-85018A asks of fast erection.
pub const DEFAULT_FAST_RATE_DEG_PER_MIN: f64 = 20.0;
/// Default fast-erection time constant of the proportional law (s): 20 °/min at a 5° tilt.
pub const DEFAULT_FAST_TIME_CONSTANT_S: f64 = 15.0;
/// Default time constant of the erection sensor's level (s): the liquid's lag of an
/// electrolytic level switch, 0.1–1 s (docs/vertical-gyro.md#the-erection-sensor).
pub const DEFAULT_LEVEL_TIME_CONSTANT_S: f64 = 0.2;
/// Default tilt within which the gyro counts as erected (deg): MIL-S-85018A's 1°.
pub const DEFAULT_ERECTED_WITHIN_DEG: f64 = 1.0;

/// deg/min → rad/s.
pub fn rad_s_from_deg_per_min(v: f64) -> f64 {
    rad(v) / 60.0
}

/// The erection system, resolved to SI units (the scenario's `[vertical]` keys,
/// docs/vertical-gyro.md#the-vertical-keys).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Erection {
    pub law: Law,
    /// ε, the constant-rate law's rate (rad/s); default 2.5 °/min.
    pub rate_rad_s: f64,
    /// τ, the proportional law's time constant (s); default 120.
    pub time_constant_s: f64,
    /// The constant-rate law's dead band: no erection while |tilt| ≤ it (rad); default 0.1°.
    pub dead_band_rad: f64,
    /// Fast erection from t = 0 for this long (s); 0 (default): none.
    pub fast_erect_s: f64,
    /// The constant-rate law's rate during fast erection (rad/s); default 20 °/min.
    pub fast_rate_rad_s: f64,
    /// The proportional law's time constant during fast erection (s); default 15.
    pub fast_time_constant_s: f64,
    /// Erection off while the turn rate exceeds this (rad/s); `None` (default): no cut-out.
    pub cutout_turn_rate_rad_s: Option<f64>,
    /// Erection off while the specific force differs from 1 g by more than this fraction of
    /// g; `None` (default): no cut-out.
    pub cutout_specific_force_g: Option<f64>,
    /// The sensor's lag T: it reads the tilt through ẏ = (t − y)/T (s); 0: none; default 0.2.
    pub level_time_constant_s: f64,
}

impl Erection {
    /// The law with its defaults.
    pub fn new(law: Law) -> Erection {
        Erection {
            law,
            rate_rad_s: rad_s_from_deg_per_min(DEFAULT_RATE_DEG_PER_MIN),
            time_constant_s: DEFAULT_TIME_CONSTANT_S,
            dead_band_rad: rad(DEFAULT_DEAD_BAND_DEG),
            fast_erect_s: 0.0,
            fast_rate_rad_s: rad_s_from_deg_per_min(DEFAULT_FAST_RATE_DEG_PER_MIN),
            fast_time_constant_s: DEFAULT_FAST_TIME_CONSTANT_S,
            cutout_turn_rate_rad_s: None,
            cutout_specific_force_g: None,
            level_time_constant_s: DEFAULT_LEVEL_TIME_CONSTANT_S,
        }
    }

    /// The law as it acts at `t_s`: fast erection's rate and time constant before
    /// `fast_erect_s`, the normal ones after.
    pub fn at(&self, t_s: f64) -> Stage {
        if t_s < self.fast_erect_s {
            Stage { rate_rad_s: self.fast_rate_rad_s, time_constant_s: self.fast_time_constant_s }
        } else {
            Stage { rate_rad_s: self.rate_rad_s, time_constant_s: self.time_constant_s }
        }
    }

    /// Whether the cut-outs leave the erection on for these gate signals.
    #[inline]
    pub fn is_on(&self, gates: &Gates) -> bool {
        let turn_ok = self.cutout_turn_rate_rad_s.is_none_or(|r| gates.turn_rate_rad_s.abs() <= r);
        let force_ok =
            self.cutout_specific_force_g.is_none_or(|g| (gates.specific_force_g - 1.0).abs() <= g);
        turn_ok && force_ok
    }

    /// The commanded rate of the spin axis' tip (rad/s, case axes) for the sensed tilt `tilt`
    /// (rad, [`sensed_tilt`]) at `t_s`: towards the apparent vertical, at ε outside the dead
    /// band (constant-rate) or at |tilt|/τ (proportional); zero while a cut-out holds.
    #[inline]
    pub fn command(&self, t_s: f64, tilt: Complex<f64>, gates: &Gates) -> Complex<f64> {
        if !self.is_on(gates) {
            return Complex::new(0.0, 0.0);
        }
        self.rate(t_s, tilt)
    }

    /// The law's rate for a tilt at `t_s`, cut-outs aside.
    #[inline]
    pub fn rate(&self, t_s: f64, tilt: Complex<f64>) -> Complex<f64> {
        let stage = self.at(t_s);
        match self.law {
            Law::ConstantRate => relay(tilt, stage.rate_rad_s, self.dead_band_rad),
            Law::Proportional => -tilt / stage.time_constant_s,
        }
    }
}

/// The constant-rate law's command for a tilt: −ε·t/|t| outside the dead band δ, else zero.
#[inline]
pub fn relay(tilt: Complex<f64>, rate_rad_s: f64, dead_band_rad: f64) -> Complex<f64> {
    let n = tilt.norm();
    if n > dead_band_rad && n > 0.0 { -tilt * (rate_rad_s / n) } else { Complex::new(0.0, 0.0) }
}

/// The law's parameters in force at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    pub rate_rad_s: f64,
    pub time_constant_s: f64,
}

/// What the cut-outs watch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gates {
    /// The turn rate (rad/s): the heading's rate, which a rate sensor on the case about the
    /// spin axis reads while the gyro is erect.
    pub turn_rate_rad_s: f64,
    /// The magnitude of the specific force at the sensor, in g.
    pub specific_force_g: f64,
}

impl Gates {
    /// The gates of a still, level deck: no turn, 1 g.
    pub const STILL: Gates = Gates { turn_rate_rad_s: 0.0, specific_force_g: 1.0 };

    /// From the turn rate and the specific force vector (any axes, m/s²).
    pub fn new(turn_rate_rad_s: f64, specific_force: &Vector3<f64>) -> Gates {
        Gates { turn_rate_rad_s, specific_force_g: specific_force.norm() / G_M_S2 }
    }
}

/// The erection sensor's level: its reading follows the tilt through a first-order lag,
/// ẏ = (t − y)/T, started settled on the first tilt it sees.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Level {
    reading: Option<Complex<f64>>,
    /// The lag's gain over one step, `1 − exp(−dt/T)`, with the (dt, T) it is for: the same
    /// every step, so computed once.
    gain: Option<(f64, f64, f64)>,
}

impl Level {
    /// The reading after `dt_s` of the tilt `tilt` (held over the step: exact for a tilt
    /// constant over it) with the lag `time_constant_s` (0: the tilt itself).
    #[inline]
    pub fn read(&mut self, tilt: Complex<f64>, dt_s: f64, time_constant_s: f64) -> Complex<f64> {
        let y = match self.reading {
            Some(y) if time_constant_s > 0.0 => y + (tilt - y) * self.gain(dt_s, time_constant_s),
            _ => tilt,
        };
        self.reading = Some(y);
        y
    }

    /// `1 − exp(−dt/T)`, kept for the (dt, T) of the last call.
    fn gain(&mut self, dt_s: f64, time_constant_s: f64) -> f64 {
        match self.gain {
            Some((d, t, g)) if d == dt_s && t == time_constant_s => g,
            _ => {
                let g = -(-dt_s / time_constant_s).exp_m1();
                self.gain = Some((dt_s, time_constant_s, g));
                g
            }
        }
    }
}

/// The erection sensor's reading: the tilt of the case's z axis (the spin axis) away from the
/// specific force `f_case` (case axes), as the two angles each gimbal plane's level shows,
/// `(atan2(−f_x, f_z), atan2(−f_y, f_z))`: the spin axis leaning towards +x of the apparent
/// vertical reads a positive x. Per plane, so that a turn's or an acceleration's large
/// apparent tilt reads as the angle it is (docs/vertical-gyro.md#the-erection-sensor).
#[inline]
pub fn sensed_tilt(f_case: &Vector3<f64>) -> Complex<f64> {
    Complex::new((-f_case.x).atan2(f_case.z), (-f_case.y).atan2(f_case.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The relay moves the tip at ε against the tilt outside the band and not inside; the
    /// proportional law at |t|/τ; the fast stage applies before `fast_erect_s` only.
    #[test]
    fn the_laws_command_what_they_say() {
        let mut e = Erection::new(Law::ConstantRate);
        e.fast_erect_s = 10.0;
        let t = Complex::new(0.03, -0.04);
        let v = e.command(20.0, t, &Gates::STILL);
        assert!((v.norm() - e.rate_rad_s).abs() < 1e-18);
        assert!((v / v.norm() + t / t.norm()).norm() < 1e-15, "against the tilt");
        assert!((e.command(5.0, t, &Gates::STILL).norm() - e.fast_rate_rad_s).abs() < 1e-18);
        let inside = Complex::new(0.5 * e.dead_band_rad, 0.0);
        assert_eq!(e.command(20.0, inside, &Gates::STILL), Complex::new(0.0, 0.0));
        let p = Erection::new(Law::Proportional);
        assert!((p.command(0.0, t, &Gates::STILL) + t / p.time_constant_s).norm() < 1e-18);
    }

    /// Each cut-out holds the erection off beyond its threshold and only there.
    #[test]
    fn cutouts_gate_the_erection() {
        let mut e = Erection::new(Law::Proportional);
        e.cutout_turn_rate_rad_s = Some(0.01);
        e.cutout_specific_force_g = Some(0.05);
        let t = Complex::new(0.01, 0.0);
        let on = |r: f64, g: f64| {
            e.command(0.0, t, &Gates { turn_rate_rad_s: r, specific_force_g: g }).norm() > 0.0
        };
        assert!(on(0.0099, 1.0) && on(-0.0099, 1.049) && on(0.0, 0.951));
        assert!(!on(0.0101, 1.0) && !on(-0.0101, 1.0) && !on(0.0, 1.051) && !on(0.0, 0.949));
    }

    /// A case pitched nose-down by a under a vertical specific force reads its spin axis
    /// leaning towards the bow by a; rolled starboard-down by b, leaning towards starboard by b
    /// — each plane's angle exactly, also when it is large.
    #[test]
    fn the_sensor_reads_each_planes_angle() {
        let g = G_M_S2;
        for (a, b) in [(0.2, 0.0), (0.0, -0.3), (0.0, 0.31)] {
            // The specific force (0, 0, g) in the axes of a case at Rx(−a)·Ry(b):
            // f_case = Ry(−b)·Rx(a)·(0, 0, g).
            let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), a);
            let ry = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), -b);
            let f = ry * rx * Vector3::new(0.0, 0.0, g);
            let s = sensed_tilt(&f);
            let want = Complex::new(b, a);
            assert!((s - want).norm() < 1e-15, "a = {a}, b = {b}: {s} vs {want}");
        }
    }
}
