//! The deck's motion law of a scenario: pitch, roll, heave and heading about the rolling centre
//! on the vehicle's track, as the desired joint states of the hinge chain (flat world, or the
//! curved, rotating Earth), its frequencies and its CSV form.

use super::bank::Bank;
use super::chain::{
    SinCos, chain_angles, chain_jacobian_sc, chain_jdot_qd, chain_rates_sc, chain_solve,
    deck_rotation, deck_rotation_sc,
};
use super::earth::{Earth, EarthFrame, Level};
use super::periods::{common_period_s, same_frequency};
use super::received::{MotionSample, ReceivedMotion};
use super::signal::{Column, Harmonic, Signal};
use super::track::Turn;
use super::{DeckState, EAST, NORTH, PITCH, ROLL, SpeedProfile, UP, YAW};
use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, G_M_S2, rad};
use crate::config::resolve::{Deck, Resolved, Vehicle};
use nalgebra::{Rotation3, Vector3};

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
    /// The motion from outside (`motion.source = "inputs"`): the samples received so far,
    /// which replace the signals, the heading and the track; `None`: prescribed.
    pub received: Option<ReceivedMotion>,
    /// (sin, cos) of `heading_rad`, taken once (the track's and the flat world's per-step path).
    heading_sin_cos: (f64, f64),
    /// On the curved Earth, a vehicle that stays in place (no speed, no turn): the level frame in
    /// the Earth's frame, which only the Earth's turn moves, taken once ([`Earth::frame`]).
    pub(super) at_rest: Option<EarthFrame>,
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
        let heading_rad = heading.as_ref().map_or(rad(deck.heading_deg), |h| h.eval(0.0).0);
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
            heading_rad,
            heading_sin_cos: heading_rad.sin_cos(),
            at_rest: None,
            heading,
            bank: None,
            speed: vehicle.speed_profile(),
            turn: None,
            offset_m: deck.offset_m,
            earth: None,
            received: deck
                .inputs
                .map(|at| ReceivedMotion::new(at, rad(vehicle.latitude_deg), EARTH_RADIUS_M)),
        }
        .with_earth(vehicle)
        .with_turn(vehicle, duration_s)
        .with_bank()
        .with_rest()
    }

    /// The deck motion of a resolved scenario: [`DeckMotion::new`] of its deck, vehicle and
    /// duration.
    pub fn of(r: &Resolved) -> DeckMotion {
        DeckMotion::new(&r.deck, &r.vehicle, r.span.duration_s)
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
        if let Some(r) = &self.received {
            return r.at(t).map_or([(0.0, 0.0, 0.0); 3], |m| [m.pitch, m.roll, m.heave]);
        }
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

    /// The level frame of a vehicle at rest on the curved Earth, in the Earth's frame: its track
    /// is the start point at every instant ([`DeckMotion::track`] of a speed that is zero
    /// throughout), so the frame at t = 0 is the frame at every t, bit for bit.
    fn with_rest(mut self) -> DeckMotion {
        let at_rest = self.turn.is_none() && self.received.is_none() && !self.speed.moves();
        if let Some(e) = self.earth.as_ref().filter(|_| at_rest) {
            self.at_rest = Some(e.frame(&self.track(0.0)));
        }
        self
    }

    /// The level frame at `t` on the curved Earth `e`: the vehicle's at rest turned to `t`, or
    /// the frame at the track's point at `t`.
    #[inline]
    fn level_on(&self, e: &Earth, t: f64) -> Level {
        match (&self.at_rest, &self.received) {
            (Some(f), None) => e.turned(t, f),
            _ => e.level(&self.track(t)),
        }
    }

    fn with_earth(mut self, v: &Vehicle) -> DeckMotion {
        // The motion from outside may move the vehicle: its track is on the curved Earth.
        if self.speed.moves() || v.earth_rotation || self.received.is_some() {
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

    /// A sample of the motion from outside, at its communication point (checked: see
    /// [`ReceivedMotion::push`]). An error for a prescribed motion.
    pub fn receive(&mut self, s: MotionSample) -> Result<(), String> {
        match &mut self.received {
            Some(r) => r.push(s),
            None => Err("the deck's motion is prescribed by the scenario: it takes no motion inputs (motion.source = \"inputs\" does)".into()),
        }
    }

    /// Whether the motion comes from a recorded file (its frequencies are then unknown).
    pub fn is_recorded(&self) -> bool {
        self.pitch.recorded.is_some()
    }

    /// (sin, cos) of the constant heading `heading_rad`, as taken when the motion was made.
    #[inline]
    pub(super) fn heading_sin_cos(&self) -> (f64, f64) {
        self.heading_sin_cos
    }

    /// (sin, cos) of the heading ψ that [`DeckMotion::heading_at`] gave: taken once when the
    /// heading is constant (ψ is then `heading_rad`, bit for bit).
    #[inline]
    fn heading_sin_cos_of(&self, psi: f64) -> (f64, f64) {
        let constant = self.received.is_none() && self.turn.is_none() && self.heading.is_none();
        if constant { self.heading_sin_cos } else { psi.sin_cos() }
    }

    /// Heading ψ, ψ̇, ψ̈ at `t` (rad, rad/s, rad/s²).
    #[inline]
    pub fn heading_at(&self, t: f64) -> (f64, f64, f64) {
        if let Some(r) = &self.received {
            return r.at(t).map_or((0.0, 0.0, 0.0), |m| m.heading);
        }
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
        if let Some(r) = &self.received {
            return r.at(t).map_or(0.0, |m| m.north.1);
        }
        self.speed.eval(t).1 * self.heading_at(t).0.cos()
    }

    /// North acceleration of the rolling centre along its track at `t` (m/s², flat-Earth
    /// kinematics): d/dt(V cos ψ) = a cos ψ − V ψ̇ sin ψ.
    pub fn north_accel_m_s2(&self, t: f64) -> f64 {
        if let Some(r) = &self.received {
            return r.at(t).map_or(0.0, |m| m.north.2);
        }
        let (v, a, psi) = self.course(t);
        a * psi[0].cos() - v * psi[1] * psi[0].sin()
    }

    /// Desired deck joint state at time `t`.
    pub fn joints(&self, t: f64) -> DeckState {
        self.joints_and_gravity(t).0
    }

    /// Desired deck joint state and MuJoCo's gravity vector at `t`, sharing the level frame.
    pub fn joints_and_gravity(&self, t: f64) -> (DeckState, Vector3<f64>) {
        let (s, level) = self.joints_and_level(t);
        (s, level.gravity_m_s2)
    }

    /// The deck joints' desired state and the level frame at `t`, from one evaluation of the
    /// track (what the deck drive and an instrument's law share over a step).
    pub fn joints_and_level(&self, t: f64) -> (DeckState, Level) {
        match &self.earth {
            None => (self.joints_flat(t), Level::default()),
            Some(e) => {
                let level = self.level_on(e, t);
                (self.joints_earth(&level, t), level)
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
            Some(e) => self.level_on(e, t),
        }
    }

    /// Latitude along the track at `t` (rad); `None` off the curved Earth.
    pub fn latitude_rad(&self, t: f64) -> Option<f64> {
        self.earth.as_ref().map(|_| self.track(t).lat)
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
        let sc_rel = SinCos { sc: [self.heading_sin_cos_of(psi), th.sin_cos(), ph.sin_cos()] };
        let (w_rel, wd_rel) = chain_rates_sc(&sc_rel, &[psid, thd, phd], &[psidd, thdd, phdd]);
        let r_rel = deck_rotation_sc(&sc_rel);
        let r = level.r_level * r_rel;
        let w_rel_w = level.r_level * w_rel;
        let w = level.omega_rad_s + w_rel_w;
        let wd =
            level.omega_dot_rad_s2 + level.omega_rad_s.cross(&w_rel_w) + level.r_level * wd_rel;
        let mut q = chain_angles(&r);
        // The yaw hinge turns without bound as the vehicle turns: keep its angle continuous,
        // next to the heading relative to the level frame (the level frame's own yaw is small).
        // Only then: a straight course keeps the angle atan2 gives, bit for bit.
        if self.turn.is_some() || self.received.is_some() {
            q[0] = psi + crate::base::units::wrap_pi(q[0] - psi);
        }
        let (yaw, pitch) = (q[0].sin_cos(), q[1].sin_cos());
        let j = chain_jacobian_sc(yaw, pitch);
        let qd = chain_solve(yaw, pitch, &w);
        let qdd = chain_solve(yaw, pitch, &(wd - chain_jdot_qd(&j, &[qd.x, qd.y, qd.z])));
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
        let (se, ce) = self.heading_sin_cos;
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
