//! `rig`: the command line. It only parses and dispatches to the library.

use clap::{Args, Parser, Subcommand};
use gyro_rig::base::error::{EXIT_DIVERGED, RigError};
use gyro_rig::base::interrupt;
use gyro_rig::cli::args::{OutputArgs, ScenarioArgs};
use gyro_rig::config::builtin;
use gyro_rig::config::scenario::{self, Scenario};
use gyro_rig::config::source::Source;
use gyro_rig::instruments::directional_gyro::compare;
use gyro_rig::instruments::directional_gyro::physics::plant::Plant;
use gyro_rig::instruments::directional_gyro::pipeline::{self, RunOptions};
use gyro_rig::output::history;
use gyro_rig::output::rerun::Live;
use gyro_rig::tools::sweep::{self, Param, SweepResult, SweepSpec};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "rig", version, about = "Directional-gyro test rig on a rolling deck (MuJoCo)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: the paper's case for --mode, or --scenario FILE|NAME; kept in the run history
    /// (OUT/NAME/<time>-<hash>/, OUT/NAME/latest) unless --out.
    Run {
        #[command(flatten)]
        which: ScenarioArgs,
        /// Run an instrument's reference case: directional-gyro → paper-integral (the default
        /// without arguments), gyrocompass → gyrocompass-settle-45N (--set applies to it).
        #[arg(long, value_name = "INSTRUMENT", conflicts_with_all = ["mode", "scenario"], value_parser = clap::builder::PossibleValuesParser::new(gyro_rig::cli::args::INSTRUMENTS))]
        instrument: Option<String>,
        #[command(flatten)]
        output: OutputArgs,
        /// Print the summary as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
        /// Override sim.record_hz (scalar logging and observation rate, Hz).
        #[arg(long, value_name = "HZ")]
        record_hz: Option<f64>,
        /// Stream to a rerun viewer, spawning one (`rerun` on PATH) if none is listening.
        #[arg(long, conflicts_with = "connect")]
        spawn: bool,
        /// Stream to a running rerun viewer, e.g. rerun+http://127.0.0.1:9876/proxy.
        #[arg(long, value_name = "URL")]
        connect: Option<String>,
    },
    /// List the runs kept in the run history, with their overrides and headline numbers.
    Runs {
        /// Only the runs of this scenario name.
        name: Option<String>,
        /// Root of the run history.
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
    },
    /// What differs between two runs: the scenario's keys and every number of the summary.
    Diff {
        /// A run: its directory, its summary file, NAME (the newest run of NAME), NAME~K (the K-th before it).
        run_a: String,
        /// The other run, named the same ways.
        run_b: String,
        /// Root of the run history (for NAME and NAME~K).
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
    },
    /// List the built-in scenarios (usable as --scenario NAME anywhere, also by an installed rig).
    Scenarios,
    /// Run a scenario with an outside controller: lock-step over TCP (docs/lockstep.md); kept in the run
    /// history as `rig run` does, unless --out.
    Serve {
        #[command(flatten)]
        which: ScenarioArgs,
        #[command(flatten)]
        client: gyro_rig::cli::serve::ServeArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// Print the summary as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
    },
    /// Pack a scenario as an FMI 2.0 co-simulation FMU (docs/fmu.md).
    Fmu {
        #[command(flatten)]
        which: ScenarioArgs,
        /// The FMU file to write (default: <scenario name>.fmu).
        #[arg(long, value_name = "NAME.fmu")]
        out: Option<PathBuf>,
    },
    /// Benchmark the rig against the bare MuJoCo step.
    Bench {
        /// Scenario to time (default: the built-in paper-positional-phase0).
        #[command(flatten)]
        which: ScenarioArgs,
        /// Print the report as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
        /// Repetitions (the median is reported).
        #[arg(long, default_value_t = gyro_rig::instruments::directional_gyro::bench::DEFAULT_REPS)]
        reps: usize,
        /// Simulated time per variant and repetition (s).
        #[arg(long, default_value_t = gyro_rig::instruments::directional_gyro::bench::DEFAULT_DURATION_S)]
        duration_s: f64,
        /// Skip the two-threads line.
        #[arg(long)]
        no_parallel: bool,
        /// Also measure wall time against simulated duration and timestep.
        #[arg(long)]
        scaling: bool,
        /// Also measure the accuracy/cost frontier: drift error at Δ = 0 and 90° against RK4 at
        /// 0.5 ms, for RK4 and implicit at several timesteps (about a minute).
        #[arg(long)]
        frontier: bool,
        /// Simulated time of the main job's speed-up runs (s); default: --duration-s. The main
        /// job itself is 10200 s.
        #[arg(long, value_name = "S")]
        speedup_duration_s: Option<f64>,
    },
    /// Closed form, simplified equations and multibody side by side (--run: a finished run's multibody numbers).
    Compare {
        #[command(flatten)]
        which: ScenarioArgs,
        /// Take the multibody column from a finished run instead of running again: its directory, its summary file,
        /// NAME or NAME~K of the run history (the scenario is the run's own).
        #[arg(long, value_name = "RUN", conflicts_with_all = ["mode", "scenario", "sets"])]
        run: Option<String>,
        /// Root of the run history (for --run NAME).
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
        /// One JSON object with keys closed_form, simplified, multibody.
        #[arg(long)]
        json: bool,
    },
    /// The paper's closed forms for a scenario, instantly, as JSON.
    Analytic {
        #[command(flatten)]
        which: ScenarioArgs,
    },
    /// Sweep one or two scenario keys: multibody, simplified and closed form at every point.
    Sweep(SweepArgs),
    /// Test programmes: named tests with limits, run over the cores, and a report.
    Programme(gyro_rig::programme::cli::ProgrammeArgs),
    /// Write a scenario's deck motion as a CSV (t_s,pitch_deg,roll_deg,heave_m), the format
    /// motion.file reads, from 0 to sim.duration_s.
    Motion {
        #[command(flatten)]
        which: ScenarioArgs,
        /// Samples per second, within (0, 10000].
        #[arg(long, default_value_t = 20.0, value_name = "HZ")]
        rate_hz: f64,
        /// Output file (default: standard output).
        #[arg(long, value_name = "F.csv", value_hint = clap::ValueHint::FilePath)]
        out: Option<PathBuf>,
    },
    /// Validate a scenario without running it, or (--model) an MJCF against the rig's contract.
    Check {
        /// The scenario: a file or a built-in name (or give --scenario / --mode).
        #[arg(value_name = "FILE|NAME", conflicts_with_all = ["scenario", "mode"], value_hint = clap::ValueHint::FilePath)]
        file: Option<String>,
        #[command(flatten)]
        which: ScenarioArgs,
        /// An MJCF file to check against the contract (docs/model.md): every missing or wrong element is named.
        #[arg(long, value_name = "FILE.xml", value_hint = clap::ValueHint::FilePath)]
        model: Option<PathBuf>,
        /// Print the resolved scenario (every key, after overrides and defaults) as TOML on stdout, a file that
        /// reads back as the same scenario; the "ok" line goes to stderr then.
        #[arg(long)]
        print: bool,
    },
    /// Print a shell completion script, e.g. `rig completions bash > ~/.local/share/bash-completion/completions/rig`.
    Completions {
        /// The shell to complete for.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff), e.g. `rig man > rig.1 && man ./rig.1`.
    Man {
        /// Write rig.1 and one page per subcommand (rig-run.1, …) into this directory instead.
        #[arg(long, value_name = "DIR", value_hint = clap::ValueHint::DirPath)]
        out_dir: Option<PathBuf>,
    },
}

