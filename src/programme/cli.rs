//! `rig programme run | merge | list`: the command line of test programmes (main.rs only
//! dispatches here).

use super::criteria::Outcome;
use super::report::{criterion_limit, limit_text, margin_text, value_text};
use super::results::{self, ProgrammeResult};
use super::runner::{self, Plan, Settings};
use super::spec::Programme;
use crate::base::error::RigError;
use crate::base::interrupt;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct ProgrammeArgs {
    #[command(subcommand)]
    pub command: ProgrammeCommand,
}

#[derive(clap::Subcommand)]
pub enum ProgrammeCommand {
    /// Run every test of a programme file and write the report (report.html, report.md,
    /// results.json, junit.xml). Exit 0: all pass; 4: a criterion failed; 5: none failed but
    /// one could not be judged; 2: bad input.
    Run {
        /// The programme file (TOML, see docs/programme.md).
        file: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only every N-th run of the programme, starting at the I-th (1-based): I/N.
        #[arg(long)]
        shard: Option<String>,
        /// Keep the finished runs in --out (same programme) and run only the others.
        #[arg(long)]
        resume: bool,
        /// Replace a different programme's results in --out.
        #[arg(long)]
        force: bool,
        /// Output directory (default: out/programme-NAME).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Join shard directories of one programme into one report.
    Merge {
        /// Shard directories (each written by `rig programme run --shard I/N`).
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Write the report even when runs are missing (their tests are marked incomplete).
        #[arg(long)]
        allow_partial: bool,
    },
    /// Print a programme's tests, their runs and their limits, and check the file.
    List {
        /// The programme file (TOML).
        file: PathBuf,
    },
}

/// Runs the subcommand; the exit code (docs/cli.md#exit-codes).
pub fn main(a: ProgrammeArgs) -> Result<i32, RigError> {
    match a.command {
        ProgrammeCommand::Run { file, jobs, shard, resume, force, out } => {
            run(&file, jobs, shard.as_deref(), resume, force, out)
        }
        ProgrammeCommand::Merge { dirs, out, allow_partial } => merge(&dirs, &out, allow_partial),
        ProgrammeCommand::List { file } => list(&file),
    }
}

fn run(
    file: &Path,
    jobs: Option<usize>,
    shard: Option<&str>,
    resume: bool,
    force: bool,
    out: Option<PathBuf>,
) -> Result<i32, RigError> {
    let programme = Programme::load(file)?;
    let shard = shard.map(crate::tools::sweep::parse_shard).transpose()?;
    let jobs =
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if jobs == 0 {
        return Err(RigError::input("--jobs 0: need at least one worker thread"));
    }
    let out = out.unwrap_or_else(|| PathBuf::from(format!("out/programme-{}", programme.name)));
    let plan = Plan::new(programme)?;
    crate::output::files::prepare_dir(&out).map_err(|e| match e {
        RigError::Input(m) => RigError::input(format!("--out: {m}")),
        other => other,
    })?;
    interrupt::install()?;
    let settings = Settings { jobs, shard, resume, force, progress: true };
    let (runs, session) = runner::run(&plan, &out, &settings)?;
    let result = results::evaluate(&plan, &runs, shard, Some(session));
    super::write::all(&out, &plan, &runs, &result)?;
    print(&result, &out);
    if let Some(sig) = interrupt::requested() {
        eprintln!(
            "rig: programme interrupted by {}: {} of {} runs done, kept in {}; run the same command with --resume to finish",
            interrupt::signal_name(sig),
            runs.len(),
            plan.runs.len(),
            out.join("runs").display()
        );
        return Ok(interrupt::exit_code().unwrap_or(interrupt::EXIT_SIGINT));
    }
    Ok(result.exit_code)
}

fn merge(dirs: &[PathBuf], out: &Path, allow_partial: bool) -> Result<i32, RigError> {
    let (plan, runs) = runner::merge(dirs)?;
    let missing = runner::missing(&plan, &runs);
    if !missing.is_empty() && !allow_partial {
        return Err(RigError::input(format!(
            "programme merge: {} of {} runs missing or unfinished: {} (a shard left out or interrupted? run it, or resume it, or merge with --allow-partial)",
            missing.len(),
            plan.runs.len(),
            missing.join(", ")
        )));
    }
    crate::output::files::prepare_dir(out).map_err(|e| match e {
        RigError::Input(m) => RigError::input(format!("programme merge --out: {m}")),
        other => other,
    })?;
    runner::store(out, &runs)?;
    plan.write(out)?;
    let result = results::evaluate(&plan, &runs, None, None);
    super::write::all(out, &plan, &runs, &result)?;
    print(&result, out);
    Ok(result.exit_code)
}

fn list(file: &Path) -> Result<i32, RigError> {
    let p = Programme::load(file)?;
    println!(
        "programme {} ({}): {} tests, {} runs",
        p.name,
        p.origin,
        p.tests.len(),
        p.runs().len()
    );
    if !p.description.is_empty() {
        println!("  {}", p.description);
    }
    for t in &p.tests {
        let runs = t.members();
        println!(
            "\n{}  [{}; {} run{}] scenario {}",
            t.name,
            format!("{:?}", t.kind).to_lowercase(),
            runs,
            if runs == 1 { "" } else { "s" },
            t.scenario
        );
        if !t.sets.is_empty() {
            println!("    set {}", t.sets.join(" "));
        }
        for par in &t.params {
            println!("    over {}: {}", par.key, par.values.join(", "));
        }
        for c in &t.criteria {
            let src = c.source.map(|s| s.as_str()).unwrap_or("source not stated");
            println!(
                "  - {}: {}  ({src}{})",
                c.name,
                criterion_limit(c, None),
                if c.note.is_empty() { String::new() } else { format!(": {}", c.note) }
            );
            if let Some(why) = &c.expected_to_fail {
                println!("      expected to fail: {why}");
            }
        }
    }
    Ok(0)
}

/// The verdict, the table and where the report is, on stdout.
fn print(r: &ProgrammeResult, out: &Path) {
    println!("{}", r.verdict_line());
    let w = r
        .tests
        .iter()
        .flat_map(|t| t.criteria.iter().map(move |c| t.name.len() + c.criterion.name.len() + 2))
        .max()
        .unwrap_or(10);
    for t in &r.tests {
        for c in &t.criteria {
            let mark = match c.outcome {
                Outcome::Pass | Outcome::ExpectedFail => "ok  ",
                o if o.failed() => "FAIL",
                _ => "--  ",
            };
            let what = format!("{}: {}", t.name, c.criterion.name);
            println!(
                "{mark} {what:<w$}  {:>16}  {}  margin {}  {}",
                value_text(c),
                limit_text(c),
                margin_text(c),
                if c.reason.is_empty() {
                    c.outcome.as_str().to_string()
                } else {
                    format!("{} ({})", c.outcome.as_str(), c.reason)
                }
            );
        }
    }
    println!("{}", r.timing_line());
    println!("report {}", out.join("report.html").display());
    println!(
        "files {}, {}, {}, {}",
        out.join("report.md").display(),
        out.join("results.json").display(),
        out.join("junit.xml").display(),
        out.join("plots").display()
    );
}
