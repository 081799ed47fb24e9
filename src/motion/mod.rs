//! The deck's prescribed trajectory: pitch, roll, heave and heading about the rolling centre.
//!
//! Joint order everywhere in the rig: `[east, north, up, yaw, pitch, roll]` (the MJCF chain).
//! Attitude of the deck in the level frame (ENU): `R = Rz(−ψ)·Rx(θ)·Ry(φ)` — heading ψ
//! clockwise from North, pitch θ bow up about the ship's starboard axis, roll φ starboard down
//! about the bow axis (docs/conventions.md#angles-and-signs). Paper's law: `θ = θ_m sin σt`, `φ = φ_m sin(σt + Δ)`.

use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2, rad};
use crate::config::motion_file::{RecordedMotion, Spline};
use crate::config::resolve::{BankMode, Deck, Resolved, Vehicle};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::sync::Arc;

/// Number of driven deck joints.
pub const N_DECK: usize = 6;
pub const EAST: usize = 0;
pub const NORTH: usize = 1;
pub const UP: usize = 2;
pub const YAW: usize = 3;
pub const PITCH: usize = 4;
pub const ROLL: usize = 5;

/// Desired joint positions, velocities and accelerations of the deck chain at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DeckState {
    pub q: [f64; N_DECK],
    pub qd: [f64; N_DECK],
    pub qdd: [f64; N_DECK],
}

/// A sinusoid `a·sin(σt + φ0)` with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    pub freq_rad_s: f64,
    pub phase_rad: f64,
}

impl Harmonic {
    /// (value, first derivative, second derivative) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let arg = self.freq_rad_s * t + self.phase_rad;
        let (s, c) = arg.sin_cos();
        let a = self.amplitude;
        let w = self.freq_rad_s;
        (a * s, a * w * c, -a * w * w * s)
    }
}

/// One deck coordinate (pitch, roll, heave or heading) against time: a sum of harmonics plus,
/// for a recorded motion, a spline through the recorded samples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signal {
    pub harmonics: Vec<Harmonic>,
    pub recorded: Option<Recorded>,
}

/// A column of a recorded motion, scaled to rig units (rad, m).
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    pub data: Arc<RecordedMotion>,
    pub column: Column,
    pub scale: f64,
}

/// Which column of a recorded motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    Pitch,
    Roll,
    Heave,
    Heading,
}

impl Recorded {
    /// The column's spline, when the file has the column.
    fn spline(&self) -> Option<&Spline> {
        match self.column {
            Column::Pitch => Some(&self.data.pitch_deg),
            Column::Roll => Some(&self.data.roll_deg),
            Column::Heave => self.data.heave_m.as_ref(),
            Column::Heading => self.data.heading_deg.as_ref(),
        }
    }
}

impl Signal {
    /// (value, first derivative, second derivative) at `t`: the sum over the harmonics and
    /// the recorded spline's value and derivatives.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        for h in &self.harmonics {
            let (x, v, a) = h.eval(t);
            out = (out.0 + x, out.1 + v, out.2 + a);
        }
        if let Some(r) = &self.recorded
            && let Some(sp) = r.spline()
        {
            let (x, v, a) = sp.eval(t);
            out = (out.0 + r.scale * x, out.1 + r.scale * v, out.2 + r.scale * a);
        }
        out
    }

    /// Whether it moves at all.
    pub fn is_still(&self) -> bool {
        self.harmonics.iter().all(|h| h.amplitude == 0.0 || h.freq_rad_s == 0.0)
            && self.recorded.as_ref().is_none_or(|r| r.spline().is_none())
    }

    fn recorded_column(
        data: &Option<Arc<RecordedMotion>>,
        column: Column,
        scale: f64,
    ) -> Option<Recorded> {
        data.as_ref().map(|d| Recorded { data: d.clone(), column, scale })
    }
}

/// Pitch, roll and heave made of harmonics at the same frequencies, evaluated together: one
/// `sin_cos(ωt)` per frequency serves the three, each harmonic `a·sin(ωt + p)` kept as
/// `a cos p·sin ωt + a sin p·cos ωt` (the same numbers as [`Signal::eval`] to rounding).
#[derive(Debug, Clone, PartialEq)]
pub struct Bank {
    freqs: Vec<f64>,
    /// When the frequencies are (i₀ + k)·Δω (a realised spectrum): (Δω, i₀); the phasors
    /// e^{iω_k t} then follow from two `sin_cos` by repeated multiplication (64 products of
    /// unit complex numbers add ~1e-14 to them).
    grid: Option<(f64, usize)>,
    /// Per frequency, per coordinate (pitch, roll, heave): (a cos p, a sin p).
    coef: Vec<[(f64, f64); 3]>,
}

