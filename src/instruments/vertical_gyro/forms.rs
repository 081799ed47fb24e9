//! The closed forms of a vertical-gyro run, from its resolved inputs alone (the plant built,
//! not stepped): which manoeuvre the scenario is (a straight leg, a turn, an acceleration, a
//! moving deck), the theory's functions applied to it (`theory::*`, docs/vertical-gyro.md), and
//! for each number either its value or the reason it has none.

use crate::base::units::{EARTH_RATE_RAD_S, deg, rad};
use crate::config::resolve::Resolved;
use crate::instruments::vertical_gyro::erection::Erection;
use crate::instruments::vertical_gyro::keys::Vertical;
use crate::instruments::vertical_gyro::plant::Params;
use crate::instruments::vertical_gyro::theory::acceleration::{Acceleration, acceleration_error};
use crate::instruments::vertical_gyro::theory::rolling::{Swing, steady_on_swing};
use crate::instruments::vertical_gyro::theory::simplified::initial_lean;
use crate::instruments::vertical_gyro::theory::straight::{Leg, erection_time_s, steady_lean};
use crate::instruments::vertical_gyro::theory::turn::{TURN_ANGLES_DEG, Turn, turn_errors};
use crate::motion::DeckMotion;
use nalgebra::Complex;
use serde::Serialize;

/// Samples of the apparent vertical over one period of the deck's motion for the rolling
/// deck's averaged field: 20 000 resolve the paper's 1-rad/s roll at 3 200 per cycle and the
/// rough sea's 64 harmonics (352 s) at 57 per second, against the fastest harmonic's 0.6 rad/s.
pub const SWING_SAMPLES: usize = 20_000;

/// A number beside a measured one: its value, or `null` and the reason.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Form {
    pub value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl Form {
    fn of(r: Result<f64, String>) -> Form {
        match r {
            Ok(v) if v.is_finite() => Form { value: Some(v), reason: None },
            Ok(v) => Form { value: None, reason: Some(format!("not finite ({v})")) },
            Err(why) => Form { value: None, reason: Some(why) },
        }
    }
}

/// The manoeuvre of the vehicle's profile the closed forms know.
#[derive(Debug, Clone, PartialEq)]
pub enum Manoeuvre {
    /// No profile: a still deck or a straight course at constant speed.
    Straight,
    /// One turn at a constant rate from `start_s`, rolled out at `end_s`, at constant speed.
    Turn { start_s: f64, end_s: f64, rate_rad_s: f64 },
    /// One constant acceleration from `start_s` to `end_s`, on a straight course.
    Acceleration { start_s: f64, end_s: f64, accel_m_s2: f64 },
    /// Anything else (said why).
    Other(String),
}

impl Manoeuvre {
    /// The profile read as one of the manoeuvres: a segment that starts it and one that ends
    /// it (rate or acceleration back to 0), never both a turn and an acceleration.
    pub fn of(r: &Resolved) -> Manoeuvre {
        let p = &r.vehicle.profile;
        if p.iter().all(|g| g.accel_m_s2 == 0.0 && g.turn_rate_deg_s == 0.0) {
            return Manoeuvre::Straight;
        }
        match p.as_slice() {
            [a, b] if a.accel_m_s2 == 0.0 && b.accel_m_s2 == 0.0 && b.turn_rate_deg_s == 0.0 => {
                Manoeuvre::Turn { start_s: a.t_s, end_s: b.t_s, rate_rad_s: rad(a.turn_rate_deg_s) }
            }
            [a, b]
                if a.turn_rate_deg_s == 0.0 && b.turn_rate_deg_s == 0.0 && b.accel_m_s2 == 0.0 =>
            {
                Manoeuvre::Acceleration { start_s: a.t_s, end_s: b.t_s, accel_m_s2: a.accel_m_s2 }
            }
            _ => Manoeuvre::Other(
                "the vehicle's profile is not one turn or one acceleration from a straight course (a segment that starts it and one that ends it)"
                    .into(),
            ),
        }
    }
}

/// What the closed forms are computed from.
pub struct Inputs<'a> {
    pub r: &'a Resolved,
    pub v: &'a Vertical,
    pub e: Erection,
    pub params: &'a Params,
    pub motion: &'a DeckMotion,
}

