//! The turn error: indicated minus true pitch and roll after 90°, 180°, 270° and 360° of a
//! turn at constant speed (docs/vertical-gyro.md#the-turn-error).
//!
//! In a steady turn at rate r and speed V the apparent vertical leans towards the turn's
//! centre by φ_c = atan(V·r/g) and turns with the vehicle. In the heading frame the spin
//! axis' lean W obeys `Ẇ = i·r·W + v(W − X) + D_W` (X = φ_c, plus the straight leg's small
//! Coriolis lean; D_W the drift), which this module solves:
//!
//! - proportional law (and no erection, a cut-out): linear, exact;
//! - constant-rate law: `v = −ε·(W − X)/|W − X|`, a pursuit of a target on a circle with no
//!   closed solution; solved as a series in the lean relative to the apparent vertical,
//!   |W − X|/φ_c ~ κ = ε/(|r|·|φ_c|), to third order, its linear part exact
//!   ([`crate::instruments::vertical_gyro::theory::quasi`]).
//!
//! Before the turn the gyro erects on the straight leg (closed forms of
//! [`crate::instruments::vertical_gyro::theory::straight`]); over the two 5-s ramps, where r
//! and φ_c change, the small-angle equations are integrated (RK4) with this module's own
//! drive: the ideal level turn on a flat Earth, the specific force at the gyro `offset_m` above
//! the rolling centre (the bank's roll acceleration swings the apparent vertical there), and
//! the gimbal bearings' drag when `bearing_drag` = c/H is given: while the deck banks a lean
//! (c/H)·Δφ_b towards the bow, and throughout the turn every rate of the lean relative to the
//! deck turned by −c/H, which makes the lean grow at (c/H)·r as it turns with the deck.

use crate::base::profile::{TurnProfile, coordinated_bank};
use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::instruments::vertical_gyro::erection::{Erection, Gates, Law};
use crate::instruments::vertical_gyro::theory::lin2::{self, Forcing};
use crate::instruments::vertical_gyro::theory::quasi::Quasi;
use crate::instruments::vertical_gyro::theory::simplified::{self, Drive, State, apparent_lean};
use crate::instruments::vertical_gyro::theory::straight::{
    self, Leg, LegState, straight_apparent, straight_drift,
};
use crate::motion::{DeckState, EAST, NORTH, ROLL, YAW};
use crate::physics::specific_force::specific_force_at;
use nalgebra::{Complex, Vector3};

/// The turn angles at which the error is given (deg).
pub const TURN_ANGLES_DEG: [f64; 4] = [90.0, 180.0, 270.0, 360.0];

/// RK4 step over the ramps (s): 1000 steps per 5-s ramp; the ramp's quintic and the relay's
/// direction change smoothly, so the error is ~(r·dt)⁵ ≈ 1e-17 rad per step.
const RAMP_DT_S: f64 = 0.005;

/// The largest κ = ε/(|r|·|φ_c|) the series is used at: the lean relative to the apparent
/// vertical, |w| ≈ κ·(1 − cos), stays ≤ 0.3·φ_c below it, where the series' O(|w|⁴)
/// remainder is about 1% of the relay's erection.
pub const MAX_KAPPA: f64 = 0.5;

/// The largest lean relative to the turn's apparent lean, |W|/|φ_c|, the constant-rate law's
/// series is used at.
pub const MAX_LEAN_RATIO: f64 = 0.5;

/// The largest error (rad) the small-angle equations are used at: their neglected terms are
/// of relative order e²/2, 1% at 0.14 rad.
pub const MAX_ERROR_RAD: f64 = 0.14;

