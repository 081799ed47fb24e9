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

use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2, rad};
use crate::config::resolve::{Correction, Deck, Mode, MotionForm, Resolved, SensorKind, Vehicle};
use nalgebra::{Complex, Vector3};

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
/// have no constant part, so its drift is the sum of [`drift_rad_s`] over its harmonics.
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

/// Complex amplitudes at p = iσ of the tilt response β̂ and of the correction rate (C s)^
/// (= −M/H), or `None` on a still deck.
fn responses(m: &LoopModel, r: &Rolling) -> Option<(Complex<f64>, Complex<f64>)> {
    if r.freq_rad_s <= 0.0 {
        return None;
    }
    let p = Complex::new(0.0, r.freq_rad_s);
    let (c, g, u) = (m.c(p), m.g(p), r.u_hat());
    let beta = -c * g * u / (p + c * g);
    let cs = c * g * p * u / (p + c * g);
    Some((beta, cs))
}

/// Constant drift rate of α (rad/s) of the linearised loop for one harmonic of the rolling:
/// `−½·Re[(C s)^·φ̂'*]` (docs/physics.md#closed-forms). The one formula for the drift: callers
/// with several harmonics sum it over them.
pub fn drift_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| -0.5 * (cs * r.about_h_hat().conj()).re)
}

/// A recorded motion as one [`Rolling`] per bin of its spectrum over the estimation window
/// `window_s` [`sim.settle_s`, `sim.duration_s`]: pitch and roll resampled every
/// [`RECORDED_SPECTRUM_DT_S`] (or the file's interval if finer), mean removed, Hann window,
/// zero-padded FFT. Bin k gets the complex amplitudes `θ̂_k = c·X_k`, `φ̂_k = c·Y_k` with
/// `c = 2/√(N·Σw²)`: by Parseval, `Σ_k ½·Re(θ̂_k φ̂_k*)` is then the window-weighted mean
/// `Σw²θφ / Σw²` of the product, so the sum of the bins' closed forms is the drift the
/// cross-spectrum of pitch and roll gives (each bin weighted by the loop's smooth response).
fn recorded_components(
    deck: &Deck,
    rec: &crate::config::motion_file::RecordedMotion,
    (t0, t1): (f64, f64),
) -> Vec<Rolling> {
    let dt = RECORDED_SPECTRUM_DT_S.min(rec.median_dt_s);
    let n = ((t1 - t0) / dt).floor() as usize + 1;
    if n < 8 {
        return Vec::new();
    }
    let sample = |sp: &crate::config::motion_file::Spline| -> Vec<f64> {
        let v: Vec<f64> = (0..n).map(|i| rad(sp.eval(t0 + i as f64 * dt).0)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        v.into_iter().map(|x| x - mean).collect()
    };
    let (pitch, roll) = (sample(&rec.pitch_deg), sample(&rec.roll_deg));
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos())
        .collect();
    let len = n.next_power_of_two() * 2;
    let windowed = |x: &[f64]| -> Vec<Complex<f64>> {
        let mut z = vec![Complex::new(0.0, 0.0); len];
        for i in 0..n {
            z[i] = Complex::new(x[i] * w[i], 0.0);
        }
        fft(&mut z);
        z
    };
    let (px, rx) = (windowed(&pitch), windowed(&roll));
    let c = 2.0 / (len as f64 * w.iter().map(|x| x * x).sum::<f64>()).sqrt();
    (1..len / 2)
        .map(|k| {
            let (p, r) = (px[k] * c, rx[k] * c);
            Rolling {
                offset_m: deck.offset_m,
                pitch_amp_rad: p.norm(),
                roll_amp_rad: r.norm(),
                freq_rad_s: 2.0 * std::f64::consts::PI * k as f64 / (len as f64 * dt),
                roll_phase_rad: r.arg() - p.arg(),
                heading_rad: rad(deck.heading_deg),
            }
        })
        .collect()
}

/// Resampling interval of a recorded motion's spectrum (s): Nyquist 31 rad/s, at least 20
/// samples per period for deck motion up to 3 rad/s.
pub const RECORDED_SPECTRUM_DT_S: f64 = 0.1;

/// In-place radix-2 FFT, `X_k = Σ x_n e^{−2πikn/N}` (N a power of two).
fn fft(z: &mut [Complex<f64>]) {
    let n = z.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            z.swap(i, j);
        }
    }
    let mut size = 2;
    while size <= n {
        let step = Complex::from_polar(1.0, -2.0 * std::f64::consts::PI / size as f64);
        for start in (0..n).step_by(size) {
            let mut tw = Complex::new(1.0, 0.0);
            for k in 0..size / 2 {
                let a = z[start + k];
                let b = z[start + k + size / 2] * tw;
                z[start + k] = a + b;
                z[start + k + size / 2] = a - b;
                tw *= step;
            }
        }
        size *= 2;
    }
}

