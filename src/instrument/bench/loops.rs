//! The bench any instrument gets from its bare loop alone: (a) the bare `mj_step` of its own
//! model, (b) its rig loop without recording and (c) with recording — (b) and (c) being the
//! stepping loop of its `Instrument::run`, as the run times it (`RunOptions::loop_time`), and
//! also timed around the whole call (model loading, closed forms, summary and files included)
//! — interleaved over the repetitions with a rotating order; the medians, the paired CPU ratios b/a and c/a, the
//! set-up the run pays once and (a) does not, the sweep proxy on N threads, and with
//! `--frontier` the instrument's timestep frontier ([`mod@crate::instrument::bench::frontier`]).

use crate::base::clock::{Clock, LoopTime, Timing};
use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::Instrument;
use crate::instrument::bench::contract::Bench;
use crate::instrument::bench::frontier::{FrontierSpec, TimestepFrontier, frontier};
use crate::instrument::bench::interleave::order;
use crate::instrument::bench::options::BenchOptions;
use crate::instrument::bench::parallel::{
    ParallelReport, load_average, n_runs, parallel_jobs, parallel_report,
};
use crate::instrument::bench::scenario::bench_scenario;
use crate::instrument::bench::stats::{VariantReport, median, ratio_to_bare};
use crate::instrument::bench::table::{
    RATIOS_NOTE, setup_line, variant_heading, variant_row, whole_run_line,
};
use crate::instrument::options::RunOptions;
use crate::instrument::report::BenchReport;
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

/// The rig loop's budget against the bare step: within 3% (paired CPU ratio b/a).
pub const RIG_OVER_BARE_MAX: f64 = 1.03;

/// An instrument's bench from its bare loop.
pub struct LoopBench {
    /// The instrument whose rig loop is timed (its `Instrument::run`).
    pub instrument: &'static dyn Instrument,
    /// (a) its bare loop: `mj_step` only, [`crate::instrument::bench::n_steps`] times, on its
    /// plant built from the scenario and reset, with no deck drive, law, observation or
    /// logging — MuJoCo's floor for its model; only the stepping is timed.
    pub bare: fn(&Scenario) -> Result<Timing, RigError>,
    /// ω·dt of its fastest mode at the scenario's timestep (what the timestep bound checks).
    pub fastest_omega_dt: fn(&Scenario) -> Result<f64, RigError>,
    /// Its accuracy/cost frontier (`--frontier`); `None`: it has none, and says so.
    pub frontier: Option<FrontierSpec>,
}

/// Everything the bench of a [`LoopBench`] reports.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct LoopReport {
    /// The instrument's name.
    pub instrument: String,
    /// The scenario benched.
    pub scenario: String,
    /// Its integrator and timestep (s).
    pub integrator: String,
    /// The scenario's timestep (s).
    pub timestep_s: f64,
    /// ω·dt of the model's fastest mode at that timestep (the bound is 0.5).
    pub fastest_omega_dt: f64,
    /// Simulated time per variant and repetition (s).
    pub duration_s: f64,
    /// The estimation window's start of the runs (s): the scenario's, or half the duration when
    /// the scenario's is longer ([`bench_scenario`]).
    pub settle_s: f64,
    /// Repetitions.
    pub reps: usize,
    /// What (b) pays once per run and (a) does not (model loading and reset), CPU s: the
    /// median of (a)'s whole call less its timed loop.
    pub setup_cpu_s: f64,
    /// (a) bare `mj_step`.
    pub bare: VariantReport,
    /// (b) the rig loop without recording.
    pub rig: VariantReport,
    /// (c) the rig loop recording.
    pub recording: VariantReport,
    /// b/a: median over repetitions of the per-repetition ratio of process-CPU time per
    /// simulated second (= per step: (a) and (b) step the same steps).
    pub ratio_rig_over_bare: f64,
    /// c/a, likewise.
    pub ratio_recording_over_bare: f64,
    /// c/b.
    pub ratio_recording_over_rig: f64,
    /// b/a and c/a with (b) and (c) timed around their whole run call (set-up, closed forms,
    /// summary and files included): what a short run pays on top of its loop.
    pub ratio_run_over_bare: f64,
    /// c/a of the whole run call, likewise.
    pub ratio_recording_run_over_bare: f64,
    /// b/a from wall time (sensitive to the machine's other load).
    pub ratio_rig_over_bare_wall: f64,
    /// c/a from wall time.
    pub ratio_recording_over_bare_wall: f64,
    /// The budget of b/a ([`RIG_OVER_BARE_MAX`]) and whether this measurement meets it.
    pub rig_over_bare_max: f64,
    /// b/a ≤ its budget.
    pub rig_ok: bool,
    /// 1-minute load average of the machine before and after the benchmark.
    pub load_average: [f64; 2],
    /// N rig runs on N threads against N in sequence (`None` with `--no-parallel`).
    pub parallel: Option<ParallelReport>,
    /// `--frontier` only.
    pub frontier: Option<TimestepFrontier>,
    /// Why there is no frontier, when it was asked for and the instrument has none.
    pub frontier_missing: Option<String>,
}