/// A turn of a vehicle at constant speed: straight at `heading0_rad` from t = 0, a turn at
/// `rate_rad_s` from `start_s` (reached over `ramp_s` along the rig's quintic smoothstep) to
/// `end_s` (rolled out over `ramp_s`), as `profile` has it.
#[derive(Debug, Clone, PartialEq)]
pub struct Turn {
    pub speed_m_s: f64,
    pub heading0_rad: f64,
    pub profile: TurnProfile,
    pub start_s: f64,
    pub end_s: f64,
    pub rate_rad_s: f64,
    pub ramp_s: f64,
    pub lat_rad: f64,
    pub earth_rate_rad_s: f64,
    /// Whether the deck banks with the turn (its roll moves the roll gimbal's bearing).
    pub coordinated: bool,
    /// The gimbal centre above the rolling centre (m).
    pub offset_m: f64,
    /// c/H: the gimbal bearings' viscous damping over H (rad of lean per rad of gimbal turn),
    /// equal on both axes; 0 for the simplified model, which has no bearings.
    pub bearing_drag: f64,
}

/// The error at one of [`TURN_ANGLES_DEG`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnPoint {
    pub t_s: f64,
    pub pitch_error_rad: f64,
    pub roll_error_rad: f64,
}

impl Turn {
    /// ψ at `t`.
    fn heading(&self, t: f64) -> f64 {
        self.heading0_rad + self.profile.eval(t)[0]
    }

    /// The specific force at the gimbal centre (heading-independent level frame, flat Earth)
    /// at `t`: the rolling centre's centripetal V·ψ̇ towards starboard and g, carried to the
    /// gimbal centre through the deck's yaw and bank ([`specific_force_at`]).
    fn specific_force(&self, t: f64) -> (Vector3<f64>, [f64; 4]) {
        let ev = self.profile.eval(t);
        let psi = self.heading0_rad + ev[0];
        let v = self.speed_m_s;
        let (phi, phi_d, phi_dd) =
            if self.coordinated { coordinated_bank(v, 0.0, &ev) } else { (0.0, 0.0, 0.0) };
        let mut deck = DeckState::default();
        let (sp, cp) = psi.sin_cos();
        // Centripetal acceleration V·ψ̇ along starboard (cos ψ, −sin ψ).
        deck.qdd[EAST] = v * ev[1] * cp;
        deck.qdd[NORTH] = -v * ev[1] * sp;
        (deck.q[YAW], deck.qd[YAW], deck.qdd[YAW]) = (psi, ev[1], ev[2]);
        (deck.q[ROLL], deck.qd[ROLL], deck.qdd[ROLL]) = (phi, phi_d, phi_dd);
        let f = specific_force_at(&deck, &Vector3::new(0.0, 0.0, -G_M_S2), self.offset_m);
        (f, ev)
    }

    /// The apparent lean X (heading frame) at `t`: the turn's, plus the straight leg's small
    /// Coriolis lean.
    fn apparent(&self, t: f64) -> (Complex<f64>, Vector3<f64>) {
        let (f, ev) = self.specific_force(t);
        let psi = self.heading0_rad + ev[0];
        let x = apparent_lean(&f, psi)
            + straight_apparent(self.speed_m_s, psi, self.lat_rad, self.earth_rate_rad_s);
        (x, f)
    }

    /// The ideal level turn's drive at `t`, with the roll bearing's drag as a lean rate
    /// (c_o/H)·φ̇_b towards the bow.
    fn drive(&self, t: f64) -> Drive {
        let ev = self.profile.eval(t);
        let psi = self.heading0_rad + ev[0];
        let v = self.speed_m_s;
        let bank_rate = if self.coordinated { coordinated_bank(v, 0.0, &ev).1 } else { 0.0 };
        let d_w = straight_drift(v, psi, self.lat_rad, self.earth_rate_rad_s)
            + Complex::new(0.0, self.bearing_drag * bank_rate);
        let (x, f) = self.apparent(t);
        Drive {
            heading_rad: psi,
            pitch_rad: 0.0,
            apparent: x,
            drift: d_w * Complex::from_polar(1.0, -psi),
            vertical_rate_rad_s: self.earth_rate_rad_s * self.lat_rad.sin()
                + v * psi.sin() * self.lat_rad.tan() / EARTH_RADIUS_M,
            gates: Gates::new(ev[1], &f),
            drag: self.bearing_drag,
        }
    }

