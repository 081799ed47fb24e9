//! Numerical verification: each test is named for the law it checks.

mod common;
use common::{out_dir, rel, run, scenario};
use gyro_rig::instruments::directional_gyro::physics::plant::{BUILTIN_MODEL, Plant};
use gyro_rig::motion::DeckMotion;
use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Vector3};

/// Still deck, correction on, no vehicle motion, no Earth rate: nothing can turn H in azimuth
/// on average, so the measured drift must vanish: measured 8.9e-7 deg/h over 600 s (the
/// decaying nutation's leak into the fitted slope), bound 2.7e-6 deg/h, for both sensors. A nutation kick (0.05 rad/s about the inner axis) gives the correction loop
/// something to do: without it H stays exactly level and the test would be trivial.
#[test]
fn still_deck_with_correction_has_no_drift() {
    for sensor in ["ideal", "pendulum"] {
        let out = run(&scenario(
            "paper-positional-phase0",
            &[
                "motion.pitch_amplitude_deg=0",
                "motion.roll_amplitude_deg=0",
                "sim.duration_s=600",
                "gyro.nutation_kick_rad_s=0.05",
                "sim.settle_s=5",
                &format!("sensor.kind={sensor}"),
            ],
        ));
        let s = &out.summary;
        let drift = s.drift_deg_per_h.unwrap();
        println!(
            "still deck, {sensor} sensor: drift {drift:e} deg/h, azimuth swing {:e}°, tilt amplitude {:e}°",
            s.azimuth_swing_deg.unwrap(),
            s.tilt_amplitude_deg.unwrap()
        );
        // The kick's nutation is still alive in the window (it decays at ≈ 0.5 1/s; settle_s = 5
        // keeps ~8% of it): the estimate is not taken on an exact fixed point.
        assert!(s.azimuth_swing_deg.unwrap() > 1e-4);
        assert!(!s.head.diverged);
        assert!(drift.abs() < 2.7e-6, "{sensor}: still-deck drift {drift} deg/h");
    }
}

/// What the free gyro conserves, computed from MjData body by body.
#[derive(Debug, Clone, Copy)]
struct Invariants {
    /// Angular momentum of outer gimbal + housing + rotor + pendulum about the gimbal centre,
    /// along the outer axis (N·m·s).
    l_axis: f64,
    /// |L| of the same system (N·m·s), the scale for l_axis.
    l_norm: f64,
    /// Kinetic energy of the gimbal bodies + their gravity potential relative to the gimbal
    /// centre (J).
    energy_j: f64,
    /// The rotor's absolute spin rate about its symmetry axis (rad/s).
    spin_rad_s: f64,
}

fn invariants(plant: &mut Plant) -> Invariants {
    plant.data.forward();
    let ids = plant.ids.clone();
    let bodies = [ids.outer_body, ids.housing_body, ids.rotor_body, ids.pendulum_body];
    let m = plant.model();
    let mass: Vec<f64> = bodies.iter().map(|&b| m.body_mass()[b]).collect();
    let inertia: Vec<[f64; 3]> = bodies.iter().map(|&b| m.body_inertia()[b]).collect();
    let g = -m.opt().gravity[2];
    let d = &plant.data;
    let centre = Vector3::from(d.xpos()[ids.instrument_body]);
    let r_inst = Matrix3::from_row_slice(&d.xmat()[ids.instrument_body]);
    let axis = r_inst * Vector3::z(); // outer gimbal axis (deck normal)
    let (mut l, mut energy) = (Vector3::zeros(), 0.0);
    for (k, &b) in bodies.iter().enumerate() {
        // 6D velocity at the body's centre of mass, in its principal-inertia frame.
        let v6 = d.object_velocity(MjtObjBase::mjOBJ_BODY, b, true);
        let (w, v) = (Vector3::new(v6[0], v6[1], v6[2]), Vector3::new(v6[3], v6[4], v6[5]));
        let r = Matrix3::from_row_slice(&d.ximat()[b]);
        let i = Vector3::from(inertia[k]);
        let com = Vector3::from(d.xipos()[b]);
        l += r * i.component_mul(&w) + mass[k] * (com - centre).cross(&(r * v));
        energy += 0.5 * mass[k] * v.norm_squared()
            + 0.5 * w.dot(&i.component_mul(&w))
            + mass[k] * g * (com.z - centre.z);
    }
    let r_rotor = Matrix3::from_row_slice(&d.xmat()[ids.rotor_body]);
    let spin_axis = r_rotor * Vector3::y();
    let v6 = d.object_velocity(MjtObjBase::mjOBJ_BODY, ids.rotor_body, false);
    let spin = Vector3::new(v6[0], v6[1], v6[2]).dot(&spin_axis);
    Invariants { l_axis: l.dot(&axis), l_norm: l.norm(), energy_j: energy, spin_rad_s: spin }
}

