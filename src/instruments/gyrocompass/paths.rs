//! Entity paths of the gyro-compass recording (docs/gyrocompass.md#recording), shared by its
//! recorder and its layout: one subtree under `plots/` per time-series view (one unit per
//! subtree), and the settle spiral under `spiral/`.

/// Subtrees under `plots/`.
pub const HEADING_ERROR: &str = "heading_error";
pub const TILT: &str = "spin_tilt";
pub const DECK: &str = "deck";
pub const SPEED: &str = "vehicle_speed";
pub const COURSE: &str = "vehicle_heading";
/// Indication minus true heading, multibody (deg).
pub const HEADING_ERROR_PATH: &str = "plots/heading_error/heading_error_deg";
/// The closed-form settle point as a heading error at each instant's speed, course and
/// latitude (deg).
pub const SETTLE_POINT_PATH: &str = "plots/heading_error/settle_point_deg";
/// The spin axis' tilt, North end up (deg), and its closed-form settle tilt (deg).
pub const TILT_PATH: &str = "plots/spin_tilt/tilt_deg";
pub const SETTLE_TILT_PATH: &str = "plots/spin_tilt/settle_tilt_deg";
/// Deck pitch and roll (deg).
pub const DECK_PATH: &str = "plots/deck/attitude_deg";
/// The vehicle's speed over ground (m/s) and true heading (deg).
pub const SPEED_PATH: &str = "plots/vehicle_speed/speed_m_s";
pub const COURSE_PATH: &str = "plots/vehicle_heading/heading_deg";
/// Root of the settle spiral's 2-D view.
pub const SPIRAL: &str = "spiral";
/// The spiral's plane: a display transform (tilt drawn upwards and magnified) over
/// positions logged in true units.
pub const SPIRAL_PLANE: &str = "spiral/plane";
/// The spin axis' (azimuth α East of North, tilt θ) in the level frame (deg, deg).
pub const SPIRAL_PATH: &str = "spiral/plane/azimuth_tilt_deg";
/// The closed-form settle point (α_s, θ_s) (deg, deg), logged when it moves.
pub const SPIRAL_SETTLE_PATH: &str = "spiral/plane/settle_point_deg";
/// The meridian (α = 0) and the level (θ = 0) across the spiral (deg, deg).
pub const SPIRAL_AXES_PATH: &str = "spiral/plane/axes_deg";
/// Their names, at their ends.
pub const SPIRAL_AXIS_NAMES_PATH: &str = "spiral/plane/axis_names_deg";
