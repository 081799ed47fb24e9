//! The gyro-compass after a speed or course change (src/compass/manoeuvre.rs,
//! src/theory/compass_ballistic.rs, docs/gyrocompass.md#after-a-manoeuvre): the multibody
//! compass's ballistic deflection and the swing it is left with, against the closed forms, for
//! the Schuler-tuned compass (which goes straight to its new settle point) and a mistuned one
//! (which swings).
//!
//! Each run starts on its closed-form settle point (`compass.initial_*`) so no release swing
//! has to die out, and manoeuvres at 100 s. What it costs (5 ms steps, ~11 µs a step on the
//! 2-core VM): 2 000 + 2 × 3 000 s for the speed changes, 3 × 1 100 + 1 600 s for the turn —
//! about 2.6 M steps in all.

mod common;

use common::{rel, scenario};
use gyro_rig::instruments::gyrocompass::summary::CompassSummary as Summary;
use gyro_rig::instruments::gyrocompass::summary::ManoeuvreMeasured;
use gyro_rig::instruments::gyrocompass::theory::manoeuvre::ManoeuvreForms;

fn manoeuvre(s: &Summary) -> (&ManoeuvreMeasured, &ManoeuvreForms) {
    assert!(!s.head.diverged, "{:?}", s.head.divergence_reason);
    (
        s.measured.manoeuvre.as_ref().expect("measured manoeuvre"),
        s.analytic.manoeuvre.as_ref().expect("its forms"),
    )
}

/// The 2500-s design (P/H 4.1 times Schuler's at 45° N) on its own settle point at rest and at
/// 20 kn North (`theory::ballistic::settle_point`).
const MISTUNED: &str = "compass.design_period_s=2500";
const MISTUNED_AT_REST: [&str; 2] = [
    "compass.initial_azimuth_deg=0.7747577860591519",
    "compass.initial_tilt_deg=0.024106674037356536",
];
const MISTUNED_AT_20KN: [&str; 2] = [
    "compass.initial_azimuth_deg=-1.0169017407637173",
    "compass.initial_tilt_deg=0.023996731514804328",
];

