//! A recorded motion as a sum of harmonics: its spectrum over the estimation window.

use super::model::Rolling;
use crate::base::units::rad;
use crate::config::resolve::Deck;
use nalgebra::Complex;

/// A recorded motion as one [`Rolling`] per bin of its spectrum over the estimation window
/// `window_s` [`sim.settle_s`, `sim.duration_s`]: pitch and roll resampled every
/// [`RECORDED_SPECTRUM_DT_S`] (or the file's interval if finer), mean removed, Hann window,
/// zero-padded FFT. Bin k gets the complex amplitudes `θ̂_k = c·X_k`, `φ̂_k = c·Y_k` with
/// `c = 2/√(N·Σw²)`: by Parseval, `Σ_k ½·Re(θ̂_k φ̂_k*)` is then the window-weighted mean
/// `Σw²θφ / Σw²` of the product, so the sum of the bins' closed forms is the drift the
/// cross-spectrum of pitch and roll gives (each bin weighted by the loop's smooth response).
pub(super) fn recorded_components(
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
pub(super) fn fft(z: &mut [Complex<f64>]) {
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
