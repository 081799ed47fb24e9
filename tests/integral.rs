//! Integral and integral-positional correction, Schuler tuning, the moving vehicle on the
//! curved, rotating Earth. Closed forms and reasoning: docs/physics.md, src/theory/analytic.rs.

mod common;
use common::{rel, run, scenario};
use gyro_rig::base::units::{EARTH_RATE_RAD_S, G_M_S2, deg_per_h, schuler_period_s};

/// Integral correction (Schuler-tuned, ε = 0) on the paper's rolling, two Schuler periods:
/// the constant drift almost vanishes (positional gives ≈ 5 deg/h) and the azimuth error
/// swings within the paper's 0.05° (bound 0.06°: the paper's figure read off its plot). Closed form: ≈ 1e-4 deg/h.
fn integral_case(phase_deg: f64) {
    let set = format!("motion.roll_phase_deg={phase_deg}");
    let out = run(&scenario("paper-integral", &[&set]));
    let s = &out.summary;
    let drift = s.drift_deg_per_h.unwrap();
    let swing = s.azimuth_swing_deg.unwrap();
    println!(
        "integral Δ = {phase_deg}: drift {drift} deg/h, swing {swing}°, closed form {}",
        s.analytic.drift_deg_per_h
    );
    assert!(s.head.sim_time_s >= 2.0 * schuler_period_s(), "needs two Schuler periods");
    // Measured −0.0087 (Δ = 0) and +0.0042 deg/h (Δ = 90°) against a closed form of ≤ 1e-4:
    // 600× below the positional drift; bound 0.027 deg/h, 3× the larger.
    assert!(drift.abs() < 0.027, "integral drift {drift} deg/h");
    assert!(swing <= 0.06, "azimuth swing {swing}°");
    assert!(!s.head.diverged);
    // The Schuler-period tilt oscillation against its closed form |b|/ω_s (the rectification
    // rate b of the complete formula, docs/physics.md#gimbal-rectification): measured +0.36%
    // (Δ = 0, 0.2137° against 0.2129°) and +0.45% (Δ = 90°, 0.2321° against 0.2311°); bound
    // 1.4%, 3× the larger.
    let (fit, cf) =
        (s.schuler_tilt_amplitude_deg.unwrap(), s.analytic.schuler_tilt_amplitude_deg.unwrap());
    println!(
        "Δ = {phase_deg}: Schuler tilt amplitude {fit}° vs closed form {cf}° ({:+.2}%)",
        100.0 * (fit - cf) / cf
    );
    assert!(rel(fit, cf) < 0.014, "Schuler tilt amplitude {fit}° vs closed form {cf}°");
    // The run table's forms with the gimbals' dynamics (docs/physics.md#the-gimbals-in-the-loop):
    // measured (Δ = 0 / 90°) drift −0.25% / −0.03%, tilt amplitude +0.01% / +0.21%, tilt mean
    // −1.7% / −0.30%, Schuler amplitude −0.02% / +0.11%, V̂ −0.96% / −1.25%; the gimbal error's
    // mean and amplitude within 7.5e-6 and 1.1e-4 of the larger of |cf| and 0.01°. Bounds 3×.
    table_holds(
        &format!("paper-integral Δ = {phase_deg}"),
        s,
        &[(0, 0.0075), (1, 0.0065), (2, 0.052), (3, 0.0035), (4, 3e-5), (5, 3.5e-4), (6, 0.038)],
    );
}

/// The integral run table's rows with the gimbals' dynamics, (multibody, closed form):
/// drift, tilt amplitude, tilt mean, Schuler amplitude, gimbal error mean and amplitude, V̂.
fn table_rows(s: &gyro_rig::instruments::directional_gyro::summary::Summary) -> [(f64, f64); 7] {
    let g = s.analytic.gimbals.as_ref().expect("the gimbals' forms hold on one harmonic");
    [
        (s.drift_deg_per_h.unwrap(), g.drift_deg_per_h),
        (s.tilt_amplitude_deg.unwrap(), g.tilt_amplitude_deg),
        (s.tilt_mean_deg.unwrap(), g.tilt_mean_deg.unwrap()),
        (s.schuler_tilt_amplitude_deg.unwrap(), g.schuler_tilt_amplitude_deg.unwrap()),
        (s.gimbal_error_mean_deg.unwrap(), g.gimbal_error_mean_deg),
        (s.gimbal_error_amplitude_deg.unwrap(), g.gimbal_error_amplitude_deg),
        (s.velocity_estimate_m_s.unwrap(), g.velocity_estimate_m_s.unwrap()),
    ]
}

