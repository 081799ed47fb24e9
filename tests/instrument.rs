//! The instrument on the rig: a correction law of the user's own (the relay example), the
//! digital controller (sensor bias and noise, sample-and-hold), the instrument's imperfections
//! (pendulous rotor and housing, Coulomb friction in the gimbal bearings, the spin drive), each
//! against its closed form (docs/physics.md#the-digital-controller, #instrument-imperfections,
//! #the-spin-drive), and models of the user's own (`rig check --model`, the marine DG).

mod common;

#[path = "../examples/relay.rs"]
#[allow(dead_code)]
mod relay;

use common::rel;
use gyro_rig::base::units::{deg, deg_per_h, rad};
use gyro_rig::estimate::drift::fit_trend;
use gyro_rig::instruments::directional_gyro::physics::correction::WithLaw;
use gyro_rig::instruments::directional_gyro::physics::plant::Plant;
use gyro_rig::instruments::directional_gyro::pipeline::{self, RunOptions};
use gyro_rig::instruments::directional_gyro::theory::analytic::{self, LoopModel, Rolling};

const STILL: [&str; 2] = ["motion.pitch_amplitude_deg=0", "motion.roll_amplitude_deg=0"];

fn with(base: &[&str], more: &[&str]) -> Vec<String> {
    base.iter().chain(more).map(|s| s.to_string()).collect()
}

fn scenario(name: &str, sets: &[String]) -> gyro_rig::config::scenario::Scenario {
    let v: Vec<&str> = sets.iter().map(String::as_str).collect();
    common::scenario(name, &v)
}

/// Mass of a body of the loaded model (kg).
fn body_mass(s: &gyro_rig::config::scenario::Scenario, body: &str) -> f64 {
    let p = Plant::new(&s.resolve().plant).unwrap();
    let ids = &p.ids;
    let id = match body {
        "rotor" => ids.rotor_body,
        "housing" => ids.housing_body,
        _ => unreachable!(),
    };
    p.model().body_mass()[id]
}

/// Slope of β (rad/s) over [t0, end] of a run's samples.
fn tilt_rate(out: &pipeline::GyroRun, t0: f64) -> f64 {
    let s = &out.samples;
    let t1 = *s.t_s.last().unwrap();
    fit_trend(&s.t_s, &s.beta_rad, t0, t1, &[1.0, 2.0]).unwrap().slope
}

/// The relay example's law runs through the pipeline (summary and recording): on a still deck
/// it erects H from 1° at its 2°/min to the edge of its 0.1° dead band, and when the deck turns
/// faster than the cut-out rate it leaves H alone.
#[test]
fn relay_example_erects_and_cuts_out() {
    let s = scenario("relay-erection", &with(&STILL, &["sim.duration_s=60", "sim.settle_s=50"]));
    let out_dir = common::out_dir("relay");
    let opts = RunOptions { out_dir: Some(out_dir.clone()), record: true, ..RunOptions::default() };
    let run = pipeline::run(&s, &opts.with_law(relay::RelayLaw::typical)).unwrap();
    assert_eq!(run.summary.mode, "relay");
    assert!(
        out_dir.join("relay-erection.rrd").is_file()
            && out_dir.join("relay-erection.json").is_file()
    );
    let beta = |r: &pipeline::GyroRun, t: f64| {
        let k = r.samples.t_s.iter().position(|&x| x >= t).unwrap();
        deg(r.samples.beta_rad[k])
    };
    // Erection at 2°/min: at 15 s, 1° − 0.5° = 0.5°; the on-off torque needs no settling, so
    // the 0.5·10⁻³° left is the first step's reading latency.
    let b15 = beta(&run, 15.0);
    println!("relay: β(15 s) = {b15:.5}°, β(60 s) = {:.5}°", beta(&run, 59.9));
    assert!((b15 - 0.5).abs() < 2e-3, "{b15}");
    // It stops where the reading enters the dead band, β = 0.1°: measured 0.0015° inside it
    // (the relay chatters at the edge while the nutation carries β across it, as the
    // resolution test shows); bound 0.005°.
    let b_end = beta(&run, 59.9);
    assert!((b_end - 0.1).abs() < 5e-3, "{b_end}");

    // Roll in quadrature: the deck turns at a constant θ_m·σ = 0.05 rad/s = 2.9°/s.
    let rolling = scenario(
        "relay-erection",
        &["motion.roll_phase_deg=90".into(), "sim.duration_s=60".into(), "sim.settle_s=30".into()],
    );
    let cut = relay::RelayLaw { cutout_rate_rad_s: rad(2.0), ..relay::RelayLaw::typical() };
    let r_cut =
        pipeline::run(&rolling, &RunOptions::default().with_law(move || cut.clone())).unwrap();
    let r_on =
        pipeline::run(&rolling, &RunOptions::default().with_law(relay::RelayLaw::typical)).unwrap();
    let (b_cut, b_on) = (beta(&r_cut, 59.9), beta(&r_on, 59.9));
    println!("relay on rolling deck: cut out {b_cut:.4}°, erecting {b_on:.4}°");
    // Cut out, H stays at 1° but for the free gyro's rectification (≈ 5e-6 rad/s · 60 s = 0.02°).
    assert!((b_cut - 1.0).abs() < 0.05, "{b_cut}");
    // Below the cut-out it erects: 2°/min for 60 s would take it past the dead band.
    assert!(b_on < 0.3, "{b_on}");
}

