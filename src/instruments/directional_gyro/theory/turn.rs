//! The correction loop in a steady turn, in closed form (docs/physics.md#turns).
//!
//! A vehicle at speed V turning at ψ̇ = r (clockwise) with H near North sees, in the linear
//! loop of [`crate::instruments::directional_gyro::theory::analytic`], three inputs at the turn's frequency, written as
//! `x(t) = Im(x̂·e^{iψ})` with ψ = ψ₀ + r·t (so d/dt is p = i·r):
//!
//! - the apparent vertical: the centripetal acceleration's North part −V·r·sin ψ, so
//!   `û = −V·r/g` in `s = G·(β + u)`;
//! - the level frame's turn: H fixed in space rises at V_N/R = (V/R)·cos ψ, `d̂ = i·V/R`;
//! - the bank: the deck normal, about which the correction torque acts, leans East by
//!   φ_b·cos ψ, so `α̇ = (M/H)·φ_b·cos ψ`, `φ̂' = i·φ_b` (φ_b = 0 in a flat turn).
//!
//! With `C(p) = ε + κ/p` and the sensor's `G(p)`:
//!
//! `β̂ = (−C G û + d̂)/(p + C G)`,  `(C s)^ = C G (p û + d̂)/(p + C G)`,
//! `ω = −½·Re[(C s)^·φ̂'*] − (V/2R)·Re β̂`,
//!
//! the last term the tilt's coupling with the level frame's turn about North (along H) at
//! V_E/R = (V/R)·sin ψ, which swings a tilted H in azimuth at −ω_N·β.
//!
//! Positional correction, ideal sensor, d̂ neglected: `ω = ε²·r·φ_c·φ_b / (2(ε² + r²))` with
//! φ_c = V·r/g — the gyro drifts with the turn. The gimbal (Cardan) error of the banked deck
//! with H tilted by β is `(φ_b²/4)·sin 2γ + β·φ_b·cos γ` (γ = α − ψ, the observer's sign), whose
//! mean over a turn is `½·φ_b·Im β̂` and whose amplitude at 2ψ is
//! `|−φ_b²/4 + ½·φ_b·Re β̂ + i·½·φ_b·Im β̂|`. Leading order in φ_b, φ_c and β. The outer
//! bearing's viscous drag c_o·r, as the deck turns under the gimbal, adds the constant tilt
//! rate b = −(c_o/H)·r: a mean tilt b/ε with positional correction (an integrator takes
//! ≈ ε/κ to hold it instead).

use crate::base::units::{EARTH_RADIUS_M, G_M_S2, rad};
use crate::config::resolve::{BankMode, Correction, Vehicle};
use crate::instruments::directional_gyro::theory::analytic::LoopModel;
use nalgebra::Complex;

/// A steady turn: constant speed and turn rate, the deck banked by a constant angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTurn {
    /// r = ψ̇, clockwise positive (rad/s).
    pub rate_rad_s: f64,
    pub speed_m_s: f64,
    /// φ_b, the deck's roll from the turn (rad): atan(V·r/g) when coordinated, 0 when flat.
    pub bank_rad: f64,
    /// c_o/H, the outer bearing's viscous damping over H (1/s): the deck turning under the
    /// outer gimbal at r drags it with the torque −c_o·r about the deck normal, a constant
    /// tilt rate b = −(c_o/H)·r.
    pub outer_damping_per_s: f64,
    /// Time since the turn began (s), at which the drag's response is taken.
    pub elapsed_s: f64,
    /// The Earth's rate about North, Ω_E·cos(lat) (rad/s; 0 when it does not turn): with the
    /// drag's mean tilt it swings H in azimuth at −Ω_E·cos(lat)·β̄.
    pub earth_north_rate_rad_s: f64,
    /// The loop's null (rad): a corrected loop with a sensor bias b holds β at b; 0 in the
    /// paper's model.
    pub null_tilt_rad: f64,
}

/// What the linear loop does in a [`SteadyTurn`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnResponse {
    /// ω, the constant part of α̇ (rad/s, clockwise positive).
    pub drift_rad_s: f64,
    /// |β̂|, amplitude of the tilt of H at the turn's frequency (rad).
    pub tilt_amplitude_rad: f64,
    /// The slowly varying tilt the outer bearing's drag leaves after `elapsed_s`: the loop's
    /// response to the constant tilt rate b from a level start — b/ε once settled with
    /// positional correction; with an integrator it decays over ≈ ε/κ (18 h for Schuler
    /// tuning), so over a turn it is still ≈ b/ε.
    pub tilt_mean_rad: f64,
    /// Mean and amplitude (at twice the turn's frequency) of the gimbal error (rad).
    pub gimbal_error_mean_rad: f64,
    pub gimbal_error_amplitude_rad: f64,
    /// |(C s)^|, amplitude of the correction rate at the turn's frequency (rad/s): the torque
    /// the loop asks for in the turn is H times it.
    pub correction_rate_amplitude_rad_s: f64,
}