impl Bank {
    /// From three signals with the same frequencies in the same order; `None` otherwise (or
    /// for a recorded motion).
    fn new(sigs: [&Signal; 3]) -> Option<Bank> {
        if sigs.iter().any(|s| s.recorded.is_some()) {
            return None;
        }
        let n = sigs[0].harmonics.len();
        if sigs.iter().any(|s| s.harmonics.len() != n) {
            return None;
        }
        let freqs: Vec<f64> = sigs[0].harmonics.iter().map(|h| h.freq_rad_s).collect();
        if sigs.iter().any(|s| s.harmonics.iter().zip(&freqs).any(|(h, &w)| h.freq_rad_s != w)) {
            return None;
        }
        let coef = (0..n)
            .map(|k| {
                let c = |s: &Signal| {
                    let h = &s.harmonics[k];
                    let (sp, cp) = h.phase_rad.sin_cos();
                    (h.amplitude * cp, h.amplitude * sp)
                };
                [c(sigs[0]), c(sigs[1]), c(sigs[2])]
            })
            .collect();
        let grid = (n >= 3).then(|| {
            let dw = freqs[1] - freqs[0];
            let i0 = (freqs[0] / dw).round();
            let on_grid = dw > 0.0
                && i0 >= 1.0
                && freqs
                    .iter()
                    .enumerate()
                    .all(|(k, &w)| (w - (i0 + k as f64) * dw).abs() <= 1e-12 * w);
            on_grid.then_some((dw, i0 as usize))
        });
        Some(Bank { freqs, coef, grid: grid.flatten() })
    }

    /// Whether the frequencies lie on a grid (i₀ + k)·Δω.
    pub fn on_grid(&self) -> bool {
        self.grid.is_some()
    }

    /// (value, rate, acceleration) of pitch, roll and heave at `t`.
    #[inline]
    fn eval(&self, t: f64) -> [(f64, f64, f64); 3] {
        let mut out = [(0.0, 0.0, 0.0); 3];
        let (mut zs, mut zc, step) = match self.grid {
            Some((dw, i0)) => {
                let (s0, c0) = (i0 as f64 * dw * t).sin_cos();
                (s0, c0, Some((dw * t).sin_cos()))
            }
            None => (0.0, 0.0, None),
        };
        for (w, c) in self.freqs.iter().zip(&self.coef) {
            let (s, co) = match step {
                Some((ss, sc)) => {
                    let here = (zs, zc);
                    (zs, zc) = (zs * sc + zc * ss, zc * sc - zs * ss);
                    here
                }
                None => (w * t).sin_cos(),
            };
            for j in 0..3 {
                let (a, b) = c[j];
                let x = a * s + b * co;
                out[j].0 += x;
                out[j].1 += w * (a * co - b * s);
                out[j].2 -= w * w * x;
            }
        }
        out
    }
}

pub use crate::base::profile::SpeedProfile;
use crate::base::profile::{TurnProfile, coordinated_bank};

/// A vehicle that turns along its track: the heading follows the turn-rate profile, the deck
/// may bank with the turn, and on the curved Earth the track is integrated along the heading.
#[derive(Debug, Clone, PartialEq)]
pub struct Turn {
    pub profile: TurnProfile,
    /// The deck rolls by the coordinated bank atan(V·ψ̇/g) (`vehicle.bank = "coordinated"`).
    pub coordinated: bool,
    /// The track's North distance and longitude at nodes (curved Earth only).
    table: Option<TrackTable>,
}

/// North distance n(t) = ∫V cos ψ dt and longitude ℓ(t) = ∫V sin ψ/(R cos λ) dt, λ = λ₀ + n/R,
/// at nodes no farther apart than [`TRACK_NODE_S`] that include every breakpoint of the
/// speed and turn profiles (the integrands are analytic between them); between nodes the
/// same 8-point Gauss–Legendre step that built the table continues from the node below.
#[derive(Debug, Clone, PartialEq)]
struct TrackTable {
    t_s: Vec<f64>,
    north_m: Vec<f64>,
    lon_rad: Vec<f64>,
}

/// Largest spacing of the track table's nodes (s); less when the heading turns faster than
/// 0.5 rad per second, so that ψ changes by at most 0.5 rad over a Gauss–Legendre step.
pub const TRACK_NODE_S: f64 = 1.0;

/// Nodes and weights of 8-point Gauss–Legendre quadrature on [−1, 1] (exact to degree 15).
const GAUSS_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_27),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_361_96),
    (0.183_434_642_495_649_8, 0.362_683_783_378_361_96),
    (0.525_532_409_916_329, 0.313_706_645_877_887_27),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// The deck motion law of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckMotion {
    pub pitch: Signal,
    pub roll: Signal,
    pub heave: Signal,
    /// Heading ψ (rad), constant; with a recorded heading, its value at t = 0.
    pub heading_rad: f64,
    /// A recorded heading (rad) against time; `None`: ψ = `heading_rad` throughout.
    pub heading: Option<Signal>,
    /// Pitch, roll and heave evaluated together when they share frequencies (built from the
    /// three signals; the per-step path).
    pub bank: Option<Bank>,
    pub speed: SpeedProfile,
    /// Turns of the vehicle (`vehicle.profile` with turn rates); `None` when it goes straight.
    pub turn: Option<Turn>,
    /// The curved, rotating Earth; `None` when the vehicle never moves and the Earth does not
    /// rotate (the level frame is then the inertial world for all t).
    pub earth: Option<Earth>,
    /// Gimbal centre above the rolling centre, along the deck normal (m).
    pub offset_m: f64,
}