/// A sensor bias b on a still deck: positional correction nulls the reading s − b, so H holds
/// a mean tilt b. The window starts 3 loop time constants in (e^{−3} of the approach left, which
/// averages to 0.55% of b over the 90-s window; measured −0.55%): 3% is the acceptance bound.
#[test]
fn sensor_bias_gives_mean_tilt() {
    let s = scenario(
        "paper-positional-phase0",
        &with(&STILL, &["sensor.bias_deg=0.1", "sim.duration_s=120"]),
    );
    let tilt = common::run(&s).summary.tilt_mean_deg.unwrap();
    println!("bias 0.1°: tilt_mean_deg {tilt:.6}");
    assert!(rel(tilt, 0.1) < 0.03, "{tilt}");
}

/// Noise is deterministic for a seed, changes with the seed, and does not move the mean tilt.
#[test]
fn sensor_noise_is_seeded() {
    let base = with(&STILL, &["sensor.noise_deg_rms=0.05", "sim.duration_s=60"]);
    let a = common::run(&scenario("paper-positional-phase0", &base)).summary;
    let b = common::run(&scenario("paper-positional-phase0", &base)).summary;
    let c = common::run(&scenario(
        "paper-positional-phase0",
        &[&base[..], &["sensor.seed=1".to_string()]].concat(),
    ))
    .summary;
    assert_eq!(a.tilt_mean_deg, b.tilt_mean_deg);
    assert_eq!(a.drift_deg_per_h, b.drift_deg_per_h);
    assert_ne!(a.tilt_mean_deg, c.tilt_mean_deg);
    // White noise of 0.05° per 2-ms sample through the loop (correlation time 1/ε = 10 s): β's
    // RMS is 0.05°·√(ε·dt/2) = 5e-4°, and the standard deviation of its mean over the 30-s
    // window 5e-4°·√(2·10/30) = 4e-4°; bound 1.5e-3°, 3.6 of those (and 1/30 of the noise).
    println!("noise: tilt_mean {:?} {:?}", a.tilt_mean_deg, c.tilt_mean_deg);
    assert!(a.tilt_mean_deg.unwrap().abs() < 1.5e-3 && c.tilt_mean_deg.unwrap().abs() < 1.5e-3);
}

/// Sampling with a zero-order hold delays the torque by T/2 on average. The every-step loop
/// already holds each reading over its step (read at mid-step), so the sampled loop's extra
/// delay is (T − dt)/2: `with_sample_hold(T − dt)`. At Δ = 90° the drift is ∝ cos(γ₁ + lag),
/// γ₁ = 84.3°, so a 10-Hz controller (extra lag 0.048 rad at dt = 1/300 s) nearly halves it; the change from
/// every-step control is compared with the closed form's.
#[test]
fn drift_sensitivity_to_sample_rate() {
    let base = scenario("paper-positional-phase90", &[]);
    let sampled = scenario("paper-positional-phase90", &["correction.sample_hz=10".into()]);
    let d0 = common::run(&base).summary.drift_deg_per_h.unwrap();
    let d1 = common::run(&sampled).summary.drift_deg_per_h.unwrap();
    let m = LoopModel::of(&base.correction);
    let r = Rolling::single(&base.resolve().deck).unwrap();
    let c0 = deg_per_h(analytic::drift_rad_s(&m, &r));
    let c1 = deg_per_h(analytic::drift_rad_s(&m.with_sample_hold(0.1 - base.sim.timestep_s), &r));
    println!(
        "sample 10 Hz: multibody {d0:.5} → {d1:.5} (Δ {:.5}); closed form {c0:.5} → {c1:.5} (Δ {:.5})",
        d1 - d0,
        c1 - c0
    );
    // Measured 0.54% apart (the hold is a delay only to first order in σT); bound 2%, 3× that.
    assert!(rel(d1 - d0, c1 - c0) < 0.02, "multibody Δ {} closed form Δ {}", d1 - d0, c1 - c0);
}