/// 0 → 20 kn North in 100 s at 45° N. Schuler-tuned, the heading error moves by the ballistic
/// deflection straight onto its new settle point; the 2500-s design overshoots it by 3.1 times
/// the settle point's move and swings, with the deflection, offset, envelope and first
/// extreme of the linear response and the free swing after it.
#[test]
fn speed_change_schuler_tuned_goes_straight_and_mistuned_swings() {
    let mut mis = vec![MISTUNED, "sim.duration_s=3000", "sim.settle_s=2500"];
    mis.extend(MISTUNED_AT_REST);
    let runs = common::compass_all(&[
        // The closed form's first extreme is 1 560 s after the manoeuvre: 2 000 s holds it.
        scenario("gyrocompass-speed-change", &["sim.duration_s=2000"]),
        // A whole swing (period 2 652 s) after the manoeuvre for the fit.
        scenario("gyrocompass-speed-change", &mis),
    ]);
    let (m, a) = manoeuvre(&runs[0].summary);
    let (mm, ma) = manoeuvre(&runs[1].summary);
    assert!((a.schuler_ratio - 1.0).abs() < 1e-6, "Schuler-tuned at 45° N: {}", a.schuler_ratio);
    assert!(rel(ma.schuler_ratio, (5063.5f64 / 2500.0).powi(2)) < 1e-3, "{}", ma.schuler_ratio);
    // The deflection: measured 1.79271° against the linear response's 1.79245° (the short
    // form's (P/H)·ΔV_N/g 1.79453°). The difference is the nutation the acceleration's steps
    // excite (~3e-4° in the samples, which the response averages out): 1e-3° is 3× it.
    let d = m.deflection_deg.unwrap();
    assert!((d - a.deflection_deg).abs() < 1e-3, "deflection {d}° vs {}°", a.deflection_deg);
    // The offset left at the end: measured 0.0039° against 0.0037° (the short form 0.0069°:
    // the apparent vertical's part of the settle point is not deflected ballistically): the
    // same nutation, 1.5e-3°.
    let r = m.residual_deg.unwrap();
    assert!((r - a.residual_deg).abs() < 1.5e-3, "residual {r}° vs {}°", a.residual_deg);
    // No swing: the largest offset from the settle point after it, measured −0.0060° (the
    // closed form's free swing 0.0037°; the settle point's drift with the latitude along the
    // track, ~2e-6 °/s, which the compass follows with a lag and the free swing leaves out,
    // makes the rest): 0.02° is 3× it — against the mistuned design's 5.5°.
    let left = m.max_departure_deg.unwrap();
    assert!(left.abs() < 0.02, "Schuler-tuned swing left {left}°");
    let mis_left = mm.max_departure_deg.unwrap();
    assert!(mis_left.abs() > 250.0 * left.abs(), "mistuned {mis_left}° vs {left}°");
    // Mistuned: measured against the linear response (inertias, drag, apparent vertical) and
    // the free swing (the quartic's slow pair) after it. Differences measured: deflection
    // and offset 4e-5° each, of 7.29° and 5.50° (the Schuler run's nutation noise bounds them: 1e-3°);
    let (d, r) = (mm.deflection_deg.unwrap(), mm.residual_deg.unwrap());
    assert!((d - ma.deflection_deg).abs() < 1e-3, "deflection {d}° vs {}°", ma.deflection_deg);
    assert!((r - ma.residual_deg).abs() < 1e-3, "residual {r}° vs {}°", ma.residual_deg);
    assert!((mis_left - ma.max_departure_deg).abs() < 1e-3, "{mis_left}° vs {ma:?}");
    // the short form is 1 % off: the manoeuvre lasts 3.8 % of the period (it assumes ≪ 1).
    assert!(
        rel(ma.ballistic_deflection_deg, d) > 5e-3 && rel(ma.ballistic_deflection_deg, d) < 0.02
    );
    // the fitted swing's envelope at the end, measured +0.006 %, and its first extreme and
    // when, −0.12 % and +0.19 % (the swing's own nonlinearity α₀²/16 = 0.06 % slower at
    // 5.5°, and the settle point's drift with the latitude, which lengthens the period as
    // cos φ falls by 0.3 % over the run): 3× each.
    let amp = mm.swing_amplitude_deg.unwrap();
    assert!(
        rel(amp, ma.swing_amplitude_deg) < 2e-4,
        "envelope {amp}° vs {}°",
        ma.swing_amplitude_deg
    );
    let e = mm.first_extreme_deg.unwrap();
    assert!(rel(e, ma.first_extreme_deg) < 4e-3, "first extreme {e}° vs {}°", ma.first_extreme_deg);
    let te = mm.first_extreme_after_s.unwrap();
    assert!(
        rel(te, ma.first_extreme_after_s) < 6e-3,
        "at {te} s vs {} s",
        ma.first_extreme_after_s
    );
    // Its period, measured +0.28 % (the same two causes): 0.85 %.
    let p = mm.period_s.unwrap();
    assert!(rel(p, ma.period_s) < 8.5e-3, "period {p} s vs {} s", ma.period_s);
}

/// A long manoeuvre: the same 20 kn reached in 1 000 s, 38 % of the 2500-s design's period.
/// The short form, which takes the manoeuvre as an impulse, is then far off (deflection 7.36°
/// against 4.27°); the linear response along the trajectory is not.
#[test]
fn a_long_speed_change_follows_the_linear_response() {
    let mut sets = vec![
        MISTUNED,
        "sim.duration_s=3000",
        "sim.settle_s=2500",
        "vehicle.profile=[{t_s=100, accel_m_s2=0.010289},{t_s=1100, accel_m_s2=0}]",
    ];
    sets.extend(MISTUNED_AT_REST);
    let sum = common::compass(&scenario("gyrocompass-speed-change", &sets)).summary;
    let (m, a) = manoeuvre(&sum);
    // 1 000 s over the damped period at 20 kn, 2 658.1 s (the apparent level's lean by the
    // Coriolis force included, docs/gyrocompass.md#the-apparent-vertical: +0.2 % on this design).
    assert!(rel(a.duration_over_period, 0.3762) < 2e-3, "{}", a.duration_over_period);
    assert!(rel(a.ballistic_deflection_deg, a.deflection_deg) > 0.5, "{a:?}");
    // Measured 4.27122° and 2.47938° against 4.27123° and 2.47938°: 1e-5° apart; the bound
    // is the nutation noise of the samples, 1e-3°, as above.
    let (d, r) = (m.deflection_deg.unwrap(), m.residual_deg.unwrap());
    assert!((d - a.deflection_deg).abs() < 1e-3, "deflection {d}° vs {}°", a.deflection_deg);
    assert!((r - a.residual_deg).abs() < 1e-3, "residual {r}° vs {}°", a.residual_deg);
    // The swing after it: envelope +0.22 %, first extreme +0.17 % and its time +0.12 %
    // (the latitude's drift and the swing's nonlinearity, as above): 3× each.
    let amp = m.swing_amplitude_deg.unwrap();
    assert!(rel(amp, a.swing_amplitude_deg) < 7e-3, "envelope {amp}° vs {a:?}");
    let e = m.first_extreme_deg.unwrap();
    assert!(rel(e, a.first_extreme_deg) < 5e-3, "first extreme {e}° vs {a:?}");
    let te = m.first_extreme_after_s.unwrap();
    assert!(rel(te, a.first_extreme_after_s) < 4e-3, "at {te} s vs {a:?}");
}

