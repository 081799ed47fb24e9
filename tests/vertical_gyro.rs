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

/// A built-in scenario of the vertical gyro (scenarios/vertical-*.toml), loaded and checked as
/// the rig loads it: its deck, the plant's settings and its `[vertical]` keys.
fn staged(name: &str) -> (DeckMotion, Settings, gyro_rig::config::resolve::Resolved, Vertical) {
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let s = gyro_rig::instruments::checked(
        Scenario::load(std::path::Path::new(&path), &[]).unwrap_or_else(|e| panic!("{path}: {e}")),
    )
    .unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(s.instrument.as_deref(), Some("vertical-gyro"), "{path}");
    let vertical = Vertical::of(&s).unwrap_or_else(|e| panic!("{path}: {e}"));
    let r = s.resolve();
    let settings = Settings {
        model_path: None,
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    };
    (DeckMotion::of(&r), settings, r, vertical)
}

/// Every scenario of the vertical gyro loads: its deck as a rig scenario, its `[vertical]` keys
/// in range, and the plant takes its erection system (the nutation checks).
#[test]
fn its_scenarios_load() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
        if p.extension().is_some_and(|x| x == "toml") && stem.starts_with("vertical-") {
            let (_, s, _, v) = staged(&stem);
            let plant = VgPlant::new(&s).unwrap();
            plant
                .check_erection(&v.erection())
                .unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
            n += 1;
        }
    }
    assert_eq!(n, 6, "the six scenarios of the vertical gyro");
}

/// A built-in scenario of the vertical gyro with overrides, as the command line loads it
/// (through the registry's check of its instrument and its `[vertical]`).
fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    gyro_rig::instruments::checked(Scenario::load(std::path::Path::new(&path), &sets).unwrap())
        .unwrap()
}

/// A run through the registry, as `rig run` makes it: its summary JSON.
fn run_json(s: &Scenario, o: &gyro_rig::instrument::RunOptions) -> serde_json::Value {
    let out = gyro_rig::instruments::run(s, o).expect("the run");
    assert!(!out.summary.head().diverged, "{:?}", out.summary.head().divergence_reason);
    out.summary.value()
}

fn at(v: &serde_json::Value, path: &str) -> f64 {
    gyro_rig::instrument::summary::field(v, path).unwrap_or_else(|| panic!("no {path}"))
}

/// `rig run` of a turn no test above was set at (a left turn at 3.5 °/s and 50 m/s, the relay
/// at 3 °/min, 20° N on the turning Earth, the turn-rate cut-out off): the summary's four
/// errors each against `turn.analytic` (the pipeline's closed forms from the resolved
/// scenario). ~0.9 s of CPU (150 s at 1/260 s).
#[test]
fn the_pipeline_measures_a_turn_as_its_closed_form_says() {
    let s = scenario(
        "vertical-turn-360-3dps",
        &[
            "sim.duration_s=150",
            "vehicle.speed_m_s=50",
            "vehicle.latitude_deg=20",
            "vehicle.earth_rotation=true",
            "vehicle.profile=[{t_s=20.0, turn_rate_deg_s=-3.5}, {t_s=123.0, turn_rate_deg_s=0.0}]",
            "vertical.erection_rate_deg_per_min=3.0",
        ],
    );
    let v = run_json(&s, &Default::default());
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let (mp, mr) = (
            at(&v, &format!("turn.pitch_error_deg.{k}")),
            at(&v, &format!("turn.roll_error_deg.{k}")),
        );
        let cp = at(&v, &format!("turn.analytic.pitch_error_deg.{k}"));
        let cr = at(&v, &format!("turn.analytic.roll_error_deg.{k}"));
        let err = (mp - cp).hypot(mr - cr) / cp.hypot(cr);
        println!(
            "after {}°: multibody {mp:.5}°/{mr:.5}°, closed form {cp:.5}°/{cr:.5}° ({err:.2e})",
            90 * (k + 1)
        );
        worst = worst.max(err);
    }
    // Measured 1.7e-3 (after 360°, where the error is smallest).
    assert!(worst < 6e-3, "{worst}");
}

