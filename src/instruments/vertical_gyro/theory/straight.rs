//! Closed forms on a straight leg (still deck, or steaming at constant speed and heading):
//! the lean under each law from any start, the erection time from an initial tilt, and the
//! steady tilt the Earth's rate and the transport rate leave (docs/vertical-gyro.md#erection
//! and #the-steady-tilt).
//!
//! On such a leg the apparent vertical's lean X and the drift D (both in the heading frame)
//! are constant, and the lean relative to the apparent vertical, `V = W − X`, obeys
//! `V̇ = v(V) + D − i·ω_U·(V + X)`: `v = −V/τ` (proportional) or `v = −ε·V/|V|` outside the
//! dead band δ (constant-rate); ω_U, the level frame's turn about its vertical, turns the lean
//! with it. The law acts on the sensor's reading Y, which follows the tilt V through the
//! level's lag, Ẏ = (V − Y)/T. The proportional law and the free gyro are solved exactly with
//! the lag ([`crate::instruments::vertical_gyro::theory::lin2`]); the relay exactly without
//! ω_U (a rotation across V, which changes |V| only through the drift's direction: relative
//! effect ≤ ω_U·t·|D|/ε ≈ 1e-4 on an erection) and without the lag (it moves at ε whatever
//! the reading, until the reading nears the dead band), and its steady state with ω_U.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::instruments::vertical_gyro::erection::{Erection, Law};
use crate::instruments::vertical_gyro::theory::lin2::{self, Forcing};
use nalgebra::Complex;

/// Relative accuracy of the bisections below (of a time or a lean).
const BISECT_REL: f64 = 1e-13;

/// A law on one stretch of time: the constant-rate relay, the proportional law, or none
/// (erection cut out).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Acting {
    /// The relay, its sensor's lag `level_s` (s).
    Relay {
        rate_rad_s: f64,
        dead_band_rad: f64,
        level_s: f64,
    },
    /// The proportional law on the reading through the level's lag `level_s` (s).
    Linear {
        time_constant_s: f64,
        level_s: f64,
    },
    Off {
        level_s: f64,
    },
}

impl Acting {
    /// The law of `e` in its stage at `t_s` (fast erection or normal), on or cut out.
    pub fn of(e: &Erection, t_s: f64, on: bool) -> Acting {
        let level_s = e.level_time_constant_s;
        if !on {
            return Acting::Off { level_s };
        }
        let s = e.at(t_s);
        match e.law {
            Law::ConstantRate => {
                Acting::Relay { rate_rad_s: s.rate_rad_s, dead_band_rad: e.dead_band_rad, level_s }
            }
            Law::Proportional => Acting::Linear { time_constant_s: s.time_constant_s, level_s },
        }
    }
}

/// The state on a straight leg: the lean relative to the apparent vertical V = W − X and the
/// sensor's reading of it (heading frame, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegState {
    pub v: Complex<f64>,
    pub reading: Complex<f64>,
}

impl LegState {
    /// A lean the sensor has settled on.
    pub fn settled(v: Complex<f64>) -> LegState {
        LegState { v, reading: v }
    }
}

/// What a straight leg gives the gyro: the apparent vertical's lean X and the drift D (heading
/// frame) and the level frame's rate about its vertical ω_U, all constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    pub apparent: Complex<f64>,
    pub drift: Complex<f64>,
    pub vertical_rate_rad_s: f64,
}

impl Leg {
    /// A still deck or a straight course at `speed_m_s` and heading ψ, at latitude λ over an
    /// Earth turning at `earth_rate_rad_s`: X and D below, ω_U = Ω·sin λ + V·sin ψ·tan λ/R.
    pub fn straight(speed_m_s: f64, heading_rad: f64, lat_rad: f64, earth_rate_rad_s: f64) -> Leg {
        Leg {
            apparent: straight_apparent(speed_m_s, heading_rad, lat_rad, earth_rate_rad_s),
            drift: straight_drift(speed_m_s, heading_rad, lat_rad, earth_rate_rad_s),
            vertical_rate_rad_s: earth_rate_rad_s * lat_rad.sin()
                + speed_m_s * heading_rad.sin() * lat_rad.tan() / EARTH_RADIUS_M,
        }
    }

