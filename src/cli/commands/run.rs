//! `rig run`: one run into the run history or `--out DIR`, its summary printed, the exit code
//! as it ended; and what every command that makes one run shares with it.

use crate::base::error::RigError;
use crate::base::interrupt;
use crate::cli::args::{OutputArgs, RunTarget, ScenarioArgs, all_plot_kinds};
use crate::cli::commands::exit::{ending_exit, load};
use crate::config::scenario::{self, Scenario};
use crate::instrument::options::{Invocation, RunOptions};
use crate::instrument::summary::RunSummary;
use crate::output::history;
use crate::output::rerun::Live;

/// `rig run`: into a new directory of the run history (and `latest` pointed at it), or
/// exactly into `--out DIR`, where what an earlier run of the same name left and this one did
/// not rewrite is removed afterwards.
pub fn run_cmd(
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
    let invocation = Invocation {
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
    let run = crate::instruments::run(&s, &opts).map_err(|e| scenario::with_origin(&origin, e))?;
    conclude(&target, &s.name, &run.summary, json, plots)
}

/// After a run of `name` into `target`: the history's `latest` (or the stale files of `--out`),
/// the summary printed, the run's directory named; the exit code as the run ended.
pub fn conclude(
    target: &RunTarget,
    name: &str,
    sum: &RunSummary,
    json: bool,
    plots: bool,
) -> Result<i32, RigError> {
    // The plots the run drew: its instrument's, when it plotted.
    let drew = crate::instruments::named(&sum.head().instrument)
        .filter(|_| plots)
        .map_or(&[][..], |i| i.part().plots);
    if let Some(note) = target.finish(name, sum.head().recording.is_some(), drew)? {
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

/// Prints a run's summary; the exit code says how it ended (docs/cli.md#exit-codes).
pub fn finish_run(
    sum: &RunSummary,
    json: bool,
    plots: bool,
    out: &std::path::Path,
    name: &str,
) -> i32 {
    if json {
        println!("{}", sum.to_json());
    } else {
        print!("{}", sum.table());
        // Everything else the run wrote, so that nothing appears that the user was not told of.
        let written: Vec<String> = history::run_files(name, &all_plot_kinds())
            .iter()
            .filter(|f| {
                let plot = f.ends_with(".png") || f.ends_with(".svg");
                !f.ends_with(".rrd") && (plots || !plot)
            })
            .map(|f| out.join(f))
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !written.is_empty() {
            println!("files {}", written.join(", "));
        }
    }
    let kept = out.join(format!("{name}.json")).display().to_string();
    ending_exit("", &format!("partial results kept in {kept}"), sum.head())
}