/// A rotor whose centre of mass is l = 1 µm along H: on a still deck under positional
/// correction the drift is −m·g·l/H (measured to 4e-9 relative; 3% is the acceptance bound),
/// and on the paper's rolling it adds to the rolling drift (its rolling terms are of relative
/// order 5e-7).
#[test]
fn rotor_offset_along_spin_drifts_mgl_over_h() {
    let s = scenario(
        "paper-positional-phase0",
        &with(&STILL, &["gyro.rotor_offset_along_spin_m=1e-6", "sim.duration_s=120"]),
    );
    let m = body_mass(&s, "rotor");
    let out = common::run(&s).summary;
    let cf = deg_per_h(analytic::rotor_offset_drift_rad_s(m, 1e-6, out.model.h_n_m_s));
    let d = out.drift_deg_per_h.unwrap();
    println!("rotor offset 1 µm: drift {d:.6} deg/h, closed form −m·g·l/H = {cf:.6}");
    assert!(rel(d, cf) < 0.03, "{d} vs {cf}");

    let rolling =
        scenario("paper-positional-phase0", &["gyro.rotor_offset_along_spin_m=1e-6".into()]);
    let plain = scenario("paper-positional-phase0", &[]);
    let extra = common::run(&rolling).summary.drift_deg_per_h.unwrap()
        - common::run(&plain).summary.drift_deg_per_h.unwrap();
    println!("rotor offset under rolling: extra drift {extra:.6} deg/h vs {cf:.6}");
    // Measured 8.6e-5 apart (the rolling's finite-angle terms); 3× that.
    assert!(rel(extra, cf) < 3e-4, "{extra} vs {cf}");
}

/// A pendulous housing (centre of mass d = 1 mm along its z): on the rolling deck (Δ = 0) the
/// positional loop holds the extra tilt β̇/ε of its mean tilt rate, and it turns the mean tilt
/// into a drift m_h·g·d·⟨s⟩/H. At Δ = 90° the tilt term vanishes (cos Δ).
#[test]
fn housing_offset_tilts_and_drifts() {
    let d_m = 1e-3;
    let set = format!("gyro.housing_offset_along_normal_m={d_m}");
    let mut rates = Vec::new();
    for phase in [0.0, 90.0] {
        let ph = format!("motion.roll_phase_deg={phase}");
        let plain =
            common::run(&scenario("paper-positional-phase0", std::slice::from_ref(&ph))).summary;
        let s = scenario("paper-positional-phase0", &[ph, set.clone()]);
        let m_h = body_mass(&s, "housing");
        let off = common::run(&s).summary;
        let h = off.model.h_n_m_s;
        let eps = s.correction.epsilon_per_s;
        // The closed form the run reports in its summary's `analytic` (deg/h → rad/s), held by
        // the positional loop as the extra tilt β̇/ε.
        let reported = off
            .analytic
            .housing_offset_tilt_rate_deg_per_h
            .expect("the summary reports the housing's tilt rate");
        let tilt_cf = deg(reported / deg_per_h(1.0) / eps);
        let tilt = off.tilt_mean_deg.unwrap() - plain.tilt_mean_deg.unwrap();
        let drift_cf = deg_per_h(analytic::housing_offset_drift_rad_s(
            m_h,
            d_m,
            h,
            rad(off.tilt_mean_deg.unwrap()),
        ));
        let drift = off.drift_deg_per_h.unwrap() - plain.drift_deg_per_h.unwrap();
        println!(
            "housing offset, Δ = {phase}: extra tilt {tilt:.6}° (closed form {tilt_cf:.6}°), extra drift {drift:.5} (closed form {drift_cf:.5}) deg/h"
        );
        rates.push((tilt, tilt_cf, drift, drift_cf));
    }
    // Measured at Δ = 0: tilt 0.08%, drift 0.11% from the closed forms (leading order in
    // the deck amplitudes); 0.5% is about 3× that.
    let (tilt, tilt_cf, drift, drift_cf) = rates[0];
    assert!(rel(tilt, tilt_cf) < 5e-3, "{tilt} vs {tilt_cf}");
    assert!(rel(drift, drift_cf) < 5e-3, "{drift} vs {drift_cf}");
    // At Δ = 90° the extra tilt measured 0.02% of the Δ = 0 value; bound 1%. (The drift there,
    // −0.285 deg/h against −0.317 from the mean tilt alone, is the housing's azimuth swing at σ:
    // held against the forms with the gimbals' dynamics in tests/composition.rs.)
    let (tilt90, _, _, _) = rates[1];
    assert!(tilt90.abs() < 0.01 * tilt_cf.abs(), "{tilt90}");
}