/// Free gyro: no correction, frictionless bearings, undamped pendulum, spin servo removed
/// (kv = 0: it would exchange energy with the rotor), still deck. The only external torques on
/// the gimbal system are the bearing reactions perpendicular to the outer axis and gravity on
/// the pendulum bob, which is horizontal because the outer axis is vertical: so the angular
/// momentum about the gimbal centre along the outer axis is conserved exactly (the transverse
/// components are not: the deck's bearings carry them), and so is the energy (kinetic +
/// gravity potential; the 1e10-armature deck moves by < 1e-12 rad, its work is ~1e-17 J).
/// The rotor's absolute spin about its symmetry axis is conserved too (axisymmetric, no axial
/// torque). Runs 60 s at `dt` and returns the largest relative changes seen (every 0.1 s):
/// (axial momentum / |L|, energy, spin).
///
/// Initial state: H tilted 0.3 rad, gimbal rates 0.2 and 0.3 rad/s, pendulum at 0.1 rad, so
/// that nutation, precession and pendulum swing all exchange momentum and energy.
fn free_gyro(dt: f64) -> (f64, f64, f64) {
    let dir = out_dir(&format!("trust-free-gyro-{dt}"));
    let servo = r#"<velocity name="spin_motor" joint="spin" kv="2e-3"/>"#;
    assert!(BUILTIN_MODEL.contains(servo), "built-in model's spin servo changed");
    let xml = dir.join("free_gyro.xml");
    std::fs::write(
        &xml,
        BUILTIN_MODEL.replace(servo, r#"<velocity name="spin_motor" joint="spin" kv="0"/>"#),
    )
    .unwrap();
    let sc = scenario(
        "paper-positional-phase0",
        &[
            "correction.mode=none",
            "motion.pitch_amplitude_deg=0",
            "motion.roll_amplitude_deg=0",
            "gyro.outer_damping_n_m_s_rad=0",
            "gyro.inner_damping_n_m_s_rad=0",
            "gyro.pendulum_damping_ratio=0",
            &format!("sim.timestep_s={dt}"),
            &format!("sim.model_path={:?}", xml.display().to_string()),
        ],
    );
    let motion = DeckMotion::of(&sc.resolve());
    let mut plant = Plant::new(&sc.resolve().plant).unwrap();
    plant.reset(&motion);
    let ids = plant.ids.clone();
    {
        let qpos = plant.data.qpos_mut();
        qpos[ids.inner_qpos] = 0.3;
        qpos[ids.pendulum_qpos] = 0.1;
    }
    {
        let qvel = plant.data.qvel_mut();
        qvel[ids.inner_dof] = 0.2;
        qvel[ids.outer_dof] = 0.3;
    }
    plant.data.ctrl_mut()[ids.spin_act] = 0.0;
    let start = invariants(&mut plant);
    println!("initial: {start:?}");
    let dt = plant.timestep_s;
    let n = (60.0 / dt).round() as u64;
    let (mut dl, mut de, mut ds) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let t = i as f64 * dt;
        plant.set_torques(0.0, 0.0);
        plant.drive_deck(&motion.joints(t + 0.5 * dt), 0.5 * dt);
        plant.step();
        if (i + 1) % ((0.1 / dt).round() as u64) == 0 {
            let now = invariants(&mut plant);
            dl = dl.max((now.l_axis - start.l_axis).abs() / start.l_norm);
            de = de.max(rel(now.energy_j, start.energy_j));
            ds = ds.max(rel(now.spin_rad_s, start.spin_rad_s));
        }
    }
    let end = invariants(&mut plant);
    println!("after 60 s: {end:?}");
    println!(
        "max relative change over 60 s at dt = {dt} s: L_axis {dl:e} (of |L|), energy {de:e}, spin {ds:e}"
    );
    assert!(plant.healthy());
    // The motion is not trivial: the axial momentum is a sizeable part of |L| and the
    // gimbals really moved.
    assert!(start.l_axis.abs() > 0.1 * start.l_norm, "{start:?}");
    assert!((plant.data.qpos()[ids.inner_qpos] - 0.3).abs() > 1e-3);
    (dl, de, ds)
}

