//! The directional gyro's closed forms (`theory::analytic`) against each other and against
//! their limits.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2, rad};
use crate::config::resolve::Resolved;
use crate::config::scenario::Scenario;
use crate::instruments::directional_gyro::theory::analytic::*;

fn scenario(motion: &str) -> Resolved {
    Scenario::from_toml(&format!("[motion]\n{motion}"), "test", &[]).unwrap().resolve()
}

/// Harmonics at one frequency are one sinusoid: pitch 2° + 1° in phase and roll 1° at 30°
/// plus 1° at 30° are the single harmonic θ_m = 3°, φ_m = 2°, Δ = 30°; shifting both by the
/// same phase (a time shift) changes nothing.
#[test]
fn harmonics_at_one_frequency_add_as_phasors() {
    let single = Rolling::single(
        &scenario(
            "pitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\nroll_phase_deg = 30.0\nfrequency_rad_s = 0.8",
        )
        .deck,
    )
    .unwrap();
    let split = scenario(
        "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
         [[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 1.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0",
    );
    let shifted = scenario(
        "[[motion.harmonics]]\nfrequency_rad_s = 0.8\npitch_amplitude_deg = 3.0\nroll_amplitude_deg = 2.0\npitch_phase_deg = 100.0\nroll_phase_deg = 130.0",
    );
    let m = LoopModel { eps_per_s: 0.1, kappa_per_s2: 0.0, sensor: None, delay_s: 0.0 };
    for s in [split, shifted] {
        let parts = Rolling::components(&s.deck, s.span.window_s());
        assert_eq!(parts.len(), 1);
        let r = parts[0];
        assert!((r.pitch_amp_rad - single.pitch_amp_rad).abs() < 1e-15);
        assert!((r.roll_amp_rad - single.roll_amp_rad).abs() < 1e-15);
        assert!((r.roll_phase_rad - single.roll_phase_rad).abs() < 1e-14);
        let (a, b) = (superposed_drift_rad_s(&m, &parts), drift_rad_s(&m, &single));
        assert!((a - b).abs() < 1e-14 * b.abs(), "{a} {b}");
    }
}

/// Distinct frequencies stay separate components, each with its own relative phase.
#[test]
fn distinct_frequencies_are_separate_components() {
    let s = scenario(
        "[[motion.harmonics]]\nfrequency_rad_s = 1.0\npitch_amplitude_deg = 2.0\nroll_amplitude_deg = 1.0\nroll_phase_deg = 30.0\n\
         [[motion.harmonics]]\nfrequency_rad_s = 0.5\npitch_amplitude_deg = 4.0\nroll_amplitude_deg = 3.0\npitch_phase_deg = 40.0\nroll_phase_deg = 10.0",
    );
    let parts = Rolling::components(&s.deck, s.span.window_s());
    assert_eq!(parts.len(), 2);
    assert!((parts[1].roll_phase_rad - rad(-30.0)).abs() < 1e-14);
    assert!((parts[1].pitch_amp_rad - rad(4.0)).abs() < 1e-15);
}

use crate::base::units::deg_per_h;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The paper's positional case, Δ = 0, as shipped.
fn paper_positional() -> Resolved {
    let text = include_str!("../../../scenarios/paper-positional-phase0.toml");
    Scenario::from_toml(text, "paper-positional-phase0", &[]).unwrap().resolve()
}

/// Heading North, the complex-amplitude closed form is the paper's eq. (5) and (3): the
/// paper's printed estimates (5.2 and 0.52 deg/h to the digits it gives, 0.058° tilt) and
/// the real formula −(A/2)·sin(Δ + γ₁) at 24 phases (two different expressions of one
/// derivation: they agree to round-off).
#[test]
fn closed_form_matches_paper_numbers() {
    let sc = paper_positional();
    let m = LoopModel::of(&sc.correction);
    let mut r = Rolling::single(&sc.deck).unwrap();
    let d0 = deg_per_h(drift_rad_s(&m, &r));
    assert!(rel(d0.abs(), 5.204) < 1e-3, "{d0}");
    r.roll_phase_rad = std::f64::consts::FRAC_PI_2;
    let d90 = deg_per_h(drift_rad_s(&m, &r));
    assert!(rel(d90.abs(), 0.5204) < 1e-3, "{d90}");
    for k in 0..24 {
        r.roll_phase_rad = k as f64 * std::f64::consts::PI / 12.0;
        let a = drift_rad_s(&m, &r);
        let b = positional_drift_rad_s(0.1, &r);
        assert!((a - b).abs() < 1e-15, "general vs eq. (5) at Δ = {}: {a} {b}", r.roll_phase_rad);
    }
    let tilt = tilt_amplitude_rad(&m, &r);
    assert!(rel(tilt, 1.013e-3) < 5e-3, "{tilt}");
}

/// The constant-rate response against its hand solutions: positional β = (d/ε)(1 − e^{−εt}),
/// integral (ε = 0) β = (d/ω) sin ωt, x = (d/κ)(1 − cos ωt); integral-positional x → d/κ.
/// The matrix exponential is accurate to ~1e-12 relative here.
#[test]
fn constant_rate_response_matches_hand_solutions() {
    let d = -4.6e-6;
    let pos = LoopModel { eps_per_s: 0.1, kappa_per_s2: 0.0, sensor: None, delay_s: 0.0 };
    for t in [1.0, 10.0, 100.0] {
        let (b, _) = constant_rate_response(&pos, d, 0.0, t);
        assert!(rel(b, d / 0.1 * (1.0 - (-0.1 * t).exp())) < 1e-9, "positional t = {t}: {b}");
    }
    let k = G_M_S2 / EARTH_RADIUS_M;
    let w = k.sqrt();
    let int = LoopModel { eps_per_s: 0.0, kappa_per_s2: k, sensor: None, delay_s: 0.0 };
    for t in [300.0, 1700.0, 4000.0] {
        let (b, x) = constant_rate_response(&int, d, 0.0, t);
        assert!((b - d / w * (w * t).sin()).abs() < 1e-9 * (d / w).abs(), "integral t = {t}: {b}");
        assert!(
            (x - d / k * (1.0 - (w * t).cos())).abs() < 1e-9 * (d / k).abs(),
            "integral t = {t}: {x}"
        );
    }
    let ip = LoopModel { eps_per_s: 0.1, kappa_per_s2: k, sensor: None, delay_s: 0.0 };
    let tau = integral_time_constant_s(&ip).unwrap();
    // The slow root is κ/ε·(1 + κ/ε² + …): τ = ε/κ − 1/ε + …, 1.5e-4 below ε/κ here.
    assert!(rel(tau, 0.1 / k) < 3e-4, "τ = {tau} vs ε/κ = {}", 0.1 / k);
    let (_, x) = constant_rate_response(&ip, d, 0.0, 20.0 * tau);
    assert!(rel(x, d / k) < 1e-6, "x(∞) = {x} vs d/κ = {}", d / k);
}

/// The small-angle gimbal error against the exact Cardan kinematics, at 1° amplitudes and
/// eight headings: the next terms are 4th order, ~θ_m² = 3e-4 of the result; bound 2e-3 of
/// the amplitude scale θ_m·φ_m/2.
#[test]
fn gimbal_error_small_angle_matches_exact() {
    let mut r = Rolling::single(&paper_positional().deck).unwrap();
    r.pitch_amp_rad = rad(1.0);
    r.roll_amp_rad = rad(0.7);
    r.roll_phase_rad = rad(30.0);
    let scale = 0.5 * r.pitch_amp_rad * r.roll_amp_rad;
    for k in 0..8 {
        r.heading_rad = rad(45.0 * k as f64 + 10.0);
        let (m_x, a_x) = gimbal_error_exact_rad(&r);
        let (m_s, a_s) = gimbal_error_small_angle_rad(&r);
        assert!((m_x - m_s).abs() < 2e-3 * scale, "ψ = {}: mean {m_x:e} vs {m_s:e}", r.heading_rad);
        assert!(
            (a_x - a_s).abs() < 2e-3 * scale,
            "ψ = {}: amplitude {a_x:e} vs {a_s:e}",
            r.heading_rad
        );
    }
}