/// Coulomb friction M_f in the outer bearing: a torque below M_f is held by the stuck bearing,
/// so positional correction from 0.3° stops at the dead band β = M_f/(ε·H). Measured at 60 s
/// (6 time constants: the approach leaves +1%, MuJoCo's soft friction creeps −0.3%).
#[test]
fn outer_friction_dead_band() {
    for mf in [5e-6, 1e-5] {
        let s = scenario(
            "paper-positional-phase0",
            &with(
                &STILL,
                &[
                    &format!("gyro.outer_friction_n_m={mf}"),
                    "gyro.initial_tilt_deg=0.3",
                    "sim.duration_s=60",
                    "sim.settle_s=50",
                ],
            ),
        );
        let out = common::run(&s);
        let beta = deg(*out.samples.beta_rad.last().unwrap());
        // The closed form the run reports in its summary's `analytic`.
        let band = out
            .summary
            .analytic
            .outer_friction_dead_band_deg
            .expect("the summary reports the dead band");
        println!("outer friction {mf}: β(60 s) = {beta:.5}°, dead band M_f/(εH) = {band:.5}°");
        assert!(rel(beta, band) < 0.03, "{beta} vs {band}");
    }
}

/// Coulomb friction M_f in the inner bearing on the rolling deck, free gyro (no correction):
/// the mean tilt rate −(2/π)·M_f·φ_m·sin Δ/H, measured as the change of β's slope against the
/// frictionless gyro, at Δ = 90° (full) and Δ = 0 (none).
#[test]
fn inner_friction_tilt_rate() {
    let mf = 2e-6;
    for phase in [90.0, 0.0] {
        let base = [
            "correction.mode=none".to_string(),
            format!("motion.roll_phase_deg={phase}"),
            "sim.duration_s=120".into(),
        ];
        let plain = common::run(&scenario("paper-positional-phase0", &base));
        let s = scenario(
            "paper-positional-phase0",
            &[&base[..], &[format!("gyro.inner_friction_n_m={mf}")]].concat(),
        );
        let fric = common::run(&s);
        let rate = tilt_rate(&fric, 30.0) - tilt_rate(&plain, 30.0);
        // The closed form the run reports in its summary's `analytic` (deg/h → rad/s).
        let cf = fric
            .summary
            .analytic
            .inner_friction_tilt_rate_deg_per_h
            .expect("the summary reports it")
            / deg_per_h(1.0);
        println!(
            "inner friction {mf}, Δ = {phase}: tilt rate {rate:.4e} rad/s, closed form {cf:.4e}"
        );
        let scale = analytic::inner_friction_tilt_rate_rad_s(
            mf,
            fric.summary.model.h_n_m_s,
            &Rolling { roll_phase_rad: rad(90.0), ..Rolling::single(&s.resolve().deck).unwrap() },
        );
        // Measured within 0.02% (Δ = 90°) and 0.4% (Δ = 0) of the Δ = 90° rate; bound 1.5%.
        assert!((rate - cf).abs() < 0.015 * scale.abs(), "{rate} vs {cf}");
    }
}

