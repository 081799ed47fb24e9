//! `rig sweep` and `rig sweep merge`: the sweep's rules on the command line (`--resume` keeps
//! the finished points of the same sweep, no sweep silently replaces a different one's results
//! without `--force`), its table and its exit code.

use crate::base::error::{EXIT_DIVERGED, RigError};
use crate::base::interrupt;
use crate::cli::commands::exit::check_out_dir;
use crate::cli::definition::{SweepArgs, SweepCommand};
use crate::config::source::Source;
use crate::output::history;
use crate::output::table::{NA, num};
use crate::tools::sweep::{self, Param, SweepResult, SweepSpec};

pub fn sweep_cmd(a: SweepArgs) -> Result<i32, RigError> {
    if let Some(SweepCommand::Merge { dirs, out, runs_dir, allow_partial }) = a.command {
        let parts = dirs
            .iter()
            .map(|d| Ok((d.display().to_string(), SweepResult::read(d)?)))
            .collect::<Result<Vec<_>, RigError>>()?;
        let merged = sweep::merge_named(parts, allow_partial)?;
        let spec = merged.spec();
        let (out, kept) = target(out.as_deref(), &runs_dir, &merged.scenario, &spec, false);
        check_out_dir("sweep merge --out", &out)?;
        merged.write(&out, &spec)?;
        print_sweep(&merged, a.json);
        written(&out, kept, a.json)?;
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
        .map(|s| crate::config::source::resolved_set(s))
        .collect();
    let spec = SweepSpec { base_toml: src.resolved_text()?, origin: src.origin, base_sets, params };
    let base = spec.check()?;
    let (out, kept) = target(a.out.as_deref(), &a.runs_dir, &base.name, &spec, a.resume);
    let shard = a.shard.as_deref().map(sweep::parse_shard).transpose()?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if jobs == 0 {
        return Err(RigError::input("--jobs 0: need at least one worker thread"));
    }
    let done = if a.resume {
        resumable(&out, &spec)?
    } else {
        not_a_different_sweep(&out, &spec, a.force)?
    };
    check_out_dir("--out", &out)?;
    interrupt::install()?;
    let points_dir = out.join("points");
    let settings = sweep::Settings {
        jobs,
        shard,
        record_dir: a.record.then_some(points_dir.as_path()),
        progress: !a.json,
        done,
        checkpoint: Some(&out),
        monitor: None,
    };
    let result = sweep::run_with(&spec, &settings);
    result.write(&out, &spec)?;
    print_sweep(&result, a.json);
    written(&out, kept, a.json)?;
    Ok(sweep_exit(&result, &out))
}

/// Where a sweep of scenario `name` writes: `--out DIR`, else a directory of the history under
/// `runs_dir` (`sweep-NAME/<time>-<hash>/`, the hash of what it sweeps; with `resume` the
/// newest), and whether it is the history's.
fn target(
    out: Option<&std::path::Path>,
    runs_dir: &std::path::Path,
    name: &str,
    spec: &SweepSpec,
    resume: bool,
) -> (std::path::PathBuf, bool) {
    if let Some(dir) = out {
        return (dir.to_path_buf(), false);
    }
    let what = serde_json::to_string(&(&spec.base_toml, &spec.base_sets, &spec.params))
        .expect("a sweep's spec serialises");
    let hash = format!("{:016x}", crate::base::hash::fnv1a64(what.as_bytes()));
    (history::job_dir(runs_dir, &history::sweep_name(name), &hash, resume), true)
}

/// After a sweep wrote into `out`: the history's `latest` pointed at it (when `kept` there),
/// and (without `--json`) where everything is, on stdout.
fn written(out: &std::path::Path, kept: bool, json: bool) -> Result<(), RigError> {
    if kept && let Some(note) = history::set_latest(out)? {
        eprintln!("rig: {note}");
    }
    if json {
        return Ok(());
    }
    let files: Vec<String> = std::fs::read_dir(out)
        .map(|d| {
            let mut f: Vec<String> = d
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file() || p.ends_with("points"))
                .filter(|p| !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
                .map(|p| p.display().to_string())
                .collect();
            f.sort();
            f
        })
        .unwrap_or_default();
    println!("files {}", files.join(", "));
    if kept {
        println!(
            "sweep {} (latest: {})",
            out.display(),
            out.with_file_name(history::LATEST).display()
        );
    }
    Ok(())
}

/// Exit code and stderr lines of a sweep that ran: 130/143 when interrupted, 3 when points
/// diverged, 1 when points failed, else 0.
pub fn sweep_exit(r: &SweepResult, out: &std::path::Path) -> i32 {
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

pub fn print_sweep(r: &SweepResult, json: bool) {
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
    let Some(it) = r.instrument() else {
        println!(
            "instrument = {:?} is not registered here: its rows are in sweep.csv",
            r.instrument.as_deref().unwrap_or_default()
        );
        return;
    };
    let (title, columns) = it.part().sweep_table;
    println!("{title}; {NA}: not applicable");
    let mut head = format!("{:>6} {:>24}", "index", "values");
    for (name, _, width) in columns {
        head += &format!(" {name:>width$}");
    }
    println!("{head}  status");
    for row in &r.rows {
        let mut line = format!("{:>6} {:>24}", row.index, row.values.join(", "));
        for (_, column, width) in columns {
            line += &format!(" {:>width$}", num(row.get(column)));
        }
        println!("{line}  {}", row_status(row));
    }
}

/// A row's status, with the count of its warnings (the warnings are in sweep.csv).
fn row_status(row: &sweep::Row) -> String {
    match row.warnings.len() {
        0 => row.status.clone(),
        n => format!("{} ({n} warning{}: sweep.csv)", row.status, if n == 1 { "" } else { "s" }),
    }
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