/// `rig completions SHELL` and `rig man`: generated from the definitions above.
fn shell_integration(command: Command) -> Result<i32, RigError> {
    use clap::CommandFactory;
    use std::io::Write;
    let io = |what: &str, e: std::io::Error| RigError::other(format!("{what}: {e}"));
    let mut text = Vec::new();
    match command {
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "rig", &mut text)
        }
        Command::Man { out_dir: None } => text = whole_manual().map_err(|e| io("man", e))?,
        Command::Man { out_dir: Some(dir) } => {
            std::fs::create_dir_all(&dir).map_err(|e| io(&dir.display().to_string(), e))?;
            clap_mangen::generate_to(Cli::command(), &dir)
                .map_err(|e| io(&dir.display().to_string(), e))?;
        }
        _ => unreachable!("only completions and man"),
    }
    // A reader that stops early (`rig man | head`) is not an error.
    match std::io::stdout().write_all(&text) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(io("stdout", e)),
        _ => Ok(0),
    }
}

/// `rig(1)` as one page that stands alone: the command's own sections, then one section per
/// subcommand (and `rig sweep merge`) with its synopsis, description and options, so that
/// `rig man > rig.1` is the whole manual (`rig man --out-dir` writes a page per subcommand).
fn whole_manual() -> Result<Vec<u8>, std::io::Error> {
    use clap::CommandFactory;
    let mut cmd = Cli::command().disable_help_subcommand(true);
    cmd.build();
    let man = clap_mangen::Man::new(cmd.clone());
    let mut text = Vec::new();
    man.render_title(&mut text)?;
    man.render_name_section(&mut text)?;
    man.render_synopsis_section(&mut text)?;
    man.render_description_section(&mut text)?;
    man.render_options_section(&mut text)?;
    fn part(sub: &clap::Command, text: &mut Vec<u8>) -> Result<(), std::io::Error> {
        let name = sub.get_bin_name().unwrap_or(sub.get_name()).to_string();
        let m = clap_mangen::Man::new(sub.clone());
        let mut body = Vec::new();
        m.render_synopsis_section(&mut body)?;
        m.render_description_section(&mut body)?;
        m.render_options_section(&mut body)?;
        // The subcommand's sections become subsections of its own section.
        let body = String::from_utf8_lossy(&body).replace(".SH ", ".SS ");
        text.extend(format!(".SH \"{}\"\n", name.to_uppercase()).into_bytes());
        text.extend(body.into_bytes());
        for inner in sub.get_subcommands().filter(|c| !c.is_hide_set()) {
            part(inner, text)?;
        }
        Ok(())
    }
    for sub in cmd.get_subcommands().filter(|c| !c.is_hide_set()) {
        part(sub, &mut text)?;
    }
    man.render_version_section(&mut text)?;
    Ok(text)
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The base scenario (every point is it with the point's values as overrides).
    #[command(flatten)]
    which: ScenarioArgs,
    /// A key to sweep, as in --set (once or twice; each followed by its --values).
    #[arg(long = "param", value_name = "KEY")]
    params: Vec<String>,
    /// start:stop:step or a comma list, for the --param before it.
    #[arg(long = "values", value_name = "VALUES", allow_hyphen_values = true)]
    values: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only every N-th point, starting at the I-th (1-based): I/N.
    #[arg(long)]
    shard: Option<String>,
    /// Output directory for sweep.csv, sweep.json and the plots.
    #[arg(long, default_value = "out/sweep", value_hint = clap::ValueHint::DirPath)]
    out: PathBuf,
    /// Also write a rerun recording for every point (in OUT/points/).
    #[arg(long)]
    record: bool,
    /// Print the result as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Keep the finished points of OUT/sweep.json (the same sweep, its values the same or extended) and run only
    /// the others.
    #[arg(long)]
    resume: bool,
    /// Replace a different sweep's results in --out.
    #[arg(long)]
    force: bool,
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Join shard outputs (directories with sweep.json) into one result with the plots.
    Merge {
        /// Shard directories, each holding a sweep.json of the same sweep.
        #[arg(required = true, value_hint = clap::ValueHint::DirPath)]
        dirs: Vec<PathBuf>,
        /// Output directory for the merged sweep.csv, sweep.json and plots.
        #[arg(long, default_value = "out/sweep", value_hint = clap::ValueHint::DirPath)]
        out: PathBuf,
        /// Write the merged result even when points are missing (it is marked partial).
        #[arg(long)]
        allow_partial: bool,
    },
}

/// Checks before any computation that an output directory can be created and written
/// (bad input, exit 2, naming the flag and the path).
fn check_out_dir(flag: &str, dir: &std::path::Path) -> Result<(), RigError> {
    gyro_rig::output::files::prepare_dir(dir).map_err(|e| match e {
        RigError::Input(m) => RigError::input(format!("{flag}: {m}")),
        other => other,
    })
}

/// Exit code and stderr lines of a sweep that ran: 130/143 when interrupted, 3 when points
/// diverged, 1 when points failed, else 0.
fn sweep_exit(r: &SweepResult, out: &std::path::Path) -> i32 {
    let listed = |f: &dyn Fn(&sweep::Row) -> bool| -> Vec<usize> {
        r.rows.iter().filter(|x| f(x)).map(|x| x.index).collect()
    };
    let diverged = listed(&|x| x.status.starts_with("diverged"));
    let failed = listed(&|x| x.status.starts_with("error"));
    if let Some(sig) = interrupt::requested() {
        let done = r.rows.iter().filter(|x| sweep::is_done(x)).count();
        eprintln!(
            "rig: sweep interrupted by {}: {done} points done, kept in {} with their status; run the same command with --resume to finish",
            interrupt::signal_name(sig),
            out.join("sweep.csv").display()
        );
        return interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT);
    }
    if !failed.is_empty() {
        eprintln!(
            "rig: sweep: {} of {} points failed (status error): {}",
            failed.len(),
            r.rows.len(),
            sweep::ranges(&failed)
        );
        return 1;
    }
    if !diverged.is_empty() {
        eprintln!(
            "rig: sweep: {} of {} points diverged (their numbers are partial): {}",
            diverged.len(),
            r.rows.len(),
            sweep::ranges(&diverged)
        );
        return EXIT_DIVERGED;
    }
    0
}

