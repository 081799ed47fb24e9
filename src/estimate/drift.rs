//! Drift estimation: least-squares fits of the observed series over the estimation window.
//!
//! The drift is the constant component of dα/dt: the slope of a fit
//! `α(t) ≈ c + ω·t + Σ_k (a_k sin ω_k t + b_k cos ω_k t)` over an integer number of rolling
//! periods after `settle_s`; the harmonics (rolling frequency and its second harmonic, and the
//! Schuler frequency when the window holds a full Schuler period) keep periodic motion from
//! leaking into the slope. Time is centred on the window to keep the normal equations
//! well conditioned.

use nalgebra::{DMatrix, DVector};

/// Result of a trend + harmonics fit.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendFit {
    pub offset: f64,
    /// Slope (units of y per second).
    pub slope: f64,
    /// Standard error of the slope from the residuals, `√(s²·[(AᵀA)⁻¹]₁₁)` with
    /// `s² = Σr²/(n − p)`: exact for independent residuals; the residuals of a run are
    /// correlated from sample to sample, so for a run it is a lower bound (docs/cli.md).
    pub slope_std_error: f64,
    /// (sin, cos) coefficients for each requested frequency.
    pub harmonics: Vec<(f64, f64)>,
    /// Their standard errors, as `slope_std_error` (same order).
    pub harmonic_std_errors: Vec<(f64, f64)>,
    /// RMS of the residuals of the full fit, √(Σr²/(n − p)) (the series' unit).
    pub residual_rms: f64,
    /// Peak-to-peak of y minus the fitted line (offset + slope·t), over the window.
    pub detrended_p2p: f64,
    pub n: usize,
}

impl TrendFit {
    /// Amplitude of harmonic `k`.
    pub fn amplitude(&self, k: usize) -> f64 {
        let (a, b) = self.harmonics[k];
        a.hypot(b)
    }

    /// Standard error of [`TrendFit::amplitude`] `k`, to first order in the coefficients'
    /// errors: √((a·σ_a)² + (b·σ_b)²)/√(a² + b²) (the larger σ where the amplitude is 0).
    pub fn amplitude_std_error(&self, k: usize) -> f64 {
        let ((a, b), (sa, sb)) = (self.harmonics[k], self.harmonic_std_errors[k]);
        let amp = a.hypot(b);
        if amp > 0.0 { (a * sa).hypot(b * sb) / amp } else { sa.max(sb) }
    }

    /// Standard error of the mean of the fitted samples, `residual_rms/√n`: the resolution of
    /// a window mean under the same residuals (a lower bound, as `slope_std_error`).
    pub fn mean_std_error(&self) -> f64 {
        self.residual_rms / (self.n as f64).sqrt()
    }
}

/// Mean and half peak-to-peak of a series (summed in its order); `None` when empty.
pub fn mean_and_half_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut n, mut sum, mut lo, mut hi) = (0usize, 0.0, f64::INFINITY, f64::NEG_INFINITY);
    for x in values {
        n += 1;
        sum += x;
        lo = lo.min(x);
        hi = hi.max(x);
    }
    (n > 0).then(|| (sum / n as f64, 0.5 * (hi - lo)))
}

