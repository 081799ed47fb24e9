//! Irregular seas (`[motion.spectrum]`): a standard wave spectrum realised as a sum of
//! harmonics with seeded random phases, and the deck's response to it.
//!
//! Spectra (one-sided, wave elevation, ω in rad/s, ω_p = 2π/T_p):
//! - Pierson–Moskowitz (two-parameter form, H_s and T_p):
//!   `S_PM(ω) = (5/16)·H_s²·ω_p⁴·ω⁻⁵·exp(−(5/4)(ω_p/ω)⁴)`;
//! - JONSWAP: `S_J(ω) = (1 − 0.287 ln γ)·S_PM(ω)·γ^r`, `r = exp(−(ω − ω_p)²/(2 s² ω_p²))`,
//!   s = 0.07 below ω_p and 0.09 above (the normalising factor keeps H_s to a few per cent).
//!
//! Realisation: N components on an equally spaced grid `ω_i = (i₀ + i)·Δω`, i = 0…N−1, over
//! [`min_frequency_ratio`, `max_frequency_ratio`]·ω_p with i₀ an integer, so that the motion
//! repeats exactly after `2π/Δω` (every product of two components then averages out over a
//! whole number of those periods); wave amplitudes `a_i = √(2 S(ω_i) Δω)`, phases ϕ_i uniform
//! in [0, 2π) from `motion.seed` (SplitMix64).
//!
//! Response model — the simplest honest one, and only that: the deck follows the wave
//! surface like a raft small against the wavelength, at zero speed (encounter frequency =
//! wave frequency). A long-crested wave coming from χ (the encounter heading, relative to the
//! bow, clockwise: 0 head seas, 90° from starboard) `η = a cos(ωt + k(x cos χ + y sin χ) + ϕ)`
//! with deep-water `k = ω²/g` gives, at the rolling centre, pitch (bow up) `θ = ∂η/∂x =
//! −a k cos χ sin(ωt + ϕ)`, roll (starboard down) `φ = −∂η/∂y = a k sin χ sin(ωt + ϕ)` and
//! heave `z = η`. A real hull filters the short waves out and resonates in roll; this model
//! does neither, so its high-frequency slopes (whose spectrum falls only as ω⁻¹) make the
//! upper cut-off `max_frequency_ratio` part of the sea state.

use crate::base::units::{G_M_S2, deg};
use crate::config::harmonic::MotionHarmonic;
use serde::{Deserialize, Serialize};

/// Which wave spectrum.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumKind {
    Jonswap,
    PiersonMoskowitz,
}

/// `[motion.spectrum]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Spectrum {
    /// `"jonswap"` (default) or `"pierson-moskowitz"`.
    pub kind: SpectrumKind,
    /// H_s, significant wave height (m); default 2.5.
    pub significant_height_m: f64,
    /// T_p, peak period (s); default 8.
    pub peak_period_s: f64,
    /// γ, JONSWAP peak enhancement; default 3.3 (Pierson–Moskowitz: must stay 1 or unset).
    pub peakedness: Option<f64>,
    /// χ, direction the waves come from relative to the bow, clockwise (deg); default 45.
    pub encounter_heading_deg: f64,
    /// Significant roll amplitude 2√m₀ of the realised roll (deg): when given, the roll of every
    /// component is scaled to it (a response amplitude operator flat in frequency, in place of
    /// the wave slope's); default none.
    pub significant_roll_deg: Option<f64>,
    /// Likewise for pitch (deg); default none.
    pub significant_pitch_deg: Option<f64>,
    /// N, number of harmonics; default 64.
    pub harmonics: usize,
    /// Lowest component frequency / ω_p; default 0.5.
    pub min_frequency_ratio: f64,
    /// Highest component frequency / ω_p; default 2.5.
    pub max_frequency_ratio: f64,
}

impl Default for Spectrum {
    fn default() -> Self {
        Spectrum {
            kind: SpectrumKind::Jonswap,
            significant_height_m: 2.5,
            peak_period_s: 8.0,
            peakedness: None,
            encounter_heading_deg: 45.0,
            significant_roll_deg: None,
            significant_pitch_deg: None,
            harmonics: 64,
            min_frequency_ratio: 0.5,
            max_frequency_ratio: 2.5,
        }
    }
}

/// Upper bound on `[motion.spectrum] harmonics`.
pub const MAX_SPECTRUM_HARMONICS: usize = 512;

impl Spectrum {
    /// γ in effect: the given value, 3.3 for JONSWAP by default, 1 for Pierson–Moskowitz.
    pub fn gamma(&self) -> f64 {
        match self.kind {
            SpectrumKind::Jonswap => self.peakedness.unwrap_or(3.3),
            SpectrumKind::PiersonMoskowitz => 1.0,
        }
    }

