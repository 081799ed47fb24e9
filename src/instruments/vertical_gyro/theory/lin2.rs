//! Two coupled linear equations with constant coefficients, `Ż = M·Z + Σ (A + B·t)·e^{μt}`
//! (Z, A, B complex 2-vectors, M a complex 2×2 matrix), solved exactly: the proportional law
//! with its sensor's lag (docs/vertical-gyro.md#the-erection-sensor). A particular solution
//! (P + Q·t)·e^{μt} per forcing term, Q = (μI − M)⁻¹·B and P = (μI − M)⁻¹·(A − Q), plus
//! e^{Mt}·(Z₀ − Z_p(0)), with e^{Mt} = [e^{λ₁t}(M − λ₂I) − e^{λ₂t}(M − λ₁I)]/(λ₁ − λ₂) over the
//! eigenvalues λ = m ± √(m² − det M), m = tr M/2.

use nalgebra::Complex;

pub type C = Complex<f64>;
pub type V2 = [C; 2];
pub type M2 = [[C; 2]; 2];

/// One forcing term (A + B·t)·e^{μt}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forcing {
    pub a: V2,
    pub b: V2,
    pub mu: C,
}

impl Forcing {
    /// A constant `a`.
    pub fn constant(a: V2) -> Forcing {
        Forcing { a, b: [C::new(0.0, 0.0); 2], mu: C::new(0.0, 0.0) }
    }
}

fn mul(m: &M2, v: &V2) -> V2 {
    [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
}

fn sub(a: &V2, b: &V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// (μI − M)⁻¹·v.
fn resolvent(m: &M2, mu: C, v: &V2) -> V2 {
    let n = [[mu - m[0][0], -m[0][1]], [-m[1][0], mu - m[1][1]]];
    let det = n[0][0] * n[1][1] - n[0][1] * n[1][0];
    [(n[1][1] * v[0] - n[0][1] * v[1]) / det, (-n[1][0] * v[0] + n[0][0] * v[1]) / det]
}

/// e^{Mt}·v.
fn exp_times(m: &M2, t: f64, v: &V2) -> V2 {
    let half = (m[0][0] + m[1][1]) * 0.5;
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let q = (half * half - det).sqrt();
    let mv = mul(m, v);
    if q.norm() <= 1e-9 * half.norm().max(1e-300) {
        // Repeated eigenvalue: e^{mt}·(I + t·(M − mI)).
        let e = (half * t).exp();
        return [e * (v[0] + (mv[0] - half * v[0]) * t), e * (v[1] + (mv[1] - half * v[1]) * t)];
    }
    let (l1, l2) = (half + q, half - q);
    let (e1, e2) = ((l1 * t).exp(), (l2 * t).exp());
    let k = |i: usize| (e1 * (mv[i] - l2 * v[i]) - e2 * (mv[i] - l1 * v[i])) / (l1 - l2);
    [k(0), k(1)]
}

/// Z(t) from Z(0) = `z0`.
pub fn solve(m: &M2, z0: V2, forcing: &[Forcing], t: f64) -> V2 {
    let zero = C::new(0.0, 0.0);
    let (mut zp0, mut zpt) = ([zero; 2], [zero; 2]);
    for f in forcing {
        let q = resolvent(m, f.mu, &f.b);
        let p = resolvent(m, f.mu, &sub(&f.a, &q));
        let e = (f.mu * t).exp();
        for i in 0..2 {
            zp0[i] += p[i];
            zpt[i] += (p[i] + q[i] * t) * e;
        }
    }
    let h = exp_times(m, t, &sub(&z0, &zp0));
    [zpt[0] + h[0], zpt[1] + h[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The solution satisfies its equation (central difference) and starts at z0, for a stiff
    /// matrix like the lagged law's (eigenvalues −1/120 and −5 1/s) with constant, ramp and
    /// rotating forcing.
    #[test]
    fn solve_solves_its_equation() {
        let (tau, lag, r) = (120.0, 0.2, 0.05);
        let m: M2 = [
            [C::new(0.0, -5e-5), C::new(-1.0 / tau, 0.0)],
            [C::new(1.0 / lag, 0.0), C::new(-1.0 / lag, -r)],
        ];
        let f = [
            Forcing::constant([C::new(-5e-5, 0.0), C::new(0.0, 0.0)]),
            Forcing {
                a: [C::new(0.0, -1e-5), C::new(-1.5, 0.2)],
                b: [C::new(3e-7, 0.0), C::new(0.0, 1e-3)],
                mu: C::new(0.0, -r),
            },
        ];
        let z0 = [C::new(0.08, 0.01), C::new(0.07, -0.02)];
        let z = |t: f64| solve(&m, z0, &f, t);
        assert!((z(0.0)[0] - z0[0]).norm() < 1e-15 && (z(0.0)[1] - z0[1]).norm() < 1e-15);
        let h = 1e-4;
        for t in [0.3, 4.0, 60.0, 300.0] {
            let (a, b) = (z(t + h), z(t - h));
            let zt = z(t);
            let mut rhs = mul(&m, &zt);
            for g in &f {
                let e = (g.mu * t).exp();
                for (i, r) in rhs.iter_mut().enumerate() {
                    *r += (g.a[i] + g.b[i] * t) * e;
                }
            }
            for i in 0..2 {
                let d = (a[i] - b[i]) / (2.0 * h);
                // Truncation h²/6·Z‴ (≤ 125·|Ż|·h² here) and rounding 1e-16/h.
                assert!(
                    (d - rhs[i]).norm() < 1e-6 * rhs[i].norm() + 1e-11,
                    "t = {t}, {i}: {d} vs {}",
                    rhs[i]
                );
            }
        }
    }
}
