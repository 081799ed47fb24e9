//! The deck's motion from outside the rig (`motion.source = "inputs"`,
//! docs/scenario.md#motion-from-outside): samples of the ship's state — pitch, roll, heading,
//! heave and their rates, and the vehicle's North and East position and velocity over the
//! ground — handed over at communication points, and followed between them by the
//! **piecewise-cubic Hermite** interpolant of the values and rates (C¹: positions and rates
//! continuous, the acceleration linear on each step and stepping at the points). Its error on
//! a smooth motion is at most h⁴·max|x⁗|/384 in the value and h²·max|x⁗|/12 in the
//! acceleration over a communication step h.
//!
//! With [`InputsAt::End`] the sample handed over with the step [t, t + h] describes t + h (a
//! Gauss–Seidel master that stepped the ship first), and the deck follows the Hermite between
//! the step's ends without delay. With [`InputsAt::Start`] it describes t (a Jacobi master):
//! the end of the step is not known yet, and the deck follows the received motion one
//! communication step late — at rig time τ the received motion at τ − d, d the first
//! communication step — along the same Hermite (before the first sample, its value and rate
//! carried on linearly). Chosen over extrapolating the last samples forward, which has no
//! delay but an error h⁴·|x⁗|/6 at the step's end (64× the interpolation's) and a jump in the
//! deck's position and rate at every communication point, where the extrapolation meets the
//! sample that comes; a delay instead shifts the whole motion in time, which leaves the
//! rectified drift of a steady sea unchanged.

use super::track::GAUSS_8;
use crate::base::units::wrap_pi;
use crate::config::resolve::InputsAt;

/// The inputs of one sample, in order: the names the FMU's input variables carry with
/// `motion_` before them, a Python callable's dict keys, and the lock-step motion frame's
/// fields (docs/scenario.md#motion-from-outside). Units in the names; angles as the rig's
/// (docs/conventions.md#angles-and-signs): pitch bow up, roll starboard down, heading
/// clockwise from North; heave up; North and East from the start point over the ground.
pub const INPUT_NAMES: [&str; N_INPUTS] = [
    "pitch_rad",
    "pitch_rate_rad_s",
    "roll_rad",
    "roll_rate_rad_s",
    "heading_rad",
    "heading_rate_rad_s",
    "heave_m",
    "heave_rate_m_s",
    "north_m",
    "north_velocity_m_s",
    "east_m",
    "east_velocity_m_s",
];

/// Number of inputs in a sample.
pub const N_INPUTS: usize = 12;

/// The interpolation, as the summary states it.
pub const INTERPOLATION: &str =
    "piecewise-cubic Hermite from the values and rates at the communication points";

/// The largest |pitch| and |roll| taken (deg): the hinge chain is singular at pitch ±90°, and
/// the prescribed motion's amplitudes sum to less than 80° likewise.
pub const MAX_ANGLE_DEG: f64 = 80.0;
/// The largest |heave| taken (m), as `motion.heave_amplitude_m`'s bound.
pub const MAX_HEAVE_M: f64 = 50.0;

/// One sample of the ship's state from outside, at `t_s` (the time it describes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionSample {
    pub t_s: f64,
    /// The inputs in the order of [`INPUT_NAMES`].
    pub values: [f64; N_INPUTS],
}

/// A coordinate's (value, rate, acceleration).
pub type Kinematic = (f64, f64, f64);

/// The received motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Received {
    pub pitch: Kinematic,
    pub roll: Kinematic,
    pub heading: Kinematic,
    pub heave: Kinematic,
    pub north: Kinematic,
    pub east: Kinematic,
    /// The longitude from the start (rad), ∫ ė/(R cos λ) dt along the received track.
    pub lon_rad: f64,
}

/// The samples received so far and the interpolant through them.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceivedMotion {
    pub at: InputsAt,
    /// With [`InputsAt::Start`]: the delay d, the first communication step (set by it).
    pub delay_s: Option<f64>,
    nodes: Vec<MotionSample>,
    /// Longitude at each node (rad).
    lon_rad: Vec<f64>,
    lat0_rad: f64,
    radius_m: f64,
}

