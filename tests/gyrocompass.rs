//! The gyro-compass (src/compass, docs/gyrocompass.md) against its closed forms, at points the
//! design was not tuned on, and the instrument switch.
//!
//! What each run costs (5 ms steps, ~11 µs a step on the 2-core VM): the reference settling
//! 10 800 s (2.16 M steps), the six steaming runs 1 500 s each, the damped short design
//! 3 000 s twice (at rest at 60° N, and steaming at 45° N).

mod common;

use common::{rel, scenario};
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::gyrocompass::summary::{CompassMeasured, CompassSummary};
use gyro_rig::instruments::gyrocompass::theory::forms::CompassAnalytic;

fn run(s: &Scenario) -> CompassSummary {
    common::compass(s).summary
}

fn compass(s: &CompassSummary) -> (&CompassMeasured, &CompassAnalytic) {
    (&s.measured, &s.analytic)
}

/// The short-period design used away from its tuning: undamped period 600 s at 45° N by the
/// classic formula (P = 10.6 N·m, l = 0.54 m), the liquid's drag 2e-3 N·m·s/rad so that the
/// nutation, which the damping torque grows at D/(2H) = 3.4e-3 /s, decays (c·(A+C)/(2AC) =
/// 1.2e-2 /s).
const SHORT: [&str; 3] = [
    "compass.design_period_s=600",
    "compass.sphere_damping_n_m_s_rad=0.002",
    "sim.timestep_s=0.005",
];

/// The reference case: Schuler-tuned at 45° N, released 10° East, settles on the meridian
/// with the period and damping of the closed forms (the quartic's slow pair: inertias and the
/// liquid's drag included) and its settle point off by the damping error. Two damped periods
/// (10 800 s) give the fit the whole first swing and most of the second.
#[test]
fn reference_settles_on_the_meridian_at_45n() {
    let s = scenario("gyrocompass-settle-45N", &["sim.duration_s=10800", "sim.settle_s=5400"]);
    let sum = run(&s);
    let (m, a) = compass(&sum);
    assert!(!sum.head.diverged, "{:?}", sum.head.divergence_reason);
    let (period, zeta) = (m.period_s.unwrap(), m.damping_ratio.unwrap());
    // The bar is 2 %; measured +0.07 % (the 10° swing's pendulum nonlinearity, the
    // period grows as 1 + α₀²/16 = +0.19 % at the start): 0.25 % is 3× that.
    assert!(rel(period, a.period_s) < 2.5e-3, "period {period} s vs {} s", a.period_s);
    // Measured +0.18 % (the same nonlinearity in the decay): 0.6 %.
    assert!(rel(zeta, a.damping_ratio) < 6e-3, "ζ {zeta} vs {}", a.damping_ratio);
    assert!(rel(a.undamped_period_s, 5063.5) < 2e-3, "Schuler-tuned: {} s", a.undamped_period_s);
    // The fitted settle point: measured −1.5705° against −1.5695° (the damping error, the
    // whole of it at rest): 0.2 % is 3× the 0.06 %.
    let settle = m.settle_heading_error_deg.unwrap();
    assert!(
        rel(settle, a.heading_error_deg) < 2e-3,
        "settle {settle}° vs {}°",
        a.heading_error_deg
    );
    assert!(a.speed_error_deg == 0.0 && a.damping_error_deg < -1.0, "{a:?}");
    // Settling to 1°: the last exceedance of the closed-form swing against the samples' (every
    // 10 s): measured 4040 s against 4042.9 s; one sample interval is the measurement's
    // resolution, and the fitted swing's 0.2 % in σ moves the crossing by ~10 s more.
    let (ts, ta) = (m.settling_time_s.unwrap(), a.settling_time_s.unwrap());
    assert!((ts - ta).abs() <= 20.0, "settling {ts} s vs {ta} s");
}

