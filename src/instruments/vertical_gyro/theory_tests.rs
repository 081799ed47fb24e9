//! The closed forms against the simplified model (the small-angle equations integrated on the
//! rig's own trajectory), at points spread over speeds, turn rates, latitudes, headings and
//! erection rates. The tolerances are about 3× the differences measured, which come from the
//! closed forms' own approximations (named beside each).

use super::theory::acceleration::{Acceleration, acceleration_error};
use super::theory::rolling::{Swing, steady_on_swing};
use super::theory::simplified::{self, Series, initial_lean};
use super::theory::straight::{Leg, erection_time_s, steady_lean};
use super::theory::turn::{TURN_ANGLES_DEG, Turn, turn_errors};
use crate::base::profile::TurnProfile;
use crate::base::units::{EARTH_RATE_RAD_S, rad};
use crate::config::scenario::Scenario;
use crate::instruments::vertical_gyro::erection::{Erection, Law, rad_s_from_deg_per_min};
use crate::motion::DeckMotion;
use nalgebra::Complex;

fn motion(toml: &str) -> DeckMotion {
    DeckMotion::of(
        &Scenario::from_toml(toml, "vertical-gyro unit test", &[]).expect("scenario").resolve(),
    )
}

/// A still deck, or a straight course at `v` m/s, at `lat`, the Earth turning or not.
fn straight(v: f64, heading: f64, lat: f64, rotating: bool, duration: f64) -> DeckMotion {
    motion(&format!(
        "[sim]\nduration_s = {duration}\n[motion]\npitch_amplitude_deg = 0.0\nroll_amplitude_deg = 0.0\nheading_deg = {heading}\n[vehicle]\nspeed_m_s = {v}\nlatitude_deg = {lat}\nearth_rotation = {rotating}\n"
    ))
}

fn law(l: Law, rate_deg_min: f64, tau_s: f64) -> Erection {
    let mut e = Erection::new(l);
    e.rate_rad_s = rad_s_from_deg_per_min(rate_deg_min);
    e.time_constant_s = tau_s;
    e
}

/// The first time the simplified model's tilt from the vertical falls to `within` (linear
/// between samples).
fn first_within(s: &Series, within: f64) -> Option<f64> {
    (1..s.t_s.len()).find(|&k| s.tilt_rad(k) <= within).map(|k| {
        let (a, b) = (s.tilt_rad(k - 1), s.tilt_rad(k));
        s.t_s[k - 1] + (s.t_s[k] - s.t_s[k - 1]) * (a - within) / (a - b)
    })
}

/// Erection from 3–8° towards three azimuths, at latitudes 0–60° on the turning Earth and at
/// rest, both laws, with and without fast erection: the closed form's erection time against
/// the simplified model's, 24 points. Measured: largest difference 0.014 s (the relay's pursuit
/// leaves out the level frame's turn about the vertical, ω_U·t·|D|/ε ≈ 1e-4 of the time); bound
/// 0.05 s.
#[test]
fn erection_time_matches_the_simplified_model() {
    let mut worst: f64 = 0.0;
    let cases = [
        (Law::ConstantRate, 2.5, 120.0, 0.0, 5.0, 0.0, 0.0),
        (Law::ConstantRate, 3.7, 120.0, 30.0, 8.0, 120.0, 0.0),
        (Law::ConstantRate, 1.6, 120.0, 60.0, 3.0, 250.0, 0.0),
        (Law::ConstantRate, 2.5, 120.0, 45.0, 6.0, 30.0, 12.0),
        (Law::Proportional, 0.0, 120.0, 0.0, 5.0, 0.0, 0.0),
        (Law::Proportional, 0.0, 75.0, 30.0, 8.0, 120.0, 0.0),
        (Law::Proportional, 0.0, 190.0, 60.0, 3.0, 250.0, 0.0),
        (Law::Proportional, 0.0, 100.0, 45.0, 6.0, 30.0, 10.0),
    ];
    for (l, rate, tau, lat, tilt, az, fast) in cases {
        for heading in [0.0, 70.0, 215.0] {
            let m = straight(0.0, heading, lat, lat != 0.0, 300.0);
            let mut e = law(l, rate, tau);
            e.fast_erect_s = fast;
            let w0 = initial_lean(rad(tilt), rad(az), 0.0);
            let leg = Leg::straight(
                0.0,
                rad(heading),
                rad(lat),
                if lat != 0.0 { EARTH_RATE_RAD_S } else { 0.0 },
            );
            let cf = erection_time_s(&e, w0, &leg, rad(1.0)).unwrap().expect("erects");
            let s = simplified::run(
                &m,
                &e,
                initial_lean(rad(tilt), rad(az), rad(heading)),
                cf + 1.0,
                0.01,
            );
            let sm = first_within(&s, rad(1.0)).expect("the simplified model erects");
            println!(
                "{l:?} ε {rate} τ {tau} lat {lat} tilt {tilt} az {az} fast {fast} heading {heading}: closed {cf:.4} s, simplified {sm:.4} s"
            );
            worst = worst.max((cf - sm).abs());
        }
    }
    println!("largest difference {worst:.3e} s");
    assert!(worst < 0.05, "{worst}");
}

