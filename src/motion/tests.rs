//! The deck trajectory's closed forms are self-consistent: rates are the derivatives of the
//! positions (checked against 5-point finite differences), on the flat world and on the
//! curved, rotating Earth.

use super::{DeckMotion, Harmonic, N_DECK, Signal, common_period_s};
use crate::config::resolve::Resolved;
use crate::config::scenario::Scenario;
use std::f64::consts::PI;

/// A shipped scenario with overrides.
fn scenario(name: &str, sets: &[&str]) -> Resolved {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&path, &sets).unwrap().resolve()
}

/// 5-point central differences of the joint positions with step h.
fn stencil(m: &DeckMotion, t: f64, h: f64) -> ([f64; N_DECK], [f64; N_DECK]) {
    let q = |dt: f64| m.joints(t + dt).q;
    let (m2, m1, p1, p2, c) = (q(-2.0 * h), q(-h), q(h), q(2.0 * h), q(0.0));
    let mut qd = [0.0; N_DECK];
    let mut qdd = [0.0; N_DECK];
    for k in 0..N_DECK {
        qd[k] = (m2[k] - 8.0 * m1[k] + 8.0 * p1[k] - p2[k]) / (12.0 * h);
        qdd[k] = (-m2[k] + 16.0 * m1[k] - 30.0 * c[k] + 16.0 * p1[k] - p2[k]) / (12.0 * h * h);
    }
    (qd, qdd)
}

fn check(m: &DeckMotion, times: &[f64], h: f64, tol_qd: f64, tol_qdd: f64) {
    for &t in times {
        let s = m.joints(t);
        let (qd, qdd) = stencil(m, t, h);
        for k in 0..N_DECK {
            assert!(
                (s.qd[k] - qd[k]).abs() < tol_qd,
                "joint {k} at t = {t}: qd {} vs stencil {}",
                s.qd[k],
                qd[k]
            );
            assert!(
                (s.qdd[k] - qdd[k]).abs() < tol_qdd,
                "joint {k} at t = {t}: qdd {} vs stencil {}",
                s.qdd[k],
                qdd[k]
            );
        }
    }
}

/// Tolerances: the 5-point stencil at h = 0.1 s has truncation ~h⁴·q⁽⁵⁾/30 ≈ 2e-7 rad/s in q̇
/// and ~h⁴·q⁽⁶⁾/90 ≈ 6e-8 rad/s² in q̈ for
/// the rolling (q⁽⁶⁾ ≈ 0.05 rad/s⁶); the slide positions are differences of Earth-radius-sized
/// vectors (ulp ≈ 1e-9 m), so rounding ≈ 5·1e-9/h² = 5e-7 m/s² — hence h = 0.1 s, not smaller.
#[test]
fn earth_trajectory_rates_are_derivatives_of_positions() {
    let cases: &[&[&str]] = &[
        &["vehicle.earth_rotation=true", "vehicle.latitude_deg=45"],
        &["vehicle.speed_m_s=100", "vehicle.latitude_deg=30", "motion.heading_deg=40"],
        &[
            "vehicle.speed_m_s=50",
            "vehicle.earth_rotation=true",
            "vehicle.latitude_deg=-60",
            "motion.heading_deg=200",
        ],
    ];
    check_earth_cases(cases, false, &[0.3, 17.0, 250.0], 0.1, 2e-6);
}

/// [`check`] for each case (overrides of the paper's scenario) on the curved Earth, turning or
/// not as said; `tol_qd` 1e-6 throughout.
fn check_earth_cases(cases: &[&[&str]], turning: bool, times: &[f64], h: f64, tol_qdd: f64) {
    for sets in cases {
        let m = DeckMotion::of(&scenario("paper-positional-phase0", sets));
        assert!(m.earth.is_some() && m.turn.is_some() == turning);
        println!("case {sets:?}");
        check(&m, times, h, 1e-6, tol_qdd);
    }
}

#[test]
fn flat_trajectory_rates_are_derivatives_of_positions() {
    let m = DeckMotion::of(&scenario(
        "paper-positional-phase0",
        &["motion.heave_amplitude_m=0.3", "motion.roll_phase_deg=30"],
    ));
    assert!(m.earth.is_none());
    // Flat world: positions are small, h = 10 ms: truncation ~1e-10, rounding ~1e-12.
    check(&m, &[0.3, 17.0, 250.0], 0.01, 1e-9, 1e-8);
}

