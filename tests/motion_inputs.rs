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
/// none), and a prescribed one refuses a feed, whichever the instrument.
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
    // The gyro-compass and the vertical gyro take a feed, and refuse it the same way on a
    // prescribed motion, through the registry: never dropped.
    for name in ["gyrocompass-settle-45N", "vertical-marine-rolling"] {
        let e = gyro_rig::instruments::run(&scenario(name, &[]), &feed()).unwrap_err().to_string();
        assert!(e.contains("prescribes the deck's motion"), "{name}: {e}");
    }
}

/// `motion.source = "inputs"` takes none of the prescribed motion's keys, no `[vehicle]` track
/// keys; each refusal names what was given.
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
    // The gyro-compass and the vertical gyro take a motion from outside, through the registry.
    for it in ["gyrocompass", "vertical-gyro"] {
        let s = Scenario::from_toml(base, "probe", &[format!("instrument={it}")]).unwrap();
        assert!(gyro_rig::instruments::checked(s).is_ok(), "{it} takes a motion from outside");
    }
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

/// The ship of gyrocompass-speed-change as a feed: at rest at 45° N, heading North, then
/// accelerating North at 0.10289 m/s² over t = 100–200 s to 20 kn (10.289 m/s), on a still sea.
struct SpeedChange;

impl MotionFeed for SpeedChange {
    fn sample(&mut self, t: f64) -> Result<MotionSample, String> {
        let (a, t0, t1) = (0.10289, 100.0, 200.0);
        let (north, v) = if t <= t0 {
            (0.0, 0.0)
        } else if t <= t1 {
            (0.5 * a * (t - t0) * (t - t0), a * (t - t0))
        } else {
            (0.5 * a * (t1 - t0) * (t1 - t0) + a * (t1 - t0) * (t - t1), a * (t1 - t0))
        };
        let mut values = [0.0; N_INPUTS];
        values[8] = north;
        values[9] = v;
        Ok(MotionSample { t_s: t, values })
    }
    fn name(&self) -> String {
        "the speed change of gyrocompass-speed-change in closed form (test)".into()
    }
}

fn fed(make: fn() -> Box<dyn MotionFeed>) -> RunOptions {
    RunOptions {
        motion: Some(MotionInputs { feed: Arc::new(make), each_control_instant: true }),
        ..RunOptions::default()
    }
}

/// A built-in scenario with its `[motion]` and `[vehicle]` tables replaced by a motion from
/// outside (the start latitude and the Earth's rotation kept, `offset_m` as given).
fn from_outside(name: &str, offset_m: f64, sets: &[&str]) -> Scenario {
    let text = std::fs::read_to_string(common::repo(&format!("scenarios/{name}.toml"))).unwrap();
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = line == "[motion]" || line == "[vehicle]";
        }
        if !skip {
            out += line;
            out += "\n";
        }
    }
    out += &format!(
        "[motion]\nsource = \"inputs\"\noffset_m = {offset_m}\n[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n"
    );
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::from_toml(&out, name, &sets).unwrap()
}

/// The compass steaming through gyrocompass-speed-change's speed change fed from outside (the
/// ship's track at each 5-ms step) deflects as on the built-in manoeuvre: its heading error at
/// each sample, and the ballistic deflection over the manoeuvre, equal the prescribed run's
/// within the interpolation's error; the summary says it was received, its closed forms come
/// from the received track (a still deck), and there is no manoeuvre block (the scenario
/// prescribes none).
#[test]
fn the_compass_fed_a_speed_change_deflects_as_the_built_in_manoeuvre() {
    let sets = ["sim.duration_s=400", "sim.settle_s=300"];
    let prescribed = common::compass(&scenario("gyrocompass-speed-change", &sets));
    let s = from_outside("gyrocompass-speed-change", 2.0, &sets);
    let out = common::compass_run(&s, &fed(|| Box::new(SpeedChange))).expect("runs");
    let (a, b) = (&out.samples, &prescribed.samples);
    assert_eq!(a.t_s, b.t_s);
    let worst = a
        .heading_error_rad
        .iter()
        .zip(&b.heading_error_rad)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let at = |v: &[f64], t: f64| v[a.t_s.iter().position(|&x| x == t).unwrap()];
    let deflection = |v: &[f64]| at(v, 200.0) - at(v, 100.0);
    let (d, d0) = (deflection(&a.heading_error_rad), deflection(&b.heading_error_rad));
    eprintln!(
        "fed: deflection {:.6}° against {:.6}° ({:.3e}), worst heading-error gap {:.3e}°",
        d.to_degrees(),
        d0.to_degrees(),
        rel(d, d0),
        worst.to_degrees()
    );
    let h = &out.summary.head;
    let m = h.motion_inputs.as_ref().expect("motion_inputs in the summary");
    assert!(m["interpolation"].as_str().unwrap().contains("cubic Hermite"), "{m}");
    assert!(m["closed_forms_from"]["received_track"].is_string(), "{m}");
    eprintln!("{m}");
    let (e, e0) =
        (out.summary.analytic.heading_error_deg, prescribed.summary.analytic.heading_error_deg);
    eprintln!("closed-form heading error {e} against {e0} ({:.3e})", rel(e, e0));
    eprintln!("true speed {} against {}", h.true_speed_m_s, prescribed.summary.head.true_speed_m_s);
    assert!(d0.to_degrees() > 1.0, "the manoeuvre deflects the compass: {d0}");
    // Measured 1.2e-10 relative for the deflection and 3.9e-9° at worst along the run: fed at
    // each step, the Hermite reproduces the piecewise-quadratic track exactly but over the two
    // steps that hold the acceleration's jumps (t = 100 s, 200 s). About 3× that.
    assert!(rel(d, d0) < 4e-10, "{d} {d0}");
    assert!(worst.to_degrees() < 1.2e-8, "{worst}");
    assert!((h.true_speed_m_s - prescribed.summary.head.true_speed_m_s).abs() < 1e-9);
    // The closed forms from the received track: measured 2.4e-5 relative from the prescribed
    // run's (5e-6°, far below the heading error's 0.01° swing after the manoeuvre).
    assert!(rel(e, e0) < 7e-5, "{e} {e0}");
    assert!(out.summary.measured.manoeuvre.is_none());
}