/// Each row `k` of [`table_rows`] within its bound: relative, the gimbal error's (rows 4, 5)
/// relative to the larger of |cf| and 0.01° (its mean is near 0 at Δ = 90°).
fn table_holds(
    what: &str,
    s: &gyro_rig::instruments::directional_gyro::summary::Summary,
    bounds: &[(usize, f64)],
) {
    let names =
        ["drift", "tilt amplitude", "tilt mean", "Schuler", "gimbal mean", "gimbal ampl", "V̂"];
    let rows = table_rows(s);
    let error = |k: usize| {
        let (mb, cf) = rows[k];
        let scale = if k == 4 || k == 5 { cf.abs().max(0.01) } else { cf.abs() };
        (mb - cf).abs() / scale
    };
    for (k, (mb, cf)) in rows.iter().enumerate() {
        println!(
            "{what}: {}: multibody {mb:.6e}, closed form {cf:.6e} ({:.2e})",
            names[k],
            error(k)
        );
    }
    for &(k, bound) in bounds {
        assert!(error(k) < bound, "{what}: {}: {:?} (bound {bound})", names[k], rows[k]);
    }
}

/// The integral run table at a point no closed form was derived or checked at: σ = 0.85 rad/s,
/// pitch 4° and roll 2.5° at Δ = −50°, z_c = 2.5 m, heading 120°, 8000 s (1.58 Schuler periods,
/// so the estimator's Schuler fit and the window mean see an incomplete period). Measured: drift
/// +0.19%, tilt amplitude +0.31%, tilt mean +0.09%, Schuler amplitude +0.11%, gimbal error mean
/// 1e-5 (of |cf|) and amplitude 2e-4, V̂ +0.09% (43.02 against 42.99 m/s). Bounds 3×. ~33 s CPU.
#[test]
fn integral_table_holds_at_another_point() {
    let out = run(&scenario(
        "paper-integral",
        &[
            "motion.frequency_rad_s=0.85",
            "motion.pitch_amplitude_deg=4",
            "motion.roll_amplitude_deg=2.5",
            "motion.roll_phase_deg=-50",
            "motion.offset_m=2.5",
            "motion.heading_deg=120",
            "sim.duration_s=8000",
        ],
    ));
    table_holds(
        "σ = 0.85, 4°/2.5°, Δ = −50°, ψ = 120°",
        &out.summary,
        &[(0, 0.006), (1, 0.01), (2, 0.003), (3, 0.0035), (4, 1e-3), (5, 6e-4), (6, 0.003)],
    );
}

/// The integral run table at a second point no closed form was derived or checked at: σ = 1.2
/// rad/s, pitch 2° and roll 3° at Δ = 135°, z_c = 3 m, heading 250°, 6000 s (1.2 Schuler
/// periods; the loop holds a −0.026° mean tilt there and V̂ reads −27 m/s). Measured: drift
/// −0.18%, tilt amplitude −0.026%, tilt mean 4.7e-6, Schuler amplitude −0.015%, gimbal error
/// mean 4.6e-5 (of 0.01°) and amplitude 5.2e-4, V̂ 4.3e-5. Bounds 3×, the tilt mean's 3e-5:
/// 3× its error is at the mean's resolution (standard error 1.4e-5 of it). ~21 s CPU.
#[test]
fn integral_table_holds_at_a_second_point() {
    let out = run(&scenario(
        "paper-integral",
        &[
            "motion.frequency_rad_s=1.2",
            "motion.pitch_amplitude_deg=2",
            "motion.roll_amplitude_deg=3",
            "motion.roll_phase_deg=135",
            "motion.offset_m=3",
            "motion.heading_deg=250",
            "sim.duration_s=6000",
        ],
    ));
    table_holds(
        "σ = 1.2, 2°/3°, Δ = 135°, ψ = 250°",
        &out.summary,
        &[(0, 0.0055), (1, 8e-4), (2, 3e-5), (3, 4.5e-4), (4, 1.4e-4), (5, 1.6e-3), (6, 1.3e-4)],
    );
}

#[test]
fn integral_drift_vanishes_phase0() {
    integral_case(0.0);
}

#[test]
fn integral_drift_vanishes_phase90() {
    integral_case(90.0);
}

