//! The vehicle's profile along its track as functions of time: the speed (piecewise-constant
//! accelerations), the turn rate (piecewise constant, changed over a smooth ramp) and the
//! coordinated bank the two imply. Pure kinematics, in closed form
//! (docs/physics.md#turns); the scenario checks them and the deck motion is built on them.

use crate::base::units::G_M_S2;

/// Speed along the track: initial speed plus piecewise-constant accelerations.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpeedProfile {
    pub initial_speed_m_s: f64,
    /// (start time, acceleration) sorted by time; each lasts until the next.
    pub segments: Vec<(f64, f64)>,
}

impl SpeedProfile {
    /// (distance, speed, acceleration) along the track at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (mut s, mut v, mut a, mut t_prev) = (0.0, self.initial_speed_m_s, 0.0, 0.0);
        for &(ts, acc) in &self.segments {
            if ts > t {
                break;
            }
            let dt = ts - t_prev;
            s += v * dt + 0.5 * a * dt * dt;
            v += a * dt;
            a = acc;
            t_prev = ts;
        }
        let dt = t - t_prev;
        (s + v * dt + 0.5 * a * dt * dt, v + a * dt, a)
    }

    /// Whether the vehicle ever moves.
    pub fn moves(&self) -> bool {
        self.initial_speed_m_s != 0.0 || self.segments.iter().any(|&(_, a)| a != 0.0)
    }
}

/// The quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵ on [0, 1] with its integral and first two
/// derivatives: (∫₀ᵘS, S, S′, S″). S′ and S″ vanish at both ends, so a rate changed along S
/// keeps a continuous acceleration and jerk.
fn smoothstep(u: f64) -> [f64; 4] {
    let (u2, u3) = (u * u, u * u * u);
    [
        u2 * u2 * (2.5 - 3.0 * u + u2),
        u3 * (10.0 - 15.0 * u + 6.0 * u2),
        30.0 * u2 * (1.0 - u) * (1.0 - u),
        60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
    ]
}

/// One change of the turn rate: from `from_rad_s` to `to_rad_s` along the smoothstep over
/// `ramp_s`, starting at `t_s`, where the heading has changed by `heading_rad` since t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TurnPiece {
    t_s: f64,
    from_rad_s: f64,
    to_rad_s: f64,
    ramp_s: f64,
    heading_rad: f64,
}

impl TurnPiece {
    /// [ψ − ψ(t_s), ψ̇, ψ̈, ψ⃛] at `tau` seconds after the piece's start.
    fn eval(&self, tau: f64) -> [f64; 4] {
        let d = self.to_rad_s - self.from_rad_s;
        if tau < self.ramp_s {
            let t = self.ramp_s;
            let [i, s, s1, s2] = smoothstep(tau / t);
            [
                self.from_rad_s * tau + d * t * i,
                self.from_rad_s + d * s,
                d * s1 / t,
                d * s2 / (t * t),
            ]
        } else {
            // ∫₀¹S = ½: the ramp turns the heading by (from + ½·d)·ramp.
            let ramped = (self.from_rad_s + 0.5 * d) * self.ramp_s;
            [ramped + self.to_rad_s * (tau - self.ramp_s), self.to_rad_s, 0.0, 0.0]
        }
    }
}

/// Turn rate ψ̇ against time (rad/s, clockwise positive): zero before the first segment; from
/// each segment's start it changes to the segment's rate along a quintic smoothstep over the
/// ramp time and holds it until the next segment.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TurnProfile {
    pieces: Vec<TurnPiece>,
}

impl TurnProfile {
    /// From (start time, turn rate in rad/s) sorted by time and the ramp time (s). A segment
    /// that keeps the rate has no ramp.
    pub fn new(segments: &[(f64, f64)], ramp_s: f64) -> TurnProfile {
        let mut pieces: Vec<TurnPiece> = Vec::with_capacity(segments.len());
        for &(t_s, to) in segments {
            // Before the first segment the heading holds (rate 0).
            let (from, heading) = match pieces.last() {
                Some(p) => (p.to_rad_s, p.heading_rad + p.eval(t_s - p.t_s)[0]),
                None => (0.0, 0.0),
            };
            let ramp_s = if to != from { ramp_s } else { 0.0 };
            pieces.push(TurnPiece {
                t_s,
                from_rad_s: from,
                to_rad_s: to,
                ramp_s,
                heading_rad: heading,
            });
        }
        TurnProfile { pieces }
    }

    /// Whether the heading never changes.
    pub fn is_straight(&self) -> bool {
        self.pieces.iter().all(|p| p.to_rad_s == 0.0)
    }

    /// [ψ − ψ(0), ψ̇, ψ̈, ψ⃛] at `t` (rad, rad/s, rad/s², rad/s³).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; 4] {
        let k = self.pieces.partition_point(|p| p.t_s <= t);
        if k == 0 {
            return [0.0; 4];
        }
        let p = &self.pieces[k - 1];
        let mut out = p.eval(t - p.t_s);
        out[0] += p.heading_rad;
        out
    }

    /// The times where the rate's polynomial changes: each segment's start and ramp end.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for p in &self.pieces {
            out.push(p.t_s);
            if p.ramp_s > 0.0 {
                out.push(p.t_s + p.ramp_s);
            }
        }
        out
    }
}

