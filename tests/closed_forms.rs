//! The rig's closed forms against the multibody model at points they were not tuned on:
//! drift and tilt at any heading, gimbal rectification, the velocity bias of an integrating
//! loop, the transport rate, the gimbal error.

mod common;
use common::{rel, run_all, scenario};
use gyro_rig::instruments::directional_gyro::physics::plant::Plant;
use gyro_rig::instruments::directional_gyro::theory::analytic::{self, Rolling};

/// Free-gyro tilt rate (slope of β, rad/s) measured and in closed form for one scenario.
fn rates(outs: &[gyro_rig::instruments::directional_gyro::pipeline::GyroRun]) -> Vec<(f64, f64)> {
    outs.iter()
        .map(|o| {
            let s = &o.summary;
            (s.tilt_rate_deg_per_h.unwrap(), s.analytic.tilt_rate_deg_per_h)
        })
        .collect()
}

/// The complete rectification closed form (docs/physics.md#gimbal-rectification) against the
/// free gyro's measured tilt rate (slope of β over the window) for σ = 0.3 … 1.5 rad/s, two
/// pendulum arms (2.5 and 5 mm) and two spin-servo gains (the model's 2e-3 N·m·s/rad and a
/// free rotor, kv = 0).
#[test]
fn rectification_matches_multibody_across_frequency_arm_and_servo() {
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    let free = common::model_with_spin_servo(0.0);
    for sigma in [0.3, 0.5, 1.0, 1.5] {
        for arm in [0.0025, 0.005] {
            for model in [None, Some(free.clone())] {
                let period = 2.0 * std::f64::consts::PI / sigma;
                let mut sets = vec![
                    "correction.mode=none".to_string(),
                    format!("motion.frequency_rad_s={sigma}"),
                    format!("gyro.pendulum_length_m={arm}"),
                    format!("sim.settle_s={}", 10.0),
                    format!("sim.duration_s={}", 10.0 + 8.0 * period),
                ];
                if let Some(m) = &model {
                    sets.push(format!("sim.model_path={m:?}"));
                }
                cases.push((
                    format!(
                        "σ = {sigma}, arm {arm} m, {}",
                        if model.is_some() { "free rotor" } else { "servo" }
                    ),
                    sets,
                ));
            }
        }
    }
    let scs: Vec<_> = cases
        .iter()
        .map(|(_, sets)| {
            scenario(
                "paper-positional-phase0",
                &sets.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )
        })
        .collect();
    let outs = run_all(&scs);
    let (mut worst, mut worst_gross): (f64, f64) = (0.0, 0.0);
    for (((name, _), sc), (mb, cf)) in cases.iter().zip(&scs).zip(rates(&outs)) {
        // Gross scale: the sum of the magnitudes of the terms that cancel near the sign change.
        let ins = Plant::new(&sc.resolve().plant).unwrap().instrument();
        let r = Rolling::single(&sc.resolve().deck).unwrap();
        let sg = r.freq_rad_s;
        let kv = ins.spin_servo_kv_n_m_s_rad;
        let pend = ins.pendulum_mass_kg * ins.pendulum_length_m / 9.81
            * (9.81 + r.offset_m * sg * sg).powi(2);
        let servo_j = if kv > 0.0 { ins.rotor_spin_inertia_kg_m2 } else { 0.0 };
        let gross = gyro_rig::base::units::deg_per_h(
            r.pitch_amp_rad * r.roll_amp_rad / (2.0 * ins.h_n_m_s)
                * (sg * sg * (ins.housing_spin_inertia_kg_m2 + servo_j)
                    + pend
                    + ins.inner_damping_n_m_s_rad * sg),
        );
        let e = rel(mb, cf);
        worst = worst.max(e);
        worst_gross = worst_gross.max((mb - cf).abs() / gross);
        println!(
            "{name}: multibody {mb:+.5} deg/h, closed form {cf:+.5} ({:+.2}%, {:.1e} of the gross {gross:.4})",
            100.0 * (mb - cf) / cf.abs(),
            (mb - cf).abs() / gross
        );
    }
    println!(
        "largest relative error {:.2}%, largest error on the gross scale {worst_gross:.2e}",
        100.0 * worst
    );
    // Each point within 5% of the multibody (largest seen 3.0%, at σ = 0.5 with the 5-mm arm,
    // where pendulosity nearly cancels the inertia and b is 1/40 of its terms); measured on
    // the gross scale the largest error is 2.3e-4 (higher-order terms in the deck angles):
    // bound 7e-4, 3× that.
    assert!(worst < 0.05, "relative error {worst}");
    assert!(worst_gross < 7e-4, "error on the gross scale {worst_gross}");
}