    /// When the heading has turned by `angle` (rad) from its value at `start_s`: in the steady
    /// part at start + T/2 + angle/|r| (a ramp turns the heading by r·T/2), else by bisection
    /// in the roll-out; `None` if it never turns that far.
    pub fn time_of_angle(&self, angle: f64) -> Option<f64> {
        let r = self.rate_rad_s.abs();
        let steady = self.start_s + 0.5 * self.ramp_s + angle / r;
        if steady <= self.end_s {
            return Some(steady);
        }
        let turned = |t: f64| (self.heading(t) - self.heading(self.start_s)).abs();
        let (mut lo, mut hi) = (self.end_s, self.end_s + self.ramp_s);
        if turned(hi) < angle * (1.0 - 1e-12) {
            return None;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if turned(mid) < angle { lo = mid } else { hi = mid }
        }
        Some(0.5 * (lo + hi))
    }
}

/// The errors at 90°, 180°, 270° and 360° of the turn for the gyro started with the lean
/// `w0` (heading frame, rad) at t = 0; each `Err` says why the closed form does not hold.
pub fn turn_errors(turn: &Turn, e: &Erection, w0: Complex<f64>) -> Vec<Result<TurnPoint, String>> {
    match Steady::new(turn, e, w0) {
        Err(why) => TURN_ANGLES_DEG.iter().map(|_| Err(why.clone())).collect(),
        Ok(s) => TURN_ANGLES_DEG
            .iter()
            .map(|a| {
                let t = turn.time_of_angle(a.to_radians()).ok_or_else(|| {
                    format!("the turn never reaches {a}° (it turns {:.1}°)", turn_angle_deg(turn))
                })?;
                let u = s.lean_at(turn, e, t)?;
                let w = u * Complex::from_polar(1.0, turn.heading(t));
                if w.norm() > MAX_ERROR_RAD {
                    return Err(format!(
                        "the error {:.1}° is beyond the small-angle equations (≤ {:.1}°)",
                        w.norm().to_degrees(),
                        MAX_ERROR_RAD.to_degrees()
                    ));
                }
                Ok(TurnPoint { t_s: t, pitch_error_rad: w.im, roll_error_rad: -w.re })
            })
            .collect(),
    }
}

/// The whole heading change of the turn (deg).
fn turn_angle_deg(turn: &Turn) -> f64 {
    (turn.heading(turn.end_s + turn.ramp_s) - turn.heading(turn.start_s)).abs().to_degrees()
}

/// The state at the start of the steady turn, and the steady turn's solution.
struct Steady {
    t_a: f64,
    a: State,
    psi_a: f64,
    form: Form,
}

/// The steady turn's solution from (t_a, a).
enum Form {
    /// The proportional law (g = 1/τ) with the level's lag: in the level frame
    /// Z = (U, Y_L), Y_L the reading turned into the level frame, obeys
    /// U̇ = k·(−g·Y_L + D(t)) + ((c/H)·(r − ω_U) − i·ω_U)·U, Ẏ_L = (U − X·e^{−iψ} − Y_L)/T − i·r·Y_L,
    /// with D = −Ω·cos λ − i·(V/R)·e^{−iψ} and k = 1 − i·c/H (the bearings' drag): constant
    /// and rotating forcing ([`lin2::solve`]).
    Lagged { m: lin2::M2, forcing: [Forcing; 2] },
    /// The same without a lag, or with the erection off (g = 0):
    /// U(Δ) = e^{−aΔ}·U_a + K·e^{−iψ_a}·(e^{−irΔ} − e^{−aΔ})/(a − ir) − Ω·cos λ·(1 − e^{−aΔ})/a,
    /// a = g·k + i·ω_U − (c/H)·(r − ω_U), K = k·(g·X − i·V/R), k = 1 − i·c/H (the bearings'
    /// drag; the Ω·cos λ term times k too); the reading settled on the tilt.
    Linear { a: Complex<f64>, k: Complex<f64>, north: Complex<f64> },
    /// W(τ) in the heading frame, the series W₁ + W₂ + W₃ (the relay; the level's lag left
    /// out: in the heading frame it delays only the slow lean, ~κ·r·T).
    Series(Quasi),
}