/// Fits `y ≈ c + s·t + Σ a_k sin(ω_k t) + b_k cos(ω_k t)` over the samples with t in [t0, t1].
/// Returns `None` with fewer samples than unknowns or a singular system.
pub fn fit_trend(t: &[f64], y: &[f64], t0: f64, t1: f64, freqs_rad_s: &[f64]) -> Option<TrendFit> {
    let p = 2 + 2 * freqs_rad_s.len();
    let tm = 0.5 * (t0 + t1);
    let mut ata = DMatrix::<f64>::zeros(p, p);
    let mut aty = DVector::<f64>::zeros(p);
    let mut row = vec![0.0; p];
    let mut n = 0usize;
    for (&ti, &yi) in t.iter().zip(y) {
        if ti < t0 || ti > t1 {
            continue;
        }
        n += 1;
        row[0] = 1.0;
        row[1] = ti - tm;
        for (k, &w) in freqs_rad_s.iter().enumerate() {
            let (s, c) = (w * ti).sin_cos();
            row[2 + 2 * k] = s;
            row[3 + 2 * k] = c;
        }
        for i in 0..p {
            aty[i] += row[i] * yi;
            for j in 0..=i {
                ata[(i, j)] += row[i] * row[j];
            }
        }
    }
    if n < p {
        return None;
    }
    for i in 0..p {
        for j in 0..i {
            ata[(j, i)] = ata[(i, j)];
        }
    }
    let chol = ata.cholesky()?;
    let x = chol.solve(&aty);
    let slope = x[1];
    let offset = x[0] - slope * tm;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut sum_r2 = 0.0;
    for (&ti, &yi) in t.iter().zip(y) {
        if ti < t0 || ti > t1 {
            continue;
        }
        let r = yi - (offset + slope * ti);
        lo = lo.min(r);
        hi = hi.max(r);
        let mut full = x[0] + x[1] * (ti - tm);
        for (k, &w) in freqs_rad_s.iter().enumerate() {
            let (sn, cs) = (w * ti).sin_cos();
            full += x[2 + 2 * k] * sn + x[3 + 2 * k] * cs;
        }
        sum_r2 += (yi - full).powi(2);
    }
    let dof = (n - p).max(1) as f64;
    // √(s²·[(AᵀA)⁻¹]_jj) for the parameter j.
    let std_error = |j: usize| {
        let mut e = DVector::<f64>::zeros(p);
        e[j] = 1.0;
        (sum_r2 / dof * chol.solve(&e)[j]).max(0.0).sqrt()
    };
    let slope_std_error = std_error(1);
    Some(TrendFit {
        offset,
        slope,
        slope_std_error,
        harmonics: (0..freqs_rad_s.len()).map(|k| (x[2 + 2 * k], x[3 + 2 * k])).collect(),
        harmonic_std_errors: (0..freqs_rad_s.len())
            .map(|k| (std_error(2 + 2 * k), std_error(3 + 2 * k)))
            .collect(),
        residual_rms: (sum_r2 / dof).sqrt(),
        detrended_p2p: hi - lo,
        n,
    })
}

/// The estimation window: from `settle_s`, an integer number of rolling periods long when the
/// deck rolls (as many as fit before `end_s`), else up to `end_s`.
pub fn window(settle_s: f64, end_s: f64, period_s: Option<f64>) -> (f64, f64) {
    match period_s {
        Some(p) if end_s - settle_s >= p => {
            let n = ((end_s - settle_s) / p + 1e-9).floor();
            (settle_s, settle_s + n * p)
        }
        _ => (settle_s, end_s),
    }
}

/// Drift, tilt amplitude and azimuth swing of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimates {
    pub window_s: (f64, f64),
    /// Constant component of dα/dt (rad/s).
    pub drift_rad_s: f64,
    /// Standard error of `drift_rad_s` (rad/s), [`TrendFit::slope_std_error`].
    pub drift_std_error_rad_s: f64,
    /// Amplitude of β at the rolling frequency (rad); half peak-to-peak on a still deck.
    pub tilt_amplitude_rad: f64,
    /// Standard error of `tilt_amplitude_rad` (rad) from the fit's residuals, where it is a
    /// fitted amplitude (one or a few fitted frequencies); `None` otherwise.
    pub tilt_amplitude_std_error_rad: Option<f64>,
    /// Peak-to-peak of α about its fitted trend line (rad).
    pub azimuth_swing_rad: f64,
    /// Mean of β over the window (rad).
    pub tilt_mean_rad: f64,
    /// Its resolution (rad): the residuals of β's fit over √n ([`TrendFit::mean_std_error`]).
    pub tilt_mean_std_error_rad: f64,
    /// Slope of β's fitted trend over the window (rad/s), the rolling harmonics fitted alongside.
    pub tilt_rate_rad_s: f64,
    /// Amplitude of β at the Schuler frequency (rad), when the window holds a Schuler period.
    pub schuler_tilt_amplitude_rad: Option<f64>,
    /// Its standard error (rad).
    pub schuler_tilt_amplitude_std_error_rad: Option<f64>,
}

