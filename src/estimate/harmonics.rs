//! The harmonic content of a deck motion received from outside, fitted over the estimation
//! window, so that a run driven from outside gets the closed forms of the motion it actually
//! received (docs/scenario.md#motion-from-outside).
//!
//! Pitch, roll and heave, each scaled to unit RMS, are searched together for the frequency of
//! largest power on a grid (a quarter of the window's resolution 2π/T, up to
//! [`MAX_SEARCHED_RAD_S`]), refined by golden section, and all the frequencies found so far
//! fitted jointly by least squares (with a constant per coordinate); a frequency is added until
//! what is left is below [`RESIDUAL_FRACTION`] of each coordinate's RMS, or
//! [`MAX_COMPONENTS`] are found, beyond which the motion is not a few harmonics and its closed
//! forms are not given (the reason says why).

use crate::config::harmonic::MotionHarmonic;
use nalgebra::{DMatrix, DVector};

/// Most components fitted.
pub const MAX_COMPONENTS: usize = 8;
/// What the fit may leave of each coordinate's RMS (about its mean): 1e-3.
pub const RESIDUAL_FRACTION: f64 = 1e-3;
/// Highest frequency searched (rad/s): 2π, a one-second period, faster than any ship's motion.
pub const MAX_SEARCHED_RAD_S: f64 = 2.0 * std::f64::consts::PI;

/// The received motion's components over the window, pitch and roll in deg, phases relative
/// to t = 0; or why it is not a few harmonics about a level deck.
pub fn fit(t: &[f64], series: [&[f64]; 3]) -> Result<Vec<MotionHarmonic>, String> {
    let n = t.len();
    if n < 8 {
        return Err(format!(
            "{n} samples in the estimation window are too few to fit the received motion"
        ));
    }
    let span = t[n - 1] - t[0];
    let rms: Vec<f64> = series.iter().map(|y| centred_rms(y)).collect();
    let moving: Vec<usize> = (0..3).filter(|&j| rms[j] > 1e-12).collect();
    if moving.is_empty() {
        return Ok(Vec::new());
    }
    let scaled: Vec<Vec<f64>> = moving
        .iter()
        .map(|&j| {
            let m = mean(series[j]);
            series[j].iter().map(|y| (y - m) / rms[j]).collect()
        })
        .collect();
    let mut freqs: Vec<f64> = Vec::new();
    loop {
        let fitted = least_squares(t, &scaled, &freqs);
        let left = fitted.iter().map(|(_, r)| *r).fold(0.0, f64::max);
        if left <= RESIDUAL_FRACTION {
            break;
        }
        if freqs.len() == MAX_COMPONENTS {
            return Err(format!(
                "the received motion is not a sum of at most {MAX_COMPONENTS} harmonics over the estimation window ({:.2}% of its RMS is left after {MAX_COMPONENTS})",
                100.0 * left
            ));
        }
        let resid: Vec<Vec<f64>> = residuals(t, &scaled, &freqs);
        freqs.push(strongest(t, &resid, span));
        refine(t, &scaled, &mut freqs, span);
    }
    // The components in the rig's units, from the unscaled series.
    let raw: Vec<Vec<f64>> = series.iter().map(|y| y.to_vec()).collect();
    let coef = least_squares(t, &raw, &freqs);
    for (j, (c, _)) in coef.iter().enumerate() {
        let mean = c[0];
        if mean.abs() > RESIDUAL_FRACTION * rms[j].max(1e-12) && mean.abs() > 1e-9 {
            let name = ["pitch", "roll", "heave"][j];
            return Err(format!(
                "the received {name} has a mean of {mean:.3e} {} over the estimation window: the closed forms hold for a motion about the level deck",
                if j == 2 { "m" } else { "rad" }
            ));
        }
    }
    Ok(freqs
        .iter()
        .enumerate()
        .map(|(k, &w)| {
            let amp_phase = |j: usize| {
                let (a, b) = (coef[j].0[1 + 2 * k], coef[j].0[2 + 2 * k]);
                ((a * a + b * b).sqrt(), b.atan2(a))
            };
            let ((pa, pp), (ra, rp), (ha, hp)) = (amp_phase(0), amp_phase(1), amp_phase(2));
            MotionHarmonic {
                frequency_rad_s: w,
                pitch_amplitude_deg: pa.to_degrees(),
                roll_amplitude_deg: ra.to_degrees(),
                pitch_phase_deg: pp.to_degrees(),
                roll_phase_deg: rp.to_degrees(),
                heave_amplitude_m: ha,
                heave_phase_deg: hp.to_degrees(),
            }
        })
        .collect())
}