impl Steady {
    fn new(turn: &Turn, e: &Erection, w0: Complex<f64>) -> Result<Steady, String> {
        if turn.rate_rad_s == 0.0 || turn.end_s <= turn.start_s + turn.ramp_s {
            return Err("no steady turn".into());
        }
        if e.fast_erect_s > turn.start_s {
            return Err("fast erection lasts into the turn".into());
        }
        let (v, lat, w) = (turn.speed_m_s, turn.lat_rad, turn.earth_rate_rad_s);
        let psi0 = turn.heading0_rad;
        let leg0 = Leg::straight(v, psi0, lat, w);
        let s =
            straight::leg(e, LegState::settled(w0 - leg0.apparent), &leg0, (0.0, turn.start_s))?;
        let rot0 = Complex::from_polar(1.0, -psi0);
        let start = State { lean: (s.v + leg0.apparent) * rot0, reading: s.reading };
        let t_a = turn.start_s + turn.ramp_s;
        let drive = |t: f64| turn.drive(t);
        let a = simplified::integrate(e, &drive, (turn.start_s, t_a), start, RAMP_DT_S);
        let psi_a = turn.heading(t_a);
        let r = turn.rate_rad_s;
        // The steady turn's apparent lean and gates, at its start (constant through it but for
        // the Coriolis part's ~1e-5 change with the heading).
        let steady = turn.drive(t_a);
        let x = steady.apparent;
        let on = e.is_on(&steady.gates);
        let north = w * lat.cos();
        let w_u = w * lat.sin();
        let transport = Complex::new(0.0, -v / EARTH_RADIUS_M);
        let lag = e.level_time_constant_s;
        // The bearings' drag: k = 1 − i·c/H turns the rates, (c/H)·(r − ω_U) grows the lean.
        let cd = turn.bearing_drag;
        let k = Complex::new(1.0, -cd);
        let grow = cd * (r - w_u);
        let form = match (on, e.law) {
            (false, _) | (true, Law::Proportional) => {
                let g = if on { 1.0 / e.time_constant_s } else { 0.0 };
                let rot = Complex::from_polar(1.0, -psi_a);
                // With the erection off the lean does not depend on the reading.
                if lag > 0.0 && on {
                    let c = |x: f64, y: f64| Complex::new(x, y);
                    let m = [[c(grow, -w_u), -k * g], [c(1.0 / lag, 0.0), c(-1.0 / lag, -r)]];
                    let forcing = [
                        Forcing::constant([-k * north, c(0.0, 0.0)]),
                        Forcing {
                            a: [k * transport * rot, -x * rot / lag],
                            b: [c(0.0, 0.0); 2],
                            mu: c(0.0, -r),
                        },
                    ];
                    Form::Lagged { m, forcing }
                } else {
                    Form::Linear {
                        a: k * g + Complex::new(-grow, w_u),
                        k: k * (x * g + transport),
                        north: k * north,
                    }
                }
            }
            (true, Law::ConstantRate) => {
                let phi = x.re;
                let eps = e.rate_rad_s;
                let kappa = eps / (r.abs() * phi.abs());
                if kappa > MAX_KAPPA {
                    return Err(format!(
                        "κ = ε/(|r|·φ_c) = {kappa:.3} exceeds {MAX_KAPPA}: the erection is too fast against the turn for the series"
                    ));
                }
                let w_a = a.lean * Complex::from_polar(1.0, psi_a);
                let earth = -Complex::from_polar(north, psi_a);
                Form::Series(relay_series((r, w_u, cd), phi, eps, w_a, (transport, earth)))
            }
        };
        Ok(Steady { t_a, a, psi_a, form })
    }

