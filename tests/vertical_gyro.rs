//! The vertical gyro's closed forms against real MuJoCo stepping models/vertical_gyro.xml
//! (docs/vertical-gyro.md): the deck driven as the rig drives it (the exact drive, gravity
//! turning with the level frame), the erection law closed around the case through its sensor
//! and torquers (`instruments::vertical_gyro::plant`), at points the closed forms were not
//! derived at. Each tolerance is about 3× the difference measured, the reason beside it.

use gyro_rig::base::profile::TurnProfile;
use gyro_rig::base::units::{EARTH_RATE_RAD_S, rad};
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::vertical_gyro::erection::{Erection, Law, rad_s_from_deg_per_min};
use gyro_rig::instruments::vertical_gyro::keys::Vertical;
use gyro_rig::instruments::vertical_gyro::plant::{Settings, VgPlant};
use gyro_rig::instruments::vertical_gyro::theory::acceleration::{
    Acceleration, acceleration_error,
};
use gyro_rig::instruments::vertical_gyro::theory::rolling::{Swing, steady_on_swing};
use gyro_rig::instruments::vertical_gyro::theory::simplified::initial_lean;
use gyro_rig::instruments::vertical_gyro::theory::straight::{Leg, erection_time_s, steady_lean};
use gyro_rig::instruments::vertical_gyro::theory::turn::{TURN_ANGLES_DEG, Turn, turn_errors};
use gyro_rig::motion::DeckMotion;
use nalgebra::Complex;

/// The timestep of these runs: 1/260 s, ω_n·dt = 0.48 for the 125 rad/s nutation, inside the
/// rig's bound of 0.5 (the erection's rates are 1e-3 rad/s and slower).
const DT: f64 = 1.0 / 260.0;

/// A deck from the directional gyro's scenario keys for `[sim]`, `[motion]`, `[vehicle]`.
fn deck(toml: &str) -> (DeckMotion, Settings) {
    let text = format!("[sim]\ntimestep_s = {DT}\nduration_s = 2000.0\n{toml}");
    let s = Scenario::from_toml(&text, "vertical-gyro test", &[]).expect("scenario");
    let r = s.resolve();
    let settings = Settings {
        model_path: None,
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    };
    (DeckMotion::of(&r), settings)
}

const STILL: &str = "[motion]\npitch_amplitude_deg = 0.0\nroll_amplitude_deg = 0.0\n";

/// What the multibody run shows, every `record_s`.
#[derive(Debug, Default)]
struct Trace {
    t_s: Vec<f64>,
    /// Indicated minus true pitch and roll (rad).
    pitch_error_rad: Vec<f64>,
    roll_error_rad: Vec<f64>,
    /// The spin axis' tilt from the vertical (rad).
    tilt_rad: Vec<f64>,
}

impl Trace {
    /// The sample at `t` (the trace is recorded on a grid that holds it).
    fn at(&self, t: f64) -> usize {
        self.t_s.partition_point(|&x| x < t - 1e-9).min(self.t_s.len() - 1)
    }

    /// The first time the tilt falls to `within` (linear between samples).
    fn first_within(&self, within: f64) -> Option<f64> {
        (1..self.t_s.len()).find(|&k| self.tilt_rad[k] <= within).map(|k| {
            let (a, b) = (self.tilt_rad[k - 1], self.tilt_rad[k]);
            self.t_s[k - 1] + (self.t_s[k] - self.t_s[k - 1]) * (a - within) / (a - b)
        })
    }

    /// Mean pitch and roll error over [from, end].
    fn mean_from(&self, from: f64) -> (f64, f64) {
        let k = self.at(from);
        let n = (self.t_s.len() - k) as f64;
        (
            self.pitch_error_rad[k..].iter().sum::<f64>() / n,
            self.roll_error_rad[k..].iter().sum::<f64>() / n,
        )
    }
}

/// Steps the plant over the motion with the erection law from the lean `lean0` (level frame);
/// indicated minus true pitch and roll from the gimbal angles against the deck's attitude in
/// the level frame.
fn multibody(
    motion: &DeckMotion,
    s: &Settings,
    e: &Erection,
    lean0: Complex<f64>,
    duration_s: f64,
    record_s: f64,
) -> (Trace, VgPlant) {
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
        tr.tilt_rad.push(plant.lean(&motion.level(t)).norm());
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
    (tr, plant)
}

