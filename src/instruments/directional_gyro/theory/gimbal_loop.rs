//! The correction loop with the gimbals' dynamics, for one harmonic of the rolling
//! (docs/physics.md#the-gimbals-in-the-loop): the inertias and bearing dampings of the two
//! gimbal axes in the first-order response, and the constant parts that the products of its
//! amplitudes leave — the drift beyond the paper's, the tilt rates, the reading's offset — and
//! the slow loop's gains and start values they set (crate::instruments::directional_gyro::theory::slow_loop).
//!
//! First order (complex amplitudes at p = iσ, H along North, θ', φ' the deck's tilts across and
//! about H, û = z_c σ² θ̂'/g): the inner-axis (x̂) and outer-axis (n) equations
//!
//! `H p α̂ + (c_i + I_i p) p β̂ = c_i p θ̂'`,
//! `−(c_o + I_o p) p α̂ + H (p + C G) β̂ = −H C G û`:
//!
//! the inner bearing, dragged by the pitch across H, swings H in azimuth (α̂ ≈ c_i θ̂'/H); the
//! outer axis' inertia and damping, swung with it, tilt H (β̂ ≈ (c_o + I_o p) α̂/H); the
//! loop's correction is the paper's.

use crate::base::units::G_M_S2;
use crate::instruments::directional_gyro::theory::analytic::{Instrument, LoopModel, Rolling};
use nalgebra::Complex;

type C64 = Complex<f64>;

/// The gimbal parameters these forms depend on (SI), from [`Instrument`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gimbals {
    /// H (N·m·s).
    pub h_n_m_s: f64,
    /// I_i, about the inner axis: housing, rotor, pendulum (kg·m²).
    pub inner_inertia_kg_m2: f64,
    /// I_o, about the outer axis: the outer gimbal and all it carries (kg·m²).
    pub outer_inertia_kg_m2: f64,
    /// I_g, the outer gimbal's own part of I_o (kg·m²).
    pub outer_gimbal_inertia_kg_m2: f64,
    /// I_s, the housing about the spin axis (kg·m²).
    pub housing_spin_inertia_kg_m2: f64,
    /// J and the spin servo's kv: the rotor dragged about H (J_eff = J·kv/(kv + iσJ)).
    pub rotor_spin_inertia_kg_m2: f64,
    pub spin_servo_kv_n_m_s_rad: f64,
    /// c_i, c_o, the bearings' viscous damping (N·m·s/rad).
    pub inner_damping_n_m_s_rad: f64,
    pub outer_damping_n_m_s_rad: f64,
    /// m·l of the pendulum bob below the gimbal centre (kg·m).
    pub pendulosity_kg_m: f64,
    /// m_h·g·d of a housing whose centre of mass sits d along its own z axis (N·m): its weight
    /// about the inner axis is m_h·g·d·s, s the apparent tilt (docs/physics.md#instrument-imperfections).
    pub housing_pendulosity_n_m: f64,
}

impl Gimbals {
    pub fn of(ins: &Instrument) -> Gimbals {
        Gimbals {
            h_n_m_s: ins.h_n_m_s,
            inner_inertia_kg_m2: ins.inner_inertia_kg_m2,
            outer_inertia_kg_m2: ins.outer_inertia_kg_m2,
            outer_gimbal_inertia_kg_m2: ins.outer_gimbal_inertia_kg_m2,
            housing_spin_inertia_kg_m2: ins.housing_spin_inertia_kg_m2,
            rotor_spin_inertia_kg_m2: ins.rotor_spin_inertia_kg_m2,
            spin_servo_kv_n_m_s_rad: ins.spin_servo_kv_n_m_s_rad,
            inner_damping_n_m_s_rad: ins.inner_damping_n_m_s_rad,
            outer_damping_n_m_s_rad: ins.outer_damping_n_m_s_rad,
            pendulosity_kg_m: ins.pendulum_mass_kg * ins.pendulum_length_m,
            housing_pendulosity_n_m: 0.0,
        }
    }

    /// I_Sz = I_o − I_g: the housing and rotor about the outer axis (kg·m²).
    fn housing_vertical_inertia_kg_m2(&self) -> f64 {
        self.outer_inertia_kg_m2 - self.outer_gimbal_inertia_kg_m2
    }