/// A 180° flat turn from North to South at 20 kn, 1°/s (100–285 s). Schuler-tuned, the
/// ballistic deflection matches the settle point's move (the short form leaves 0.013°), and
/// what is left comes from the turn itself — its East–West legs' transport rates and
/// Coriolis force, the centripetal lean of the pendulum, the liquid's drag of the turning
/// case — which the linear response along the turn gives for either direction; the deck's
/// bank does not matter to a floating sphere; the 2500-s design overshoots by 13°.
#[test]
fn course_change_180_the_turn_leaves_what_the_linear_response_gives() {
    let short = ["sim.duration_s=1100", "sim.settle_s=900"];
    let port = "vehicle.profile=[{t_s=100, turn_rate_deg_s=-1},{t_s=280, turn_rate_deg_s=0}]";
    let mut mis = vec![MISTUNED, "sim.duration_s=1600", "sim.settle_s=900"];
    mis.extend(MISTUNED_AT_20KN);
    let with = |extra: &[&str]| {
        let mut v = short.to_vec();
        v.extend(extra);
        scenario("gyrocompass-course-change-180", &v)
    };
    let runs = common::compass_all(&[
        with(&[]),
        with(&[port]),
        with(&["vehicle.bank=coordinated"]),
        scenario("gyrocompass-course-change-180", &mis),
    ]);
    let (star, port, banked, mis) = (
        manoeuvre(&runs[0].summary),
        manoeuvre(&runs[1].summary),
        manoeuvre(&runs[2].summary),
        manoeuvre(&runs[3].summary),
    );
    for (name, (m, a)) in [("starboard", star), ("port", port), ("mistuned", mis)] {
        // Measured deflections −3.72366°, −3.45113°, −16.5707° against the response's
        // −3.72366°, −3.45131°, −16.5712°: 5e-4° at most; 1.5e-3° is 3× it.
        let d = m.deflection_deg.unwrap();
        assert!((d - a.deflection_deg).abs() < 1.5e-3, "{name}: deflection {d}° vs {a:?}");
        // Offsets at the end −0.15275°, +0.11978°, −13.0000° against −0.15295°, +0.11940°,
        // −13.0005°: 4.6e-4° at most; 1.5e-3°.
        let r = m.residual_deg.unwrap();
        assert!((r - a.residual_deg).abs() < 1.5e-3, "{name}: residual {r}° vs {a:?}");
    }
    let (m, a) = star;
    // The ballistic part is tuned out (short-form offset −0.013° against the settle point's
    // move of −3.58°), but the turn's own terms leave more than 10 times that, in the
    // direction of the turn: the short form cannot be the whole story for a turn.
    assert!(a.short_residual_deg.abs() < 0.02 && m.residual_deg.unwrap() < -0.1, "{m:?} {a:?}");
    assert!(port.0.residual_deg.unwrap() > 0.1, "{:?}", port.0);
    // The swing after it: the largest offset within 1 100 s, measured −0.2217° against the
    // free swing's first extreme −0.2181° 586 s after the turn (the settle point's drift with
    // the latitude on the southbound track, not in the free swing, is the difference):
    // 0.012° is 3× it. (The port turn's extreme falls at the run's end, 999 s: not compared.)
    let left = m.max_departure_deg.unwrap();
    assert!((left - a.max_departure_deg).abs() < 0.012, "swing left {left}° vs {a:?}");
    // Against the mistuned compass's 13°.
    assert!(mis.0.max_departure_deg.unwrap().abs() > 40.0 * left.abs(), "{:?}", mis.0);
    // The coordinated bank rolls the case by atan(V·ψ̇/g) = 1.05° under the floating sphere,
    // which it reaches only through the liquid's drag: c·φ_b/H = 1.1e-6 rad = 6e-5° of tilt.
    // Measured 1e-5° of difference in the offset; the bound 1e-4°.
    let (b, flat) = (banked.0.residual_deg.unwrap(), m.residual_deg.unwrap());
    assert!((b - flat).abs() < 1e-4, "banked {b}° vs flat {flat}°");
}