fn law(l: Law, rate_deg_min: f64, tau_s: f64) -> Erection {
    let mut e = Erection::new(l);
    e.rate_rad_s = rad_s_from_deg_per_min(rate_deg_min);
    e.time_constant_s = tau_s;
    e
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Erection to within 1° from 5–8° on a still deck, both laws, fast erection, at rest and at
/// 45° N on the turning Earth: the multibody erection time against the closed form.
#[test]
fn erection_time_matches_its_closed_form() {
    let mut worst: f64 = 0.0;
    for (l, rate, tau, tilt, az, fast, lat) in [
        (Law::ConstantRate, 2.2, 0.0, 5.0, 0.0, 0.0, 0.0),
        (Law::ConstantRate, 3.3, 0.0, 8.0, 200.0, 15.0, 45.0),
        (Law::Proportional, 0.0, 95.0, 5.0, 60.0, 0.0, 0.0),
        (Law::Proportional, 0.0, 140.0, 7.0, 300.0, 20.0, 45.0),
    ] {
        let (m, s) = deck(&format!(
            "{STILL}[vehicle]\nlatitude_deg = {lat}\nearth_rotation = {}\n",
            lat != 0.0
        ));
        let mut e = law(l, rate, tau);
        e.fast_erect_s = fast;
        let leg =
            Leg::straight(0.0, 0.0, rad(lat), if lat != 0.0 { EARTH_RATE_RAD_S } else { 0.0 });
        let w0 = initial_lean(rad(tilt), rad(az), 0.0);
        let cf = erection_time_s(&e, w0, &leg, rad(1.0)).unwrap().expect("erects");
        let (tr, _) = multibody(&m, &s, &e, w0, cf + 2.0, 0.05);
        let mb = tr.first_within(rad(1.0)).expect("the multibody gyro erects");
        println!(
            "{l:?} from {tilt}° fast {fast} s at {lat}°: multibody {mb:.4} s, closed form {cf:.4} s ({:.2e})",
            rel(mb, cf)
        );
        worst = worst.max(rel(mb, cf));
    }
    // Measured: 1.1e-6 and 8.5e-6 for the relay; 2.9e-4 and 6.4e-4 for the proportional law,
    // whose multibody gyro erects a little faster.
    assert!(worst < 2e-3, "{worst}");
}

/// The steady tilt on a still deck at 45° N from the Earth's rate, both laws: the multibody
/// lean at the end against X + D′/a and the dead band's edge.
#[test]
fn steady_tilt_matches_its_closed_form() {
    let (m, s) = deck(&format!("{STILL}[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n"));
    let leg = Leg::straight(0.0, 0.0, rad(45.0), EARTH_RATE_RAD_S);
    let mut worst: f64 = 0.0;
    for (l, dur) in [(Law::Proportional, 500.0), (Law::ConstantRate, 250.0)] {
        let e = law(l, 2.5, 40.0);
        let cf = steady_lean(&e, Complex::new(0.0, 0.0), &leg).unwrap();
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), dur, 0.05);
        // The mean over the last 50 s: the relay chatters on the dead band's edge.
        let (p, r) = tr.mean_from(dur - 50.0);
        let mb = Complex::new(-r, p);
        let err = (mb - cf).norm() / cf.norm();
        println!("{l:?}: multibody lean {mb:.6e}, closed form {cf:.6e} ({err:.2e})");
        worst = worst.max(err);
    }
    // Measured: 5.7e-5 (proportional), 1.3e-3 (the relay's mean on its edge).
    assert!(worst < 4e-3, "{worst}");
}

/// A coordinated turn from 20 s at constant speed, and its closed form's description with the
/// roll bearing's drag c_o/H of the plant.
fn turn_case(v: f64, rate_deg_s: f64, extra: &str) -> (DeckMotion, Settings, Turn) {
    let (t0, ramp) = (20.0, 5.0);
    let t1 = t0 + 360.0 / rate_deg_s.abs();
    let (m, s) = deck(&format!(
        "{STILL}[vehicle]\nspeed_m_s = {v}\nbank = \"coordinated\"\nprofile = [{{ t_s = {t0}, turn_rate_deg_s = {rate_deg_s} }}, {{ t_s = {t1}, turn_rate_deg_s = 0.0 }}]\n{extra}"
    ));
    let plant = VgPlant::new(&s).unwrap();
    let turn = Turn {
        speed_m_s: v,
        heading0_rad: 0.0,
        profile: TurnProfile::new(&[(t0, rad(rate_deg_s)), (t1, 0.0)], ramp),
        start_s: t0,
        end_s: t1,
        rate_rad_s: rad(rate_deg_s),
        ramp_s: ramp,
        lat_rad: 0.0,
        earth_rate_rad_s: 0.0,
        coordinated: true,
        offset_m: s.offset_m,
        // The model's two bearings are alike (5e-5 N·m·s/rad).
        bearing_drag: 0.5
            * (plant.params.outer_damping_n_m_s_rad + plant.params.inner_damping_n_m_s_rad)
            / plant.params.h_n_m_s,
    };
    (m, s, turn)
}

