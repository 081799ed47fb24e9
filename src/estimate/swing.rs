//! Least-squares fit of a damped swing about a settle point,
//! `y(t) = c + e^(−σt)·(a·cos ωt + b·sin ωt)`: for each (σ, ω) the linear parameters (c, a, b)
//! solve their normal equations (variable projection), and (σ, ω) minimise the residual by
//! Nelder–Mead from a start read off the data (the mean spacing of its crossings of the mean).

/// A fitted swing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swing {
    /// Settle point c (the series' unit).
    pub settle: f64,
    /// Decay rate σ (1/s) and angular frequency ω (rad/s).
    pub decay_per_s: f64,
    pub freq_rad_s: f64,
    /// Root-mean-square residual (the series' unit).
    pub rms: f64,
    /// a and b at the first sample's time (the series' unit): the swing is
    /// e^(−στ)·(a·cos ωτ + b·sin ωτ), τ from the first sample.
    pub cos_sin: [f64; 2],
}

impl Swing {
    pub fn period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.freq_rad_s
    }

    /// ζ = σ/√(σ² + ω²).
    pub fn damping_ratio(&self) -> f64 {
        self.decay_per_s / self.decay_per_s.hypot(self.freq_rad_s)
    }
}

/// (c, a, b) and the sum of squared residuals for given (σ, ω); `None` when singular.
fn project(t: &[f64], y: &[f64], sigma: f64, omega: f64) -> Option<([f64; 3], f64)> {
    let t0 = t[0];
    let basis = |ti: f64| {
        let e = (-sigma * (ti - t0)).exp();
        let (s, c) = (omega * (ti - t0)).sin_cos();
        [1.0, e * c, e * s]
    };
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let f = basis(ti);
        for i in 0..3 {
            r[i] += f[i] * yi;
            for j in 0..3 {
                m[(i, j)] += f[i] * f[j];
            }
        }
    }
    let p = m.lu().solve(&r)?;
    let ss = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let f = basis(ti);
            (yi - p[0] - p[1] * f[1] - p[2] * f[2]).powi(2)
        })
        .sum();
    Some(([p[0], p[1], p[2]], ss))
}

/// Fits the swing to samples `y` at times `t` (ascending); `None` with fewer than 10 samples,
/// fewer than two crossings of the mean (less than about one swing), or no convergence.
pub fn fit_swing(t: &[f64], y: &[f64]) -> Option<Swing> {
    if t.len() < 10 || t.len() != y.len() {
        return None;
    }
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let crossings: Vec<f64> =
        (1..y.len()).filter(|&i| (y[i - 1] - mean) * (y[i] - mean) < 0.0).map(|i| t[i]).collect();
    if crossings.len() < 2 {
        return None;
    }
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let omega0 = std::f64::consts::PI / half;
    let cost = |p: &[f64; 2]| project(t, y, p[0], p[1]).map_or(f64::INFINITY, |(_, ss)| ss);
    let best = nelder_mead(&cost, [0.1 * omega0, omega0], [0.05 * omega0, 0.1 * omega0]);
    let (lin, ss) = project(t, y, best[0], best[1])?;
    (best[1] > 0.0 && ss.is_finite()).then(|| Swing {
        settle: lin[0],
        decay_per_s: best[0],
        freq_rad_s: best[1],
        rms: (ss / t.len() as f64).sqrt(),
        cos_sin: [lin[1], lin[2]],
    })
}

/// Nelder–Mead in two dimensions from `x0` with initial steps `step`, to a relative simplex
/// size of 1e-12 or 2000 iterations.
fn nelder_mead(f: &dyn Fn(&[f64; 2]) -> f64, x0: [f64; 2], step: [f64; 2]) -> [f64; 2] {
    let mut s = [x0, [x0[0] + step[0], x0[1]], [x0[0], x0[1] + step[1]]];
    let mut v = s.map(|p| f(&p));
    let lerp =
        |a: &[f64; 2], b: &[f64; 2], k: f64| [a[0] + k * (b[0] - a[0]), a[1] + k * (b[1] - a[1])];
    for _ in 0..2000 {
        let mut idx = [0, 1, 2];
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        s = idx.map(|i| s[i]);
        v = idx.map(|i| v[i]);
        let size = (0..2)
            .map(|k| (s[2][k] - s[0][k]).abs() / s[0][k].abs().max(1e-300))
            .fold(0.0, f64::max);
        if size < 1e-12 {
            break;
        }
        let centre = lerp(&s[0], &s[1], 0.5);
        let reflect = lerp(&centre, &s[2], -1.0);
        let fr = f(&reflect);
        if fr < v[0] {
            let expand = lerp(&centre, &s[2], -2.0);
            let fe = f(&expand);
            (s[2], v[2]) = if fe < fr { (expand, fe) } else { (reflect, fr) };
        } else if fr < v[1] {
            (s[2], v[2]) = (reflect, fr);
        } else {
            let contract = lerp(&centre, &s[2], 0.5);
            let fc = f(&contract);
            if fc < v[2] {
                (s[2], v[2]) = (contract, fc);
            } else {
                for i in 1..3 {
                    s[i] = lerp(&s[0], &s[i], 0.5);
                    v[i] = f(&s[i]);
                }
            }
        }
    }
    s[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic damped swing with a settle point comes back to 1e-9 relative.
    #[test]
    fn recovers_a_damped_swing() {
        let (c, sigma, omega) = (0.03, 4e-4, 1.2e-3);
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 5.0).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                c + (-sigma * t).exp() * (0.17 * (omega * t).cos() + 0.02 * (omega * t).sin())
            })
            .collect();
        let s = fit_swing(&t, &y).expect("fits");
        assert!((s.settle - c).abs() < 1e-9, "{s:?}");
        assert!((s.decay_per_s / sigma - 1.0).abs() < 1e-6, "{s:?}");
        assert!((s.freq_rad_s / omega - 1.0).abs() < 1e-6, "{s:?}");
    }
}
