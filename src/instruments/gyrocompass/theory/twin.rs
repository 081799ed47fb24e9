//! The twin-gyro compass's own closed forms (docs/gyrocompass.md#the-twin-gyro-compass): two
//! rotors of angular momentum H each, their spin axes in the sphere's horizontal plane at ±α
//! from its North axis y, each in a frame hinged about the sphere's vertical and linked so
//! that the two turn equally and oppositely (the scissor angle ε, each rotor's turn towards
//! the North axis), against a spring K with a dashpot b.
//!
//! - Their momenta add to H_eff = 2·H·cos(α − ε) along y: the sphere seeks the meridian as the
//!   single-gyro compass does with H_eff (`theory::forms` with the design's H = H_eff).
//! - Across y they cancel, but the sphere's turn q about y precesses each about the vertical,
//!   the two oppositely: the scissor's equation and the sphere's about y are
//!
//!   ```text
//!   2·J_f·ε̈ + b·ε̇ + K·ε = H_s·q,          H_s = 2·H·sin(α − ε)
//!   B·β̈ + c·(β̇ − W_y) + H_s·ε̇ = P·(f_x/g − β)
//!   ```
//!
//!   (J_f a frame's inertia about its hinge with its rotor, B the sphere's about y, c the
//!   liquid's drag, P the pendulous moment, f_x the specific force across the North axis):
//!   a gyroscopic pair, whose slow pair is the linkage's own mode and whose coupling makes the
//!   sphere stiff about y at the sea's frequencies — the intercardinal rolling error's swing β
//!   is cut from P·f_x/(g·(P − ω²·B)) to ≈ −P·f_x·(K − 2·J_f·ω²)/(g·H_s²·ω²).
//! - On the rotating Earth the sphere turns steadily about y at the level frame's rate along
//!   it, q_s = ω_N·cos α + ω_E·sin α: the scissor stands at ε_s = H_s·q_s/K.
//!
//! No MuJoCo here.

use nalgebra::Complex;
use serde::Serialize;
use std::f64::consts::PI;

/// The linkage and the rotors as simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linkage {
    /// Each rotor's angular momentum J·Ω (N·m·s).
    pub rotor_h_n_m_s: f64,
    /// α: each spin axis' angle from the sphere's North axis at ε = 0 (rad).
    pub half_angle_rad: f64,
    /// The scissor's inertia 2·J_f: both frames with their rotors about their hinges (kg·m²).
    pub scissor_inertia_kg_m2: f64,
    /// K: the spring's stiffness on ε (N·m/rad).
    pub stiffness_n_m_rad: f64,
    /// b: the dashpot on ε (N·m·s/rad).
    pub damping_n_m_s_rad: f64,
}

/// The sphere about its North axis as the linkage's mode sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollAxis {
    /// B: the sphere's inertia about its North axis through the joint, rotors included (kg·m²).
    pub inertia_kg_m2: f64,
    /// c: the liquid's drag (N·m·s/rad).
    pub viscous_n_m_s_rad: f64,
    /// P = m·g·l: the sphere's pendulous moment (N·m).
    pub pendulous_n_m: f64,
}

/// The linkage's own mode: the slow pair of [`Linkage::roots`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnMode {
    pub period_s: f64,
    pub damping_ratio: f64,
}

/// The twin-gyro's closed forms in a run's summary (`analytic.linkage`).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct LinkageForms {
    /// The linkage's own mode: its period (s) and damping ratio; null when the dashpot
    /// overdamps it.
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    /// The scissor at rest under the level frame's rate about the North axis (deg).
    pub rest_scissor_deg: f64,
    /// H_eff = 2·H·cos(α − ε) there (N·m·s).
    pub effective_h_n_m_s: f64,
}

impl Linkage {
    /// H_s = 2·H·sin(α − ε): the coupling between the sphere's turn about its North axis and
    /// the scissor's (N·m·s).
    pub fn coupling_n_m_s(&self, scissor_rad: f64) -> f64 {
        2.0 * self.rotor_h_n_m_s * (self.half_angle_rad - scissor_rad).sin()
    }

    /// H_eff = 2·H·cos(α − ε): the rotors' momentum along the sphere's North axis (N·m·s).
    pub fn effective_h_n_m_s(&self, scissor_rad: f64) -> f64 {
        2.0 * self.rotor_h_n_m_s * (self.half_angle_rad - scissor_rad).cos()
    }

    /// The scissor's rest under the sphere's steady turn `q_rad_s` about its North axis:
    /// K·ε = 2·H·sin(α − ε)·q (rad), by fixed-point iteration (ε ≈ H_s·q/K is ~1e-3 rad: each
    /// sweep gains three digits).
    pub fn static_scissor_rad(&self, q_rad_s: f64) -> f64 {
        let mut e = 0.0;
        for _ in 0..12 {
            e = self.coupling_n_m_s(e) * q_rad_s / self.stiffness_n_m_rad;
        }
        e
    }

    /// The scissor's impedance at the angular frequency `w`: K − 2·J_f·ω² + i·ω·b (N·m/rad).
    pub fn impedance(&self, w: f64) -> Complex<f64> {
        Complex::new(
            self.stiffness_n_m_rad - self.scissor_inertia_kg_m2 * w * w,
            w * self.damping_n_m_s_rad,
        )
    }

    /// What the linkage adds to the sphere's stiffness about its North axis at the angular
    /// frequency `w`, with the scissor at `scissor_rad`: from ε = i·ω·H_s·β/Z (Z the
    /// [impedance](Self::impedance)), the term i·ω·H_s·ε of the sphere's equation is
    /// −H_s²·ω²·β/Z (N·m/rad, complex). Above the linkage's own mode it is large and negative:
    /// the gyroscopic stiffness that holds the sphere.
    pub fn roll_stiffness(&self, w: f64, scissor_rad: f64) -> Complex<f64> {
        let hs = self.coupling_n_m_s(scissor_rad);
        -Complex::new(hs * hs * w * w, 0.0) / self.impedance(w)
    }