/// `rig check --model` names every element a model lacks or gets wrong (here a renamed inner
/// joint and a spin axis turned), exit code 2; the built-in model passes.
#[test]
fn check_model_names_missing_and_wrong_elements() {
    let rig = env!("CARGO_BIN_EXE_rig");
    let ok = std::process::Command::new(rig)
        .args(["check", "--model"])
        .arg(common::repo("models/directional_gyro.xml"))
        .output()
        .unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let xml = std::fs::read_to_string(common::repo("models/directional_gyro.xml")).unwrap();
    let broken = xml
        .replace(r#"<joint name="inner" type="hinge""#, r#"<joint name="inner_axis" type="hinge""#)
        .replace(r#"joint="inner""#, r#"joint="inner_axis""#)
        .replace(
            r#"<joint name="spin" type="hinge" axis="0 1 0""#,
            r#"<joint name="spin" type="hinge" axis="0 0 1""#,
        );
    let dir = common::out_dir("check-model");
    let path = dir.join("broken.xml");
    std::fs::write(&path, broken).unwrap();
    let bad =
        std::process::Command::new(rig).args(["check", "--model"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert!(err.contains(r#"no joint named "inner""#), "{err}");
    assert!(err.contains(r#"joint "spin" has axis (0, 0, 1)"#), "{err}");
}

/// A relative `sim.model_path` in a scenario file is found next to the file, wherever the
/// command runs from.
#[test]
fn model_path_is_relative_to_the_scenario_file() {
    let dir = common::out_dir("model-path");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::copy(common::repo("models/directional_gyro.xml"), dir.join("sub/gyro.xml")).unwrap();
    std::fs::write(dir.join("sub/s.toml"), "[sim]\nmodel_path = \"gyro.xml\"\n").unwrap();
    let s = gyro_rig::config::scenario::Scenario::load(&dir.join("sub/s.toml"), &[]).unwrap();
    assert!(Plant::new(&s.resolve().plant).is_ok(), "{:?}", s.sim.model_path);
}

/// The second shipped model, the heavier marine DG (H = 0.766 N·m·s, 15× the built-in), on the
/// paper's rolling with positional correction: the rig reads its H from the file, and the
/// drift and tilt amplitude follow the closed form, which does not depend on H. Measured
/// +0.02% (drift) and +0.24% (tilt) from the closed form; bounds 0.25% and 1% (about 3× the
/// aviation DG's +0.07% and 0.3%, the larger of the two instruments).
#[test]
fn marine_model_regression() {
    let s = common::scenario("marine-positional-phase0", &[]);
    let model = gyro_rig::physics::model::load_model(s.sim.model_path.as_deref().unwrap()).unwrap();
    assert_eq!(Plant::contract_problems(&model), Vec::<String>::new());
    let out = common::run(&s).summary;
    let h = out.model.h_n_m_s;
    assert!((h - 3.0625e-4 * 2500.0).abs() < 1e-12, "H = {h}");
    let (d, dc) = (out.drift_deg_per_h.unwrap(), out.analytic.drift_deg_per_h);
    let (a, ac) = (out.tilt_amplitude_deg.unwrap(), out.analytic.tilt_amplitude_deg);
    println!(
        "marine DG: H {h}, ω_n {:.1}; drift {d:.4} vs {dc:.4}, tilt {a:.5} vs {ac:.5}",
        out.model.nutation_rad_s
    );
    assert!(rel(d, dc) < 2.5e-3, "{d} vs {dc}");
    assert!(rel(a, ac) < 1e-2, "{a} vs {ac}");
}

/// The spin drive's stiffness enters the gimbal rectification: a stiff servo makes the rotor
/// follow the housing's roll about H (its inertia J adds to the housing's), a soft one does
/// not, and one with rate kv/J ≈ σ acts as a damping along H. Free gyro; the change of β's
/// slope between two stiffnesses against the closed form's change, at Δ = 0 (kv/J = 100 and
/// 0.1 rad/s) and Δ = 90° (100 and 1 rad/s).
#[test]
fn spin_drive_stiffness_in_rectification() {
    for (phase, stiff, soft) in [(0.0, 2e-3, 2e-6), (90.0, 2e-3, 2e-5)] {
        let run = |kv: f64| {
            let s = scenario(
                "paper-positional-phase0",
                &[
                    "correction.mode=none".into(),
                    "sim.duration_s=120".into(),
                    format!("motion.roll_phase_deg={phase}"),
                    format!("gyro.spin_servo_kv_n_m_s_rad={kv}"),
                ],
            );
            let out = common::run(&s);
            let g = out.summary.model.h_n_m_s;
            let j = g / out.summary.model.rotor_speed_rad_s;
            (
                tilt_rate(&out, 30.0),
                analytic::spin_drive_rectification_rate_rad_s(
                    j,
                    kv,
                    g,
                    &Rolling::single(&s.resolve().deck).unwrap(),
                ),
            )
        };
        let ((m1, c1), (m2, c2)) = (run(stiff), run(soft));
        println!(
            "spin drive, Δ = {phase}: kv {stiff} → {soft}: tilt rate change {:.4e} rad/s, closed form {:.4e}",
            m1 - m2,
            c1 - c2
        );
        // Measured 0.03% apart at both phases; bound 0.1%.
        assert!(rel(m1 - m2, c1 - c2) < 1e-3, "{} vs {}", m1 - m2, c1 - c2);
    }
}

/// The slip-type spin motor (Kloss's curve, T_k = 0.01 N·m at s_k = 0.25): near synchronous
/// speed a servo of stiffness 2·T_k/(s_k·Ω) = 3.2e-5 N·m·s/rad (kv/J = 1.6 rad/s, comparable
/// with σ), so its rectification is that closed form's, against the stiff model servo, and the
/// same as a servo of that stiffness. Free gyro, Δ = 45° (both terms).
#[test]
fn induction_spin_motor_acts_as_its_stiffness() {
    let base = [
        "correction.mode=none".to_string(),
        "sim.duration_s=120".into(),
        "motion.roll_phase_deg=45".into(),
    ];
    let run = |more: &[&str]| {
        let s = scenario(
            "paper-positional-phase0",
            &[&base[..], &more.iter().map(|m| m.to_string()).collect::<Vec<_>>()].concat(),
        );
        let out = common::run(&s);
        (tilt_rate(&out, 30.0), out.summary.model, Rolling::single(&s.resolve().deck).unwrap())
    };
    let (induction, model, r) = run(&["gyro.spin_motor=induction"]);
    let (servo_same, _, _) = run(&["gyro.spin_servo_kv_n_m_s_rad=3.2e-5"]);
    let (stiff, _, _) = run(&[]);
    let j = model.h_n_m_s / model.rotor_speed_rad_s;
    let h = model.h_n_m_s;
    let cf = analytic::spin_drive_rectification_rate_rad_s(j, 3.2e-5, h, &r)
        - analytic::spin_drive_rectification_rate_rad_s(j, 2e-3, h, &r);
    println!(
        "induction motor: tilt rate {induction:.5e}, servo of its stiffness {servo_same:.5e}, stiff servo {stiff:.5e}; change {:.4e} vs closed form {cf:.4e}",
        induction - stiff
    );
    // The slip stays ~1e-8 (no drag on the spin bearing), where the curve is linear to 1e-8:
    // the motor and the equivalent servo agree (measured: to all six printed digits); bound
    // 1e-4 of the rate. The change against the stiff servo: measured 0.14% from the closed
    // form; bound 0.5%.
    assert!((induction - servo_same).abs() < 1e-4 * stiff.abs(), "{induction} vs {servo_same}");
    assert!(rel(induction - stiff, cf) < 5e-3, "{} vs {cf}", induction - stiff);
}

/// The torque limit and the sensor's resolution in the loop, on a still deck from 0.3°:
/// positional correction limited to M_max erects at M_max/H until ε·H·|s| falls below M_max;
/// a reading rounded to q stops the loop where it rounds to zero, |s| < q/2.
#[test]
fn torque_limit_and_resolution() {
    let limited = scenario(
        "paper-positional-phase0",
        &with(
            &STILL,
            &[
                "gyro.initial_tilt_deg=0.3",
                "correction.max_torque_n_m=1e-6",
                "sim.duration_s=60",
                "sim.settle_s=50",
            ],
        ),
    );
    let out = common::run(&limited);
    let k = out.samples.t_s.iter().position(|&t| t >= 20.0).unwrap();
    let h = out.summary.model.h_n_m_s;
    // At 20 s: 0.3° − (M_max/H)·20 s = 0.3° − 0.0229° (the unlimited law would be at 0.3°·e^{−2}).
    let want = 0.3 - deg(1e-6 / h * 20.0);
    let got = deg(out.samples.beta_rad[k]);
    println!("torque limit: β(20 s) = {got:.5}°, 0.3° − (M_max/H)·t = {want:.5}°");
    // The limit holds from the first step (ε·H·s = 2.6e-5 ≫ 1e-6): only the nutation the
    // start leaves (≈ 1e-5°) separates them; bound 1e-4°.
    assert!((got - want).abs() < 1e-4, "{got} vs {want}");

    let rounded = scenario(
        "paper-positional-phase0",
        &with(
            &STILL,
            &[
                "gyro.initial_tilt_deg=0.3",
                "sensor.resolution_deg=0.1",
                "sim.duration_s=60",
                "sim.settle_s=50",
            ],
        ),
    );
    let out = common::run(&rounded);
    let end = deg(*out.samples.beta_rad.last().unwrap());
    println!("resolution 0.1°: β(60 s) = {end:.5}° (stops below q/2 = 0.05°)");
    // It stops once the reading rounds to zero: measured 5.6e-4° inside q/2 — at the edge the
    // nutation (20 Hz, 5e-5° here) carries β back and forth across it, and every switch-on
    // precesses H a little further until the nutation has decayed; bound 2e-3°.
    assert!(end < 0.05 && end > 0.05 - 2e-3, "{end}");
}

/// The contract checks the wiring, not only the names: a correction motor that drives the
/// inner joint (the run then drifted −31.2 against −5.2 deg/h) and an accelerometer on the
/// rolling centre (where the rolling's z_c·θ̈ is missing) are both refused, by `rig check
/// --model` and by a run, naming what is wrong and what the rig needs.
#[test]
fn check_model_names_miswired_actuators_and_misplaced_sensors() {
    let rig = env!("CARGO_BIN_EXE_rig");
    let xml = std::fs::read_to_string(common::repo("models/directional_gyro.xml")).unwrap();
    let dir = common::out_dir("check-model-wiring");
    let cases = [
        (
            "inner-motor",
            xml.replace(
                r#"<motor name="correction_motor" joint="outer""#,
                r#"<motor name="correction_motor" joint="inner""#,
            ),
            r#"actuator "correction_motor" drives joint "inner"; the rig needs joint "outer""#,
        ),
        (
            "accel-at-rolling-centre",
            xml.replace(
                r#"<accelerometer name="accel" site="accel_site"/>"#,
                r#"<accelerometer name="accel" site="rolling_centre"/>"#,
            ),
            r#"sensor "accel" sits on body "deck""#,
        ),
        (
            "accel-off-centre",
            xml.replace(
                r#"<site name="accel_site" pos="0 0 0""#,
                r#"<site name="accel_site" pos="0 0 0.05""#,
            ),
            r#"sensor "accel" sits at (0, 0, 0.05) in the housing"#,
        ),
    ];
    for (name, text, want) in cases {
        assert_ne!(text, xml, "{name}: the replacement did not apply");
        let path = dir.join(format!("{name}.xml"));
        std::fs::write(&path, text).unwrap();
        let o =
            std::process::Command::new(rig).args(["check", "--model"]).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        println!("{name}: {err}");
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        let o = std::process::Command::new(rig)
            .args(["run", "--mode", "positional", "--no-record", "--no-plots", "--set"])
            .arg(format!("sim.model_path={}", path.display()))
            .current_dir(&dir)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(2),
            "{name}: a run refuses it too: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(String::from_utf8_lossy(&o.stderr).contains(want));
    }
}

/// The relay example takes the rig's own flags: `--help` prints them (it used to read "--help"
/// as a scenario file), `--set KEY=VALUE` overrides (it took `--set` for a value), `--out DIR`
/// writes there (it had no `--out`).
#[test]
fn relay_example_takes_the_rigs_flags() {
    let exe =
        std::path::Path::new(env!("CARGO_BIN_EXE_rig")).parent().unwrap().join("examples/relay");
    assert!(exe.is_file(), "{} not built (cargo test builds the examples)", exe.display());
    let o = std::process::Command::new(&exe).arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success()
            && help.contains("--out")
            && help.contains("--set")
            && help.contains("--scenario"),
        "{help}"
    );
    let dir = common::out_dir("relay-flags");
    let o = std::process::Command::new(&exe)
        .args([
            "--set",
            "sim.duration_s=20",
            "--set",
            "sim.settle_s=10",
            "--no-record",
            "--no-plots",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = common::read_json(&dir.join("relay-erection.json"));
    assert_eq!(j["mode"], "relay");
    assert_eq!(
        j["provenance"]["overrides"],
        serde_json::json!(["sim.duration_s=20", "sim.settle_s=10"])
    );
    let o = std::process::Command::new(&exe).args(["--set", "sim.duration_s"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
}