/// The directional gyro's indication on a banked deck (gimbal error, kinematics only): with H
/// at azimuth α and elevation β, the deck at heading ψ rolled by φ (pitch 0), the outer gimbal
/// turns about the deck normal to the projection of H on the deck plane (the inner axis,
/// n × H, is that projection turned by 90° in the plane). In the deck's axes, forward f and
/// starboard s = cos φ·s₀ − sin φ·Up, `H·f = cos β cos(ψ − α)` and
/// `−H·s = cos φ cos β sin(ψ − α) + sin φ sin β`, so the indication relative to H is
/// `ψ̂ − α = atan2(cos φ cos β sin(ψ − α) + sin φ sin β, cos β cos(ψ − α))`. Level H: the
/// classic `tan(ψ̂ − α) = cos φ·tan(ψ − α)`, error ≈ −(φ²/4)·sin 2(ψ − α), zero on the cardinal
/// headings relative to H and largest 45° between them; a tilt of H adds ≈ sin φ·β/cos(ψ − α).
/// Returns `(ψ̂ − α) − (ψ − α)` wrapped to (−π, π] (rad).
pub fn gimbal_heading_error_rad(
    heading_rad: f64,
    roll_rad: f64,
    h_azimuth_rad: f64,
    h_elevation_rad: f64,
) -> f64 {
    let rel = heading_rad - h_azimuth_rad;
    let (sb, cb) = h_elevation_rad.sin_cos();
    let shown = (roll_rad.cos() * cb * rel.sin() + roll_rad.sin() * sb).atan2(cb * rel.cos());
    let e = shown - rel;
    (e + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// Constant drift of a motion made of several frequencies (rad/s): the sum of each
/// component's [`drift_rad_s`]. The loop is linear, so s and the torque are sums over the
/// components; in `⟨C·s·φ⟩` a product of components at σ_i ≠ σ_j oscillates at σ_i ± σ_j and
/// averages out over whole common periods, leaving each component's own constant part.
pub fn superposed_drift_rad_s(m: &LoopModel, parts: &[Rolling]) -> f64 {
    parts.iter().map(|r| drift_rad_s(m, r)).sum()
}

/// Tilt amplitude of several frequencies (rad): the root-sum-square `√Σ|β̂_k|²` of each
/// component's [`tilt_amplitude_rad`] (one component: its amplitude).
pub fn superposed_tilt_amplitude_rad(m: &LoopModel, parts: &[Rolling]) -> f64 {
    match parts {
        [one] => tilt_amplitude_rad(m, one),
        _ => parts.iter().map(|r| tilt_amplitude_rad(m, r).powi(2)).sum::<f64>().sqrt(),
    }
}

/// Upper bound of |[`drift_rad_s`]| over heading and phase for the harmonic's amplitudes:
/// `½·|T(iσ)|·(z_c σ²/g)·(θ_m² + φ_m²)/2`, with T = C G iσ/(iσ + C G) the loop's transfer from
/// u to C·s (|θ̂'|·|φ̂'| ≤ (θ_m² + φ_m²)/2). The scale for errors of the drift near its zeros.
pub fn drift_bound_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    if r.freq_rad_s <= 0.0 {
        return 0.0;
    }
    let p = Complex::new(0.0, r.freq_rad_s);
    let cg = m.c(p) * m.g(p);
    let t = (cg * p / (p + cg)).norm();
    0.25 * t * r.offset_m * r.freq_rad_s.powi(2) / G_M_S2
        * (r.pitch_amp_rad.powi(2) + r.roll_amp_rad.powi(2))
}

/// Peak-to-peak of α's oscillation at 2σ (rad): `α̇ = −C·s·φ'` has the 2σ part
/// `½·Re[(C s)^·φ̂'·e^{2iσt}]`, so the swing is `|(C s)^|·|φ̂'|/(2σ)`. Bearing damping, left out
/// here, adds to it in the multibody model.
pub fn azimuth_swing_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| cs.norm() * r.about_h_hat().norm() / (2.0 * r.freq_rad_s))
}

/// Amplitude of the correction rate C·s at the rolling frequency (rad/s), `|(C s)^|`: the
/// torque the linear loop asks for there is H times it.
pub fn correction_rate_amplitude_rad_s(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(_, cs)| cs.norm())
}

/// Amplitude of the reading s = G·(β + u) at the rolling frequency (rad): `|(C s)^| / |C|`
/// (0 on a still deck, or with no correction).
pub fn reading_amplitude_rad(m: &LoopModel, r: &Rolling) -> f64 {
    let p = Complex::new(0.0, r.freq_rad_s);
    responses(m, r).filter(|_| m.c(p).norm() > 0.0).map_or(0.0, |(_, cs)| cs.norm() / m.c(p).norm())
}

