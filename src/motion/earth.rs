//! The spherical, rotating Earth the vehicle moves on, and the level frame (ENU) at a point of
//! its track: attitude, gravity, the rolling centre's inertial motion, the frame's rotation.

use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// The spherical Earth the vehicle moves on, in MuJoCo's inertial world. At t = 0 the world
/// frame is the level frame (ENU) at the start point, the Earth's centre at (0, 0, −R).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Earth {
    pub radius_m: f64,
    /// Plumb-line gravity magnitude at rest on the Earth (m/s²).
    pub g_m_s2: f64,
    /// Earth's rotation rate (0 when off).
    pub omega_rad_s: f64,
    pub lat0_rad: f64,
    /// Earth frame → world at t = 0 (rows: East, North, Up at the start point).
    m0: Matrix3<f64>,
    /// Start point in the Earth frame (m).
    p0_e: Vector3<f64>,
}

/// Position on the track: latitude, longitude from the start, and rates.
#[derive(Debug, Clone, Copy)]
pub(super) struct Track {
    pub(super) t: f64,
    pub(super) lat: f64,
    pub(super) lat_d: f64,
    pub(super) lat_dd: f64,
    pub(super) lon: f64,
    pub(super) lon_d: f64,
    pub(super) lon_dd: f64,
}

/// The level frame at one instant, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Columns: East, North, Up of the local level frame.
    pub r_level: Rotation3<f64>,
    /// Gravity to set in MuJoCo (m/s²): plumb line −g·Up plus the centripetal acceleration of
    /// an Earth-fixed point, so that at rest on the rotating Earth the specific force is g·Up.
    pub gravity_m_s2: Vector3<f64>,
    /// Rolling centre relative to its start (m), velocity, acceleration (inertial).
    pub position_m: Vector3<f64>,
    pub velocity_m_s: Vector3<f64>,
    pub acceleration_m_s2: Vector3<f64>,
    /// d(Up)/dt (1/s).
    pub up_rate: Vector3<f64>,
    /// Angular velocity of the level frame (world, rad/s) and its derivative (rad/s²).
    pub omega_rad_s: Vector3<f64>,
    pub omega_dot_rad_s2: Vector3<f64>,
}

impl Default for Level {
    fn default() -> Self {
        Level {
            r_level: Rotation3::identity(),
            gravity_m_s2: Vector3::new(0.0, 0.0, -G_M_S2),
            position_m: Vector3::zeros(),
            velocity_m_s: Vector3::zeros(),
            acceleration_m_s2: Vector3::zeros(),
            up_rate: Vector3::zeros(),
            omega_rad_s: Vector3::zeros(),
            omega_dot_rad_s2: Vector3::zeros(),
        }
    }
}

impl Earth {
    /// Earth-frame unit vectors (East, North, Up) at latitude λ and longitude ℓ.
    fn enu(lat: f64, lon: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (sl, cl) = lat.sin_cos();
        let (so, co) = lon.sin_cos();
        (
            Vector3::new(-so, co, 0.0),
            Vector3::new(-sl * co, -sl * so, cl),
            Vector3::new(cl * co, cl * so, sl),
        )
    }

    pub fn new(radius_m: f64, g_m_s2: f64, omega_rad_s: f64, lat0_rad: f64) -> Earth {
        let (e, n, u) = Self::enu(lat0_rad, 0.0);
        let m0 = Matrix3::from_rows(&[e.transpose(), n.transpose(), u.transpose()]);
        Earth { radius_m, g_m_s2, omega_rad_s, lat0_rad, m0, p0_e: u * radius_m }
    }

    /// The level frame at a point of the track: [`Earth::frame`] turned by the Earth's
    /// rotation to `k.t` ([`Earth::turned`]).
    pub(super) fn level(&self, k: &Track) -> Level {
        self.turned(k.t, &self.frame(k))
    }