impl ReceivedMotion {
    /// No samples yet, on an Earth of radius `radius_m` from latitude `lat0_rad`.
    pub fn new(at: InputsAt, lat0_rad: f64, radius_m: f64) -> ReceivedMotion {
        ReceivedMotion {
            at,
            delay_s: None,
            nodes: Vec::new(),
            lon_rad: Vec::new(),
            lat0_rad,
            radius_m,
        }
    }

    /// The samples so far, oldest first.
    pub fn samples(&self) -> &[MotionSample] {
        &self.nodes
    }

    /// Rig time → the received motion's time: τ, or τ − d one communication step late.
    #[inline]
    pub fn motion_time(&self, t_rig_s: f64) -> f64 {
        t_rig_s - self.delay_s.unwrap_or(0.0)
    }

    /// Adds a sample (checked: finite, after the last one, angles and heave in range). A
    /// sample at the last one's time replaces it (a Jacobi master's inputs at the start of its
    /// first step, after those set at the initialization). The heading is unwrapped next to
    /// the last one's, so a heading that crosses North (359° → 1°) turns 2°, not −358°.
    pub fn push(&mut self, s: MotionSample) -> Result<(), String> {
        check(&s)?;
        let mut s = s;
        if let Some(last) = self.nodes.last() {
            if s.t_s < last.t_s {
                return Err(format!(
                    "a motion sample at t = {} s after one at t = {} s: samples come in time order",
                    s.t_s, last.t_s
                ));
            }
            let prev = if s.t_s == last.t_s && self.nodes.len() > 1 {
                self.nodes[self.nodes.len() - 2].values[HEADING]
            } else {
                last.values[HEADING]
            };
            s.values[HEADING] = prev + wrap_pi(s.values[HEADING] - prev);
            if s.t_s == last.t_s {
                self.nodes.pop();
                self.lon_rad.pop();
            }
        }
        self.nodes.push(s);
        let n = self.nodes.len();
        let lon = if n == 1 {
            0.0
        } else {
            self.lon_rad[n - 2] + self.lon_step(n - 2, self.nodes[n - 2].t_s, s.t_s)
        };
        self.lon_rad.push(lon);
        Ok(())
    }

    /// The received motion at rig time `t_rig_s`; `None` before the first sample.
    #[inline]
    pub fn at(&self, t_rig_s: f64) -> Option<Received> {
        self.nodes.first()?;
        let s = self.motion_time(t_rig_s);
        let k = self.segment(s);
        let c = |j: usize| self.coordinate(k, j, s);
        let lon = self.lon_rad[k] + self.lon_step(k, self.nodes[k].t_s, s);
        Some(Received {
            pitch: c(PITCH),
            roll: c(ROLL),
            heading: c(HEADING),
            heave: c(HEAVE),
            north: c(NORTH),
            east: c(EAST),
            lon_rad: lon,
        })
    }

    /// The segment's index k for time s: (t_k, t_{k+1}] holds s (left-sided at a node, so a
    /// node's acceleration is the same before and after the next sample comes); s at or before
    /// the first node: 0; after the last: the last node's index.
    fn segment(&self, s: f64) -> usize {
        let n = self.nodes.len();
        if n == 1 || s <= self.nodes[0].t_s {
            return 0;
        }
        // First node with t ≥ s, less one: the segment ending at or after s.
        let i = self.nodes.partition_point(|x| x.t_s < s);
        if i >= n { n - 1 } else { i - 1 }
    }

    /// Coordinate `j` (its value at index j, its rate at j + 1) at time s in segment k: the
    /// cubic Hermite between nodes k and k + 1, or the value and rate carried on linearly
    /// outside the nodes.
    #[inline]
    fn coordinate(&self, k: usize, j: usize, s: f64) -> Kinematic {
        let a = &self.nodes[k];
        let linear = |n: &MotionSample| {
            let (x, v) = (n.values[j], n.values[j + 1]);
            (x + v * (s - n.t_s), v, 0.0)
        };
        let Some(b) = self.nodes.get(k + 1) else { return linear(a) };
        if s <= a.t_s {
            return linear(a);
        }
        let h = b.t_s - a.t_s;
        let u = (s - a.t_s) / h;
        let (xa, va, xb, vb) = (a.values[j], a.values[j + 1] * h, b.values[j], b.values[j + 1] * h);
        let (u2, u3) = (u * u, u * u * u);
        let x = (2.0 * u3 - 3.0 * u2 + 1.0) * xa
            + (u3 - 2.0 * u2 + u) * va
            + (-2.0 * u3 + 3.0 * u2) * xb
            + (u3 - u2) * vb;
        let xd = (6.0 * u2 - 6.0 * u) * xa
            + (3.0 * u2 - 4.0 * u + 1.0) * va
            + (-6.0 * u2 + 6.0 * u) * xb
            + (3.0 * u2 - 2.0 * u) * vb;
        let xdd = (12.0 * u - 6.0) * xa
            + (6.0 * u - 4.0) * va
            + (6.0 - 12.0 * u) * xb
            + (6.0 * u - 2.0) * vb;
        (x, xd / h, xdd / (h * h))
    }

