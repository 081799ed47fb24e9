//! Observation: the direction of H and the gimbal angles, expressed in the level frame.
//!
//! α = azimuth of H, clockwise from North (atan2(h_E, h_N)), unwrapped; β = elevation of H
//! above the level plane (asin h_U). Computed from MuJoCo's body poses of the current state
//! (its position stage, which the next step reuses), not those the last step's final stage left.

use crate::base::units::wrap_pi;
use crate::instruments::directional_gyro::physics::plant::Plant;
use nalgebra::{Rotation3, Vector3};

/// Everything a user looks at, at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Observation {
    pub t_s: f64,
    /// α (rad), unwrapped.
    pub alpha_rad: f64,
    /// β (rad).
    pub beta_rad: f64,
    pub outer_rad: f64,
    pub inner_rad: f64,
    /// Pendulum joint angle (rad).
    pub pendulum_rad: f64,
    /// Apparent-vertical tilt at the gimbal centre (the ideal sensor's reading, rad).
    pub ideal_rad: f64,
    /// Reading of the controller's sensor at this state (rad).
    pub sensor_rad: f64,
    /// Specific force at the gimbal centre, world frame (m/s²): the apparent vertical.
    pub specific_force_world: [f64; 3],
    /// The outer-axis torque held on the correction motor (N·m).
    pub torque_n_m: f64,
    /// The inner-axis torque the law commands (N·m; the latitude compensation not included).
    pub inner_torque_n_m: f64,
    pub integral_rad_s: f64,
    pub velocity_estimate_m_s: f64,
    pub true_speed_m_s: f64,
    /// The DG's heading indication: outer-gimbal angle relative to the deck (rad).
    pub heading_reading_rad: f64,
    /// Indication minus true heading (rad).
    pub heading_error_rad: f64,
    /// Gimbal (Cardan) error (rad): the indication minus the heading a level instrument with
    /// the same H shows, ψ − α; the drift of H is left out (docs/physics.md#gimbal-error).
    pub gimbal_error_rad: f64,
    pub pitch_rad: f64,
    pub roll_rad: f64,
    /// The deck joints' positions and rates as MuJoCo has them (`crate::motion` order: east,
    /// north, up in m and m/s; yaw, pitch, roll in rad and rad/s).
    pub deck_q: [f64; crate::motion::N_DECK],
    pub deck_qd: [f64; crate::motion::N_DECK],
    /// H unit vector in the level frame.
    pub h_level: [f64; 3],
}

/// Turns plant state into observations; keeps α continuous across ±π.
#[derive(Debug, Clone, Default)]
pub struct Observer {
    last_alpha_rad: Option<f64>,
}

impl Observer {
    pub fn new() -> Observer {
        Observer::default()
    }

    /// Unit vector of H (the housing's y axis) in the world frame. Needs current kinematics.
    pub fn h_world(plant: &Plant) -> Vector3<f64> {
        let m = plant.data.xmat()[plant.ids.housing_body];
        // xmat is row-major; column 1 is the body's y axis in world coordinates.
        Vector3::new(m[1], m[4], m[7])
    }

    /// Azimuth (clockwise from North) and elevation of a unit vector in the level frame.
    pub fn azimuth_elevation(h: &Vector3<f64>) -> (f64, f64) {
        (h.x.atan2(h.y), h.z.clamp(-1.0, 1.0).asin())
    }

    /// An azimuth (rad, in (−π, π]) made continuous with the last observed α, without changing
    /// this observer's state (α moves far less than π between observations).
    pub fn unwrap_near(&self, azimuth_rad: f64) -> f64 {
        match self.last_alpha_rad {
            Some(prev) => prev + wrap_pi(azimuth_rad - prev),
            None => azimuth_rad,
        }
    }

    /// Observes the plant; `r_level` is the level frame's attitude in the world.
    /// Takes MuJoCo's position stage of the current state ([`Plant::current_poses`]), which
    /// leaves dynamics untouched and which the next step reuses.
    pub fn observe(
        &mut self,
        plant: &mut Plant,
        r_level: &Rotation3<f64>,
        heading_rad: f64,
    ) -> Observation {
        plant.current_poses();
        let h = r_level.inverse() * Self::h_world(plant);
        let (az, el) = Self::azimuth_elevation(&h);
        let alpha = self.unwrap_near(az);
        self.last_alpha_rad = Some(alpha);
        let qpos = plant.data.qpos();
        let qvel = plant.data.qvel();
        let ids = &plant.ids;
        let outer = qpos[ids.outer_qpos];
        Observation {
            t_s: plant.time_s(),
            alpha_rad: alpha,
            beta_rad: el,
            outer_rad: outer,
            inner_rad: qpos[ids.inner_qpos],
            pendulum_rad: qpos[ids.pendulum_qpos],
            heading_reading_rad: outer,
            heading_error_rad: wrap_pi(outer - heading_rad),
            gimbal_error_rad: wrap_pi(outer - (heading_rad - az)),
            pitch_rad: qpos[ids.deck_qpos[crate::motion::PITCH]],
            roll_rad: qpos[ids.deck_qpos[crate::motion::ROLL]],
            deck_q: ids.deck_qpos.map(|a| qpos[a]),
            deck_qd: ids.deck_dof.map(|a| qvel[a]),
            h_level: [h.x, h.y, h.z],
            ..Observation::default()
        }
    }
}

/// Observed time series at the observation rate.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    pub t_s: Vec<f64>,
    pub alpha_rad: Vec<f64>,
    pub beta_rad: Vec<f64>,
    pub obs: Vec<Observation>,
}

impl Samples {
    pub fn push(&mut self, o: &Observation) {
        self.t_s.push(o.t_s);
        self.alpha_rad.push(o.alpha_rad);
        self.beta_rad.push(o.beta_rad);
        self.obs.push(*o);
    }
}
