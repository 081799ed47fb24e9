//! The vehicle's track over the Earth: its course (speed and heading), the coordinated bank of
//! a turn, and the latitude and longitude along a straight (rhumb-line, closed form) or turning
//! (tabulated Gauss–Legendre) track.

use super::DeckMotion;
use super::earth::Track;
use super::received::ReceivedMotion;
use crate::base::profile::{TurnProfile, coordinated_bank};
use crate::config::resolve::{BankMode, Vehicle};

/// A vehicle that turns along its track: the heading follows the turn-rate profile, the deck
/// may bank with the turn, and on the curved Earth the track is integrated along the heading.
#[derive(Debug, Clone, PartialEq)]
pub struct Turn {
    pub profile: TurnProfile,
    /// The deck rolls by the coordinated bank atan(V·ψ̇/g) (`vehicle.bank = "coordinated"`).
    pub coordinated: bool,
    /// The track's North distance and longitude at nodes (curved Earth only).
    pub(super) table: Option<TrackTable>,
}

/// North distance n(t) = ∫V cos ψ dt and longitude ℓ(t) = ∫V sin ψ/(R cos λ) dt, λ = λ₀ + n/R,
/// at nodes no farther apart than [`TRACK_NODE_S`] that include every breakpoint of the
/// speed and turn profiles (the integrands are analytic between them); between nodes the
/// same 8-point Gauss–Legendre step that built the table continues from the node below.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct TrackTable {
    t_s: Vec<f64>,
    north_m: Vec<f64>,
    lon_rad: Vec<f64>,
}

/// Largest spacing of the track table's nodes (s); less when the heading turns faster than
/// 0.5 rad per second, so that ψ changes by at most 0.5 rad over a Gauss–Legendre step.
pub const TRACK_NODE_S: f64 = 1.0;

/// Nodes and weights of 8-point Gauss–Legendre quadrature on [−1, 1] (exact to degree 15).
pub(super) const GAUSS_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_27),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_361_96),
    (0.183_434_642_495_649_8, 0.362_683_783_378_361_96),
    (0.525_532_409_916_329, 0.313_706_645_877_887_27),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

impl DeckMotion {
    pub(super) fn with_turn(mut self, v: &Vehicle, duration_s: f64) -> DeckMotion {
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
    pub(super) fn course(&self, t: f64) -> (f64, f64, [f64; 4]) {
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

    /// Latitude, longitude change and their rates along the track at `t` (rhumb line at ψ).
    pub(super) fn track(&self, t: f64) -> Track {
        if let Some(tab) = self.turn.as_ref().and_then(|t| t.table.as_ref()) {
            return self.track_turning(tab, t);
        }
        if let Some(r) = &self.received {
            return self.track_received(r, t);
        }
        let e = self.earth.as_ref().expect("track needs the Earth");
        let (d, v, a) = self.speed.eval(t);
        let (sp, cp) = self.heading_sin_cos();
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

    /// The track at `t` received from outside: λ = λ₀ + n/R, ℓ̇ = ė/(R cos λ) (ℓ integrated
    /// along the interpolant, [`ReceivedMotion`]), and their rates from n's and e's.
    fn track_received(&self, r: &ReceivedMotion, t: f64) -> Track {
        let e = self.earth.as_ref().expect("track needs the Earth");
        let Some(m) = r.at(t) else {
            return Track {
                t,
                lat: e.lat0_rad,
                lat_d: 0.0,
                lat_dd: 0.0,
                lon: 0.0,
                lon_d: 0.0,
                lon_dd: 0.0,
            };
        };
        let rr = e.radius_m;
        let lat = e.lat0_rad + m.north.0 / rr;
        let (sl, cl) = lat.sin_cos();
        let lat_d = m.north.1 / rr;
        let lat_dd = m.north.2 / rr;
        let lon_d = m.east.1 / (rr * cl);
        let lon_dd = m.east.2 / (rr * cl) + m.east.1 * sl * lat_d / (rr * cl * cl);
        Track { t, lat, lat_d, lat_dd, lon: m.lon_rad, lon_d, lon_dd }
    }
}