impl DeckMotion {
    /// The deck's motion (`deck`) on the vehicle's track (`vehicle`) over the Earth, for a run
    /// of `duration_s` (the turning track's table spans it).
    pub fn new(deck: &Deck, vehicle: &Vehicle, duration_s: f64) -> DeckMotion {
        let parts = &deck.harmonics;
        let signal = |f: &dyn Fn(&crate::config::harmonic::MotionHarmonic) -> (f64, f64),
                      column: Column,
                      scale: f64| Signal {
            harmonics: parts
                .iter()
                .map(|h| {
                    let (amplitude, phase_rad) = f(h);
                    Harmonic { amplitude, freq_rad_s: h.frequency_rad_s, phase_rad }
                })
                .collect(),
            recorded: Signal::recorded_column(&deck.recorded, column, scale),
        };
        let heading = deck.recorded.as_ref().filter(|r| r.heading_deg.is_some()).map(|_| Signal {
            harmonics: Vec::new(),
            recorded: Signal::recorded_column(&deck.recorded, Column::Heading, rad(1.0)),
        });
        DeckMotion {
            pitch: signal(
                &|h| (rad(h.pitch_amplitude_deg), rad(h.pitch_phase_deg)),
                Column::Pitch,
                rad(1.0),
            ),
            roll: signal(
                &|h| (rad(h.roll_amplitude_deg), rad(h.roll_phase_deg)),
                Column::Roll,
                rad(1.0),
            ),
            heave: signal(&|h| (h.heave_amplitude_m, rad(h.heave_phase_deg)), Column::Heave, 1.0),
            heading_rad: heading.as_ref().map_or(rad(deck.heading_deg), |h| h.eval(0.0).0),
            heading,
            bank: None,
            speed: vehicle.speed_profile(),
            turn: None,
            offset_m: deck.offset_m,
            earth: None,
        }
        .with_earth(vehicle)
        .with_turn(vehicle, duration_s)
        .with_bank()
    }

    /// The deck motion of a resolved scenario: [`DeckMotion::new`] of its deck, vehicle and
    /// duration.
    pub fn of(r: &Resolved) -> DeckMotion {
        DeckMotion::new(&r.deck, &r.vehicle, r.span.duration_s)
    }

    fn with_turn(mut self, v: &Vehicle, duration_s: f64) -> DeckMotion {
        if !v.turns() {
            return self;
        }
        let coordinated = v.bank == BankMode::Coordinated;
        self.turn = Some(Turn { profile: v.turn_profile(), coordinated, table: None });
        if self.earth.is_some() {
            let table = self.track_table(duration_s);
            if let Some(t) = self.turn.as_mut() {
                t.table = Some(table);
            }
        }
        self
    }

    /// Speed, acceleration along the track and [ψ, ψ̇, ψ̈, ψ⃛] (ψ absolute) at `t`.
    #[inline]
    fn course(&self, t: f64) -> (f64, f64, [f64; 4]) {
        let (_, v, a) = self.speed.eval(t);
        let mut psi = match &self.turn {
            Some(turn) => turn.profile.eval(t),
            None => [0.0; 4],
        };
        psi[0] += self.heading_rad;
        (v, a, psi)
    }

    /// The deck's roll from the turn, φ_b, φ̇_b, φ̈_b (zero unless coordinated).
    #[inline]
    pub fn bank_at(&self, t: f64) -> (f64, f64, f64) {
        match &self.turn {
            Some(turn) if turn.coordinated => {
                let (v, a, psi) = self.course(t);
                coordinated_bank(v, a, &psi)
            }
            _ => (0.0, 0.0, 0.0),
        }
    }

    /// From (t_a, n_a, ℓ_a) to t_b along the track: n by 8-point Gauss–Legendre of V cos ψ; ℓ
    /// by the same nodes of V sin ψ/(R cos λ), with λ = λ₀ + n/R from the cubic Hermite of n
    /// through both ends (its error ~h⁴·n⁗/384, below 1e-11 m for h = 1 s).
    fn track_step(&self, (t_a, n_a, lon_a): (f64, f64, f64), t_b: f64) -> (f64, f64) {
        let e = self.earth.as_ref().expect("track needs the Earth");
        let h = t_b - t_a;
        let ndot = |t: f64| {
            let (v, _, psi) = self.course(t);
            v * psi[0].cos()
        };
        let mut nodes = [(0.0, 0.0, 0.0); 8];
        let mut n_b = n_a;
        for (j, &(x, w)) in GAUSS_8.iter().enumerate() {
            let tau = t_a + 0.5 * h * (1.0 + x);
            let (v, _, psi) = self.course(tau);
            let (sp, cp) = psi[0].sin_cos();
            nodes[j] = (x, v * sp, w);
            n_b += 0.5 * h * w * v * cp;
        }
        let (d_a, d_b) = (ndot(t_a), ndot(t_b));
        let mut lon_b = lon_a;
        for &(x, v_sin, w) in &nodes {
            let u = 0.5 * (1.0 + x);
            let (h00, h10, h01, h11) = (
                (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u),
                u * (1.0 - u) * (1.0 - u),
                u * u * (3.0 - 2.0 * u),
                u * u * (u - 1.0),
            );
            let n = h00 * n_a + h10 * h * d_a + h01 * n_b + h11 * h * d_b;
            let lat = e.lat0_rad + n / e.radius_m;
            lon_b += 0.5 * h * w * v_sin / (e.radius_m * lat.cos());
        }
        (n_b, lon_b)
    }