/// The steady tilt on a still deck at 20° and 70° and steaming at 30 m/s on three headings at
/// 45°: the closed form (X + D′/a, the dead band's edge) against the simplified model after it
/// settled (12 time constants; the relay's slide along the edge, ~δ/|D| = 35 s). Measured:
/// largest relative difference 1.5e-3 (the relay's chatter on the edge, ε·dt/δ = 4e-3 at its
/// peaks); bound 5e-3.
#[test]
fn steady_tilt_matches_the_simplified_model() {
    let mut worst: f64 = 0.0;
    for (l, v, heading, lat) in [
        (Law::Proportional, 0.0, 0.0, 20.0),
        (Law::Proportional, 0.0, 0.0, 70.0),
        (Law::Proportional, 30.0, 40.0, 45.0),
        (Law::Proportional, 30.0, 200.0, 45.0),
        (Law::ConstantRate, 0.0, 0.0, 20.0),
        (Law::ConstantRate, 0.0, 0.0, 70.0),
        (Law::ConstantRate, 30.0, 40.0, 45.0),
        (Law::ConstantRate, 30.0, 300.0, 45.0),
    ] {
        let e = law(l, 2.5, 60.0);
        let dur = if l == Law::Proportional { 720.0 } else { 400.0 };
        let m = straight(v, heading, lat, true, dur);
        // At the latitude the run ends at (30 m/s for 1500 s moves it by up to 0.4°).
        let lat_end =
            lat + (v * dur * rad(heading).cos() / crate::base::units::EARTH_RADIUS_M).to_degrees();
        let leg = Leg::straight(v, rad(heading), rad(lat_end), EARTH_RATE_RAD_S);
        let cf = steady_lean(&e, Complex::new(0.0, 0.0), &leg).unwrap();
        let s = simplified::run(&m, &e, Complex::new(0.0, 0.0), dur, 1.0);
        let k = s.t_s.len() - 1;
        let sm = Complex::new(-s.roll_error_rad[k], s.pitch_error_rad[k]);
        let err = (cf - sm).norm() / cf.norm();
        println!(
            "{l:?} v {v} ψ {heading} lat {lat}: closed {:.6e}, simplified {:.6e} ({err:.2e})",
            cf, sm
        );
        worst = worst.max(err);
    }
    println!("largest relative difference {worst:.3e}");
    assert!(worst < 5e-3, "{worst}");
}