/// The sign change of the shipped instrument's rectification heading North at Δ = 0: where
/// σ²·(I_s + J) = (m l/g)(g + z_c σ²)², found by bisection on the closed form, and the
/// multibody tilt rates on either side of it have opposite signs.
#[test]
fn rectification_changes_sign_where_pendulosity_balances_inertia() {
    let base = scenario("paper-positional-phase0", &["correction.mode=none"]);
    let ins = Plant::new(&base.resolve().plant).unwrap().instrument();
    let r = Rolling::single(&base.resolve().deck).unwrap();
    let b = |r: &Rolling, s: f64| {
        analytic::rectification_tilt_rate_rad_s(&ins, &Rolling { freq_rad_s: s, ..*r })
    };
    let (mut lo, mut hi) = (0.1, 1.0);
    assert!(b(&r, lo) * b(&r, hi) < 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if b(&r, lo) * b(&r, mid) <= 0.0 { hi = mid } else { lo = mid }
    }
    println!("closed form changes sign at σ = {lo:.4} rad/s");
    let sets = |s: f64| {
        let period = 2.0 * std::f64::consts::PI / s;
        scenario(
            "paper-positional-phase0",
            &[
                "correction.mode=none",
                &format!("motion.frequency_rad_s={s}"),
                "sim.settle_s=10",
                &format!("sim.duration_s={}", 10.0 + 6.0 * period),
            ],
        )
    };
    let outs = run_all(&[sets(0.85 * lo), sets(1.15 * lo)]);
    let (below, above) = (
        outs[0].summary.tilt_rate_deg_per_h.unwrap(),
        outs[1].summary.tilt_rate_deg_per_h.unwrap(),
    );
    println!("multibody tilt rate at 0.85σ₀: {below:+.5} deg/h, at 1.15σ₀: {above:+.5} deg/h");
    assert!(below > 0.0 && above < 0.0, "{below} {above}");
}

