//! The deck's motion from outside (`motion.source = "inputs"`, docs/scenario.md#motion-from-outside):
//! a feed that hands the rig the paper's rolling at its communication points reproduces the
//! prescribed run within the interpolation's error, its closed forms are fitted to what was
//! received, and a scenario that takes inputs without a feed, or a feed without inputs, is
//! refused with the reason.

mod common;

use common::{rel, scenario};
use gyro_rig::config::scenario::Scenario;
use gyro_rig::instrument::RunOptions;
use gyro_rig::instruments::directional_gyro::pipeline as experiment;
use gyro_rig::motion::feed::{MotionFeed, MotionInputs};
use gyro_rig::motion::received::{MotionSample, N_INPUTS};
use std::sync::Arc;

/// The paper's rolling, θ = φ = θ_m sin t with θ_m as the built-in scenario's 2.864789°.
struct PaperRolling;

impl MotionFeed for PaperRolling {
    fn sample(&mut self, t: f64) -> Result<MotionSample, String> {
        let a = 2.864789f64.to_radians();
        let mut values = [0.0; N_INPUTS];
        values[0] = a * t.sin();
        values[1] = a * t.cos();
        values[2] = a * t.sin();
        values[3] = a * t.cos();
        Ok(MotionSample { t_s: t, values })
    }
    fn name(&self) -> String {
        "the paper's rolling in closed form (test)".into()
    }
}

fn inputs_scenario(sets: &[&str]) -> Scenario {
    let text = std::fs::read_to_string(common::repo("examples/cosim/ship-inputs-positional.toml"))
        .unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::from_toml(&text, "ship-inputs-positional", &sets).unwrap()
}

fn feed() -> RunOptions {
    RunOptions {
        motion: Some(MotionInputs {
            feed: Arc::new(|| Box::new(PaperRolling) as Box<dyn MotionFeed>),
            each_control_instant: true,
        }),
        ..RunOptions::default()
    }
}

/// Fed at each 50-Hz control instant with the state at its end, the rig's run equals the
/// prescribed one (same controller) within the cubic Hermite's error over 20 ms; with the
/// state at the start (one period late), within the same, since a delay of the whole motion
/// leaves a steady sea's rectified drift as it is. The closed forms are fitted to the received
/// motion: the prescribed run's to the fit's accuracy.
#[test]
fn a_fed_rolling_gives_the_prescribed_run() {
    let prescribed = common::run(&scenario(
        "paper-positional-phase0",
        &["sim.duration_s=60", "correction.sample_hz=50"],
    ))
    .summary;
    for at in ["end", "start"] {
        let set = format!("motion.inputs_at={at}");
        let out = experiment::run(&inputs_scenario(&[&set]), &feed()).expect("runs").summary;
        eprintln!(
            "{:?} {:?} {:?} {} {:?}",
            out.head.warnings,
            out.head.diverged_at_s,
            out.head.divergence_reason,
            out.head.steps,
            out.head.motion_inputs
        );
        let (d, t) = (out.drift_deg_per_h.unwrap(), out.tilt_amplitude_deg.unwrap());
        let (d0, t0) =
            (prescribed.drift_deg_per_h.unwrap(), prescribed.tilt_amplitude_deg.unwrap());
        eprintln!(
            "inputs at {at}: drift {d} against {d0} ({:.3e}), tilt {t} against {t0} ({:.3e})",
            rel(d, d0),
            rel(t, t0)
        );
        eprintln!(
            "analytic {} against {}",
            out.analytic.drift_deg_per_h, prescribed.analytic.drift_deg_per_h
        );
        let m = out.head.motion_inputs.as_ref().expect("motion_inputs in the summary");
        assert_eq!(m["inputs_at"], at);
        assert!(m["interpolation"].as_str().unwrap().contains("cubic Hermite"));
        // Measured 4.70e-5 (end) and 4.89e-5 (start) in both: the Hermite's acceleration is off by
        // up to h²·σ²/12 = 3.3e-5 of the rolling's at h = 20 ms, and the ideal sensor reads the
        // deck's acceleration at z_c. About 3× that.
        assert!(rel(d, d0) < 1.5e-4, "{d} {d0}");
        assert!(rel(t, t0) < 1.5e-4, "{t} {t0}");
        // The closed forms of the fitted motion: measured 2e-11 from the prescribed run's (the
        // fit recovers σ, the amplitudes and Δ to the interpolant's value error, ~1e-11).
        let (a, a0) = (out.analytic.drift_deg_per_h, prescribed.analytic.drift_deg_per_h);
        assert!(rel(a, a0) < 1e-9, "{a} {a0}");
    }
}

/// A scenario that takes its motion from outside refuses a run without a feed (rig run has
/// none), a prescribed one refuses a feed, and so does an instrument that takes none.
#[test]
fn inputs_without_a_feed_and_a_feed_without_inputs_are_refused() {
    let e = experiment::run(&inputs_scenario(&[]), &RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("motion.source = \"inputs\"") && e.contains("this command has none"), "{e}");
    let e = experiment::run(
        &scenario("paper-positional-phase0", &["sim.duration_s=1", "sim.settle_s=0.5"]),
        &feed(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("prescribes the deck's motion"), "{e}");
    // A feed handed to an instrument that takes none (the gyro-compass) through the registry
    // is refused with its reason before anything runs, never dropped.
    let e = gyro_rig::instruments::run(&scenario("gyrocompass-settle-45N", &[]), &feed())
        .unwrap_err()
        .to_string();
    assert!(e.contains("instrument = \"gyrocompass\" does not take it"), "{e}");
}

/// `motion.source = "inputs"` takes none of the prescribed motion's keys, no `[vehicle]` track
/// keys and not the gyro-compass; each refusal names what was given.
#[test]
fn a_motion_from_outside_refuses_the_prescribed_keys() {
    let base = "[motion]\nsource = \"inputs\"\n";
    for (extra, named) in [
        ("roll_amplitude_deg = 3\n", "motion.roll_amplitude_deg"),
        ("heading_deg = 90\n", "motion.heading_deg"),
        ("file = \"x.csv\"\n", "motion.file"),
    ] {
        let e =
            Scenario::from_toml(&format!("{base}{extra}"), "probe", &[]).unwrap_err().to_string();
        assert!(e.contains(named) && e.contains("motion.source = \"inputs\""), "{e}");
    }
    let e = Scenario::from_toml(base, "probe", &["vehicle.speed_m_s=5".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("vehicle.speed_m_s = 5") && e.contains("track over the Earth"), "{e}");
    // The gyro-compass says, through the registry, that it takes no motion from outside.
    let e = Scenario::from_toml(base, "probe", &["instrument=gyrocompass".into()])
        .and_then(gyro_rig::instruments::checked)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("instrument = \"gyrocompass\" does not take it")
            && e.contains("gyro-compass's pipeline"),
        "{e}"
    );
    // Written back, it parses again with the same keys: no prescribed keys, source and inputs_at.
    let s = Scenario::from_toml(base, "probe", &["motion.inputs_at=start".into()]).unwrap();
    let text = toml::to_string(&s).unwrap();
    assert!(
        text.contains("source = \"inputs\"")
            && text.contains("inputs_at = \"start\"")
            && !text.contains("roll_amplitude_deg"),
        "{text}"
    );
    assert_eq!(Scenario::from_toml(&text, "probe", &[]).unwrap(), s);
}