/// Free Schuler oscillation: still deck, integral loop, H started 0.01° above the level.
/// Linearised: β̈ = −(k_i/H)·β, so the period is 2π√(R/g) = 84.39 min. Measured from the
/// zero crossings of β over 1.3 periods: measured 8.0e-6 off (5063.52 against 5063.48 s), bound
/// 2.4e-5, 3× that. dt = 3.9 ms (ω_n·dt = 0.49, inside the
/// rig's bound 0.5): only the slow mode is
/// excited, and the 6 ms sensor delay is 1e-5 of a Schuler period.
#[test]
fn free_schuler_oscillation_period() {
    let t_s = schuler_period_s();
    let dur = format!("sim.duration_s={}", 1.3 * t_s);
    let out = run(&scenario(
        "paper-integral",
        &[
            "motion.pitch_amplitude_deg=0",
            "motion.roll_amplitude_deg=0",
            "gyro.initial_tilt_deg=0.01",
            "sim.timestep_s=0.0039",
            "sim.record_hz=1",
            &dur,
        ],
    ));
    let (t, b) = (&out.samples.t_s, &out.samples.beta_rad);
    let mut crossings = Vec::new();
    for i in 1..t.len() {
        if b[i - 1] != 0.0 && b[i - 1].signum() != b[i].signum() {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * b[i - 1] / (b[i - 1] - b[i]));
        }
    }
    assert!(crossings.len() >= 3, "crossings {crossings:?}");
    let n = crossings.len() - 1;
    let period = 2.0 * (crossings[n] - crossings[0]) / n as f64;
    let amp = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    println!("Schuler period {period} s (theory {t_s}), amplitude {amp} rad");
    assert!(rel(period, t_s) < 2.4e-5, "period {period} vs {t_s}");
    // The oscillation keeps its amplitude, the initial 0.01°: no damping of the slow mode
    // beyond the bearings' (c·β̇ with β̇ ~ 2e-7 rad/s is negligible). Measured 1.5e-5 above
    // (RK4 and the sensor delay; the 1-s samples catch the peak to ~2e-7); bound 4.6e-5.
    let want = 0.01f64.to_radians();
    assert!(rel(amp, want) < 4.6e-5, "amplitude {amp} vs {want}");
    // The summary's fitted Schuler amplitude against its closed form √(β₀² + (b/ω_s)²) (b = 0
    // on a still deck): measured 4.2e-6; bound 1.3e-5, 3× that.
    let fitted = out.summary.schuler_tilt_amplitude_deg.unwrap();
    let cf = out.summary.analytic.schuler_tilt_amplitude_deg.unwrap();
    println!("fitted Schuler amplitude {fitted}° vs closed form {cf}° ({:e})", rel(fitted, cf));
    assert!(rel(fitted, cf) < 1.3e-5, "fitted Schuler amplitude {fitted}° vs {cf}°");
}

/// Acceleration 0 → 100 m/s North in 60 s. Positional loop: s = β + a/g and β̇ = −ε s give
/// β = −(a/g)(1 − e^{−εt}): the tilt follows the apparent vertical (checked from t = 10 s,
/// where the 1.5·dt sensor delay is negligible).
/// Integral loop (Schuler): β̈ = −(g/R)β − (k_i/H)(a/g) + a/R = −(g/R)β — unperturbed, so its
/// peak tilt stays below 1/20 of the positional one.
#[test]
fn maneuver_positional_follows_apparent_vertical_integral_does_not() {
    let pos = run(&scenario("acceleration-maneuver-positional", &[]));
    let a = 100.0 / 60.0;
    let eps = 0.1;
    let (mut peak_pos, mut worst) = (0.0f64, 0.0f64);
    for o in &pos.samples.obs {
        peak_pos = peak_pos.max(o.beta_rad.abs());
        if o.t_s >= 10.0 && o.t_s <= 60.0 {
            let want = (a / G_M_S2) * (1.0 - (-eps * o.t_s).exp());
            worst = worst.max(rel(o.beta_rad.abs(), want));
        }
    }
    println!("positional tilt against (a/g)(1 − e^(−εt)) over 10–60 s: largest {worst:e}");
    // Measured 1.0e-2: the sensor reads atan(a/g), not a/g, 0.95% less at a/g = 0.17; bound
    // 3e-2, 3× that.
    assert!(worst < 0.03, "positional tilt off (a/g)(1 − e^(−εt)) by {worst:e}");
    let int = run(&scenario("acceleration-maneuver-integral", &[]));
    let peak_int = int.samples.obs.iter().fold(0.0f64, |m, o| m.max(o.beta_rad.abs()));
    println!("peak tilt: positional {peak_pos} rad, integral {peak_int} rad");
    assert!(peak_int < peak_pos / 20.0, "integral peak tilt {peak_int} vs positional {peak_pos}");

    // Velocity from the integrator, V̂_N = R·(k_i/H)·∫s dt, against the true speed at the end
    // of the acceleration and at the end of the run: measured −0.94% (60 s) and −0.72% (600 s),
    // the sensor reading atan(a/g) rather than a/g during the push; bound 2%, about 2× that.
    let at = |t: f64| {
        int.samples
            .obs
            .iter()
            .min_by(|x, y| (x.t_s - t).abs().total_cmp(&(y.t_s - t).abs()))
            .unwrap()
    };
    for t in [60.0, int.summary.head.sim_time_s] {
        let o = at(t);
        println!(
            "t = {}: V̂ = {} m/s, V = {} m/s",
            o.t_s, o.velocity_estimate_m_s, o.true_speed_m_s
        );
        assert!(rel(o.velocity_estimate_m_s, o.true_speed_m_s) < 0.02);
    }
    let s = &int.summary;
    assert!(rel(s.velocity_estimate_m_s.unwrap(), s.head.true_speed_m_s) < 0.02);
}

