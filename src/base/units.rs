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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Wrapping lands in (−π, π] and changes an angle only by whole turns.
    #[test]
    fn wrap_pi_lands_in_half_open_interval() {
        for k in -40..=40 {
            let a = 0.37 * k as f64;
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI, "{a} → {w}");
            let turns = (a - w) / (2.0 * PI);
            // Whole turns to within the round-off of |a| ≤ 15 rad.
            assert!((turns - turns.round()).abs() < 1e-12, "{a} → {w}");
        }
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
    }

    /// 1 deg/h is π/180/3600 rad/s.
    #[test]
    fn rate_conversion() {
        assert!((deg_per_h(PI / 180.0 / 3600.0) - 1.0).abs() < 1e-12);
    }
}
