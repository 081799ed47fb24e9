//! The simplified model's parameters: the loop (ε, κ, sensor, delay), one harmonic of the
//! rolling at a heading, and the instrument's multibody constants.

use super::recorded::recorded_components;
use crate::base::units::{G_M_S2, rad};
use crate::config::resolve::{Correction, Deck, MotionForm, SensorKind};
use nalgebra::Complex;

/// Parameters of the simplified model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopModel {
    /// ε = k/H (1/s).
    pub eps_per_s: f64,
    /// κ = k_i/H (1/s²).
    pub kappa_per_s2: f64,
    /// Optional second-order sensor (natural frequency rad/s, damping ratio).
    pub sensor: Option<(f64, f64)>,
    /// Pure delay in the loop (s): T/2 for a controller sampling at period T with a zero-order
    /// hold (docs/physics.md#the-digital-controller); 0 in the paper's model.
    pub delay_s: f64,
}

/// One harmonic of the rolling law: pitch θ_m·sin σt, roll φ_m·sin(σt + Δ), at heading ψ.
/// A deck moving at several frequencies is a sum of these: products of different frequencies
/// have no constant part, so its drift is the sum of [`super::response::drift_rad_s`] over its harmonics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rolling {
    /// z_c, gimbal centre above the rolling centre (m).
    pub offset_m: f64,
    pub pitch_amp_rad: f64,
    pub roll_amp_rad: f64,
    pub freq_rad_s: f64,
    /// Δ, roll phase relative to pitch (rad).
    pub roll_phase_rad: f64,
    /// ψ, heading clockwise from North (rad); H points North.
    pub heading_rad: f64,
}

/// The simulated instrument's parameters the closed forms depend on (all SI), resolved from the
/// loaded model with the scenario's overrides (`physics::plant::Plant::instrument`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instrument {
    /// H = J·Ω (N·m·s).
    pub h_n_m_s: f64,
    /// Housing (inner gimbal) inertia about the spin axis (kg·m²).
    pub housing_spin_inertia_kg_m2: f64,
    /// Rotor inertia about the spin axis J (kg·m²).
    pub rotor_spin_inertia_kg_m2: f64,
    /// Spin servo's velocity gain kv (N·m·s/rad); 0 leaves the rotor free about its axis.
    pub spin_servo_kv_n_m_s_rad: f64,
    /// Pendulum bob mass m (kg) and arm l (m) below the gimbal centre.
    pub pendulum_mass_kg: f64,
    pub pendulum_length_m: f64,
    /// Inner-bearing viscous damping c_i (N·m·s/rad).
    pub inner_damping_n_m_s_rad: f64,
    /// Outer-bearing viscous damping c_o (N·m·s/rad): the drag of a turning deck.
    pub outer_damping_n_m_s_rad: f64,
    /// Inertias about the inner axis (housing, rotor, pendulum) and the outer axis (the outer
    /// gimbal and all it carries), and the outer gimbal's own part of the latter (kg·m²): the
    /// gimbals' dynamics in the loop (crate::instruments::directional_gyro::theory::gimbal_loop).
    pub inner_inertia_kg_m2: f64,
    pub outer_inertia_kg_m2: f64,
    pub outer_gimbal_inertia_kg_m2: f64,
    /// The pendulum's natural frequency (rad/s) and damping ratio: its lag as a sensor.
    pub pendulum_freq_rad_s: f64,
    pub pendulum_damping_ratio: f64,
    /// Masses of the rotor and of the housing (kg): a pendulous rotor's or housing's weight.
    pub rotor_mass_kg: f64,
    pub housing_mass_kg: f64,
}

impl LoopModel {
    /// The paper's model of a correction loop: its gains, ideal sensor.
    pub fn of(correction: &Correction) -> LoopModel {
        let (eps, kappa) =
            crate::instruments::directional_gyro::theory::gains::specific_gains(correction);
        LoopModel { eps_per_s: eps, kappa_per_s2: kappa, sensor: None, delay_s: 0.0 }
    }

    /// With the pendulum's second-order lag, when the scenario uses the pendulum.
    pub fn with_sensor(self, kind: SensorKind, pendulum: (f64, f64)) -> LoopModel {
        LoopModel { sensor: (kind == SensorKind::Pendulum).then_some(pendulum), ..self }
    }

    /// With a zero-order hold of period T: the delay T/2, `e^{−pT/2}` in the loop.
    pub fn with_sample_hold(self, period_s: f64) -> LoopModel {
        LoopModel { delay_s: 0.5 * period_s, ..self }
    }

    pub(crate) fn c(&self, p: Complex<f64>) -> Complex<f64> {
        Complex::new(self.eps_per_s, 0.0) + Complex::new(self.kappa_per_s2, 0.0) / p
    }

    pub(crate) fn g(&self, p: Complex<f64>) -> Complex<f64> {
        (-p * self.delay_s).exp() * self.sensor_g(p)
    }