    /// The lean (level frame) at `t` ≥ the steady turn's start: the steady form up to
    /// `end_s`, the roll-out integrated after it, the straight leg beyond.
    fn lean_at(&self, turn: &Turn, e: &Erection, t: f64) -> Result<Complex<f64>, String> {
        let end = turn.end_s;
        let s_end = self.steady(turn, e, t.min(end))?;
        if t <= end {
            return Ok(s_end.lean);
        }
        let drive = |s: f64| turn.drive(s);
        let out = end + turn.ramp_s;
        let s = simplified::integrate(e, &drive, (end, t.min(out)), s_end, RAMP_DT_S);
        if t <= out {
            return Ok(s.lean);
        }
        let psi = turn.heading(out);
        let leg = Leg::straight(turn.speed_m_s, psi, turn.lat_rad, turn.earth_rate_rad_s);
        let rot = Complex::from_polar(1.0, psi);
        let ls = LegState { v: s.lean * rot - leg.apparent, reading: s.reading };
        Ok((straight::leg(e, ls, &leg, (out, t))?.v + leg.apparent) * rot.conj())
    }

    /// The state at `t` in the steady turn.
    fn steady(&self, turn: &Turn, e: &Erection, t: f64) -> Result<State, String> {
        let d = t - self.t_a;
        let r = turn.rate_rad_s;
        let psi = self.psi_a + r * d;
        let rot = Complex::from_polar(1.0, psi);
        match &self.form {
            Form::Lagged { m, forcing } => {
                let z = lin2::solve(
                    m,
                    [self.a.lean, self.a.reading * Complex::from_polar(1.0, -self.psi_a)],
                    forcing,
                    d,
                );
                Ok(State { lean: z[0], reading: z[1] * rot })
            }
            Form::Linear { a, k, north } => {
                let decay = (-a * d).exp();
                let ramp = if a.norm() > 0.0 { (1.0 - decay) / a } else { Complex::new(d, 0.0) };
                let wave = (Complex::from_polar(1.0, -r * d) - decay) / (a - Complex::new(0.0, r));
                let u = decay * self.a.lean + k * Complex::from_polar(1.0, -self.psi_a) * wave
                    - ramp * *north;
                Ok(State::settled(u, &turn.drive(t)))
            }
            Form::Series(w) => {
                let phi = turn.drive(self.t_a).apparent.re;
                let wd = w.eval(d);
                if (wd - phi).norm() <= e.dead_band_rad {
                    return Err("the turn's apparent vertical is inside the dead band".into());
                }
                if wd.norm() > MAX_LEAN_RATIO * phi.abs() {
                    return Err(format!(
                        "the lean {:.2}° is not small against the turn's apparent vertical {:.2}°: the series does not hold",
                        wd.norm().to_degrees(),
                        phi.abs().to_degrees()
                    ));
                }
                Ok(State::settled(wd * rot.conj(), &turn.drive(t)))
            }
        }
    }
}