/// `rig compare` of an acceleration no test above was set at (0 → 37.5 m/s at 1.5 m/s² over
/// 25 s, heading 120°, the proportional law at τ = 100 s): closed form, small-angle equations
/// and multibody run agree on the false nose-up; the erection-time closed form from 6° on the
/// proportional law against the same run's summary. ~0.4 s of CPU.
#[test]
fn compare_holds_the_three_models_of_an_acceleration() {
    use gyro_rig::instrument::RunOptions;
    let s = scenario(
        "vertical-acceleration-0-60",
        &[
            "sim.duration_s=45",
            "motion.heading_deg=120",
            "vehicle.profile=[{t_s=10.0, accel_m_s2=1.5}, {t_s=35.0, accel_m_s2=0.0}]",
            "vertical.erection=\"proportional\"",
            "vertical.erection_time_constant_s=100",
        ],
    );
    let it = gyro_rig::instruments::of(&s).unwrap();
    let c = it.compare(&s, &RunOptions::default(), None).unwrap();
    let v: serde_json::Value = serde_json::from_str(&c.json).unwrap();
    let get = |row: &str| v[row]["acceleration.pitch_error_deg"].as_f64().unwrap();
    let (cf, simp, mb) = (get("closed_form"), get("simplified"), get("multibody"));
    println!("{}", c.table);
    println!("false nose-up: closed form {cf:.6}°, simplified {simp:.6}°, multibody {mb:.6}°");
    assert!(cf > 0.5, "a false nose-up: {cf}");
    // Measured 7.4e-5 (multibody) and 6.7e-5 (simplified): the closed form's first-order
    // lag of the level.
    assert!(rel(mb, cf) < 3e-4, "{}", rel(mb, cf));
    assert!(rel(simp, cf) < 3e-4, "{}", rel(simp, cf));
}

/// The erection from 6° with the proportional law and fast erection, and the rolling deck's
/// rectified tilt (roll and pitch 3.4° at 0.8 rad/s, 45° apart, the relay at 1.5 °/min,
/// 30° N): the pipeline's summary against its closed forms. ~1.5 s of CPU.
#[test]
fn the_pipeline_measures_erection_and_a_rolling_deck_as_their_closed_forms_say() {
    let s = scenario(
        "vertical-erection-5deg",
        &[
            "sim.duration_s=150",
            "vertical.erection=\"proportional\"",
            "vertical.erection_time_constant_s=80",
            "vertical.fast_erection_time_constant_s=20",
            "vertical.fast_erect_s=10",
            "vertical.initial_tilt_deg=6",
            "vertical.initial_tilt_azimuth_deg=135",
        ],
    );
    let v = run_json(&s, &Default::default());
    let (mb, cf) = (at(&v, "erection_time_s"), at(&v, "analytic.erection_time_s"));
    println!("erection: multibody {mb:.4} s, closed form {cf:.4} s ({:.2e})", rel(mb, cf));
    // Measured 6.0e-4: the multibody gyro erects a little faster (as above).
    assert!(rel(mb, cf) < 2e-3, "{}", rel(mb, cf));
    let s = scenario(
        "vertical-marine-rolling",
        &[
            "sim.duration_s=420",
            "sim.settle_s=260",
            "motion.pitch_amplitude_deg=3.4",
            "motion.roll_amplitude_deg=3.4",
            "motion.frequency_rad_s=0.8",
            "motion.roll_phase_deg=45",
            "vehicle.latitude_deg=30",
            "vertical.erection_rate_deg_per_min=1.5",
        ],
    );
    let v = run_json(&s, &Default::default());
    let (mb, cf) = (at(&v, "rolling.tilt_deg"), at(&v, "rolling.analytic.tilt_deg"));
    println!("rolling deck: multibody {mb:.5}°, closed form {cf:.5}° ({:.2e})", rel(mb, cf));
    // Measured 6.7e-3: the averaged field's second step (docs/vertical-gyro.md).
    assert!(rel(mb, cf) < 0.02, "{}", rel(mb, cf));
}

