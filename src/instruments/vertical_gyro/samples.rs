//! A vertical-gyro run's observed series (the multibody run's and the simplified model's, in
//! the same form): the gimbal angles against the deck's true pitch and roll, the spin axis'
//! lean.

use crate::instruments::vertical_gyro::plant::VgPlant;
use crate::instruments::vertical_gyro::theory::simplified::drive_at;
use crate::motion::DeckMotion;
use nalgebra::Complex;

/// The apparent vertical's lean at `t` in the level frame (East, North; rad): the heading
/// frame's turned back by the heading ψ.
pub fn apparent_lean_level(motion: &DeckMotion, t: f64) -> Complex<f64> {
    let d = drive_at(motion, t);
    d.apparent * d.to_heading().conj()
}

/// The observed series, one entry per observation (rad).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    pub t_s: Vec<f64>,
    /// The indicated pitch and roll: the inner and outer gimbal angles.
    pub indicated_pitch_rad: Vec<f64>,
    pub indicated_roll_rad: Vec<f64>,
    /// The deck's true pitch (bow up) and roll (starboard down) in the level frame.
    pub true_pitch_rad: Vec<f64>,
    pub true_roll_rad: Vec<f64>,
    /// The spin axis' lean from the true vertical in the level frame: East and North (rad).
    pub lean_east_rad: Vec<f64>,
    pub lean_north_rad: Vec<f64>,
}

impl Samples {
    pub fn pitch_error_rad(&self) -> Vec<f64> {
        self.indicated_pitch_rad.iter().zip(&self.true_pitch_rad).map(|(a, b)| a - b).collect()
    }

    pub fn roll_error_rad(&self) -> Vec<f64> {
        self.indicated_roll_rad.iter().zip(&self.true_roll_rad).map(|(a, b)| a - b).collect()
    }

    pub fn tilt_rad(&self) -> Vec<f64> {
        self.lean_east_rad.iter().zip(&self.lean_north_rad).map(|(e, n)| e.hypot(*n)).collect()
    }

    pub fn push(&mut self, plant: &VgPlant, motion: &DeckMotion, t: f64) {
        let (p, r) = plant.indicated();
        let c = motion.coordinates(t);
        let lean = plant.lean(&motion.level(t));
        self.t_s.push(t);
        self.indicated_pitch_rad.push(p);
        self.indicated_roll_rad.push(r);
        self.true_pitch_rad.push(c[0].0);
        self.true_roll_rad.push(c[1].0);
        self.lean_east_rad.push(lean.re);
        self.lean_north_rad.push(lean.im);
    }
}

impl crate::instrument::options::Samples for Samples {
    fn series(&self) -> Vec<crate::instrument::options::Series> {
        let one = |name, v: &Vec<f64>| crate::instrument::options::Series {
            name,
            columns: 1,
            values: v.clone(),
        };
        vec![
            one("t_s", &self.t_s),
            one("indicated_pitch_rad", &self.indicated_pitch_rad),
            one("indicated_roll_rad", &self.indicated_roll_rad),
            one("true_pitch_rad", &self.true_pitch_rad),
            one("true_roll_rad", &self.true_roll_rad),
            one("lean_east_rad", &self.lean_east_rad),
            one("lean_north_rad", &self.lean_north_rad),
        ]
    }

    /// The pitch and roll errors, indicated minus true (deg).
    fn trace(&self) -> [Vec<(f64, f64)>; 2] {
        let series = |v: Vec<f64>| -> Vec<(f64, f64)> {
            self.t_s.iter().zip(v).map(|(&t, x)| (t, x.to_degrees())).collect()
        };
        [series(self.pitch_error_rad()), series(self.roll_error_rad())]
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
