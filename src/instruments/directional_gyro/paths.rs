//! Entity paths of the recording, shared by the recorder and the viewer layout: one subtree
//! under `plots/` per time-series view (one unit per subtree), and the series tests read back.

/// Entity subtrees under `plots/`: one time-series view each (one unit per subtree).
pub mod plot {
    pub const AZIMUTH: &str = "azimuth";
    pub const TILT: &str = "tilt";
    pub const GIMBAL: &str = "gimbal";
    pub const HEADING: &str = "heading";
    pub const SENSOR: &str = "sensor";
    pub const TORQUE: &str = "torque";
    pub const VELOCITY: &str = "velocity";
    pub const DECK: &str = "deck";
}

/// Entity of α − α₀ (deg).
pub const ALPHA_PATH: &str = "plots/azimuth/alpha_minus_alpha0_deg";
/// Entity of the closed-form drift line ω_analytic·t (deg), on the same plot as α − α₀.
pub const ANALYTIC_PATH: &str = "plots/azimuth/analytic_drift_line_deg";
/// Entity of β (deg).
pub const BETA_PATH: &str = "plots/tilt/beta_deg";