/// With no drift (at rest, the Earth not turning) the relay rests where its erection left it:
/// the lagged reading stops it c·T inside the dead band's edge, c the closing speed — from 5°
/// with and without fast erection, against the simplified model. Measured: 1.2e-6 and 9.7e-6
/// rad apart (the model's relay switches within its step: ε·dt = 5.8e-5 rad at 20 °/min);
/// bound 3e-5 rad, against an overshoot of ε·T = 1.2e-3 rad at 20 °/min.
#[test]
fn the_relay_rests_inside_its_band_after_the_lagged_erection() {
    for fast in [0.0, 30.0] {
        let mut e = law(Law::ConstantRate, 2.5, 0.0);
        e.fast_erect_s = fast;
        let w0 = initial_lean(rad(5.0), 0.0, 0.0);
        let cf = steady_lean(&e, w0, &Leg::straight(0.0, 0.0, 0.0, 0.0)).unwrap();
        let s = simplified::run(&straight(0.0, 0.0, 0.0, false, 200.0), &e, w0, 200.0, 1.0);
        let sm = *s.lean.last().unwrap();
        println!("fast {fast}: closed {:.6e}, simplified {:.6e}", cf.norm(), sm.norm());
        assert!((cf - sm).norm() < 3e-5, "{cf} vs {sm}");
        let stage = if fast > 0.0 { e.fast_rate_rad_s } else { e.rate_rad_s };
        assert!((cf.norm() - (e.dead_band_rad - stage * e.level_time_constant_s)).abs() < 1e-6);
    }
}

/// A coordinated turn at constant speed from `t0` for `angle_deg` at `rate_deg_s`.
fn turn_case(v: f64, rate_deg_s: f64, lat: f64, rotating: bool) -> (DeckMotion, Turn) {
    let (t0, ramp) = (20.0, 5.0);
    let t1 = t0 + 360.0 / rate_deg_s.abs();
    let m = motion(&format!(
        "[sim]\nduration_s = {}\n[motion]\npitch_amplitude_deg = 0.0\nroll_amplitude_deg = 0.0\n[vehicle]\nspeed_m_s = {v}\nlatitude_deg = {lat}\nearth_rotation = {rotating}\nbank = \"coordinated\"\nprofile = [{{ t_s = {t0}, turn_rate_deg_s = {rate_deg_s} }}, {{ t_s = {t1}, turn_rate_deg_s = 0.0 }}]\n",
        t1 + 20.0
    ));
    let turn = Turn {
        speed_m_s: v,
        heading0_rad: 0.0,
        profile: TurnProfile::new(&[(t0, rad(rate_deg_s)), (t1, 0.0)], ramp),
        start_s: t0,
        end_s: t1,
        rate_rad_s: rad(rate_deg_s),
        ramp_s: ramp,
        lat_rad: rad(lat),
        earth_rate_rad_s: if rotating { EARTH_RATE_RAD_S } else { 0.0 },
        coordinated: true,
        offset_m: 2.0,
        bearing_drag: 0.0,
    };
    (m, turn)
}