/// Amplitude of β at the rolling frequency (rad), paper eq. (3) generalised: `|β̂|`.
pub fn tilt_amplitude_rad(m: &LoopModel, r: &Rolling) -> f64 {
    responses(m, r).map_or(0.0, |(beta, _)| beta.norm())
}

/// The forced (periodic) response at time t: β_f(t) = Im(β̂ e^{iσt}) and the integrator's
/// x_f(t) = Im(x̂ e^{iσt}), x̂ = ŝ/(iσ) = (β̂ + û)/(iσ) (rad, rad·s). A loop started level with
/// its integrator aligned has the free transient from (−β_f(0), −x_f(0)) on top of it, which
/// shifts the mean tilt of an early window and the integrator's level.
pub fn forced_response_at(m: &LoopModel, r: &Rolling, t_s: f64) -> (f64, f64) {
    responses(m, r).map_or((0.0, 0.0), |(beta, _)| {
        let p = Complex::new(0.0, r.freq_rad_s);
        let e = Complex::from_polar(1.0, r.freq_rad_s * t_s);
        let x = (beta + r.u_hat() * m.g(p)) / p;
        ((beta * e).im, (x * e).im)
    })
}

/// Paper eq. (5), positional correction, ideal sensor, heading North: `−(A/2)·sin(Δ + γ₁)` (rad/s).
pub fn positional_drift_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let a = positional_drift_amplitude_rad_s(eps_per_s, r);
    -0.5 * a * (r.roll_phase_rad + positional_phase_rad(eps_per_s, r)).sin()
}

/// The amplitude A of paper eq. (5): `A = ε z_c θ_m φ_m σ³ / (g √(ε²+σ²))` (rad/s).
pub fn positional_drift_amplitude_rad_s(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * r.roll_amp_rad * s.powi(3)
        / (G_M_S2 * (e * e + s * s).sqrt())
}

/// The phase γ₁ = atan(σ/ε) of paper eq. (5) (rad).
pub fn positional_phase_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    r.freq_rad_s.atan2(eps_per_s)
}

/// Paper eq. (3), positional correction, heading North: `ε z_c θ_m σ² / (g √(ε²+σ²))` (rad).
pub fn positional_tilt_amplitude_rad(eps_per_s: f64, r: &Rolling) -> f64 {
    let (e, s) = (eps_per_s, r.freq_rad_s);
    e * r.offset_m * r.pitch_amp_rad * s * s / (G_M_S2 * (e * e + s * s).sqrt())
}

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

/// Turn of the level frame about the local vertical (rad/s), the apparent drift of a DG that
/// keeps its azimuth in space (docs/physics.md#earth-rate): the Earth's rate
/// `Ω_E·sin(lat)` (when it turns) plus the transport rate of a vehicle moving East at V_E over
/// the sphere, `V_E·tan(lat)/R`. Anticlockwise seen from above in the north, so α, clockwise
/// from North, grows at this rate.
pub fn level_vertical_rate_rad_s(
    earth_rotation: bool,
    latitude_rad: f64,
    east_speed_m_s: f64,
) -> f64 {
    let earth = if earth_rotation { EARTH_RATE_RAD_S * latitude_rad.sin() } else { 0.0 };
    earth + east_speed_m_s * latitude_rad.tan() / EARTH_RADIUS_M
}

/// The Earth's part alone, `Ω_E·sin(latitude)` (rad/s), zero when the Earth does not turn.
pub fn earth_rate_drift_rad_s(earth_rotation: bool, latitude_rad: f64) -> f64 {
    level_vertical_rate_rad_s(earth_rotation, latitude_rad, 0.0)
}

/// The level frame's vertical rate of a vehicle on a heading (rad/s): Earth rate plus transport
/// at the start speed's East component. Exact for a constant speed along a parallel (heading
/// East or West keeps the latitude), the start value otherwise.
pub fn course_level_rate_rad_s(v: &Vehicle, heading_deg: f64) -> f64 {
    let east = v.speed_m_s * rad(heading_deg).sin();
    level_vertical_rate_rad_s(v.earth_rotation, rad(v.latitude_deg), east)
}

/// The part of it the instrument shows: none with latitude compensation.
pub fn course_level_rate_seen_rad_s(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    if c.latitude_compensation { 0.0 } else { course_level_rate_rad_s(v, heading_deg) }
}

/// The steady tilt a corrected loop holds on an East–West course (rad): moving East at V_E
/// along a parallel, the gimbal centre accelerates North at
/// `a_N = V_E²·tan(lat)/R + 2·Ω_E·sin(lat)·V_E` (the parallel's curvature and Coriolis); the loop
/// holds s = β + a_N/g at zero, so `β̄ = −a_N/g` (docs/physics.md#earth-rate). Zero without
/// correction, heading North or South, or at rest.
pub fn course_steady_tilt_rad(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    let (eps, kappa) = crate::instruments::directional_gyro::theory::gains::specific_gains(c);
    if eps == 0.0 && kappa == 0.0 {
        return 0.0;
    }
    let lat = rad(v.latitude_deg);
    let v_e = v.speed_m_s * rad(heading_deg).sin();
    let omega = if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 };
    -(v_e * v_e * lat.tan() / EARTH_RADIUS_M + 2.0 * omega * lat.sin() * v_e) / G_M_S2
}