/// The front ends that cannot serve it refuse it with the reason, never with another
/// instrument's numbers: a law written for another interface (its law from outside runs in
/// Python, over `rig serve` and in `rig fmu`'s FMU); a `[vertical]` key out
/// of range names the key; `[vertical]` in another instrument's scenario is refused.
#[test]
fn what_it_cannot_serve_is_refused_with_the_reason() {
    use gyro_rig::instrument::{Law, RunOptions};
    let s = scenario("vertical-erection-5deg", &[]);
    let o = RunOptions { law: Some(Law::new("gyro", || Box::new(()))), ..Default::default() };
    let e = gyro_rig::instruments::run(&s, &o).unwrap_err().to_string();
    assert!(e.contains("vertical-gyro") && e.contains("erection rates"), "{e}");
    // `rig fmu` serves it (tests/python/test_fmu_instruments.py runs its FMU).
    assert!(
        gyro_rig::instruments::require(&s, "fmu", "x", gyro_rig::outside::pack::serves).is_ok()
    );
    let path = format!("{}/scenarios/vertical-erection-5deg.toml", env!("CARGO_MANIFEST_DIR"));
    let bad = Scenario::load(std::path::Path::new(&path), &["vertical.dead_band_deg=9".into()]);
    let e = gyro_rig::instruments::checked(bad.unwrap()).unwrap_err().to_string();
    assert!(e.contains("vertical.dead_band_deg = 9") && e.contains("[0, 5]"), "{e}");
    let dg = Scenario::from_toml("[vertical]\ndead_band_deg = 0.2\n", "t", &[]).unwrap();
    let e = gyro_rig::instruments::checked(dg).unwrap_err().to_string();
    assert!(e.contains("the table of instrument = \"vertical-gyro\""), "{e}");
}

/// The recording, read back through rerun's own decoder: the attitude panel's series at the
/// observation rate, the closed forms' points (the acceleration's end), the spin axis seen
/// from above with the apparent vertical, the 3-D scene, the context; and the run's plots.
/// ~0.5 s of CPU.
#[test]
fn the_recording_holds_the_attitude_panel() {
    use gyro_rig::instrument::RunOptions;
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-out/vertical-recording");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let s = scenario("vertical-acceleration-0-60", &["sim.duration_s=45", "sim.record_hz=10"]);
    let o =
        RunOptions { out_dir: Some(dir.clone()), record: true, plots: true, ..Default::default() };
    let v = run_json(&s, &o);
    let rrd = dir.join("vertical-acceleration-0-60.rrd");
    assert_eq!(v["recording"].as_str(), Some(rrd.to_str().unwrap()));
    let c = gyro_rig::output::rerun::read_back(&rrd).expect("the recording decodes");
    let samples = 45 * 10 + 1;
    for e in ["plots/vertical/pitch", "plots/vertical/roll", "plots/vertical/pitch_error/multibody"]
    {
        assert_eq!(c.scalars.get(e).map(Vec::len), Some(samples), "{e}: {:?}", c.scalars.keys());
    }
    let cf = &c.scalars["plots/vertical/pitch_error/closed_form"];
    assert_eq!(cf.len(), 1, "the acceleration's end");
    assert_eq!(cf[0].1[0], at(&v, "acceleration.analytic.pitch_error_deg"));
    assert_eq!(c.points2d.get("lean/plane/spin_axis").map(Vec::len), Some(samples));
    assert_eq!(c.points2d.get("lean/plane/apparent_vertical").map(Vec::len), Some(samples));
    assert!(c.static_entities.iter().any(|e| e.starts_with("rig")), "{:?}", c.static_entities);
    assert!(c.static_entities.contains("context/summary"));
    // The plots: attitude, error, lean, PNG and SVG; the error plot's header carries the
    // summary's false nose-up and its closed form, and draws the closed form's point.
    for f in gyro_rig::instruments::vertical_gyro::plots::KINDS {
        for ext in ["png", "svg"] {
            let path = dir.join(format!("vertical-acceleration-0-60-{f}.{ext}"));
            let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            assert!(len > 10_000, "{}: {len} bytes", path.display());
        }
    }
    let svg = std::fs::read_to_string(dir.join("vertical-acceleration-0-60-error.svg")).unwrap();
    let num = |p: &str| gyro_rig::output::table::num(Some(at(&v, p)));
    let nose_up = format!(
        "false nose-up {}° (closed form {}°",
        num("acceleration.pitch_error_deg"),
        num("acceleration.analytic.pitch_error_deg")
    );
    assert!(svg.contains(&nose_up) && svg.contains("pitch error, closed form"), "{nose_up}");
    let svg = std::fs::read_to_string(dir.join("vertical-acceleration-0-60-lean.svg")).unwrap();
    assert!(svg.contains("apparent vertical") && svg.contains("seen from above"));
}

