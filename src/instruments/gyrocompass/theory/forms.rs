//! The gyro-compass's closed forms (docs/gyrocompass.md#small-angle-equations): the
//! small-angle equations of the spin axis' azimuth α (East of true North) and tilt θ (North
//! end up) in the level frame, which turns at ω = (ω_E, ω_N, ω_U),
//!
//! ```text
//! α̇ = ω_U − k·θ − (P/H)·f_N/g,     k = P/H + ω_N
//! θ̇ = ω_N·α − ω_E − d·θ,           d = D/H
//! ```
//!
//! P the pendulous moment, D the damping torque about the vertical per radian of tilt, H the
//! angular momentum, f_N the North specific force. With the sphere's inertias A (about the
//! East–West axis through the joint) and C (about the vertical), and the liquid's viscous drag
//! c on the sphere's rotation relative to its case, the swing's exponents are the slow pair of
//! the quartic (docs/gyrocompass.md#inertia-and-drag)
//!
//! ```text
//! A·C·s⁴ + (A + C)·c·s³ + (H² + c² + A·H·ω_N + C·H·k)·s² + H·(D + c·(ω_N + k))·s + H²·k·ω_N = 0
//! ```
//!
//! Their solution is a damped swing about a settle point; this module gives its period,
//! damping, settle point and settling time. No MuJoCo here.

use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2, deg};
use crate::instruments::gyrocompass::theory::swing::FreeSwing;
use crate::motion::earth::level_vertical_rate_rad_s;
use nalgebra::Complex;
use serde::Serialize;
use std::f64::consts::PI;

/// A compass design: H, P and D (docs/gyrocompass.md#the-design).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub h_n_m_s: f64,
    /// Pendulous moment P = m·g·l (N·m per rad of tilt).
    pub pendulous_n_m: f64,
    /// Damping torque about the vertical per rad of tilt (N·m/rad).
    pub damping_n_m_rad: f64,
    /// The sphere's (with rotor) inertias about the East–West axis through the joint and about
    /// the vertical (kg·m²); 0 and 0 give the gyroscopic limit.
    pub tilt_inertia_kg_m2: f64,
    pub azimuth_inertia_kg_m2: f64,
    /// The liquid's viscous drag on the sphere turning in its case (N·m·s/rad): it damps the
    /// nutation, which the damping torque alone would make grow at ≈ D/(2H).
    pub viscous_n_m_s_rad: f64,
    /// The electric design (docs/gyrocompass.md#the-compensated-design): its torques follow
    /// the level sensor's apparent tilt through a first-order filter of this time constant (s);
    /// `None`: the pendulous sphere, whose torque follows the tilt itself.
    pub level_filter_s: Option<f64>,
}

impl Design {
    /// The design that has the undamped period `period_s` by the classic formula
    /// T = 2π·√(H/(P·Ω·cos φ)) at rest at `latitude_rad`, and the damping ratio `zeta` there:
    /// P = H·(2π/T)²/(Ω·cos φ), D = 2·ζ·ω₀·H with ω₀ of the full equations
    /// ([`Forms::omega0_rad_s`]); `(a, c)` the inertias, `viscous` the liquid's drag.
    pub fn tuned(
        h_n_m_s: f64,
        (a, c, viscous): (f64, f64, f64),
        latitude_rad: f64,
        period_s: f64,
        zeta: f64,
    ) -> Design {
        let w = 2.0 * PI / period_s;
        let pendulous = h_n_m_s * w * w / (EARTH_RATE_RAD_S * latitude_rad.cos());
        let undamped = Design {
            h_n_m_s,
            pendulous_n_m: pendulous,
            damping_n_m_rad: 0.0,
            tilt_inertia_kg_m2: a,
            azimuth_inertia_kg_m2: c,
            viscous_n_m_s_rad: viscous,
            level_filter_s: None,
        };
        let w0 = Forms::new(&undamped, &LevelRates::at_rest(latitude_rad)).omega0_rad_s;
        Design { damping_n_m_rad: 2.0 * zeta * w0 * h_n_m_s, ..undamped }
    }

