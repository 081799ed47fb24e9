//! The record of the gyro-compass's closed forms after a manoeuvre (computed by
//! `theory::ballistic`), as the summary's `analytic.manoeuvre` carries it.

use serde::Serialize;

/// The closed forms of a manoeuvre from `start_s` to `end_s`
/// (docs/gyrocompass.md#after-a-manoeuvre),
/// in heading error (indication minus true heading = −α, deg) where not said otherwise.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ManoeuvreForms {
    pub start_s: f64,
    pub end_s: f64,
    /// The manoeuvre's length over the damped period after it.
    pub duration_over_period: f64,
    /// (P/H)·R·ω_N/g before the manoeuvre: 1 Schuler-tuned.
    pub schuler_ratio: f64,
    /// V_N after minus before (m/s).
    pub north_speed_change_m_s: f64,
    /// Short manoeuvre: the ballistic deflection (P/H)·ΔV_N/g, the settle point's move (the
    /// `Forms` after minus before: speed, damping and apparent-vertical errors) and their
    /// difference, the offset the compass is left with.
    pub ballistic_deflection_deg: f64,
    pub settle_change_deg: f64,
    pub short_residual_deg: f64,
    /// The linear response along the prescribed trajectory: the heading error's change over
    /// the manoeuvre, the new settle point (`compass_ballistic::settle_point` after), the offset from it at the
    /// manoeuvre's end, the swing's envelope there, its first extreme after the end (offset
    /// and time after the end) and the largest offset from the end on (signed).
    pub deflection_deg: f64,
    pub settle_heading_error_deg: f64,
    pub residual_deg: f64,
    pub swing_amplitude_deg: f64,
    pub first_extreme_deg: f64,
    pub first_extreme_after_s: f64,
    pub max_departure_deg: f64,
    /// One extreme over the one before after the manoeuvre, and the damped period (s).
    pub swing_ratio: f64,
    pub period_s: f64,
}