/// The vertical gyro on vertical-marine-rolling's deck (the paper's rolling, 2 m above the
/// rolling centre, at 45° N) fed from outside at each step equals the prescribed run within the
/// interpolation's error, and its closed forms are the prescribed run's, fitted to what was
/// received.
#[test]
fn the_vertical_gyro_fed_a_rolling_deck_equals_the_prescribed_run() {
    use gyro_rig::instruments::vertical_gyro::{samples::Samples, summary_of};
    let sets = ["sim.duration_s=200", "sim.settle_s=100"];
    let prescribed = gyro_rig::instruments::run(
        &scenario("vertical-marine-rolling", &sets),
        &RunOptions::default(),
    )
    .expect("runs");
    let s = from_outside("vertical-marine-rolling", 2.0, &sets);
    let out = gyro_rig::instruments::run(&s, &fed(|| Box::new(PaperRolling))).expect("runs");
    let (a, b) =
        (out.samples_as::<Samples>().unwrap(), prescribed.samples_as::<Samples>().unwrap());
    assert_eq!(a.t_s, b.t_s);
    let gap =
        |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
    let pitch = gap(&a.pitch_error_rad(), &b.pitch_error_rad());
    let roll = gap(&a.roll_error_rad(), &b.roll_error_rad());
    let (sa, sb) = (summary_of(&out.summary).unwrap(), summary_of(&prescribed.summary).unwrap());
    let (t, t0) = (sa.measured.steady_tilt_deg.unwrap(), sb.measured.steady_tilt_deg.unwrap());
    eprintln!(
        "fed: pitch-error gap {pitch:.3e} rad, roll-error gap {roll:.3e} rad, steady tilt {t} against {t0} ({:.3e})",
        rel(t, t0)
    );
    let (f, f0) = (sa.analytic.analytic.steady_tilt_deg, sb.analytic.analytic.steady_tilt_deg);
    eprintln!("closed-form steady tilt {f:?} against {f0:?}");
    let m = sa.head.motion_inputs.as_ref().expect("motion_inputs in the summary");
    assert!(m["interpolation"].as_str().unwrap().contains("cubic Hermite"), "{m}");
    assert_eq!(m["closed_forms_from"]["components"].as_array().map(|c| c.len()), Some(1), "{m}");
    // Measured 4.6e-10 rad (pitch) and 1.1e-9 rad (roll) at worst, 2.0e-7 of the steady tilt:
    // the Hermite's acceleration is off by up to h²·σ²/12 = 1.2e-6 of the rolling's over a
    // step h = 1/260 s, and the erection sensor reads the deck's acceleration. About 3× that.
    assert!(pitch < 1.5e-9 && roll < 3.5e-9, "{pitch} {roll}");
    assert!(rel(t, t0) < 6e-7, "{t} {t0}");
    // The fitted motion's closed forms: measured 2e-11 from the prescribed run's.
    assert!(rel(f.unwrap(), f0.unwrap()) < 1e-9, "{f:?} {f0:?}");
}

/// The feed of [`PaperRolling`] with the times of an FMI master that counts its communication
/// points as `k·0.02` and steps `h = (k+1)·0.02 − k·0.02` (examples/cosim/master.py): the
/// ship's state at `t + h`, handed over as the rig's own time `6(k+1)·(1/300)`; the two
/// differ in their last bits.
struct MasterTimes;