/// Integral-positional at V = 100 m/s. The paper's text claims 5.2 deg/h at Δ = 90°
/// ("positional dominates"). For σ ≫ √(g/R) the loop responds like positional correction:
/// closed form −5.20 (Δ = 0) and −0.520 (Δ = 90°). The multibody result agrees with the
/// closed form (bounds below) — the paper's 5.2 at Δ = 90° is
/// not confirmed: the rig finds a tenth of it.
#[test]
fn integral_positional_behaves_like_positional() {
    let p0 = run(&scenario("paper-integral-positional-phase0", &[]));
    let p90 = run(&scenario("paper-integral-positional-phase90", &[]));
    let (d0, d90) = (p0.summary.drift_deg_per_h.unwrap(), p90.summary.drift_deg_per_h.unwrap());
    println!("integral-positional: Δ = 0: {d0}, Δ = 90°: {d90} deg/h");
    // Measured 0.16% (Δ = 0) and 0.61% (Δ = 90°, the small difference of large terms, where the
    // gimbal terms the paper's loop leaves out weigh most); bounds about 3× those. With the
    // gimbals' dynamics (analytic.gimbals): 6e-5 and 1.2e-4, bounds 2e-4 and 4e-4; their mean
    // tilt (the outer bearing's drag by the drift included) 0.04% and 0.13%, bound 0.4%.
    assert!(rel(d0, p0.summary.analytic.drift_deg_per_h) < 0.005);
    assert!(rel(d90, p90.summary.analytic.drift_deg_per_h) < 0.02);
    for (p, bound) in [(&p0, 2e-4), (&p90, 4e-4)] {
        let g = p.summary.analytic.gimbals.as_ref().unwrap();
        let (d, m) = (p.summary.drift_deg_per_h.unwrap(), p.summary.tilt_mean_deg.unwrap());
        println!(
            "gimbals: drift {d} vs {}, tilt mean {m} vs {:?}",
            g.drift_deg_per_h, g.tilt_mean_deg
        );
        assert!(rel(d, g.drift_deg_per_h) < bound, "drift {d} vs {}", g.drift_deg_per_h);
        assert!(rel(m, g.tilt_mean_deg.unwrap()) < 0.004, "tilt mean {m} vs {:?}", g.tilt_mean_deg);
    }
    assert!(rel(d0.abs(), 5.2) < 0.10, "Δ = 0 is the paper's 5.2 deg/h");
    assert!(d90.abs() < 0.2 * 5.2, "Δ = 90° is far below the paper's stated 5.2 deg/h: {d90}");
    // The integrator holds the turning level frame's torque: V̂ measured 0.19% below 100 m/s
    // (the rectification's slow bias, docs/physics.md); bound 0.6%, 3× that.
    assert!(rel(p90.summary.velocity_estimate_m_s.unwrap(), 100.0) < 0.006);
}

/// Earth's rotation at 45° N, still deck: the level frame turns about the vertical at
/// Ω_E·sin 45° = 10.64 deg/h, the DG's apparent drift; the latitude compensation torque
/// −H·Ω_E·sin(lat) on the inner axis removes it. Measured: 1.2e-5 relative from Ω_E·sin 45°
/// uncompensated, −1.0e-6 deg/h compensated (the loop's response to the turn of the level frame,
/// left out of the closed form); bounds 4e-5 and 3e-6 deg/h, about 3× those.
#[test]
fn earth_rate_apparent_drift_and_compensation() {
    let want = deg_per_h(EARTH_RATE_RAD_S * 45f64.to_radians().sin());
    let off = run(&scenario("earth-rate-45N", &[]));
    let on = run(&scenario("earth-rate-45N", &["correction.latitude_compensation=true"]));
    let (d_off, d_on) = (off.summary.drift_deg_per_h.unwrap(), on.summary.drift_deg_per_h.unwrap());
    println!("earth rate: uncompensated {d_off}, compensated {d_on} deg/h (Ω sin 45° = {want})");
    assert!(rel(d_off, want) < 4e-5, "{d_off} vs {want}");
    assert!(d_on.abs() < 3e-6, "{d_on}");
    // The compensated run also reports what the instrument would show without it: the
    // compensated drift plus Ω_E·sin 45°, so within the same 4e-5.
    assert!(rel(on.summary.drift_without_compensation_deg_per_h.unwrap(), want) < 4e-5);
}
