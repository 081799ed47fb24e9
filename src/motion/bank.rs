//! Pitch, roll and heave evaluated together when they share frequencies (one `sin_cos` per
//! frequency, or two for a frequency grid): the per-step path of a many-harmonic sea.

use super::signal::Signal;

/// Pitch, roll and heave made of harmonics at the same frequencies, evaluated together: one
/// `sin_cos(ωt)` per frequency serves the three, each harmonic `a·sin(ωt + p)` kept as
/// `a cos p·sin ωt + a sin p·cos ωt` (the same numbers as [`Signal::eval`] to rounding).
#[derive(Debug, Clone, PartialEq)]
pub struct Bank {
    freqs: Vec<f64>,
    /// When the frequencies are (i₀ + k)·Δω (a realised spectrum): (Δω, i₀); the phasors
    /// e^{iω_k t} then follow from two `sin_cos` by repeated multiplication (64 products of
    /// unit complex numbers add ~1e-14 to them).
    grid: Option<(f64, usize)>,
    /// Per frequency, per coordinate (pitch, roll, heave): (a cos p, a sin p).
    coef: Vec<[(f64, f64); 3]>,
}

impl Bank {
    /// From three signals with the same frequencies in the same order; `None` otherwise (or
    /// for a recorded motion).
    pub(super) fn new(sigs: [&Signal; 3]) -> Option<Bank> {
        if sigs.iter().any(|s| s.recorded.is_some()) {
            return None;
        }
        let n = sigs[0].harmonics.len();
        if sigs.iter().any(|s| s.harmonics.len() != n) {
            return None;
        }
        let freqs: Vec<f64> = sigs[0].harmonics.iter().map(|h| h.freq_rad_s).collect();
        if sigs.iter().any(|s| s.harmonics.iter().zip(&freqs).any(|(h, &w)| h.freq_rad_s != w)) {
            return None;
        }
        let coef = (0..n)
            .map(|k| {
                let c = |s: &Signal| {
                    let h = &s.harmonics[k];
                    let (sp, cp) = h.phase_rad.sin_cos();
                    (h.amplitude * cp, h.amplitude * sp)
                };
                [c(sigs[0]), c(sigs[1]), c(sigs[2])]
            })
            .collect();
        let grid = (n >= 3).then(|| {
            let dw = freqs[1] - freqs[0];
            let i0 = (freqs[0] / dw).round();
            let on_grid = dw > 0.0
                && i0 >= 1.0
                && freqs
                    .iter()
                    .enumerate()
                    .all(|(k, &w)| (w - (i0 + k as f64) * dw).abs() <= 1e-12 * w);
            on_grid.then_some((dw, i0 as usize))
        });
        Some(Bank { freqs, coef, grid: grid.flatten() })
    }

    /// Whether the frequencies lie on a grid (i₀ + k)·Δω.
    pub fn on_grid(&self) -> bool {
        self.grid.is_some()
    }

    /// (value, rate, acceleration) of pitch, roll and heave at `t`.
    #[inline]
    pub(super) fn eval(&self, t: f64) -> [(f64, f64, f64); 3] {
        let mut out = [(0.0, 0.0, 0.0); 3];
        let (mut zs, mut zc, step) = match self.grid {
            Some((dw, i0)) => {
                let (s0, c0) = (i0 as f64 * dw * t).sin_cos();
                (s0, c0, Some((dw * t).sin_cos()))
            }
            None => (0.0, 0.0, None),
        };
        for (w, c) in self.freqs.iter().zip(&self.coef) {
            let (s, co) = match step {
                Some((ss, sc)) => {
                    let here = (zs, zc);
                    (zs, zc) = (zs * sc + zc * ss, zc * sc - zs * ss);
                    here
                }
                None => (w * t).sin_cos(),
            };
            for j in 0..3 {
                let (a, b) = c[j];
                let x = a * s + b * co;
                out[j].0 += x;
                out[j].1 += w * (a * co - b * s);
                out[j].2 -= w * w * x;
            }
        }
        out
    }
}