/// The speed (steaming) error at 20 kn, three latitudes × two courses (000° and 135°), on an
/// undamped short-period compass released on the meridian: it swings about its settle point,
/// which the fit finds. 1 500 s is two periods or more at every latitude (553–792 s).
#[test]
fn steaming_error_at_three_latitudes_and_two_courses() {
    for lat in [30.0, 50.0, 65.0] {
        for course in [0.0, 135.0] {
            let mut sets: Vec<String> = SHORT.iter().map(|s| s.to_string()).collect();
            sets.extend([
                "sim.duration_s=1500".into(),
                "sim.settle_s=0".into(),
                "sim.record_hz=0.5".into(),
                "compass.damping_ratio=0".into(),
                "compass.initial_azimuth_deg=0".into(),
                "vehicle.speed_m_s=10.289".into(),
                format!("vehicle.latitude_deg={lat}"),
                format!("motion.heading_deg={course}"),
            ]);
            let sets: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
            let sum = run(&scenario("gyrocompass-settle-45N", &sets));
            let (m, a) = compass(&sum);
            let settle = m.settle_heading_error_deg.unwrap();
            // The full settle point (speed error and the apparent vertical's lean from the
            // Coriolis and transport accelerations): measured within 0.022 % at all six;
            // 0.07 % is 3× that.
            assert!(
                rel(settle, a.heading_error_deg) < 7e-4,
                "{lat}° {course}°: settle {settle}° vs {}°",
                a.heading_error_deg
            );
            // The classic formula tan δ = V_N/(R·Ω·cos φ + V_E) alone: the 2 %; it
            // leaves out the apparent vertical's lean, 0.16–0.58 % here.
            assert!(
                rel(settle, a.speed_error_deg) < 0.02,
                "{lat}° {course}°: settle {settle}° vs tan δ {}°",
                a.speed_error_deg
            );
        }
    }
}

