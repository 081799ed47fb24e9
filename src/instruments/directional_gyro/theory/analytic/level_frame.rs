//! The level frame's turn: the Earth's rate and the transport rate along a course, and what
//! the loop makes of them.

use super::model::{LoopModel, Rolling};
use super::response::superposed_drift_rad_s;
use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2, rad};
use crate::config::resolve::{Correction, Resolved, Vehicle};
pub use crate::motion::earth::level_vertical_rate_rad_s;

/// The Earth's part alone, `Ω_E·sin(latitude)` (rad/s), zero when the Earth does not turn.
pub fn earth_rate_drift_rad_s(earth_rotation: bool, latitude_rad: f64) -> f64 {
    level_vertical_rate_rad_s(earth_rotation, latitude_rad, 0.0)
}

/// The level frame's vertical rate of a vehicle on a heading (rad/s): Earth rate plus transport
/// at the start speed's East component. Exact for a constant speed along a parallel (heading
/// East or West keeps the latitude), the start value otherwise.
pub fn course_level_rate_rad_s(v: &Vehicle, heading_deg: f64) -> f64 {
    let east = v.speed_m_s * rad(heading_deg).sin();
    level_vertical_rate_rad_s(v.earth_rotation, rad(v.latitude_deg), east)
}

/// The part of it the instrument shows: none with latitude compensation.
pub fn course_level_rate_seen_rad_s(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    if c.latitude_compensation { 0.0 } else { course_level_rate_rad_s(v, heading_deg) }
}

/// The steady tilt a corrected loop holds on an East–West course (rad): moving East at V_E
/// along a parallel, the gimbal centre accelerates North at
/// `a_N = V_E²·tan(lat)/R + 2·Ω_E·sin(lat)·V_E` (the parallel's curvature and Coriolis); the loop
/// holds s = β + a_N/g at zero, so `β̄ = −a_N/g` (docs/physics.md#earth-rate). Zero without
/// correction, heading North or South, or at rest.
pub fn course_steady_tilt_rad(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    let (eps, kappa) = crate::instruments::directional_gyro::theory::gains::specific_gains(c);
    if eps == 0.0 && kappa == 0.0 {
        return 0.0;
    }
    let lat = rad(v.latitude_deg);
    let v_e = v.speed_m_s * rad(heading_deg).sin();
    let omega = if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 };
    -(v_e * v_e * lat.tan() / EARTH_RADIUS_M + 2.0 * omega * lat.sin() * v_e) / G_M_S2
}

/// Azimuth rate from that steady tilt (rad/s): the level frame turns about North (along H) at
/// `ω_N = Ω_E·cos(lat) + V_E/R`, which swings a tilted H in azimuth: `α̇ = −ω_N·β̄`.
pub fn course_tilt_coupling_rad_s(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    let lat = rad(v.latitude_deg);
    let v_e = v.speed_m_s * rad(heading_deg).sin();
    let omega = if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 };
    -(omega * lat.cos() + v_e / EARTH_RADIUS_M) * course_steady_tilt_rad(v, heading_deg, c)
}

/// The drift a run's instrument shows in the closed form (rad/s): the rolling term of the loop
/// model `m` (summed over the motion's components, [`superposed_drift_rad_s`]), the level
/// frame's vertical rate it sees, and the steady tilt's coupling on an East–West course.
pub fn resolved_drift_rad_s(r: &Resolved, m: &LoopModel) -> f64 {
    let (v, psi, c) = (&r.vehicle, r.deck.heading_deg, &r.correction);
    superposed_drift_rad_s(m, &Rolling::components(&r.deck, r.span.window_s()))
        + course_level_rate_seen_rad_s(v, psi, c)
        + course_tilt_coupling_rad_s(v, psi, c)
}

/// Schuler period 2π·√(R/g) (s).
pub fn schuler_period_s() -> f64 {
    crate::base::units::schuler_period_s()
}

/// Tilt of the positional loop on a vehicle moving North at V: the level frame turns at V/R,
/// the loop holds `s = V/(R·ε)`; with s = β on a steady course, β = V/(R·ε) (rad). (Paper:
/// β_ск = −V/(Rε), with the opposite sign convention for β.)
pub fn positional_velocity_tilt_rad(speed_north_m_s: f64, eps_per_s: f64) -> f64 {
    speed_north_m_s / (EARTH_RADIUS_M * eps_per_s)
}