impl Inputs<'_> {
    fn heading_rad(&self) -> f64 {
        rad(self.r.deck.heading_deg)
    }

    fn lat_rad(&self) -> f64 {
        rad(self.r.vehicle.latitude_deg)
    }

    fn earth_rate_rad_s(&self) -> f64 {
        if self.r.vehicle.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 }
    }

    /// The lean at t = 0 in the heading frame: `vertical.initial_tilt_deg` towards
    /// `vertical.initial_tilt_azimuth_deg` from the bow.
    pub fn initial_lean(&self) -> Complex<f64> {
        initial_lean(rad(self.v.initial_tilt_deg), rad(self.v.initial_tilt_azimuth_deg), 0.0)
    }

    /// The same lean in the level frame, as the plant and the simplified model start from it.
    pub fn initial_lean_level(&self) -> Complex<f64> {
        initial_lean(
            rad(self.v.initial_tilt_deg),
            rad(self.v.initial_tilt_azimuth_deg),
            self.heading_rad(),
        )
    }

    /// The straight leg at t = 0.
    fn leg(&self) -> Leg {
        Leg::straight(
            self.r.vehicle.speed_m_s,
            self.heading_rad(),
            self.lat_rad(),
            self.earth_rate_rad_s(),
        )
    }

    fn deck_moves(&self) -> bool {
        self.motion.period_s().is_some() || self.motion.is_recorded()
    }
}

/// The turn's closed forms: after 90°, 180°, 270° and 360°, each error or `null` and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnForms {
    /// When the heading has turned by each of the four angles (s); `null` if it never does.
    pub t_s: [Option<f64>; 4],
    pub pitch_error_deg: [Option<f64>; 4],
    pub roll_error_deg: [Option<f64>; 4],
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reasons: Vec<String>,
}

/// The acceleration's closed form at its end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccelerationForms {
    /// The acceleration's end (s), where the error is taken.
    pub t_s: f64,
    pub pitch_error_deg: Option<f64>,
    /// atan(a/g): where the apparent vertical leans (deg).
    pub apparent_lean_deg: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The rolling deck's closed form: the steady tilt the motion rectifies (averaged field).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollingForms {
    pub tilt_deg: Option<f64>,
    pub pitch_error_deg: Option<f64>,
    pub roll_error_deg: Option<f64>,
    /// The time constant the swing makes of the law along the drift (s).
    pub time_constant_s: Option<f64>,
    /// The gyro's own swing against the apparent vertical's (RMS ratio).
    pub own_swing_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The closed forms of a run's summary (`analytic`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analytic {
    /// Erection from the initial tilt to `vertical.erected_within_deg` on the leg at t = 0 (s).
    pub erection_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub erection_time_reason: Option<String>,
    /// The steady tilt from the vertical (deg): the straight leg's on a still deck, the rolling
    /// deck's averaged field on a moving one.
    pub steady_tilt_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steady_tilt_reason: Option<String>,
    /// The steady tilt's pitch and roll errors (deg).
    pub steady_pitch_error_deg: Option<f64>,
    pub steady_roll_error_deg: Option<f64>,
}

/// Every closed form of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Forms {
    pub analytic: Analytic,
    pub turn: Option<TurnForms>,
    pub acceleration: Option<AccelerationForms>,
    pub rolling: Option<RollingForms>,
}

impl Forms {
    /// The closed forms as (t, deg) points on the pitch and roll error plots: the turn's four,
    /// the acceleration's end (pitch only), the steady errors at the estimation window's ends
    /// `settle_s` and `end_s` (each where it holds).
    pub fn error_points(&self, settle_s: f64, end_s: f64) -> [Vec<(f64, f64)>; 2] {
        let (mut pitch, mut roll) = (Vec::new(), Vec::new());
        if let Some(t) = &self.turn {
            for k in 0..4 {
                if let (Some(at), Some(p), Some(q)) =
                    (t.t_s[k], t.pitch_error_deg[k], t.roll_error_deg[k])
                {
                    pitch.push((at, p));
                    roll.push((at, q));
                }
            }
        }
        if let Some(a) = &self.acceleration
            && let Some(p) = a.pitch_error_deg
        {
            pitch.push((a.t_s, p));
        }
        if let (Some(p), Some(q)) =
            (self.analytic.steady_pitch_error_deg, self.analytic.steady_roll_error_deg)
        {
            for at in [settle_s, end_s] {
                pitch.push((at, p));
                roll.push((at, q));
            }
        }
        [pitch, roll]
    }
}