/// The turn errors at 90°–360° against the simplified model: both laws, with and without the
/// turn-rate cut-out and the specific-force cut-out, turns of 1.5–4 °/s at 40–120 m/s, left
/// and right, on the still and the turning Earth. Measured: largest difference 6.0e-3 of the
/// error's size (at 50° N after 360°: the transport's part of the level frame's vertical turn,
/// V·sin ψ·tan λ/R, is left out of the series); bound 0.02.
#[test]
fn turn_errors_match_the_simplified_model() {
    let mut worst: f64 = 0.0;
    // (law, rate or τ, speed, turn rate, latitude, turn-rate cut-out, specific-force cut-out)
    type Case = (Law, f64, f64, f64, f64, Option<f64>, Option<f64>);
    let cases: [Case; 9] = [
        (Law::ConstantRate, 2.5, 60.0, 3.0, 0.0, None, None),
        (Law::ConstantRate, 3.1, 40.0, -2.0, 30.0, None, None),
        (Law::ConstantRate, 1.7, 120.0, 1.5, 50.0, None, None),
        (Law::ConstantRate, 2.5, 60.0, 3.0, 0.0, Some(0.5), None),
        (Law::ConstantRate, 2.5, 90.0, -4.0, 0.0, None, Some(0.02)),
        (Law::Proportional, 120.0, 60.0, 3.0, 0.0, None, None),
        (Law::Proportional, 90.0, 40.0, -2.0, 30.0, None, None),
        (Law::Proportional, 200.0, 120.0, 1.5, 50.0, Some(0.3), None),
        (Law::Proportional, 150.0, 90.0, -4.0, 0.0, None, Some(0.02)),
    ];
    for (l, p, v, r, lat, cut_r, cut_g) in cases {
        let mut e = law(l, p, p);
        e.cutout_turn_rate_rad_s = cut_r.map(rad);
        e.cutout_specific_force_g = cut_g;
        let (m, turn) = turn_case(v, r, lat, lat != 0.0);
        let cf = turn_errors(&turn, &e, Complex::new(0.0, 0.0));
        let s = simplified::run(&m, &e, Complex::new(0.0, 0.0), turn.end_s + 10.0, 0.01);
        for (k, c) in cf.iter().enumerate() {
            let c = c.as_ref().unwrap_or_else(|why| panic!("{l:?} {v} m/s {r} °/s: {why}"));
            let j = s.at(c.t_s);
            let (sp, sr) = (s.pitch_error_rad[j], s.roll_error_rad[j]);
            let scale = (c.pitch_error_rad.hypot(c.roll_error_rad)).max(1e-4);
            let err = (c.pitch_error_rad - sp).hypot(c.roll_error_rad - sr) / scale;
            println!(
                "{l:?} {p} {v} m/s {r} °/s lat {lat} cut {cut_r:?}/{cut_g:?} after {}°: closed {:.5}°/{:.5}°, simplified {:.5}°/{:.5}° ({err:.2e})",
                TURN_ANGLES_DEG[k],
                c.pitch_error_rad.to_degrees(),
                c.roll_error_rad.to_degrees(),
                sp.to_degrees(),
                sr.to_degrees()
            );
            worst = worst.max(err);
        }
    }
    println!("largest relative difference {worst:.3e}");
    assert!(worst < 0.02, "{worst}");
}

/// The acceleration error against the simplified model: accelerations of 1–3 m/s² for 20–40 s,
/// both laws, with the specific-force cut-out. Measured: largest relative difference 5.5e-3, on
/// the cut-out's small error (0.0345°, the free drift of 30 s at 20°: 3.3e-6 rad apart, not
/// traced further); the others ≤ 2.5e-4; bound 0.015.
#[test]
fn acceleration_error_matches_the_simplified_model() {
    let mut worst: f64 = 0.0;
    for (l, p, a, len, heading, lat, cut) in [
        (Law::ConstantRate, 2.5, 2.0, 30.0, 0.0, 0.0, None),
        (Law::ConstantRate, 4.0, 1.0, 40.0, 60.0, 45.0, None),
        (Law::ConstantRate, 20.0, 3.0, 20.0, 0.0, 0.0, None),
        (Law::Proportional, 120.0, 2.0, 30.0, 0.0, 0.0, None),
        (Law::Proportional, 60.0, 1.0, 40.0, 60.0, 45.0, None),
        (Law::Proportional, 150.0, 3.0, 20.0, 200.0, 20.0, Some(0.02)),
        (Law::ConstantRate, 2.5, 3.0, 20.0, 200.0, 20.0, Some(0.02)),
    ] {
        let mut e = law(l, p, p);
        e.cutout_specific_force_g = cut;
        let t0 = 10.0;
        let rotating = lat != 0.0;
        let m = motion(&format!(
            "[sim]\nduration_s = {}\n[motion]\npitch_amplitude_deg = 0.0\nroll_amplitude_deg = 0.0\nheading_deg = {heading}\n[vehicle]\nlatitude_deg = {lat}\nearth_rotation = {rotating}\nprofile = [{{ t_s = {t0}, accel_m_s2 = {a} }}, {{ t_s = {}, accel_m_s2 = 0.0 }}]\n",
            t0 + len + 5.0,
            t0 + len
        ));
        let acc = Acceleration {
            heading_rad: rad(heading),
            speed0_m_s: 0.0,
            accel_m_s2: a,
            start_s: t0,
            end_s: t0 + len,
            lat_rad: rad(lat),
            earth_rate_rad_s: if rotating { EARTH_RATE_RAD_S } else { 0.0 },
        };
        let cf = acceleration_error(&acc, &e, Complex::new(0.0, 0.0)).unwrap();
        let s = simplified::run(&m, &e, Complex::new(0.0, 0.0), t0 + len, 0.01);
        let sp = *s.pitch_error_rad.last().unwrap();
        let err = (cf.pitch_error_rad - sp).abs() / sp.abs();
        println!(
            "{l:?} {p} a {a} for {len} s ψ {heading} lat {lat} cut {cut:?}: closed {:.6}°, simplified {:.6}° ({err:.2e}); roll {:?} vs {:.6}°",
            cf.pitch_error_rad.to_degrees(),
            sp.to_degrees(),
            cf.roll_error_rad.map(f64::to_degrees),
            s.roll_error_rad.last().unwrap().to_degrees()
        );
        worst = worst.max(err);
    }
    println!("largest relative difference {worst:.3e}");
    assert!(worst < 0.015, "{worst}");
}