    /// ∫ ė/(R cos λ) dt from node k's time `from` to `to` along segment k (8-point
    /// Gauss–Legendre; λ = λ₀ + n/R from the interpolant).
    fn lon_step(&self, k: usize, from: f64, to: f64) -> f64 {
        let h = to - from;
        if h == 0.0 {
            return 0.0;
        }
        let r = self.radius_m;
        GAUSS_8
            .iter()
            .map(|&(x, w)| {
                let tau = from + 0.5 * h * (1.0 + x);
                let kk = if tau <= self.nodes[k].t_s { k } else { self.segment(tau) };
                let n = self.coordinate(kk, NORTH, tau).0;
                let e_d = self.coordinate(kk, EAST, tau).1;
                0.5 * h * w * e_d / (r * (self.lat0_rad + n / r).cos())
            })
            .sum()
    }
}

/// Indices into [`MotionSample::values`] of each coordinate's value (its rate follows).
pub const PITCH: usize = 0;
pub const ROLL: usize = 2;
pub const HEADING: usize = 4;
pub const HEAVE: usize = 6;
pub const NORTH: usize = 8;
pub const EAST: usize = 10;

/// A sample's values: finite, |pitch| and |roll| below [`MAX_ANGLE_DEG`], |heave| at most
/// [`MAX_HEAVE_M`], a finite time ≥ 0.
fn check(s: &MotionSample) -> Result<(), String> {
    if !(s.t_s.is_finite() && s.t_s >= 0.0) {
        return Err(format!("a motion sample's time {} s: must be finite and ≥ 0", s.t_s));
    }
    for (name, v) in INPUT_NAMES.iter().zip(s.values) {
        if !v.is_finite() {
            return Err(format!(
                "motion input {name} = {v} at t = {} s is not a finite number",
                s.t_s
            ));
        }
    }
    for (j, max, unit) in
        [(PITCH, MAX_ANGLE_DEG.to_radians(), "rad"), (ROLL, MAX_ANGLE_DEG.to_radians(), "rad")]
    {
        let v = s.values[j];
        if !(v.abs() < max) {
            return Err(format!(
                "motion input {} = {v} {unit} at t = {} s: |{}| must be below {MAX_ANGLE_DEG}° ({max} rad), where the deck's hinge chain nears its singularity at pitch ±90°",
                INPUT_NAMES[j], s.t_s, INPUT_NAMES[j]
            ));
        }
    }
    let z = s.values[HEAVE];
    if !(z.abs() <= MAX_HEAVE_M) {
        return Err(format!(
            "motion input heave_m = {z} m at t = {} s: |heave| must be at most {MAX_HEAVE_M} m",
            s.t_s
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, f: &dyn Fn(f64) -> (f64, f64)) -> MotionSample {
        let mut values = [0.0; N_INPUTS];
        for j in [PITCH, ROLL, HEAVE] {
            let (x, v) = f(t);
            values[j] = x;
            values[j + 1] = v;
        }
        MotionSample { t_s: t, values }
    }

    /// A cubic is reproduced exactly (the Hermite's degree), and a sinusoid to its error bound
    /// h⁴·a·σ⁴/384 (value) and h²·a·σ⁴/12 (acceleration), at points between the samples.
    #[test]
    fn hermite_reproduces_a_cubic_and_bounds_a_sinusoid() {
        let cubic = |t: f64| (0.01 * t * t * t - 0.02 * t + 0.003, 0.03 * t * t - 0.02);
        let mut m = ReceivedMotion::new(InputsAt::End, 0.0, 6.371e6);
        for k in 0..=10 {
            m.push(sample(0.1 * k as f64, &cubic)).unwrap();
        }
        for t in [0.013, 0.37, 0.5, 0.999] {
            let r = m.at(t).unwrap();
            let want = cubic(t);
            assert!(
                (r.pitch.0 - want.0).abs() < 1e-15 && (r.pitch.1 - want.1).abs() < 1e-14,
                "{t}"
            );
            assert!((r.roll.2 - 0.06 * t).abs() < 1e-12, "{t}: {}", r.roll.2);
        }
        let (a, w, h) = (0.05, 1.0, 0.1);
        let sine = |t: f64| (a * (w * t).sin(), a * w * (w * t).cos());
        let mut m = ReceivedMotion::new(InputsAt::End, 0.0, 6.371e6);
        for k in 0..=100 {
            m.push(sample(h * k as f64, &sine)).unwrap();
        }
        let (mut worst_x, mut worst_a) = (0.0_f64, 0.0_f64);
        for i in 0..1000 {
            let t = 0.00999 * i as f64;
            let r = m.at(t).unwrap();
            worst_x = worst_x.max((r.roll.0 - sine(t).0).abs());
            worst_a = worst_a.max((r.roll.2 + a * w * w * (w * t).sin()).abs());
        }
        assert!(worst_x <= h.powi(4) * a * w.powi(4) / 384.0, "{worst_x}");
        assert!(worst_a <= h * h * a * w.powi(4) / 12.0, "{worst_a}");
        // Not loose: within a factor 4 of the bounds (the bounds are attained near mid-step).
        assert!(worst_x > h.powi(4) * a * w.powi(4) / 384.0 / 4.0, "{worst_x}");
    }

    /// One step late with `start`: the deck at τ is the received motion at τ − d, and before
    /// the first sample its value and rate carried on.
    #[test]
    fn start_lags_one_step() {
        let line = |t: f64| (0.01 + 0.02 * t, 0.02);
        let mut m = ReceivedMotion::new(InputsAt::Start, 0.0, 6.371e6);
        m.delay_s = Some(0.5);
        m.push(sample(0.0, &line)).unwrap();
        assert_eq!(m.at(0.0).unwrap().pitch.0, 0.01 - 0.02 * 0.5);
        m.push(sample(0.5, &line)).unwrap();
        let r = m.at(0.75).unwrap();
        assert!((r.pitch.0 - line(0.25).0).abs() < 1e-16 && r.pitch.2 == 0.0);
    }

    /// The heading crosses North by the short way; a bad sample is refused naming the input.
    #[test]
    fn heading_unwraps_and_bad_samples_are_named() {
        let mut m = ReceivedMotion::new(InputsAt::End, 0.0, 6.371e6);
        let mut s = MotionSample::default();
        s.values[HEADING] = 359f64.to_radians();
        m.push(s).unwrap();
        s.t_s = 1.0;
        s.values[HEADING] = 1f64.to_radians();
        m.push(s).unwrap();
        assert!((m.samples()[1].values[HEADING] - 361f64.to_radians()).abs() < 1e-12);
        s.t_s = 2.0;
        s.values[PITCH] = 1.5;
        assert!(m.push(s).unwrap_err().contains("pitch_rad = 1.5"));
        s.values[PITCH] = f64::NAN;
        assert!(m.push(s).unwrap_err().contains("pitch_rad = NaN"));
        s.values[PITCH] = 0.0;
        s.t_s = 0.5;
        assert!(m.push(s).unwrap_err().contains("time order"));
    }

    /// The longitude of a vehicle steaming East at 10 m/s on the Equator: V·t/R.
    #[test]
    fn longitude_along_the_received_track() {
        let r = 6.371e6;
        let mut m = ReceivedMotion::new(InputsAt::End, 0.0, r);
        for k in 0..=10 {
            let t = k as f64;
            let mut s = MotionSample { t_s: t, ..Default::default() };
            s.values[EAST] = 10.0 * t;
            s.values[EAST + 1] = 10.0;
            m.push(s).unwrap();
        }
        let got = m.at(7.3).unwrap().lon_rad;
        assert!((got - 73.0 / r).abs() < 1e-18, "{got}");
    }
}
