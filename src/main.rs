//! `rig`: the command line. It only parses and dispatches to the library.

use clap::{Parser, Subcommand};
use gyro_rig::error::{EXIT_DIVERGED, RigError};
use gyro_rig::compare;
use gyro_rig::experiment::{self, RunOptions};
use gyro_rig::scenario::{self, Mode, Scenario};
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
    /// Run a scenario: the paper's case for --mode, or --scenario FILE.
    Run {
        /// Correction mode of the paper's scenario: none | positional | integral-positional | integral.
        #[arg(long, conflicts_with = "scenario")]
        mode: Option<String>,
        /// Scenario file (TOML).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Override a scenario key: --set motion.roll_phase_deg=90 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Output directory for the recording and the summary.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Print the summary as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
        /// Do not write the rerun recording.
        #[arg(long)]
        no_record: bool,
    },
    /// Benchmark the rig against the bare MuJoCo step (issue 8).
    Bench {
        /// Scenario file (TOML); default: the paper's positional Δ = 0 case.
        #[arg(long)]
        scenario: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Print the report as one JSON object on stdout, nothing else.
        #[arg(long)]
        json: bool,
        /// Repetitions (the median is reported).
        #[arg(long, default_value_t = gyro_rig::bench::DEFAULT_REPS)]
        reps: usize,
        /// Simulated time per variant and repetition (s).
        #[arg(long, default_value_t = gyro_rig::bench::DEFAULT_DURATION_S)]
        duration_s: f64,
        /// Skip the two-threads line.
        #[arg(long)]
        no_parallel: bool,
        /// Also measure wall time against simulated duration and timestep.
        #[arg(long)]
        scaling: bool,
    },
    /// Closed form, simplified equations and multibody side by side.
    Compare {
        #[arg(long)]
        scenario: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// One JSON object with keys closed_form, simplified, multibody.
        #[arg(long)]
        json: bool,
    },
    /// The paper's closed forms for a scenario, instantly.
    Analytic {
        #[arg(long)]
        scenario: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Validate a scenario file without running it.
    Check {
        file: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

fn load(mode: Option<String>, file: Option<PathBuf>, sets: &[String]) -> Result<Scenario, RigError> {
    match (mode, file) {
        (_, Some(f)) => Scenario::load(&f, sets),
        (m, None) => {
            let m = m.unwrap_or_else(|| "integral".into());
            let mode = Mode::parse(&m).ok_or_else(|| {
                RigError::input(format!("--mode {m:?}: unknown mode (allowed: {})", experiment::mode_names()))
            })?;
            let (name, text) = scenario::builtin_for_mode(mode)?;
            let mut s = Scenario::from_toml(text, &format!("built-in scenario {name}"), sets)?;
            if s.correction.mode != mode && matches!(mode, Mode::None) {
                s.correction.mode = mode;
            }
            Ok(s)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { mode, scenario, sets, out, json, no_record } => load(mode, scenario, &sets).and_then(|s| {
            let out = experiment::run(&s, &RunOptions { out_dir: Some(out), record: !no_record })?;
            if json {
                println!("{}", serde_json::to_string(&out.summary).expect("summary serialises"));
            } else {
                print!("{}", out.summary.table());
            }
            Ok(if out.summary.diverged { EXIT_DIVERGED } else { 0 })
        }),
        Command::Bench { scenario, sets, json, reps, duration_s, no_parallel, scaling } => {
            load(Some("positional".into()), scenario, &sets).and_then(|s| {
                let opts = gyro_rig::bench::BenchOptions { reps, duration_s, parallel: !no_parallel, scaling };
                let r = gyro_rig::bench::run(&s, &opts)?;
                if json {
                    println!("{}", serde_json::to_string(&r).expect("bench report serialises"));
                } else {
                    print!("{}", r.table());
                }
                Ok(0)
            })
        }
        Command::Compare { scenario, sets, json } => Scenario::load(&scenario, &sets).and_then(|s| {
            let c = compare::compare(&s)?;
            if json {
                let mut v = serde_json::to_value(&c).expect("comparison serialises");
                v.as_object_mut().map(|o| o.remove("multibody_summary"));
                println!("{v}");
            } else {
                print!("{}", c.table());
            }
            Ok(if c.multibody_summary.diverged { EXIT_DIVERGED } else { 0 })
        }),
        Command::Analytic { scenario, sets } => Scenario::load(&scenario, &sets).map(|s| {
            println!("{}", serde_json::to_string_pretty(&compare::analytic_report(&s)).expect("json"));
            0
        }),
        Command::Check { file, sets } => Scenario::load(&file, &sets).map(|s| {
            println!("{}: ok ({}, mode {})", file.display(), s.name, s.correction.mode.as_str());
            0
        }),
    };
    match result {
        Ok(code) => ExitCode::from(code as u8),
        Err(e) => {
            eprintln!("rig: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