/// With the Earth modelled but motionless (no rotation, speed 0 — forced through the Earth
/// path by a zero-length acceleration segment), the Earth path gives the flat path's joints.
#[test]
fn earth_path_reduces_to_flat_path() {
    let flat = DeckMotion::of(&scenario("paper-positional-phase0", &["motion.roll_phase_deg=60"]));
    let earth = DeckMotion::of(&scenario(
        "paper-positional-phase0",
        &["motion.roll_phase_deg=60", "vehicle.profile=[{t_s = 1e9, accel_m_s2 = 1.0}]"],
    ));
    assert!(earth.earth.is_some());
    for t in [0.0, 1.3, 77.0] {
        let (a, b) = (flat.joints(t), earth.joints(t));
        for k in 0..N_DECK {
            assert!((a.q[k] - b.q[k]).abs() < 1e-12, "q[{k}]");
            assert!((a.qd[k] - b.qd[k]).abs() < 1e-12, "qd[{k}]");
            assert!((a.qdd[k] - b.qdd[k]).abs() < 1e-12, "qdd[{k}]");
        }
    }
}

#[test]
fn common_period_of_commensurate_and_incommensurate_frequencies() {
    assert_eq!(common_period_s(&[]), None);
    assert_eq!(common_period_s(&[1.0]), Some(2.0 * PI));
    // 1 and 0.5 rad/s: 4π; 1 and 0.6 (5:3): 10π; 0.3, 0.5, 0.7: 20π.
    for (f, want) in
        [(vec![1.0, 0.5], 4.0 * PI), (vec![0.6, 1.0], 10.0 * PI), (vec![0.3, 0.5, 0.7], 20.0 * PI)]
    {
        let t = common_period_s(&f).unwrap();
        assert!((t - want).abs() < 1e-12 * want, "{f:?}: {t}");
    }
    // 1 and √2: no common period within 1024 slow periods; the slowest period is used.
    let t = common_period_s(&[1.0, 2f64.sqrt()]).unwrap();
    assert!((t - 2.0 * PI).abs() < 1e-12);
}

#[test]
fn signal_sums_its_harmonics() {
    let a = Harmonic { amplitude: 0.1, freq_rad_s: 1.0, phase_rad: 0.3 };
    let b = Harmonic { amplitude: 0.05, freq_rad_s: 0.5, phase_rad: -1.0 };
    let s = Signal { harmonics: vec![a, b], recorded: None };
    for t in [0.0, 1.7, 33.0] {
        let (x, v, acc) = s.eval(t);
        let (xa, va, aa) = a.eval(t);
        let (xb, vb, ab) = b.eval(t);
        assert_eq!((x, v, acc), (xa + xb, va + vb, aa + ab));
    }
    assert!(Signal::default().is_still());
}

/// The shared-trig path (phasors by recurrence on the spectrum's grid) gives the per-signal
/// sums to 1e-12 of their scale (measured ~1e-14), for a realised sea.
#[test]
fn bank_matches_the_signals() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sea-state-moderate.toml");
    let s = Scenario::load(&path, &[]).unwrap();
    let m = DeckMotion::of(&s.resolve());
    assert!(m.bank.as_ref().is_some_and(|b| b.on_grid()));
    for t in [0.0, 0.77, 123.4, 555.5] {
        let b = m.coordinates(t);
        for (k, sig) in [&m.pitch, &m.roll, &m.heave].into_iter().enumerate() {
            let (x, v, a) = sig.eval(t);
            let scale = 1.0 + x.abs() + v.abs() + a.abs();
            let e = (b[k].0 - x).abs().max((b[k].1 - v).abs()).max((b[k].2 - a).abs()) / scale;
            assert!(e < 1e-12, "{k} at {t}: {e:e}");
        }
    }
}

