//! Seas beyond the paper's single sinusoid: several harmonics (closed forms by superposition
//! against the multibody model), recorded motion replayed from a CSV.

mod common;
use common::{rel, repo, run, scenario};
use gyro_rig::config::scenario::Scenario;
use std::process::Command;

const H1: &str = "{frequency_rad_s = 1.0, pitch_amplitude_deg = 2.864789, roll_amplitude_deg = 2.864789, roll_phase_deg = 30.0}";
const H2_06: &str = "{frequency_rad_s = 0.6, pitch_amplitude_deg = 4.5, roll_amplitude_deg = 3.5, pitch_phase_deg = 40.0, roll_phase_deg = 10.0}";

fn harmonics(list: &[&str]) -> String {
    format!("motion.harmonics=[{}]", list.join(", "))
}

fn drifts(s: &Scenario) -> (f64, f64) {
    let out = run(s);
    (out.summary.drift_deg_per_h.unwrap(), out.summary.analytic.drift_deg_per_h)
}

/// The shipped two-harmonic case (σ = 1 and 0.5 rad/s, unequal amplitudes and phases, with
/// heave): multibody drift against the sum of the two harmonics' closed forms.
///
/// Measured: −6.7147 against −6.6250 deg/h (−1.4%). Each harmonic alone is within 0.5% of its
/// closed form (−4.770 / −4.767 and −1.867 / −1.858); the rest comes from the 2:1 ratio, at
/// which third-order products such as heave(σ₂)·pitch(σ₁)·roll(σ₂) have a constant part
/// (σ₁ − 2σ₂ = 0) that the linear closed form leaves out. Bound 4.2%: 3× the measured error
/// (and inside the 5% the superposition is required to meet).
#[test]
fn two_harmonic_drift_is_the_sum_of_closed_forms() {
    let s = scenario("two-harmonic-positional", &[]);
    assert_eq!(s.motion.harmonics.len(), 2);
    let r = s.resolve();
    let parts = gyro_rig::instruments::directional_gyro::theory::analytic::Rolling::components(
        &r.deck,
        r.span.window_s(),
    );
    let m = gyro_rig::instruments::directional_gyro::theory::analytic::LoopModel::of(&s.correction);
    let each: Vec<f64> = parts
        .iter()
        .map(|r| {
            gyro_rig::base::units::deg_per_h(
                gyro_rig::instruments::directional_gyro::theory::analytic::drift_rad_s(&m, r),
            )
        })
        .collect();
    // Both harmonics matter: the slower one carries more than a fifth of the sum, so a model
    // that dropped either would miss by far more than the tolerance.
    assert!(each.iter().all(|d| d.abs() > 0.2 * each.iter().sum::<f64>().abs()), "{each:?}");
    let (mb, cf) = drifts(&s);
    assert!((cf - each.iter().sum::<f64>()).abs() < 1e-12);
    println!(
        "two harmonics: multibody {mb:.4}, summed closed forms {cf:.4} ({:+.2}%), parts {each:?}",
        100.0 * (mb / cf - 1.0)
    );
    assert!(rel(mb, cf) < 0.042, "multibody {mb} against summed closed forms {cf}");
}

/// Superposition in the multibody model itself: at σ = 1 and 0.6 rad/s (5:3, no low-order
/// product with a constant part) the drift of both harmonics together equals the sum of the
/// drifts of each alone, run separately. Measured: −7.54584 together against −4.76985 +
/// −2.77675 = −7.54660 (1.0e-4 relative; bound 3e-4), and −7.53298 summed closed forms
/// (0.17%, the single harmonics' own finite-amplitude errors; bound 6e-3).
#[test]
fn multibody_drifts_superpose_for_incommensurate_pairs() {
    let base = "two-harmonic-positional";
    let (both, cf) = drifts(&scenario(base, &[&harmonics(&[H1, H2_06])]));
    let (a, _) = drifts(&scenario(base, &[&harmonics(&[H1])]));
    let (b, _) = drifts(&scenario(base, &[&harmonics(&[H2_06])]));
    println!(
        "σ = 1 and 0.6: together {both:.6}, alone {a:.6} + {b:.6} = {:.6}, closed form {cf:.6}",
        a + b
    );
    assert!(rel(both, a + b) < 3e-4, "together {both} against {a} + {b}");
    assert!(rel(both, cf) < 6e-3, "multibody {both} against closed form {cf}");
}