    /// The electric design of the same P: the torques through the level filter `filter_s`,
    /// `(a, c)` the balanced sphere's inertias, and D such that the swing's damping ratio at
    /// rest at `latitude_rad` is `zeta` (the slow pair of the quintic below, D found by
    /// bisection: the filter's lag on the pendulous torque takes ≈ τ·ω₀/2 off ζ, so
    /// D = 2·ζ·ω₀·H would fall short, and ζ = 0 needs D ≈ τ·P·ω_N to be undamped). `None`
    /// when no D gives ζ: a filter long against the swing's period limits the damping a
    /// torque about the vertical can give (a larger D turns the swing into two real roots).
    pub fn electric(
        self,
        (a, c): (f64, f64),
        latitude_rad: f64,
        zeta: f64,
        filter_s: f64,
    ) -> Option<Design> {
        let with = |d: f64| Design {
            damping_n_m_rad: d,
            tilt_inertia_kg_m2: a,
            azimuth_inertia_kg_m2: c,
            level_filter_s: Some(filter_s),
            ..self
        };
        let rest = LevelRates::at_rest(latitude_rad);
        let zeta_of = |d: f64| Forms::new(&with(d), &rest).damping_ratio;
        let w0 = Forms::new(&with(0.0), &rest).omega0_rad_s;
        if zeta_of(0.0) >= zeta {
            return Some(with(0.0));
        }
        // ζ(D) rises to a largest value and falls again once the pair turns real (ζ = 1 is
        // not reached): scan up in factors of 1.25 for the first D past ζ, then bisect.
        let (mut lo, mut hi) = (0.0, 1e-3 * w0 * self.h_n_m_s);
        while zeta_of(hi) < zeta {
            if hi > 1e3 * w0 * self.h_n_m_s || zeta_of(hi) < zeta_of(lo) {
                return None;
            }
            lo = hi;
            hi *= 1.25;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if zeta_of(mid) < zeta { lo = mid } else { hi = mid }
        }
        Some(with(0.5 * (lo + hi)))
    }
}

/// The level frame's angular velocity in its own axes (rad/s) and the North specific force
/// (m/s²) where the compass is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelRates {
    pub east_rad_s: f64,
    pub north_rad_s: f64,
    pub up_rad_s: f64,
    pub north_specific_force_m_s2: f64,
    pub east_specific_force_m_s2: f64,
}

impl LevelRates {
    /// On the rotating Earth at `latitude_rad`, moving at (V_N, V_E) (m/s):
    /// ω_E = −V_N/R, ω_N = Ω·cos φ + V_E/R, ω_U = Ω·sin φ + V_E·tan φ/R
    /// (docs/gyrocompass.md#the-level-frame); `(f_n, f_e)`: the horizontal specific force.
    pub fn moving(
        latitude_rad: f64,
        (v_north_m_s, v_east_m_s): (f64, f64),
        (f_n, f_e): (f64, f64),
    ) -> LevelRates {
        LevelRates {
            east_rad_s: -v_north_m_s / EARTH_RADIUS_M,
            north_rad_s: EARTH_RATE_RAD_S * latitude_rad.cos() + v_east_m_s / EARTH_RADIUS_M,
            up_rad_s: level_vertical_rate_rad_s(true, latitude_rad, v_east_m_s),
            north_specific_force_m_s2: f_n,
            east_specific_force_m_s2: f_e,
        }
    }

    pub fn at_rest(latitude_rad: f64) -> LevelRates {
        LevelRates::moving(latitude_rad, (0.0, 0.0), (0.0, 0.0))
    }
}

/// The closed forms at one point (design, latitude, speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forms {
    /// Undamped angular frequency ω₀ = √(k·ω_N) (rad/s).
    pub omega0_rad_s: f64,
    /// The damped swing's angular frequency (rad/s).
    pub damped_rad_s: f64,
    /// Damping ratio ζ = −Re s/|s| of the slow pair (d/(2·ω₀) in the gyroscopic limit).
    pub damping_ratio: f64,
    /// Settle point: the spin axis' azimuth and tilt (rad).
    pub settle_azimuth_rad: f64,
    pub settle_tilt_rad: f64,
    /// Speed (steaming) error, the settle point's part from the level frame's horizontal
    /// rotation: atan(V_N/(R·Ω·cos φ + V_E)) (rad, indication minus true heading).
    pub speed_error_rad: f64,
    /// Damping (latitude) error −d·θ_s/ω_N (rad, indication minus true heading).
    pub damping_error_rad: f64,
    /// Apparent-vertical error (rad, indication minus true heading): the pendulum hangs along
    /// the specific force, whose horizontal part (Coriolis and transport accelerations of the
    /// moving ship) leans it from the plumb line, and the spin axis settles in the plane
    /// across the apparent vertical (docs/gyrocompass.md#the-apparent-vertical).
    pub vertical_error_rad: f64,
}

