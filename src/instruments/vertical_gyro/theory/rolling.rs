//! The error on a rolling deck: the steady tilt the erection holds when the apparent vertical
//! at the gyro swings with the deck (docs/vertical-gyro.md#the-error-on-a-rolling-deck).
//!
//! The gyro above the rolling centre is carried round it: its apparent vertical leans by
//! X(t) ≈ −(z_c/g)·(φ̈', −θ̈'-ish), a swing at the deck's frequencies whose mean is zero to
//! second order in the deck angles. The gyro moves at ε ≪ the swing's rate, so over a period
//! it sees the swing averaged (the method of averaging): its lean W obeys
//! `Ẇ = ⟨v(W − X(t))⟩ + D`, with the mean over the motion's period, and it settles where
//! `⟨v(W − X)⟩ = −D`:
//!
//! - proportional: ⟨v⟩ = −⟨g·(W − X)⟩/τ (g the cut-outs' gate, 1 while erecting), so
//!   W = (⟨g·X⟩ + τ·D)/⟨g⟩: without a cut-out the still deck's τ·D plus the swing's mean —
//!   rolling rectifies nothing through a linear law;
//! - constant-rate: ⟨v⟩ = −ε·⟨g·(W − X)/|W − X|; |W − X| > δ⟩, the gradient of the convex
//!   ε·⟨g·(|W − X| − δ)⁺⟩: the swing dithers the relay into a smooth law, a proportional one
//!   near W = 0 with a time constant set by the swing's size and shape (a line swing of
//!   amplitude A: τ = π·A/(2ε); a circle of radius A: 2A/ε), so the tilt the drift holds is no
//!   longer the still deck's dead band δ but about τ·|D|.
//!
//! The law reads the tilt through the level's lag T, so it sees the swing low-passed
//! (at σ = 1 rad/s and T = 0.2 s, 2% smaller and 0.2 rad late): the mean is taken over the
//! lagged swing. The level frame's turn about its vertical, ω_U, adds −i·ω_U·W to the drift. The gyro's own
//! swing over the period, ∫(v − ⟨v⟩), shifts what the law sees (first order in ε/(σ·A) for a
//! swing that goes round, as an elliptical one does); it is put back into the mean and the
//! equilibrium found again, a few times (the second step of the method of averaging). The
//! averaging holds while that swing, ~ε/σ, is small against the apparent vertical's; past
//! that the closed form is not given.

use crate::instruments::vertical_gyro::erection::{Erection, Law};
use crate::instruments::vertical_gyro::theory::simplified::drive_at;
use crate::motion::DeckMotion;
use nalgebra::{Complex, Matrix2, Vector2};

/// The largest ε/(σ·A) (the gyro's swing over the apparent vertical's RMS swing, σ the
/// motion's lowest frequency) the averaged field is used at: the averaging's error is of
/// relative order (ε/(σ·A))², 4% at 0.2.
pub const MAX_SWING_RATIO: f64 = 0.2;

/// The largest RMS of the gyro's own swing over the motion's period, against the apparent
/// vertical's, the averaged field is used at (a sea's groups leave the relay undithered in
/// their lulls, and its own swing grows; measured: 0.3% off the multibody model at 0.025 on
/// the paper's deck, 0.9% at 0.043 and 2.8% at 0.114 in the rough sea).
pub const MAX_OWN_SWING: f64 = 0.12;

/// The apparent vertical's swing over one period of the motion, equally spaced samples:
/// its lean (heading frame, rad) and whether the erection is on.
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    pub apparent: Vec<Complex<f64>>,
    pub on: Vec<bool>,
    /// The motion's lowest frequency (rad/s) and its period (s).
    pub slowest_rad_s: f64,
    pub period_s: f64,
}

impl Swing {
    /// `n` samples of the motion's apparent vertical over [t0, t0 + its period), the gates as
    /// the cut-outs of `e` see them.
    pub fn of(motion: &DeckMotion, e: &Erection, t0: f64, n: usize) -> Result<Swing, String> {
        let period = motion.period_s().ok_or("a still deck has no swing")?;
        let slowest = motion.frequencies_rad_s().into_iter().fold(f64::INFINITY, f64::min);
        let mut s = Swing {
            apparent: Vec::with_capacity(n),
            on: Vec::with_capacity(n),
            slowest_rad_s: slowest,
            period_s: period,
        };
        for k in 0..n {
            let d = drive_at(motion, t0 + period * k as f64 / n as f64);
            s.apparent.push(d.apparent);
            s.on.push(e.is_on(&d.gates));
        }
        Ok(s)
    }

