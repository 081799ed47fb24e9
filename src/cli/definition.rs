//! The command line's definitions (clap): the commands, their flags and help texts; their
//! dispatch is [`crate::cli::app`].

use crate::cli::args::{OutputArgs, ScenarioArgs};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "rig",
    version,
    about = "Test rig for gyroscopic instruments on a moving deck (MuJoCo)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

// The help texts' `<time>`, `<hash>` and `<scenario name>` are not HTML: rustdoc, not clap,
// would read them as tags.
#[allow(rustdoc::invalid_html_tags)]
#[derive(Subcommand)]
pub enum Command {
    /// Run a scenario of any instrument: --scenario FILE|NAME, --instrument NAME (its reference case), or
    /// the directional gyro's paper case for --mode; kept in the run history (OUT/NAME/<time>-<hash>/,
    /// OUT/NAME/latest) unless --out.
    Run {
        #[command(flatten)]
        which: ScenarioArgs,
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
    /// Write a finished run's samples (every series, one column each, with units) as CSV or Parquet,
    /// its summary beside them, for any instrument (docs/export.md).
    Export {
        /// The run: its directory, its summary file, NAME (the newest run of NAME), NAME~K (the K-th before it).
        run: String,
        /// csv: names, a row of units, the values, the summary JSON beside; parquet: units in the
        /// fields' metadata, the summary in the file's.
        #[arg(long, value_enum)]
        format: ExportFormat,
        /// The file to write; by default NAME.csv or NAME.parquet in the run's directory.
        #[arg(long, value_name = "PATH", value_hint = clap::ValueHint::FilePath)]
        out: Option<PathBuf>,
        /// Root of the run history (for NAME and NAME~K).
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
    },
    /// List the built-in scenarios (usable as --scenario NAME anywhere, also by an installed rig).
    Scenarios,
    /// Run a scenario with an outside controller: lock-step over TCP (docs/lockstep.md); kept in the run
    /// history as `rig run` does, unless --out. An instrument without a controller interface refuses, saying why.
    Serve {
        #[command(flatten)]
        which: ScenarioArgs,
        #[command(flatten)]
        client: crate::cli::serve::ServeArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// Print the summary as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
    },
    /// Pack a scenario as an FMI 2.0 co-simulation FMU (docs/fmu.md); an instrument without a controller
    /// interface refuses, saying why.
    Fmu {
        #[command(flatten)]
        which: ScenarioArgs,
        /// The FMU file to write (default: <scenario name>.fmu).
        #[arg(long, value_name = "NAME.fmu")]
        out: Option<PathBuf>,
    },
    /// Benchmark an instrument's rig loop against the bare MuJoCo step of its model; an instrument without a
    /// bench refuses, saying why.
    Bench {
        /// Scenario to time (default: the built-in paper-positional-phase0).
        #[command(flatten)]
        which: ScenarioArgs,
        /// Print the report as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
        /// Repetitions (the median is reported).
        #[arg(long, default_value_t = crate::instrument::bench::DEFAULT_REPS)]
        reps: usize,
        /// Simulated time per variant and repetition (s).
        #[arg(long, default_value_t = crate::instrument::bench::DEFAULT_DURATION_S)]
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
    /// The scenario instrument's closed form, simplified equations and multibody side by side (--run: a
    /// finished run's multibody numbers).
    Compare {
        #[command(flatten)]
        which: ScenarioArgs,
        /// Take the multibody column from a finished run instead of running again: its directory, its summary file,
        /// NAME or NAME~K of the run history (the scenario is the run's own).
        #[arg(long, value_name = "RUN", conflicts_with_all = ["mode", "scenario", "instrument", "sets"])]
        run: Option<String>,
        /// Root of the run history (for --run NAME).
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
        /// One JSON object with keys closed_form, simplified, multibody (each the instrument's quantities by its
        /// summary's names).
        #[arg(long)]
        json: bool,
    },
    /// The closed forms of the scenario's instrument, instantly, as one JSON object on stdout.
    Analytic {
        #[command(flatten)]
        which: ScenarioArgs,
        /// One JSON object on stdout (what `rig analytic` always prints; accepted as every
        /// command that prints a result accepts it).
        #[arg(long)]
        json: bool,
    },
    /// Sweep one or two scenario keys of any instrument: its multibody, simplified and closed-form numbers at
    /// every point (columns X, simplified.X, analytic.X).
    Sweep(SweepArgs),
    /// Test programmes: named tests with limits, run over the cores, and a report.
    Programme(crate::programme::cli::ProgrammeArgs),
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
    /// Validate a scenario without running it, or (--model) an MJCF against its instrument's
    /// contract.
    Check {
        /// The scenario: a file or a built-in name (or give --scenario / --mode / --instrument).
        #[arg(value_name = "FILE|NAME", conflicts_with_all = ["scenario", "mode", "instrument"], value_hint = clap::ValueHint::FilePath)]
        file: Option<String>,
        #[command(flatten)]
        which: ScenarioArgs,
        /// An MJCF file to check against the contract of the scenario's instrument (alone: of any
        /// instrument's; docs/model.md, docs/instruments.md): every missing or wrong element is named.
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

#[allow(rustdoc::invalid_html_tags)] // `<time>-<hash>` in help texts, not HTML
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The base scenario (every point is it with the point's values as overrides).
    #[command(flatten)]
    pub which: ScenarioArgs,
    /// A key to sweep, as in --set (once or twice; each followed by its --values).
    #[arg(long = "param", value_name = "KEY")]
    pub params: Vec<String>,
    /// start:stop:step or a comma list, for the --param before it.
    #[arg(long = "values", value_name = "VALUES", allow_hyphen_values = true)]
    pub values: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only every N-th point, starting at the I-th (1-based): I/N.
    #[arg(long)]
    pub shard: Option<String>,
    /// Output directory for sweep.csv, sweep.json and the plots (default: a new directory of the
    /// history, RUNS_DIR/sweep-NAME/<time>-<hash>/, NAME the base scenario's; with --resume its latest).
    #[arg(long, value_hint = clap::ValueHint::DirPath)]
    pub out: Option<PathBuf>,
    /// Root of the history a sweep without --out is kept in.
    #[arg(long, value_name = "RUNS_DIR", default_value = "out", conflicts_with = "out", value_hint = clap::ValueHint::DirPath)]
    pub runs_dir: PathBuf,
    /// Also write a rerun recording for every point (in OUT/points/).
    #[arg(long)]
    pub record: bool,
    /// Print the result as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Keep the finished points of OUT/sweep.json (the same sweep, its values the same or extended) and run only
    /// the others.
    #[arg(long)]
    pub resume: bool,
    /// Replace a different sweep's results in --out.
    #[arg(long, requires = "out")]
    pub force: bool,
}

#[allow(rustdoc::invalid_html_tags)] // `<time>-<hash>` in help texts, not HTML
#[derive(Subcommand)]
pub enum SweepCommand {
    /// Join shard outputs (directories with sweep.json) into one result with the plots.
    Merge {
        /// Shard directories, each holding a sweep.json of the same sweep.
        #[arg(required = true, value_hint = clap::ValueHint::DirPath)]
        dirs: Vec<PathBuf>,
        /// Output directory for the merged sweep.csv, sweep.json and plots (default: a new directory of
        /// the history, RUNS_DIR/sweep-NAME/<time>-<hash>/).
        #[arg(long, value_hint = clap::ValueHint::DirPath)]
        out: Option<PathBuf>,
        /// Root of the history the merged sweep is kept in without --out.
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", conflicts_with = "out", value_hint = clap::ValueHint::DirPath)]
        runs_dir: PathBuf,
        /// Write the merged result even when points are missing (it is marked partial).
        #[arg(long)]
        allow_partial: bool,
    },
}

/// `rig export --format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// Comma-separated values: column names, a row of units, then the values.
    Csv,
    /// Apache Parquet: units in the fields' metadata, the summary in the file's.
    Parquet,
}