    /// The track table from 0 to `duration_s` (and one node beyond).
    fn track_table(&self, duration_s: f64) -> TrackTable {
        let fastest = self.turn.as_ref().map_or(0.0, |t| {
            let mut r: f64 = 0.0;
            for b in t.profile.breakpoints() {
                r = r.max(t.profile.eval(b)[1].abs());
            }
            r
        });
        let spacing = TRACK_NODE_S / (fastest / 0.5).max(1.0);
        let mut cuts: Vec<f64> = self.turn.as_ref().map_or(Vec::new(), |t| t.profile.breakpoints());
        cuts.extend(self.speed.segments.iter().map(|&(t, _)| t));
        cuts.retain(|&t| t > 0.0 && t < duration_s);
        cuts.push(duration_s);
        cuts.sort_by(f64::total_cmp);
        let mut tab = TrackTable { t_s: vec![0.0], north_m: vec![0.0], lon_rad: vec![0.0] };
        let mut from = 0.0;
        for &cut in &cuts {
            let n = ((cut - from) / spacing).ceil().max(1.0) as usize;
            for i in 1..=n {
                let t = if i == n { cut } else { from + (cut - from) * i as f64 / n as f64 };
                let k = tab.t_s.len() - 1;
                let (nb, lb) = self.track_step((tab.t_s[k], tab.north_m[k], tab.lon_rad[k]), t);
                tab.t_s.push(t);
                tab.north_m.push(nb);
                tab.lon_rad.push(lb);
            }
            from = cut;
        }
        tab
    }

    /// North distance and longitude at `t` from the table: from the node at or below `t` in
    /// steps no longer than the table's last spacing.
    fn tracked(&self, tab: &TrackTable, t: f64) -> (f64, f64) {
        let k = tab.t_s.partition_point(|&x| x <= t).saturating_sub(1);
        let mut at = (tab.t_s[k], tab.north_m[k], tab.lon_rad[k]);
        while t - at.0 > TRACK_NODE_S {
            let next = at.0 + TRACK_NODE_S;
            let (n, l) = self.track_step(at, next);
            at = (next, n, l);
        }
        self.track_step(at, t)
    }

    /// The track at `t` of a vehicle that turns (curved Earth).
    fn track_turning(&self, tab: &TrackTable, t: f64) -> Track {
        let e = self.earth.as_ref().expect("track needs the Earth");
        let (n, lon) = self.tracked(tab, t);
        let (v, a, psi) = self.course(t);
        let (sp, cp) = psi[0].sin_cos();
        let r = e.radius_m;
        let lat = e.lat0_rad + n / r;
        let (sl, cl) = lat.sin_cos();
        let lat_d = v * cp / r;
        // d/dt(V cos ψ) = a cos ψ − V ψ̇ sin ψ; d/dt(V sin ψ/cos λ) adds V sin ψ·sin λ·λ̇/cos²λ.
        let lat_dd = (a * cp - v * psi[1] * sp) / r;
        let lon_d = v * sp / (r * cl);
        let lon_dd = (a * sp + v * psi[1] * cp) / (r * cl) + v * sp * sl * lat_d / (r * cl * cl);
        Track { t, lat, lat_d, lat_dd, lon, lon_d, lon_dd }
    }

    fn with_bank(mut self) -> DeckMotion {
        // One harmonic keeps the plain path (bit for bit as before); several share trig.
        if self.pitch.harmonics.len() > 1 {
            self.bank = Bank::new([&self.pitch, &self.roll, &self.heave]);
        }
        self
    }

    /// (value, rate, acceleration) of pitch, roll and heave at `t`. With a coordinated turn the roll includes the bank ([`DeckMotion::bank_at`]).
    #[inline]
    pub fn coordinates(&self, t: f64) -> [(f64, f64, f64); 3] {
        let mut c = match &self.bank {
            Some(b) => b.eval(t),
            None => [self.pitch.eval(t), self.roll.eval(t), self.heave.eval(t)],
        };
        if self.turn.is_some() {
            let (b, bd, bdd) = self.bank_at(t);
            c[1] = (c[1].0 + b, c[1].1 + bd, c[1].2 + bdd);
        }
        c
    }