    /// The four roots of the sphere's turn about its North axis coupled with the scissor,
    /// (B·s² + c·s + P)·(2·J_f·s² + b·s + K) + H_s²·s² = 0: the slow pair is the linkage's own
    /// mode (≈ √(P·K)/H_s), the fast pair the sphere's nutation against the scissor
    /// (≈ H_s/√(B·2·J_f), or two real roots when the dashpot overdamps it).
    pub fn roots(&self, axis: &RollAxis, scissor_rad: f64) -> Vec<Complex<f64>> {
        let (b, c, p) = (axis.inertia_kg_m2, axis.viscous_n_m_s_rad, axis.pendulous_n_m);
        let (j, d, k) =
            (self.scissor_inertia_kg_m2, self.damping_n_m_s_rad, self.stiffness_n_m_rad);
        let hs = self.coupling_n_m_s(scissor_rad);
        // Highest power first: s⁴ … s⁰.
        let q = [b * j, b * d + c * j, b * k + c * d + p * j + hs * hs, c * k + p * d, p * k];
        let mut m = nalgebra::Matrix4::<f64>::zeros();
        for (col, qi) in q[1..].iter().enumerate() {
            m[(0, col)] = -qi / q[0];
        }
        for row in 1..4 {
            m[(row, row - 1)] = 1.0;
        }
        m.complex_eigenvalues().iter().copied().collect()
    }

    /// The linkage's own mode: the pair of least modulus of [`roots`](Self::roots) (its period
    /// and damping ratio); `None` when that pair is real (a dashpot that overdamps it).
    pub fn own_mode(&self, axis: &RollAxis, scissor_rad: f64) -> Option<OwnMode> {
        let roots = self.roots(axis, scissor_rad);
        let slow =
            roots.iter().copied().min_by(|x, y| x.norm().total_cmp(&y.norm())).expect("roots");
        (slow.im.abs() > 1e-12 * slow.norm()).then(|| OwnMode {
            period_s: 2.0 * PI / slow.im.abs(),
            damping_ratio: -slow.re / slow.norm(),
        })
    }

    /// The closed forms of a run with the sphere `axis` turning at `q_rad_s` about its North
    /// axis (the level frame's rate along it).
    pub fn forms(&self, axis: &RollAxis, q_rad_s: f64) -> LinkageForms {
        let rest = self.static_scissor_rad(q_rad_s);
        let mode = self.own_mode(axis, rest);
        LinkageForms {
            period_s: mode.map(|m| m.period_s),
            damping_ratio: mode.map(|m| m.damping_ratio),
            rest_scissor_deg: rest.to_degrees(),
            effective_h_n_m_s: self.effective_h_n_m_s(rest),
        }
    }

    /// The fastest rate of the pair (rad/s): the largest |s| of [`roots`](Self::roots), what
    /// the timestep must resolve.
    pub fn fastest_rad_s(&self, axis: &RollAxis, scissor_rad: f64) -> f64 {
        self.roots(axis, scissor_rad).iter().map(|r| r.norm()).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linkage() -> (Linkage, RollAxis) {
        (
            Linkage {
                rotor_h_n_m_s: 3.5355,
                half_angle_rad: PI / 4.0,
                scissor_inertia_kg_m2: 0.0404,
                stiffness_n_m_rad: 0.5,
                damping_n_m_s_rad: 4.0,
            },
            RollAxis { inertia_kg_m2: 0.166, viscous_n_m_s_rad: 3e-4, pendulous_n_m: 0.149 },
        )
    }

    /// Without the inertias, drag and the dashpot the slow pair is √(P·K/H_s²), undamped;
    /// the fast pair's modulus approaches H_s/√(B·2·J_f) for a light scissor.
    #[test]
    fn the_own_mode_is_the_gyroscopic_pairs_slow_root() {
        let (l, a) = linkage();
        let bare = Linkage { damping_n_m_s_rad: 0.0, scissor_inertia_kg_m2: 1e-9, ..l };
        let axis = RollAxis { inertia_kg_m2: 1e-9, viscous_n_m_s_rad: 0.0, ..a };
        let hs = l.coupling_n_m_s(0.0);
        let m = bare.own_mode(&axis, 0.0).unwrap();
        let want = 2.0 * PI / (a.pendulous_n_m * l.stiffness_n_m_rad / (hs * hs)).sqrt();
        assert!((m.period_s - want).abs() < 1e-6 * want, "{m:?} vs {want}");
        assert!(m.damping_ratio.abs() < 1e-6, "{m:?}");
        let light = Linkage { scissor_inertia_kg_m2: 1e-4, damping_n_m_s_rad: 0.0, ..l };
        let fast = light.fastest_rad_s(&a, 0.0);
        let want = hs / (a.inertia_kg_m2 * 1e-4).sqrt();
        assert!((fast - want).abs() < 0.01 * want, "{fast} vs {want}");
    }

    /// The static scissor solves K·ε = 2·H·sin(α − ε)·q, and H_eff grows with it.
    #[test]
    fn the_static_scissor_balances_the_spring() {
        let (l, _) = linkage();
        let q = 5.156e-5;
        let e = l.static_scissor_rad(q);
        assert!((l.stiffness_n_m_rad * e - l.coupling_n_m_s(e) * q).abs() < 1e-15, "{e}");
        assert!(e > 0.0 && l.effective_h_n_m_s(e) > l.effective_h_n_m_s(0.0));
    }
}