fn print_sweep(r: &SweepResult, json: bool) {
    if json {
        println!("{}", serde_json::to_string(r).expect("sweep serialises"));
        return;
    }
    let keys: Vec<&str> = r.params.iter().map(|p| p.key.as_str()).collect();
    let done = r.rows.iter().filter(|x| sweep::is_done(x)).count();
    println!(
        "sweep of {} over {} ({done} of {} points done)",
        r.scenario,
        keys.join(" × "),
        r.total_points
    );
    if r.partial {
        println!(
            "PARTIAL: points not done: {}",
            sweep::ranges(&sweep::missing_points(&r.rows, r.total_points))
        );
    }
    let part = gyro_rig::instrument::parts::of(r.instrument);
    if !part.sweep_columns.is_empty() {
        print_part_rows(r, part);
        return;
    }
    println!("drift (deg/h); {}: not applicable", gyro_rig::output::table::NA);
    println!(
        "{:>6} {:>24} {:>12} {:>12} {:>12}  status",
        "index", "values", "multibody", "simplified", "closed form"
    );
    let f = |v: Option<f64>| gyro_rig::output::table::num(v);
    for row in &r.rows {
        println!(
            "{:>6} {:>24} {:>12} {:>12} {:>12}  {}",
            row.index,
            row.values.join(", "),
            f(row.drift_multibody_deg_per_h),
            f(row.drift_simplified_deg_per_h),
            f(row.drift_closed_form_deg_per_h),
            row_status(row)
        );
    }
}