/// A vehicle turning along its track on the curved Earth (the track integrated along the
/// heading, the coordinated bank in the roll): every joint's rate and acceleration are the
/// derivatives of its position, inside a ramp, in the steady turn and after roll-out, turning
/// both ways, accelerating and at latitude. Tolerances as for the straight tracks above, but at
/// h = 0.05 s: inside a ramp of 5 deg/s over 5 s the slide's fifth derivative reaches
/// V·Δr·S‴/T³ ≈ 1.7 m/s⁵, a truncation of 5.6e-6 m/s at h = 0.1 s and 3.5e-7 at 0.05 s; the
/// rounding of q̈ grows to 5e-9/h² = 2e-6 m/s², hence 4e-6.
#[test]
fn turning_trajectory_rates_are_derivatives_of_positions() {
    let cases: &[&[&str]] = &[
        &["vehicle.speed_m_s=10", "vehicle.profile=[{t_s=5.0,turn_rate_deg_s=1.0},{t_s=300.0}]"],
        &[
            "vehicle.speed_m_s=40",
            "vehicle.latitude_deg=50",
            "vehicle.earth_rotation=true",
            "motion.heading_deg=120",
            "vehicle.profile=[{t_s=2.0,turn_rate_deg_s=-3.0,accel_m_s2=0.5},{t_s=200.0,turn_rate_deg_s=2.0}]",
        ],
    ];
    check_earth_cases(cases, true, &[0.3, 3.5, 6.0, 9.5, 150.0, 203.0, 250.0, 304.0], 0.05, 4e-6);
}

/// In a steady coordinated turn the specific force at the rolling centre is along the deck
/// normal but for the curved Earth's part of the acceleration, which the flat-Earth bank
/// atan(V·ψ̇/g) leaves out: measured 2.85e-8 rad at 10 m/s, bound 1e-7.
#[test]
fn coordinated_bank_aligns_the_deck_with_the_specific_force() {
    let m = DeckMotion::of(&scenario(
        "paper-positional-phase0",
        &[
            "motion.pitch_amplitude_deg=0",
            "motion.roll_amplitude_deg=0",
            "vehicle.speed_m_s=10",
            "vehicle.profile=[{t_s=5.0,turn_rate_deg_s=1.0}]",
        ],
    ));
    for t in [30.0, 77.0, 200.0] {
        let (s, gravity) = m.joints_and_gravity(t);
        let f = nalgebra::Vector3::new(s.qdd[0], s.qdd[1], s.qdd[2]) - gravity;
        let normal = super::deck_rotation(s.q[3], s.q[4], s.q[5]) * nalgebra::Vector3::z();
        let lean = f.normalize().cross(&normal).norm();
        assert!(lean < 1e-7, "t = {t}: specific force {lean:e} rad off the deck normal");
        assert!(m.bank_at(t).0 > 0.017, "bank {}", m.bank_at(t).0);
    }
}

/// A vehicle at rest on the rotating Earth takes its level frame from the frame computed once
/// (`DeckMotion::with_rest`): the same bits as the frame computed afresh from its track at
/// each instant, for a heading whose cosine is negative too (the signs of the track's zero
/// rates follow it). A path that skipped the Earth's turn or took the frame at another
/// latitude fails at the first t > 0.
#[test]
fn a_vehicle_at_rest_takes_its_level_frame_once_bit_for_bit() {
    for sets in [&["motion.heading_deg=0"][..], &["motion.heading_deg=200"][..]] {
        let m = DeckMotion::of(&scenario("earth-rate-45N", sets));
        assert!(m.at_rest.is_some(), "{sets:?}: the vehicle is at rest");
        let e = m.earth.expect("the rotating Earth");
        for t in [0.0, 0.0025, 1.3, 77.0, 3600.0] {
            // Debug prints every bit that matters, the sign of a zero included (== does not).
            let fresh = format!("{:?}", e.level(&m.track(t)));
            let (joints, level) = m.joints_and_level(t);
            assert_eq!(format!("{level:?}"), fresh, "{sets:?}: level frame at t = {t}");
            assert_eq!(format!("{:?}", m.level(t)), fresh, "{sets:?}: level(t) at t = {t}");
            let mut afresh = m.clone();
            afresh.at_rest = None;
            let want = format!("{:?}", afresh.joints_and_level(t).0);
            assert_eq!(format!("{joints:?}"), want, "{sets:?}: joints at t = {t}");
        }
    }
}