    /// Peak frequency ω_p = 2π/T_p (rad/s).
    pub fn peak_rad_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.peak_period_s
    }

    /// Wave-elevation spectral density S(ω) (m²·s/rad).
    pub fn density(&self, w: f64) -> f64 {
        let wp = self.peak_rad_s();
        let hs = self.significant_height_m;
        let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) / w.powi(5) * (-1.25 * (wp / w).powi(4)).exp();
        let g = self.gamma();
        if g == 1.0 {
            return pm;
        }
        let s = if w <= wp { 0.07 } else { 0.09 };
        let r = (-(w - wp).powi(2) / (2.0 * s * s * wp * wp)).exp();
        (1.0 - 0.287 * g.ln()) * pm * g.powf(r)
    }

    /// The frequency grid: (Δω, i₀) with components at (i₀ + i)·Δω.
    pub fn grid(&self) -> (f64, usize) {
        let wp = self.peak_rad_s();
        let n = self.harmonics as f64;
        let dw = (self.max_frequency_ratio - self.min_frequency_ratio) * wp / n;
        let i0 = ((self.min_frequency_ratio * wp / dw).round() as usize).max(1);
        (dw, i0)
    }

    /// The period after which the realised motion repeats, 2π/Δω (s).
    pub fn repeat_period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.grid().0
    }

    /// The deck's harmonics for a seed (see the module notes for the response model).
    pub fn realise(&self, seed: u64) -> Vec<MotionHarmonic> {
        let (dw, i0) = self.grid();
        let chi = self.encounter_heading_deg.to_radians();
        let (sc, cc) = chi.sin_cos();
        let mut rng = crate::base::rng::SplitMix64::new(seed);
        let mut out: Vec<MotionHarmonic> = (0..self.harmonics)
            .map(|i| {
                let w = (i0 + i) as f64 * dw;
                let a = (2.0 * self.density(w) * dw).sqrt();
                let k = w * w / G_M_S2;
                let phase = deg(2.0 * std::f64::consts::PI * rng.uniform());
                // θ = −a k cos χ·sin(ωt + ϕ), φ = a k sin χ·sin(ωt + ϕ), z = a·sin(ωt + ϕ + 90°).
                let (pa, pp) = signed(-a * k * cc, phase);
                let (ra, rp) = signed(a * k * sc, phase);
                MotionHarmonic {
                    frequency_rad_s: w,
                    pitch_amplitude_deg: deg(pa),
                    roll_amplitude_deg: deg(ra),
                    pitch_phase_deg: pp,
                    roll_phase_deg: rp,
                    heave_amplitude_m: a,
                    heave_phase_deg: phase + 90.0,
                }
            })
            .collect();
        // Significant amplitude 2√m₀, m₀ = Σ a²/2 over the components.
        let significant =
            |a: &mut dyn Iterator<Item = f64>| 2.0 * (a.map(|x| x * x / 2.0).sum::<f64>()).sqrt();
        if let Some(want) = self.significant_roll_deg {
            let k = want / significant(&mut out.iter().map(|h| h.roll_amplitude_deg));
            out.iter_mut().for_each(|h| h.roll_amplitude_deg *= k);
        }
        if let Some(want) = self.significant_pitch_deg {
            let k = want / significant(&mut out.iter().map(|h| h.pitch_amplitude_deg));
            out.iter_mut().for_each(|h| h.pitch_amplitude_deg *= k);
        }
        out
    }

    /// Checks the values; the message names key, value and allowed range.
    pub fn validate(&self) -> Result<(), String> {
        let key = |k: &str| format!("motion.spectrum.{k}");
        let pos = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{} = {v} must be a finite number > 0", key(k)))
            }
        };
        pos("significant_height_m", self.significant_height_m)?;
        pos("peak_period_s", self.peak_period_s)?;
        pos("min_frequency_ratio", self.min_frequency_ratio)?;
        if !(self.max_frequency_ratio.is_finite()
            && self.max_frequency_ratio > self.min_frequency_ratio)
        {
            return Err(format!(
                "{} = {} must be a finite number above motion.spectrum.min_frequency_ratio = {}",
                key("max_frequency_ratio"),
                self.max_frequency_ratio,
                self.min_frequency_ratio
            ));
        }
        if !self.encounter_heading_deg.is_finite() {
            return Err(format!(
                "{} = {} is not a finite number",
                key("encounter_heading_deg"),
                self.encounter_heading_deg
            ));
        }
        let (sc, cc) = self.encounter_heading_deg.to_radians().sin_cos();
        for (k, v, axis) in [
            ("significant_roll_deg", self.significant_roll_deg, sc),
            ("significant_pitch_deg", self.significant_pitch_deg, cc),
        ] {
            let Some(v) = v else { continue };
            if !(v.is_finite() && (0.0..40.0).contains(&v)) {
                return Err(format!("{} = {v} must be within [0, 40)", key(k)));
            }
            if axis.abs() < 1e-9 {
                return Err(format!(
                    "{} = {v}: with motion.spectrum.encounter_heading_deg = {} the wave-slope model gives no motion on that axis to scale",
                    key(k),
                    self.encounter_heading_deg
                ));
            }
        }
        if self.harmonics == 0 || self.harmonics > MAX_SPECTRUM_HARMONICS {
            return Err(format!(
                "{} = {} must be within [1, {MAX_SPECTRUM_HARMONICS}]",
                key("harmonics"),
                self.harmonics
            ));
        }
        match (self.kind, self.peakedness) {
            (SpectrumKind::PiersonMoskowitz, Some(g)) if g != 1.0 => {
                return Err(format!(
                    "{} = {g}: the Pierson–Moskowitz spectrum has γ = 1 (use kind = \"jonswap\")",
                    key("peakedness")
                ));
            }
            (_, Some(g)) if !(g.is_finite() && (1.0..=10.0).contains(&g)) => {
                return Err(format!("{} = {g} must be within [1, 10]", key("peakedness")));
            }
            _ => {}
        }
        Ok(())
    }
}