/// The steady tilt on the paper's rolling deck (and variants) at 45° N: the averaged field's
/// equilibrium against the simplified model's mean over its last ten periods: in phase and in
/// quadrature, other phases, headings and heights, both laws. Measured: largest relative
/// difference 4.6e-3 (the averaging's next order, (ε/(σ·A))², at ε = 4 °/min); bound 0.015.
#[test]
fn rolling_tilt_matches_the_simplified_model() {
    let mut worst: f64 = 0.0;
    for (l, p, delta, heading, phase, zc) in [
        (Law::ConstantRate, 2.5, 0.1, 0.0, 0.0, 2.0),
        (Law::ConstantRate, 2.5, 0.1, 0.0, 90.0, 2.0),
        (Law::ConstantRate, 1.5, 0.05, 30.0, 40.0, 4.0),
        (Law::ConstantRate, 4.0, 0.2, 120.0, 0.0, 3.0),
        (Law::Proportional, 120.0, 0.1, 0.0, 0.0, 2.0),
        (Law::Proportional, 80.0, 0.1, 30.0, 40.0, 4.0),
    ] {
        let mut e = law(l, p, p);
        e.dead_band_rad = rad(delta);
        let dur = 900.0;
        let m = motion(&format!(
            "[sim]\nduration_s = {dur}\n[motion]\npitch_amplitude_deg = 2.8647890\nroll_amplitude_deg = 2.8647890\nfrequency_rad_s = 1.0\nroll_phase_deg = {phase}\noffset_m = {zc}\nheading_deg = {heading}\n[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n"
        ));
        let leg = Leg::straight(0.0, rad(heading), rad(45.0), EARTH_RATE_RAD_S);
        let swing = Swing::of(&m, &e, 0.0, 20000).unwrap();
        let cf = steady_on_swing(&e, &swing, leg.drift, leg.vertical_rate_rad_s).unwrap();
        let s = simplified::run(&m, &e, Complex::new(0.0, 0.0), dur, 0.05);
        // The mean over the last ten periods.
        let period = 2.0 * std::f64::consts::PI;
        let from = s.at(dur - 10.0 * period);
        let n = (s.t_s.len() - from) as f64;
        let mp: f64 = s.pitch_error_rad[from..].iter().sum::<f64>() / n;
        let mr: f64 = s.roll_error_rad[from..].iter().sum::<f64>() / n;
        let err = (cf.pitch_error_rad - mp).hypot(cf.roll_error_rad - mr)
            / cf.pitch_error_rad.hypot(cf.roll_error_rad);
        println!(
            "{l:?} {p} δ {delta} ψ {heading} Δ {phase} z_c {zc}: closed {:.5}°/{:.5}° (τ {:.1} s), simplified {:.5}°/{:.5}° ({err:.2e})",
            cf.pitch_error_rad.to_degrees(),
            cf.roll_error_rad.to_degrees(),
            cf.time_constant_s,
            mp.to_degrees(),
            mr.to_degrees()
        );
        worst = worst.max(err);
    }
    println!("largest relative difference {worst:.3e}");
    assert!(worst < 0.015, "{worst}");
}
