//! Closed forms on a straight leg (still deck, or steaming at constant speed and heading):
//! the lean under each law from any start, the erection time from an initial tilt, and the
//! steady tilt the Earth's rate and the transport rate leave (docs/vertical-gyro.md#erection
//! and #the-steady-tilt).
//!
//! On such a leg the apparent vertical's lean X and the drift D (both in the heading frame)
//! are constant, and the lean relative to the apparent vertical, `V = W − X`, obeys
//! `V̇ = v(V) + D`: `v = −V/τ` (proportional) or `v = −ε·V/|V|` outside the dead band δ
//! (constant-rate). Both are solved exactly; the level frame's turn about its vertical
//! (−i·ω_U·W, ≤ 7.3e-5 rad/s) is left out.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::instruments::vertical_gyro::erection::{Erection, Law};
use nalgebra::Complex;

/// Relative accuracy of the bisections below (of a time or a lean).
const BISECT_REL: f64 = 1e-13;

/// A law on one stretch of time: the constant-rate relay, the proportional law, or none
/// (erection cut out).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Acting {
    Relay { rate_rad_s: f64, dead_band_rad: f64 },
    Linear { time_constant_s: f64 },
    Off,
}

impl Acting {
    /// The law of `e` in its stage at `t_s` (fast erection or normal), on or cut out.
    pub fn of(e: &Erection, t_s: f64, on: bool) -> Acting {
        if !on {
            return Acting::Off;
        }
        let s = e.at(t_s);
        match e.law {
            Law::ConstantRate => {
                Acting::Relay { rate_rad_s: s.rate_rad_s, dead_band_rad: e.dead_band_rad }
            }
            Law::Proportional => Acting::Linear { time_constant_s: s.time_constant_s },
        }
    }
}

/// The drift D (heading frame, rad/s) of a spin axis fixed in space on a straight leg at
/// `speed_m_s` and heading ψ at latitude λ over an Earth turning at `earth_rate_rad_s`: the
/// level frame turns about North at Ω·cos λ + V_E/R and about East at −V_N/R, so
/// D_level = −(Ω·cos λ + V_E/R) − i·V_N/R, and D = D_level·e^{iψ} = −Ω·cos λ·e^{iψ} − i·V/R.
pub fn straight_drift(
    speed_m_s: f64,
    heading_rad: f64,
    lat_rad: f64,
    earth_rate_rad_s: f64,
) -> Complex<f64> {
    -Complex::from_polar(earth_rate_rad_s * lat_rad.cos(), heading_rad)
        - Complex::i() * (speed_m_s / EARTH_RADIUS_M)
}

/// The apparent vertical's lean X (heading frame, rad) on a straight leg: the horizontal
/// specific force that holds the vehicle on its rhumb line, the Coriolis force's and the
/// parallel's curvature, f = −V·(2Ω·sin λ + V·sin ψ·tan λ/R) towards starboard, over g.
pub fn straight_apparent(
    speed_m_s: f64,
    heading_rad: f64,
    lat_rad: f64,
    earth_rate_rad_s: f64,
) -> Complex<f64> {
    let c = 2.0 * earth_rate_rad_s * lat_rad.sin()
        + speed_m_s * heading_rad.sin() * lat_rad.tan() / EARTH_RADIUS_M;
    Complex::new(-(speed_m_s * c / G_M_S2).atan(), 0.0)
}

/// The lean V relative to the apparent vertical after `t_s` under `law` from `v0` with the
/// drift `d`. `Err` when the relay's rate is below the drift (it cannot hold the gyro).
pub fn propagate(
    law: Acting,
    v0: Complex<f64>,
    d: Complex<f64>,
    t_s: f64,
) -> Result<Complex<f64>, String> {
    match law {
        Acting::Off => Ok(v0 + d * t_s),
        Acting::Linear { time_constant_s: tau } => {
            let p = d * tau;
            Ok(p + (v0 - p) * (-t_s / tau).exp())
        }
        Acting::Relay { rate_rad_s, dead_band_rad } => relay(v0, d, rate_rad_s, dead_band_rad, t_s),
    }
}