    fn with_earth(mut self, v: &Vehicle) -> DeckMotion {
        if self.speed.moves() || v.earth_rotation {
            self.earth = Some(Earth::new(
                EARTH_RADIUS_M,
                G_M_S2,
                if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 },
                rad(v.latitude_deg),
            ));
        }
        self
    }

    /// The motion sampled at `rate_hz` from 0 to at least `duration_s` as the CSV that
    /// `motion.file` reads: `t_s,pitch_deg,roll_deg,heave_m` (and `heading_deg` when the
    /// heading is recorded or the vehicle turns; the roll then includes the bank), numbers in
    /// shortest round-trip form. A turning vehicle's file is the deck's attitude only: replayed,
    /// it turns the deck in place, without the track's accelerations.
    /// `comment` (if any) goes first, as a `#` line.
    pub fn csv(&self, duration_s: f64, rate_hz: f64, comment: Option<&str>) -> String {
        let n = (duration_s * rate_hz).ceil() as usize;
        let with_heading = self.heading.is_some() || self.turn.is_some();
        let mut out = comment.map(|c| format!("# {c}\n")).unwrap_or_default();
        out += if with_heading {
            "t_s,pitch_deg,roll_deg,heave_m,heading_deg\n"
        } else {
            "t_s,pitch_deg,roll_deg,heave_m\n"
        };
        for i in 0..=n {
            let t = i as f64 / rate_hz;
            let d = crate::base::units::deg;
            // Signal by signal, as the file was always written (the shared-trig path of
            // `coordinates` differs in the last bit); the bank only when the vehicle turns.
            let roll = if self.turn.is_some() {
                self.roll.eval(t).0 + self.bank_at(t).0
            } else {
                self.roll.eval(t).0
            };
            out += &format!("{t},{},{},{}", d(self.pitch.eval(t).0), d(roll), self.heave.eval(t).0);
            if with_heading {
                out += &format!(",{}", d(self.heading_at(t).0));
            }
            out.push('\n');
        }
        out
    }

    /// Whether the motion comes from a recorded file (its frequencies are then unknown).
    pub fn is_recorded(&self) -> bool {
        self.pitch.recorded.is_some()
    }

    /// Heading ψ, ψ̇, ψ̈ at `t` (rad, rad/s, rad/s²).
    #[inline]
    pub fn heading_at(&self, t: f64) -> (f64, f64, f64) {
        if let Some(turn) = &self.turn {
            let [psi, r, rd, _] = turn.profile.eval(t);
            return (self.heading_rad + psi, r, rd);
        }
        match &self.heading {
            None => (self.heading_rad, 0.0, 0.0),
            Some(h) => h.eval(t),
        }
    }

    /// The distinct frequencies of the deck's motion (rad/s), in the order first given; empty
    /// for a still deck. One harmonic: `[σ]`.
    pub fn frequencies_rad_s(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for sig in [&self.pitch, &self.roll, &self.heave] {
            for h in &sig.harmonics {
                if h.amplitude > 0.0
                    && h.freq_rad_s > 0.0
                    && !out.iter().any(|&w| same_frequency(w, h.freq_rad_s))
                {
                    out.push(h.freq_rad_s);
                }
            }
        }
        out
    }

    /// The period over which the whole motion repeats (s): 2π/σ for one harmonic, the
    /// common period of several ([`common_period_s`]); `None` for a still deck.
    pub fn period_s(&self) -> Option<f64> {
        common_period_s(&self.frequencies_rad_s())
    }

    /// True North speed of the rolling centre over the ground at `t` (m/s).
    pub fn north_speed_m_s(&self, t: f64) -> f64 {
        self.speed.eval(t).1 * self.heading_at(t).0.cos()
    }

    /// North acceleration of the rolling centre along its track at `t` (m/s², flat-Earth
    /// kinematics): d/dt(V cos ψ) = a cos ψ − V ψ̇ sin ψ.
    pub fn north_accel_m_s2(&self, t: f64) -> f64 {
        let (v, a, psi) = self.course(t);
        a * psi[0].cos() - v * psi[1] * psi[0].sin()
    }

    /// Desired deck joint state at time `t`.
    pub fn joints(&self, t: f64) -> DeckState {
        self.joints_and_gravity(t).0
    }

    /// Desired deck joint state and MuJoCo's gravity vector at `t`, sharing the level frame.
    pub fn joints_and_gravity(&self, t: f64) -> (DeckState, Vector3<f64>) {
        match &self.earth {
            None => (self.joints_flat(t), Level::default().gravity_m_s2),
            Some(e) => {
                let level = e.level(&self.track(t));
                (self.joints_earth(&level, t), level.gravity_m_s2)
            }
        }
    }

    /// Attitude of the deck relative to the level frame, `Rz(−ψ)·Rx(θ)·Ry(φ)`, at `t`.
    pub fn relative_attitude(&self, t: f64) -> Rotation3<f64> {
        let [(th, _, _), (ph, _, _), _] = self.coordinates(t);
        deck_rotation(self.heading_at(t).0, th, ph)
    }

    /// The level frame at `t`: identity on a still, flat world.
    pub fn level(&self, t: f64) -> Level {
        match &self.earth {
            None => Level::default(),
            Some(e) => e.level(&self.track(t)),
        }
    }

    /// Latitude, longitude change and their rates along the track at `t` (rhumb line at ψ).
    fn track(&self, t: f64) -> Track {
        if let Some(tab) = self.turn.as_ref().and_then(|t| t.table.as_ref()) {
            return self.track_turning(tab, t);
        }
        let e = self.earth.as_ref().expect("track needs the Earth");
        let (d, v, a) = self.speed.eval(t);
        let (sp, cp) = self.heading_rad.sin_cos();
        let r = e.radius_m;
        let lat = e.lat0_rad + d * cp / r;
        let lat_d = v * cp / r;
        let lat_dd = a * cp / r;
        let cl = lat.cos();
        // Longitude: ℓ̇ = V sinψ / (R cos λ); for cos ψ ≠ 0 the rhumb line integrates in closed form.
        let lon = if sp == 0.0 {
            0.0
        } else if cp.abs() > 1e-12 {
            let merc = |l: f64| (std::f64::consts::FRAC_PI_4 + 0.5 * l).tan().ln();
            sp / cp * (merc(lat) - merc(e.lat0_rad))
        } else {
            d * sp / (r * cl)
        };
        let lon_d = v * sp / (r * cl);
        let lon_dd = a * sp / (r * cl) + v * sp * lat.sin() * lat_d / (r * cl * cl);
        Track { t, lat, lat_d, lat_dd, lon, lon_d, lon_dd }
    }

    /// On the curved (rotating) Earth: slides from the closed-form inertial trajectory of the
    /// rolling centre; hinges from the composed attitude `R = R_level·R_rel` decomposed into
    /// the chain's angles q, with `q̇ = J⁻¹ω` and `q̈ = J⁻¹(ω̇ − J̇q̇)`, J the chain's axes in
    /// the world, ω and ω̇ the deck's angular velocity and acceleration in closed form.
    fn joints_earth(&self, level: &Level, t: f64) -> DeckState {
        let mut s = DeckState::default();
        let [(th, thd, thdd), (ph, phd, phdd), (z, zd, zdd)] = self.coordinates(t);
        let up = level.r_level * Vector3::z();
        let p = level.position_m + up * z;
        let v = level.velocity_m_s + up * zd + level.up_rate * z;
        // h·d²(Up)/dt² (~h·1e-8 m/s²) is left out.
        let a = level.acceleration_m_s2 + up * zdd + level.up_rate * (2.0 * zd);
        for k in 0..3 {
            s.q[EAST + k] = p[k];
            s.qd[EAST + k] = v[k];
            s.qdd[EAST + k] = a[k];
        }
        let (psi, psid, psidd) = self.heading_at(t);
        let q_rel = [psi, th, ph];
        let (w_rel, wd_rel) = chain_rates(&q_rel, &[psid, thd, phd], &[psidd, thdd, phdd]);
        let r_rel = deck_rotation(q_rel[0], q_rel[1], q_rel[2]);
        let r = level.r_level * r_rel;
        let w_rel_w = level.r_level * w_rel;
        let w = level.omega_rad_s + w_rel_w;
        let wd =
            level.omega_dot_rad_s2 + level.omega_rad_s.cross(&w_rel_w) + level.r_level * wd_rel;
        let mut q = chain_angles(&r);
        // The yaw hinge turns without bound as the vehicle turns: keep its angle continuous,
        // next to the heading relative to the level frame (the level frame's own yaw is small).
        // Only then: a straight course keeps the angle atan2 gives, bit for bit.
        if self.turn.is_some() {
            q[0] = psi + crate::base::units::wrap_pi(q[0] - psi);
        }
        let j = chain_jacobian(&q);
        let j_inv = j.try_inverse().expect("hinge chain away from pitch = ±90°");
        let qd = j_inv * w;
        let qdd = j_inv * (wd - chain_jdot_qd(&j, &[qd.x, qd.y, qd.z]));
        for k in 0..3 {
            s.q[YAW + k] = q[k];
            s.qd[YAW + k] = qd[k];
            s.qdd[YAW + k] = qdd[k];
        }
        s
    }

    fn joints_flat(&self, t: f64) -> DeckState {
        let mut s = DeckState::default();
        let [(th, thd, thdd), (ph, phd, phdd), (z, zd, zdd)] = self.coordinates(t);
        // Track along the heading (flat-Earth translation of the rolling centre).
        // The flat world holds only vehicles that stay in place (a moving one is on the
        // curved Earth), so the track is the start point; the heading may still turn.
        let (d, v, a) = self.speed.eval(t);
        let (se, ce) = self.heading_rad.sin_cos();
        s.q[EAST] = d * se;
        s.qd[EAST] = v * se;
        s.qdd[EAST] = a * se;
        s.q[NORTH] = d * ce;
        s.qd[NORTH] = v * ce;
        s.qdd[NORTH] = a * ce;
        s.q[UP] = z;
        s.qd[UP] = zd;
        s.qdd[UP] = zdd;
        let (psi, psid, psidd) = self.heading_at(t);
        s.q[YAW] = psi;
        s.qd[YAW] = psid;
        s.qdd[YAW] = psidd;
        s.q[PITCH] = th;
        s.qd[PITCH] = thd;
        s.qdd[PITCH] = thdd;
        s.q[ROLL] = ph;
        s.qd[ROLL] = phd;
        s.qdd[ROLL] = phdd;
        s
    }
}