    /// The drift of V = W − X: D − i·ω_U·X.
    fn v_drift(&self) -> Complex<f64> {
        self.drift - Complex::i() * self.vertical_rate_rad_s * self.apparent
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

/// The state after `t_s` under `law` from `s0` on `leg`. Linear: with g = 1/τ, Z = (V, Y)
/// obeys Ż = M·Z + (D′, 0), M = [[−i·ω_U, −g], [1/T, −1/T]], D′ = D − i·ω_U·X
/// ([`lin2::solve`]); without a lag (T = 0), and with the erection off (g = 0),
/// V̇ = −a·V + D′, a = g + i·ω_U, so V = P + (V₀ − P)·e^{−a·t}, P = D′/a (V₀ + D′·t for a = 0). The relay leaves the reading settled on V. `Err`
/// when the relay's rate is below the drift (it cannot hold the gyro).
pub fn propagate(law: Acting, s0: LegState, leg: &Leg, t_s: f64) -> Result<LegState, String> {
    let d = leg.v_drift();
    let linear = |g: f64, lag: f64| {
        let w = Complex::new(0.0, leg.vertical_rate_rad_s);
        if lag > 0.0 {
            let m = [
                [-w, Complex::new(-g, 0.0)],
                [Complex::new(1.0 / lag, 0.0), Complex::new(-1.0 / lag, 0.0)],
            ];
            let z = lin2::solve(
                &m,
                [s0.v, s0.reading],
                &[Forcing::constant([d, Complex::new(0.0, 0.0)])],
                t_s,
            );
            return LegState { v: z[0], reading: z[1] };
        }
        let a = w + g;
        if a.norm() == 0.0 {
            return LegState::settled(s0.v + d * t_s);
        }
        let p = d / a;
        LegState::settled(p + (s0.v - p) * (-a * t_s).exp())
    };
    match law {
        // With the erection off the lean does not depend on the reading, which settles on it
        // within a few T.
        Acting::Off { .. } => Ok(linear(0.0, 0.0)),
        Acting::Linear { time_constant_s: tau, level_s } => Ok(linear(1.0 / tau, level_s)),
        Acting::Relay { rate_rad_s, dead_band_rad, level_s } => {
            relay(s0.v, d, (rate_rad_s, dead_band_rad, level_s), leg.vertical_rate_rad_s, t_s)
                .map(LegState::settled)
        }
    }
}

/// The relay's three phases: outside the band the pursuit of the apparent vertical against the
/// drift ([`Pursuit`]), which runs on past the edge until the lagged reading reaches it, a
/// closing speed c times T into the band (the reading of a steady ramp is c·T behind it);
/// inside the band the free drift V + D·t; on its edge, with the drift outwards, the slide
/// along the edge ([`slide`]). The level frame's turn ω_U enters the slide only.
fn relay(
    v0: Complex<f64>,
    d: Complex<f64>,
    (eps, delta, lag): (f64, f64, f64),
    w_u: f64,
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
            // The closing speed at the edge, ε − |D|·cos χ, from the direction there.
            let at_edge = p.at_radius(delta);
            let c = eps - (d * at_edge.conj()).re / delta;
            let stop = (delta - c * lag).max(0.0).min(r);
            let t_in = p.time_to(stop);
            if t_in >= left {
                return Ok(p.after(left));
            }
            v = p.at_radius(stop);
            left -= t_in;
        } else if d.norm() == 0.0 {
            return Ok(v);
        } else if (v * d.conj()).re > 0.0 && r >= delta * (1.0 - 1e-12) {
            return Ok(slide(v, d, delta, w_u, left));
        } else {
            // Free drift to the edge: |v + d·t| = δ, the later root.
            let (b, dd) = ((v * d.conj()).re, d.norm_sqr());
            let t_out = (-b + (b * b + dd * (delta * delta - r * r)).max(0.0).sqrt()) / dd;
            if t_out >= left {
                return Ok(v + d * left);
            }
            v += d * t_out;
            v *= delta / v.norm();
            left -= t_out;
        }
    }
    Ok(v)
}

/// On the edge |V| = δ with the drift outwards the relay holds |V| = δ while the drift's
/// tangential part and the level frame's turn move V along it: δ·χ̇ = −|D|·sin χ − ω_U·δ, χ
/// the angle from D to V, which settles at χ* = −asin(ω_U·δ/|D|). Without ω_U,
/// tan(χ/2) = tan(χ₀/2)·e^{−|D|·t/δ} exactly; with it the same law about χ* at the rate
/// |D|·cos χ*/δ (exact to first order in ω_U·δ/|D|, ~5e-3 on the still deck at 70°).
fn slide(v: Complex<f64>, d: Complex<f64>, delta: f64, w_u: f64, t_s: f64) -> Complex<f64> {
    let s = (w_u * delta / d.norm()).clamp(-1.0, 1.0);
    let star = -s.asin();
    let chi0 = (v / d).arg() - star;
    let rate = d.norm() * star.cos() / delta;
    let chi = 2.0 * ((0.5 * chi0).tan() * (-rate * t_s).exp()).atan();
    Complex::from_polar(delta, d.arg() + star + chi)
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
    /// V₀'s direction (the straight path's).
    dir0: f64,
}