/// The coordinated bank φ_b = atan(V·ψ̇/g) — the roll that puts the deck normal along the
/// specific force of a level turn at speed V — and its first two time derivatives, from the
/// speed V, acceleration a (constant over a segment) and the turn rate with its derivatives.
/// With x = Vψ̇/g: ẋ = (aψ̇ + Vψ̈)/g, ẍ = (2aψ̈ + Vψ⃛)/g; φ̇ = ẋ/(1+x²), φ̈ = ẍ/(1+x²) − 2xẋ²/(1+x²)².
#[inline]
pub fn coordinated_bank(speed_m_s: f64, accel_m_s2: f64, turn: &[f64; 4]) -> (f64, f64, f64) {
    let [_, r, rd, rdd] = *turn;
    let x = speed_m_s * r / G_M_S2;
    let xd = (accel_m_s2 * r + speed_m_s * rd) / G_M_S2;
    let xdd = (2.0 * accel_m_s2 * rd + speed_m_s * rdd) / G_M_S2;
    let q = 1.0 / (1.0 + x * x);
    (x.atan(), xd * q, xdd * q - 2.0 * x * xd * xd * q * q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 5-point central difference of f at t with step h.
    fn diff(f: &dyn Fn(f64) -> f64, t: f64, h: f64) -> f64 {
        (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h)
    }

    /// Each derivative is the derivative of the one before, inside ramps and on holds, and all
    /// four are continuous across the breakpoints: over ±1e-9 s each moves by no more than its
    /// next derivative allows, 2e-9 times it (ψ⁽⁴⁾ ≤ 60·|Δr|/T³, |Δr| ≤ 0.08 rad/s here), plus
    /// rounding; a step would exceed that by orders of magnitude. Inside the pieces: the
    /// stencil's truncation h⁴·f⁽⁵⁾/30 at h = 1e-3 s is ~1e-13 and its rounding ~ulp(ψ)/h ≈ 1e-13;
    /// largest difference measured 4.2e-13, bound 1.5e-12.
    #[test]
    fn turn_rates_are_derivatives_of_the_heading() {
        let p = TurnProfile::new(&[(10.0, 0.05), (40.0, 0.05), (60.0, -0.03), (100.0, 0.0)], 5.0);
        // Away from the breakpoints, where the jerk's slope steps and a central difference
        // of ψ̈ would straddle it; continuity across them is checked below.
        for &t in &[0.5, 11.3, 14.9, 20.0, 41.0, 62.5, 64.9, 80.0, 101.0, 120.0] {
            for k in 0..3 {
                let d = diff(&|x| p.eval(x)[k], t, 1e-3);
                assert!(
                    (d - p.eval(t)[k + 1]).abs() < 1.5e-12,
                    "t = {t}, derivative {k}: {d} vs {}",
                    p.eval(t)[k + 1]
                );
            }
        }
        for b in p.breakpoints() {
            let (lo, hi) = (p.eval(b - 1e-9), p.eval(b + 1e-9));
            for k in 0..4 {
                let next =
                    if k < 3 { lo[k + 1].abs().max(hi[k + 1].abs()) } else { 60.0 * 0.08 / 125.0 };
                let bound = 2e-9 * next * 1.01 + 1e-13;
                assert!(
                    (lo[k] - hi[k]).abs() <= bound,
                    "breakpoint {b}, derivative {k}: {} vs {}",
                    lo[k],
                    hi[k]
                );
            }
        }
    }

    /// The heading change of a profile, against its closed sum: 0.05 rad/s from 10 s and back to
    /// 0 at 100 s, ramps of 5 s, turns by 0.05·(100 − 10) (each ramp loses and gains half of
    /// itself symmetrically); rates and their derivatives vanish outside the turn.
    #[test]
    fn heading_change_of_a_turn() {
        let p = TurnProfile::new(&[(10.0, 0.05), (100.0, 0.0)], 5.0);
        let end = p.eval(200.0);
        assert!((end[0] - 0.05 * 90.0).abs() < 1e-12, "{}", end[0]);
        assert_eq!(&end[1..], &[0.0, 0.0, 0.0]);
        assert_eq!(p.eval(5.0), [0.0; 4]);
        assert!(!p.is_straight() && TurnProfile::new(&[(3.0, 0.0)], 5.0).is_straight());
        assert_eq!(p.breakpoints(), vec![10.0, 15.0, 100.0, 105.0]);
    }

    /// φ_b's derivatives against finite differences of atan(Vψ̇/g) along a ramp with the vehicle
    /// accelerating: largest difference measured 8.0e-14 (truncation and rounding as above, on
    /// smaller values), bound 3e-13.
    #[test]
    fn bank_rates_are_derivatives_of_the_bank() {
        let p = TurnProfile::new(&[(0.0, 0.08)], 8.0);
        let v = SpeedProfile { initial_speed_m_s: 60.0, segments: vec![(0.0, 1.5)] };
        let bank = |t: f64| {
            let (_, s, a) = v.eval(t);
            coordinated_bank(s, a, &p.eval(t))
        };
        for &t in &[1.0, 3.7, 6.2, 9.0] {
            let d1 = diff(&|x| bank(x).0, t, 1e-3);
            let d2 = diff(&|x| bank(x).1, t, 1e-3);
            assert!(
                (d1 - bank(t).1).abs() < 3e-13 && (d2 - bank(t).2).abs() < 3e-13,
                "t = {t}: {d1} {d2} vs {:?}",
                bank(t)
            );
        }
        assert!((bank(20.0).0 - (90.0 * 0.08 / G_M_S2).atan()).abs() < 1e-15);
    }
}