    fn sensor_g(&self, p: Complex<f64>) -> Complex<f64> {
        match self.sensor {
            None => Complex::new(1.0, 0.0),
            Some((wp, zeta)) => {
                let wp2 = Complex::new(wp * wp, 0.0);
                wp2 / (p * p + p * (2.0 * zeta * wp) + wp2)
            }
        }
    }
}

impl Rolling {
    /// The motion's only component, `None` when it has several (or none, or is recorded): for
    /// the closed forms that belong to one harmonic. Whatever the motion's form.
    pub fn single(deck: &Deck) -> Option<Rolling> {
        if deck.recorded.is_some() {
            return None;
        }
        match Rolling::of_harmonics(deck).as_slice() {
            [one] => Some(*one),
            _ => None,
        }
    }

    /// The deck's motion as one [`Rolling`] per distinct frequency, for superposition; a
    /// recorded motion as the bins of its spectrum over the estimation window `window_s`
    /// (s, from the settling time to the run's end).
    pub fn components(deck: &Deck, window_s: (f64, f64)) -> Vec<Rolling> {
        match &deck.recorded {
            Some(rec) => recorded_components(deck, rec, window_s),
            None => Rolling::of_harmonics(deck),
        }
    }

    /// The harmonics grouped by frequency. Harmonics at the same frequency are one sinusoid:
    /// their pitch and roll phasors `θ_m e^{i p_θ}`, `φ_m e^{i p_φ}` are added first; the roll
    /// phase of the sum is taken relative to its pitch (a time shift changes no constant
    /// part). A component without pitch keeps its roll phase relative to t = 0 (its drift is
    /// zero anyway). The single keys' harmonic (pitch phase 0) is taken as written.
    fn of_harmonics(deck: &Deck) -> Vec<Rolling> {
        let heading_rad = rad(deck.heading_deg);
        if let (MotionForm::Single, [h]) = (deck.form, deck.harmonics.as_slice()) {
            return vec![Rolling {
                offset_m: deck.offset_m,
                pitch_amp_rad: rad(h.pitch_amplitude_deg),
                roll_amp_rad: rad(h.roll_amplitude_deg),
                freq_rad_s: h.frequency_rad_s,
                roll_phase_rad: rad(h.roll_phase_deg),
                heading_rad,
            }];
        }
        let mut groups: Vec<(f64, Complex<f64>, Complex<f64>)> = Vec::new();
        for h in &deck.harmonics {
            let pitch = Complex::from_polar(rad(h.pitch_amplitude_deg), rad(h.pitch_phase_deg));
            let roll = Complex::from_polar(rad(h.roll_amplitude_deg), rad(h.roll_phase_deg));
            match groups.iter_mut().find(|g| crate::motion::same_frequency(g.0, h.frequency_rad_s))
            {
                Some(g) => {
                    g.1 += pitch;
                    g.2 += roll;
                }
                None => groups.push((h.frequency_rad_s, pitch, roll)),
            }
        }
        groups
            .into_iter()
            .map(|(w, pitch, roll)| Rolling {
                offset_m: deck.offset_m,
                pitch_amp_rad: pitch.norm(),
                roll_amp_rad: roll.norm(),
                freq_rad_s: w,
                roll_phase_rad: roll.arg() - if pitch.norm() > 0.0 { pitch.arg() } else { 0.0 },
                heading_rad,
            })
            .collect()
    }

    /// θ̂ = θ_m: complex amplitude of the pitch (rad).
    pub fn pitch_hat(&self) -> Complex<f64> {
        Complex::new(self.pitch_amp_rad, 0.0)
    }

    /// φ̂ = φ_m·e^{iΔ}: complex amplitude of the roll (rad).
    pub fn roll_hat(&self) -> Complex<f64> {
        Complex::from_polar(self.roll_amp_rad, self.roll_phase_rad)
    }

    /// θ̂' = θ̂ cos ψ + φ̂ sin ψ: the deck's tilt about the level axis across H (East).
    pub fn across_h_hat(&self) -> Complex<f64> {
        let (s, c) = self.heading_rad.sin_cos();
        self.pitch_hat() * c + self.roll_hat() * s
    }

    /// φ̂' = φ̂ cos ψ − θ̂ sin ψ: the deck's tilt about H (North); the East lean of the deck normal.
    pub fn about_h_hat(&self) -> Complex<f64> {
        let (s, c) = self.heading_rad.sin_cos();
        self.roll_hat() * c - self.pitch_hat() * s
    }

    /// û = z_c σ² θ̂'/g: complex amplitude of the apparent-vertical deflection W_N/g along H.
    pub fn u_hat(&self) -> Complex<f64> {
        self.across_h_hat() * (self.offset_m * self.freq_rad_s.powi(2) / G_M_S2)
    }

    /// w = |û|: amplitude of W_N/g (z_c θ_m σ²/g heading North).
    pub fn w(&self) -> f64 {
        self.u_hat().norm()
    }
}