/// Frequencies equal to 1e-9 relative: one component of the motion.
pub fn same_frequency(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Largest multiple of the slowest period searched for a common period.
pub const MAX_PERIOD_MULTIPLE: u32 = 1024;

/// The shortest T = m·2π/ω_min (m ≤ [`MAX_PERIOD_MULTIPLE`]) over which every frequency
/// completes a whole number of cycles (to 1e-6 of a cycle), so that every product of two
/// components (at ω_i ± ω_j) also averages out over T. Frequencies without such a common
/// period (incommensurate, or a ratio with a denominator above the bound) give the slowest
/// period 2π/ω_min: the drift fit then relies on the fitted harmonics to keep the others
/// from leaking into the slope (see `drift::fit_frequencies`). `None` when empty.
pub fn common_period_s(freqs_rad_s: &[f64]) -> Option<f64> {
    let w_min = freqs_rad_s.iter().copied().fold(f64::INFINITY, f64::min);
    if !(w_min.is_finite() && w_min > 0.0) {
        return None;
    }
    let base = 2.0 * std::f64::consts::PI / w_min;
    for m in 1..=MAX_PERIOD_MULTIPLE {
        let t = base * m as f64;
        let whole = freqs_rad_s.iter().all(|&w| {
            let cycles = w * t / (2.0 * std::f64::consts::PI);
            (cycles - cycles.round()).abs() < 1e-6
        });
        if whole {
            return Some(t);
        }
    }
    Some(base)
}

/// Deck attitude `Rz(−ψ)·Rx(θ)·Ry(φ)` from the three hinge angles of the chain.
pub fn deck_rotation(yaw: f64, pitch: f64, roll: f64) -> Rotation3<f64> {
    let (sa, ca) = yaw.sin_cos();
    let (sb, cb) = pitch.sin_cos();
    let (sc, cc) = roll.sin_cos();
    let rz = Matrix3::new(ca, sa, 0.0, -sa, ca, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cb, -sb, 0.0, sb, cb);
    let ry = Matrix3::new(cc, 0.0, sc, 0.0, 1.0, 0.0, -sc, 0.0, cc);
    Rotation3::from_matrix_unchecked(rz * rx * ry)
}

/// Angular velocity of the deck in the world frame for hinge angles and rates of the chain.
pub fn deck_angular_velocity(q: &[f64; N_DECK], qd: &[f64; N_DECK]) -> Vector3<f64> {
    let r_yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), -q[YAW]);
    let r_pitch = r_yaw * Rotation3::from_axis_angle(&Vector3::x_axis(), q[PITCH]);
    -Vector3::z() * qd[YAW] + r_yaw * Vector3::x() * qd[PITCH] + r_pitch * Vector3::y() * qd[ROLL]
}

