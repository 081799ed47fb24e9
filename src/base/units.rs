//! Physical constants and the one place where degrees are converted.

/// Standard gravity used by the paper (m/s²).
pub const G_M_S2: f64 = 9.81;
/// Mean Earth radius (m): Schuler period 2π·√(R/g) = 5063.5 s = 84.39 min with g = 9.81.
pub const EARTH_RADIUS_M: f64 = 6.371e6;
/// Earth's sidereal rotation rate (rad/s) = 15.041 deg/h.
pub const EARTH_RATE_RAD_S: f64 = 7.292_115_9e-5;
/// Seconds per hour.
pub const S_PER_H: f64 = 3600.0;

/// Degrees → radians.
#[inline]
pub fn rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians → degrees.
#[inline]
pub fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// rad/s → deg/h (drift rates).
#[inline]
pub fn deg_per_h(rate_rad_s: f64) -> f64 {
    rate_rad_s.to_degrees() * S_PER_H
}

/// Schuler period 2π·√(R/g) (s).
pub fn schuler_period_s() -> f64 {
    2.0 * std::f64::consts::PI * (EARTH_RADIUS_M / G_M_S2).sqrt()
}

/// Wraps an angle to (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if r <= -std::f64::consts::PI { r + two_pi } else { r }
}
