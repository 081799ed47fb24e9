//! Quasi-polynomials `Σ c·τ^p·e^{λτ}` (c and λ complex, p ≥ 0): the terms of the
//! constant-rate law's series in a steady turn (docs/vertical-gyro.md#the-constant-rate-law-in-a-turn).
//! Sums, products, conjugates (for real τ) and the solutions of `ẏ = λ·y + G(τ)` and of the
//! real-linear `Ẇ = α·W + β·W̄ + G(τ)` stay in the class, and each is exact.

use nalgebra::Complex;

type C = Complex<f64>;

/// Two exponents closer than this (relative to their size) are one.
const SAME_EXPONENT: f64 = 1e-12;

/// A quasi-polynomial in τ.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Quasi {
    /// (c, p, λ): c·τ^p·e^{λτ}.
    terms: Vec<(C, u32, C)>,
}

fn same(a: C, b: C) -> bool {
    (a - b).norm() <= SAME_EXPONENT * (1.0 + a.norm().max(b.norm()))
}

impl Quasi {
    /// `c·e^{λτ}`.
    pub fn exp(c: C, lambda: C) -> Quasi {
        let mut q = Quasi::default();
        q.push(c, 0, lambda);
        q
    }

    /// The constant `c`.
    pub fn constant(c: C) -> Quasi {
        Quasi::exp(c, C::new(0.0, 0.0))
    }

    fn push(&mut self, c: C, p: u32, lambda: C) {
        match self.terms.iter_mut().find(|t| t.1 == p && same(t.2, lambda)) {
            Some(t) => t.0 += c,
            None => self.terms.push((c, p, lambda)),
        }
    }

    pub fn add(&self, o: &Quasi) -> Quasi {
        let mut q = self.clone();
        for &(c, p, l) in &o.terms {
            q.push(c, p, l);
        }
        q
    }

    pub fn scale(&self, k: C) -> Quasi {
        Quasi { terms: self.terms.iter().map(|&(c, p, l)| (c * k, p, l)).collect() }
    }

    /// The complex conjugate for real τ: c̄·τ^p·e^{λ̄τ}.
    pub fn conj(&self) -> Quasi {
        Quasi { terms: self.terms.iter().map(|&(c, p, l)| (c.conj(), p, l.conj())).collect() }
    }

    /// The real part, (Q + Q̄)/2.
    pub fn re(&self) -> Quasi {
        self.add(&self.conj()).scale(C::new(0.5, 0.0))
    }

    /// The imaginary part, (Q − Q̄)/(2i).
    pub fn im(&self) -> Quasi {
        self.add(&self.conj().scale(C::new(-1.0, 0.0))).scale(C::new(0.0, -0.5))
    }

    pub fn mul(&self, o: &Quasi) -> Quasi {
        let mut q = Quasi::default();
        for &(a, p, l) in &self.terms {
            for &(b, s, m) in &o.terms {
                q.push(a * b, p + s, l + m);
            }
        }
        q
    }

    pub fn eval(&self, tau: f64) -> C {
        self.terms.iter().map(|&(c, p, l)| c * tau.powi(p as i32) * (l * tau).exp()).sum()
    }

    /// The solution of `ẏ = λ·y + G(τ)`, `y(0) = y0`, G = `self`:
    /// y = e^{λτ}·(y0 + ∫₀^τ e^{−λs}·G(s) ds). For a term c·s^p·e^{μs} the integrand is
    /// c·s^p·e^{νs}, ν = μ − λ; for ν = 0 its integral is c·τ^{p+1}/(p + 1), else
    /// c·[e^{ντ}·Σ_{j=0..p} (−1)^j·p!/(p−j)!·τ^{p−j}/ν^{j+1} − (−1)^p·p!/ν^{p+1}].
    pub fn solve_scalar(&self, lambda: C, y0: C) -> Quasi {
        let mut out = Quasi::exp(y0, lambda);
        for &(c, p, mu) in &self.terms {
            let nu = mu - lambda;
            if same(mu, lambda) {
                out.push(c / (p + 1) as f64, p + 1, lambda);
                continue;
            }
            let mut falling = 1.0; // p!/(p−j)!
            for j in 0..=p {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                out.push(c * sign * falling / nu.powu(j + 1), p - j, mu);
                falling *= (p - j) as f64;
            }
            let fact: f64 = (1..=p).map(|k| k as f64).product();
            let sign = if p % 2 == 0 { 1.0 } else { -1.0 };
            out.push(-c * sign * fact / nu.powu(p + 1), 0, lambda);
        }
        out
    }