impl Forms {
    pub fn new(d: &Design, w: &LevelRates) -> Forms {
        let ph = d.pendulous_n_m / d.h_n_m_s;
        let k = ph + w.north_rad_s;
        let damping = d.damping_n_m_rad / d.h_n_m_s;
        let (f_n, f_e) =
            (w.north_specific_force_m_s2 / G_M_S2, w.east_specific_force_m_s2 / G_M_S2);
        let speed_azimuth = w.east_rad_s.atan2(w.north_rad_s);
        // The settle point. The tilt: the pendulum hangs along the specific force, whose part
        // along the spin axis' horizontal direction, f_∥ = f_N + f_E·α (small in α), tilts the
        // level it seeks — on a moving ship, the Coriolis force f_E times the speed error's α
        // (docs/gyrocompass.md#the-apparent-vertical). The tilt takes the azimuth, which takes
        // the tilt (the damping error): a fixed point from the speed error's azimuth, each
        // sweep gaining four digits (f_E/g ~ 1e-4).
        let (mut tilt, mut damping_azimuth, mut vertical_azimuth) = (0.0, 0.0, 0.0);
        for _ in 0..4 {
            let f_along = f_n + f_e * (speed_azimuth + damping_azimuth + vertical_azimuth);
            tilt = (w.up_rad_s - ph * f_along) / k;
            // Steady state: H·(ω × h) balances the torques. Along the apparent vertical
            // u = (f_E/g, f_N/g, 1) the pendulous torque has no part, so (ω × h)·u = −d·θ,
            // linear in α: α·(ω_N − f_N/g·ω_U) = ω_E − f_E/g·(ω_U − ω_N·θ) + d·θ. The speed
            // error's part is kept exact at any angle, tan α = ω_E/ω_N.
            (damping_azimuth, vertical_azimuth) = if d.level_filter_s.is_some() {
                // The electric design: its torques follow the apparent tilt θ + f_∥/g and the
                // pendulous one is horizontal, so the balance about the vertical has no
                // apparent-vertical part: α·ω_N = ω_E + d·(θ + f_∥/g).
                (damping * (tilt + f_along) / w.north_rad_s, 0.0)
            } else {
                let linear = (w.east_rad_s - f_e * (w.up_rad_s - w.north_rad_s * tilt)
                    + damping * tilt)
                    / (w.north_rad_s - f_n * w.up_rad_s);
                let damping_azimuth = damping * tilt / w.north_rad_s;
                (damping_azimuth, linear - w.east_rad_s / w.north_rad_s - damping_azimuth)
            };
        }
        let settle = speed_azimuth + damping_azimuth + vertical_azimuth;
        // The swing about it: the specific force across the spin axis, f_⊥ = f_E − f_N·α_s,
        // is the slope of f_∥ in α (the apparent level turns with the azimuth).
        let across = f_e - f_n * settle;
        let undamped = Design { damping_n_m_rad: 0.0, viscous_n_m_s_rad: 0.0, ..*d };
        let omega0 = slow_root(&undamped, w, (w.north_rad_s, across)).norm();
        let slow = slow_root(d, w, (w.north_rad_s, across));
        Forms {
            omega0_rad_s: omega0,
            damped_rad_s: slow.im.abs(),
            damping_ratio: -slow.re / slow.norm(),
            settle_azimuth_rad: settle,
            settle_tilt_rad: tilt,
            speed_error_rad: -speed_azimuth,
            damping_error_rad: -damping_azimuth,
            vertical_error_rad: -vertical_azimuth,
        }
    }

    /// The swing's forms (period, damping) with the tilt equation's restoring rate
    /// `restoring_rad_s` in place of ω_N (the rolling torque's slope adds to it), about the
    /// settle azimuth `settle_azimuth_rad`; the other fields as they are.
    pub fn with_restoring(
        self,
        d: &Design,
        w: &LevelRates,
        restoring_rad_s: f64,
        settle_azimuth_rad: f64,
    ) -> Forms {
        let undamped = Design { damping_n_m_rad: 0.0, viscous_n_m_s_rad: 0.0, ..*d };
        let (f_n, f_e) = (w.north_specific_force_m_s2, w.east_specific_force_m_s2);
        let linear = (restoring_rad_s, (f_e - f_n * settle_azimuth_rad) / G_M_S2);
        let slow = slow_root(d, w, linear);
        Forms {
            omega0_rad_s: slow_root(&undamped, w, linear).norm(),
            damped_rad_s: slow.im.abs(),
            damping_ratio: -slow.re / slow.norm(),
            settle_azimuth_rad,
            ..self
        }
    }