/// A seeded generator (SplitMix64), so the property test draws the same points every run.
struct Rng(gyro_rig::base::rng::SplitMix64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0.uniform()
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Property: at 32 random points of (ψ, Δ, θ_m, φ_m ≤ 5°, σ, ε, z_c), positional and
/// integral-positional correction, the multibody drift and tilt amplitude follow the
/// heading-aware closed form. The drift's error is measured on the scale
/// `drift_bound_rad_s` (the largest |drift| any heading or phase could give these amplitudes),
/// since many points lie near a zero of the drift.
#[test]
fn drift_and_tilt_follow_the_heading_aware_closed_form_at_random_points() {
    let mut rng = Rng(gyro_rig::base::rng::SplitMix64::new(0x5EED_2010));
    let mut points = Vec::new();
    for k in 0..32 {
        let eps = rng.range(0.05, 0.3);
        let sigma = rng.range(0.5, 1.5);
        let period = 2.0 * std::f64::consts::PI / sigma;
        let settle = (3.0 / eps).max(10.0);
        let sets = vec![
            format!(
                "correction.mode={}",
                if k % 2 == 0 { "positional" } else { "integral-positional" }
            ),
            format!("correction.epsilon_per_s={eps}"),
            format!("motion.heading_deg={}", rng.range(0.0, 360.0)),
            format!("motion.roll_phase_deg={}", rng.range(0.0, 360.0)),
            format!("motion.pitch_amplitude_deg={}", rng.range(0.5, 5.0)),
            format!("motion.roll_amplitude_deg={}", rng.range(0.5, 5.0)),
            format!("motion.frequency_rad_s={sigma}"),
            format!("motion.offset_m={}", rng.range(0.5, 4.0)),
            format!("sim.settle_s={settle}"),
            format!("sim.duration_s={}", settle + 6.0 * period),
        ];
        points.push(sets);
    }
    let scs: Vec<_> = points
        .iter()
        .map(|sets| {
            scenario(
                "paper-positional-phase0",
                &sets.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )
        })
        .collect();
    let outs = run_all(&scs);
    let (mut worst_d, mut worst_t): (f64, f64) = (0.0, 0.0);
    for (sc, out) in scs.iter().zip(&outs) {
        let s = &out.summary;
        let m = analytic::LoopModel::of(&sc.correction);
        let r = Rolling::single(&sc.resolve().deck).unwrap();
        let bound = gyro_rig::base::units::deg_per_h(analytic::drift_bound_rad_s(&m, &r));
        let (mb, cf) = (s.drift_deg_per_h.unwrap(), s.analytic.drift_deg_per_h);
        let ed = (mb - cf).abs() / bound;
        let et = rel(s.tilt_amplitude_deg.unwrap(), s.analytic.tilt_amplitude_deg);
        worst_d = worst_d.max(ed);
        worst_t = worst_t.max(et);
        let m = &sc.motion;
        println!(
            "ψ {:6.1} Δ {:6.1} θ {:.2} φ {:.2} σ {:.2} ε {:.3} z {:.2} {}: drift mb {mb:+.5} cf {cf:+.5} (bound {bound:.4}, err {:.2e}); tilt mb {:.5} cf {:.5} ({:+.2}%)",
            m.heading_deg,
            m.roll_phase_deg,
            m.pitch_amplitude_deg,
            m.roll_amplitude_deg,
            m.frequency_rad_s,
            sc.correction.epsilon_per_s,
            m.offset_m,
            sc.correction.mode.as_str(),
            ed,
            s.tilt_amplitude_deg.unwrap(),
            s.analytic.tilt_amplitude_deg,
            100.0 * et
        );
    }
    println!(
        "largest drift error {worst_d:.2e} of the bound, largest tilt error {:.2}%",
        100.0 * worst_t
    );
    // Measured: largest drift error 5.7e-3 of the bound (second-order terms in the deck angles,
    // ~θ_m² = 7.6e-3 at 5°, and the sensor's sample delay); bound 1.7e-2, 3× that. Tilt
    // amplitude: largest 0.52% off; bound 1.6%.
    assert!(worst_d < 1.7e-2, "drift error {worst_d:e} of the bound");
    assert!(worst_t < 0.016, "tilt error {worst_t}");
}

/// The gimbal error e = outer-gimbal heading − (ψ − α) against the exact Cardan kinematics
/// averaged over a period (and its small-angle form) at headings 0, 30, 45, 90, 135, 250° and
/// amplitudes 5°, 12°, 20°: a free gyro (no correction) over three rolling periods, so that H
/// stays within ~1e-4 rad of level North.
#[test]
fn gimbal_error_matches_exact_cardan_kinematics() {
    let mut cases = Vec::new();
    for (heading, pitch, roll, phase) in [
        (0.0, 5.0, 5.0, 0.0),
        (30.0, 12.0, 8.0, 40.0),
        (45.0, 20.0, 20.0, 0.0),
        (90.0, 20.0, 10.0, 60.0),
        (135.0, 12.0, 20.0, 200.0),
        (250.0, 20.0, 15.0, 300.0),
    ] {
        cases.push(vec![
            "correction.mode=none".to_string(),
            format!("motion.heading_deg={heading}"),
            format!("motion.pitch_amplitude_deg={pitch}"),
            format!("motion.roll_amplitude_deg={roll}"),
            format!("motion.roll_phase_deg={phase}"),
            "sim.settle_s=2".to_string(),
            format!("sim.duration_s={}", 2.0 + 3.0 * 2.0 * std::f64::consts::PI),
        ]);
    }
    let scs: Vec<_> = cases
        .iter()
        .map(|sets| {
            scenario(
                "paper-positional-phase0",
                &sets.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )
        })
        .collect();
    let outs = run_all(&scs);
    let (mut worst_x, mut worst_s): (f64, f64) = (0.0, 0.0);
    for (sc, out) in scs.iter().zip(&outs) {
        let s = &out.summary;
        let a = &s.analytic;
        let (mm, ma) = (s.gimbal_error_mean_deg.unwrap(), s.gimbal_error_amplitude_deg.unwrap());
        let scale = 0.5
            * sc.motion.pitch_amplitude_deg.to_radians()
            * sc.motion.roll_amplitude_deg.to_radians();
        let scale_deg = scale.to_degrees();
        let ex = ((mm - a.gimbal_error_mean_deg).abs())
            .max((ma - a.gimbal_error_amplitude_deg).abs())
            / scale_deg;
        let es = ((mm - a.gimbal_error_small_angle_mean_deg).abs())
            .max((ma - a.gimbal_error_small_angle_amplitude_deg).abs())
            / scale_deg;
        worst_x = worst_x.max(ex);
        worst_s = worst_s.max(es);
        println!(
            "ψ {} θ {} φ {} Δ {}: mean mb {mm:+.5}° exact {:+.5} small {:+.5}; amplitude mb {ma:.5}° exact {:.5} small {:.5} (err exact {ex:.1e}, small {es:.1e} of θφ/2)",
            sc.motion.heading_deg,
            sc.motion.pitch_amplitude_deg,
            sc.motion.roll_amplitude_deg,
            sc.motion.roll_phase_deg,
            a.gimbal_error_mean_deg,
            a.gimbal_error_small_angle_mean_deg,
            a.gimbal_error_amplitude_deg,
            a.gimbal_error_small_angle_amplitude_deg
        );
    }
    println!("largest error: exact {worst_x:.2e}, small-angle {worst_s:.2e} of θ_m φ_m/2");
    // Measured: the exact kinematics with H level and North is off by at most 1.7e-2 of
    // θ_m φ_m/2 (ψ = 250°, 20°/15°: the free gyro's own tilt, a few 1e-4 rad, moves the
    // outer gimbal by β·φ'); bound 5e-2, 3× that. The small-angle form drops 4th-order terms,
    // largest 4.9e-2 at 20°; bound 0.15.
    assert!(worst_x < 0.05, "exact: {worst_x:e}");
    assert!(worst_s < 0.15, "small-angle: {worst_s:e}");
}

/// Transport rate: eastbound at 100 m/s along the 45° N parallel with the Earth turning, the
/// level frame turns about the vertical at Ω_E·sin 45° + V_E·tan 45°/R = 10.6356 + 3.2376 deg/h;
/// the closed form includes both, and the latitude compensation (which uses it) removes it.
#[test]
fn eastbound_drift_includes_transport_rate_and_compensation_removes_it() {
    let sets = ["vehicle.speed_m_s=100", "motion.heading_deg=90", "sim.duration_s=300"];
    let off = scenario("earth-rate-45N", &sets);
    let mut with = sets.to_vec();
    with.push("correction.latitude_compensation=true");
    let on = scenario("earth-rate-45N", &with);
    let outs = run_all(&[off, on]);
    let (s_off, s_on) = (&outs[0].summary, &outs[1].summary);
    let (d_off, d_on, cf) = (
        s_off.drift_deg_per_h.unwrap(),
        s_on.drift_deg_per_h.unwrap(),
        s_off.analytic.drift_deg_per_h,
    );
    println!(
        "eastbound 45° N: multibody {d_off} deg/h, closed form {cf} (Earth part {}); compensated {d_on}",
        gyro_rig::base::units::deg_per_h(analytic::earth_rate_drift_rad_s(
            true,
            45f64.to_radians()
        ))
    );
    // What the compensation leaves: the steady tilt's coupling −ω_N·β̄ (0.0167 deg/h here).
    let east = scenario("earth-rate-45N", &sets).resolve();
    let coupling = gyro_rig::base::units::deg_per_h(analytic::course_tilt_coupling_rad_s(
        &east.vehicle,
        east.deck.heading_deg,
        &east.correction,
    ));
    println!(
        "tilt coupling closed form {coupling} deg/h; errors {:e}, {:e} deg/h",
        d_off - cf,
        d_on - coupling
    );
    // The steady tilt −a_N/g behind it, in the summary's closed-form mean tilt: measured
    // 0.87% off (−0.06879° against −0.06940°); bound 2.6%, 3× that.
    let (tm, tc) = (s_off.tilt_mean_deg.unwrap(), s_off.analytic.tilt_mean_deg.unwrap());
    println!("mean tilt: multibody {tm:e}°, closed form {tc:e}° ({:e})", rel(tm, tc));
    assert!(rel(tm, tc) < 0.026, "mean tilt {tm} vs {tc}");
    // Measured: −1.2e-4 deg/h (9e-6 of 13.89) uncompensated, 3.4e-5 deg/h compensated
    // (terms of order b/ε·ω_N and the estimator); bounds 4e-4 and 1.1e-4 deg/h, 3× those.
    assert!((d_off - cf).abs() < 4e-4, "{d_off} vs {cf}");
    assert!((d_on - coupling).abs() < 1.1e-4, "compensated {d_on} vs {coupling}");
}

/// An integrating loop with the rectification bias b settles at V̂ → V + R·b over the slow
/// time constant ≈ ε/κ. κ = 1e-3 1/s² (τ = 89 s instead of Schuler tuning's 18 h, so that a
/// run reaches the limit). The simplified ODE on a still deck with b added, run to 22τ,
/// against the limit; the multibody run on the paper's rolling (b from its own gimbals) at
/// 7.9τ against the closed form's V̂ at its end (the limit's transient plus the read-out's
/// forced oscillation at σ, R·κ·Im(x̂ e^{iσt}), ±65 m/s with this κ); and the paper's
/// Schuler-tuned case at 600 s, early on the 18-h transient.
#[test]
fn integrator_velocity_settles_at_v_plus_r_b() {
    let sets = ["correction.integral_gain=1e-3", "sim.duration_s=700", "sim.settle_s=100"];
    let scs = [
        scenario("paper-integral-positional-phase90", &sets),
        scenario("paper-integral-positional-phase90", &[]),
    ];
    let outs = run_all(&scs);
    let a = &outs[0].summary.analytic;
    let b = a.tilt_rate_deg_per_h.to_radians() / 3600.0;
    let (tau, limit) = (a.velocity_time_constant_s.unwrap(), a.velocity_limit_m_s.unwrap());
    let still = scenario(
        "paper-integral-positional-phase90",
        &[
            "correction.integral_gain=1e-3",
            "sim.duration_s=2000",
            "sim.settle_s=100",
            "motion.pitch_amplitude_deg=0",
            "motion.roll_amplitude_deg=0",
        ],
    );
    let v_ode = gyro_rig::instruments::directional_gyro::theory::simplified::run_with_tilt_rate(
        &still.resolve(),
        b,
    )
    .velocity_estimate_m_s
    .unwrap();
    let rb = limit - 100.0;
    println!(
        "b = {b:e} rad/s, τ = {tau:.1} s, R·b = {rb:.3} m/s; ODE at 22τ {v_ode:.4}, limit {limit:.4}"
    );
    // The ODE reaches the limit to e^{−22}: measured 1e-12 of R·b; bound 1e-6 (its RK4 and
    // the integrator's sampled sum).
    assert!((v_ode - limit).abs() < 1e-6 * rb.abs(), "ODE {v_ode} vs limit {limit}");
    for out in &outs {
        let s = &out.summary;
        let (v_mb, v_cf) =
            (s.velocity_estimate_m_s.unwrap(), s.analytic.velocity_estimate_m_s.unwrap());
        let shift = (s.analytic.velocity_limit_m_s.unwrap() - 100.0).abs();
        println!(
            "κ = {:?}: V̂ at {} s multibody {v_mb:.4}, closed form {v_cf:.4} ({:+.2e} of R·b)",
            s.analytic.velocity_time_constant_s,
            s.head.sim_time_s,
            (v_mb - v_cf) / shift
        );
        // Measured −5.5e-3 of R·b (κ = 1e-3: 125.46 against 125.64 m/s, the sensor delay's
        // phase on the ±65 m/s oscillation) and −1.7e-4 (Schuler: 99.809 against 99.814);
        // bound 1.7e-2, 3× the larger.
        assert!((v_mb - v_cf).abs() < 1.7e-2 * shift, "multibody {v_mb} vs closed form {v_cf}");
    }
}

/// The rectification closed form at other headings, with unequal amplitudes and a roll phase:
/// it takes the tilts across and about H, θ' = θ cos ψ + φ sin ψ and φ' = φ cos ψ − θ sin ψ.
/// Free gyro, σ = 1 rad/s, θ_m = 2.9°, φ_m = 1.7°, Δ = 40°, headings 30, 90, 135, 250°. Error on
/// the amplitude scale (θ_m² + φ_m²)/2·|terms|, as for the phase test.
#[test]
fn rectification_follows_heading() {
    let headings = [30.0, 90.0, 135.0, 250.0];
    let scs: Vec<_> = headings
        .iter()
        .map(|h| {
            let set = format!("motion.heading_deg={h}");
            scenario(
                "paper-positional-phase0",
                &[
                    "correction.mode=none",
                    "sim.duration_s=60",
                    "sim.settle_s=10",
                    "motion.roll_amplitude_deg=1.7",
                    "motion.roll_phase_deg=40",
                    &set,
                ],
            )
        })
        .collect();
    let outs = run_all(&scs);
    let ins = Plant::new(&scs[0].resolve().plant).unwrap().instrument();
    let mut worst: f64 = 0.0;
    for (sc, out) in scs.iter().zip(&outs) {
        let r = Rolling::single(&sc.resolve().deck).unwrap();
        let (sg, kv) = (r.freq_rad_s, ins.spin_servo_kv_n_m_s_rad);
        let pend = ins.pendulum_mass_kg * ins.pendulum_length_m / 9.81
            * (9.81 + r.offset_m * sg * sg).powi(2);
        let j = if kv > 0.0 { ins.rotor_spin_inertia_kg_m2 } else { 0.0 };
        let scale = gyro_rig::base::units::deg_per_h(
            0.25 * (r.pitch_amp_rad.powi(2) + r.roll_amp_rad.powi(2)) / ins.h_n_m_s
                * ((sg * sg * (ins.housing_spin_inertia_kg_m2 + j) - pend).abs()
                    + ins.inner_damping_n_m_s_rad * sg),
        );
        let (mb, cf) =
            (out.summary.tilt_rate_deg_per_h.unwrap(), out.summary.analytic.tilt_rate_deg_per_h);
        let e = (mb - cf).abs() / scale;
        worst = worst.max(e);
        println!(
            "ψ = {}: multibody {mb:+.5} deg/h, closed form {cf:+.5} ({e:.1e} of the scale {scale:.4})",
            sc.motion.heading_deg
        );
    }
    println!("largest error {worst:.2e} of the scale");
    // Measured largest 4.8e-4 of the scale (ψ = 135°); bound 1.5e-3, 3× that.
    assert!(worst < 1.5e-3, "{worst:e}");
}