/// Estimates from observed samples of α and β, deck rolling at one frequency (or still).
pub fn estimate(
    t: &[f64],
    alpha: &[f64],
    beta: &[f64],
    window_s: (f64, f64),
    rolling_rad_s: Option<f64>,
    schuler_rad_s: Option<f64>,
) -> Option<Estimates> {
    estimate_with(t, alpha, beta, window_s, rolling_rad_s.as_slice(), false, schuler_rad_s)
}

/// The frequencies fitted beside the trend for a deck moving at `motion_rad_s`: each ω_k and
/// 2ω_k, and for every pair ω_i + ω_j and |ω_i − ω_j| (the products in α̇ = −C·s·φ), each
/// once (1e-9 relative), leaving out those slower than one cycle per window (they cannot be
/// told from the trend). One frequency σ gives `[σ, 2σ]`.
pub fn fit_frequencies(motion_rad_s: &[f64], window_len_s: f64) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    let mut add = |w: f64| {
        if w * window_len_s >= 2.0 * std::f64::consts::PI
            && !out.iter().any(|&x| (x - w).abs() <= 1e-9 * x.max(w))
        {
            out.push(w);
        }
    };
    for &w in motion_rad_s {
        add(w);
        add(2.0 * w);
    }
    for (i, &a) in motion_rad_s.iter().enumerate() {
        for &b in &motion_rad_s[i + 1..] {
            add(a + b);
            add((a - b).abs());
        }
    }
    out
}

/// Most motion components whose harmonics and products are fitted beside the trend; beyond
/// (a realised spectrum) the window's whole common periods alone keep them out of the slope.
pub const MAX_FITTED_COMPONENTS: usize = 6;