/// The rows of a sweep of an instrument with its own columns: its headline number (multibody,
/// simplified, closed form) and, when it has them, the swing's period beside its closed form.
fn print_part_rows(r: &SweepResult, part: &gyro_rig::instrument::part::Part) {
    let (measured, closed, label, unit) = part.headline;
    let simplified = format!("simplified.{measured}");
    println!(
        "{label} ({unit}), period (s); all columns in sweep.csv; {}: not applicable",
        gyro_rig::output::table::NA
    );
    println!(
        "{:>6} {:>24} {:>12} {:>12} {:>12} {:>10} {:>10}  status",
        "index", "values", "multibody", "simplified", "closed form", "period", "period cf"
    );
    let f = |v: Option<f64>| gyro_rig::output::table::num(v);
    for row in &r.rows {
        let get = |name: &str| row.columns.get(name).copied();
        println!(
            "{:>6} {:>24} {:>12} {:>12} {:>12} {:>10} {:>10}  {}",
            row.index,
            row.values.join(", "),
            f(get(measured)),
            f(get(&simplified)),
            f(get(closed)),
            f(get("period_s")),
            f(get("analytic.period_s")),
            row_status(row)
        );
    }
}

/// A row's status, with the count of its warnings (the warnings are in sweep.csv).
fn row_status(row: &sweep::Row) -> String {
    match row.warnings.len() {
        0 => row.status.clone(),
        n => format!("{} ({n} warning{}: sweep.csv)", row.status, if n == 1 { "" } else { "s" }),
    }
}

fn sweep_cmd(a: SweepArgs) -> Result<i32, RigError> {
    if let Some(SweepCommand::Merge { dirs, out, allow_partial }) = a.command {
        let parts = dirs
            .iter()
            .map(|d| Ok((d.display().to_string(), SweepResult::read(d)?)))
            .collect::<Result<Vec<_>, RigError>>()?;
        let merged = sweep::merge_named(parts, allow_partial)?;
        check_out_dir("sweep merge --out", &out)?;
        merged.write(&out, &merged.spec())?;
        print_sweep(&merged, a.json);
        return Ok(0);
    }
    let src = Source::choose(a.which.mode.as_deref(), a.which.scenario.as_deref(), None)?;
    if a.params.len() != a.values.len() {
        return Err(RigError::input(format!(
            "sweep: {} --param but {} --values: give one --values VALUES after each --param KEY",
            a.params.len(),
            a.values.len()
        )));
    }
    let params = a
        .params
        .iter()
        .zip(&a.values)
        .map(|(k, v)| Ok(Param { key: k.clone(), values: sweep::parse_values(k, v)? }))
        .collect::<Result<Vec<_>, RigError>>()?;
    // Paths resolved once, by the one rule: the sweep's record (sweep.json) reads back anywhere.
    let base_sets = src
        .all_sets(&a.which.sets)
        .iter()
        .map(|s| gyro_rig::config::source::resolved_set(s))
        .collect();
    let spec = SweepSpec { base_toml: src.resolved_text()?, origin: src.origin, base_sets, params };
    supported(&spec.check()?, "sweep", &spec.origin)?;
    let shard = a.shard.as_deref().map(sweep::parse_shard).transpose()?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if jobs == 0 {
        return Err(RigError::input("--jobs 0: need at least one worker thread"));
    }
    let done = if a.resume {
        resumable(&a.out, &spec)?
    } else {
        not_a_different_sweep(&a.out, &spec, a.force)?
    };
    check_out_dir("--out", &a.out)?;
    interrupt::install()?;
    let points_dir = a.out.join("points");
    let settings = sweep::Settings {
        jobs,
        shard,
        record_dir: a.record.then_some(points_dir.as_path()),
        progress: !a.json,
        done,
        checkpoint: Some(&a.out),
        monitor: None,
    };
    let result = sweep::run_with(&spec, &settings);
    result.write(&a.out, &spec)?;
    print_sweep(&result, a.json);
    Ok(sweep_exit(&result, &a.out))
}

/// No sweep silently replaces a different sweep's results: refuses (exit 2) when OUT/sweep.json
/// holds another sweep, unless `force`. Returns no rows: every point runs.
fn not_a_different_sweep(
    out: &std::path::Path,
    spec: &SweepSpec,
    force: bool,
) -> Result<Vec<sweep::Row>, RigError> {
    if force || !out.join("sweep.json").exists() {
        return Ok(Vec::new());
    }
    let Ok(old) = SweepResult::read(out) else {
        return Ok(Vec::new());
    };
    match sweep::difference(&old, &spec.result(old.scenario.clone(), Vec::new(), true)) {
        Some(why) => Err(RigError::input(format!(
            "--out {} holds a different sweep ({why}): not replaced. Use another --out, or --force to replace it",
            out.display()
        ))),
        None => Ok(Vec::new()),
    }
}

/// The finished rows of OUT/sweep.json for `--resume`; refuses a different sweep (naming what
/// differs). No file yet: nothing to resume, every point runs.
fn resumable(out: &std::path::Path, spec: &SweepSpec) -> Result<Vec<sweep::Row>, RigError> {
    if !out.join("sweep.json").exists() {
        return Ok(Vec::new());
    }
    let old = SweepResult::read(out)?;
    let file = out.join("sweep.json");
    let (kept, dropped) = sweep::carry_over(&old, spec).map_err(|why| {
        RigError::input(format!("--resume: {} holds a different sweep: {why}", file.display()))
    })?;
    if dropped > 0 {
        eprintln!(
            "rig: --resume: {dropped} finished point(s) of {} are not in the new grid and are left out",
            file.display()
        );
    }
    Ok(kept)
}

