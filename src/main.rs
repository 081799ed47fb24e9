//! `rig`: the command line. It only parses and dispatches to the library.

use clap::{Parser, Subcommand};
use gyro_rig::error::{EXIT_DIVERGED, RigError};
use gyro_rig::experiment::{self, RunOptions};
use gyro_rig::interrupt;
use gyro_rig::plant::Plant;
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
    /// Validate a scenario file without running it.
    Check {
        file: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

/// The scenario and its origin (file name or built-in name) for messages.
fn load(mode: Option<String>, file: Option<PathBuf>, sets: &[String]) -> Result<(Scenario, String), RigError> {
    match (mode, file) {
        (_, Some(f)) => Ok((Scenario::load(&f, sets)?, f.display().to_string())),
        (m, None) => {
            let m = m.unwrap_or_else(|| "integral".into());
            let mode = Mode::parse(&m).ok_or_else(|| {
                RigError::input(format!("--mode {m:?}: unknown mode (allowed: {})", experiment::mode_names()))
            })?;
            let (name, text) = scenario::builtin_for_mode(mode)?;
            let origin = format!("built-in scenario {name}");
            let mut s = Scenario::from_toml(text, &origin, sets)?;
            if s.correction.mode != mode && matches!(mode, Mode::None) {
                s.correction.mode = mode;
            }
            Ok((s, origin))
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { mode, scenario, sets, out, json, no_record } => load(mode, scenario, &sets).and_then(|(s, origin)| {
            interrupt::install()?;
            let run = experiment::run(&s, &RunOptions { out_dir: Some(out.clone()), record: !no_record })
                .map_err(|e| scenario::with_origin(&origin, e))?;
            let sum = &run.summary;
            if json {
                println!("{}", serde_json::to_string(sum).expect("summary serialises"));
            } else {
                print!("{}", sum.table());
            }
            let kept = out.join(format!("{}.json", s.name)).display().to_string();
            if sum.diverged {
                eprintln!(
                    "rig: simulation diverged at t = {:.3} s: {}; partial results kept in {kept}",
                    sum.diverged_at_s.unwrap_or(sum.sim_time_s),
                    sum.divergence_reason.as_deref().unwrap_or("unknown reason")
                );
                Ok(EXIT_DIVERGED)
            } else if sum.interrupted {
                let sig = interrupt::requested().unwrap_or(0);
                eprintln!(
                    "rig: interrupted by {} at t = {:.3} s; partial results written to {kept}",
                    interrupt::signal_name(sig),
                    sum.sim_time_s
                );
                Ok(interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT))
            } else {
                Ok(0)
            }
        }),
        // Validates the file and everything that depends on the model (MJCF, timestep bound).
        Command::Check { file, sets } => Scenario::load(&file, &sets).and_then(|s| {
            let origin = file.display().to_string();
            let plant = Plant::new(&s).map_err(|e| scenario::with_origin(&origin, e))?;
            println!(
                "{origin}: ok ({}, mode {}, ω_n·dt = {:.3})",
                s.name,
                s.correction.mode.as_str(),
                plant.gyro.nutation_rad_s * plant.timestep_s
            );
            Ok(0)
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
