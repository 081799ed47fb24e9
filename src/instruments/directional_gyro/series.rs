//! The directional gyro's observed series by name (Python's `Run.samples`), and the two a
//! programme's plots draw: H's azimuth change α − α₀ and its tilt β.

use crate::base::units::deg;
use crate::instrument::options::{Samples as RunSamples, Series};
use crate::instruments::directional_gyro::physics::observe::{Observation, Samples};

/// A scalar series of the observations.
type Scalar = (&'static str, fn(&Observation) -> f64);
/// A vector series: its columns and its values.
type Vector = (&'static str, usize, fn(&Observation) -> Vec<f64>);

const SCALARS: &[Scalar] = &[
    ("sensor_rad", |o| o.sensor_rad),
    ("ideal_rad", |o| o.ideal_rad),
    ("pendulum_rad", |o| o.pendulum_rad),
    ("torque_n_m", |o| o.torque_n_m),
    ("inner_torque_n_m", |o| o.inner_torque_n_m),
    ("outer_rad", |o| o.outer_rad),
    ("inner_rad", |o| o.inner_rad),
    ("heading_reading_rad", |o| o.heading_reading_rad),
    ("heading_error_rad", |o| o.heading_error_rad),
    ("gimbal_error_rad", |o| o.gimbal_error_rad),
    ("pitch_rad", |o| o.pitch_rad),
    ("roll_rad", |o| o.roll_rad),
    ("integral_rad_s", |o| o.integral_rad_s),
    ("velocity_estimate_m_s", |o| o.velocity_estimate_m_s),
    ("true_speed_m_s", |o| o.true_speed_m_s),
];

const VECTORS: &[Vector] = &[
    ("deck_q", 6, |o| o.deck_q.to_vec()),
    ("deck_qd", 6, |o| o.deck_qd.to_vec()),
    ("h_level", 3, |o| o.h_level.to_vec()),
    ("specific_force_world", 3, |o| o.specific_force_world.to_vec()),
];

impl RunSamples for Samples {
    fn series(&self) -> Vec<Series> {
        let one = |name, values: Vec<f64>| Series { name, columns: 1, values };
        let mut out = vec![
            one("t_s", self.t_s.clone()),
            one("alpha_rad", self.alpha_rad.clone()),
            one("beta_rad", self.beta_rad.clone()),
        ];
        out.extend(SCALARS.iter().map(|(name, get)| one(name, self.obs.iter().map(get).collect())));
        out.extend(VECTORS.iter().map(|(name, columns, get)| Series {
            name,
            columns: *columns,
            values: self.obs.iter().flat_map(get).collect(),
        }));
        out
    }

    fn trace(&self) -> [Vec<(f64, f64)>; 2] {
        let alpha0 = self.alpha_rad.first().copied().unwrap_or(0.0);
        let series = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            (0..self.t_s.len()).map(|i| (self.t_s[i], f(i))).collect()
        };
        [series(&|i| deg(self.alpha_rad[i] - alpha0)), series(&|i| deg(self.beta_rad[i]))]
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    /// The deck's coordinates and rates (east, north, up in m and m/s; yaw, pitch, roll in rad
    /// and rad/s), H's unit vector, the specific force, and the integral of the sensor angle
    /// over time (rad·s, though its name ends as a rate's does); the rest by their names.
    fn units(&self, series: &Series) -> Vec<&'static str> {
        match series.name {
            "deck_q" => vec!["m", "m", "m", "rad", "rad", "rad"],
            "deck_qd" => vec!["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"],
            "h_level" => vec!["1"; 3],
            "specific_force_world" => vec!["m/s2"; 3],
            "integral_rad_s" => vec!["rad.s"],
            name => {
                vec![crate::output::export::columns::unit_of(name).unwrap_or(""); series.columns]
            }
        }
    }
}