    /// The solution of the real-linear `Ẇ = α·W + β·W̄ + G(τ)`, `W(0) = w0`, G = `self`: with
    /// its conjugate, Z = (W, W̄) obeys Ż = M·Z + (G, Ḡ), M = [[α, β], [β̄, ᾱ]], whose
    /// eigenvalues λ solve λ² − 2·Re α·λ + |α|² − |β|² = 0 and eigenvectors are (β, λ − α); in
    /// that basis each component is [`Quasi::solve_scalar`].
    pub fn solve_coupled(&self, alpha: C, beta: C, w0: C) -> Quasi {
        if beta.norm() == 0.0 {
            return self.solve_scalar(alpha, w0);
        }
        let (b, m) = (beta, alpha.re);
        let disc = (C::new(m * m - alpha.norm_sqr() + beta.norm_sqr(), 0.0)).sqrt();
        let lam = [C::new(m, 0.0) + disc, C::new(m, 0.0) - disc];
        // P = [[β, β], [λ₁ − α, λ₂ − α]]; P⁻¹ = [[p22, −p12], [−p21, p11]]/det; the W̄ row of
        // M·v = λ·v holds too: β̄·β + ᾱ·(λ − α) = λ·(λ − α) is the characteristic equation.
        let (p11, p12, p21, p22) = (b, b, lam[0] - alpha, lam[1] - alpha);
        let det = p11 * p22 - p12 * p21;
        let inv = [[p22 / det, -p12 / det], [-p21 / det, p11 / det]];
        let g_bar = self.conj();
        let z0 = [w0, w0.conj()];
        let mut w = Quasi::default();
        for k in 0..2 {
            let forcing = self.scale(inv[k][0]).add(&g_bar.scale(inv[k][1]));
            let y0 = inv[k][0] * z0[0] + inv[k][1] * z0[1];
            let y = forcing.solve_scalar(lam[k], y0);
            w = w.add(&y.scale(if k == 0 { p11 } else { p12 }));
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forcing(r: f64) -> Quasi {
        let i = C::new(0.0, r);
        let g = Quasi::constant(C::new(1e-3, -2e-4))
            .add(&Quasi::exp(C::new(3e-4, 1e-4), i))
            .add(&Quasi::exp(C::new(-2e-4, 5e-5), -i))
            .add(&Quasi::exp(C::new(1e-4, 0.0), i * 2.0 + C::new(-0.01, 0.0)));
        g.add(&g.mul(&g).scale(C::new(10.0, 0.0)))
    }

    /// Each solution satisfies its equation (by a central difference) and its start value,
    /// for a forcing with constant, rotating, decaying and product terms and for a resonant
    /// one (the forcing at an eigenvalue, which makes secular terms).
    #[test]
    fn the_solutions_solve_their_equations() {
        let r = 0.05;
        let h = 1e-3;
        let w0 = C::new(2e-3, -1e-3);
        let g = forcing(r);
        let lam = C::new(-0.002, r);
        let y = g.add(&Quasi::exp(C::new(1e-4, 2e-4), lam)).solve_scalar(lam, w0);
        let (alpha, beta) = (C::new(-0.003, r), C::new(0.003, -2e-6));
        let w = g.solve_coupled(alpha, beta, w0);
        // At τ = 0 terms up to ~0.5 (c/ν with ν ~ 2e-3) cancel to w0: rounding ~1e-16 of them.
        assert!((y.eval(0.0) - w0).norm() < 1e-15, "{}", y.eval(0.0) - w0);
        assert!((w.eval(0.0) - w0).norm() < 1e-15, "{}", w.eval(0.0) - w0);
        for tau in [0.5, 7.0, 31.0, 125.0] {
            let d = |q: &Quasi| (q.eval(tau + h) - q.eval(tau - h)) / (2.0 * h);
            let g_t = g.eval(tau);
            let rhs_y = lam * y.eval(tau) + g_t + C::new(1e-4, 2e-4) * (lam * tau).exp();
            let rhs_w = alpha * w.eval(tau) + w.eval(tau).conj() * beta + g_t;
            // Central difference: truncation h²/6 times the third derivative, below 1e-9 of the
            // rate here; rounding ~1e-17/h = 1e-14.
            assert!((d(&y) - rhs_y).norm() < 1e-9 * rhs_y.norm() + 1e-13, "τ = {tau}");
            assert!((d(&w) - rhs_w).norm() < 1e-9 * rhs_w.norm() + 1e-13, "τ = {tau}");
        }
    }

    /// Re and Im are the real and imaginary parts pointwise; the product is the product.
    #[test]
    fn parts_and_products_are_pointwise() {
        let a = Quasi::exp(C::new(0.3, -0.2), C::new(0.0, -0.03))
            .add(&Quasi::constant(C::new(0.1, 0.4)));
        let b = Quasi::exp(C::new(-0.5, 0.7), C::new(-0.01, 0.06));
        for tau in [0.0, 3.3, 47.0] {
            let (x, y) = (a.eval(tau), b.eval(tau));
            assert!((a.re().eval(tau) - x.re).norm() < 1e-15);
            assert!((a.im().eval(tau) - x.im).norm() < 1e-15);
            assert!((a.mul(&b).eval(tau) - x * y).norm() < 1e-15);
        }
    }
}