    /// J_eff(σ) = J·kv/(kv + iσJ): the rotor's share of the housing's swing about H (kg·m²).
    fn rotor_dragged(&self, sigma: f64) -> C64 {
        let (j, kv) = (self.rotor_spin_inertia_kg_m2, self.spin_servo_kv_n_m_s_rad);
        C64::new(j * kv, 0.0) / C64::new(kv, sigma * j)
    }

    /// I_s + J_eff(σ): what the roll swings about H (kg·m²).
    fn about_h(&self, sigma: f64) -> C64 {
        self.rotor_dragged(sigma) + self.housing_spin_inertia_kg_m2
    }

    /// I_g + I_s + J_eff(σ): what a roll about the axis of the outer gimbal swings (kg·m²).
    fn about_outer_axis_roll(&self, sigma: f64) -> C64 {
        self.about_h(sigma) + self.outer_gimbal_inertia_kg_m2
    }
}

/// The first-order response at the rolling frequency (complex amplitudes, rad; rad/s for the
/// torque per H).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    pub sigma_rad_s: f64,
    /// α̂, β̂: H's azimuth (clockwise) and elevation.
    pub alpha: C64,
    pub beta: C64,
    /// ŝ = G·(β̂ + û): the reading.
    pub reading: C64,
    /// M̂/H = −C·ŝ: the correction torque per H.
    pub torque_per_h: C64,
}

/// The 2×2 system's solution (α̂, β̂) for torques `inner` (about x̂) and `outer` (about n) on
/// top of the loop's own forcing −H·C·G·û on the outer axis (`u` = û); a pendulous housing's
/// torque m_h·g·d·β about the inner axis is in the matrix (its m_h·g·d·û in `inner`).
fn solve(g: &Gimbals, m: &LoopModel, sigma: f64, inner: C64, outer: C64, u: C64) -> (C64, C64) {
    let p = C64::new(0.0, sigma);
    let h = g.h_n_m_s;
    let cg = m.c(p) * m.g(p);
    let a11 = p * h;
    let a12 =
        (p * g.inner_inertia_kg_m2 + g.inner_damping_n_m_s_rad) * p - g.housing_pendulosity_n_m;
    let a21 = -(p * g.outer_inertia_kg_m2 + g.outer_damping_n_m_s_rad) * p;
    let a22 = (p + cg) * h;
    let b2 = outer - cg * u * h;
    let det = a11 * a22 - a12 * a21;
    ((inner * a22 - a12 * b2) / det, (a11 * b2 - a21 * inner) / det)
}

/// The response to the rolling harmonic `r` under loop `m`; `None` on a still deck.
pub fn response(g: &Gimbals, m: &LoopModel, r: &Rolling) -> Option<Response> {
    let sigma = r.freq_rad_s;
    if sigma <= 0.0 {
        return None;
    }
    let p = C64::new(0.0, sigma);
    let u = r.u_hat();
    let inner = r.across_h_hat() * p * g.inner_damping_n_m_s_rad + u * g.housing_pendulosity_n_m;
    let (alpha, beta) = solve(g, m, sigma, inner, C64::new(0.0, 0.0), u);
    let reading = m.g(p) * (beta + u);
    Some(Response { sigma_rad_s: sigma, alpha, beta, reading, torque_per_h: -m.c(p) * reading })
}

/// ⟨x·y⟩ of two sinusoids Im(x̂ e^{iσt}), Im(ŷ e^{iσt}): ½·Re(x̂·ŷ*).
fn mean_product(x: C64, y: C64) -> f64 {
    0.5 * (x * y.conj()).re
}

/// The drift's part from the correction torque (rad/s): `⟨φ'·M⟩/H`, the paper's term (eq. 5)
/// evaluated with the whole first-order tilt.
pub fn correction_drift_rad_s(r: &Rolling, x: &Response) -> f64 {
    mean_product(r.about_h_hat(), x.torque_per_h)
}

/// The drift's part from the gimbals (rad/s): H's azimuth swing α̂ (the inner bearing's drag)
/// turns the outer gimbal with it about the deck normal, which leans by φ' across H — the
/// torque of that swing, (c_o + I_o p)·p·α̂, has an East part that precesses H — and the
/// housing's angular momentum about H and about the outer axis turns with the inner axis:
/// `H·ω_g = ⟨φ'·(c_o α̇ + I_o α̈)⟩ − ⟨(I_s + J_eff − I_Sz)·φ̇'·α̇⟩`.
pub fn gimbal_drift_rad_s(g: &Gimbals, r: &Rolling, x: &Response) -> f64 {
    let p = C64::new(0.0, x.sigma_rad_s);
    let phi = r.about_h_hat();
    let swing = (p * g.outer_inertia_kg_m2 + g.outer_damping_n_m_s_rad) * p * x.alpha;
    let spin = g.about_h(x.sigma_rad_s) - g.housing_vertical_inertia_kg_m2();
    (mean_product(swing, phi) - mean_product(spin * p * phi, p * x.alpha)) / g.h_n_m_s
}