/// The scenario a command was given and its origin (file name or built-in name) for
/// messages; `default_mode` when neither `--mode` nor `--scenario` is given.
fn load(which: &ScenarioArgs, default_mode: Option<&str>) -> Result<(Scenario, String), RigError> {
    which.load(default_mode)
}

/// Bad input (exit 2) when the scenario's instrument does not support the command, naming
/// why and what is allowed (gyro_rig::instrument::part::Part::require).
fn supported(s: &Scenario, command: &str, origin: &str) -> Result<(), RigError> {
    gyro_rig::instrument::parts::require(s.instrument, command, origin).map_err(RigError::input)
}

/// The exit code of a command whose numbers come from one run (docs/cli.md#exit-codes): 3 when
/// it diverged, 130/143 when interrupted, else 0; says so on stderr as `rig: {what}… ; {tail}`.
/// Never 0 on partial numbers.
fn ending_exit(
    what: &str,
    tail: &str,
    sum: &gyro_rig::instruments::directional_gyro::summary::Summary,
) -> i32 {
    if sum.diverged {
        eprintln!(
            "rig: {what}simulation diverged at t = {:.3} s: {}; {tail}",
            sum.diverged_at_s.unwrap_or(sum.sim_time_s),
            sum.divergence_reason.as_deref().unwrap_or("unknown reason")
        );
        EXIT_DIVERGED
    } else if sum.interrupted {
        let sig = interrupt::requested().unwrap_or(0);
        eprintln!(
            "rig: {what}interrupted by {} at t = {:.3} s; {tail}",
            interrupt::signal_name(sig),
            sum.sim_time_s
        );
        interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT)
    } else if let Some(why) = &sum.stopped_by_controller {
        eprintln!("rig: {what}stopped {why}; {tail}");
        gyro_rig::base::error::EXIT_CONTROLLER
    } else {
        0
    }
}

/// [`ending_exit`] for a command named `what` whose outputs are not files (e.g. `rig compare`).
fn partial_exit(
    what: &str,
    sum: &gyro_rig::instruments::directional_gyro::summary::Summary,
) -> i32 {
    ending_exit(&format!("{what}: "), "the numbers are partial", sum)
}

/// Prints a run's summary; the exit code says how it ended (docs/cli.md#exit-codes).
fn finish_run(
    sum: &gyro_rig::instruments::directional_gyro::summary::Summary,
    json: bool,
    plots: bool,
    out: &std::path::Path,
    name: &str,
) -> i32 {
    if json {
        println!("{}", serde_json::to_string(sum).expect("summary serialises"));
    } else {
        print!("{}", sum.table());
        // Everything else the run wrote, so that nothing appears that the user was not told of.
        let written: Vec<String> = history::run_files(name)
            .iter()
            .filter(|f| !f.ends_with(".rrd") && (plots || f.ends_with(".json")))
            .map(|f| out.join(f))
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !written.is_empty() {
            println!("files {}", written.join(", "));
        }
    }
    let kept = out.join(format!("{name}.json")).display().to_string();
    ending_exit("", &format!("partial results kept in {kept}"), sum)
}
/// `rig check --model FILE.xml`: loads the MJCF and lists every breach of the contract.
fn check_model(path: &std::path::Path) -> Result<i32, RigError> {
    model_contract(path)?;
    println!("{}: ok (meets the rig's model contract)", path.display());
    Ok(0)
}

/// Loads an MJCF and checks the rig's contract: bad input naming every missing or wrong element.
fn model_contract(path: &std::path::Path) -> Result<(), RigError> {
    let origin = path.display().to_string();
    let m = gyro_rig::instruments::directional_gyro::physics::plant::load_model(Some(&origin))
        .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
    let problems = Plant::contract_problems(&m);
    if problems.is_empty() {
        return Ok(());
    }
    Err(RigError::input(format!(
        "model {origin} does not meet the rig's contract (docs/model.md):\n  - {}",
        problems.join("\n  - ")
    )))
}

/// `rig run`: into a new directory of the run history (and `latest` pointed at it), or
/// exactly into `--out DIR`, where what an earlier run of the same name left and this one did
/// not rewrite is removed afterwards.
fn run_cmd(
    which: ScenarioArgs,
    output: OutputArgs,
    json: bool,
    record_hz: Option<f64>,
    (spawn, connect): (bool, Option<String>),
) -> Result<i32, RigError> {
    // --record-hz replaces sim.record_hz and is validated with the scenario; a message
    // names the flag, not a --set the user never typed.
    let with_record_hz =
        |(mut s, origin): (Scenario, String)| -> Result<(Scenario, String), RigError> {
            if let Some(hz) = record_hz {
                s.sim.record_hz = hz;
                s.validate().map_err(|e| RigError::input(format!("--record-hz {hz}: {e}")))?;
            }
            Ok((s, origin))
        };
    let live = match (spawn, connect) {
        (true, _) => Some(Live::Spawn { executable: None, port: None }),
        (false, Some(url)) => Some(Live::Connect(url)),
        _ => None,
    };
    let (s, origin) = load(&which, Some("integral")).and_then(with_record_hz)?;
    let target = output.target(&s);
    let plots = !output.no_plots;
    interrupt::install()?;
    let invocation = pipeline::Invocation {
        origin: Some(origin.clone()),
        overrides: which
            .sets
            .iter()
            .cloned()
            .chain(record_hz.map(|hz| format!("--record-hz {hz}")))
            .collect(),
        overwrite: output.force,
    };
    let opts = RunOptions {
        out_dir: Some(target.dir.clone()),
        record: !output.no_record,
        live,
        progress: !json,
        plots,
        invocation,
        ..RunOptions::default()
    };
    let run = pipeline::run(&s, &opts).map_err(|e| scenario::with_origin(&origin, e))?;
    conclude(&target, &s.name, &run.summary, json, plots)
}

