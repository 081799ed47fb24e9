//! The paper's simplified model in closed form, derived for this rig's conventions
//! (docs/physics.md#closed-forms), at any heading, plus the multibody effects the rig adds to it
//! in closed form: gimbal rectification, the velocity bias it leaves in an integrating loop,
//! the turn of the level frame about the vertical, and the Cardan (gimbal) error.
//!
//! Linearised loop (paper eq. 1–2): `β̇ = −C(p)·s`, with `C(p) = ε + κ/p` (κ = k_i/H; positional
//! κ = 0, integral ε = 0), sensor `s = G(p)·(β + u)`, `u = W_N/g`. At heading ψ the deck's small
//! tilt is the rotation vector θ·starboard + φ·bow; for H North its components are
//! `θ' = θ cos ψ + φ sin ψ` about East (across H) and `φ' = φ cos ψ − θ sin ψ` about North
//! (about H). The gimbal centre, z_c above the rolling centre, moves North by −z_c·θ', so
//! `u = −z_c θ̈'/g`; the deck normal leans East by φ', so the correction torque precesses H
//! in azimuth: `α̇ = (M/H)·φ'`. For sinusoids the constant part of a product is `½·Re(x̂·ŷ*)`,
//! hence (complex amplitudes at p = iσ)
//!
//! `β̂ = −C G û / (iσ + C G)`,  `(C s)^ = C G iσ û / (iσ + C G)`,  `ω = −½·Re[(C s)^ · φ̂'*]`,
//!
//! with `θ̂ = θ_m`, `φ̂ = φ_m e^{iΔ}`, `û = z_c σ² θ̂'/g`. Heading North (θ' = θ, φ' = φ), positional
//! correction and an ideal sensor (G = 1) give the paper's estimate (eq. 5):
//! `ω = −(A/2)·sin(Δ + γ₁)`, `A = ε z_c θ_m φ_m σ³ / (g √(ε²+σ²))`, `γ₁ = atan(σ/ε)`; and the
//! tilt amplitude (eq. 3) `β_m = ε z_c θ_m σ² / (g √(ε²+σ²))`. Heading East the roles of pitch
//! and roll swap and the sign of the drift flips; at intercardinal headings a term
//! `∝ sin 2ψ·(φ_m² − θ_m²)` appears. Sign: with α clockwise from North and θ, φ as in
//! docs/conventions.md, pitch and roll in phase heading North give a negative (anticlockwise)
//! drift.
//!
//! One concept per file: bias · cardan · imperfections · level_frame · model · nutation · positional · recorded · response.

mod bias;
mod cardan;
mod imperfections;
mod level_frame;
mod model;
mod nutation;
mod positional;
mod recorded;
mod response;

pub use bias::*;
pub use cardan::*;
pub use imperfections::*;
pub use level_frame::*;
pub use model::*;
pub use nutation::*;
pub use positional::*;
pub use recorded::*;
pub use response::*;