impl Pursuit {
    fn new(v0: Complex<f64>, d: Complex<f64>, eps: f64) -> Pursuit {
        let chi = if d.norm() > 0.0 { (v0 / d).arg() } else { 0.0 };
        Pursuit {
            r0: v0.norm(),
            d,
            eps,
            chi0: chi.abs(),
            sign: if chi < 0.0 { -1.0 } else { 1.0 },
            dir0: v0.arg(),
        }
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
        self.dir0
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

/// The state at `t1` from `s0` at `t0` on a straight leg, erection on, fast erection's end
/// honoured. The lean W = V + X.
pub fn leg(
    e: &Erection,
    s0: LegState,
    leg: &Leg,
    (t0, t1): (f64, f64),
) -> Result<LegState, String> {
    let (mut t, mut s) = (t0, s0);
    if t < e.fast_erect_s && t1 > t {
        let end = t1.min(e.fast_erect_s);
        s = propagate(Acting::of(e, t, true), s, leg, end - t)?;
        t = end;
    }
    if t1 > t {
        s = propagate(Acting::of(e, t, true), s, leg, t1 - t)?;
    }
    Ok(s)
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

/// Erection from a lean `w0` (heading frame) on a straight leg: the first time the tilt from
/// the true vertical, |W|, falls to `within_rad`. `None` when it never does (the steady tilt
/// is beyond it); `Some(0)` when it starts within.
pub fn erection_time_s(
    e: &Erection,
    w0: Complex<f64>,
    leg: &Leg,
    within_rad: f64,
) -> Result<Option<f64>, String> {
    if w0.norm() <= within_rad {
        return Ok(Some(0.0));
    }
    let mut t0 = 0.0;
    let mut s = LegState::settled(w0 - leg.apparent);
    for (law, len) in stages(e) {
        if let Some(t) = first_within(law, s, leg, within_rad, len)? {
            return Ok(Some(t0 + t));
        }
        if len.is_finite() {
            s = propagate(law, s, leg, len)?;
            t0 += len;
        }
    }
    Ok(None)
}

/// The first time in [0, `len`] that |X + V(t)| ≤ `within`, V from `v0` under `law`: |W|
/// falls monotonically over the pursuit and the linear law's approach (a spiral turning at
/// ω_U ≪ 1/τ), so a scan for the first sample within and a bisection inside its step find it.
fn first_within(
    law: Acting,
    s0: LegState,
    leg: &Leg,
    within: f64,
    len: f64,
) -> Result<Option<f64>, String> {
    let horizon = if len.is_finite() { len } else { steady_horizon(law, s0.v, leg.drift) };
    let tilt = |t: f64| -> Result<f64, String> {
        Ok((leg.apparent + propagate(law, s0, leg, t)?.v).norm())
    };
    let n = 256;
    let mut lo = 0.0;
    let mut hi = None;
    for k in 1..=n {
        let t = horizon * k as f64 / n as f64;
        if tilt(t)? <= within {
            hi = Some(t);
            break;
        }
        lo = t;
    }
    let Some(mut hi) = hi else { return Ok(None) };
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

/// A time by which the law has settled to its steady state from `v0`.
fn steady_horizon(law: Acting, v0: Complex<f64>, d: Complex<f64>) -> f64 {
    match law {
        Acting::Relay { rate_rad_s, dead_band_rad, .. } => {
            let reach = v0.norm() / (rate_rad_s - d.norm());
            let slide = if d.norm() > 0.0 { 40.0 * dead_band_rad / d.norm() } else { 0.0 };
            reach + slide + 2.0 * dead_band_rad / rate_rad_s
        }
        Acting::Linear { time_constant_s, .. } => 40.0 * time_constant_s,
        Acting::Off { .. } => 0.0,
    }
}

/// The steady lean W (heading frame, rad) on a straight leg from the start `w0`.
/// Proportional: X + D′/a (≈ X + τ·D for ω_U·τ ≪ 1; the lag holds Y = V in the steady state),
/// whatever the start. Constant-rate: on the dead band's edge, V = δ·e^{iθ}, where the edge's
/// tangential rate vanishes, |D′|·sin(arg D′ − θ) = ω_U·δ (θ = arg D′ for ω_U = 0), about which
/// the level's lag makes the relay chatter by ~ε·T; with no drift the gyro rests where the
/// erection from `w0` left it, the lag's c·T inside the edge ([`propagate`]).
pub fn steady_lean(e: &Erection, w0: Complex<f64>, leg: &Leg) -> Result<Complex<f64>, String> {
    let d = leg.v_drift();
    let x = leg.apparent;
    match Acting::of(e, f64::INFINITY, true) {
        Acting::Linear { time_constant_s, .. } => {
            Ok(x + d / Complex::new(1.0 / time_constant_s, leg.vertical_rate_rad_s))
        }
        Acting::Relay { rate_rad_s, dead_band_rad, .. } => {
            if rate_rad_s <= d.norm() {
                return Err(format!(
                    "the erection rate {rate_rad_s:.3e} rad/s does not exceed the drift {:.3e} rad/s",
                    d.norm()
                ));
            }
            if d.norm() == 0.0 {
                let mut s = LegState::settled(w0 - x);
                for (law, len) in stages(e) {
                    let len = if len.is_finite() { len } else { steady_horizon(law, s.v, d) };
                    s = propagate(law, s, leg, len)?;
                }
                return Ok(s.v + x);
            }
            let s = leg.vertical_rate_rad_s * dead_band_rad / d.norm();
            if s.abs() >= 1.0 {
                return Err(
                    "the level frame's turn outruns the drift along the dead band's edge".into()
                );
            }
            Ok(x + Complex::from_polar(dead_band_rad, d.arg() - s.asin()))
        }
        Acting::Off { .. } => Err("erection off".into()),
    }
}