/// After a run of `name` into `target`: the history's `latest` (or the stale files of `--out`),
/// the summary printed, the run's directory named; the exit code as the run ended.
fn conclude(
    target: &gyro_rig::cli::args::RunTarget,
    name: &str,
    sum: &gyro_rig::instruments::directional_gyro::summary::Summary,
    json: bool,
    plots: bool,
) -> Result<i32, RigError> {
    if let Some(note) = target.finish(name, sum.recording.is_some(), plots)? {
        eprintln!("rig: {note}");
    }
    let code = finish_run(sum, json, plots, &target.dir, name);
    if target.in_history && !json {
        println!(
            "run {} (latest: {})",
            target.dir.display(),
            target.dir.with_file_name(history::LATEST).display()
        );
    }
    Ok(code)
}

/// `rig runs [NAME]`.
fn runs_cmd(name: Option<&str>, runs_dir: &std::path::Path) -> Result<i32, RigError> {
    print!("{}", gyro_rig::tools::runs::list(runs_dir, name)?);
    Ok(0)
}

/// `rig diff RUN_A RUN_B`.
fn diff_cmd(a: &str, b: &str, runs_dir: &std::path::Path) -> Result<i32, RigError> {
    let (pa, pb) = (history::resolve(a, runs_dir)?, history::resolve(b, runs_dir)?);
    let (va, vb) = (history::read_summary(&pa)?, history::read_summary(&pb)?);
    print!(
        "{}",
        gyro_rig::tools::runs::diff(&pa.display().to_string(), &va, &pb.display().to_string(), &vb)
    );
    Ok(0)
}

/// `rig scenarios`: the built-in scenarios with their descriptions.
fn scenarios_cmd() -> Result<i32, RigError> {
    for name in builtin::names() {
        let s = Source::named(name)?.load(&[])?;
        println!("{name}\n    {}", s.description);
    }
    println!(
        "(rig run --scenario NAME, or any command's --scenario NAME; `rig check NAME --print > NAME.toml` to start a file from one)"
    );
    Ok(0)
}

/// `rig serve`: the run's numbers as `rig run` prints them, the exit code as it ended; a
/// signal before the client came ends it with 130/143 and nothing written.
fn serve_cmd(
    which: ScenarioArgs,
    client: gyro_rig::cli::serve::ServeArgs,
    output: OutputArgs,
    json: bool,
) -> Result<i32, RigError> {
    use gyro_rig::outside::serve::{self, Served};
    let (s, origin) = load(&which, Some("integral"))?;
    supported(&s, "serve", &origin)?;
    let options = client.options(&s)?;
    let target = output.target(&s);
    check_out_dir("--out", &target.dir)?;
    let listener = serve::bind(&client.listen)?;
    let at = listener.local_addr().map(|a| a.to_string()).unwrap_or(client.listen.clone());
    // Before the line a client (or a test) waits for: a signal after it is always handled.
    interrupt::install()?;
    eprintln!(
        "rig serve: listening on {at} ({}, protocol {}, start {})",
        s.name,
        gyro_rig::outside::wire::VERSION,
        options.start.as_str()
    );
    let plots = !output.no_plots;
    let opts = RunOptions {
        out_dir: Some(target.dir.clone()),
        record: !output.no_record,
        // No progress bar on a paced run: a write to a slow (or paused) terminal inside the
        // loop would hold up its control instants.
        progress: !json && !client.realtime,
        plots,
        invocation: pipeline::Invocation {
            origin: Some(origin.clone()),
            overrides: which.sets.clone(),
            overwrite: output.force,
        },
        ..RunOptions::default()
    };
    let run = match serve::serve(&s, listener, &options, &opts)
        .map_err(|e| scenario::with_origin(&origin, e))?
    {
        Served::Ran(run, _) => *run,
        Served::NotStarted(sig) => {
            if target.in_history {
                // The history's new directory (and its scenario's, if new), still empty.
                let _ = std::fs::remove_dir(&target.dir);
                let _ = target.dir.parent().map(std::fs::remove_dir);
            }
            eprintln!(
                "rig serve: {} before a client connected: no run started, nothing written",
                interrupt::signal_name(sig)
            );
            return Ok(128 + sig);
        }
    };
    if options.start == gyro_rig::outside::lockstep::Start::Free {
        let took_over =
            run.summary.controller.as_ref().and_then(|c| c["first_answer_t_s"].as_f64());
        match took_over {
            Some(t) if t > s.sim.settle_s => eprintln!(
                "rig serve: free-running start; the client took over at t = {t:.3} s, after sim.settle_s = {} s: the estimates include the time before (set sim.settle_s beyond {t:.3} s)",
                s.sim.settle_s
            ),
            Some(t) => {
                eprintln!("rig serve: free-running start; the client took over at t = {t:.3} s")
            }
            None => eprintln!("rig serve: free-running start; no client took over"),
        }
    }
    let code = conclude(&target, &s.name, &run.summary, json, plots)?;
    if code == 0 && serve::never_taken_over(&run.summary) {
        eprintln!(
            "rig serve: the run ended without the client's control; its results kept in {}",
            target.dir.display()
        );
        return Ok(serve::exit_code(&run.summary));
    }
    Ok(code)
}