    /// The swing's RMS about its mean (rad).
    pub fn rms(&self) -> f64 {
        let n = self.apparent.len() as f64;
        let mean: Complex<f64> = self.apparent.iter().sum::<Complex<f64>>() / n;
        (self.apparent.iter().map(|x| (x - mean).norm_sqr()).sum::<f64>() / n).sqrt()
    }
}

/// The steady lean on the swing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingTilt {
    /// W (heading frame, rad): starboard (re), bow (im).
    pub lean: Complex<f64>,
    /// The mean of indicated minus true pitch and roll (rad), at zero deck pitch.
    pub pitch_error_rad: f64,
    pub roll_error_rad: f64,
    /// |W − ⟨X⟩|/|D|: the time constant the swing makes of the law along the drift (s).
    pub time_constant_s: f64,
    /// The gyro's own swing over the period, RMS, against the apparent vertical's.
    pub own_swing_ratio: f64,
}

/// The steady lean of the gyro on `swing` against the drift `d` (heading frame, rad/s) with
/// the level frame turning at `vertical_rate_rad_s` about its vertical.
pub fn steady_on_swing(
    e: &Erection,
    swing: &Swing,
    d: Complex<f64>,
    vertical_rate_rad_s: f64,
) -> Result<RollingTilt, String> {
    let n = swing.apparent.len() as f64;
    let duty = swing.on.iter().filter(|&&o| o).count() as f64 / n;
    if duty == 0.0 {
        return Err("the erection is cut out over the whole motion".into());
    }
    if e.law == Law::ConstantRate {
        let ratio = e.rate_rad_s / (swing.slowest_rad_s * swing.rms());
        if !(ratio <= MAX_SWING_RATIO) {
            return Err(format!(
                "ε/(σ·A) = {ratio:.3} exceeds {MAX_SWING_RATIO}: the gyro's own swing is not small against the apparent vertical's, the averaged field does not hold"
            ));
        }
    }
    let rot = Complex::new(0.0, vertical_rate_rad_s);
    let mean: Complex<f64> = swing.apparent.iter().sum::<Complex<f64>>() / n;
    let lag = |x: &[Complex<f64>]| lagged(x, swing.period_s, e.level_time_constant_s);
    let mut seen = swing.clone();
    seen.apparent = lag(&swing.apparent);
    let mut lean = mean;
    let mut own = 0.0;
    for _ in 0..4 {
        for _ in 0..6 {
            lean = match e.law {
                Law::Proportional => {
                    let tau = e.time_constant_s;
                    let on_mean: Complex<f64> = seen
                        .apparent
                        .iter()
                        .zip(&seen.on)
                        .filter(|(_, o)| **o)
                        .map(|(x, _)| *x)
                        .sum::<Complex<f64>>()
                        / n;
                    (on_mean / tau + d) / (duty / tau + rot)
                }
                Law::ConstantRate => relay_equilibrium(e, &seen, d - rot * lean)?,
            };
        }
        let osc = own_swing(e, swing, lean, &seen);
        own = (osc.iter().map(|o| o.norm_sqr()).sum::<f64>() / n).sqrt() / swing.rms();
        let shifted: Vec<Complex<f64>> =
            swing.apparent.iter().zip(&osc).map(|(x, o)| x - o).collect();
        seen.apparent = lag(&shifted);
    }
    if own > MAX_OWN_SWING {
        return Err(format!(
            "the gyro's own swing over the motion is {own:.2} of the apparent vertical's (above {MAX_OWN_SWING}): the averaged field does not hold"
        ));
    }
    Ok(RollingTilt {
        lean,
        pitch_error_rad: lean.im,
        roll_error_rad: -lean.re,
        time_constant_s: if d.norm() > 0.0 { (lean - mean).norm() / d.norm() } else { f64::NAN },
        own_swing_ratio: own,
    })
}

/// The gyro's periodic swing about `lean` over the period: the integral of the law's rate less
/// its mean, with zero mean, the law seeing the lean against `seen` (the apparent vertical
/// less the swing found before).
fn own_swing(e: &Erection, swing: &Swing, lean: Complex<f64>, seen: &Swing) -> Vec<Complex<f64>> {
    let n = swing.apparent.len();
    let zero = Complex::new(0.0, 0.0);
    let v: Vec<Complex<f64>> = (0..n)
        .map(|k| if seen.on[k] { e.rate(f64::INFINITY, lean - seen.apparent[k]) } else { zero })
        .collect();
    let mean: Complex<f64> = v.iter().sum::<Complex<f64>>() / n as f64;
    let dt = swing.period_s / n as f64;
    let mut out = Vec::with_capacity(n);
    let mut acc = Complex::new(0.0, 0.0);
    for x in v.iter().take(n) {
        acc += (x - mean) * dt;
        out.push(acc);
    }
    let m: Complex<f64> = out.iter().sum::<Complex<f64>>() / n as f64;
    out.iter().map(|x| x - m).collect()
}

