//! The vertical gyro's closed forms and its simplified model against real MuJoCo stepping
//! models/vertical_gyro.xml (docs/vertical-gyro.md): the deck driven as the rig drives it, the
//! erection law closed around the case (`instruments::vertical_gyro::plant`).

use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::vertical_gyro::erection::{Erection, Law, rad_s_from_deg_per_min};
use gyro_rig::instruments::vertical_gyro::plant::{Settings, VgPlant};
use gyro_rig::instruments::vertical_gyro::theory::simplified;
use gyro_rig::motion::DeckMotion;
use nalgebra::Complex;

/// A deck (the directional gyro's scenario keys for `[sim]`, `[motion]`, `[vehicle]`).
fn deck(toml: &str) -> (DeckMotion, Settings, f64) {
    let s = Scenario::from_toml(toml, "vertical-gyro test", &[]).expect("scenario");
    let r = s.resolve();
    let settings = Settings {
        model_path: None,
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    };
    (DeckMotion::of(&r), settings, r.span.duration_s)
}

/// What the multibody run shows, every `record_s`.
#[derive(Debug, Default)]
struct Trace {
    t_s: Vec<f64>,
    pitch_error_rad: Vec<f64>,
    roll_error_rad: Vec<f64>,
    lean: Vec<Complex<f64>>,
}

impl Trace {
    fn at(&self, t: f64) -> usize {
        self.t_s
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
            .unwrap()
            .0
    }
}

/// Steps the plant over the motion with the erection law; indicated minus true pitch and roll
/// from the gimbal angles against the deck's attitude in the level frame.
fn multibody(
    motion: &DeckMotion,
    s: &Settings,
    e: &Erection,
    lean0: Complex<f64>,
    duration_s: f64,
    record_s: f64,
) -> Trace {
    let mut plant = VgPlant::new(s).expect("model loads");
    plant.reset(motion, lean0);
    let dt = plant.timestep_s;
    let n = (duration_s / dt).round() as usize;
    let every = ((record_s / dt).round() as usize).max(1);
    let mut tr = Trace::default();
    let observe = |plant: &VgPlant, t: f64, tr: &mut Trace| {
        let (p, r) = plant.indicated();
        let c = motion.coordinates(t);
        tr.t_s.push(t);
        tr.pitch_error_rad.push(p - c[0].0);
        tr.roll_error_rad.push(r - c[1].0);
        tr.lean.push(plant.lean(&motion.level(t)));
    };
    observe(&plant, 0.0, &mut tr);
    for k in 0..n {
        let t = k as f64 * dt;
        let (mid, g) = motion.joints_and_gravity(t + 0.5 * dt);
        plant.set_gravity(&g);
        plant.drive_deck(&mid, 0.5 * dt);
        let turn_rate = motion.heading_at(t + 0.5 * dt).1;
        plant.erect(e, t + 0.5 * dt, &mid, &g, turn_rate);
        plant.step();
        if (k + 1) % every == 0 {
            plant.wrap_spin();
            assert!(plant.healthy(), "diverged at {t}");
            observe(&plant, (k + 1) as f64 * dt, &mut tr);
        }
    }
    tr
}

const STILL: &str = r#"
[sim]
duration_s = 240.0
timestep_s = 0.0033333333333333335
[motion]
pitch_amplitude_deg = 0.0
roll_amplitude_deg = 0.0
"#;

/// Prototype: erection from 5° on a still deck, both laws, multibody against the simplified
/// model; the numbers printed.
#[test]
fn prototype_erection() {
    let (motion, s, dur) = deck(STILL);
    for law in [Law::ConstantRate, Law::Proportional] {
        let e = Erection::new(law);
        let lean0 = simplified::initial_lean(5f64.to_radians(), 0.0, 0.0);
        let mb = multibody(&motion, &s, &e, lean0, dur, 1.0);
        let sm = simplified::run(&motion, &e, lean0, dur, 1.0);
        for t in [0.0, 30.0, 60.0, 96.0, 120.0, 193.0, 240.0] {
            let (a, b) = (mb.at(t), sm.at(t));
            println!(
                "{law:?} t = {t}: multibody pitch {:.6}° roll {:.6}° tilt {:.6}°; simplified pitch {:.6}° roll {:.6}°",
                mb.pitch_error_rad[a].to_degrees(),
                mb.roll_error_rad[a].to_degrees(),
                mb.lean[a].norm().to_degrees(),
                sm.pitch_error_rad[b].to_degrees(),
                sm.roll_error_rad[b].to_degrees()
            );
        }
    }
    let _ = rad_s_from_deg_per_min(1.0);
}