/// `rig fmu`.
fn fmu_cmd(which: &ScenarioArgs, out: Option<PathBuf>) -> Result<i32, RigError> {
    use gyro_rig::outside::pack;
    let (s, origin) = load(which, Some("integral"))?;
    supported(&s, "fmu", &origin)?;
    // The scenario must set up (model, timestep bound) before it is packed.
    Plant::new(&s.resolve().plant).map_err(|e| scenario::with_origin(&origin, e))?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.fmu", s.name)));
    let (library, mujoco) = (pack::find_library()?, pack::find_mujoco()?);
    pack::pack(&s, &out, &library, &mujoco)?;
    println!("{}: FMI 2.0 co-simulation FMU of {} ({origin})", out.display(), s.name);
    Ok(0)
}

/// `rig bench`.
fn bench_cmd(
    which: &ScenarioArgs,
    json: bool,
    opts: gyro_rig::instruments::directional_gyro::bench::BenchOptions,
) -> Result<i32, RigError> {
    let (s, origin) = load(which, Some("positional"))?;
    supported(&s, "bench", &origin)?;
    let r = gyro_rig::instruments::directional_gyro::bench::run(&s, &opts)
        .map_err(|e| scenario::with_origin(&origin, e))?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("bench report serialises"));
    } else {
        print!("{}", r.table());
    }
    Ok(0)
}

/// `rig compare`: all three models, or with `--run` the closed form and the simplified
/// equations of a finished run's scenario beside its multibody numbers.
fn compare_cmd(
    which: &ScenarioArgs,
    run: Option<&str>,
    runs_dir: &std::path::Path,
    json: bool,
) -> Result<i32, RigError> {
    let (s, origin, finished) = match run {
        Some(r) => {
            let path = history::resolve(r, runs_dir)?;
            let v = history::read_summary(&path)?;
            let origin = path.display().to_string();
            let s = gyro_rig::config::source::from_summary(&v, &origin)?;
            (s, origin, Some(v))
        }
        None => {
            let (s, origin) = load(which, None)?;
            (s, origin, None)
        }
    };
    if s.instrument == gyro_rig::instruments::gyrocompass::config::Instrument::Gyrocompass {
        return compass_compare_cmd(&s, &origin, finished.as_ref(), json);
    }
    supported(&s, "compare", &origin)?;
    let c = match finished {
        Some(v) => {
            let mut c =
                compare::compare_finished(&s, &v).map_err(|e| scenario::with_origin(&origin, e))?;
            c.multibody_from = Some(origin);
            c
        }
        None => {
            interrupt::install()?;
            compare::compare(&s).map_err(|e| scenario::with_origin(&origin, e))?
        }
    };
    if json {
        println!("{}", serde_json::to_string(&c).expect("comparison serialises"));
    } else {
        print!("{}", c.table());
    }
    Ok(compare_exit(c.multibody_summary.as_ref(), c.diverged, c.interrupted))
}

/// `rig compare` of a gyro-compass scenario (gyro_rig::instruments::gyrocompass::compare): the run here,
/// or the finished run's summary `finished` (`--run`).
fn compass_compare_cmd(
    s: &Scenario,
    origin: &str,
    finished: Option<&serde_json::Value>,
    json: bool,
) -> Result<i32, RigError> {
    use gyro_rig::instruments::gyrocompass::compare as compass_compare;
    let c = match finished {
        Some(v) => {
            let mut c = compass_compare::compare_finished(s, v)
                .map_err(|e| scenario::with_origin(origin, e))?;
            c.multibody_from = Some(origin.to_string());
            c
        }
        None => {
            interrupt::install()?;
            compass_compare::compare_with(s, &RunOptions::default())
                .map_err(|e| scenario::with_origin(origin, e))?
        }
    };
    if json {
        println!("{}", serde_json::to_string(&c).expect("comparison serialises"));
    } else {
        print!("{}", c.table());
    }
    Ok(compare_exit(c.multibody_summary.as_ref(), c.diverged, c.interrupted))
}

/// `rig compare`'s exit code: as the run ended when it ran here, else as the finished run did.
fn compare_exit(
    sum: Option<&gyro_rig::instruments::directional_gyro::summary::Summary>,
    diverged: bool,
    interrupted: bool,
) -> i32 {
    match sum {
        Some(sum) => partial_exit("compare", sum),
        None if diverged => {
            eprintln!("rig: compare: the run diverged; its numbers are partial");
            EXIT_DIVERGED
        }
        None if interrupted => {
            eprintln!("rig: compare: the run was interrupted; its numbers are partial");
            interrupt::EXIT_SIGINT
        }
        None => 0,
    }
}