impl SteadyTurn {
    /// φ_c = V·r/g: the apparent vertical's lean towards the turn's centre, small-angle (rad).
    pub fn deflection_rad(&self) -> f64 {
        self.speed_m_s * self.rate_rad_s / G_M_S2
    }
}

/// The loop's response to a steady turn (module docs); `None` for r = 0.
pub fn steady_turn(m: &LoopModel, turn: &SteadyTurn) -> Option<TurnResponse> {
    if turn.rate_rad_s == 0.0 {
        return None;
    }
    let p = Complex::new(0.0, turn.rate_rad_s);
    let u = Complex::new(-turn.deflection_rad(), 0.0);
    let d = Complex::new(0.0, turn.speed_m_s / EARTH_RADIUS_M);
    let lean = Complex::new(0.0, turn.bank_rad);
    let cg = m.c(p) * m.g(p);
    let beta = (-cg * u + d) / (p + cg);
    let cs = cg * (p * u + d) / (p + cg);
    let b = -turn.outer_damping_per_s * turn.rate_rad_s;
    let tilt_mean_rad = turn.null_tilt_rad
        + crate::instruments::directional_gyro::theory::analytic::constant_rate_response(
            m,
            b,
            0.0,
            turn.elapsed_s,
        )
        .0;
    let (gimbal_error_mean_rad, gimbal_error_amplitude_rad) =
        turn_gimbal_error_rad(turn.bank_rad, beta, tilt_mean_rad);
    // The level frame turns about North (along H) at V_E/R = (V/R)·sin ψ, and about North
    // at Ω_E·cos(lat) with the Earth: a tilted H swings in azimuth at −ω_N·β, whose mean over a
    // turn is −(V/2R)·Re β̂ − Ω_E·cos(lat)·β̄ (docs/physics.md#earth-rate, #turns).
    let coupling = -0.5 * turn.speed_m_s / EARTH_RADIUS_M * beta.re
        - turn.earth_north_rate_rad_s * tilt_mean_rad;
    Some(TurnResponse {
        drift_rad_s: -0.5 * (cs * lean.conj()).re + coupling,
        tilt_amplitude_rad: beta.norm(),
        tilt_mean_rad,
        gimbal_error_mean_rad,
        gimbal_error_amplitude_rad,
        correction_rate_amplitude_rad_s: cs.norm(),
    })
}

/// Mean and half peak-to-peak of the gimbal error over one turn (rad): the exact indication
/// of the banked deck ([`crate::instruments::directional_gyro::theory::analytic::gimbal_heading_error_rad`]) with H North at
/// the elevation β(ψ) = β₀ + Im(β̂·e^{iψ}) the loop holds, in the observer's sign (the outer
/// gimbal's indication minus the level instrument's).
/// Leading order this is `(φ_b²/4)·sin 2γ + β·φ_b·cos γ`, γ = −ψ, mean `½·φ_b·Im β̂`.
pub fn turn_gimbal_error_rad(
    bank_rad: f64,
    beta_hat: Complex<f64>,
    beta_mean_rad: f64,
) -> (f64, f64) {
    crate::instruments::directional_gyro::theory::analytic::over_one_period(|psi| {
        let beta = beta_mean_rad + (beta_hat * Complex::new(0.0, psi).exp()).im;
        crate::instruments::directional_gyro::theory::analytic::gimbal_heading_error_rad(
            psi, bank_rad, 0.0, beta,
        )
    })
}

/// The level frame's turn about the vertical that a turning vehicle's instrument shows as drift
/// (rad/s): the Earth's Ω_E·sin(lat) (the transport V_E·tan(lat)/R averages out over whole
/// turns), less what the latitude compensation removes — it is set from the start values
/// ([`crate::instruments::directional_gyro::theory::analytic::course_level_rate_rad_s`] at the start heading `heading_deg`).
pub fn turn_vertical_rate_seen_rad_s(v: &Vehicle, heading_deg: f64, c: &Correction) -> f64 {
    let earth = crate::instruments::directional_gyro::theory::analytic::earth_rate_drift_rad_s(
        v.earth_rotation,
        rad(v.latitude_deg),
    );
    let removed = if c.latitude_compensation {
        crate::instruments::directional_gyro::theory::analytic::course_level_rate_rad_s(
            v,
            heading_deg,
        )
    } else {
        0.0
    };
    earth - removed
}