    /// Ratio of one swing's extreme to the one before it on the other side (half a damped
    /// period later): exp(−π·ζ/√(1 − ζ²)).
    pub fn swing_ratio(&self) -> f64 {
        (-PI * self.damping_ratio / (1.0 - self.damping_ratio.powi(2)).sqrt()).exp()
    }

    /// The free swing about the settle point from the offsets `(x0, y0)` (rad) of azimuth
    /// and tilt, with this point's slow pair (`theory::swing`).
    pub fn swing(&self, design: &Design, w: &LevelRates, offsets: (f64, f64)) -> FreeSwing {
        let k = design.pendulous_n_m / design.h_n_m_s + w.north_rad_s;
        let wd = self.damped_rad_s;
        let sigma = self.damping_ratio * wd / (1.0 - self.damping_ratio.powi(2)).sqrt();
        FreeSwing::new(sigma, wd, k, offsets)
    }

    /// Settling time: the last time the azimuth is more than `within_rad` off the settle
    /// point, after the release at azimuth `alpha0_rad` and tilt `theta0_rad` (s); `None`
    /// undamped, `Some(0)` when never off. With x = α − α_s, x(0) = x₀ and
    /// ẋ(0) = −k·(θ₀ − θ_s) = ẋ₀, the slow pair s = −σ ± i·ω_d gives
    /// x = e^(−σt)·(x₀·cos ω_d t + (ẋ₀ + σ·x₀)/ω_d · sin ω_d t) ([`FreeSwing`]); its envelope
    /// A·e^(−σt), A = √(x₀² + ((ẋ₀ + σ·x₀)/ω_d)²), falls to ε at ln(A/ε)/σ, and x is scanned
    /// back from there (steps of a 4000th of a period) for its last exceedance.
    pub fn settling_time_s(
        &self,
        design: &Design,
        w: &LevelRates,
        (alpha0_rad, theta0_rad): (f64, f64),
        within_rad: f64,
    ) -> Option<f64> {
        let offsets = (alpha0_rad - self.settle_azimuth_rad, theta0_rad - self.settle_tilt_rad);
        let swing = self.swing(design, w, offsets);
        let sigma = swing.decay_per_s;
        if sigma <= 0.0 {
            return None;
        }
        let a = swing.amplitude_rad();
        if a <= within_rad {
            return Some(0.0);
        }
        let (end, step) = ((a / within_rad).ln() / sigma, 2.0 * PI / swing.freq_rad_s / 4000.0);
        let n = (end / step).ceil() as u64;
        let last = (0..=n).rev().map(|i| i as f64 * step).find(|&t| swing.at(t).abs() > within_rad);
        Some(last.unwrap_or(0.0))
    }

    /// Indication minus true heading at the settle point (deg): speed, damping and
    /// apparent-vertical errors.
    pub fn heading_error_deg(&self) -> f64 {
        deg(self.speed_error_rad + self.damping_error_rad + self.vertical_error_rad)
    }
}