/// The relay's three phases, each exact: outside the band the pursuit of the apparent vertical
/// against the drift ([`Pursuit`]); inside it the free drift V + D·t; on its edge, with the
/// drift outwards, the slide along the edge to δ·D/|D|.
fn relay(
    v0: Complex<f64>,
    d: Complex<f64>,
    eps: f64,
    delta: f64,
    t_s: f64,
) -> Result<Complex<f64>, String> {
    if eps <= d.norm() {
        return Err(format!(
            "the erection rate {eps:.3e} rad/s does not exceed the drift {:.3e} rad/s: the relay cannot hold the spin axis",
            d.norm()
        ));
    }
    let (mut v, mut left) = (v0, t_s);
    // At most: pursuit → drift across the band → slide.
    for _ in 0..4 {
        if left <= 0.0 {
            break;
        }
        let r = v.norm();
        if r > delta * (1.0 + 1e-12) {
            let p = Pursuit::new(v, d, eps);
            let t_in = p.time_to(delta);
            if t_in >= left {
                return Ok(p.after(left));
            }
            v = p.at_radius(delta);
            left -= t_in;
        } else if d.norm() == 0.0 {
            return Ok(v);
        } else if (v * d.conj()).re > 0.0 && r >= delta * (1.0 - 1e-12) {
            return Ok(slide(v, d, delta, left));
        } else {
            // Free drift to the edge: |v + d·t| = δ, the later root.
            let (b, dd) = ((v * d.conj()).re, d.norm_sqr());
            let t_out = (-b + (b * b + dd * (delta * delta - r * r)).max(0.0).sqrt()) / dd;
            if t_out >= left {
                return Ok(v + d * left);
            }
            v = v + d * t_out;
            v *= delta / v.norm();
            left -= t_out;
        }
    }
    Ok(v)
}

/// On the edge |V| = δ with the drift outwards the relay holds |V| = δ while the drift's
/// tangential part turns V towards D: δ·χ̇ = −|D|·sin χ, χ the angle from D to V, so
/// tan(χ/2) = tan(χ₀/2)·e^{−|D|·t/δ}.
fn slide(v: Complex<f64>, d: Complex<f64>, delta: f64, t_s: f64) -> Complex<f64> {
    let chi0 = (v / d).arg();
    let chi = 2.0 * ((0.5 * chi0).tan() * (-d.norm() * t_s / delta).exp()).atan();
    Complex::from_polar(delta, d.arg() + chi)
}

/// The relay outside its band: `V̇ = −ε·V/|V| + D`, a pursuit of the origin against a steady
/// current. With χ the angle from D to V, r = |V|, k = ε/|D| > 1 and x = tan(χ/2):
/// ṙ = −ε + |D|·cos χ and r·χ̇ = −|D|·sin χ, so dr/dχ = r·(k − cos χ)/sin χ and
///
///   r = r₀·ρ^{k−1}·(1 + x²)/(1 + x₀²),   ρ = x/x₀,
///   t = r₀/(|D|·(1 + x₀²))·[(1 − ρ^{k−1})/(k − 1) + x₀²·(1 − ρ^{k+1})/(k + 1)],
///
/// both decreasing in ρ from ρ = 1 at t = 0 (docs/vertical-gyro.md#erection).
#[derive(Debug, Clone, Copy)]
struct Pursuit {
    r0: f64,
    d: Complex<f64>,
    eps: f64,
    /// χ₀ folded into [0, π] and the sign it had (the motion is symmetric about D).
    chi0: f64,
    sign: f64,
}

impl Pursuit {
    fn new(v0: Complex<f64>, d: Complex<f64>, eps: f64) -> Pursuit {
        let chi = if d.norm() > 0.0 { (v0 / d).arg() } else { 0.0 };
        Pursuit { r0: v0.norm(), d, eps, chi0: chi.abs(), sign: if chi < 0.0 { -1.0 } else { 1.0 } }
    }

    fn k(&self) -> f64 {
        self.eps / self.d.norm()
    }