/// Azimuth rate from that steady tilt (rad/s): the level frame turns about North (along H) at
/// `ω_N = Ω_E·cos(lat) + V_E/R`, which swings a tilted H in azimuth: `α̇ = −ω_N·β̄`.
pub fn course_tilt_coupling_rad_s(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    let lat = rad(v.latitude_deg);
    let v_e = v.speed_m_s * rad(heading_deg).sin();
    let omega = if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 };
    -(omega * lat.cos() + v_e / EARTH_RADIUS_M) * course_steady_tilt_rad(v, heading_deg, c)
}

/// The drift a run's instrument shows in the closed form (rad/s): the rolling term of the loop
/// model `m` (summed over the motion's components, [`superposed_drift_rad_s`]), the level
/// frame's vertical rate it sees, and the steady tilt's coupling on an East–West course.
pub fn resolved_drift_rad_s(r: &Resolved, m: &LoopModel) -> f64 {
    let (v, psi, c) = (&r.vehicle, r.deck.heading_deg, &r.correction);
    superposed_drift_rad_s(m, &Rolling::components(&r.deck, r.span.window_s()))
        + course_level_rate_seen_rad_s(v, psi, c)
        + course_tilt_coupling_rad_s(v, psi, c)
}

/// Schuler period 2π·√(R/g) (s).
pub fn schuler_period_s() -> f64 {
    crate::base::units::schuler_period_s()
}

/// Tilt of the positional loop on a vehicle moving North at V: the level frame turns at V/R,
/// the loop holds `s = V/(R·ε)`; with s = β on a steady course, β = V/(R·ε) (rad). (Paper:
/// β_ск = −V/(Rε), with the opposite sign convention for β.)
pub fn positional_velocity_tilt_rad(speed_north_m_s: f64, eps_per_s: f64) -> f64 {
    speed_north_m_s / (EARTH_RADIUS_M * eps_per_s)
}

/// Gimbal rectification (a multibody effect outside the paper's model): the constant tilt rate
/// b of a free gyro on the rolling deck, to second order in the deck angles (rad/s),
/// docs/physics.md#gimbal-rectification:
///
/// `H·b = ½·Re[θ̂'*·(P(σ) − σ²·(I_s + J_eff))·φ̂'] − ½·c_i·σ·Im[θ̂'*·φ̂']`,
/// `P(σ) = (m l/g)·(g + z_c σ²)²`,  `J_eff = J·kv/(kv + iσJ)`.
///
/// The roll about H (φ') swings the housing about the spin axis. That takes a torque along H
/// from the outer gimbal: the housing's inertia I_s, the rotor dragged round with it through
/// the spin servo (J_eff: J for a stiff servo, 0 for a free rotor), less the pendulum's
/// restoring pendulosity m·l·(g + z_c σ²) (gravity and the gimbal centre's East acceleration
/// z_c·φ̈' on the bob). The outer gimbal, free about the deck normal (which leans by −θ' along
/// H), passes no torque about its own axis on average, so the torque along H comes with a part
/// θ'·τ_H about the vertical across H; the bob's own force, with the pendulum following the
/// apparent vertical, adds m l z_c σ²(1 + z_c σ²/g)·⟨θ'φ'⟩ about the vertical (together the
/// square in P). The inner bearing, turning at −θ̇', puts c_i·θ̇' on an axis the roll tilts by
/// φ'. Heading North θ' = θ, φ' = φ and the inertia and pendulum terms go as cos Δ, the
/// damping term as sin Δ.
pub fn rectification_tilt_rate_rad_s(ins: &Instrument, r: &Rolling) -> f64 {
    let sg = r.freq_rad_s;
    if sg <= 0.0 || ins.h_n_m_s == 0.0 {
        return 0.0;
    }
    let (j, kv) = (ins.rotor_spin_inertia_kg_m2, ins.spin_servo_kv_n_m_s_rad);
    let j_eff = Complex::new(j * kv, 0.0) / Complex::new(kv, sg * j);
    let pend = ins.pendulum_mass_kg * ins.pendulum_length_m / G_M_S2
        * (G_M_S2 + r.offset_m * sg * sg).powi(2);
    let k = Complex::new(pend - sg * sg * ins.housing_spin_inertia_kg_m2, 0.0) - j_eff * (sg * sg);
    let cross = r.across_h_hat().conj() * r.about_h_hat();
    (0.5 * (cross * k).re - 0.5 * ins.inner_damping_n_m_s_rad * sg * cross.im) / ins.h_n_m_s
}