/// The conservation laws above to 1e-8 relative over 60 s, at dt = 1 ms
/// (ω_n·dt = 0.125). RK4's global error falls as dt⁴; measured at the rig's default 2 ms the
/// axial momentum is off by 1.9e-8 of |L| (above the bound), so halving dt gives ≈ 16× less,
/// ≈ 1e-9. The 2 ms run is also used to check that what is measured is truncation error
/// converging at (at least nearly) RK4's order: halving dt must shrink every error by > 8×
/// (2³: one order of slack for the pre-asymptotic regime), not roundoff or a modelling leak,
/// which would not shrink.
#[test]
fn free_gyro_conserves_axial_angular_momentum_energy_and_spin() {
    let coarse = free_gyro(0.002);
    let (dl, de, ds) = free_gyro(0.001);
    // Measured at 1 ms: 6.6e-10, 3.6e-12, 5.9e-10; bounds 3× those.
    assert!(dl < 2e-9, "axial angular momentum changed by {dl:e} of |L|");
    assert!(de < 1.2e-11, "energy changed by {de:e}");
    assert!(ds < 1.8e-9, "rotor spin changed by {ds:e}");
    let ratios = (coarse.0 / dl, coarse.1 / de, coarse.2 / ds);
    println!("error ratios 2 ms / 1 ms: {ratios:?}");
    assert!(
        ratios.0 > 8.0 && ratios.1 > 8.0 && ratios.2 > 8.0,
        "not converging at RK4's order: {ratios:?}"
    );
}

/// Timestep convergence of the paper's drift at Δ = 0 and Δ = 90° (where the drift is a small
/// difference of large terms and any sensor latency shows): dt = 1, 2 and 3.9 ms, the last at
/// ω_n·dt = 0.488, just inside scenario::MAX_OMEGA_DT = 0.5. The controller reads the sensor at
/// the current state and holds its mid-step value, so what remains is RK4's own error.
/// Measured (300 s runs), relative to 1 ms: Δ = 0: 9.8e-7 (2 ms), 4.6e-6 (3.9 ms);
/// Δ = 90°: 1.9e-6 (2 ms), 9.8e-6 (3.9 ms). Each bound is about 3× its measured value; a
/// sensor one step stale would move Δ = 90° by 3% over this range.
#[test]
fn paper_drift_converges_in_timestep() {
    let drift = |phase: &str, dt: &str| {
        let out = run(&scenario(
            &format!("paper-positional-phase{phase}"),
            &[&format!("sim.timestep_s={dt}")],
        ));
        (out.summary.drift_deg_per_h.unwrap(), out.summary.model.nutation_dt)
    };
    for (phase, tol2, tol4) in [("0", 3e-6, 1.5e-5), ("90", 6e-6, 3e-5)] {
        let (d1, x1) = drift(phase, "0.001");
        let (d2, x2) = drift(phase, "0.002");
        let (d4, x4) = drift(phase, "0.0039");
        println!(
            "Δ = {phase}: drift at dt 1 ms (ω_n·dt {x1:.3}): {d1}, 2 ms ({x2:.3}): {d2} (rel {:e}), 3.9 ms ({x4:.3}): {d4} (rel {:e})",
            rel(d2, d1),
            rel(d4, d1)
        );
        assert!(rel(d2, d1) < tol2, "Δ = {phase}: drift {d2} at 2 ms vs {d1} at 1 ms");
        // At the bound itself: the bound is safe for the drift.
        assert!(
            rel(d4, d1) < tol4,
            "Δ = {phase}: drift {d4} at 3.9 ms (ω_n·dt = {x4}) vs {d1} at 1 ms"
        );
    }
}

