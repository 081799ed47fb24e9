//! The acceleration error: the false nose-up a straight acceleration leaves on the gyro
//! (docs/vertical-gyro.md#the-acceleration-error).
//!
//! Accelerating along the track at a, the apparent vertical leans forward by φ_a = atan(a/g)
//! (exactly, in the pitch gimbal's plane, which the erection sensor reads), and the gyro
//! erects towards it. In the heading frame, with the speed V(t) = V₀ + a·t from the
//! acceleration's start, the drift is D(t) = −Ω·cos λ·e^{iψ} − i·V(t)/R and the apparent
//! lean X(t) = i·φ_a − (V(t)/g)·(2Ω·sin λ + V·sin ψ·tan λ/R) (the Coriolis part linearised in
//! V about the mid-speed):
//!
//! - proportional: `Ẇ = −Y/τ − i·ω_U·W + D`, the reading `Ẏ = (W − X − Y)/T`, linear with
//!   forcing linear in t ([`crate::instruments::vertical_gyro::theory::lin2`]); without the
//!   lag and ω_U, W(T) = W₀·e^{−T/τ} + (X₀ + τD₀)(1 − e^{−T/τ}) + (X₁ + τD₁)(T − τ(1 − e^{−T/τ}));
//! - constant-rate: the pitch lean rises at ε − V(t)/R − Ω·cos λ·sin ψ until it reaches the
//!   dead band's edge φ_a − δ (then held there);
//! - erection cut out (specific force off 1 g by more than the threshold, √(1 + (a/g)²) − 1):
//!   the free drift, W₀ + D₀·T + D₁·T²/2 (turned by ω_U).

use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::instruments::vertical_gyro::erection::{Erection, Gates};
use crate::instruments::vertical_gyro::theory::lin2::{self, Forcing};
use crate::instruments::vertical_gyro::theory::straight::{
    self, Acting, Leg, LegState, straight_apparent, straight_drift,
};
use nalgebra::Complex;

/// A straight acceleration: at `heading_rad`, speed `speed0_m_s` until `start_s`, then
/// `accel_m_s2` until `end_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Acceleration {
    pub heading_rad: f64,
    pub speed0_m_s: f64,
    pub accel_m_s2: f64,
    pub start_s: f64,
    pub end_s: f64,
    pub lat_rad: f64,
    pub earth_rate_rad_s: f64,
}

/// Indicated minus true pitch and roll at the acceleration's end (rad); the roll is `None`
/// for the constant-rate law (only its pitch is derived).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationError {
    pub pitch_error_rad: f64,
    pub roll_error_rad: Option<f64>,
    /// φ_a = atan(a/g), the apparent vertical's forward lean (rad).
    pub apparent_lean_rad: f64,
}

/// The error at the end of the acceleration for the gyro started with the lean `w0` (heading
/// frame, rad) at t = 0.
pub fn acceleration_error(
    acc: &Acceleration,
    e: &Erection,
    w0: Complex<f64>,
) -> Result<AccelerationError, String> {
    let (psi, lat, w) = (acc.heading_rad, acc.lat_rad, acc.earth_rate_rad_s);
    let v0 = acc.speed0_m_s;
    if e.fast_erect_s > acc.start_s {
        return Err("fast erection lasts into the acceleration".into());
    }
    let before = Leg::straight(v0, psi, lat, w);
    let s0 = LegState::settled(w0 - before.apparent);
    let s_a = straight::leg(e, s0, &before, (0.0, acc.start_s))?;
    let (w_a, reading_a) = (s_a.v + before.apparent, s_a.reading);
    let w_u = before.vertical_rate_rad_s;
    let a = acc.accel_m_s2;
    let t = acc.end_s - acc.start_s;
    let phi_a = (a / G_M_S2).atan();
    let d0 = straight_drift(v0, psi, lat, w);
    let d1 = Complex::new(0.0, -a / EARTH_RADIUS_M);
    // Coriolis part of X, linear in V: its value per m/s at the mid-speed.
    let v_mid = v0 + 0.5 * a * t;
    let xs_per_v = if v_mid != 0.0 {
        straight_apparent(v_mid, psi, lat, w) / v_mid
    } else {
        Complex::new(0.0, 0.0)
    };
    let x0 = Complex::new(0.0, phi_a) + xs_per_v * v0;
    let x1 = xs_per_v * a;
    let on = e.is_on(&Gates {
        turn_rate_rad_s: 0.0,
        specific_force_g: (1.0 + (a / G_M_S2).powi(2)).sqrt(),
    });
    // The proportional law (g = 1/τ) with the lag: Z = (W, Y),
    // Ż = [[−i·ω_U, −g], [1/T, −1/T]]·Z + (D₀ + D₁·t, −(X₀ + X₁·t)/T); with the erection off
    // (g = 0) the lean does not depend on the reading.
    let linear = |g: f64, lag: f64| {
        if lag > 0.0 && g > 0.0 {
            let c = |x: f64, y: f64| Complex::new(x, y);
            let m = [[c(0.0, -w_u), c(-g, 0.0)], [c(1.0 / lag, 0.0), c(-1.0 / lag, 0.0)]];
            let f = Forcing { a: [d0, -x0 / lag], b: [d1, -x1 / lag], mu: c(0.0, 0.0) };
            return lin2::solve(&m, [w_a, reading_a], &[f], t)[0];
        }
        // Without the lag, the scalar Ẇ = −a·W + (g·X₀ + D₀) + (g·X₁ + D₁)·t, a = g + i·ω_U.
        let a = Complex::new(g, w_u);
        let (f0, f1) = (x0 * g + d0, x1 * g + d1);
        if a.norm() == 0.0 {
            return w_a + f0 * t + f1 * (0.5 * t * t);
        }
        let q = f1 / a;
        let p = (f0 - q) / a;
        p + q * t + (w_a - p) * (-a * t).exp()
    };
    let w_end = match Acting::of(e, acc.start_s, on) {
        Acting::Off { level_s } => linear(0.0, level_s),
        Acting::Linear { time_constant_s: tau, level_s } => linear(1.0 / tau, level_s),
        Acting::Relay { rate_rad_s: eps, dead_band_rad: delta, .. } => {
            // The pitch lean y: ẏ = ε·sign(φ_a − y) + Im D(t) until |φ_a − y| = δ.
            let s = (phi_a - w_a.im).signum();
            let rise = |tt: f64| s * eps * tt + d0.im * tt + 0.5 * d1.im * tt * tt;
            let edge = phi_a - s * delta;
            let y = w_a.im + rise(t);
            let y = if s * (y - edge) > 0.0 { edge } else { y };
            return Ok(AccelerationError {
                pitch_error_rad: y,
                roll_error_rad: None,
                apparent_lean_rad: phi_a,
            });
        }
    };
    Ok(AccelerationError {
        pitch_error_rad: w_end.im,
        roll_error_rad: Some(-w_end.re),
        apparent_lean_rad: phi_a,
    })
}