/// The slow pair's root (positive imaginary part) of
///
/// ```text
/// A·C·s⁴ + (A + C)·c·s³ + (H² + c² + A·H·r + C·H·k)·s² + H·(D + c·(r + k))·s
///   + H²·k·r + P·ε·(D − P·ε) = 0
/// ```
///
/// (docs/gyrocompass.md#inertia-and-drag): the companion matrix's
/// eigenvalue of least modulus; the quadratic of the gyroscopic limit when A·C = 0. `r` is the
/// tilt equation's restoring rate, H·(θ̇ − r·α): ω_N on a still deck, to which the rolling
/// torque's slope about the settle point adds (docs/gyrocompass.md#the-intercardinal-rolling-error);
/// ω_N stays in the azimuth equation's H·ω_N·θ. `across` = ε, the specific force across the
/// spin axis over g at the settle point (f_⊥/g): the pendulum's apparent level turns with the
/// azimuth by it (a torque −P·ε·x about the horizontal axis, x the azimuth's offset), and its
/// lean gives the pendulous torque a part +P·ε·θ about the vertical
/// (docs/gyrocompass.md#the-apparent-vertical).
fn slow_root(d: &Design, w: &LevelRates, (r, across): (f64, f64)) -> Complex<f64> {
    if let Some(tau) = d.level_filter_s {
        return slow_root_filtered(d, w, tau, (r, across));
    }
    let h = d.h_n_m_s;
    let k = d.pendulous_n_m / h + w.north_rad_s;
    let (a, c, v) = (d.tilt_inertia_kg_m2, d.azimuth_inertia_kg_m2, d.viscous_n_m_s_rad);
    let a3 = (a + c) * v;
    let a2 = h * h + v * v + a * h * r + c * h * k;
    let a1 = h * (d.damping_n_m_rad + v * (r + k));
    let p_eps = d.pendulous_n_m * across;
    let a0 = h * h * k * r + p_eps * (d.damping_n_m_rad - p_eps);
    let roots: Vec<Complex<f64>> = if a * c == 0.0 {
        let disc = Complex::new(a1 * a1 - 4.0 * a2 * a0, 0.0).sqrt();
        vec![(-a1 + disc) / (2.0 * a2), (-a1 - disc) / (2.0 * a2)]
    } else {
        let n = a * c;
        #[rustfmt::skip]
        let companion = nalgebra::Matrix4::new(
            -a3 / n, -a2 / n, -a1 / n, -a0 / n,
            1.0, 0.0, 0.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
        );
        companion.complex_eigenvalues().iter().copied().collect()
    };
    let slow = roots.iter().copied().min_by(|x, y| x.norm().total_cmp(&y.norm())).expect("roots");
    Complex::new(slow.re, slow.im.abs())
}