/// The drift per unit mean tilt β̄ of H (1/s): with H elevated by β̄ the roll φ' about North
/// has the part −β̄·φ' about the axis ⟂ H in the vertical plane, which swings the outer gimbal
/// (and the housing and rotor about H with it) about the deck normal:
/// `∂ω/∂β̄ = σ²·|φ̂'|²·Re(I_g + I_s + J_eff)/(2H)`.
///
/// A pendulous housing adds its weight's torque about the inner axis at the apparent tilt,
/// m_h·g·d·γ·β̄/H ([`reading_gain`]).
pub fn drift_per_tilt_per_s(g: &Gimbals, r: &Rolling) -> f64 {
    let s = r.freq_rad_s;
    let roll = s * s * r.about_h_hat().norm_sqr() * g.about_outer_axis_roll(s).re / 2.0;
    (roll + g.housing_pendulosity_n_m * reading_gain(r)) / g.h_n_m_s
}

/// A pendulous housing's constant tilt rate (rad/s), any heading: its weight's torque along
/// the deck normal less its part through the inner axis (docs/physics.md#instrument-imperfections)
/// has the mean −m_h·d·(g + 2·z_c σ²)·⟨θ'φ'⟩ and, with the loop's first-order tilt, −m_h·d·⟨β·f_E⟩:
/// `H·b_h = −(m_h g d)·[(1 + 2 z_c σ²/g)·½Re(θ̂'·φ̂'*) + ½Re(β̂·v̂*)]`.
pub fn housing_tilt_rate_rad_s(g: &Gimbals, r: &Rolling, x: &Response) -> f64 {
    let k = g.housing_pendulosity_n_m;
    let lean = 1.0 + 2.0 * r.offset_m * r.freq_rad_s.powi(2) / G_M_S2;
    -k * (lean * mean_product(r.across_h_hat(), r.about_h_hat())
        + mean_product(x.beta, east_lean(r)))
        / g.h_n_m_s
}

/// v̂ = f̂_E/g = −z_c σ² φ̂'/g: the specific force's East lean at the gimbal centre.
fn east_lean(r: &Rolling) -> C64 {
    r.about_h_hat() * (-r.offset_m * r.freq_rad_s.powi(2) / G_M_S2)
}

/// The drift from the inner bearing's drag by H's mean tilt rate (rad/s): the housing turns
/// against the outer gimbal about the inner axis at the mean rate of β, `ω = −c_i·⟨β̇⟩/H`.
pub fn inner_drag_drift_rad_s(g: &Gimbals, mean_tilt_rate_rad_s: f64) -> f64 {
    -g.inner_damping_n_m_s_rad * mean_tilt_rate_rad_s / g.h_n_m_s
}

/// The tilt rate the first-order response adds to the free gyro's rectification (rad/s): the
/// inner bearing's torque on the tilt rate, whose axis the roll leans by φ', and the outer
/// bearing's drag by the drift ω (rad/s) the outer gimbal follows:
/// `H·δb = c_i·⟨φ'·β̇⟩ + c_o·ω`.
pub fn tilt_rate_rad_s(g: &Gimbals, r: &Rolling, x: &Response, drift_rad_s: f64) -> f64 {
    let p = C64::new(0.0, x.sigma_rad_s);
    (g.inner_damping_n_m_s_rad * mean_product(r.about_h_hat(), p * x.beta)
        + g.outer_damping_n_m_s_rad * drift_rad_s)
        / g.h_n_m_s
}

/// The first-order tilt per unit slow tilt β of H (complex amplitude per rad): with H elevated
/// by β the roll φ' about North has the part −β·φ' about the axis ⟂ H in the vertical plane,
/// which swings the outer gimbal, and the housing and rotor about H with it, about the deck
/// normal: the outer-axis torque −β·(c_o + (I_g + I_s + J_eff)·p)·p·φ̂', answered by the loop
/// and the gimbals like any other.
pub fn tilted_response(g: &Gimbals, m: &LoopModel, r: &Rolling) -> (C64, C64) {
    let s = r.freq_rad_s;
    let p = C64::new(0.0, s);
    let forcing =
        -(p * g.about_outer_axis_roll(s) + g.outer_damping_n_m_s_rad) * p * r.about_h_hat();
    solve(g, m, s, C64::new(0.0, 0.0), forcing, C64::new(0.0, 0.0))
}

