//! `rig programme run | merge | list`: the command line of test programmes (main.rs only
//! dispatches here).

use super::criteria::Outcome;
use super::estimate::duration_text;
use super::report::{criterion_limit, limit_text, margin_text, value_text};
use super::results::{self, ProgrammeResult};
use super::runner::{self, Plan, Settings};
use super::spec::Programme;
use crate::base::error::RigError;
use crate::base::interrupt;
use std::path::{Path, PathBuf};

#[allow(rustdoc::invalid_html_tags)] // `<time>-<hash>` in help texts, not HTML
#[derive(clap::Args)]
pub struct ProgrammeArgs {
    #[command(subcommand)]
    pub command: ProgrammeCommand,
}

#[allow(rustdoc::invalid_html_tags)] // `<time>-<hash>` in help texts, not HTML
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
        /// Output directory (default: a new directory of the history, RUNS_DIR/programme-NAME/<time>-<hash>/,
        /// the hash of the programme file; with --resume its latest).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Root of the history a programme run without --out is kept in.
        #[arg(long, value_name = "RUNS_DIR", default_value = "out", conflicts_with = "out")]
        runs_dir: PathBuf,
        /// Print each test's estimated CPU and wall time and run nothing.
        #[arg(long)]
        dry_run: bool,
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
    /// Print a programme's tests, their runs, their limits and each test's estimated CPU and wall
    /// time, and check the file.
    List {
        /// The programme file (TOML).
        file: PathBuf,
        /// Worker threads the wall-time estimate assumes (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
}

/// Runs the subcommand; the exit code (docs/cli.md#exit-codes).
pub fn main(a: ProgrammeArgs) -> Result<i32, RigError> {
    match a.command {
        ProgrammeCommand::Run { file, jobs, shard, resume, force, out, runs_dir, dry_run } => {
            if dry_run {
                return list(&file, jobs);
            }
            run(
                &file,
                jobs,
                shard.as_deref(),
                resume,
                force,
                out.map_or_else(|| Target::History(runs_dir), Target::Dir),
            )
        }
        ProgrammeCommand::Merge { dirs, out, allow_partial } => merge(&dirs, &out, allow_partial),
        ProgrammeCommand::List { file, jobs } => list(&file, jobs),
    }
}

/// Where a programme run writes: exactly `--out DIR`, or a directory of the history under
/// RUNS_DIR.
enum Target {
    Dir(PathBuf),
    History(PathBuf),
}

fn run(
    file: &Path,
    jobs: Option<usize>,
    shard: Option<&str>,
    resume: bool,
    force: bool,
    target: Target,
) -> Result<i32, RigError> {
    let programme = Programme::load(file)?;
    let shard = shard.map(crate::tools::sweep::parse_shard).transpose()?;
    let jobs =
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if jobs == 0 {
        return Err(RigError::input("--jobs 0: need at least one worker thread"));
    }
    let (out, kept) = match target {
        Target::Dir(dir) => (dir, false),
        Target::History(root) => {
            let text = std::fs::read(file).unwrap_or_default();
            let hash = format!("{:016x}", crate::base::hash::fnv1a64(&text));
            let name = crate::output::history::programme_name(&programme.name);
            (crate::output::history::job_dir(&root, &name, &hash, resume), true)
        }
    };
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
    if kept && let Some(note) = crate::output::history::set_latest(&out)? {
        eprintln!("rig: {note}");
    }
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

fn list(file: &Path, jobs: Option<usize>) -> Result<i32, RigError> {
    let p = Programme::load(file)?;
    let jobs =
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if jobs == 0 {
        return Err(RigError::input("--jobs 0: need at least one worker thread"));
    }
    let mut total = (0.0, 0.0f64);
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
        let e = super::estimate::test(t)?;
        println!(
            "    estimated: {:.3e} steps at {:.0} steps per CPU second measured now: CPU {}, wall {} on {jobs} thread{}",
            e.steps,
            e.steps_per_s,
            duration_text(e.cpu_s),
            duration_text(e.wall_s(jobs)),
            if jobs == 1 { "" } else { "s" }
        );
        total = (total.0 + e.cpu_s, total.1.max(e.longest_s));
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
    // The runs of all tests share one work queue over the threads.
    println!(
        "\nestimated in all: CPU {}, wall {} on {jobs} thread{} (each test's step rate measured by a calibration run of its first scenario, {} s of CPU; a thread a core)",
        duration_text(total.0),
        duration_text((total.0 / jobs as f64).max(total.1)),
        if jobs == 1 { "" } else { "s" },
        super::estimate::CALIBRATION_CPU_S
    );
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
