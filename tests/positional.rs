//! Regression tests of the positional-correction rig against the paper (docs/physics.md#closed-forms).
//! Closed forms: Δ = 0: 5.20 deg/h, Δ = 90°: 0.520 deg/h, tilt amplitude 0.058°.

mod common;
use common::{rel, run, scenario};
use gyro_rig::estimate::drift;
use gyro_rig::instruments::directional_gyro::theory::analytic;

/// Paper, Δ = 0: the paper's estimate 5.2 deg/h, given to two digits (±1%), and the closed
/// form −5.2044 (measured 0.21% off: the multibody model adds bearing damping, gimbal
/// kinematics and the sensor's sample delay; bound 0.6%).
#[test]
fn positional_phase0_drift_matches_paper_and_sign() {
    let out = run(&scenario("paper-positional-phase0", &[]));
    let s = &out.summary;
    let drift = s.drift_deg_per_h.unwrap();
    println!("phase0: drift {drift} deg/h, closed form {}", s.analytic.drift_deg_per_h);
    assert!(
        rel(drift.abs(), 5.2) < 0.01,
        "|drift| {drift} not within the paper's two digits of 5.2 deg/h"
    );
    assert!(
        rel(drift, s.analytic.drift_deg_per_h) < 0.006,
        "drift {drift} vs closed form {}",
        s.analytic.drift_deg_per_h
    );
    // Sign: the closed form under the rig's conventions (docs/conventions.md) predicts a negative drift.
    assert!(s.analytic.drift_deg_per_h < 0.0);
    assert_eq!(
        drift.signum(),
        s.analytic.drift_deg_per_h.signum(),
        "sign of drift differs from closed form"
    );
    // Tilt amplitude against paper eq. (3): measured 0.44% above 0.05812°; bound 1.3%.
    let tilt = s.tilt_amplitude_deg.unwrap();
    assert!(
        rel(tilt, s.analytic.tilt_amplitude_deg) < 0.013,
        "tilt amplitude {tilt}° vs {}",
        s.analytic.tilt_amplitude_deg
    );
    assert!(!s.head.diverged);
}

/// Paper, Δ = 90°: the paper's 0.5 deg/h is one digit (±10%); against the closed form −0.5204
/// the multibody is 2.6% off (a small difference of large terms, where the sensor's sample
/// delay shows); bound 8%.
#[test]
fn positional_phase90_drift_matches_paper_and_sign() {
    let out = run(&scenario("paper-positional-phase90", &[]));
    let s = &out.summary;
    let drift = s.drift_deg_per_h.unwrap();
    println!("phase90: drift {drift} deg/h, closed form {}", s.analytic.drift_deg_per_h);
    assert!(
        rel(drift.abs(), 0.5) < 0.10,
        "|drift| {drift} not within the paper's one digit of 0.5 deg/h"
    );
    assert!(
        rel(drift, s.analytic.drift_deg_per_h) < 0.08,
        "drift {drift} vs closed form {}",
        s.analytic.drift_deg_per_h
    );
    assert_eq!(drift.signum(), s.analytic.drift_deg_per_h.signum());
    let tilt = s.tilt_amplitude_deg.unwrap();
    // Measured 0.19% above the closed form; bound 0.6%.
    assert!(
        rel(tilt, s.analytic.tilt_amplitude_deg) < 0.006,
        "tilt amplitude {tilt}° vs {}",
        s.analytic.tilt_amplitude_deg
    );
}

/// The deck follows the prescribed law with the gyro active: every step observed
/// (record_hz = 1/dt), hinge error < 1e-9 rad (docs/physics.md#exact-deck-motion: the 1e10 armature makes the
/// gyro's reaction accelerations ~1e-10 of the drive's).
#[test]
fn deck_tracks_prescribed_motion_within_1e_9_rad() {
    // 500 Hz needs dt ≤ 2 ms (the shipped 1/300 s allows 300 Hz).
    let out = run(&scenario(
        "paper-positional-phase0",
        &["sim.duration_s=60", "sim.timestep_s=0.002", "sim.record_hz=500", "sim.settle_s=10"],
    ));
    let e = out.summary.head.deck_tracking_error_rad;
    println!("deck tracking error {e:e} rad, {:e} m", out.summary.head.deck_tracking_error_m);
    assert!(e < 1e-9, "deck hinge tracking error {e:e} rad");
    assert!(out.summary.head.deck_tracking_error_m < 1e-9);
    assert!(out.samples.t_s.len() >= 30_000);
}

/// A constant acceleration a along the rotor axis (North), correction off, level still deck:
/// the pendulum settles at atan(a/g) from the vertical; the accelerometer's apparent vertical
/// gives the same. 1e-4 relative (the deck drive tracks to 1e-10 and the pendulum sits at its equilibrium); the pendulum (ζ = 0.7, ω_p = 61 rad/s) has settled
/// to e^{−42·4} after 4 s, so only the equilibrium is measured.
#[test]
fn constant_acceleration_deflects_pendulum_by_atan_a_over_g() {
    let a = 2.0;
    let sc = scenario(
        "paper-positional-phase0",
        &[
            "correction.mode=none",
            "sensor.kind=pendulum",
            "motion.pitch_amplitude_deg=0",
            "motion.roll_amplitude_deg=0",
            "sim.duration_s=5",
            "sim.settle_s=1",
            "vehicle.profile=[{t_s = 0.0, accel_m_s2 = 2.0}]",
        ],
    );
    let out = run(&sc);
    let o = out.samples.obs.last().unwrap();
    let want = (a / gyro_rig::base::units::G_M_S2).atan();
    let pend = o.pendulum_rad - o.beta_rad;
    let ideal = o.ideal_rad - o.beta_rad;
    println!("pendulum {pend}, ideal {ideal}, atan(a/g) {want}");
    assert!(rel(pend, want) < 1e-4, "pendulum deflection {pend} vs atan(a/g) = {want}");
    assert!(rel(ideal, want) < 1e-4, "apparent vertical {ideal} vs atan(a/g) = {want}");
}