/// The tilt rate per unit tilt λ (1/s) of H elevated by β (docs/physics.md#the-slow-loop):
/// the deck normal's lean β·θ' in H's tilted frame turns the outer-axis torque's first-order
/// part into one along the tilt, the inner bearing's torque on the response to the tilt
/// ([`tilted_response`]) leans with the roll, the housing's swing about H turns with the pitch,
/// and the drift's own dependence on β drags the outer bearing:
///
/// `H·λ = −⟨θ'·Q⟩ + c_i·⟨φ'·β̇_λ⟩ + (I_s + J_eff − I_Sz)·⟨α̇·θ̇'⟩ + c_o·H·∂ω/∂β`,
///
/// Q = M + (c_o + I_o p)·p·α the outer-axis torque.
pub fn tilt_coupling_per_s(g: &Gimbals, m: &LoopModel, r: &Rolling, x: &Response) -> f64 {
    let s = x.sigma_rad_s;
    let p = C64::new(0.0, s);
    let h = g.h_n_m_s;
    let (theta, phi) = (r.across_h_hat(), r.about_h_hat());
    let q =
        x.torque_per_h * h + (p * g.outer_inertia_kg_m2 + g.outer_damping_n_m_s_rad) * p * x.alpha;
    let (_, beta_l) = tilted_response(g, m, r);
    let spin = g.about_h(s).re - g.housing_vertical_inertia_kg_m2();
    (-mean_product(q, theta)
        + g.inner_damping_n_m_s_rad * mean_product(phi, p * beta_l)
        + spin * mean_product(p * x.alpha, p * theta))
        / h
        + g.outer_damping_n_m_s_rad * drift_per_tilt_per_s(g, r) / h
}

/// The reading's constant part at β = 0 (rad): the ideal sensor measures the elevation of H
/// above the plane ⟂ the specific force f, `ĥ·f/|f| ⊃ α·f_E/g`, and H's azimuth swing meets the
/// East acceleration z_c·φ̈' of the gimbal centre: `s₀ = ⟨α·f_E⟩/g = ½Re(α̂·v̂*)`,
/// `v̂ = −z_c σ² φ̂'/g`.
pub fn reading_offset_rad(r: &Rolling, x: &Response) -> f64 {
    mean_product(x.alpha, east_lean(r))
}

/// γ, the ideal sensor's gain for a slow tilt: the elevation of H (North, tilted by β) above
/// the plane ⟂ f is asin(sin β·cos χ_E) for an East lean χ_E of f (a North lean adds to it
/// exactly), so `γ = ⟨cos χ_E⟩ = 1 − |v̂|²/4`.
pub fn reading_gain(r: &Rolling) -> f64 {
    let v = r.about_h_hat().norm() * r.offset_m * r.freq_rad_s.powi(2) / G_M_S2;
    1.0 - 0.25 * v * v
}

/// η, the correction torque's effect on a slow tilt per unit of the linear loop's: the torque
/// M about the deck normal n turns H at M·(n·e_β)/(H·(1 − (n·ĥ)²)), whose mean over the
/// rolling is `1 + (|θ̂'|² − |φ̂'|²)/4`; and on the slow time scale the inner bearing's drag
/// by the tilt rate (α̇ = −c_i β̇/H) puts c_o·α̇ back on the outer axis, `÷ (1 + c_o c_i/H²)`.
pub fn torque_gain(g: &Gimbals, r: &Rolling) -> f64 {
    let lean = 0.25 * (r.across_h_hat().norm_sqr() - r.about_h_hat().norm_sqr());
    (1.0 + lean) * slow_drag_gain(g)
}

/// 1/(1 + c_o c_i/H²): any slow tilt rate's share left by the bearings' mutual drag.
pub fn slow_drag_gain(g: &Gimbals) -> f64 {
    1.0 / (1.0 + g.outer_damping_n_m_s_rad * g.inner_damping_n_m_s_rad / g.h_n_m_s.powi(2))
}