/// The steady tilt on a steaming deck, at a speed, heading, latitude and erection rate no test
/// above was set at (22 m/s on 130° at 30° N on the turning Earth; the proportional law at
/// τ = 50 s, the relay at 3.5 °/min): the Earth's rate and the transport rate hold the spin axis
/// off the vertical, the multibody lean at the end against the closed form X + D′/a and the
/// dead band's edge. ~3 s of CPU (700 s at 1/260 s).
#[test]
fn steady_tilt_on_a_steaming_deck_matches_its_closed_form() {
    let (v, heading, lat) = (22.0, 130.0, 30.0);
    let (m, s) = deck(&format!(
        "[motion]\npitch_amplitude_deg = 0.0\nroll_amplitude_deg = 0.0\nheading_deg = {heading}\n[vehicle]\nspeed_m_s = {v}\nlatitude_deg = {lat}\nearth_rotation = true\n"
    ));
    let mut worst: f64 = 0.0;
    for (l, dur) in [(Law::Proportional, 450.0), (Law::ConstantRate, 250.0)] {
        let e = law(l, 3.5, 50.0);
        // At the latitude the run ends at (the ship moves 0.03–0.05° South over the run).
        let lat_end = lat
            + (v * dur * rad(heading).cos() / gyro_rig::base::units::EARTH_RADIUS_M).to_degrees();
        let leg = Leg::straight(v, rad(heading), rad(lat_end), EARTH_RATE_RAD_S);
        let cf = steady_lean(&e, Complex::new(0.0, 0.0), &leg).unwrap();
        let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), dur, 0.05);
        // The mean over the last 50 s: the relay chatters on the dead band's edge.
        let (p, r) = tr.mean_from(dur - 50.0);
        // The closed form's lean is in the heading frame (pitch error North of the bow).
        let mb = Complex::new(-r, p);
        let err = (mb - cf).norm() / cf.norm();
        println!("{l:?} steaming: multibody lean {mb:.6e}, closed form {cf:.6e} ({err:.2e})");
        worst = worst.max(err);
    }
    // Measured: 3.6e-4 (proportional), 3.1e-3 (the relay's mean on its edge).
    assert!(worst < 1e-2, "{worst}");
}