/// `rig analytic`: the closed forms of the scenario's instrument.
fn analytic_cmd(which: &ScenarioArgs) -> Result<i32, RigError> {
    let (s, origin) = load(which, None)?;
    supported(&s, "analytic", &origin)?;
    let report = match s.instrument {
        gyro_rig::instruments::gyrocompass::config::Instrument::Gyrocompass => {
            gyro_rig::instruments::gyrocompass::part::analytic_report(&s)
                .map_err(|e| scenario::with_origin(&origin, e))?
        }
        _ => compare::analytic_report(&s),
    };
    println!("{}", serde_json::to_string_pretty(&report).expect("json"));
    Ok(0)
}

/// `rig motion`.
fn motion_cmd(which: &ScenarioArgs, rate_hz: f64, out: Option<PathBuf>) -> Result<i32, RigError> {
    let (s, _) = load(which, None)?;
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e4) {
        return Err(RigError::input(format!("--rate-hz {rate_hz}: must be within (0, 10000]")));
    }
    let note =
        format!("deck motion of scenario {}, written by `rig motion` at {rate_hz} Hz", s.name);
    let text =
        gyro_rig::motion::DeckMotion::of(&s.resolve()).csv(s.sim.duration_s, rate_hz, Some(&note));
    match out {
        Some(p) => gyro_rig::output::files::write_atomic(&p, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(0)
}

/// `rig check FILE|NAME [--model M.xml] [--print]`: validates the scenario and everything that
/// depends on the model (MJCF, timestep bound). With `--print` the resolved scenario is the
/// whole of stdout (a file that reads back) and the "ok" line goes to stderr.
fn check_cmd(
    file: Option<String>,
    mut which: ScenarioArgs,
    model: Option<PathBuf>,
    print: bool,
) -> Result<i32, RigError> {
    // The model's contract first, so that every breach is named, not just the first.
    model.as_deref().map(model_contract).transpose()?;
    which.sets.extend(model.map(|m| format!("sim.model_path={:?}", m.display().to_string())));
    if file.is_some() {
        which.scenario = file;
    }
    let (s, origin) = load(&which, None)?;
    let ok = if s.instrument == gyro_rig::instruments::gyrocompass::config::Instrument::Gyrocompass
    {
        // The compass's own model and timestep bound (its contract is its own: docs/gyrocompass.md).
        let plant = gyro_rig::instruments::gyrocompass::plant::CompassPlant::new(
            &s.resolve().plant,
            &s.compass,
        )
        .map_err(|e| scenario::with_origin(&origin, e))?;
        format!(
            "{origin}: ok ({}, instrument gyrocompass, ω_n·dt = {:.3})",
            s.name,
            plant.params.nutation_rad_s * plant.timestep_s
        )
    } else {
        let plant =
            Plant::new(&s.resolve().plant).map_err(|e| scenario::with_origin(&origin, e))?;
        format!(
            "{origin}: ok ({}, mode {}, ω_n·dt = {:.3})",
            s.name,
            s.correction.mode.as_str(),
            plant.gyro.nutation_rad_s * plant.timestep_s
        )
    };
    if print {
        let (text, hash) = gyro_rig::config::resolve::scenario_hash(&s);
        eprintln!("{ok}");
        println!("# resolved scenario {} from {origin} (scenario hash {hash})\n{text}", s.name);
    } else {
        println!("{ok}");
    }
    Ok(0)
}

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`rig sweep … | head`): end quietly as
    // other command-line tools do (SIGPIPE), not with a panic.
    // SAFETY: restoring a signal's default disposition before any thread is started.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { which, instrument, output, json, record_hz, spawn, connect } => run_cmd(
            which.for_instrument(instrument.as_deref()),
            output,
            json,
            record_hz,
            (spawn, connect),
        ),
        Command::Serve { which, client, output, json } => serve_cmd(which, client, output, json),
        Command::Fmu { which, out } => fmu_cmd(&which, out),
        Command::Runs { name, runs_dir } => runs_cmd(name.as_deref(), &runs_dir),
        Command::Diff { run_a, run_b, runs_dir } => diff_cmd(&run_a, &run_b, &runs_dir),
        Command::Scenarios => scenarios_cmd(),
        Command::Bench {
            which,
            json,
            reps,
            duration_s,
            no_parallel,
            scaling,
            frontier,
            speedup_duration_s,
        } => {
            let opts = gyro_rig::instruments::directional_gyro::bench::BenchOptions {
                reps,
                duration_s,
                parallel: !no_parallel,
                scaling,
                frontier,
                speedup_duration_s,
            };
            bench_cmd(&which, json, opts)
        }
        Command::Compare { which, run, runs_dir, json } => {
            compare_cmd(&which, run.as_deref(), &runs_dir, json)
        }
        Command::Analytic { which } => analytic_cmd(&which),
        Command::Sweep(a) => sweep_cmd(a),
        Command::Programme(a) => gyro_rig::programme::cli::main(a),
        Command::Motion { which, rate_hz, out } => motion_cmd(&which, rate_hz, out),
        c @ (Command::Completions { .. } | Command::Man { .. }) => shell_integration(c),
        Command::Check { file: None, which, model: Some(model), .. }
            if which.scenario.is_none() && which.mode.is_none() =>
        {
            check_model(&model)
        }
        Command::Check { file, which, model, print } => check_cmd(file, which, model, print),
    };
    match result {
        Ok(code) => ExitCode::from(code as u8),
        Err(e) => {
            eprintln!("rig: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