/// The periodic response of the lag ẏ = (x − y)/T to samples `x` equally spaced over a
/// period: the recursion run over enough periods that its start has decayed.
fn lagged(x: &[Complex<f64>], period_s: f64, lag_s: f64) -> Vec<Complex<f64>> {
    if lag_s <= 0.0 {
        return x.to_vec();
    }
    let n = x.len();
    let k = -(-period_s / (n as f64 * lag_s)).exp_m1();
    let passes = 2 + (40.0 * lag_s / period_s).ceil() as usize;
    let mut y = x[0];
    let mut out = vec![Complex::new(0.0, 0.0); n];
    for p in 0..passes {
        for j in 0..n {
            y += (x[j] - y) * k;
            if p + 1 == passes {
                out[j] = y;
            }
        }
    }
    out
}

/// The mean relay direction at W, ⟨g·(W − X)/|W − X|; |W − X| > δ⟩: ∇Φ/ε + D/ε.
fn mean_unit(swing: &Swing, w: Complex<f64>, delta: f64) -> Vector2<f64> {
    let mut f = Vector2::zeros();
    for (x, &on) in swing.apparent.iter().zip(&swing.on) {
        let v = w - x;
        let r = v.norm();
        if on && r > delta {
            f += Vector2::new(v.re, v.im) / r;
        }
    }
    f / swing.apparent.len() as f64
}

/// The W where ε·⟨unit⟩ = D: the minimum of the convex Φ(W) = ε·⟨g·(|W − X| − δ)⁺⟩ − D·W,
/// by Newton's method with the Hessian from central differences of the gradient (a step of 1%
/// of the swing spans many samples' kinks; the dead band's edge is in it) and Armijo's
/// backtracking on Φ.
fn relay_equilibrium(e: &Erection, swing: &Swing, d: Complex<f64>) -> Result<Complex<f64>, String> {
    // Started from the swing's mean every time: the convex problem has one minimum.
    let (eps, delta) = (e.rate_rad_s, e.dead_band_rad);
    let n = swing.apparent.len() as f64;
    let dot = |a: Complex<f64>| d.re * a.re + d.im * a.im;
    let phi = |w: Complex<f64>| {
        let s: f64 = swing
            .apparent
            .iter()
            .zip(&swing.on)
            .filter(|(_, o)| **o)
            .map(|(x, _)| ((w - x).norm() - delta).max(0.0))
            .sum();
        eps * s / n - dot(w)
    };
    let grad = |w: Complex<f64>| mean_unit(swing, w, delta) * eps - Vector2::new(d.re, d.im);
    let scale = swing.rms().max(delta);
    let h = 1e-2 * scale;
    let mut w: Complex<f64> = swing.apparent.iter().sum::<Complex<f64>>() / n;
    // The sampled mean field jumps by ε/N where a sample crosses the dead band's edge: the
    // gradient cannot be brought below a few such steps.
    let floor = 4.0 * eps / n;
    for _ in 0..500 {
        let g = grad(w);
        if g.norm() <= floor {
            return Ok(w);
        }
        let col = |dw: Complex<f64>| (grad(w + dw) - grad(w - dw)) / (2.0 * h);
        let mut hess =
            Matrix2::from_columns(&[col(Complex::new(h, 0.0)), col(Complex::new(0.0, h))]);
        hess = (hess + hess.transpose()) * 0.5 + Matrix2::identity() * (1e-9 * eps / scale);
        let mut step = hess.lu().solve(&-g).unwrap_or(-g * (scale / eps));
        if step.dot(&g) >= 0.0 {
            step = -g * (scale / eps);
        }
        let step = Complex::new(step.x, step.y);
        let (f0, slope) = (phi(w), g.x * step.re + g.y * step.im);
        let mut k = 1.0;
        while phi(w + step * k) > f0 + 1e-4 * k * slope && k > 1e-12 {
            k *= 0.5;
        }
        if k <= 1e-12 {
            break;
        }
        w += step * k;
    }
    let residual = grad(w).norm();
    if residual <= 10.0 * floor {
        Ok(w)
    } else {
        Err(format!(
            "the relay cannot balance the drift {:.3e} rad/s on this swing (residual {residual:.2e} rad/s)",
            d.norm()
        ))
    }
}