/// Estimates from observed samples of α and β, deck moving at the frequencies `motion_rad_s`
/// (empty: still deck, or motion without known frequencies). With several, the tilt
/// amplitude is the root-sum-square of β's amplitudes at the motion frequencies; for a
/// `recorded` motion (no frequencies given) or more than [`MAX_FITTED_COMPONENTS`], √2 × the
/// RMS of β about its trend (the root-sum-square of the amplitudes of any sum of sinusoids).
pub fn estimate_with(
    t: &[f64],
    alpha: &[f64],
    beta: &[f64],
    window_s: (f64, f64),
    motion_rad_s: &[f64],
    recorded: bool,
    schuler_rad_s: Option<f64>,
) -> Option<Estimates> {
    let (t0, t1) = window_s;
    let many = motion_rad_s.len() > MAX_FITTED_COMPONENTS;
    let mut freqs = if motion_rad_s.len() == 1 {
        // One frequency: σ and 2σ whatever the window (the window is whole periods).
        vec![motion_rad_s[0], 2.0 * motion_rad_s[0]]
    } else if many {
        // A spectrum: the window spans whole common periods, over which every component and
        // every product of two averages out; fitting them all would cost O(N²) unknowns.
        Vec::new()
    } else {
        fit_frequencies(motion_rad_s, t1 - t0)
    };
    let mut schuler_index = None;
    if let Some(ws) = schuler_rad_s {
        // Only separable from the trend when the window holds at least one Schuler period.
        if (t1 - t0) * ws >= 2.0 * std::f64::consts::PI {
            schuler_index = Some(freqs.len());
            freqs.push(ws);
        }
    }
    let fa = fit_trend(t, alpha, t0, t1, &freqs)?;
    let fb = fit_trend(t, beta, t0, t1, &freqs)?;
    let tilt_amplitude_rad = match motion_rad_s.len() {
        // A recorded motion (frequencies unknown): √2 × the RMS of β about its trend, which
        // is the root-sum-square of the amplitudes for any sum of sinusoids.
        _ if recorded || many => {
            let (mut sum, mut n) = (0.0, 0usize);
            for (&ti, &bi) in t.iter().zip(beta) {
                if ti >= t0 && ti <= t1 {
                    sum += (bi - (fb.offset + fb.slope * ti)).powi(2);
                    n += 1;
                }
            }
            (2.0 * sum / n.max(1) as f64).sqrt()
        }
        0 => 0.5 * fb.detrended_p2p,
        1 => fb.amplitude(0),
        _ => motion_rad_s
            .iter()
            .filter_map(|&w| freqs.iter().position(|&f| (f - w).abs() <= 1e-9 * f.max(w)))
            .map(|k| fb.amplitude(k).powi(2))
            .sum::<f64>()
            .sqrt(),
    };
    // The fitted amplitudes' standard errors, combined like the amplitudes (root-sum-square).
    let tilt_amplitude_std_error_rad = match motion_rad_s.len() {
        _ if recorded || many => None,
        0 => None,
        1 => Some(fb.amplitude_std_error(0)),
        _ => {
            let ks: Vec<usize> = motion_rad_s
                .iter()
                .filter_map(|&w| freqs.iter().position(|&f| (f - w).abs() <= 1e-9 * f.max(w)))
                .collect();
            let var: f64 =
                ks.iter().map(|&k| (fb.amplitude(k) * fb.amplitude_std_error(k)).powi(2)).sum();
            Some(if tilt_amplitude_rad > 0.0 { var.sqrt() / tilt_amplitude_rad } else { 0.0 })
        }
    };
    let n = fb.n as f64;
    let tilt_mean_rad =
        t.iter().zip(beta).filter(|(ti, _)| **ti >= t0 && **ti <= t1).map(|(_, b)| *b).sum::<f64>()
            / n;
    Some(Estimates {
        window_s,
        drift_rad_s: fa.slope,
        drift_std_error_rad_s: fa.slope_std_error,
        tilt_amplitude_rad,
        tilt_amplitude_std_error_rad,
        azimuth_swing_rad: fa.detrended_p2p,
        tilt_mean_rad,
        tilt_mean_std_error_rad: fb.mean_std_error(),
        tilt_rate_rad_s: fb.slope,
        schuler_tilt_amplitude_rad: schuler_index.map(|k| fb.amplitude(k)),
        schuler_tilt_amplitude_std_error_rad: schuler_index.map(|k| fb.amplitude_std_error(k)),
    })
}