/// The state (β, x) of the loop `β̇ = −ε β − κ x + d`, `ẋ = β` at time t, from β(0) = β₀,
/// x(0) = 0, for a constant tilt rate d (rad/s): x is the integrator's departure from its
/// initial value. Exact (matrix exponential of the augmented linear system), every mode.
pub fn constant_rate_response(m: &LoopModel, d_rad_s: f64, beta0_rad: f64, t_s: f64) -> (f64, f64) {
    constant_rate_response_from(m, d_rad_s, (beta0_rad, 0.0), t_s)
}

/// The same from a general initial state (β₀, x₀).
pub fn constant_rate_response_from(
    m: &LoopModel,
    d_rad_s: f64,
    start: (f64, f64),
    t_s: f64,
) -> (f64, f64) {
    let a = nalgebra::Matrix3::new(
        -m.eps_per_s,
        -m.kappa_per_s2,
        d_rad_s,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    );
    let x = (a * t_s).exp() * Vector3::new(start.0, start.1, 1.0);
    (x.x, x.y)
}

/// The slow time constant of an integral-positional loop (s): the roots of s² + ε s + κ = 0
/// are ≈ −ε and ≈ −κ/ε, so an integrator bias settles over ≈ ε/κ (18 h for ε = 0.1 1/s and
/// Schuler tuning); `None` without both gains.
pub fn integral_time_constant_s(m: &LoopModel) -> Option<f64> {
    let (e, k) = (m.eps_per_s, m.kappa_per_s2);
    (e > 0.0 && k > 0.0).then(|| {
        let disc = e * e - 4.0 * k;
        if disc > 0.0 { 2.0 / (e - disc.sqrt()) } else { 2.0 / e }
    })
}

/// What a constant tilt rate b (rectification) does to a loop whose integrator was aligned
/// with the vehicle's speed, over an estimation window [t0, t1] (s), with initial tilt β₀ and
/// North speed V_N (constant; the level frame's turn V_N/R is a tilt rate too, cancelled by the
/// aligned integrator in integral modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasResponse {
    /// Mean β over the window (rad).
    pub tilt_mean_rad: f64,
    /// Integral modes: V̂_N at the run's end (m/s), `V_N + R·κ·x(t_end)`.
    pub velocity_estimate_m_s: Option<f64>,
    /// Integral modes with ε > 0: the limit V̂_N → V_N + R·b.
    pub velocity_limit_m_s: Option<f64>,
    /// Integral mode (ε = 0): amplitude √(β₀² + (b/ω_s)²) of the Schuler oscillation (rad).
    pub schuler_tilt_amplitude_rad: Option<f64>,
}

/// With `start` = (β₀, x₀) the free transient's initial state (the initial tilt, less the
/// forced response's start values, [`forced_response_at`]); V̂ at the run's end `end_s`.
pub fn bias_response(
    m: &LoopModel,
    b_rad_s: f64,
    start: (f64, f64),
    north_speed_m_s: f64,
    window_s: (f64, f64),
    end_s: f64,
    mode: Mode,
) -> BiasResponse {
    let beta0_rad = start.0;
    let integral = mode.has_integrator() && m.kappa_per_s2 > 0.0;
    let d = if integral { b_rad_s } else { b_rad_s + north_speed_m_s / EARTH_RADIUS_M };
    let (t0, t1) = window_s;
    let (_, x0) = constant_rate_response_from(m, d, start, t0);
    let (_, x1) = constant_rate_response_from(m, d, start, t1);
    let (_, x_end) = constant_rate_response_from(m, d, start, end_s);
    BiasResponse {
        tilt_mean_rad: (x1 - x0) / (t1 - t0),
        velocity_estimate_m_s: integral
            .then_some(north_speed_m_s + EARTH_RADIUS_M * m.kappa_per_s2 * x_end),
        velocity_limit_m_s: (integral && m.eps_per_s > 0.0)
            .then_some(north_speed_m_s + EARTH_RADIUS_M * b_rad_s),
        schuler_tilt_amplitude_rad: (integral && m.eps_per_s == 0.0)
            .then(|| beta0_rad.hypot(b_rad_s / m.kappa_per_s2.sqrt())),
    }
}

/// Cardan (gimbal) error, exact: the heading the outer gimbal indicates minus the heading a level
/// instrument with the same H indicates (rad), for H at azimuth α_H and elevation β_H and the
/// deck at heading ψ, pitch θ, roll φ (docs/physics.md#gimbal-error). With h_d = R_deckᵀ·h the
/// housing axis in deck coordinates, the outer gimbal stands at q_o = atan2(−h_d,x, h_d,y)
/// whatever the inner gimbal's angle; the level instrument reads ψ − α_H.
pub fn gimbal_error_rad(
    heading_rad: f64,
    pitch_rad: f64,
    roll_rad: f64,
    h_azimuth_rad: f64,
    h_elevation_rad: f64,
) -> f64 {
    let (sb, cb) = h_elevation_rad.sin_cos();
    let h = Vector3::new(h_azimuth_rad.sin() * cb, h_azimuth_rad.cos() * cb, sb);
    let hd = crate::motion::deck_rotation(heading_rad, pitch_rad, roll_rad).inverse() * h;
    crate::base::units::wrap_pi((-hd.x).atan2(hd.y) - (heading_rad - h_azimuth_rad))
}