/// The damped short design steaming North at 20 kn from 45° N, released 2° East: the Coriolis
/// force across its spin axis, f_E·α_s (α_s the settle point, 1.6° off the meridian), tilts
/// the level its pendulum seeks, which lowers the settle tilt the damping error takes
/// (docs/gyrocompass.md#the-apparent-vertical). Without that lean the closed form's tilt was
/// 12.7 % above the multibody's (0.0013951° against 0.0012183°) and its heading error 1.4 %
/// below (1.6115° against 1.6348°); the same run at rest agrees within 0.015 % (tilt). 3 000 s
/// (600 000 steps): the window [2 400, 3 000] s, the swing settled to 1e-4°.
#[test]
fn damped_settle_point_on_a_moving_ship() {
    let mut sets = SHORT.to_vec();
    sets.extend([
        "sim.duration_s=3000",
        "sim.settle_s=2400",
        "sim.record_hz=0.5",
        "vehicle.speed_m_s=10.289",
        "compass.initial_azimuth_deg=2",
    ]);
    let sum = run(&scenario("gyrocompass-settle-45N", &sets));
    let (m, a) = compass(&sum);
    // Measured: the tilt 0.00121829° against 0.00121754° (+0.06 %), the heading error
    // 1.63480° against 1.63493° (−0.008 %): 0.2 % and 0.03 % are about 3× each.
    assert!(rel(m.settle_tilt_deg.unwrap(), a.settle_tilt_deg) < 2e-3, "{m:?} {a:?}");
    assert!(rel(m.heading_error_deg.unwrap(), a.heading_error_deg) < 3e-4, "{m:?} {a:?}");
    // The swing: the forms are taken at the window's middle, 0.25° of latitude North of
    // the release, where the period is 0.23 % longer than where the swing is fitted (its
    // first 1 500 s): measured 660.49 s against 662.76 s (−0.34 %), ζ −0.12 %; the lean's
    // share of the period (P·ε·D in the quartic's constant term) is +0.86 %, of ζ +0.7 %:
    // 0.6 % and 0.35 % are below either share and about twice the window's bias.
    assert!(rel(m.period_s.unwrap(), a.period_s) < 6e-3, "{m:?} {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), a.damping_ratio) < 3.5e-3, "{m:?} {a:?}");
}

/// The damped short design at 60° N, tuned at 45° N: period, damping ratio, swing ratio,
/// settling time, the settled heading error (the damping error) and tilt all as the closed
/// forms give them there. 3 000 s: four damped periods (804 s), settled to 1e-6° by the
/// window [2 400, 3 000] s.
#[test]
fn damped_swing_at_a_latitude_not_tuned_on() {
    let mut sets = SHORT.to_vec();
    sets.extend([
        "sim.duration_s=3000",
        "sim.settle_s=2400",
        "sim.record_hz=0.5",
        "vehicle.latitude_deg=60",
    ]);
    let sum = run(&scenario("gyrocompass-settle-45N", &sets));
    let (m, a) = compass(&sum);
    // Measured: period +0.06 %, ζ +0.11 %, swing ratio −0.20 %: tolerances 3× each.
    assert!(rel(m.period_s.unwrap(), a.period_s) < 2e-3, "{m:?} {a:?}");
    assert!(rel(m.damping_ratio.unwrap(), a.damping_ratio) < 3.5e-3, "{m:?} {a:?}");
    assert!(rel(m.swing_ratio.unwrap(), a.swing_ratio) < 6e-3, "{m:?} {a:?}");
    // Measured 562.0 s against 561.7 s: within one 2-s sample interval, the resolution.
    assert!((m.settling_time_s.unwrap() - a.settling_time_s.unwrap()).abs() <= 2.0, "{m:?} {a:?}");
    // The window's mean heading error is the damping error: measured +0.08 % of −0.316°;
    // the tilt +0.07 % of 0.0017°: 0.25 % and 0.2 %.
    assert!(rel(m.heading_error_deg.unwrap(), a.heading_error_deg) < 2.5e-3, "{m:?} {a:?}");
    assert!(rel(m.settle_tilt_deg.unwrap(), a.settle_tilt_deg) < 2e-3, "{m:?} {a:?}");
}

/// A directional-gyro scenario serialises without the instrument's keys, so its hash and
/// summary are what they were before the instrument existed; a compass scenario keeps them.
#[test]
fn the_gyro_scenario_has_no_instrument_keys() {
    let gyro = scenario("paper-positional-phase0", &[]);
    let text = toml::to_string(&gyro).unwrap();
    assert!(!text.contains("instrument") && !text.contains("[compass]"), "{text}");
    let compass = scenario("gyrocompass-settle-45N", &[]);
    assert!(toml::to_string(&compass).unwrap().contains("instrument = \"gyrocompass\""));
}

/// Bad input names the key, the value and what is allowed.
#[test]
fn bad_compass_input_is_named() {
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_toml("", "t.toml", &sets)
            .and_then(gyro_rig::instruments::checked)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let e = load(&["instrument=gyroscope"]);
    assert!(e.contains("instrument") && e.contains("gyrocompass"), "{e}");
    // A [compass] table belongs to instrument = "gyrocompass"; in another's scenario it is
    // refused before its values are read.
    let e = load(&["compass.damping_ratio=0.3"]);
    assert!(e.contains("key compass") && e.contains("directional-gyro"), "{e}");
    let e = load(&["instrument=gyrocompass", "compass.damping_ratio=1.5"]);
    assert!(e.contains("compass.damping_ratio = 1.5") && e.contains("[0, 0.95]"), "{e}");
    let e = load(&["instrument=gyrocompass", "compass.design_latitude_deg=85"]);
    assert!(e.contains("compass.design_latitude_deg = 85") && e.contains("[-80, 80]"), "{e}");
    // A timestep the compass's nutation or the deck drive cannot take.
    let s = scenario("gyrocompass-settle-45N", &["sim.timestep_s=0.01"]);
    let e = common::compass_run(&s, &Default::default()).unwrap_err().to_string();
    assert!(e.contains("sim.timestep_s = 0.01") && e.contains("exceeds 0.5"), "{e}");
}

/// The electric design's small-angle equations (`gyrocompass::ode`: its torques on the
/// filtered apparent tilt) against their closed form, the gyroscopic limit of the quintic
/// (docs/gyrocompass.md#the-compensated-design: the same design with the sphere's inertias and
/// the liquid's drag at zero, which the equations leave out), at two points no form was tuned
/// on: the Schuler-tuned design at 45° N with a 2-s filter, and the 600-s design at 60° N with
/// a 20-s filter (τ·ω₀ = 0.17), released 2° East. The swing is fitted from 10·τ on: before,
/// the filter's own mode (a real root near −1/τ, which the two-mode fit does not carry) is
/// still in the azimuth, and a fit over the whole run (as the run's summary fits it) is off by
/// +0.99 % in period and +1.16 % in ζ at the 20-s filter — the electric compass's
/// "+1.2 % with a long filter", which the multibody run shows too and which closes there the
/// same way (docs/gyrocompass.md#the-compensated-design). No MuJoCo step: the equations
/// integrate in milliseconds.
#[test]
fn electric_small_angle_equations_hold_their_closed_form() {
    use gyro_rig::estimate::swing::fit_swing;
    use gyro_rig::instruments::gyrocompass::config::Compass;
    use gyro_rig::instruments::gyrocompass::ode;
    use gyro_rig::instruments::gyrocompass::plant::CompassPlant;
    use gyro_rig::instruments::gyrocompass::theory::forms::{Design, Forms, LevelRates};
    let cases: [(&[&str], f64, f64); 2] = [
        (&["compass.level_filter_s=2", "sim.duration_s=16200"], 2.0, 45.0),
        (
            &[
                "compass.level_filter_s=20",
                "compass.design_period_s=600",
                "compass.sphere_damping_n_m_s_rad=0.002",
                "vehicle.latitude_deg=60",
                "sim.duration_s=3000",
            ],
            20.0,
            60.0,
        ),
    ];
    for (extra, tau, lat) in cases {
        let mut sets = vec![
            "compass.design=electric",
            "compass.initial_azimuth_deg=2",
            "sim.settle_s=0",
            "sim.record_hz=0.5",
        ];
        sets.extend(extra);
        let s = scenario("gyrocompass-settle-45N", &sets);
        let (r, c) = (s.resolve(), Compass::of(&s).unwrap());
        let plant = CompassPlant::new(&r.plant, &c).unwrap();
        let smp = ode::run(&r, &c, &plant.params, plant.timestep_s);
        let fit_from = |t0: f64| {
            let i = smp.t_s.iter().position(|&t| t >= t0).unwrap();
            fit_swing(&smp.t_s[i..], &smp.azimuth_rad[i..]).expect("a swing to fit")
        };
        let gyroscopic = Design {
            tilt_inertia_kg_m2: 0.0,
            azimuth_inertia_kg_m2: 0.0,
            viscous_n_m_s_rad: 0.0,
            ..plant.params.design
        };
        let f = Forms::new(&gyroscopic, &LevelRates::at_rest(lat.to_radians()));
        let period = 2.0 * std::f64::consts::PI / f.damped_rad_s;
        let (settled, whole) = (fit_from(10.0 * tau), fit_from(0.0));
        let show = |w: &gyro_rig::estimate::swing::Swing| {
            (w.period_s(), w.damping_ratio(), rel(w.period_s(), period))
        };
        println!(
            "τ {tau} s: from 10·τ {:?}, whole run {:?}; closed form {period} s, ζ {}",
            show(&settled),
            show(&whole),
            f.damping_ratio
        );
        // Measured from 10·τ: τ = 2 s 7e-11 in period and ζ; τ = 20 s −1.3e-6 and +6.8e-6
        // (the filter's mode e^(−8.6) down at 10·τ): about 3× the larger.
        assert!(rel(settled.period_s(), period) < 4e-6, "{settled:?} vs {f:?}");
        assert!(rel(settled.damping_ratio(), f.damping_ratio) < 2e-5, "{settled:?} vs {f:?}");
        if tau > 10.0 {
            // The whole run's fit carries the filter's mode: +0.99 % and +1.16 % measured.
            assert!(rel(whole.period_s(), period) > 5e-3, "{whole:?} vs {f:?}");
            assert!(rel(whole.damping_ratio(), f.damping_ratio) > 5e-3, "{whole:?} vs {f:?}");
        }
    }
}