/// Variants: bare, rig, recording.
const VARIANTS: usize = 3;

/// A fresh temporary output directory for one recording run.
fn temp_out_dir() -> Result<PathBuf, RigError> {
    let d = std::env::temp_dir().join(format!("rig-bench-{}-rec", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).map_err(|e| RigError::other(format!("{}: {e}", d.display())))?;
    Ok(d)
}

impl LoopBench {
    /// (b) with `record = false`: the instrument's run with no output at all; (c) with `record =
    /// true`: recording and summary at the scenario's rates into a temporary directory (removed
    /// after). Its stepping loop as the run times it, and the whole `Instrument::run` call.
    pub fn rig_loop(&self, s: &Scenario, record: bool) -> Result<(Timing, Timing), RigError> {
        let dir = if record { Some(temp_out_dir()?) } else { None };
        let lt = Arc::new(LoopTime::default());
        let opts = RunOptions {
            out_dir: dir.clone(),
            record,
            loop_time: Some(lt.clone()),
            ..RunOptions::default()
        };
        let clock = Clock::start();
        let out = self.instrument.run(s, &opts);
        let (wall_s, cpu_s) = clock.stop();
        if let Some(d) = &dir {
            let _ = std::fs::remove_dir_all(d);
        }
        let out = out?;
        let h = out.summary.head();
        if h.diverged {
            return Err(RigError::other(format!(
                "bench: the rig loop of {} diverged at {:?} s",
                s.name, h.diverged_at_s
            )));
        }
        let stepping = lt.get().ok_or_else(|| {
            RigError::other(format!(
                "bench: {}'s run timed no stepping loop (RunOptions::loop_time)",
                self.instrument.part().name
            ))
        })?;
        Ok((stepping, Timing { steps: h.steps, sim_s: h.sim_time_s, wall_s, cpu_s }))
    }

    /// (a) with the CPU time of its whole call (set-up included).
    fn bare_with_setup(&self, s: &Scenario) -> Result<(Timing, f64), RigError> {
        let clock = Clock::start();
        let t = (self.bare)(s)?;
        Ok((t, clock.stop().1 - t.cpu_s))
    }

    /// Runs the bench on a scenario (its duration replaced by `opts.duration_s`).
    pub fn report(&self, scenario: &Scenario, opts: &BenchOptions) -> Result<LoopReport, RigError> {
        if opts.reps == 0 {
            return Err(RigError::input("--reps 0: need at least 1 repetition"));
        }
        let s = bench_scenario(scenario, opts.duration_s, true)?;
        let load0 = load_average();
        // Pages in the library and the model before timing anything (1000 bare steps).
        let mut warm = s.clone();
        warm.sim.duration_s = (warm.sim.timestep_s * 1000.0).min(warm.sim.duration_s);
        (self.bare)(&warm)?;
        let mut t: Vec<Vec<Timing>> = vec![Vec::new(); VARIANTS];
        let mut runs: Vec<Vec<Timing>> = vec![Vec::new(); VARIANTS];
        let (mut setup, mut par) = (Vec::new(), Vec::new());
        let par_load = load_average();
        for rep in 0..opts.reps {
            for v in order(rep, VARIANTS) {
                let (x, run) = match v {
                    0 => {
                        let (x, set_up) = self.bare_with_setup(&s)?;
                        setup.push(set_up);
                        (x, x)
                    }
                    _ => self.rig_loop(&s, v == 2)?,
                };
                t[v].push(x);
                runs[v].push(run);
            }
            if opts.parallel {
                par.push(n_runs(parallel_jobs(), || self.rig_loop(&s, false))?);
            }
        }
        let (frontier, frontier_missing) = match (&self.frontier, opts.frontier) {
            (_, false) => (None, None),
            (Some(spec), true) => (Some(frontier(self.instrument, scenario, spec)?), None),
            (None, true) => (None, Some("this instrument's bench has no frontier".to_string())),
        };
        let reps = opts.reps;
        let (rb, cb) = (ratio_to_bare(&t, 1, reps, false), ratio_to_bare(&t, 2, reps, false));
        Ok(LoopReport {
            instrument: self.instrument.part().name.to_string(),
            scenario: s.name.clone(),
            integrator: format!("{:?}", s.sim.integrator).to_lowercase(),
            timestep_s: s.sim.timestep_s,
            fastest_omega_dt: (self.fastest_omega_dt)(&s)?,
            duration_s: s.sim.duration_s,
            settle_s: s.sim.settle_s,
            reps,
            setup_cpu_s: median(&setup),
            bare: VariantReport::from(&t[0]),
            rig: VariantReport::from(&t[1]),
            recording: VariantReport::from(&t[2]),
            ratio_rig_over_bare: rb,
            ratio_recording_over_bare: cb,
            ratio_recording_over_rig: cb / rb,
            ratio_run_over_bare: ratio_to_bare(&runs, 1, reps, false),
            ratio_recording_run_over_bare: ratio_to_bare(&runs, 2, reps, false),
            ratio_rig_over_bare_wall: ratio_to_bare(&t, 1, reps, true),
            ratio_recording_over_bare_wall: ratio_to_bare(&t, 2, reps, true),
            rig_over_bare_max: RIG_OVER_BARE_MAX,
            rig_ok: rb <= RIG_OVER_BARE_MAX,
            load_average: [load0, load_average()],
            parallel: parallel_report(&par, par_load),
            frontier,
            frontier_missing,
        })
    }
}

impl Bench for LoopBench {
    fn run(&self, s: &Scenario, o: &BenchOptions) -> Result<BenchReport, RigError> {
        let r = self.report(s, o)?;
        Ok(BenchReport {
            json: serde_json::to_string(&r).expect("bench report serialises"),
            table: r.table(),
        })
    }
}

impl LoopReport {
    /// The human table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "bench: {} ({}) — {} at dt = {} s (fastest ω·dt = {:.3}), {} s simulated per variant (settle_s {}), median of {} reps\n\n",
            self.scenario,
            self.instrument,
            self.integrator,
            self.timestep_s,
            self.fastest_omega_dt,
            self.duration_s,
            self.settle_s,
            self.reps
        );
        let bare_cpu = self.bare.cpu_us_per_step;
        out += &variant_heading();
        out += &variant_row("(a) bare mj_step", &self.bare, bare_cpu, (1.0, 1.0));
        out += &variant_row(
            "(b) rig loop, no recording",
            &self.rig,
            bare_cpu,
            (self.ratio_rig_over_bare, self.ratio_rig_over_bare_wall),
        );
        out += &variant_row(
            "(c) rig loop, recording",
            &self.recording,
            bare_cpu,
            (self.ratio_recording_over_bare, self.ratio_recording_over_bare_wall),
        );
        out += RATIOS_NOTE;
        out += &whole_run_line(self.ratio_run_over_bare, self.ratio_recording_run_over_bare);
        out += &setup_line(1e3 * self.setup_cpu_s, "CPU", self.load_average);
        if let Some(p) = &self.parallel {
            out += &p.line();
        }
        out += &format!(
            "recording over the rig loop (c/b, CPU): {:.3}\nbudget: b/a {:.3} (limit {}) {}\n",
            self.ratio_recording_over_rig,
            self.ratio_rig_over_bare,
            self.rig_over_bare_max,
            if self.rig_ok { "ok" } else { "OVER" }
        );
        if let Some(f) = &self.frontier {
            out += &f.table();
        }
        if let Some(why) = &self.frontier_missing {
            out += &format!("frontier: none ({why})\n");
        }
        out
    }
}