/// Estimates of a run that ended at `end_s`, the deck moving at the frequencies `motion_rad_s`:
/// the window from `settle_s` over whole common periods of the motion ([`window`],
/// [`crate::motion::common_period_s`]), the frequencies of [`estimate_with`] (`recorded`: a motion from a file), and the Schuler
/// frequency when the loop has an integrator (fitted only if the window holds a Schuler
/// period). `None` when the run ended before `settle_s` or the fit is
/// singular. The one rule shared by the multibody run and the simplified ODE.
// The series, the window and the fit's three switches are what both callers (the multibody
// run and the simplified ODE) hold separately; a struct would only rename them at each call.
#[allow(clippy::too_many_arguments)]
pub fn estimate_run(
    t: &[f64],
    alpha: &[f64],
    beta: &[f64],
    settle_s: f64,
    end_s: f64,
    motion_rad_s: &[f64],
    recorded: bool,
    with_integrator: bool,
) -> Option<Estimates> {
    if end_s <= settle_s {
        return None;
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let window_s = window(settle_s, end_s, crate::motion::common_period_s(motion_rad_s));
    let schuler = with_integrator.then(|| two_pi / crate::base::units::schuler_period_s());
    estimate_with(t, alpha, beta, window_s, motion_rad_s, recorded, schuler)
}

/// The frequency in [lo, hi] (rad/s, `n` grid points) at which a sinusoid fitted over
/// [t0, t1] has the largest amplitude.
pub fn dominant_frequency(
    t: &[f64],
    y: &[f64],
    t0: f64,
    t1: f64,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<f64> {
    let mut best: Option<(f64, f64)> = None;
    for k in 0..n {
        let w = lo + (hi - lo) * k as f64 / (n.max(2) - 1) as f64;
        let amp = fit_trend(t, y, t0, t1, &[w])?.amplitude(0);
        if best.is_none_or(|(_, a)| amp > a) {
            best = Some((w, amp));
        }
    }
    best.map(|(w, _)| w)
}

/// Exponential growth rate (1/s, negative for decay) of an oscillation at `freq_rad_s`:
/// its amplitude is fitted in consecutive windows of `window_s` (with a local line removed)
/// and ln(amplitude) regressed on the window centres over [t0, t1].
pub fn growth_rate(
    t: &[f64],
    y: &[f64],
    t0: f64,
    t1: f64,
    freq_rad_s: f64,
    window_s: f64,
) -> Option<f64> {
    let mut centres = Vec::new();
    let mut log_amp = Vec::new();
    let mut a = t0;
    while a + window_s <= t1 + 1e-12 {
        let f = fit_trend(t, y, a, a + window_s, &[freq_rad_s])?;
        centres.push(a + 0.5 * window_s);
        log_amp.push(f.amplitude(0).ln());
        a += window_s;
    }
    Some(fit_trend(&centres, &log_amp, t0, t1, &[])?.slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_frequencies_cover_harmonics_and_products_once() {
        assert_eq!(fit_frequencies(&[1.0], 100.0), vec![1.0, 2.0]);
        // 1 and 0.5: 1, 2, 0.5, (1 again), 1.5, (0.5 again).
        assert_eq!(fit_frequencies(&[1.0, 0.5], 100.0), vec![1.0, 2.0, 0.5, 1.5]);
        // A difference slower than one cycle per window is left to the trend.
        assert_eq!(fit_frequencies(&[1.0, 1.01], 100.0), vec![1.0, 2.0, 1.01, 2.02, 2.01]);
    }

    /// A slope under two incommensurate oscillations and their products, over a window that is
    /// not a common period: recovered to rounding when the product frequencies are fitted.
    #[test]
    fn slope_under_two_frequencies() {
        let (w1, w2) = (1.0, 2f64.sqrt() / 2.0);
        let t: Vec<f64> = (0..15_000).map(|i| i as f64 * 0.02).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                1e-5 * t
                    + 3e-4 * (w1 * t).sin()
                    + 2e-4 * (w2 * t + 0.4).cos()
                    + 1e-4 * ((w1 + w2) * t).sin()
                    + 5e-5 * ((w1 - w2) * t).cos()
            })
            .collect();
        let e = estimate_with(&t, &y, &y, (10.0, 290.0), &[w1, w2], false, None).unwrap();
        assert!((e.drift_rad_s - 1e-5).abs() < 1e-13, "{}", e.drift_rad_s);
        // Without the products, they leak into the slope.
        let f = fit_trend(&t, &y, 10.0, 290.0, &[w1, w2, 2.0 * w1, 2.0 * w2]).unwrap();
        assert!((f.slope - 1e-5).abs() > 1e-10, "{}", f.slope);
        // Tilt: root-sum-square of the amplitudes at the motion frequencies.
        assert!((e.tilt_amplitude_rad - (3e-4f64).hypot(2e-4)).abs() < 1e-12);
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The drift estimator on synthetic signals sampled like the rig (50 Hz): a known slope plus
    /// oscillations at the frequencies it fits (σ, 2σ; and the Schuler frequency in integral
    /// modes). Least squares with the exact model recovers the slope up to rounding: 1e-6
    /// relative (round-off of the normal equations is ~1e-12).
    #[test]
    fn drift_estimator_recovers_known_slope() {
        let sigma = 1.0;
        let slope = -2.523e-5; // rad/s = −5.20 deg/h
        let fs = 50.0;
        let period = 2.0 * std::f64::consts::PI / sigma;
        // Rolling case: 300 s, settle 30 s.
        let t: Vec<f64> = (0..=(300.0 * fs) as usize).map(|k| k as f64 / fs).collect();
        let alpha: Vec<f64> = t
            .iter()
            .map(|&t| {
                0.7 + slope * t
                    + 4e-4 * (sigma * t + 0.3).sin()
                    + 1.5e-4 * (2.0 * sigma * t - 1.1).cos()
            })
            .collect();
        let beta: Vec<f64> = t.iter().map(|&t| 1.0e-3 * (sigma * t - 0.5).sin() + 2e-5).collect();
        let w = window(30.0, 300.0, Some(period));
        let e = estimate(&t, &alpha, &beta, w, Some(sigma), None).unwrap();
        println!(
            "rolling: slope {} vs {slope}: rel {:e}; tilt {} vs 1e-3",
            e.drift_rad_s,
            rel(e.drift_rad_s, slope),
            e.tilt_amplitude_rad
        );
        assert!(rel(e.drift_rad_s, slope) < 1e-6);
        assert!(rel(e.tilt_amplitude_rad, 1.0e-3) < 1e-6);

        // Integral mode: a Schuler oscillation of 0.05° on top, 12 000 s (> 2 Schuler periods).
        let ws = 2.0 * std::f64::consts::PI / crate::base::units::schuler_period_s();
        let t: Vec<f64> = (0..=(12_000.0 * fs) as usize).map(|k| k as f64 / fs).collect();
        let slope = 1.0e-7;
        let alpha: Vec<f64> = t
            .iter()
            .map(|&t| -0.2 + slope * t + 8.7e-4 * (ws * t + 0.9).sin() + 4e-4 * (sigma * t).sin())
            .collect();
        let beta = vec![0.0; t.len()];
        let w = window(30.0, 12_000.0, Some(period));
        let e = estimate(&t, &alpha, &beta, w, Some(sigma), Some(ws)).unwrap();
        println!(
            "schuler: slope {} vs {slope}: rel {:e}",
            e.drift_rad_s,
            rel(e.drift_rad_s, slope)
        );
        assert!(rel(e.drift_rad_s, slope) < 1e-6);
        // And the plain trend fit, no harmonics, on a pure line.
        let y: Vec<f64> = t.iter().map(|&t| 3.0 - 4.0e-6 * t).collect();
        let f = fit_trend(&t, &y, 0.0, 12_000.0, &[]).unwrap();
        assert!(rel(f.slope, -4.0e-6) < 1e-6 && rel(f.offset, 3.0) < 1e-9);
    }

    /// On a line plus white noise the standard error matches the scatter of the slope over
    /// independent realisations: 400 realisations of 600 samples; the spread of their slopes
    /// is known to ±3.5% (1/√(2·400)), the mean reported error to ±0.3%; bound 12%, 3× that.
    #[test]
    fn slope_std_error_matches_scatter() {
        let mut state = 12345u64;
        let mut normal = || {
            // Box–Muller on a 64-bit LCG (Knuth's MMIX constants): enough for a test.
            let mut u = || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (a, b) = (u(), u());
            (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
        };
        let t: Vec<f64> = (0..600).map(|k| k as f64 * 0.1).collect();
        let (mut slopes, mut errors) = (Vec::new(), Vec::new());
        for _ in 0..400 {
            let y: Vec<f64> = t
                .iter()
                .map(|&t| 1.0 + 0.01 * t + 0.3 * (1.0 * t).sin() + 0.05 * normal())
                .collect();
            let f = fit_trend(&t, &y, 0.0, 60.0, &[1.0]).unwrap();
            slopes.push(f.slope);
            errors.push(f.slope_std_error);
        }
        let mean = slopes.iter().sum::<f64>() / slopes.len() as f64;
        let spread = (slopes.iter().map(|s| (s - mean).powi(2)).sum::<f64>()
            / (slopes.len() - 1) as f64)
            .sqrt();
        let reported = errors.iter().sum::<f64>() / errors.len() as f64;
        println!("slope spread {spread:e}, mean reported standard error {reported:e}");
        assert!(rel(reported, spread) < 0.12, "{reported} vs {spread}");
    }
}