impl MotionFeed for MasterTimes {
    fn sample(&mut self, t: f64) -> Result<MotionSample, String> {
        let step = 0.02f64;
        let k = (t / step).round() as i64 - 1;
        let at = if k < 0 {
            0.0
        } else {
            let t0 = k as f64 * step;
            t0 + ((k + 1) as f64 * step - t0)
        };
        Ok(MotionSample { t_s: t, ..PaperRolling.sample(at)? })
    }
    fn name(&self) -> String {
        "the paper's rolling at an FMI master's times (test)".into()
    }
}

/// [`PaperRolling`] at its times scaled by `1 + ε` (a last-bit change of every sample at ε = 2.2e-16).
struct Scaled(f64);

impl MotionFeed for Scaled {
    fn sample(&mut self, t: f64) -> Result<MotionSample, String> {
        Ok(MotionSample { t_s: t, ..PaperRolling.sample(t * (1.0 + self.0))? })
    }
    fn name(&self) -> String {
        "the paper's rolling at slightly scaled times (test)".into()
    }
}

/// Where the FMU path's gap to the in-process feed (4.2e-8 in drift, tests/python/test_cosim.py)
/// comes from. The FMU's own sequence — the motion point at each fmi2DoStep, its six rig steps,
/// the next sample taken ahead — run in-process gives the in-process feed's run bit for bit;
/// the gap is the master's times: the ship's state at the master's `k·0.02 + h`, a few ulps from
/// the rig's `6(k+1)·(1/300)`, gives the same 4.2e-8. That is the floor of the run's drift
/// against last-bit changes of its motion, not a systematic error: scaling every sample's time
/// by 1 + 2.2e-16 moves the drift by 1e-8 to 1.4e-7, by 1 + 1e-11 by as much (not in
/// proportion).
#[test]
fn the_fmu_paths_gap_is_the_masters_times_at_the_drifts_rounding_floor() {
    let s = inputs_scenario(&["motion.inputs_at=end"]);
    let fed = |feed: Arc<dyn Fn() -> Box<dyn MotionFeed> + Send + Sync>, each| RunOptions {
        motion: Some(MotionInputs { feed, each_control_instant: each }),
        ..RunOptions::default()
    };
    let inproc = experiment::run(&s, &feed()).unwrap().summary.drift_deg_per_h.unwrap();
    // The FMU's calls (fmu/src/lib.rs: Instance::advance), at its 20-ms communication step.
    let mut rig = experiment::set_up(&s, &fed(Arc::new(|| Box::new(PaperRolling)), false)).unwrap();
    experiment::sample_ahead(&mut rig);
    let (dt, mut done) = (s.sim.timestep_s, 0u64);
    while !experiment::view(&rig).over {
        experiment::motion_point(&mut rig, done as f64 * dt, (done + 6) as f64 * dt).unwrap();
        for _ in 0..6 {
            if experiment::step(&mut rig).unwrap() {
                break;
            }
        }
        done += 6;
        experiment::sample_ahead(&mut rig);
    }
    let est = experiment::estimate(&rig);
    let fmu_sequence = experiment::summarise(&rig, est.as_ref()).drift_deg_per_h.unwrap();
    assert_eq!(fmu_sequence, inproc, "the FMU's call sequence is the in-process run's");
    let master = experiment::run(&s, &fed(Arc::new(|| Box::new(MasterTimes)), true))
        .unwrap()
        .summary
        .drift_deg_per_h
        .unwrap();
    let floor: Vec<f64> = [2.2e-16, 1e-11]
        .map(|e| {
            let run = experiment::run(&s, &fed(Arc::new(move || Box::new(Scaled(e))), true));
            rel(run.unwrap().summary.drift_deg_per_h.unwrap(), inproc)
        })
        .to_vec();
    eprintln!(
        "master's times: {:.3e}; times scaled by 1 + 2.2e-16, 1 + 1e-11: {floor:?}",
        rel(master, inproc)
    );
    // A floor, not a value: which last bits change decides where in 1e-8–1e-7 each lands.
    // Measured 1.403e-7 (the FMU path's own gap) and 1.8e-8, 3.9e-8; and after the level
    // frame's and the deck chain's rounding changed (each sine once, the chain solved in
    // closed form), 4.2e-8 and 1.39e-7, 9.0e-9. About 3× the largest, 1.4e-7, for each.
    assert!(rel(master, inproc) < 4.5e-7, "{master} {inproc}");
    assert!(floor.iter().all(|&r| r < 4.5e-7), "{floor:?}");
    // The floor is no systematic error: a change 5e4 times larger moves the drift about as much.
    assert!(floor[1] < 10.0 * floor[0].max(1e-9), "{floor:?}");
}
