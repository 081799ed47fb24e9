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
//! - **Outside** (the electric design with a law of the caller's, `gyrocompass::controller`):
//!   the same level sensor and torquer axes, the law between them.

use crate::base::error::RigError;
use crate::instrument::controller::{Driven, take_vector};
use crate::instrument::options::Law;
use crate::instruments::gyrocompass::config::{Compass, NAME};
use crate::instruments::gyrocompass::controller as iface;
use crate::instruments::gyrocompass::plant::CompassPlant;
use crate::motion::DeckState;
use crate::physics::specific_force::specific_force_at;
use nalgebra::Vector3;

/// The level sensor's reading: the spin axis `h`'s tilt θ_a = asin(h·f/|f|) against the
/// specific force f at the pivot `offset_m` above the rolling centre (rad).
#[inline]
pub fn apparent_tilt_rad(
    h: &Vector3<f64>,
    deck_mid: &DeckState,
    gravity: &Vector3<f64>,
    offset_m: f64,
) -> f64 {
    let f = specific_force_at(deck_mid, gravity, offset_m);
    h.dot(&f.normalize()).clamp(-1.0, 1.0).asin()
}

/// The torquer of one run.
pub enum Torquer {
    Pendulous {
        damping_n_m_rad: f64,
    },
    Electric(Electric),
    /// The electric design's sensor and torquers with a law of the caller's, and the pivot's
    /// height above the rolling centre (m).
    Outside(Box<(Driven, f64)>),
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
    /// The torque on the sphere (world axes, N·m) for the step [t_s, t_s + dt], from the spin axis
    /// `h` (world, unit) at t, the level frame's `up` at t, and the deck's state and gravity at
    /// mid-step (`deck_mid`, the deck drive's: the specific force the level sensor reads,
    /// averaged over the step to O(dt²)).
    pub fn torque(
        &mut self,
        t_s: f64,
        h: &Vector3<f64>,
        up: &Vector3<f64>,
        dt_s: f64,
        (deck_mid, gravity): (&DeckState, &Vector3<f64>),
    ) -> Vector3<f64> {
        let tilt = h.dot(up).clamp(-1.0, 1.0).asin();
        match self {
            Torquer::Pendulous { damping_n_m_rad } => up * (-*damping_n_m_rad * tilt),
            Torquer::Electric(e) => {
                let apparent = apparent_tilt_rad(h, deck_mid, gravity, e.offset_m);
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
            Torquer::Outside(o) => {
                let (d, offset_m) = &mut **o;
                let o = &mut d.observations;
                o[iface::T_S] = t_s;
                o[iface::DT_S] = dt_s;
                o[iface::APPARENT_TILT_RAD] = apparent_tilt_rad(h, deck_mid, gravity, *offset_m);
                o[iface::TILT_RAD] = tilt;
                let a = d.actuate(t_s);
                let across = h.cross(up);
                let across = across / across.norm().max(1e-12);
                across * a[iface::ACROSS_TORQUE_N_M] + up * a[iface::VERTICAL_TORQUE_N_M]
            }
        }
    }

    /// The outside law, when the torquer has one: how it ended the run and its report.
    pub fn outside(&self) -> Option<&Driven> {
        match self {
            Torquer::Outside(o) => Some(&o.0),
            _ => None,
        }
    }
}

/// The torquer of a run: the design's own, or (`law`, the electric design only) the caller's.
pub fn of(
    c: &Compass,
    plant: &CompassPlant,
    offset_m: f64,
    law: Option<&Law>,
) -> Result<Torquer, RigError> {
    let design = &plant.params.design;
    let Some(filter_s) = c.electric_filter_s() else {
        if law.is_some() {
            return Err(RigError::input(format!(
                "compass.design = \"{}\" takes no law of the caller's: {}",
                c.design.as_str(),
                iface::NOT_ELECTRIC
            )));
        }
        return Ok(Torquer::Pendulous { damping_n_m_rad: design.damping_n_m_rad });
    };
    let electric = Electric {
        pendulous_n_m: design.pendulous_n_m,
        damping_n_m_rad: design.damping_n_m_rad,
        filter_s,
        offset_m,
        filtered_rad: None,
    };
    Ok(match law {
        None => Torquer::Electric(electric),
        Some(l) => {
            let mut d = Driven::new(take_vector(l, &iface::INTERFACE, NAME)?, &iface::INTERFACE);
            d.observations[iface::PENDULOUS_N_M] = electric.pendulous_n_m;
            d.observations[iface::DAMPING_N_M_RAD] = electric.damping_n_m_rad;
            d.observations[iface::FILTER_S] = filter_s;
            Torquer::Outside(Box::new((d, offset_m)))
        }
    })
}