/// The closed forms of the scenario.
pub fn forms(i: &Inputs) -> Forms {
    let manoeuvre = Manoeuvre::of(i.r);
    let w0 = i.initial_lean();
    let within = rad(i.v.erected_within_deg);
    let leg = i.leg();
    let first_manoeuvre_s = i.r.vehicle.profile.first().map(|g| g.t_s);
    // Erection: on the straight leg at t = 0, over a still deck.
    let erection = if i.deck_moves() {
        Err("the deck moves: the erection's closed form is the still deck's".to_string())
    } else {
        erection_time_s(&i.e, w0, &leg, within).and_then(|t| {
            let t = t.ok_or_else(|| {
                format!("the steady tilt lies beyond {}°: it never erects", i.v.erected_within_deg)
            })?;
            match first_manoeuvre_s {
                Some(m) if t > m => Err(format!(
                    "the manoeuvre starts at {m} s, before the gyro has erected ({t:.1} s on a straight leg)"
                )),
                _ => Ok(t),
            }
        })
    };
    let rolling = i.deck_moves().then(|| rolling(i, &leg));
    // The steady tilt: the still deck's straight leg, or the rolling deck's averaged field;
    // only on a straight course.
    let settle_s = i.r.span.settle_s;
    let steady: Result<(f64, f64), String> = match (&manoeuvre, &rolling) {
        // The window's mean is the steady tilt's only once the gyro has erected.
        (_, None) if erection.as_ref().is_ok_and(|&t| t > settle_s) => Err(format!(
            "the estimation window starts at {settle_s} s, before the gyro has erected ({:.1} s)",
            erection.as_ref().copied().unwrap_or_default()
        )),
        (Manoeuvre::Straight, Some(r)) => match (r.pitch_error_deg, r.roll_error_deg) {
            (Some(p), Some(q)) => Ok((p, q)),
            _ => Err(r.reason.clone().unwrap_or_default()),
        },
        (Manoeuvre::Straight, None) => steady_lean(&i.e, w0, &leg).map(|w| (deg(w.im), deg(-w.re))),
        _ => {
            Err("the vehicle manoeuvres: the steady tilt's closed form is a straight course's"
                .into())
        }
    };
    let analytic = Analytic {
        erection_time_s: erection.as_ref().ok().copied(),
        erection_time_reason: erection.err(),
        steady_tilt_deg: steady.as_ref().ok().map(|(p, q)| p.hypot(*q)),
        steady_pitch_error_deg: steady.as_ref().ok().map(|s| s.0),
        steady_roll_error_deg: steady.as_ref().ok().map(|s| s.1),
        steady_tilt_reason: steady.err(),
    };
    let turn = match manoeuvre {
        Manoeuvre::Turn { start_s, end_s, rate_rad_s } => {
            Some(turn(i, w0, (start_s, end_s, rate_rad_s)))
        }
        _ => None,
    };
    let acceleration = match manoeuvre {
        Manoeuvre::Acceleration { start_s, end_s, accel_m_s2 } => {
            Some(acceleration(i, w0, (start_s, end_s, accel_m_s2)))
        }
        _ => None,
    };
    Forms { analytic, turn, acceleration, rolling }
}

/// The bearings' drag c/H (rad of lean per rad of gimbal turn), the two bearings' mean (the
/// model's are alike; docs/vertical-gyro.md#bearing-drag).
pub fn bearing_drag(p: &Params) -> f64 {
    0.5 * (p.outer_damping_n_m_s_rad + p.inner_damping_n_m_s_rad) / p.h_n_m_s
}