/// Mean and amplitude (half peak-to-peak) of the gimbal error over one rolling period, from
/// the exact kinematics [`gimbal_error_rad`] with H level and North (rad).
pub fn gimbal_error_exact_rad(r: &Rolling) -> (f64, f64) {
    over_one_period(|ph| {
        gimbal_error_rad(
            r.heading_rad,
            r.pitch_amp_rad * ph.sin(),
            r.roll_amp_rad * (ph + r.roll_phase_rad).sin(),
            0.0,
            0.0,
        )
    })
}

/// Mean and half peak-to-peak of a 2π-periodic function, sampled at 3600 phases.
pub fn over_one_period(f: impl Fn(f64) -> f64) -> (f64, f64) {
    let n = 3600;
    crate::estimate::drift::mean_and_half_range(
        (0..n).map(|k| f(2.0 * std::f64::consts::PI * k as f64 / n as f64)),
    )
    .expect("n > 0")
}

/// Small-angle gimbal error: `e = −½·(θ'φ' + θφ)` (the symmetric Cardan term of the tilt
/// about and across H, plus the yaw ½θφ that the pitch-then-roll chain adds), so its mean is
/// `−¼·Re(θ̂'*φ̂' + θ̂*φ̂)` and its 2σ amplitude `¼·|θ̂'φ̂' + θ̂φ̂|` (rad).
pub fn gimbal_error_small_angle_rad(r: &Rolling) -> (f64, f64) {
    let (a, b) = (r.across_h_hat(), r.about_h_hat());
    let (t, p) = (r.pitch_hat(), r.roll_hat());
    (-0.25 * (a.conj() * b + t.conj() * p).re, 0.25 * (a * b + t * p).norm())
}

/// Instrument imperfections (docs/physics.md#instrument-imperfections), heading North,
/// leading order.
///
/// A rotor whose centre of mass sits `offset_m` along H (towards +H): its weight m·g makes a
/// torque −m·g·l about East, which turns H anticlockwise: `α̇ = −m·g·l/H` (rad/s). The deck's
/// rolling changes it only at relative order w²·ε²/(2(ε² + σ²)) (5e-7 for the paper's case).
pub fn rotor_offset_drift_rad_s(rotor_mass_kg: f64, offset_m: f64, h_n_m_s: f64) -> f64 {
    -rotor_mass_kg * G_M_S2 * offset_m / h_n_m_s
}

/// Dead band of positional correction with Coulomb friction `M_f` in the outer bearing: a torque
/// about the outer axis below M_f is held by the stuck bearing and precesses nothing, so the
/// loop stops where ε·H·|s| = M_f: `|β| = M_f/(ε·H)` (rad), on a still deck.
pub fn outer_friction_dead_band_rad(friction_n_m: f64, eps_per_s: f64, h_n_m_s: f64) -> f64 {
    friction_n_m / (eps_per_s * h_n_m_s)
}

/// Mean tilt rate (rad/s) of a free gyro whose housing's centre of mass sits `offset_m` along
/// its own z axis (mass m_h), on the rolling deck: the pendulous housing's torque −m_h·d·(z_h × f)
/// projected on the gimbal axes has the constant part
/// `β̇ = −m_h·d·(g + 2·z_c·σ²)·θ_m·φ_m·cos Δ/(2H)`.
pub fn housing_offset_tilt_rate_rad_s(
    housing_mass_kg: f64,
    offset_m: f64,
    h_n_m_s: f64,
    r: &Rolling,
) -> f64 {
    -housing_mass_kg
        * offset_m
        * (G_M_S2 + 2.0 * r.offset_m * r.freq_rad_s.powi(2))
        * r.pitch_amp_rad
        * r.roll_amp_rad
        * r.roll_phase_rad.cos()
        / (2.0 * h_n_m_s)
}

/// Drift (rad/s) of a pendulous housing held at a mean apparent tilt ⟨s⟩ (rad): its weight's
/// torque about the inner axis m_h·g·d·s turns H in azimuth, `α̇ = m_h·g·d·⟨s⟩/H`.
pub fn housing_offset_drift_rad_s(
    housing_mass_kg: f64,
    offset_m: f64,
    h_n_m_s: f64,
    mean_tilt_rad: f64,
) -> f64 {
    housing_mass_kg * G_M_S2 * offset_m * mean_tilt_rad / h_n_m_s
}

