//! The directional gyro's timed variants: (a) the bare `mj_step` loop, (b) and (c) its
//! pipeline without and with recording, (d) its simplified ODE, and N (b) runs on N threads.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::{Clock, LoopTime, Timing, bench_scenario, n_steps, time_steps};
use crate::instruments::directional_gyro::physics::plant::{Engine, Plant};
use crate::instruments::directional_gyro::pipeline::{self, RunOptions};
use crate::motion::DeckMotion;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// Plant built from the scenario and reset onto its deck trajectory at t = 0.
fn reset_plant(s: &Scenario) -> Result<Plant, RigError> {
    let r = s.resolve();
    let mut plant = Plant::new(&r.plant)?;
    plant.reset(&DeckMotion::of(&r));
    Ok(plant)
}

/// Wall time of `Plant::new` + `reset` (s): model compilation, the set-up cost that (b) and (c)
/// pay once per run and (a) does not.
pub fn setup_time(s: &Scenario) -> Result<f64, RigError> {
    let t = Instant::now();
    let plant = reset_plant(s)?;
    let wall = t.elapsed().as_secs_f64();
    drop(plant);
    Ok(wall)
}

/// (a) The bare loop: `mj_step` only, `n_steps(s)` times, on the scenario's plant after reset.
pub fn bare_loop(s: &Scenario) -> Result<Timing, RigError> {
    let mut plant = reset_plant(s)?;
    let n = n_steps(s);
    let t0 = plant.time_s();
    let mut t = time_steps(n, s.sim.timestep_s, || plant.data.step());
    if !plant.healthy() {
        return Err(RigError::other(format!("bench: the bare loop of {} diverged", s.name)));
    }
    t.sim_s = plant.time_s() - t0;
    Ok(t)
}

/// A fresh temporary output directory for one recording run.
fn temp_out_dir(tag: &str) -> Result<PathBuf, RigError> {
    let d = std::env::temp_dir().join(format!("rig-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).map_err(|e| RigError::other(format!("{}: {e}", d.display())))?;
    Ok(d)
}

/// (b) with `record = false`: the rig loop with no output at all; (c) with `record = true`:
/// recording and summary at the scenario's rates into a temporary directory (removed after).
/// (the stepping loop alone, as the run times it, `RunOptions::loop_time`; the whole run call,
/// set-up, closed forms and summary included).
pub fn rig_loop(s: &Scenario, record: bool) -> Result<(Timing, Timing), RigError> {
    let lt = Arc::new(LoopTime::default());
    let (t, sum) = timed_run_with(s, record, Engine::LEAN, Some(lt.clone()))?;
    if sum.head.diverged {
        return Err(RigError::other(format!(
            "bench: the rig loop of {} diverged at {:?} s",
            s.name, sum.head.diverged_at_s
        )));
    }
    let stepping = lt.get().ok_or_else(|| RigError::other("bench: the run timed no loop"))?;
    Ok((stepping, t))
}

/// One timed `pipeline::run` on an engine configuration, with its summary (recording, when
/// asked, into a temporary directory removed afterwards).
pub fn timed_run(
    s: &Scenario,
    record: bool,
    engine: Engine,
) -> Result<(Timing, crate::instruments::directional_gyro::summary::Summary), RigError> {
    timed_run_with(s, record, engine, None)
}

/// [`timed_run`], its loop's time left in `loop_time`.
fn timed_run_with(
    s: &Scenario,
    record: bool,
    engine: Engine,
    loop_time: Option<Arc<LoopTime>>,
) -> Result<(Timing, crate::instruments::directional_gyro::summary::Summary), RigError> {
    let dir = if record { Some(temp_out_dir("rec")?) } else { None };
    let opts = RunOptions { out_dir: dir.clone(), record, loop_time, ..RunOptions::default() };
    let clock = Clock::start();
    let out = pipeline::run_with_engine(s, &opts, engine);
    let (wall_s, cpu_s) = clock.stop();
    if let Some(d) = &dir {
        let _ = std::fs::remove_dir_all(d);
    }
    let sum = out?.summary;
    Ok((Timing { steps: sum.head.steps, sim_s: sum.head.sim_time_s, wall_s, cpu_s }, sum))
}

/// Why (d) is missing, while it is.
pub const SIMPLIFIED_MISSING: &str = "the simplified-ODE model did not run";

/// (d) The simplified-ODE model of the same scenario ([`crate::instruments::directional_gyro::theory::simplified::run`]), over the
/// same simulated time. It has its own, larger step, so (d) is compared per simulated second,
/// not per step. `Option` so that a build without the model reports (d) as missing.
pub fn simplified_loop(s: &Scenario) -> Option<Result<Timing, RigError>> {
    let clock = Clock::start();
    let out = crate::instruments::directional_gyro::theory::simplified::run(&s.resolve());
    let (wall_s, cpu_s) = clock.stop();
    // simplified::run integrates round(duration / dt) steps of its dt: the duration, to rounding.
    Some(Ok(Timing { steps: out.steps, sim_s: s.sim.duration_s, wall_s, cpu_s }))
}

/// `n` independent (b) runs, one after the other and then on `n` threads (as `rig sweep
/// --jobs n` runs its points): (sequential, parallel) wall time (s).
pub fn n_runs(s: &Scenario, n: usize) -> Result<(f64, f64), RigError> {
    crate::instrument::bench::n_runs(n, || rig_loop(s, false))
}

/// The scenario with its duration replaced, validated like a `--set sim.duration_s=…`.
pub fn with_duration(s: &Scenario, duration_s: f64) -> Result<Scenario, RigError> {
    bench_scenario(s, duration_s, false)
}