/// `[[motion.harmonics]]` with a single-harmonic key is bad input: exit 2, keys named.
#[test]
fn harmonics_and_single_keys_do_not_mix() {
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .arg("check")
        .arg(repo("scenarios/two-harmonic-positional.toml"))
        .args(["--set", "motion.roll_phase_deg=10", "--set", "motion.pitch_amplitude_deg=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("motion.harmonics")
            && err.contains("motion.roll_phase_deg")
            && err.contains("motion.pitch_amplitude_deg"),
        "{err}"
    );
    // Likewise a spectrum with a single-harmonic key.
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .arg("check")
        .arg(repo("scenarios/sea-state-moderate.toml"))
        .args(["--set", "motion.frequency_rad_s=2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "motion.spectrum (an irregular sea) cannot be combined with motion.frequency_rad_s"
    ));
    // Written back, harmonic and spectral scenarios parse again (no single-harmonic keys).
    for name in ["two-harmonic-positional", "sea-state-moderate"] {
        let s = scenario(name, &[]);
        let text = toml::to_string(&s).unwrap();
        assert_eq!(Scenario::from_toml(&text, "round trip", &[]).unwrap(), s);
    }
}

/// Writes the CSV of `scenario`'s motion (20 Hz, the project's own `DeckMotion::csv`, as
/// `rig motion` does) and a scenario replaying it (`motion.file` relative to the scenario's
/// directory) into a fresh directory; returns the replay scenario loaded.
fn replay_of(name: &str, dir_name: &str, sets: &[&str]) -> (Scenario, Scenario) {
    let original = scenario(name, sets);
    let dir = common::out_dir(dir_name);
    let csv = gyro_rig::motion::DeckMotion::of(&original.resolve()).csv(
        original.sim.duration_s,
        20.0,
        None,
    );
    std::fs::write(dir.join("motion.csv"), csv).unwrap();
    let mut toml_text = toml::to_string(&original).unwrap();
    let doc: toml::Table = toml_text.parse().unwrap();
    let mut doc = doc;
    let motion = doc.get_mut("motion").unwrap().as_table_mut().unwrap();
    for k in gyro_rig::config::scenario::SINGLE_HARMONIC_KEYS.iter().chain(&["harmonics"]) {
        motion.remove(*k);
    }
    motion.insert("file".into(), toml::Value::String("motion.csv".into()));
    toml_text = toml::to_string(&doc).unwrap();
    std::fs::write(dir.join("replay.toml"), &toml_text).unwrap();
    let replay = Scenario::load(&dir.join("replay.toml"), &[]).expect("replay scenario loads");
    (original, replay)
}

/// The two-harmonic motion written to a CSV and replayed through `motion.file` gives the same
/// multibody drift. Measured: −6.71523 against −6.71471 deg/h (7.8e-5 relative: the splines'
/// acceleration error at 20 samples per second, (σh)²/12 = 2e-4 for σ = 1 rad/s, less on the
/// slower harmonic); bound 2.5e-4, 3×. Its closed form, from the cross-spectrum of the
/// recorded pitch and roll, against the sum of the harmonics' closed forms: −6.62737 against
/// −6.62496 (3.6e-4: the Hann window's leakage over a window that is not whole periods of the
/// motion); bound 1.1e-3.
#[test]
fn recorded_csv_replays_to_the_same_drift() {
    let (original, replay) = replay_of("two-harmonic-positional", "replay-two-harmonic", &[]);
    assert!(replay.motion.recorded.is_some() && replay.motion.harmonics.is_empty());
    let (mb0, cf0) = drifts(&original);
    let out = run(&replay);
    let (mb1, cf1) = (out.summary.drift_deg_per_h.unwrap(), out.summary.analytic.drift_deg_per_h);
    println!(
        "replay: multibody {mb1:.5} against {mb0:.5} ({:.2e}); closed form {cf1:.5} against {cf0:.5} ({:.2e})",
        rel(mb1, mb0),
        rel(cf1, cf0)
    );
    assert!(rel(mb1, mb0) < 2.5e-4, "replayed {mb1} against harmonic {mb0}");
    assert!(rel(cf1, cf0) < 1.1e-3, "spectrum closed form {cf1} against summed harmonics {cf0}");
}

/// The recorded motion's rates and accelerations are the derivatives of its positions:
/// 5-point stencils (h = 10 ms) of the deck joints against the spline's q̇ and q̈, at and
/// between samples, with a recorded heading too. Measured: 6.4e-11 rad/s in q̇ (rounding of
/// the stencil), 3.6e-6 rad/s² in q̈ (the spline's q̈ is continuous but piecewise linear, and
/// a stencil straddling a sample sees the jump of q‴ there); bounds 2e-10 and 1e-5, 3×.
#[test]
fn recorded_motion_rates_are_derivatives_of_positions() {
    let dir = common::out_dir("recorded-rates");
    let mut csv = String::from("t_s,pitch_deg,roll_deg,heave_m,heading_deg\n");
    for i in 0..=1300 {
        let t = i as f64 * 0.05;
        csv += &format!(
            "{t},{},{},{},{}\n",
            3.0 * (0.9 * t).sin(),
            2.0 * (0.6 * t + 1.0).sin(),
            0.3 * (0.7 * t).cos(),
            10.0 + 4.0 * (0.2 * t).sin()
        );
    }
    std::fs::write(dir.join("m.csv"), csv).unwrap();
    std::fs::write(dir.join("s.toml"), "[sim]\nduration_s = 60\n[motion]\nfile = \"m.csv\"\n")
        .unwrap();
    let s = Scenario::load(&dir.join("s.toml"), &[]).unwrap();
    let m = gyro_rig::motion::DeckMotion::of(&s.resolve());
    assert!((m.heading_rad - 10f64.to_radians()).abs() < 1e-12);
    let h = 0.01;
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for t in [3.0, 17.02, 33.333, 50.05] {
        let q = |dt: f64| m.joints(t + dt).q;
        let (m2, m1, p1, p2, c) = (q(-2.0 * h), q(-h), q(h), q(2.0 * h), q(0.0));
        let st = m.joints(t);
        for k in 0..gyro_rig::motion::N_DECK {
            let qd = (m2[k] - 8.0 * m1[k] + 8.0 * p1[k] - p2[k]) / (12.0 * h);
            let qdd = (-m2[k] + 16.0 * m1[k] - 30.0 * c[k] + 16.0 * p1[k] - p2[k]) / (12.0 * h * h);
            e1 = e1.max((st.qd[k] - qd).abs());
            e2 = e2.max((st.qdd[k] - qdd).abs());
            assert!((st.qd[k] - qd).abs() < 2e-10, "joint {k} at {t}: q̇ {} against {qd}", st.qd[k]);
            assert!(
                (st.qdd[k] - qdd).abs() < 1e-5,
                "joint {k} at {t}: q̈ {} against {qdd}",
                st.qdd[k]
            );
        }
    }
    println!("largest stencil differences: q̇ {e1:.2e}, q̈ {e2:.2e}");
}

/// A bad recorded file is bad input: exit 2, the file, line and value named.
#[test]
fn bad_motion_file_is_bad_input() {
    let dir = common::out_dir("bad-motion-file");
    std::fs::write(dir.join("m.csv"), "t_s,pitch_deg,roll_deg\n0,1,1\n0.1,1,nan\n").unwrap();
    std::fs::write(dir.join("s.toml"), "[sim]\nduration_s = 60\n[motion]\nfile = \"m.csv\"\n")
        .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .arg("check")
        .arg(dir.join("s.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("s.toml") && err.contains("m.csv:3: roll_deg = NaN is not a finite number"),
        "{err}"
    );
    // The file together with harmonic keys is refused, naming them.
    std::fs::write(
        dir.join("s.toml"),
        "[sim]\nduration_s = 60\n[motion]\nfile = \"m.csv\"\nroll_phase_deg = 5\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .arg("check")
        .arg(dir.join("s.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(
            "motion.file (a recorded motion) cannot be combined with motion.roll_phase_deg"
        )
    );
}

/// Monte-Carlo over seeds of an irregular sea (the moderate sea state cut to 16 harmonics,
/// whose repeat period is 64 s, and 160 s, to keep the test short): `statistics` over three
/// seeds; the
/// closed form (the sum over the spectrum's components, i.e. the drift its pitch–roll
/// cross-spectrum gives) is the same for every seed, since the wave-slope response ties each
/// component's roll to its pitch; the multibody drifts differ between seeds and their mean
/// stands next to it. Measured: 14.4595 / 14.5221 / 14.4699 deg/h against 14.4586 (mean
/// 14.4838, +0.17%; seeds within 0.44%); bounds 0.5% and 1.3%, 3×.
#[test]
fn sea_state_seeds_give_statistics_next_to_the_cross_spectrum() {
    use gyro_rig::tools::sweep::{self, Param, SweepSpec};
    let path = repo("scenarios/sea-state-moderate.toml");
    let spec = SweepSpec {
        base_toml: std::fs::read_to_string(&path).unwrap(),
        origin: path.display().to_string(),
        base_sets: vec!["motion.spectrum.harmonics=16".into(), "sim.duration_s=160".into()],
        params: vec![Param {
            key: "motion.seed".into(),
            values: vec!["1".into(), "2".into(), "3".into()],
        }],
    };
    let r = sweep::run(&spec, 2, None, None, false);
    assert!(r.rows.iter().all(|row| row.status == "ok"), "{:?}", r.rows);
    let mb = &r.statistics["drift_deg_per_h"];
    let cf = &r.statistics["analytic.drift_deg_per_h"];
    assert_eq!((mb.n, cf.n), (3, 3));
    assert_eq!(cf.std, Some(0.0), "closed form independent of the phases");
    let drifts: Vec<f64> = r.rows.iter().map(|row| row.get("drift_deg_per_h").unwrap()).collect();
    assert!(drifts.windows(2).any(|w| w[0] != w[1]), "seeds give different seas: {drifts:?}");
    println!("seeds: {drifts:?}, mean {:.4} ± {:?}, closed form {:.4}", mb.mean, mb.ci95, cf.mean);
    assert!(rel(mb.mean, cf.mean) < 5e-3, "multibody mean {} against {}", mb.mean, cf.mean);
    for d in drifts {
        assert!(rel(d, cf.mean) < 1.3e-2, "seed drift {d} against {}", cf.mean);
    }
}

/// The shipped recorded-motion CSV is the one the rig writes for the two-harmonic scenario
/// (`rig motion --rate-hz 10`), so it can be regenerated; every new scenario passes
/// `rig check` (keys, ranges, the file, the model and the timestep bound).
#[test]
fn shipped_sea_scenarios_check_and_the_csv_is_generated() {
    let s = scenario("two-harmonic-positional", &[]);
    let note = "deck motion of scenario two-harmonic-positional, written by `rig motion` at 10 Hz";
    let csv =
        gyro_rig::motion::DeckMotion::of(&s.resolve()).csv(s.sim.duration_s, 10.0, Some(note));
    let shipped = std::fs::read_to_string(repo("scenarios/recorded-two-harmonic.csv")).unwrap();
    assert!(shipped == csv, "regenerate the CSV");
    // The command line writes the same bytes.
    let out = Command::new(env!("CARGO_BIN_EXE_rig"))
        .args(["motion", "--rate-hz", "10", "--scenario"])
        .arg(repo("scenarios/two-harmonic-positional.toml"))
        .output()
        .unwrap();
    assert!(
        out.status.success() && out.stdout == shipped.as_bytes(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in [
        "two-harmonic-positional",
        "recorded-two-harmonic",
        "sea-state-moderate",
        "sea-state-rough",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_rig"))
            .arg("check")
            .arg(repo(&format!("scenarios/{name}.toml")))
            .output()
            .unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

/// The directional gyro's heading indication in a turn on a banked deck: a recorded motion
/// turning the deck through 360° (heading column, 2°/s) at a constant 12° roll, vehicle in
/// place. The indication minus the true heading is H's own azimuth change −α plus the gimbal
/// error of the closed form (`tan(ψ̂ − α) = cos φ·tan(ψ − α)` for a level H, ±0.63° at 45°
/// off H; with H's elevation β, a further ≈ sin φ·β), α and β measured. Measured: the
/// outer-gimbal reading matches to 3.6e-10° (the formula is the gimbal's exact kinematics; the
/// rest is the observation taking the heading at MuJoCo's accumulated clock, ~1e-11 s off the
/// sample time here; without the β term it is off by 0.018°, sin 12°·0.086°); bound 1.1e-9°, 3×.
#[test]
fn turn_on_a_banked_deck_shows_the_gimbal_error() {
    let dir = common::out_dir("banked-turn");
    let mut csv = String::from("t_s,pitch_deg,roll_deg,heading_deg\n");
    for i in 0..=4000 {
        let t = i as f64 * 0.05;
        csv += &format!("{t},0,12,{}\n", 2.0 * t);
    }
    std::fs::write(dir.join("turn.csv"), csv).unwrap();
    std::fs::write(dir.join("turn.toml"), "name = \"banked-turn\"\n[sim]\nduration_s = 190\nsettle_s = 10\n[motion]\nfile = \"turn.csv\"\n").unwrap();
    let s = Scenario::load(&dir.join("turn.toml"), &[]).unwrap();
    let out = run(&s);
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for o in out.samples.obs.iter().filter(|o| o.t_s >= 10.0) {
        let psi = (2.0 * o.t_s).to_radians();
        // Indication minus true heading: H's own azimuth change, plus the gimbal error.
        let want =
            gyro_rig::instruments::directional_gyro::theory::analytic::gimbal_heading_error_rad(
                psi,
                12f64.to_radians(),
                o.alpha_rad,
                o.beta_rad,
            ) - o.alpha_rad;
        let got = o.heading_error_rad;
        worst = worst.max((got - want).abs());

        peak = peak.max(want.abs());
    }
    println!(
        "banked turn: peak gimbal error {:.4}°, largest deviation {:.2e}°",
        peak.to_degrees(),
        worst.to_degrees()
    );
    assert!(peak.to_degrees() > 0.6);
    assert!(worst.to_degrees() < 1.1e-9, "{}", worst.to_degrees());
}