/// Mean tilt rate (rad/s) from Coulomb friction `M_f` in the inner bearing on the rolling deck:
/// the bearing turns at ≈ θ̇, so its torque is the square wave M_f·sign(θ̇), whose first
/// harmonic (4/π)·M_f replaces c_i·σ·θ_m in the damping term of
/// [`rectification_tilt_rate_rad_s`]: `β̇ = −(2/π)·M_f·φ_m·sin Δ/H`.
pub fn inner_friction_tilt_rate_rad_s(friction_n_m: f64, h_n_m_s: f64, r: &Rolling) -> f64 {
    -(2.0 / std::f64::consts::PI) * friction_n_m * r.roll_amp_rad * r.roll_phase_rad.sin() / h_n_m_s
}

/// The spin drive's part of the gimbal rectification (rad/s): the roll turns the housing about
/// H at φ̇, and a drive of stiffness kv (rate a = kv/J) makes the rotor follow with
/// J·a/(a + p): the torque along H the outer gimbal supplies becomes (I_s + J·a/(a + p))·φ̈.
/// Its in-phase part adds J·a²/(a² + σ²) to I_s in [`rectification_tilt_rate_rad_s`]'s inertia
/// term, its quadrature part acts as a damping J·a·σ²/(a² + σ²) along H in the damping term:
/// `β̇ = −(θ_m φ_m σ/2H)·J·(a²·σ·cos Δ + a·σ²·sin Δ)/(a² + σ²)`.
pub fn spin_drive_rectification_rate_rad_s(
    rotor_j_kg_m2: f64,
    kv_n_m_s_rad: f64,
    h_n_m_s: f64,
    r: &Rolling,
) -> f64 {
    let (s, d) = (r.freq_rad_s, r.roll_phase_rad);
    let a = kv_n_m_s_rad / rotor_j_kg_m2;
    -(r.pitch_amp_rad * r.roll_amp_rad * s / (2.0 * h_n_m_s))
        * rotor_j_kg_m2
        * (a * a * s * d.cos() + a * s * s * d.sin())
        / (a * a + s * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::Scenario;

    fn scenario(motion: &str) -> Resolved {
        Scenario::from_toml(&format!("[motion]\n{motion}"), "test", &[]).unwrap().resolve()
    }

    /// Harmonics at one frequency are one sinusoid: pitch 2° + 1° in phase and roll 1° at 30°
    /// plus 1° at 30° are the single harmonic θ_m = 3°, φ_m = 2°, Δ = 30°; shifting both by the
    /// same phase (a time shift) changes nothing.
    #[test]
    fn harmonics_at_one_frequency_add_as_phasors() {
        let single = Rolling::single(
            &scenario(
                "pitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\nroll_phase_deg = 30.0\nfrequency_rad_s = 0.8",
            )
            .deck,
        )
        .unwrap();
        let split = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
             [[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 1.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0",
        );
        let shifted = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\npitch_phase_deg = 100.0\nroll_phase_deg = 130.0",
        );
        let m = LoopModel { eps_per_s: 0.1, kappa_per_s2: 0.0, sensor: None, delay_s: 0.0 };
        for s in [split, shifted] {
            let parts = Rolling::components(&s.deck, s.span.window_s());
            assert_eq!(parts.len(), 1);
            let r = parts[0];
            assert!((r.pitch_amp_rad - single.pitch_amp_rad).abs() < 1e-15);
            assert!((r.roll_amp_rad - single.roll_amp_rad).abs() < 1e-15);
            assert!((r.roll_phase_rad - single.roll_phase_rad).abs() < 1e-14);
            let (a, b) = (superposed_drift_rad_s(&m, &parts), drift_rad_s(&m, &single));
            assert!((a - b).abs() < 1e-14 * b.abs(), "{a} {b}");
        }
    }

    /// Distinct frequencies stay separate components, each with its own relative phase.
    #[test]
    fn distinct_frequencies_are_separate_components() {
        let s = scenario(
            "[[motion.harmonics]]\nfrequency_rad_s = 1.0\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
             [[motion.harmonics]]\nfrequency_rad_s = 0.5\npitch_amplitude_deg = 4.0\nroll_amplitude_deg = 3.0\npitch_phase_deg = 40.0\nroll_phase_deg = 10.0",
        );
        let parts = Rolling::components(&s.deck, s.span.window_s());
        assert_eq!(parts.len(), 2);
        assert!((parts[1].roll_phase_rad - rad(-30.0)).abs() < 1e-14);
        assert!((parts[1].pitch_amp_rad - rad(4.0)).abs() < 1e-15);
    }

    use crate::base::units::deg_per_h;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The paper's positional case, Δ = 0, as shipped.
    fn paper_positional() -> Resolved {
        let text = include_str!("../../../../scenarios/paper-positional-phase0.toml");
        Scenario::from_toml(text, "paper-positional-phase0", &[]).unwrap().resolve()
    }

    /// Heading North, the complex-amplitude closed form is the paper's eq. (5) and (3): the
    /// paper's printed estimates (5.2 and 0.52 deg/h to the digits it gives, 0.058° tilt) and
    /// the real formula −(A/2)·sin(Δ + γ₁) at 24 phases (two different expressions of one
    /// derivation: they agree to round-off).
    #[test]
    fn closed_form_matches_paper_numbers() {
        let sc = paper_positional();
        let m = LoopModel::of(&sc.correction);
        let mut r = Rolling::single(&sc.deck).unwrap();
        let d0 = deg_per_h(drift_rad_s(&m, &r));
        assert!(rel(d0.abs(), 5.204) < 1e-3, "{d0}");
        r.roll_phase_rad = std::f64::consts::FRAC_PI_2;
        let d90 = deg_per_h(drift_rad_s(&m, &r));
        assert!(rel(d90.abs(), 0.5204) < 1e-3, "{d90}");
        for k in 0..24 {
            r.roll_phase_rad = k as f64 * std::f64::consts::PI / 12.0;
            let a = drift_rad_s(&m, &r);
            let b = positional_drift_rad_s(0.1, &r);
            assert!(
                (a - b).abs() < 1e-15,
                "general vs eq. (5) at Δ = {}: {a} {b}",
                r.roll_phase_rad
            );
        }
        let tilt = tilt_amplitude_rad(&m, &r);
        assert!(rel(tilt, 1.013e-3) < 5e-3, "{tilt}");
    }

    /// The constant-rate response against its hand solutions: positional β = (d/ε)(1 − e^{−εt}),
    /// integral (ε = 0) β = (d/ω) sin ωt, x = (d/κ)(1 − cos ωt); integral-positional x → d/κ.
    /// The matrix exponential is accurate to ~1e-12 relative here.
    #[test]
    fn constant_rate_response_matches_hand_solutions() {
        let d = -4.6e-6;
        let pos = LoopModel { eps_per_s: 0.1, kappa_per_s2: 0.0, sensor: None, delay_s: 0.0 };
        for t in [1.0, 10.0, 100.0] {
            let (b, _) = constant_rate_response(&pos, d, 0.0, t);
            assert!(rel(b, d / 0.1 * (1.0 - (-0.1 * t).exp())) < 1e-9, "positional t = {t}: {b}");
        }
        let k = G_M_S2 / EARTH_RADIUS_M;
        let w = k.sqrt();
        let int = LoopModel { eps_per_s: 0.0, kappa_per_s2: k, sensor: None, delay_s: 0.0 };
        for t in [300.0, 1700.0, 4000.0] {
            let (b, x) = constant_rate_response(&int, d, 0.0, t);
            assert!(
                (b - d / w * (w * t).sin()).abs() < 1e-9 * (d / w).abs(),
                "integral t = {t}: {b}"
            );
            assert!(
                (x - d / k * (1.0 - (w * t).cos())).abs() < 1e-9 * (d / k).abs(),
                "integral t = {t}: {x}"
            );
        }
        let ip = LoopModel { eps_per_s: 0.1, kappa_per_s2: k, sensor: None, delay_s: 0.0 };
        let tau = integral_time_constant_s(&ip).unwrap();
        // The slow root is κ/ε·(1 + κ/ε² + …): τ = ε/κ − 1/ε + …, 1.5e-4 below ε/κ here.
        assert!(rel(tau, 0.1 / k) < 3e-4, "τ = {tau} vs ε/κ = {}", 0.1 / k);
        let (_, x) = constant_rate_response(&ip, d, 0.0, 20.0 * tau);
        assert!(rel(x, d / k) < 1e-6, "x(∞) = {x} vs d/κ = {}", d / k);
    }

    /// The small-angle gimbal error against the exact Cardan kinematics, at 1° amplitudes and
    /// eight headings: the next terms are 4th order, ~θ_m² = 3e-4 of the result; bound 2e-3 of
    /// the amplitude scale θ_m·φ_m/2.
    #[test]
    fn gimbal_error_small_angle_matches_exact() {
        let mut r = Rolling::single(&paper_positional().deck).unwrap();
        r.pitch_amp_rad = rad(1.0);
        r.roll_amp_rad = rad(0.7);
        r.roll_phase_rad = rad(30.0);
        let scale = 0.5 * r.pitch_amp_rad * r.roll_amp_rad;
        for k in 0..8 {
            r.heading_rad = rad(45.0 * k as f64 + 10.0);
            let (m_x, a_x) = gimbal_error_exact_rad(&r);
            let (m_s, a_s) = gimbal_error_small_angle_rad(&r);
            assert!(
                (m_x - m_s).abs() < 2e-3 * scale,
                "ψ = {}: mean {m_x:e} vs {m_s:e}",
                r.heading_rad
            );
            assert!(
                (a_x - a_s).abs() < 2e-3 * scale,
                "ψ = {}: amplitude {a_x:e} vs {a_s:e}",
                r.heading_rad
            );
        }
    }
}