/// Position of the gimbal centre relative to the world origin for the deck joints' angles q:
/// p = p_rc + R(q)·(0, 0, z_c); the position only, no rates.
pub fn gimbal_centre_position(q: &[f64; N_DECK], offset_m: f64) -> Vector3<f64> {
    Vector3::new(q[EAST], q[NORTH], q[UP])
        + deck_rotation(q[YAW], q[PITCH], q[ROLL]) * Vector3::new(0.0, 0.0, offset_m)
}

/// The chain's joint axes in the world for angles q = (yaw, pitch, roll): columns
/// `−ẑ`, `Rz(−a)·x̂`, `Rz(−a)·Rx(b)·ŷ` (ω = J·q̇).
pub fn chain_jacobian(q: &[f64; 3]) -> Matrix3<f64> {
    // Rz(−a)·x̂ = (cos a, −sin a, 0); Rz(−a)·Rx(b)·ŷ = (sin a cos b, cos a cos b, sin b).
    let (sa, ca) = q[0].sin_cos();
    let (sb, cb) = q[1].sin_cos();
    Matrix3::from_columns(&[
        -Vector3::z(),
        Vector3::new(ca, -sa, 0.0),
        Vector3::new(sa * cb, ca * cb, sb),
    ])
}

/// J̇·q̇ of the chain (J from [`chain_jacobian`]): the pitch axis turns with the yaw rate, the
/// roll axis with yaw + pitch.
pub fn chain_jdot_qd(j: &Matrix3<f64>, qd: &[f64; 3]) -> Vector3<f64> {
    let (j1, j2, j3) =
        (j.column(0).into_owned(), j.column(1).into_owned(), j.column(2).into_owned());
    let w_yaw = j1 * qd[0];
    let w_pitch = w_yaw + j2 * qd[1];
    w_yaw.cross(&j2) * qd[1] + w_pitch.cross(&j3) * qd[2]
}

/// Angular velocity and acceleration (world) of the chain's last body.
pub fn chain_rates(q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let j = chain_jacobian(q);
    let qd_v = Vector3::new(qd[0], qd[1], qd[2]);
    let qdd_v = Vector3::new(qdd[0], qdd[1], qdd[2]);
    (j * qd_v, j * qdd_v + chain_jdot_qd(&j, qd))
}

/// Angles (yaw, pitch, roll) of the hinge chain for a world attitude `R = Rz(−a)·Rx(b)·Ry(c)`:
/// the third row of R is (−cos b sin c, sin b, cos b cos c), the second column
/// (sin a cos b, cos a cos b, sin b).
pub fn chain_angles(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let b = m[(2, 1)].clamp(-1.0, 1.0).asin();
    let c = (-m[(2, 0)]).atan2(m[(2, 2)]);
    let a = m[(0, 1)].atan2(m[(1, 1)]);
    [a, b, c]
}

/// The spherical Earth the vehicle moves on, in MuJoCo's inertial world. At t = 0 the world
/// frame is the level frame (ENU) at the start point, the Earth's centre at (0, 0, −R).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Earth {
    pub radius_m: f64,
    /// Plumb-line gravity magnitude at rest on the Earth (m/s²).
    pub g_m_s2: f64,
    /// Earth's rotation rate (0 when off).
    pub omega_rad_s: f64,
    pub lat0_rad: f64,
    /// Earth frame → world at t = 0 (rows: East, North, Up at the start point).
    m0: Matrix3<f64>,
    /// Start point in the Earth frame (m).
    p0_e: Vector3<f64>,
}

/// Position on the track: latitude, longitude from the start, and rates.
#[derive(Debug, Clone, Copy)]
struct Track {
    t: f64,
    lat: f64,
    lat_d: f64,
    lat_dd: f64,
    lon: f64,
    lon_d: f64,
    lon_dd: f64,
}