/// The turn errors after 90°, 180°, 270° and 360°: a standard-rate turn at 3 °/s and 60 m/s
/// (bank 17.8°) and a left turn at 2.4 °/s and 45 m/s, both laws, the relay with the turn-rate
/// cut-out, the proportional law with the specific-force cut-out.
#[test]
fn turn_errors_match_their_closed_forms() {
    let mut worst: f64 = 0.0;
    for (l, p, v, r, cut_r, cut_g) in [
        (Law::ConstantRate, 2.5, 60.0, 3.0, None, None),
        (Law::ConstantRate, 3.2, 45.0, -2.4, None, None),
        (Law::ConstantRate, 2.5, 60.0, 3.0, Some(0.5), None),
        (Law::Proportional, 120.0, 60.0, 3.0, None, None),
        (Law::Proportional, 170.0, 45.0, -2.4, None, Some(0.01)),
    ] {
        let mut e = law(l, p, p);
        e.cutout_turn_rate_rad_s = cut_r.map(rad);
        e.cutout_specific_force_g = cut_g;
        let (m, s, turn) = turn_case(v, r, "");
        let cf = turn_errors(&turn, &e, Complex::new(0.0, 0.0));
        let last = cf.last().unwrap().as_ref().unwrap().t_s;
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), last + 0.5, DT);
        for (k, c) in cf.iter().enumerate() {
            let c = c.as_ref().unwrap();
            let j = tr.at(c.t_s);
            let (mp, mr) = (tr.pitch_error_rad[j], tr.roll_error_rad[j]);
            let scale = c.pitch_error_rad.hypot(c.roll_error_rad);
            let err = (c.pitch_error_rad - mp).hypot(c.roll_error_rad - mr) / scale;
            println!(
                "{l:?} {p} {v} m/s {r} °/s cut {cut_r:?}/{cut_g:?} after {}°: multibody {:.5}°/{:.5}°, closed form {:.5}°/{:.5}° ({err:.2e})",
                TURN_ANGLES_DEG[k],
                mp.to_degrees(),
                mr.to_degrees(),
                c.pitch_error_rad.to_degrees(),
                c.roll_error_rad.to_degrees()
            );
            worst = worst.max(err);
        }
    }
    // Measured: at most 7.1e-3 of the error's size (the relay after 360°, where the error is
    // small); the bearings' drag is in the closed form (without it 2.3e-2).
    assert!(worst < 0.02, "{worst}");
}

/// The acceleration error at the end of 0 → 60 m/s in 30 s and of 0 → 45 m/s in 18 s, both
/// laws, the second with the specific-force cut-out.
#[test]
fn acceleration_error_matches_its_closed_form() {
    let mut worst: f64 = 0.0;
    for (l, p, a, len, cut) in [
        (Law::ConstantRate, 2.5, 2.0, 30.0, None),
        (Law::Proportional, 120.0, 2.0, 30.0, None),
        (Law::ConstantRate, 4.1, 2.5, 18.0, Some(0.02)),
        (Law::Proportional, 75.0, 2.5, 18.0, None),
    ] {
        let mut e = law(l, p, p);
        e.cutout_specific_force_g = cut;
        let t0 = 10.0;
        let (m, s) = deck(&format!(
            "{STILL}[vehicle]\nprofile = [{{ t_s = {t0}, accel_m_s2 = {a} }}, {{ t_s = {}, accel_m_s2 = 0.0 }}]\n",
            t0 + len
        ));
        let acc = Acceleration {
            heading_rad: 0.0,
            speed0_m_s: 0.0,
            accel_m_s2: a,
            start_s: t0,
            end_s: t0 + len,
            lat_rad: 0.0,
            earth_rate_rad_s: 0.0,
        };
        let cf = acceleration_error(&acc, &e, Complex::new(0.0, 0.0)).unwrap();
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), t0 + len, 0.1);
        let mb = *tr.pitch_error_rad.last().unwrap();
        println!(
            "{l:?} {p} a {a} for {len} s cut {cut:?}: multibody {:.6}°, closed form {:.6}° ({:.2e})",
            mb.to_degrees(),
            cf.pitch_error_rad.to_degrees(),
            rel(mb, cf.pitch_error_rad)
        );
        worst = worst.max(rel(mb, cf.pitch_error_rad));
    }
    // Measured: 1.9e-6, 7.6e-5, 2.2e-6, 1.1e-4.
    assert!(worst < 3e-4, "{worst}");
}

