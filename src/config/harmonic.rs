//! One sinusoidal component of the deck motion: the unit both the `[[motion.harmonics]]` keys
//! and a realised wave spectrum are made of.

use serde::{Deserialize, Serialize};

/// One harmonic of the deck motion: `θ = θ_m sin(σt + p_θ)`, `φ = φ_m sin(σt + p_φ)`,
/// heave `z = z_m sin(σt + p_z)`, phases relative to t = 0. Every key but the frequency
/// defaults to 0.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct MotionHarmonic {
    /// σ (rad/s), > 0; required.
    pub frequency_rad_s: f64,
    #[serde(default)]
    pub pitch_amplitude_deg: f64,
    #[serde(default)]
    pub roll_amplitude_deg: f64,
    #[serde(default)]
    pub pitch_phase_deg: f64,
    #[serde(default)]
    pub roll_phase_deg: f64,
    #[serde(default)]
    pub heave_amplitude_m: f64,
    #[serde(default)]
    pub heave_phase_deg: f64,
}
