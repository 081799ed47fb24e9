//! The gimbal loop's characteristic roots and the nutation's growth.

use nalgebra::Complex;

/// Roots of the linearised gimbal dynamics with positional correction on the outer axis and
/// viscous bearing damping (docs/physics.md#nutation-and-bearing-damping). Small angles, H along the rotor axis:
/// `I_i b̈ + c_i ḃ − H ȧ = 0`, `I_o ä + c_o ȧ + H ḃ = −k b`  ⇒
/// `I_o I_i s³ + (I_o c_i + I_i c_o) s² + (c_o c_i + H²) s + k H = 0`.
/// Without damping: `s³ + ω_n² s + ε ω_n² = 0`, slow root ≈ −ε, nutation pair at Re = +ε/2.
pub fn gimbal_roots(
    h_n_m_s: f64,
    inner_kg_m2: f64,
    outer_kg_m2: f64,
    c_inner: f64,
    c_outer: f64,
    k_n_m_rad: f64,
) -> [Complex<f64>; 3] {
    let a3 = outer_kg_m2 * inner_kg_m2;
    let a2 = (outer_kg_m2 * c_inner + inner_kg_m2 * c_outer) / a3;
    let a1 = (c_outer * c_inner + h_n_m_s * h_n_m_s) / a3;
    let a0 = k_n_m_rad * h_n_m_s / a3;
    let companion = nalgebra::Matrix3::new(-a2, -a1, -a0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let ev = companion.complex_eigenvalues();
    [ev[0], ev[1], ev[2]]
}

/// The nutation pair's growth rate (real part, 1/s) and frequency (rad/s).
pub fn nutation_growth(roots: &[Complex<f64>; 3]) -> (f64, f64) {
    let r = roots.iter().max_by(|a, b| a.im.abs().total_cmp(&b.im.abs())).expect("three roots");
    (r.re, r.im.abs())
}
