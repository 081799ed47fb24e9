//! The command line's dispatch: each command of [`crate::cli::definition`] to its handler in
//! [`crate::cli::commands`].

use crate::base::error::RigError;
use crate::cli::commands::{
    bench, check, compare, export, history, misc, run, serve, shell, sweep,
};
pub use crate::cli::definition::Cli;
use crate::cli::definition::Command;

/// Runs the command; its exit code (docs/cli.md#exit-codes).
pub fn dispatch(cli: Cli) -> Result<i32, RigError> {
    match cli.command {
        Command::Run { which, output, json, record_hz, spawn, connect } => {
            run::run_cmd(which, output, json, record_hz, (spawn, connect))
        }
        Command::Serve { which, client, output, json } => {
            serve::serve_cmd(which, client, output, json)
        }
        Command::Fmu { which, out } => serve::fmu_cmd(&which, out),
        Command::Runs { name, runs_dir } => history::runs_cmd(name.as_deref(), &runs_dir),
        Command::Diff { run_a, run_b, runs_dir } => history::diff_cmd(&run_a, &run_b, &runs_dir),
        Command::Export { run, format, out, runs_dir } => {
            export::export_cmd(&run, format, out.as_deref(), &runs_dir)
        }
        Command::Scenarios => misc::scenarios_cmd(),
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
            let opts = crate::instrument::bench::BenchOptions {
                reps,
                duration_s,
                parallel: !no_parallel,
                scaling,
                frontier,
                speedup_duration_s,
            };
            bench::bench_cmd(&which, json, opts)
        }
        Command::Compare { which, run, runs_dir, json } => {
            compare::compare_cmd(&which, run.as_deref(), &runs_dir, json)
        }
        // `--json` or not, the closed forms are one JSON object.
        Command::Analytic { which, json: _ } => compare::analytic_cmd(&which),
        Command::Sweep(a) => sweep::sweep_cmd(a),
        Command::Programme(a) => crate::programme::cli::main(a),
        Command::Motion { which, rate_hz, out } => misc::motion_cmd(&which, rate_hz, out),
        c @ (Command::Completions { .. } | Command::Man { .. }) => shell::shell_integration(c),
        Command::Check { file: None, which, model: Some(model), .. }
            if which.scenario.is_none() && which.mode.is_none() && which.instrument.is_none() =>
        {
            check::check_model(&model)
        }
        Command::Check { file, which, model, print } => check::check_cmd(file, which, model, print),
    }
}