/// The constant-rate law's series in a steady turn. With w = W/φ_c = x + i·y and σ = sign φ_c,
/// the relay's direction (φ_c − W)/|φ_c − W| = σ·(1 − w)/|1 − w| is, to third order,
///
///   σ·[1 − i·y − (y²/2 + i·x·y) − (x·y² + i·(x²·y − y³/2))].
///
/// Its linear part is a restoring across the apparent vertical at a = ε/|φ_c|, kept in the
/// operator: `Ẇ = α·W + β·W̄ + …` with α = k·(i·(r − ω_U) − a/2), β = k·a/2 (−i·a·Im W; ω_U
/// the level frame's turn about its vertical, Ω·sin λ; k = 1 − i·c/H the bearings' drag,
/// which multiplies every term), a rotation damped at a/2 — the relay acts across the
/// apparent vertical as a proportional law of time constant |φ_c|/ε. The rest by orders:
///
///   W₁: ε·σ + F,  W₁(0) = W_a;
///   W₂: −ε·σ·(y₁²/2 + i·x₁·y₁),  W₂(0) = 0;
///   W₃: −ε·σ·(i·(x₁·y₂ + x₂·y₁) + y₁·y₂ + x₁·y₁² + i·(x₁²·y₁ − y₁³/2)),  W₃(0) = 0;
///
/// F the drift in the heading frame: the transport −i·V/R, constant, and the Earth's
/// −Ω·cos λ·e^{iψ}, turning with the heading (`earth` its value at the start). The remainder
/// is O(|w|⁴).
fn relay_series(
    (r, w_u, drag): (f64, f64, f64),
    phi: f64,
    eps: f64,
    w_a: Complex<f64>,
    (transport, earth): (Complex<f64>, Complex<f64>),
) -> Quasi {
    let sigma = phi.signum();
    let es = Complex::new(eps * sigma, 0.0);
    let a = eps / phi.abs();
    let k = Complex::new(1.0, -drag);
    let (alpha, beta) = (k * Complex::new(-0.5 * a, r - w_u), k * (0.5 * a));
    let i = Complex::<f64>::i();
    let zero = Complex::new(0.0, 0.0);
    let g1 =
        Quasi::constant(k * (es + transport)).add(&Quasi::exp(k * earth, Complex::new(0.0, r)));
    let w1 = g1.solve_coupled(alpha, beta, w_a);
    let inv = Complex::new(1.0 / phi, 0.0);
    let n1 = w1.scale(inv);
    let (x1, y1) = (n1.re(), n1.im());
    let y1y1 = y1.mul(&y1);
    let h2 = y1y1.scale(Complex::new(0.5, 0.0)).add(&x1.mul(&y1).scale(i)).scale(-es * k);
    let w2 = h2.solve_coupled(alpha, beta, zero);
    let n2 = w2.scale(inv);
    let (x2, y2) = (n2.re(), n2.im());
    let cross = x1.mul(&y2).add(&x2.mul(&y1)).scale(i);
    let cubic = x1.mul(&x1).mul(&y1).add(&y1y1.mul(&y1).scale(Complex::new(-0.5, 0.0))).scale(i);
    let h3 = cross.add(&y1.mul(&y2)).add(&x1.mul(&y1y1)).add(&cubic).scale(-es * k);
    let w3 = h3.solve_coupled(alpha, beta, zero);
    w1.add(&w2).add(&w3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The relay direction's expansion (the series' forcing) against (1 − w)/|1 − w|: its
    /// remainder falls as |w|⁴ (ratio 16 for half the |w|).
    #[test]
    fn the_relay_direction_expansion_is_third_order() {
        let series = |w: Complex<f64>| {
            let (x, y) = (w.re, w.im);
            Complex::new(1.0 - y * y / 2.0 - x * y * y, -y - x * y - (x * x * y - y * y * y / 2.0))
        };
        let exact =
            |w: Complex<f64>| (Complex::new(1.0, 0.0) - w) / (Complex::new(1.0, 0.0) - w).norm();
        for dir in [0.3, 1.2, 2.5, 4.0] {
            let w = Complex::from_polar(0.02, dir);
            let (e1, e2) =
                ((series(w) - exact(w)).norm(), (series(w * 0.5) - exact(w * 0.5)).norm());
            assert!(
                e1 < 2.0 * 0.02f64.powi(4) && (e1 / e2 - 16.0).abs() < 1.5,
                "{dir}: {e1:e} {e2:e}"
            );
        }
    }
}