/// The level frame at one instant, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Columns: East, North, Up of the local level frame.
    pub r_level: Rotation3<f64>,
    /// Gravity to set in MuJoCo (m/s²): plumb line −g·Up plus the centripetal acceleration of
    /// an Earth-fixed point, so that at rest on the rotating Earth the specific force is g·Up.
    pub gravity_m_s2: Vector3<f64>,
    /// Rolling centre relative to its start (m), velocity, acceleration (inertial).
    pub position_m: Vector3<f64>,
    pub velocity_m_s: Vector3<f64>,
    pub acceleration_m_s2: Vector3<f64>,
    /// d(Up)/dt (1/s).
    pub up_rate: Vector3<f64>,
    /// Angular velocity of the level frame (world, rad/s) and its derivative (rad/s²).
    pub omega_rad_s: Vector3<f64>,
    pub omega_dot_rad_s2: Vector3<f64>,
}

impl Default for Level {
    fn default() -> Self {
        Level {
            r_level: Rotation3::identity(),
            gravity_m_s2: Vector3::new(0.0, 0.0, -G_M_S2),
            position_m: Vector3::zeros(),
            velocity_m_s: Vector3::zeros(),
            acceleration_m_s2: Vector3::zeros(),
            up_rate: Vector3::zeros(),
            omega_rad_s: Vector3::zeros(),
            omega_dot_rad_s2: Vector3::zeros(),
        }
    }
}

impl Earth {
    /// Earth-frame unit vectors (East, North, Up) at latitude λ and longitude ℓ.
    fn enu(lat: f64, lon: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (sl, cl) = lat.sin_cos();
        let (so, co) = lon.sin_cos();
        (
            Vector3::new(-so, co, 0.0),
            Vector3::new(-sl * co, -sl * so, cl),
            Vector3::new(cl * co, cl * so, sl),
        )
    }

    pub fn new(radius_m: f64, g_m_s2: f64, omega_rad_s: f64, lat0_rad: f64) -> Earth {
        let (e, n, u) = Self::enu(lat0_rad, 0.0);
        let m0 = Matrix3::from_rows(&[e.transpose(), n.transpose(), u.transpose()]);
        Earth { radius_m, g_m_s2, omega_rad_s, lat0_rad, m0, p0_e: u * radius_m }
    }

    fn level(&self, k: &Track) -> Level {
        let r = self.radius_m;
        let (e, n, u) = Self::enu(k.lat, k.lon);
        let cl = k.lat.cos();
        let sl = k.lat.sin();
        let (so, co) = k.lon.sin_cos();
        // P_E = R·u(λ, ℓ); u_λ = n, u_ℓ = cos λ·e, u_λλ = −u, u_λℓ = −sin λ·e,
        // u_ℓℓ = −cos λ·(cos ℓ, sin ℓ, 0).
        let p_e = u * r;
        let pd_e = (n * k.lat_d + e * (cl * k.lon_d)) * r;
        let u_ll = Vector3::new(-cl * co, -cl * so, 0.0);
        let pdd_e = (-u * k.lat_d.powi(2) - e * (2.0 * sl * k.lat_d * k.lon_d)
            + u_ll * k.lon_d.powi(2)
            + n * k.lat_dd
            + e * (cl * k.lon_dd))
            * r;
        let w = Vector3::new(0.0, 0.0, self.omega_rad_s);
        let (sw, cw) = (self.omega_rad_s * k.t).sin_cos();
        let rot = Rotation3::from_matrix_unchecked(Matrix3::new(
            cw, -sw, 0.0, sw, cw, 0.0, 0.0, 0.0, 1.0,
        ));
        let m0 = self.m0;
        let to_world = |v: Vector3<f64>| m0 * (rot * v);
        let p0_e = self.p0_e;
        let centripetal = w.cross(&w.cross(&p_e));
        let r_level =
            Rotation3::from_matrix_unchecked(m0 * rot.matrix() * Matrix3::from_columns(&[e, n, u]));
        Level {
            r_level,
            gravity_m_s2: to_world(-u * self.g_m_s2 + centripetal),
            // Difference taken in the Earth frame (rotated) to keep it small and exact at t = 0.
            position_m: m0 * (rot * p_e - p0_e),
            velocity_m_s: to_world(w.cross(&p_e) + pd_e),
            acceleration_m_s2: to_world(centripetal + w.cross(&pd_e) * 2.0 + pdd_e),
            up_rate: to_world(w.cross(&u) + n * k.lat_d + e * (cl * k.lon_d)),
            // Level frame relative to the Earth turns at ℓ̇ about the pole and −λ̇ about East:
            // ω_L = Ω + ℓ̇·ẑ − λ̇·e; d/dt in the world adds Ω × (·), and ė = −(cos ℓ, sin ℓ, 0)·ℓ̇.
            omega_rad_s: to_world(w + Vector3::z() * k.lon_d - e * k.lat_d),
            omega_dot_rad_s2: to_world(
                w.cross(&(Vector3::z() * k.lon_d - e * k.lat_d)) + Vector3::z() * k.lon_dd
                    - e * k.lat_dd
                    + Vector3::new(co, so, 0.0) * (k.lat_d * k.lon_d),
            ),
        }
    }
}

#[cfg(test)]
mod tests;