/// Gimbal rectification (a multibody effect the simplified equations lack): on the paper's
/// rolling a free gyro (no correction) tilts steadily, b = slope of β. Scaling laws, each from
/// two 120-s runs: b ∝ 1/H (2× rotor speed → ½ b), b ∝ θ_m (2× → 2b), b independent of the
/// bearing damping at Δ = 0 (the damping term goes as sin Δ), and the positional loop holds
/// the offset β = b/ε (the closed form's window mean, `analytic.tilt_mean_deg`). Tolerances: 3× the deviation measured (printed).
#[test]
fn gimbal_rectification_tilts_a_free_gyro_as_a_constant_moment() {
    let free = |sets: &[&str]| {
        let mut all = vec![
            "correction.mode=none",
            "sim.duration_s=120",
            "sim.settle_s=10",
            "sim.timestep_s=0.0019",
        ];
        all.extend_from_slice(sets);
        common::scenario("paper-positional-phase0", &all)
    };
    let scs = [
        free(&[]),
        free(&["gyro.rotor_speed_rad_s=5000"]),
        free(&["motion.pitch_amplitude_deg=5.7295780"]),
        free(&["gyro.outer_damping_n_m_s_rad=0", "gyro.inner_damping_n_m_s_rad=0"]),
        common::scenario("paper-positional-phase0", &["sim.timestep_s=0.0019"]),
    ];
    let outs = common::run_all(&scs);
    let b: Vec<f64> =
        outs.iter().map(|o| o.summary.tilt_rate_deg_per_h.unwrap().to_radians() / 3600.0).collect();
    let offset = outs[4].summary.tilt_mean_deg.unwrap().to_radians();
    let offset_cf = outs[4].summary.analytic.tilt_mean_deg.unwrap().to_radians();
    let (e_h, e_th, e_damp, e_off) =
        (rel(b[1], b[0] / 2.0), rel(b[2], 2.0 * b[0]), rel(b[3], b[0]), rel(offset, offset_cf));
    println!(
        "free-gyro tilt rate b = {:e} rad/s; H doubled {:e} ({e_h:.2e}), θ_m doubled {:e} ({e_th:.2e}), damping off {:e} ({e_damp:.2e}); positional offset {offset:e} vs closed form {offset_cf:e} ({e_off:.2e})",
        b[0], b[1], b[2], b[3]
    );
    assert!(b[0].abs() > 1e-6, "no rectified tilt: {:e}", b[0]);
    // Measured: 1/H 5.5e-5, θ_m 6.9e-3 (θ_m² terms at 5.7°), damping 7.3e-5 (the damping term
    // goes as sin Δ = 0), offset 2.1e-2 against the closed form (b/ε with the loop's start
    // transient over the window; the remaining 2% is a torque ∝ z_c/H, independent of the
    // bearing damping, that the free-gyro rate leaves out). Bounds 3× those.
    assert!(e_h < 2e-4, "H doubled: {:e} vs {:e}", b[1], b[0] / 2.0);
    assert!(e_th < 2e-2, "θ_m doubled: {:e} vs {:e}", b[2], 2.0 * b[0]);
    assert!(e_damp < 2.5e-4, "damping off: {:e} vs {:e}", b[3], b[0]);
    assert!(e_off < 0.063, "positional offset {offset:e} vs closed form {offset_cf:e}");
}

/// The rectified tilt rate against its closed form (src/theory/analytic.rs,
/// docs/physics.md#gimbal-rectification) at eight roll phases, paper rolling. Error on the
/// closed form's amplitude over phase, √(A² + B²) (A, B: the cos Δ and sin Δ coefficients):
/// 3× the largest measured (printed).
#[test]
fn gimbal_rectification_matches_its_closed_form_at_every_phase() {
    let s0 = common::scenario("paper-positional-phase0", &[]);
    let ins =
        gyro_rig::instruments::directional_gyro::physics::plant::Plant::new(&s0.resolve().plant)
            .unwrap()
            .instrument();
    let r0 = gyro_rig::instruments::directional_gyro::theory::analytic::Rolling::single(
        &s0.resolve().deck,
    )
    .unwrap();
    let at = |d: f64| {
        gyro_rig::instruments::directional_gyro::theory::analytic::rectification_tilt_rate_rad_s(
            &ins,
            &gyro_rig::instruments::directional_gyro::theory::analytic::Rolling {
                roll_phase_rad: d,
                ..r0
            },
        )
    };
    let amplitude = at(0.0).hypot(at(std::f64::consts::FRAC_PI_2));
    let scs: Vec<_> = (0..8)
        .map(|k| {
            let set = format!("motion.roll_phase_deg={}", 45.0 * k as f64);
            common::scenario(
                "paper-positional-phase0",
                &["correction.mode=none", "sim.duration_s=60", "sim.settle_s=10", &set],
            )
        })
        .collect();
    let outs = common::run_all(&scs);
    let mut worst: f64 = 0.0;
    for (k, out) in outs.iter().enumerate() {
        let b = out.summary.tilt_rate_deg_per_h.unwrap().to_radians() / 3600.0;
        let want = out.summary.analytic.tilt_rate_deg_per_h.to_radians() / 3600.0;
        let e = (b - want).abs() / amplitude;
        worst = worst.max(e);
        println!(
            "Δ = {}°: multibody {b:e}, closed form {want:e} rad/s ({e:.2e} of the amplitude)",
            45 * k
        );
    }
    println!("largest error {worst:.2e} of the amplitude {amplitude:e} rad/s");
    // Measured largest 7.5e-4 of the amplitude (Δ = 90°, 270°: higher-order terms in the deck
    // angles); bound 2.2e-3, 3× that.
    assert!(worst < 2.2e-3, "{worst:e}");
}
