//! The gyro-compass's intercardinal rolling error (docs/gyrocompass.md#the-intercardinal-rolling-error):
//! the deck's rolling and pitching accelerate the case's pivot, offset_m above the rolling
//! centre, along the ship's athwartship and fore-aft axes. Across the spin axis that
//! acceleration swings the bottom-heavy sphere about its spin axis (the one axis it is not
//! gyroscopically stiff about) by
//!
//! ```text
//! β = (P·f_x/g + i·ω·c·W_y) / (P − ω²·B + i·ω·c)          (each harmonic, complex amplitudes)
//! ```
//!
//! (B the sphere's inertia about its spin axis through the joint, c the liquid's drag, W_y the
//! case's rotation about the spin axis; the twin-gyro design's linkage adds its gyroscopic
//! stiffness −H_s²·ω²/(K − 2·J_f·ω² + i·ω·b) to the denominator, `theory::twin`,
//! which holds the sphere); leaned by β, the pendulous force of the acceleration
//! along the spin axis has a torque about the vertical (P/g)·(β·f_y + θ·f_x) whose mean over
//! the roll does not vanish, ½·Re(β·f̄_y) per harmonic, ∝ sin 2(ψ − α) for pure roll. As the
//! damping torque does, that steady torque τ̄ about the vertical moves the settle point:
//! H·ω_N·sin α_s = H·ω_N·sin α_base − τ̄(α_s). No MuJoCo here.

use crate::base::units::{G_M_S2, rad};
use crate::config::resolve::Deck;
use crate::instruments::gyrocompass::theory::twin::Linkage;
use crate::motion::same_frequency;
use nalgebra::{Complex, Vector2};

/// The sphere as the rolling error sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub h_n_m_s: f64,
    /// The physical pendulous moment m·g·l (N·m): the design's P for the pendulous sphere,
    /// 0 for the balanced one of the electric design.
    pub pendulous_n_m: f64,
    /// Inertia about the spin axis through the joint, m·l² and the rotor included (kg·m²).
    pub roll_inertia_kg_m2: f64,
    /// Inertia about the vertical through the joint (kg·m²).
    pub azimuth_inertia_kg_m2: f64,
    /// The liquid's viscous drag between sphere and case (N·m·s/rad).
    pub viscous_n_m_s_rad: f64,
    /// The twin-gyro design's linkage and its scissor's rest (rad; `theory::twin`):
    /// its gyroscopic stiffness holds the sphere about its spin axis. `None`: one rotor.
    pub linkage: Option<(Linkage, f64)>,
}

/// One frequency of the deck's angular motion: roll and pitch as complex amplitudes
/// (a·e^(i·p) for a·sin(ωt + p), rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    pub freq_rad_s: f64,
    pub roll: Complex<f64>,
    pub pitch: Complex<f64>,
}

/// The deck's resolved harmonics that roll or pitch, gathered by frequency (harmonics at one
/// frequency add: their products do not average out); `None` for a recorded motion, which
/// has no harmonics.
pub fn components(deck: &Deck) -> Option<Vec<Component>> {
    if deck.recorded.is_some() {
        return None;
    }
    let mut out: Vec<Component> = Vec::new();
    for h in &deck.harmonics {
        let w = h.frequency_rad_s;
        if w == 0.0 || (h.roll_amplitude_deg == 0.0 && h.pitch_amplitude_deg == 0.0) {
            continue;
        }
        let phasor = |a: f64, p: f64| Complex::from_polar(rad(a), rad(p));
        let (r, p) = (
            phasor(h.roll_amplitude_deg, h.roll_phase_deg),
            phasor(h.pitch_amplitude_deg, h.pitch_phase_deg),
        );
        match out.iter_mut().find(|c| same_frequency(c.freq_rad_s, w)) {
            Some(c) => {
                c.roll += r;
                c.pitch += p;
            }
            None => out.push(Component { freq_rad_s: w, roll: r, pitch: p }),
        }
    }
    Some(out)
}

/// The rolling deck under the compass: its components, the pivot's height above the rolling
/// centre and the heading.
#[derive(Debug, Clone, PartialEq)]
pub struct Rolling {
    pub sphere: Sphere,
    pub components: Vec<Component>,
    pub offset_m: f64,
    pub heading_rad: f64,
}