/// The turn as the closed form describes it.
pub fn turn_of(i: &Inputs, (start_s, end_s, rate_rad_s): (f64, f64, f64)) -> Turn {
    Turn {
        speed_m_s: i.r.vehicle.speed_m_s,
        heading0_rad: i.heading_rad(),
        profile: i.r.vehicle.turn_profile(),
        start_s,
        end_s,
        rate_rad_s,
        ramp_s: i.r.vehicle.turn_ramp_s,
        lat_rad: i.lat_rad(),
        earth_rate_rad_s: i.earth_rate_rad_s(),
        coordinated: i.r.vehicle.bank == crate::config::resolve::BankMode::Coordinated,
        offset_m: i.r.plant.offset_m,
        bearing_drag: bearing_drag(i.params),
    }
}

fn turn(i: &Inputs, w0: Complex<f64>, segment: (f64, f64, f64)) -> TurnForms {
    let t = turn_of(i, segment);
    let mut out = TurnForms {
        t_s: [None; 4],
        pitch_error_deg: [None; 4],
        roll_error_deg: [None; 4],
        reasons: Vec::new(),
    };
    let moving = i
        .deck_moves()
        .then(|| "the deck rolls or pitches: the turn's closed form is a calm deck's".to_string());
    for (k, p) in turn_errors(&t, &i.e, w0).into_iter().enumerate() {
        out.t_s[k] = t.time_of_angle(rad(TURN_ANGLES_DEG[k]));
        match (p, &moving) {
            (_, Some(why)) => out.reasons.push(format!("after {}°: {why}", TURN_ANGLES_DEG[k])),
            (Ok(p), None) => {
                out.pitch_error_deg[k] = Some(deg(p.pitch_error_rad));
                out.roll_error_deg[k] = Some(deg(p.roll_error_rad));
            }
            (Err(why), None) => out.reasons.push(format!("after {}°: {why}", TURN_ANGLES_DEG[k])),
        }
    }
    out
}

fn acceleration(
    i: &Inputs,
    w0: Complex<f64>,
    (start_s, end_s, accel_m_s2): (f64, f64, f64),
) -> AccelerationForms {
    let acc = Acceleration {
        heading_rad: i.heading_rad(),
        speed0_m_s: i.r.vehicle.speed_m_s,
        accel_m_s2,
        start_s,
        end_s,
        lat_rad: i.lat_rad(),
        earth_rate_rad_s: i.earth_rate_rad_s(),
    };
    let apparent = deg((accel_m_s2 / crate::base::units::G_M_S2).atan());
    let r = if i.deck_moves() {
        Err("the deck rolls or pitches: the acceleration's closed form is a calm deck's".into())
    } else {
        acceleration_error(&acc, &i.e, w0).map(|a| deg(a.pitch_error_rad))
    };
    let f = Form::of(r);
    AccelerationForms {
        t_s: end_s,
        pitch_error_deg: f.value,
        apparent_lean_deg: apparent,
        reason: f.reason,
    }
}

fn rolling(i: &Inputs, leg: &Leg) -> RollingForms {
    let none = |why: String| RollingForms {
        tilt_deg: None,
        pitch_error_deg: None,
        roll_error_deg: None,
        time_constant_s: None,
        own_swing_ratio: None,
        reason: Some(why),
    };
    if i.r.vehicle.speed_m_s != 0.0 || !i.r.vehicle.profile.is_empty() {
        return none("the rolling deck's closed form is a ship's at rest over the Earth".into());
    }
    let swing = match Swing::of(i.motion, &i.e, 0.0, SWING_SAMPLES) {
        Ok(s) => s,
        Err(why) => return none(why),
    };
    match steady_on_swing(&i.e, &swing, leg.drift, leg.vertical_rate_rad_s) {
        Ok(t) => RollingForms {
            tilt_deg: Some(deg(t.lean.norm())),
            pitch_error_deg: Some(deg(t.pitch_error_rad)),
            roll_error_deg: Some(deg(t.roll_error_rad)),
            time_constant_s: t.time_constant_s.is_finite().then_some(t.time_constant_s),
            own_swing_ratio: Some(t.own_swing_ratio),
            reason: None,
        },
        Err(why) => none(why),
    }
}