/// The slow tilt's start value (rad) for a gyro started level with no rate across H, on top of
/// its initial tilt: minus the periodic tilt at t = 0 — the first-order −Im(β̂), of which the
/// nutation the start excites gives back the gyroscopic part I_o·α̇(0)/H = I_o σ Re(α̂)/H, and
/// the second-order 2σ tilt's value at t = 0 ([`second_harmonic_tilt_at_start_rad`]).
pub fn start_tilt_rad(g: &Gimbals, r: &Rolling, x: &Response) -> f64 {
    -x.beta.im + g.outer_inertia_kg_m2 * x.sigma_rad_s * x.alpha.re / g.h_n_m_s
        - second_harmonic_tilt_at_start_rad(g, r)
}

/// The periodic 2σ tilt of H at t = 0 (rad) (docs/physics.md#the-slow-loop): the outer
/// bearing's drag by the gimbal error e = −½(θ'φ' + θφ), the outer axis' angular momentum
/// −(I_g + I_s + J_eff)·θ'·φ̇', and the 2σ parts of the rectification's torques (the housing
/// about H, the inner bearing, the pendulum's P(σ)), integrated. Each product x·y of two
/// harmonics has the 2σ part −½Re(x̂ŷ e^{2iσt}), whose integral is −Im(x̂ŷ)/(4σ) at t = 0. The
/// loop's first-order tilt β̂ is left out of the products (1e-3 of θ' in the Schuler loop; in a
/// loop with ε the start decays within the settling time).
pub fn second_harmonic_tilt_at_start_rad(g: &Gimbals, r: &Rolling) -> f64 {
    let s = r.freq_rad_s;
    let p = C64::new(0.0, s);
    let (theta, phi) = (r.across_h_hat(), r.about_h_hat());
    let cross = theta * phi;
    let chain = r.pitch_hat() * r.roll_hat();
    let pend = g.pendulosity_kg_m / G_M_S2 * (G_M_S2 + r.offset_m * s * s).powi(2)
        - g.housing_pendulosity_n_m * (1.0 + 2.0 * r.offset_m * s * s / G_M_S2);
    (-0.25 * g.outer_damping_n_m_s_rad * (cross + chain).re
        - 0.5 * (theta * g.about_outer_axis_roll(s) * p * phi).re
        - 0.25 * s * (g.about_h(s) * cross).im
        + 0.25 * g.inner_damping_n_m_s_rad * cross.re
        - pend * cross.im / (4.0 * s))
        / g.h_n_m_s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> (Gimbals, Rolling) {
        let g = Gimbals {
            h_n_m_s: 0.05,
            inner_inertia_kg_m2: 3.12e-4,
            outer_inertia_kg_m2: 5.12e-4,
            outer_gimbal_inertia_kg_m2: 2e-4,
            housing_spin_inertia_kg_m2: 2e-4,
            rotor_spin_inertia_kg_m2: 2e-5,
            spin_servo_kv_n_m_s_rad: 2e-3,
            inner_damping_n_m_s_rad: 2e-4,
            outer_damping_n_m_s_rad: 2e-4,
            pendulosity_kg_m: 2.5e-6,
            housing_pendulosity_n_m: 0.0,
        };
        let r = Rolling {
            offset_m: 2.0,
            pitch_amp_rad: 0.05,
            roll_amp_rad: 0.05,
            freq_rad_s: 1.0,
            roll_phase_rad: 0.0,
            heading_rad: 0.0,
        };
        (g, r)
    }

    /// The full 2×2 solution against its leading terms on the Schuler loop: α̂ = c_i θ̂'/H and
    /// β̂ = (c_o + iσ I_o)·α̂/H plus the loop's own κ·û/(σ² − κ); the terms left out are of the
    /// order of (σ/ω_n)² = 6e-5 and c_i c_o/H² = 1.6e-5: bound 2e-4.
    #[test]
    fn response_has_its_leading_terms() {
        let (g, r) = paper();
        let k = 9.81 / 6.371e6;
        let m = LoopModel { eps_per_s: 0.0, kappa_per_s2: k, sensor: None, delay_s: 0.0 };
        let x = response(&g, &m, &r).unwrap();
        let a = C64::new(2e-4 * 0.05 / 0.05, 0.0);
        assert!((x.alpha - a).norm() < 2e-4 * a.norm(), "{:?}", x.alpha);
        let b = C64::new(2e-4, 5.12e-4) * a / 0.05 + k * r.u_hat() / (1.0 - k);
        assert!((x.beta - b).norm() < 2e-4 * b.norm(), "{:?} vs {b:?}", x.beta);
    }
}