/// The steady tilt on the paper's rolling deck (pitch and roll 2.86°, σ = 1 rad/s, the gyro
/// 2 m above the rolling centre) at 45° N: in phase and in quadrature, both laws.
#[test]
fn rolling_tilt_matches_its_closed_form() {
    let mut worst: f64 = 0.0;
    for (l, p, phase, dur) in [
        (Law::ConstantRate, 2.5, 0.0, 300.0),
        (Law::ConstantRate, 2.5, 90.0, 300.0),
        (Law::Proportional, 60.0, 0.0, 600.0),
    ] {
        let e = law(l, p, p);
        let (m, s) = deck(&format!(
            "[motion]\npitch_amplitude_deg = 2.8647890\nroll_amplitude_deg = 2.8647890\nfrequency_rad_s = 1.0\nroll_phase_deg = {phase}\noffset_m = 2.0\n[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n"
        ));
        let leg = Leg::straight(0.0, 0.0, rad(45.0), EARTH_RATE_RAD_S);
        let swing = Swing::of(&m, &e, 0.0, 20000).unwrap();
        let cf = steady_on_swing(&e, &swing, leg.drift, leg.vertical_rate_rad_s).unwrap();
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), dur, 0.05);
        let period = 2.0 * std::f64::consts::PI;
        let (mp, mr) = tr.mean_from(dur - 10.0 * period);
        let err = (cf.pitch_error_rad - mp).hypot(cf.roll_error_rad - mr)
            / cf.pitch_error_rad.hypot(cf.roll_error_rad);
        println!(
            "{l:?} {p} Δ {phase}: multibody {:.5}°/{:.5}°, closed form {:.5}°/{:.5}° (τ {:.1} s) ({err:.2e})",
            mp.to_degrees(),
            mr.to_degrees(),
            cf.pitch_error_rad.to_degrees(),
            cf.roll_error_rad.to_degrees(),
            cf.time_constant_s
        );
        worst = worst.max(err);
    }
    // Measured: 5.3e-3 (the relay in phase), 2.0e-3, 6.6e-4.
    assert!(worst < 0.015, "{worst}");
}

/// The constant-rate law's limit cycle on the dead band's edge (still deck, 45° N, the Earth's
/// rate pushing the spin axis out): with the level's 0.2-s lag the relay chatters within
/// 4.3e-5 rad of the edge δ = 1.745e-3 rad (measured over 60–150 s; bound 1.2e-4, 3×); read
/// without a lag it switches with the nutation (20 Hz) and pumps it, and the tilt wanders
/// 6.6e-4 rad off the edge (measured; the test asks for more than 2e-4).
#[test]
fn the_levels_lag_keeps_the_relays_limit_cycle_on_the_edge() {
    let (m, s) = deck(&format!("{STILL}[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n"));
    let mut off = Vec::new();
    for lag in [0.2, 0.0] {
        let mut e = law(Law::ConstantRate, 2.5, 0.0);
        e.level_time_constant_s = lag;
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), 150.0, 0.01);
        let k = tr.at(60.0);
        let worst =
            tr.tilt_rad[k..].iter().map(|x| (x - e.dead_band_rad).abs()).fold(0.0, f64::max);
        println!("lag {lag} s: largest distance from the edge {worst:.3e} rad");
        off.push(worst);
    }
    assert!(off[0] < 1.2e-4, "{}", off[0]);
    assert!(off[1] > 2e-4, "{}", off[1]);
}

/// A staged scenario of the vertical gyro (src/instruments/vertical_gyro/scenarios/): its deck
/// as the rig reads it (the file less `instrument` and `[vertical]`, which the rig does not
/// know yet) and its `[vertical]` keys, checked.
fn staged(name: &str) -> (DeckMotion, Settings, gyro_rig::config::resolve::Resolved, Vertical) {
    let path = format!(
        "{}/src/instruments/vertical_gyro/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut table: toml::Table = text.parse().unwrap();
    assert_eq!(
        table.remove("instrument").and_then(|v| v.as_str().map(String::from)).as_deref(),
        Some("vertical-gyro"),
        "{path}"
    );
    let vertical: Vertical = table
        .remove("vertical")
        .expect("a [vertical] table")
        .try_into()
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    vertical.validate().unwrap_or_else(|e| panic!("{path}: {e}"));
    let s = Scenario::from_toml(&toml::to_string(&table).unwrap(), &path, &[])
        .unwrap_or_else(|e| panic!("{path}: {e:?}"));
    let r = s.resolve();
    let settings = Settings {
        model_path: None,
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    };
    (DeckMotion::of(&r), settings, r, vertical)
}

/// Every staged scenario loads: its deck as a rig scenario, its `[vertical]` keys in range, and
/// the plant takes its erection system (the nutation checks).
#[test]
fn staged_scenarios_load() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/instruments/vertical_gyro/scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let (_, s, _, v) = staged(p.file_stem().unwrap().to_str().unwrap());
            let plant = VgPlant::new(&s).unwrap();
            plant
                .check_erection(&v.erection())
                .unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
            n += 1;
        }
    }
    assert_eq!(n, 6, "the six staged scenarios");
}
