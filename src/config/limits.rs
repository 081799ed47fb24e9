//! Bounds of what one run can hold or resolve, shared by the scenario's checks and the plant.

/// RK4 on an undamped oscillator ẍ = −ω²x multiplies the amplitude per step by
/// |R(iω·dt)| = √(1 − x⁶/72 + x⁸/576) ≈ 1 − x⁶/144 (x = ω·dt) and advances the phase with a
/// relative frequency error ≈ x⁴/120; it is unstable above x = 2√2 ≈ 2.83. At x = 0.5 the
/// amplitude error is 1.1e-4 per step and the frequency error 5e-4, a numerical damping rate
/// ω·x⁵/144 = 0.027 1/s for the 125 rad/s nutation: 5% of the model's bearing damping
/// (≈ 0.5 1/s), with a 5.7× margin to the stability limit for the angle-dependent rise of the
/// nutation frequency. At the rig's default (x = 0.25) these are 64× smaller; tests/trust.rs
/// measures the drift's change between x = 0.25 and 0.125 (< 1%).
pub const MAX_OMEGA_DT: f64 = 0.5;

/// Upper bound on the number of `[[motion.harmonics]]` entries (each costs a sine per step).
pub const MAX_HARMONICS: usize = 1000;

/// Upper bound on `sim.duration_s × sim.record_hz`: every observation is kept in memory for
/// the estimates (≈ 200 bytes each, so 1e7 samples ≈ 2 GB).
pub const MAX_SAMPLES: f64 = 1e7;