    /// What the level frame at a point of the track is in the Earth's own (rotating) frame:
    /// independent of time for a vehicle that stays in place, so computed once for it.
    pub(super) fn frame(&self, k: &Track) -> EarthFrame {
        let r = self.radius_m;
        // enu() inlined: each sine and cosine once.
        let (sl, cl) = k.lat.sin_cos();
        let (so, co) = k.lon.sin_cos();
        let (e, n, u) = (
            Vector3::new(-so, co, 0.0),
            Vector3::new(-sl * co, -sl * so, cl),
            Vector3::new(cl * co, cl * so, sl),
        );
        // P_E = R·u(λ, ℓ); u_λ = n, u_ℓ = cos λ·e, u_λλ = −u, u_λℓ = −sin λ·e,
        // u_ℓℓ = −cos λ·(cos ℓ, sin ℓ, 0).
        let p_e = u * r;
        let pd_e = (n * k.lat_d + e * (cl * k.lon_d)) * r;
        let u_ll = Vector3::new(-cl * co, -cl * so, 0.0);
        let pdd_e = (-u * k.lat_d.powi(2) - e * (2.0 * sl * k.lat_d * k.lon_d)
            + u_ll * k.lon_d.powi(2)
            + n * k.lat_dd
            + e * (cl * k.lon_dd))
            * r;
        let w = Vector3::new(0.0, 0.0, self.omega_rad_s);
        let centripetal = w.cross(&w.cross(&p_e));
        EarthFrame {
            enu: Matrix3::from_columns(&[e, n, u]),
            p_e,
            gravity: -u * self.g_m_s2 + centripetal,
            velocity: w.cross(&p_e) + pd_e,
            acceleration: centripetal + w.cross(&pd_e) * 2.0 + pdd_e,
            up_rate: w.cross(&u) + n * k.lat_d + e * (cl * k.lon_d),
            // Level frame relative to the Earth turns at ℓ̇ about the pole and −λ̇ about East:
            // ω_L = Ω + ℓ̇·ẑ − λ̇·e; d/dt in the world adds Ω × (·), and ė = −(cos ℓ, sin ℓ, 0)·ℓ̇.
            omega: w + Vector3::z() * k.lon_d - e * k.lat_d,
            omega_dot: w.cross(&(Vector3::z() * k.lon_d - e * k.lat_d)) + Vector3::z() * k.lon_dd
                - e * k.lat_dd
                + Vector3::new(co, so, 0.0) * (k.lat_d * k.lon_d),
        }
    }

    /// The level frame in the world at `t`: `f` turned by the Earth's rotation Ω·t.
    pub(super) fn turned(&self, t: f64, f: &EarthFrame) -> Level {
        let (sw, cw) = (self.omega_rad_s * t).sin_cos();
        let rot = Matrix3::new(cw, -sw, 0.0, sw, cw, 0.0, 0.0, 0.0, 1.0);
        // Earth frame → world now: the start's frame after the Earth's turn Ω·t.
        let m = self.m0 * rot;
        Level {
            r_level: Rotation3::from_matrix_unchecked(m * f.enu),
            gravity_m_s2: m * f.gravity,
            // Difference taken in the Earth frame (rotated) to keep it small and exact at t = 0.
            position_m: self.m0 * (rot * f.p_e - self.p0_e),
            velocity_m_s: m * f.velocity,
            acceleration_m_s2: m * f.acceleration,
            up_rate: m * f.up_rate,
            omega_rad_s: m * f.omega,
            omega_dot_rad_s2: m * f.omega_dot,
        }
    }
}

/// The level frame at a point of the track in the Earth's frame (what [`Earth::turned`] turns
/// into the world): its axes, the point, and the vectors of [`Level`] before the turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct EarthFrame {
    /// Columns: East, North, Up.
    enu: Matrix3<f64>,
    /// The point (m).
    p_e: Vector3<f64>,
    gravity: Vector3<f64>,
    velocity: Vector3<f64>,
    acceleration: Vector3<f64>,
    up_rate: Vector3<f64>,
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
}

/// Turn of the level frame about the local vertical (rad/s), the apparent drift of a DG that
/// keeps its azimuth in space (docs/physics.md#earth-rate): the Earth's rate
/// `Ω_E·sin(lat)` (when it turns) plus the transport rate of a vehicle moving East at V_E over
/// the sphere, `V_E·tan(lat)/R`. Anticlockwise seen from above in the north, so α, clockwise
/// from North, grows at this rate.
pub fn level_vertical_rate_rad_s(
    earth_rotation: bool,
    latitude_rad: f64,
    east_speed_m_s: f64,
) -> f64 {
    let earth = if earth_rotation { EARTH_RATE_RAD_S * latitude_rad.sin() } else { 0.0 };
    earth + east_speed_m_s * latitude_rad.tan() / EARTH_RADIUS_M
}