impl Rolling {
    /// The mean torque about the vertical on the sphere (N·m) with its spin axis at azimuth
    /// `azimuth_rad` East of North: per harmonic, in the spin axis' frame (x across it, y
    /// along it), the pivot's acceleration F = −ω²·z_c·(Φ·x_s − Θ·y_s) (x_s starboard, y_s the
    /// bow, Φ roll, Θ pitch), the swing β about the spin axis, and
    /// (P/g)·½·Re(β·F̄_y − (C·P/(H²·g))·F_y·F̄_x) + c·½·Re(i·ω·Φ·Θ̄).
    /// The second term is the tilt the gyro's precession under P·f_y/g makes through the
    /// sphere's inertia about the vertical (θ = (C/H)·α̇), the third the liquid's drag on the
    /// case's coning (its rate about the vertical φ̇·sin θ has a mean).
    pub fn mean_vertical_torque_n_m(&self, azimuth_rad: f64) -> f64 {
        let s = &self.sphere;
        let (sp, cp) = self.heading_rad.sin_cos();
        let (sa, ca) = azimuth_rad.sin_cos();
        let (x_s, y_s) = (Vector2::new(cp, -sp), Vector2::new(sp, cp));
        let (x, y) = (Vector2::new(ca, -sa), Vector2::new(sa, ca));
        let p = s.pendulous_n_m;
        let inertia_tilt = s.azimuth_inertia_kg_m2 * p / (s.h_n_m_s.powi(2) * G_M_S2);
        let mut tau = 0.0;
        for c in &self.components {
            let w = c.freq_rad_s;
            let iw = Complex::new(0.0, w);
            let accel = |axis: &Vector2<f64>| {
                (c.roll * x_s.dot(axis) - c.pitch * y_s.dot(axis)) * (-w * w * self.offset_m)
            };
            let (f_x, f_y) = (accel(&x), accel(&y));
            let turn_y = c.pitch * x_s.dot(&y) + c.roll * y_s.dot(&y);
            let mut stiffness =
                Complex::new(p - w * w * s.roll_inertia_kg_m2, w * s.viscous_n_m_s_rad);
            if let Some((l, rest)) = s.linkage {
                stiffness += l.roll_stiffness(w, rest);
            }
            let beta = (f_x * (p / G_M_S2) + iw * s.viscous_n_m_s_rad * turn_y) / stiffness;
            let pendulous = (beta * f_y.conj() - f_y * f_x.conj() * inertia_tilt).re;
            tau += 0.5 * (p / G_M_S2) * pendulous;
            tau += 0.5 * s.viscous_n_m_s_rad * (iw * c.roll * c.pitch.conj()).re;
        }
        tau
    }

    /// The settle azimuth with the rolling torque: H·ω_N·sin α_s = H·ω_N·sin α_base − τ̄(α_s),
    /// `base_rad` the settle azimuth without it, `north_rate_rad_s` ω_N; the fixed point
    /// iterated (it contracts while 2·|τ̄|/(H·ω_N) < 1). `None` when the rolling torque is more
    /// than the Earth's rate can hold (no settle point) or the iteration does not converge.
    pub fn settle_azimuth_rad(&self, base_rad: f64, north_rate_rad_s: f64) -> Option<f64> {
        let hw = self.sphere.h_n_m_s * north_rate_rad_s;
        let mut a = base_rad;
        for _ in 0..200 {
            let sin = base_rad.sin() - self.mean_vertical_torque_n_m(a) / hw;
            if sin.abs() >= 1.0 {
                return None;
            }
            let next = sin.asin();
            if (next - a).abs() < 1e-15 {
                return Some(next);
            }
            a = next;
        }
        None
    }

    /// The tilt equation's restoring rate about the settle azimuth `azimuth_rad` (rad/s):
    /// d/dα of ω_N·sin α + τ̄(α)/H, the Earth's ω_N·cos α and the rolling torque's slope
    /// (central difference over ±1e-6 rad), which makes the swing about the rolling settle
    /// point faster on 045° (2.7 % shorter for the standard's motion).
    pub fn restoring_rad_s(&self, azimuth_rad: f64, north_rate_rad_s: f64) -> f64 {
        let step = 1e-6;
        let slope = (self.mean_vertical_torque_n_m(azimuth_rad + step)
            - self.mean_vertical_torque_n_m(azimuth_rad - step))
            / (2.0 * step);
        north_rate_rad_s * azimuth_rad.cos() + slope / self.sphere.h_n_m_s
    }

    /// The rolling error (rad, indication minus true heading): −(α_s − α_base).
    pub fn error_rad(&self, base_rad: f64, north_rate_rad_s: f64) -> Option<f64> {
        self.settle_azimuth_rad(base_rad, north_rate_rad_s).map(|a| base_rad - a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pure_roll(heading_deg: f64) -> Rolling {
        Rolling {
            sphere: Sphere {
                h_n_m_s: 5.0,
                pendulous_n_m: 0.149,
                roll_inertia_kg_m2: 0.105,
                azimuth_inertia_kg_m2: 0.098,
                viscous_n_m_s_rad: 0.0,
                linkage: None,
            },
            components: vec![Component {
                freq_rad_s: 0.8,
                roll: Complex::new(rad(5.0), 0.0),
                pitch: Complex::new(0.0, 0.0),
            }],
            offset_m: 4.0,
            heading_rad: rad(heading_deg),
        }
    }

    /// Pure roll without drag, spin axis on the meridian: −P·a²·R·sin 2ψ/(4·g²) (a the peak
    /// acceleration, R = 1/(1 − ω²·B/P)) less the inertia term, zero on the cardinal headings
    /// and odd about them.
    #[test]
    fn pure_roll_torque_goes_as_sin_2psi() {
        let r = pure_roll(45.0);
        let a = 4.0 * rad(5.0) * 0.64;
        let gain = 1.0 / (1.0 - 0.64 * 0.105 / 0.149) - 0.098 * 0.149 / 25.0;
        let want = -0.149 * a * a * gain / (4.0 * G_M_S2 * G_M_S2);
        let got = r.mean_vertical_torque_n_m(0.0);
        assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
        for h in [0.0, 90.0, 180.0] {
            assert!(pure_roll(h).mean_vertical_torque_n_m(0.0).abs() < 1e-12 * want.abs());
        }
        let opposite = pure_roll(135.0).mean_vertical_torque_n_m(0.0);
        assert!((opposite + want).abs() < 1e-12 * want.abs());
        // Only the heading relative to the spin axis counts.
        assert!(
            (pure_roll(55.0).mean_vertical_torque_n_m(rad(10.0)) - got).abs() < 1e-12 * got.abs()
        );
    }
}