    /// Whether the path is the straight line along D (no drift, or V₀ along ±D).
    fn straight(&self) -> bool {
        self.d.norm() == 0.0 || self.chi0 < 1e-12 || self.chi0 > std::f64::consts::PI - 1e-12
    }

    /// (r, t, χ) at ρ.
    fn at_rho(&self, ln_rho: f64) -> (f64, f64, f64) {
        let k = self.k();
        let x0 = (0.5 * self.chi0).tan();
        let x = x0 * ln_rho.exp();
        let q = 1.0 + x0 * x0;
        let r = self.r0 * ((k - 1.0) * ln_rho).exp() * (1.0 + x * x) / q;
        let a = if (k - 1.0).abs() < 1e-9 {
            -ln_rho
        } else {
            -((k - 1.0) * ln_rho).exp_m1() / (k - 1.0)
        };
        let b = -((k + 1.0) * ln_rho).exp_m1() / (k + 1.0);
        let t = self.r0 / (self.d.norm() * q) * (a + x0 * x0 * b);
        (r, t, 2.0 * x.atan())
    }

    /// The lean at (r, χ).
    fn lean(&self, r: f64, chi: f64) -> Complex<f64> {
        let dir = if self.d.norm() > 0.0 { self.d.arg() } else { 0.0 };
        Complex::from_polar(r, dir + self.sign * chi)
    }

    /// Straight-line speed of |V| (negative: closing).
    fn closing(&self) -> f64 {
        -self.eps + self.d.norm() * self.chi0.cos()
    }

    fn v0_dir(&self) -> f64 {
        if self.d.norm() > 0.0 { self.d.arg() + self.sign * self.chi0 } else { 0.0 }
    }

    /// Time for |V| to fall to `r` (≤ r₀).
    fn time_to(&self, r: f64) -> f64 {
        if self.straight() {
            return (self.r0 - r) / -self.closing();
        }
        let ln = self.ln_rho_where(|x| x.0 - r);
        self.at_rho(ln).1
    }

    /// The lean once |V| has fallen to `r`.
    fn at_radius(&self, r: f64) -> Complex<f64> {
        if self.straight() {
            return Complex::from_polar(r, self.v0_dir());
        }
        let ln = self.ln_rho_where(|x| x.0 - r);
        let (_, _, chi) = self.at_rho(ln);
        self.lean(r, chi)
    }

    /// The lean after `t` (before |V| reaches the band).
    fn after(&self, t: f64) -> Complex<f64> {
        if self.straight() {
            return Complex::from_polar(self.r0 + self.closing() * t, self.v0_dir());
        }
        let ln = self.ln_rho_where(|x| t - x.1);
        let (r, _, chi) = self.at_rho(ln);
        self.lean(r, chi)
    }

    /// ln ρ ∈ (−∞, 0] where `f(r, t, χ)`, positive at ρ = 1 and increasing in ρ, changes sign,
    /// by bisection.
    fn ln_rho_where(&self, f: impl Fn((f64, f64, f64)) -> f64) -> f64 {
        let (mut hi, mut lo) = (0.0f64, -1.0f64);
        while f(self.at_rho(lo)) > 0.0 && lo > -1e6 {
            lo *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(self.at_rho(mid)) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if (hi - lo).abs() <= BISECT_REL * lo.abs().max(1e-300) {
                break;
            }
        }
        0.5 * (lo + hi)
    }
}

/// The law's stretches from t = 0: fast erection for `fast_erect_s` (if any), then normal.
pub fn stages(e: &Erection) -> Vec<(Acting, f64)> {
    let mut out = Vec::new();
    if e.fast_erect_s > 0.0 {
        out.push((Acting::of(e, 0.0, true), e.fast_erect_s));
    }
    out.push((Acting::of(e, f64::INFINITY, true), f64::INFINITY));
    out
}