fn mean(y: &[f64]) -> f64 {
    y.iter().sum::<f64>() / y.len() as f64
}

fn centred_rms(y: &[f64]) -> f64 {
    let m = mean(y);
    (y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / y.len() as f64).sqrt()
}

/// Per series: the least-squares coefficients [c, a₁, b₁, a₂, b₂, …] of
/// c + Σ a_k sin ω_k t + b_k cos ω_k t, and the RMS left as a fraction of the series' own.
fn least_squares(t: &[f64], ys: &[Vec<f64>], freqs: &[f64]) -> Vec<(Vec<f64>, f64)> {
    let cols = 1 + 2 * freqs.len();
    let a = DMatrix::from_fn(t.len(), cols, |i, c| match c {
        0 => 1.0,
        c if c % 2 == 1 => (freqs[(c - 1) / 2] * t[i]).sin(),
        c => (freqs[(c - 1) / 2] * t[i]).cos(),
    });
    let svd = a.clone().svd(true, true);
    ys.iter()
        .map(|y| {
            let b = DVector::from_column_slice(y);
            let x = svd.solve(&b, 1e-12).unwrap_or_else(|_| DVector::zeros(cols));
            let r = &b - &a * &x;
            let own = centred_rms(y).max(1e-300);
            (x.iter().copied().collect(), (r.norm_squared() / y.len() as f64).sqrt() / own)
        })
        .collect()
}

/// All the frequencies refined together: each in turn by golden section (over a quarter of
/// the window's resolution either side) on what the joint fit leaves, two sweeps — a frequency
/// found alone is pulled by its neighbours' leakage over a short window.
fn refine(t: &[f64], ys: &[Vec<f64>], freqs: &mut [f64], span: f64) {
    let left = |f: &[f64]| least_squares(t, ys, f).iter().map(|(_, r)| r * r).sum::<f64>();
    let half = 2.0 * std::f64::consts::PI / span / 4.0;
    for _ in 0..2 {
        for i in 0..freqs.len() {
            let mut trial = freqs.to_vec();
            let mut at = |w: f64| {
                trial[i] = w;
                left(&trial)
            };
            freqs[i] = golden_min(&mut at, freqs[i] - half, freqs[i] + half, 1e-10 * freqs[i]);
        }
    }
}

/// The minimum of `f` on [a, b] by golden section, to `tol`.
fn golden_min(f: &mut dyn FnMut(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol {
        if f1 < f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - g * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + g * (b - a);
            f2 = f(x2);
        }
    }
    0.5 * (a + b)
}

fn residuals(t: &[f64], ys: &[Vec<f64>], freqs: &[f64]) -> Vec<Vec<f64>> {
    let fits = least_squares(t, ys, freqs);
    ys.iter()
        .zip(&fits)
        .map(|(y, (c, _))| {
            y.iter()
                .zip(t)
                .map(|(v, &ti)| {
                    let mut f = c[0];
                    for (k, w) in freqs.iter().enumerate() {
                        f += c[1 + 2 * k] * (w * ti).sin() + c[2 + 2 * k] * (w * ti).cos();
                    }
                    v - f
                })
                .collect()
        })
        .collect()
}