/// The cut-out against its closed form at a turn no test above was set at (a right turn at
/// 4 °/s and 70 m/s, bank 26.5°): the relay at 2.8 °/min with the turn-rate cut-out at 1 °/s,
/// the proportional law at τ = 90 s with the specific-force cut-out at 0.03 g. After each of
/// 90°, 180°, 270° and 360° the multibody run's reduction of the error (without minus with
/// the cut-out, pitch and roll) against the closed forms', relative to the error without it.
/// ~2.5 s of CPU (4 runs of 110 s).
#[test]
fn the_cutout_reduces_the_turn_error_as_its_closed_form_says() {
    let mut worst: f64 = 0.0;
    for (l, p, cut_r, cut_g) in
        [(Law::ConstantRate, 2.8, Some(1.0), None), (Law::Proportional, 90.0, None, Some(0.03))]
    {
        let (m, s, turn) = turn_case(70.0, 4.0, "");
        let mut both = Vec::new();
        for cut in [false, true] {
            let mut e = law(l, p, p);
            if cut {
                e.cutout_turn_rate_rad_s = cut_r.map(rad);
                e.cutout_specific_force_g = cut_g;
            }
            let cf = turn_errors(&turn, &e, Complex::new(0.0, 0.0));
            let last = cf.last().unwrap().as_ref().unwrap().t_s;
            let (tr, _) = multibody(&m, &s, &e, Complex::new(0.0, 0.0), last + 0.5, DT);
            let pairs: Vec<(Complex<f64>, Complex<f64>)> = cf
                .iter()
                .map(|c| {
                    let c = c.as_ref().unwrap();
                    let j = tr.at(c.t_s);
                    (
                        Complex::new(tr.pitch_error_rad[j], tr.roll_error_rad[j]),
                        Complex::new(c.pitch_error_rad, c.roll_error_rad),
                    )
                })
                .collect();
            both.push(pairs);
        }
        for k in 0..4 {
            let ((mb0, cf0), (mb1, cf1)) = (both[0][k], both[1][k]);
            let err = ((mb0 - mb1) - (cf0 - cf1)).norm() / cf0.norm();
            println!(
                "{l:?} after {}°: without the cut-out multibody {:.4}°, closed form {:.4}°; with it {:.4}°, {:.4}° (reduction off by {err:.2e} of the error)",
                TURN_ANGLES_DEG[k],
                mb0.norm().to_degrees(),
                cf0.norm().to_degrees(),
                mb1.norm().to_degrees(),
                cf1.norm().to_degrees()
            );
            // Where the closed form says the cut-out helps, the multibody gyro agrees.
            if cf1.norm() < 0.5 * cf0.norm() {
                assert!(mb1.norm() < 0.5 * mb0.norm(), "{l:?} after {}°", TURN_ANGLES_DEG[k]);
            }
            worst = worst.max(err);
        }
    }
    // Measured: at most 4.0e-3 (relay) and 8.1e-3 (proportional, after 360°) of the error
    // without the cut-out; the cut-out leaves 2–13% of it (the relay after 360°: 73%).
    assert!(worst < 0.025, "{worst}");
}

/// Past its validity the rolling deck's closed form is "—" with the reason, the multibody
/// value still measured: a fast relay (20 °/min) on a small roll (1° at 1 rad/s) swings the spin
/// axis as much as the apparent vertical, ε/(σ·A) above 0.2. ~0.2 s of CPU.
#[test]
fn the_rolling_closed_form_says_where_it_does_not_hold() {
    let s = scenario(
        "vertical-marine-rolling",
        &[
            "sim.duration_s=30",
            "sim.settle_s=10",
            "motion.pitch_amplitude_deg=1.0",
            "motion.roll_amplitude_deg=1.0",
            "vertical.erection_rate_deg_per_min=20",
        ],
    );
    let out = gyro_rig::instruments::run(&s, &Default::default()).expect("the run");
    let v = out.summary.value();
    assert!(v["rolling"]["tilt_deg"].as_f64().is_some(), "measured: {}", v["rolling"]);
    let a = &v["rolling"]["analytic"];
    assert!(a["tilt_deg"].is_null(), "{a}");
    let why = a["reason"].as_str().unwrap_or_default();
    assert!(why.contains("averaged field does not hold"), "{why}");
    let table = out.summary.table();
    println!("{table}");
    assert!(table.contains('—') && table.contains("averaged field"), "{table}");
}

