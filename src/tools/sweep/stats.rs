//! A sweep's statistics: per column over the points that finished, the mean, the sample
//! standard deviation and the Student-t 95% interval of the mean (its quantile from the
//! regularised incomplete beta function).

use crate::tools::sweep::row::Row;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Sample statistics of one output over the points of a sweep.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Statistic {
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1); `None` for a single point.
    pub std: Option<f64>,
    /// 95% confidence interval of the mean, `mean ∓ t₀.₉₇₅(n−1)·std/√n` (Student-t: the points
    /// are independent draws, e.g. over `motion.seed`, of an output with unknown variance);
    /// `None` for a single point.
    pub ci95: Option<[f64; 2]>,
    pub n: usize,
}

impl Statistic {
    /// Statistics of `values` in the order given (sums run in that order), `None` when empty.
    pub fn of(values: &[f64]) -> Option<Statistic> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        if n == 1 {
            return Some(Statistic { mean, std: None, ci95: None, n });
        }
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let std = var.sqrt();
        let half = student_t_quantile(0.975, (n - 1) as f64) * std / (n as f64).sqrt();
        Some(Statistic { mean, std: Some(std), ci95: Some([mean - half, mean + half]), n })
    }
}

/// Statistics of every column over the `ok` rows, in the rows' order (a column's values that
/// are not finite left out).
pub fn statistics(rows: &[Row]) -> BTreeMap<String, Statistic> {
    let of = |name: &str| -> Option<Statistic> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.status == "ok")
            .filter_map(|r| r.get(name))
            .filter(|x| x.is_finite())
            .collect();
        Statistic::of(&v)
    };
    let names: std::collections::BTreeSet<&String> =
        rows.iter().flat_map(|r| r.columns.0.iter().map(|(n, _)| n)).collect();
    names.into_iter().filter_map(|n| Some((n.clone(), of(n)?))).collect()
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms: relative error < 1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    for (k, c) in C.iter().enumerate().skip(1) {
        a += c / (x + k as f64);
    }
    let t = x + 7.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularised incomplete beta I_x(a, b) by its continued fraction (modified Lentz).
fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    // The fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise.
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(1.0 - x, b, a);
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp() / a;
    let tiny = 1e-300;
    let (mut c, mut d) = (1.0, 1.0 - (a + b) * x / (a + 1.0));
    d = if d.abs() < tiny { tiny } else { d };
    d = 1.0 / d;
    let mut f = d;
    for m in 1..500 {
        let m = m as f64;
        for num in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + num * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = 1.0 + num / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            f *= c * d;
        }
        if (c * d - 1.0).abs() < 1e-16 {
            break;
        }
    }
    front * f
}

/// Student-t distribution function with `nu` degrees of freedom.
fn student_t_cdf(t: f64, nu: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(nu / (nu + t * t), 0.5 * nu, 0.5);
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The `p` quantile (0.5 < p < 1) of Student's t with `nu` degrees of freedom, by bisection
/// of the distribution function to 1e-12 relative.
pub fn student_t_quantile(p: f64, nu: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, nu) < p {
        hi *= 2.0;
    }
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, nu) < p { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tools::sweep::row::Columns;

    /// Against closed forms (ν = 1: tan(π(p − ½)); ν = 2: (2p − 1)/√(2p(1 − p))) and the
    /// tabulated t₀.₉₇₅ (10 significant digits); bisection stops at 1e-12 relative.
    #[test]
    fn student_t_quantiles() {
        let p: f64 = 0.975;
        let exact1 = (std::f64::consts::PI * (p - 0.5)).tan();
        let exact2 = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
        assert!((student_t_quantile(p, 1.0) / exact1 - 1.0).abs() < 1e-10);
        assert!((student_t_quantile(p, 2.0) / exact2 - 1.0).abs() < 1e-10);
        for (nu, table) in [
            (3.0, 3.182446305),
            (4.0, 2.776445105),
            (10.0, 2.228138852),
            (30.0, 2.042272456),
            (1000.0, 1.962339081),
        ] {
            let t = student_t_quantile(p, nu);
            assert!((t - table).abs() < 2e-9, "ν = {nu}: {t} against {table}");
        }
    }

    #[test]
    fn statistic_of_a_sample() {
        // 1..=5: mean 3, sample variance 2.5, t₀.₉₇₅(4) = 2.776445105.
        let s = Statistic::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!((s.mean, s.n), (3.0, 5));
        assert!((s.std.unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
        let half = 2.776445105 * 2.5f64.sqrt() / 5f64.sqrt();
        let [lo, hi] = s.ci95.unwrap();
        assert!((lo - (3.0 - half)).abs() < 1e-8 && (hi - (3.0 + half)).abs() < 1e-8, "{lo} {hi}");
        let one = Statistic::of(&[7.0]).unwrap();
        assert_eq!((one.mean, one.std, one.ci95, one.n), (7.0, None, None, 1));
        assert!(Statistic::of(&[]).is_none());
    }

    fn row(index: usize, drift: Option<f64>, status: &str) -> Row {
        let cols = [
            ("drift_deg_per_h", drift),
            ("simplified.drift_deg_per_h", drift.map(|d| d * 1.01)),
            ("analytic.drift_deg_per_h", Some(-5.2)),
            ("tilt_amplitude_deg", drift.map(|d| d.abs().sqrt())),
            ("simplified.tilt_amplitude_deg", None),
        ];
        Row {
            index,
            values: vec![format!("{index}")],
            status: status.into(),
            columns: Columns(cols.iter().map(|(n, v)| (n.to_string(), *v)).collect()),
            steps: 1000,
            wall_time_s: 0.1 * index as f64,
            warnings: Vec::new(),
        }
    }

    /// Only `ok` rows count; an output missing from every row has no entry.
    #[test]
    fn statistics_skip_failed_rows() {
        let rows = vec![
            row(0, Some(-5.0), "ok"),
            row(1, Some(99.0), "diverged at 3 s: x"),
            row(2, Some(-5.5), "ok"),
        ];
        let st = statistics(&rows);
        assert_eq!(st["drift_deg_per_h"].n, 2);
        assert_eq!(st["drift_deg_per_h"].mean, -5.25);
        assert!(!st.contains_key("simplified.tilt_amplitude_deg"));
    }
}