const TURN: &str = r#"
[sim]
duration_s = 200.0
timestep_s = 0.0033333333333333335
[motion]
pitch_amplitude_deg = 0.0
roll_amplitude_deg = 0.0
[vehicle]
speed_m_s = 60.0
bank = "coordinated"
profile = [{ t_s = 20.0, turn_rate_deg_s = 3.0 }, { t_s = 140.0, turn_rate_deg_s = 0.0 }]
"#;

/// Prototype: a 360° coordinated turn at 3 °/s and 60 m/s, both laws.
#[test]
fn prototype_turn() {
    let (motion, s, dur) = deck(TURN);
    for law in [Law::ConstantRate, Law::Proportional] {
        let e = Erection::new(law);
        let mb = multibody(&motion, &s, &e, Complex::new(0.0, 0.0), dur, 0.1);
        let sm = simplified::run(&motion, &e, Complex::new(0.0, 0.0), dur, 0.1);
        for k in 0..=4 {
            let t = 22.5 + 30.0 * k as f64;
            let (a, b) = (mb.at(t), sm.at(t));
            println!(
                "{law:?} after {}°: multibody pitch {:.6}° roll {:.6}°; simplified pitch {:.6}° roll {:.6}°",
                90 * k,
                mb.pitch_error_rad[a].to_degrees(),
                mb.roll_error_rad[a].to_degrees(),
                sm.pitch_error_rad[b].to_degrees(),
                sm.roll_error_rad[b].to_degrees()
            );
        }
    }
}

const ACCEL: &str = r#"
[sim]
duration_s = 60.0
timestep_s = 0.0033333333333333335
[motion]
pitch_amplitude_deg = 0.0
roll_amplitude_deg = 0.0
[vehicle]
profile = [{ t_s = 10.0, accel_m_s2 = 2.0 }, { t_s = 40.0, accel_m_s2 = 0.0 }]
"#;

/// Prototype: 0 → 60 m/s in 30 s, both laws.
#[test]
fn prototype_acceleration() {
    let (motion, s, dur) = deck(ACCEL);
    for law in [Law::ConstantRate, Law::Proportional] {
        let e = Erection::new(law);
        let mb = multibody(&motion, &s, &e, Complex::new(0.0, 0.0), dur, 0.1);
        let sm = simplified::run(&motion, &e, Complex::new(0.0, 0.0), dur, 0.1);
        for t in [10.0, 25.0, 40.0, 60.0] {
            let (a, b) = (mb.at(t), sm.at(t));
            println!(
                "{law:?} t = {t}: multibody pitch {:.6}° roll {:.6}°; simplified pitch {:.6}° roll {:.6}°",
                mb.pitch_error_rad[a].to_degrees(),
                mb.roll_error_rad[a].to_degrees(),
                sm.pitch_error_rad[b].to_degrees(),
                sm.roll_error_rad[b].to_degrees()
            );
        }
    }
}

/// Diagnostic: a straight leg at 60 m/s North without erection.
#[test]
fn prototype_transport() {
    let (motion, s, _) = deck(&TURN.replace(
        "profile = [{ t_s = 20.0, turn_rate_deg_s = 3.0 }, { t_s = 140.0, turn_rate_deg_s = 0.0 }]",
        "",
    ));
    let mut e = Erection::new(Law::Proportional);
    e.time_constant_s = 1e15;
    let mb = multibody(&motion, &s, &e, Complex::new(0.0, 0.0), 30.0, 1.0);
    let sm = simplified::run(&motion, &e, Complex::new(0.0, 0.0), 30.0, 1.0);
    for t in [0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0] {
        let (a, b) = (mb.at(t), sm.at(t));
        println!(
            "t = {t}: multibody pitch {:.4e} lean {:.4e}; simplified pitch {:.4e}, −Vt/R = {:.4e}",
            mb.pitch_error_rad[a],
            mb.lean[a],
            sm.pitch_error_rad[b],
            -60.0 * t / 6.371e6
        );
    }
}