/// The turn of a scenario that the rig analyses: the longest segment of `vehicle.profile`
/// with a non-zero turn rate, and the steady part of it to fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnPlan {
    /// Index in `vehicle.profile`.
    pub segment: usize,
    /// The segment's start and end (the next segment's start or the run's end) (s).
    pub span_s: (f64, f64),
    /// The steady turn at the middle of the window.
    pub turn: SteadyTurn,
    /// Whole turns at the end of the segment, after the ramp and, with positional feedback,
    /// five loop time constants 5/ε; `None` when less than one whole turn is left.
    pub window_s: Option<(f64, f64)>,
}

/// Loop time constants skipped after a turn's ramp before its response counts as steady:
/// e^{−5} leaves 0.7% of the entry transient.
pub const TURN_SETTLE_TIME_CONSTANTS: f64 = 5.0;

impl TurnPlan {
    /// The plan of a vehicle's profile over a run of `duration_s`, with the loop `correction`
    /// (its ε sets the settling), on an instrument whose outer bearing damps with c_o/H =
    /// `outer_damping_per_s` (1/s).
    pub fn new(
        v: &Vehicle,
        correction: &Correction,
        duration_s: f64,
        outer_damping_per_s: f64,
    ) -> Option<TurnPlan> {
        let end_of = |i: usize| v.profile.get(i + 1).map_or(duration_s, |n| n.t_s).min(duration_s);
        let segment = (0..v.profile.len())
            .filter(|&i| v.profile[i].turn_rate_deg_s != 0.0 && v.profile[i].t_s < duration_s)
            .max_by(|&a, &b| {
                (end_of(a) - v.profile[a].t_s).total_cmp(&(end_of(b) - v.profile[b].t_s))
            })?;
        let (t0, t1) = (v.profile[segment].t_s, end_of(segment));
        let rate = rad(v.profile[segment].turn_rate_deg_s);
        let (eps, _) = correction.specific_gains();
        let settle = if eps > 0.0 { TURN_SETTLE_TIME_CONSTANTS / eps } else { 0.0 };
        let period = 2.0 * std::f64::consts::PI / rate.abs();
        let start = t0 + v.turn_ramp_s + settle;
        let whole = ((t1 - start) / period).floor();
        let window_s = (whole >= 1.0).then_some((t1 - whole * period, t1));
        let mid = window_s.map_or(0.5 * (t0 + t1), |(a, b)| 0.5 * (a + b));
        let (_, speed, _) = v.speed_profile().eval(mid);
        let bank_rad = match v.bank {
            BankMode::Coordinated => (speed * rate / G_M_S2).atan(),
            BankMode::None => 0.0,
        };
        // The drag starts with the turn; half the ramp counts.
        let elapsed_s = mid - t0 - 0.5 * v.turn_ramp_s;
        let earth_north_rate_rad_s = if v.earth_rotation {
            crate::base::units::EARTH_RATE_RAD_S * rad(v.latitude_deg).cos()
        } else {
            0.0
        };
        let turn = SteadyTurn {
            rate_rad_s: rate,
            speed_m_s: speed,
            bank_rad,
            outer_damping_per_s,
            elapsed_s,
            earth_north_rate_rad_s,
            null_tilt_rad: 0.0,
        };
        Some(TurnPlan { segment, span_s: (t0, t1), turn, window_s })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn positional(eps: f64) -> LoopModel {
        LoopModel { eps_per_s: eps, kappa_per_s2: 0.0, sensor: None, delay_s: 0.0 }
    }

    /// The general complex form against its reduction by hand for positional correction and an
    /// ideal sensor: ω = [ε²rφ_cφ_b − ε²(V/R)φ_b − (V/R)(ε²φ_c + rV/R)]/(2(ε² + r²)) — the
    /// rectified lean, the level frame's turn acting through the bank, and the tilt's coupling
    /// with the frame's turn about North (to rounding, 1e-9); the drift follows the turn.
    #[test]
    fn positional_drift_follows_the_turn() {
        for &(eps, r, v) in &[(0.1, 0.0175, 10.0), (0.02, -0.03, 6.0), (0.5, 0.05, 3.0)] {
            let t = SteadyTurn {
                rate_rad_s: r,
                speed_m_s: v,
                bank_rad: (v * r / G_M_S2).atan(),
                outer_damping_per_s: 0.0,
                elapsed_s: 1e3,
                earth_north_rate_rad_s: 0.0,
                null_tilt_rad: 0.0,
            };
            let w = steady_turn(&positional(eps), &t).unwrap().drift_rad_s;
            let (fc, fb, vr, e2) = (t.deflection_rad(), t.bank_rad, v / EARTH_RADIUS_M, eps * eps);
            let hand =
                (e2 * r * fc * fb - e2 * vr * fb - vr * (e2 * fc + r * vr)) / (2.0 * (e2 + r * r));
            assert!(w * r > 0.0, "drift {w} with the turn {r}");
            assert!((w - hand).abs() < 1e-9 * hand.abs(), "ε {eps}, r {r}: {w} vs {hand}");
        }
        // A flat turn keeps only the tilt's coupling with the frame's turn, −(V/2R)·Re β̂.
        let flat = SteadyTurn {
            bank_rad: 0.0,
            rate_rad_s: 0.02,
            speed_m_s: 10.0,
            outer_damping_per_s: 0.0,
            elapsed_s: 1e3,
            earth_north_rate_rad_s: 0.0,
            null_tilt_rad: 0.0,
        };
        let r = steady_turn(&positional(0.1), &flat).unwrap();
        let beta_re =
            (0.01 * flat.deflection_rad() + 0.02 * 10.0 / EARTH_RADIUS_M) / (0.01 + 0.0004);
        assert!(
            (r.drift_rad_s + 5.0 / EARTH_RADIUS_M * beta_re).abs() < 1e-9 * r.drift_rad_s.abs(),
            "{}",
            r.drift_rad_s
        );
    }

    /// The exact gimbal error over a turn against its leading order: mean ½·φ_b·Im β̂ and
    /// amplitude |−φ_b²/4 + ½·φ_b·β̂| for a small bank (the neglected terms are O(φ_b⁴) and
    /// O(φ_b²β²), 1e-3 of these at 1°: bound 1%).
    #[test]
    fn gimbal_error_of_a_turn_is_its_leading_order() {
        let fb = 1f64.to_radians();
        for beta in [
            Complex::new(0.0, 0.0),
            Complex::new(0.8 * fb, -0.3 * fb),
            Complex::new(-0.2 * fb, 0.9 * fb),
        ] {
            let (mean, amp) = turn_gimbal_error_rad(fb, beta, 0.0);
            let (m0, a0) = (
                0.5 * fb * beta.im,
                Complex::new(-0.25 * fb * fb + 0.5 * fb * beta.re, 0.5 * fb * beta.im).norm(),
            );
            assert!(
                (mean - m0).abs() <= 1e-2 * a0.max(m0.abs()),
                "β̂ {beta}: mean {mean:e} vs {m0:e}"
            );
            assert!((amp - a0).abs() <= 1e-2 * a0, "β̂ {beta}: amplitude {amp:e} vs {a0:e}");
        }
    }

    /// Schuler tuning: the turn's apparent vertical and the level frame's turn cancel, β̂ = 0
    /// (to rounding of the 1e-5 products), and the drift is the bank acting on the torque that
    /// holds H in the turning level frame, −φ_b·V/(2R).
    #[test]
    fn schuler_loop_is_not_tilted_by_a_turn() {
        let m = LoopModel {
            eps_per_s: 0.0,
            kappa_per_s2: G_M_S2 / EARTH_RADIUS_M,
            sensor: None,
            delay_s: 0.0,
        };
        let t = SteadyTurn {
            rate_rad_s: 0.03,
            speed_m_s: 50.0,
            bank_rad: 0.15,
            outer_damping_per_s: 4e-3,
            elapsed_s: 1e3,
            earth_north_rate_rad_s: 0.0,
            null_tilt_rad: 0.0,
        };
        let r = steady_turn(&m, &t).unwrap();
        assert!(r.tilt_amplitude_rad < 1e-15, "{}", r.tilt_amplitude_rad);
        let want = -0.15 * 50.0 / (2.0 * EARTH_RADIUS_M);
        assert!((r.drift_rad_s - want).abs() < 1e-12 * want.abs(), "{} vs {want}", r.drift_rad_s);
    }
}
