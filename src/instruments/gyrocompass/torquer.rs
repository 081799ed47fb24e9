//! The gyro-compass's torquers (docs/gyrocompass.md#the-compensated-design).
//!
//! - **Pendulous** (the bottom-heavy sphere makes its own pendulous torque): the damping
//!   torquer −D·θ about the level frame's vertical, θ the spin axis' tilt above the true level
//!   plane (an ideal level pick-off).
//! - **Electric** (the balanced sphere): a level sensor on the sphere reads the spin axis'
//!   apparent tilt θ_a = asin(h·f/|f|) against the specific force f at the pivot (what a
//!   bottom-heavy sphere's pendulum would feel), a first-order filter of time constant τ
//!   makes θ_f, and the torquers apply −P·θ_f about the horizontal axis across the spin axis
//!   (h × Up, normalised) and −D·θ_f about the vertical. The sphere has no pendulum about its
//!   spin axis, so the deck's accelerations do not swing it there: no rectified torque about
//!   the vertical, no intercardinal rolling error.

use crate::instruments::directional_gyro::physics::sensor::specific_force_at;
use crate::motion::DeckState;
use nalgebra::Vector3;

/// The torquer of one run.
#[derive(Debug, Clone, PartialEq)]
pub enum Torquer {
    Pendulous { damping_n_m_rad: f64 },
    Electric(Electric),
}

/// The electric design's level sensor, filter and torquers.
#[derive(Debug, Clone, PartialEq)]
pub struct Electric {
    pub pendulous_n_m: f64,
    pub damping_n_m_rad: f64,
    /// The filter's time constant (s); 0: the apparent tilt unfiltered.
    pub filter_s: f64,
    /// The pivot's height above the rolling centre (m).
    pub offset_m: f64,
    /// The filtered apparent tilt θ_f (rad); `None` before the first step.
    pub filtered_rad: Option<f64>,
}

impl Torquer {
    /// The torque on the sphere (world axes, N·m) for the step [t, t + dt], from the spin axis
    /// `h` (world, unit) at t, the level frame's `up` at t, and the deck's state and gravity at
    /// mid-step (`deck_mid`, the deck drive's: the specific force the level sensor reads,
    /// averaged over the step to O(dt²)).
    pub fn torque(
        &mut self,
        h: &Vector3<f64>,
        up: &Vector3<f64>,
        dt_s: f64,
        (deck_mid, gravity): (&DeckState, &Vector3<f64>),
    ) -> Vector3<f64> {
        let tilt = h.dot(up).clamp(-1.0, 1.0).asin();
        match self {
            Torquer::Pendulous { damping_n_m_rad } => up * (-*damping_n_m_rad * tilt),
            Torquer::Electric(e) => {
                let f = specific_force_at(deck_mid, gravity, e.offset_m);
                let apparent = h.dot(&f.normalize()).clamp(-1.0, 1.0).asin();
                // Exact for a reading held over the step: θ_f → θ_a with e^(−dt/τ).
                let theta = match e.filtered_rad {
                    Some(prev) if e.filter_s > 0.0 => {
                        apparent + (prev - apparent) * (-dt_s / e.filter_s).exp()
                    }
                    _ => apparent,
                };
                e.filtered_rad = Some(theta);
                let across = h.cross(up);
                let across = across / across.norm().max(1e-12);
                across * (-e.pendulous_n_m * theta) + up * (-e.damping_n_m_rad * theta)
            }
        }
    }
}