/// The energy a constant and one sinusoid at ω explain of the series together (their
/// least-squares fit, 3×3 normal equations per series): its maximum is at a sinusoid's own
/// frequency, without the bias a periodogram's peak has from the image at −ω over a short window.
fn power(t: &[f64], ys: &[Vec<f64>], w: f64) -> f64 {
    let (s, c): (Vec<f64>, Vec<f64>) = t.iter().map(|&ti| (w * ti).sin_cos()).unzip();
    let n = t.len() as f64;
    let (mut ss, mut sc, mut cc, mut s1, mut c1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (si, ci) in s.iter().zip(&c) {
        ss += si * si;
        sc += si * ci;
        cc += ci * ci;
        s1 += si;
        c1 += ci;
    }
    let m = nalgebra::Matrix3::new(n, s1, c1, s1, ss, sc, c1, sc, cc);
    let Some(inv) = m.try_inverse() else { return 0.0 };
    ys.iter()
        .map(|y| {
            let (mut y1, mut ys_, mut yc) = (0.0, 0.0, 0.0);
            for ((v, si), ci) in y.iter().zip(&s).zip(&c) {
                y1 += v;
                ys_ += v * si;
                yc += v * ci;
            }
            let b = nalgebra::Vector3::new(y1, ys_, yc);
            b.dot(&(inv * b))
        })
        .sum()
}

/// The frequency of largest explained energy: a grid at a quarter of 2π/span, refined by golden
/// section on the grid cell either side.
fn strongest(t: &[f64], ys: &[Vec<f64>], span: f64) -> f64 {
    let dw = 2.0 * std::f64::consts::PI / span / 4.0;
    let nyquist = std::f64::consts::PI * (t.len() - 1) as f64 / span;
    let top = MAX_SEARCHED_RAD_S.min(0.9 * nyquist);
    let mut best = (dw, f64::MIN);
    let mut w = dw;
    while w <= top {
        let p = power(t, ys, w);
        if p > best.1 {
            best = (w, p);
        }
        w += dw;
    }
    golden_min(&mut |w| -power(t, ys, w), best.0 - dw, best.0 + dw, 1e-12 * best.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's rolling plus a second harmonic at an incommensurate frequency is found
    /// (frequencies to 1e-6, amplitudes to 1e-6 deg, phases to 1e-4 deg), and noise-like
    /// content is refused with the reason.
    #[test]
    fn two_harmonics_are_found_and_a_random_motion_is_refused() {
        let t: Vec<f64> = (0..6000).map(|i| 30.0 + 0.05 * i as f64).collect();
        let (p, r, h): (Vec<f64>, Vec<f64>, Vec<f64>) = t
            .iter()
            .map(|&x| {
                let p = 0.05 * x.sin() + 0.01 * (0.77 * x + 0.3).sin();
                let r = 0.05 * (x + 1.0).sin();
                (p, r, 0.0)
            })
            .fold((vec![], vec![], vec![]), |(mut a, mut b, mut c), (x, y, z)| {
                a.push(x);
                b.push(y);
                c.push(z);
                (a, b, c)
            });
        let got = fit(&t, [&p, &r, &h]).unwrap();
        assert_eq!(got.len(), 2, "{got:?}");
        let one = got.iter().find(|c| (c.frequency_rad_s - 1.0).abs() < 1e-6).expect("σ = 1");
        assert!((one.roll_amplitude_deg - 0.05f64.to_degrees()).abs() < 1e-6);
        assert!((one.roll_phase_deg - 1f64.to_degrees()).abs() < 1e-4);
        let two = got.iter().find(|c| (c.frequency_rad_s - 0.77).abs() < 1e-6).expect("0.77");
        assert!((two.pitch_phase_deg - 0.3f64.to_degrees()).abs() < 1e-4);
        // A random sequence (fewer samples: the refusal tries all eight components).
        let t: Vec<f64> = t[..400].to_vec();
        let (r, h) = (&r[..400], &h[..400]);
        let mut seed = 1u64;
        let noise: Vec<f64> = t
            .iter()
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let e = fit(&t, [&noise, r, h]).unwrap_err();
        assert!(e.contains("not a sum of at most 8 harmonics"), "{e}");
    }
}