/// `v·sin(x + p°)` as a non-negative amplitude and a phase (deg).
fn signed(v: f64, phase_deg: f64) -> (f64, f64) {
    if v < 0.0 { (-v, phase_deg + 180.0) } else { (v, phase_deg) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫S dω = H_s²/16 (H_s = 4√m₀): Pierson–Moskowitz exactly (its integral is closed form),
    /// JONSWAP to the normalising factor's few per cent; the grid sum over [0.5, 2.5]·ω_p misses
    /// the tails (≈ 2% of m₀ for PM).
    #[test]
    fn spectra_carry_the_significant_height() {
        for (kind, tol) in [(SpectrumKind::PiersonMoskowitz, 1e-6), (SpectrumKind::Jonswap, 0.03)] {
            let s = Spectrum { kind, ..Spectrum::default() };
            let (mut m0, n) = (0.0, 200_000);
            let (lo, hi) = (0.05, 20.0);
            for i in 0..n {
                let w = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
                m0 += s.density(w) * (hi - lo) / n as f64;
            }
            // Above 20 rad/s the exponential is 1 to 1e-7: the ω⁻⁵ tail integrates in closed form.
            m0 += s.density(hi) * hi / 4.0;
            let want = s.significant_height_m.powi(2) / 16.0;
            assert!((m0 / want - 1.0).abs() < tol, "{kind:?}: m0 {m0} against {want}");
            let grid: f64 = s.realise(7).iter().map(|h| h.heave_amplitude_m.powi(2) / 2.0).sum();
            assert!(grid < m0 && grid > 0.9 * m0, "{kind:?}: grid variance {grid} against {m0}");
        }
    }

    /// The grid repeats after 2π/Δω; seeds change phases only; the slopes follow χ.
    #[test]
    fn realisation_grid_seed_and_heading() {
        let s = Spectrum::default();
        let (dw, i0) = s.grid();
        let a = s.realise(1);
        assert_eq!(a.len(), 64);
        for (i, h) in a.iter().enumerate() {
            let cycles = h.frequency_rad_s / dw;
            assert!((cycles - (i0 + i) as f64).abs() < 1e-9);
        }
        let b = s.realise(2);
        assert!(a.iter().zip(&b).all(|(x, y)| x.pitch_amplitude_deg == y.pitch_amplitude_deg
            && x.frequency_rad_s == y.frequency_rad_s));
        assert!(a.iter().zip(&b).any(|(x, y)| x.pitch_phase_deg != y.pitch_phase_deg));
        assert_eq!(s.realise(1), a, "same seed, same sea");
        // Head seas: no roll; beam seas: no pitch.
        let head = Spectrum { encounter_heading_deg: 0.0, ..Spectrum::default() }.realise(1);
        assert!(
            head.iter().all(|h| h.roll_amplitude_deg.abs() < 1e-12 && h.pitch_amplitude_deg > 0.0)
        );
        let beam = Spectrum { encounter_heading_deg: 90.0, ..Spectrum::default() }.realise(1);
        assert!(
            beam.iter().all(|h| h.pitch_amplitude_deg.abs() < 1e-9 && h.roll_amplitude_deg > 0.0)
        );
        // Given significant amplitudes replace the slope's scale, keeping the spectrum's shape.
        let scaled = Spectrum {
            significant_roll_deg: Some(6.0),
            significant_pitch_deg: Some(2.0),
            ..Spectrum::default()
        }
        .realise(1);
        let sig = |f: &dyn Fn(&MotionHarmonic) -> f64| {
            2.0 * scaled.iter().map(|h| f(h).powi(2) / 2.0).sum::<f64>().sqrt()
        };
        assert!(
            (sig(&|h| h.roll_amplitude_deg) - 6.0).abs() < 1e-12
                && (sig(&|h| h.pitch_amplitude_deg) - 2.0).abs() < 1e-12
        );
        let ratio = scaled[10].roll_amplitude_deg / a[10].roll_amplitude_deg;
        assert!(scaled.iter().zip(&a).all(|(x, y)| {
            (x.roll_amplitude_deg / y.roll_amplitude_deg / ratio - 1.0).abs() < 1e-12
        }));
        let bad = Spectrum {
            encounter_heading_deg: 0.0,
            significant_roll_deg: Some(3.0),
            ..Spectrum::default()
        };
        assert!(bad.validate().unwrap_err().contains("no motion on that axis"));
    }
}