/// The electric design's fastest growth (1/s): the largest real part of the quintic's roots
/// (the swing and the nutation; > 0: unstable). `None` for the pendulous design.
pub fn electric_growth_per_s(d: &Design, w: &LevelRates) -> Option<f64> {
    let tau = d.level_filter_s?;
    Some(
        filtered_roots(d, w, tau, (w.north_rad_s, 0.0))
            .iter()
            .map(|r| r.re)
            .fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The electric design's swing: with F = 1/(1 + τ·s) on the torques' tilt, the quartic becomes
/// the quintic (docs/gyrocompass.md#the-compensated-design)
///
/// ```text
/// (1 + τ·s)·[H²·s² + (A·s² + c·s + H·ω_N)·(C·s² + c·s + H·r)] + H·D·s + P·(C·s² + c·s + H·r)
///   + ε·(P·H·s − D·(A·s² + c·s + H·ω_N)) = 0
/// ```
///
/// (r the tilt equation's restoring rate, ω_N on a still deck; ε the specific force across
/// the spin axis over g, by which the level sensor's apparent tilt θ + ε·x turns with the
/// azimuth's offset x), whose slow pair is the complex pair of least modulus (the filter's own
/// root is real): the roots of that quintic.
fn filtered_roots(
    d: &Design,
    w: &LevelRates,
    tau: f64,
    (r, across): (f64, f64),
) -> Vec<Complex<f64>> {
    let h = d.h_n_m_s;
    let (a, c, v, wn) =
        (d.tilt_inertia_kg_m2, d.azimuth_inertia_kg_m2, d.viscous_n_m_s_rad, w.north_rad_s);
    let q = [
        a * c,
        (a + c) * v,
        h * h + v * v + h * (a * r + c * wn),
        v * h * (r + wn),
        h * h * wn * r,
    ];
    let (p, dd) = (d.pendulous_n_m, d.damping_n_m_rad);
    // Highest power first: s⁵ … s⁰.
    let mut poly = vec![
        tau * q[0],
        q[0] + tau * q[1],
        q[1] + tau * q[2],
        q[2] + tau * q[3] + p * c - across * dd * a,
    ];
    poly.push(q[3] + tau * q[4] + h * dd + p * v + across * (p * h - dd * v));
    poly.push(q[4] + p * h * r - across * dd * h * wn);
    while poly.first().is_some_and(|x| *x == 0.0) {
        poly.remove(0);
    }
    let n = poly.len() - 1;
    if n <= 2 {
        let (a2, a1, a0) =
            if n == 2 { (poly[0], poly[1], poly[2]) } else { (0.0, poly[0], poly[1]) };
        let disc = Complex::new(a1 * a1 - 4.0 * a2 * a0, 0.0).sqrt();
        vec![(-a1 + disc) / (2.0 * a2), (-a1 - disc) / (2.0 * a2)]
    } else {
        let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            m[(0, j)] = -poly[j + 1] / poly[0];
        }
        for i in 1..n {
            m[(i, i - 1)] = 1.0;
        }
        m.complex_eigenvalues().iter().copied().collect()
    }
}

fn slow_root_filtered(
    d: &Design,
    w: &LevelRates,
    tau: f64,
    (r, across): (f64, f64),
) -> Complex<f64> {
    let roots = filtered_roots(d, w, tau, (r, across));
    let by_norm = |x: &Complex<f64>, y: &Complex<f64>| x.norm().total_cmp(&y.norm());
    let complex = roots.iter().copied().filter(|r| r.im.abs() > 1e-9 * r.norm()).min_by(by_norm);
    let slow = complex.or_else(|| roots.iter().copied().min_by(by_norm)).expect("roots");
    Complex::new(slow.re, slow.im.abs())
}

/// The closed forms at the run's resolved inputs (docs/gyrocompass.md#closed-forms).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CompassAnalytic {
    /// Speed, damping, apparent-vertical and rolling errors (deg, indication minus true
    /// heading).
    pub heading_error_deg: f64,
    /// The intercardinal rolling error (deg; `theory::rolling`): null for a recorded
    /// motion (its components are not resolved into harmonics).
    pub rolling_error_deg: Option<f64>,
    /// atan(V_N/(R·Ω·cos φ + V_E)) (deg).
    pub speed_error_deg: f64,
    /// −d·θ_s/ω_N (deg).
    pub damping_error_deg: f64,
    /// The apparent vertical's lean from the plumb line (Coriolis and transport
    /// accelerations) carried into the settle point (deg).
    pub vertical_error_deg: f64,
    /// Damped period 2π/(ω₀·√(1 − ζ²)) and undamped 2π/ω₀ (s).
    pub period_s: f64,
    pub undamped_period_s: f64,
    pub damping_ratio: f64,
    pub swing_ratio: f64,
    /// The envelope's time to `settle_within_deg` from the initial state (s); null undamped
    /// and for the electric design (its filter adds a third mode the envelope leaves out).
    pub settling_time_s: Option<f64>,
    /// The settle point's tilt (deg).
    pub settle_tilt_deg: f64,
    /// After the run's manoeuvre (`theory::ballistic`); null without one.
    pub manoeuvre: Option<crate::instruments::gyrocompass::theory::manoeuvre::ManoeuvreForms>,
    /// The twin-gyro design's linkage (`theory::twin`); absent for one rotor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linkage: Option<crate::instruments::gyrocompass::theory::twin::LinkageForms>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The electric design's quintic against the eigenvalues of its state-space form
    /// (α, α̇, θ, θ̇, θ_f): A·θ̈ = −P·θ_f − H·α̇ − H·ω_N·θ − c·θ̇,
    /// C·α̈ = H·θ̇ − H·ω_N·α − c·α̇ + D·θ_f, τ·θ̇_f = θ − θ_f.
    #[test]
    fn the_filtered_quintic_is_the_state_space_model() {
        let d = Design {
            h_n_m_s: 5.0,
            pendulous_n_m: 10.6,
            damping_n_m_rad: 0.04,
            tilt_inertia_kg_m2: 0.098,
            azimuth_inertia_kg_m2: 0.098,
            viscous_n_m_s_rad: 0.002,
            level_filter_s: Some(20.0),
        };
        let w = LevelRates::at_rest(1.0);
        let slow = slow_root(&d, &w, (w.north_rad_s, 0.0));
        let (h, p, dd, a, c, v, tau, wn) =
            (5.0, 10.6, 0.04, 0.098, 0.098, 0.002, 20.0, w.north_rad_s);
        #[rustfmt::skip]
        let m = nalgebra::DMatrix::from_row_slice(5, 5, &[
            0.0, 1.0, 0.0, 0.0, 0.0,
            -h * wn / c, -v / c, 0.0, h / c, dd / c,
            0.0, 0.0, 0.0, 1.0, 0.0,
            0.0, -h / a, -h * wn / a, -v / a, -p / a,
            0.0, 0.0, 1.0 / tau, 0.0, -1.0 / tau,
        ]);
        let eig = m.complex_eigenvalues();
        let best = eig.iter().map(|e| (e - slow).norm()).fold(f64::INFINITY, f64::min);
        assert!(best < 1e-9 * slow.norm(), "{slow} not among {eig}");
    }
}