/// Erection from a lean `w0` (heading frame) on a straight leg with apparent lean `x` and drift
/// `d`: the first time the tilt from the true vertical, |W|, falls to `within_rad`. `None`
/// when it never does (the steady tilt is beyond it); `Some(0)` when it starts within.
pub fn erection_time_s(
    e: &Erection,
    w0: Complex<f64>,
    (x, d): (Complex<f64>, Complex<f64>),
    within_rad: f64,
) -> Result<Option<f64>, String> {
    if w0.norm() <= within_rad {
        return Ok(Some(0.0));
    }
    let mut t0 = 0.0;
    let mut v = w0 - x;
    for (law, len) in stages(e) {
        if let Some(t) = first_within(law, v, (x, d), within_rad, len)? {
            return Ok(Some(t0 + t));
        }
        if len.is_finite() {
            v = propagate(law, v, d, len)?;
            t0 += len;
        }
    }
    Ok(None)
}

/// The first time in [0, `len`] that |X + V(t)| ≤ `within`, V from `v0` under `law`.
fn first_within(
    law: Acting,
    v0: Complex<f64>,
    (x, d): (Complex<f64>, Complex<f64>),
    within: f64,
    len: f64,
) -> Result<Option<f64>, String> {
    match law {
        Acting::Linear { time_constant_s: tau } => {
            // |P + Q·y| = within with y = e^{−t/τ}, P = X + τD, Q = V₀ − τD: the larger root.
            let (p, q) = (x + d * tau, v0 - d * tau);
            let (a, b, c) = (q.norm_sqr(), (p * q.conj()).re, p.norm_sqr() - within * within);
            let disc = b * b - a * c;
            if disc < 0.0 || a == 0.0 {
                return Ok(None);
            }
            let y = (-b + disc.sqrt()) / a;
            if !(y > 0.0) {
                return Ok(None);
            }
            let t = -tau * y.min(1.0).ln();
            Ok((t <= len).then_some(t))
        }
        _ => {
            // Monotone enough over the pursuit and the slide for a bisection on the closed form;
            // the horizon is the relay's steady state (a few δ/|D| and r₀/ε).
            let horizon = if len.is_finite() { len } else { steady_horizon(law, v0, d) };
            let tilt =
                |t: f64| -> Result<f64, String> { Ok((x + propagate(law, v0, d, t)?).norm()) };
            if tilt(horizon)? > within {
                return Ok(None);
            }
            let (mut lo, mut hi) = (0.0, horizon);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if tilt(mid)? > within {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo <= BISECT_REL * hi {
                    break;
                }
            }
            Ok(Some(hi))
        }
    }
}

/// A time by which the relay has settled to its steady state from `v0`.
fn steady_horizon(law: Acting, v0: Complex<f64>, d: Complex<f64>) -> f64 {
    match law {
        Acting::Relay { rate_rad_s, dead_band_rad } => {
            let reach = v0.norm() / (rate_rad_s - d.norm());
            let slide = if d.norm() > 0.0 { 40.0 * dead_band_rad / d.norm() } else { 0.0 };
            reach + slide + 2.0 * dead_band_rad / rate_rad_s
        }
        Acting::Linear { time_constant_s } => 40.0 * time_constant_s,
        Acting::Off => 0.0,
    }
}

/// The steady lean W (heading frame, rad) on a straight leg: X + τ·D (proportional) or
/// X + δ·D/|D| (constant-rate: on the dead band's edge where the drift pushes it; with no
/// drift the gyro stays wherever in the band the erection left it, and X is returned).
pub fn steady_lean(
    e: &Erection,
    (x, d): (Complex<f64>, Complex<f64>),
) -> Result<Complex<f64>, String> {
    match Acting::of(e, f64::INFINITY, true) {
        Acting::Linear { time_constant_s } => Ok(x + d * time_constant_s),
        Acting::Relay { rate_rad_s, dead_band_rad } => {
            if rate_rad_s <= d.norm() {
                return Err(format!(
                    "the erection rate {rate_rad_s:.3e} rad/s does not exceed the drift {:.3e} rad/s",
                    d.norm()
                ));
            }
            Ok(if d.norm() > 0.0 { x + d * (dead_band_rad / d.norm()) } else { x })
        }
        Acting::Off => Err("erection off".into()),
    }
}