/// Nutation under positional correction (docs/physics.md#nutation-and-bearing-damping). Still deck, ideal sensor, dt = 1 ms,
/// a kick of 0.02 rad/s about the inner axis. The envelope's growth rate is measured from
/// 0.4 s windows over 5–35 s.
fn nutation_rate(sets: &[&str]) -> (f64, f64, f64) {
    let mut all = vec![
        "motion.pitch_amplitude_deg=0",
        "motion.roll_amplitude_deg=0",
        "sim.duration_s=35",
        "sim.settle_s=5",
        "sim.timestep_s=0.001",
        "sim.record_hz=1000",
        "gyro.nutation_kick_rad_s=0.02",
    ];
    all.extend_from_slice(sets);
    let sc = scenario("paper-positional-phase0", &all);
    let out = run(&sc);
    let g = out.summary.model.clone();
    let (t, b) = (&out.samples.t_s, &out.samples.beta_rad);
    let w = drift::dominant_frequency(
        t,
        b,
        5.0,
        6.0,
        0.9 * g.nutation_rad_s,
        1.1 * g.nutation_rad_s,
        201,
    )
    .unwrap();
    let rate = drift::growth_rate(t, b, 5.0, 35.0, w, 0.4).unwrap();
    (rate, w, g.nutation_rad_s)
}

/// Without bearing damping the nutation pair grows at +ε/2 (linearised: s³ + ω_n² s + ε ω_n² = 0).
/// Measured 0.0486 1/s, 2.9% below ε/2 = 0.05 (the sensor's sample delay τ scales the rate by
/// cos(ω_n τ), 0.98 at dt = 1 ms, and the envelope is fitted over 30 s); bound 9%, 3× that.
#[test]
fn nutation_grows_at_half_epsilon_without_damping() {
    let (rate, w, wn) =
        nutation_rate(&["gyro.outer_damping_n_m_s_rad=0", "gyro.inner_damping_n_m_s_rad=0"]);
    println!("undamped nutation: growth {rate} 1/s at {w} rad/s (ω_n model {wn})");
    assert!(rel(rate, 0.05) < 0.09, "growth rate {rate} not within 9% of ε/2 = 0.05");
}

/// With the model's bearing damping (2e-4 N·m·s/rad) the nutation decays, at the rate of the
/// damped cubic's nutation root: measured −0.4672 against −0.4658 1/s (0.3%); bound 1%.
#[test]
fn nutation_decays_with_model_damping() {
    let (rate, w, _) = nutation_rate(&[]);
    let sc = scenario("paper-positional-phase0", &[]);
    let plant =
        gyro_rig::instruments::directional_gyro::physics::plant::Plant::new(&sc.resolve().plant)
            .unwrap();
    let g = plant.gyro;
    let roots = analytic::gimbal_roots(
        g.h_n_m_s,
        g.inner_inertia_kg_m2,
        g.outer_inertia_kg_m2,
        g.inner_damping_n_m_s_rad,
        g.outer_damping_n_m_s_rad,
        sc.correction.epsilon_per_s * g.h_n_m_s,
    );
    let (want, freq) = analytic::nutation_growth(&roots);
    println!("damped nutation: rate {rate} 1/s at {w} rad/s; linear theory {want} at {freq}");
    assert!(rate < 0.0, "nutation does not decay: {rate}");
    assert!(rel(rate, want) < 0.01, "decay {rate} vs cubic's root {want}");
}

/// The main job's contract, through the binary: `rig run --scenario … --json` prints exactly one
/// JSON object whose drift follows the reported closed form (−5.204 deg/h) and whose recording is a valid .rrd
/// (decoded by rerun's own decoder, with the tilt series at 50 Hz over 300 s).
#[test]
fn cli_run_json_prints_one_object_and_a_valid_recording() {
    let dir = common::out_dir("cli-run-json");
    let out = common::rig_cmd()
        .args(["run", "--scenario"])
        .arg(common::repo("scenarios/paper-positional-phase0.toml"))
        .args(["--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "stdout must be one JSON object: {text}");
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    let drift = v["drift_deg_per_h"].as_f64().unwrap();
    // Against the closed form the run reports: measured 0.15%; bound 0.5%, about 3× that.
    let cf = v["analytic"]["drift_deg_per_h"].as_f64().unwrap();
    assert!(rel(drift, cf) < 0.005, "{drift} vs closed form {cf}");
    let rrd = std::path::PathBuf::from(v["recording"].as_str().unwrap());
    let contents = gyro_rig::output::rerun::read_back(&rrd).expect("valid .rrd");
    let rows = contents.temporal_rows["plots/tilt/beta_deg"];
    assert_eq!(rows, 300 * 50 + 1, "one row per observation at 50 Hz plus t = 0");
}