/// `rig sweep` of a vertical scenario as a user runs it, into its CSV, JSON and plots: over two
/// keys (the relay's rate 3 and 5 °/min × latitude 0 and 60° N, erection from 5° without fast
/// erection, the window 80–100 s) and over one (the turn's speed, 50 and 70 m/s). Each point's
/// multibody erection time and turn errors against their closed forms; where the window
/// starts before the gyro has erected (3 °/min: 80.3 s) the steady tilt's closed form is
/// absent, elsewhere within the relay's chatter of it. ~3.5 s of CPU (4 × 100 s and 2 × 160 s).
#[test]
fn sweeps_tabulate_multibody_simplified_and_closed_form() {
    use gyro_rig::tools::sweep::SweepResult;
    let dir =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-out/vertical-sweep");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = |out: &str, args: &[&str]| -> SweepResult {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_rig"))
            .current_dir(&dir)
            .args(["sweep", "--jobs", "1", "--out", out])
            .args(args)
            .output()
            .expect("rig starts");
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        println!("{text}");
        assert!(text.contains("steady tilt (deg)") && text.contains("closed form"), "{text}");
        for f in ["sweep.csv", "sweep.json"] {
            assert!(dir.join(out).join(f).exists(), "{out}/{f}");
        }
        SweepResult::read(&dir.join(out)).unwrap()
    };
    let two = sweep(
        "two",
        &[
            "--scenario",
            "vertical-erection-5deg",
            "--set",
            "vertical.fast_erect_s=0",
            "--set",
            "sim.duration_s=100",
            "--set",
            "sim.settle_s=80",
            "--set",
            "vehicle.earth_rotation=true",
            "--param",
            "vertical.erection_rate_deg_per_min",
            "--values",
            "3,5",
            "--param",
            "vehicle.latitude_deg",
            "--values",
            "0,60",
        ],
    );
    for ext in ["png", "svg"] {
        let f = dir.join(format!("two/sweep-steady-tilt-multibody.{ext}"));
        assert!(std::fs::metadata(&f).map(|m| m.len()).unwrap_or(0) > 10_000, "{}", f.display());
    }
    let header = two.csv().lines().next().unwrap().to_string();
    for c in gyro_rig::instruments::vertical_gyro::part::SWEEP_COLUMN_NAMES {
        assert!(header.contains(c), "{c} in {header}");
    }
    assert_eq!(two.rows.len(), 4);
    let (mut worst_erection, mut worst_tilt): (f64, f64) = (0.0, 0.0);
    for row in &two.rows {
        assert_eq!(row.status, "ok", "{row:?}");
        let get = |c: &str| row.get(c).unwrap_or_else(|| panic!("point {}: no {c}", row.index));
        let (mb, cf) = (get("erection_time_s"), get("analytic.erection_time_s"));
        worst_erection = worst_erection.max(rel(mb, cf));
        assert!(row.get("simplified.steady_tilt_deg").is_some());
        // Rows 0 and 1 erect at 3 °/min: 80.3 s, after the window's start.
        match (row.index < 2, row.get("analytic.steady_tilt_deg")) {
            (true, None) => {}
            (false, Some(cf)) => worst_tilt = worst_tilt.max(rel(get("steady_tilt_deg"), cf)),
            (early, cf) => panic!("point {}: erects late {early}, closed form {cf:?}", row.index),
        }
    }
    println!("erection {worst_erection:.2e}, steady tilt {worst_tilt:.2e}");
    // Measured 1.3e-4 (the summary's 20-Hz samples, linear between them).
    assert!(worst_erection < 4e-4, "{worst_erection}");
    // Measured 8.6e-3: the relay's chatter about the dead band's edge over a 20-s window.
    assert!(worst_tilt < 0.025, "{worst_tilt}");

    let one = sweep(
        "one",
        &[
            "--scenario",
            "vertical-turn-360-3dps",
            "--set",
            "sim.duration_s=160",
            "--param",
            "vehicle.speed_m_s",
            "--values",
            "50,70",
        ],
    );
    let mut worst: f64 = 0.0;
    for row in &one.rows {
        assert_eq!(row.status, "ok", "{row:?}");
        for c in ["turn.pitch_error_deg.1", "turn.roll_error_deg.0"] {
            let (mb, cf) =
                (row.get(c).unwrap(), row.get(&c.replace("turn.", "turn.analytic.")).unwrap());
            let simp = row.get(&format!("simplified.{c}")).unwrap();
            println!(
                "point {} {c}: multibody {mb:.5}, simplified {simp:.5}, closed form {cf:.5}",
                row.index
            );
            worst = worst.max(rel(mb, cf));
        }
    }
    // Measured 2.3e-4 (the bank's under-read at 70 m/s); the small-angle equations, without the
    // bearings' drag, 1–2% off.
    assert!(worst < 7e-4, "{worst}");
}
