//! Runs kept as a history. `rig run` without `--out` writes every run into a directory of its
//! own, `<root>/<name>/<UTC time>-<scenario hash>/`, and points `<root>/<name>/latest` at the
//! newest; nothing of an earlier run is replaced. With `--out DIR` a run writes exactly into
//! DIR and [`remove_stale`] takes away what an earlier run of the same name left there and this
//! one did not rewrite, so a directory never holds the files of two runs of one name.

use crate::base::error::RigError;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// The entry of `<root>/<name>/` that points at the newest run: a relative symbolic link to its
/// directory, or, where links cannot be made, a one-line text file holding the directory's name.
pub const LATEST: &str = "latest";

/// The files a run named `name` may write into its output directory: summary, recording,
/// samples, and the plots of every kind in `plot_kinds` (all instruments' together: a run's directory
/// may hold another instrument's run of that name before).
pub fn run_files(name: &str, plot_kinds: &[&str]) -> Vec<String> {
    let mut files = vec![
        format!("{name}.json"),
        format!("{name}.rrd"),
        format!("{name}{}", crate::output::export::record::SUFFIX),
    ];
    files.extend(plot_files(name, plot_kinds));
    files
}

/// The plot files of kinds `kinds` a run named `name` draws (`<name>-<kind>.png` and `.svg`).
pub fn plot_files(name: &str, kinds: &[&str]) -> Vec<String> {
    let mut seen = Vec::new();
    for k in kinds {
        for f in ["png", "svg"].map(|e| format!("{name}-{k}.{e}")) {
            if !seen.contains(&f) {
                seen.push(f);
            }
        }
    }
    seen
}

/// The plot files among [`run_files`].
fn is_plot(file: &str) -> bool {
    file.ends_with(".png") || file.ends_with(".svg")
}

/// UTC time in ISO 8601 basic form with milliseconds, `20261217T172541.123Z`: sorts as time does.
pub fn utc_stamp(t: SystemTime) -> String {
    let d = t.duration_since(UNIX_EPOCH).unwrap_or_default();
    let secs = d.as_secs();
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let (y, m, day) = civil_from_days(days);
    format!(
        "{y:04}{m:02}{day:02}T{:02}{:02}{:02}.{:03}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60,
        d.subsec_millis()
    )
}

/// The proleptic Gregorian date of a day count from 1970-01-01 (H. Hinnant's `civil_from_days`,
/// chrono-compatible algorithms, 2013: eras of 400 years, March-based years).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// A fresh run directory for scenario `name` with scenario hash `hash` under `root`:
/// `<root>/<name>/<stamp>-<hash>` (not created here; the run creates it once its input has
/// passed every check). A rerun of the same scenario gets a directory of its own too: the
/// hash covers the scenario, not the rig that ran it, and a rebuilt rig's rerun is what the
/// edit-run loop compares.
pub fn new_run_dir(root: &Path, name: &str, hash: &str) -> PathBuf {
    let base = root.join(name);
    let stamp = utc_stamp(SystemTime::now());
    let first = base.join(format!("{stamp}-{hash}"));
    // Two runs of one scenario within a millisecond: number the later ones.
    (1..)
        .map(|k| if k == 1 { first.clone() } else { base.join(format!("{stamp}-{hash}-{k}")) })
        .find(|p| !p.exists())
        .expect("an unused name")
}

/// Points `<run_dir's parent>/latest` at `run_dir` (replacing the pointer atomically); where a
/// symbolic link cannot be made (a file system without them), writes the directory's name into
/// a plain file `latest` instead and says so in the returned note.
pub fn set_latest(run_dir: &Path) -> Result<Option<String>, RigError> {
    let parent = run_dir
        .parent()
        .ok_or_else(|| RigError::other(format!("{}: no parent directory", run_dir.display())))?;
    let target = run_dir.file_name().expect("a run directory has a name");
    let latest = parent.join(LATEST);
    let tmp = parent.join(format!(".{LATEST}.{}", std::process::id()));
    let _ = std::fs::remove_file(&tmp);
    let io = |p: &Path, e: std::io::Error| RigError::other(format!("{}: {e}", p.display()));
    #[cfg(unix)]
    let linked = std::os::unix::fs::symlink(target, &tmp).is_ok();
    #[cfg(not(unix))]
    let linked = false;
    if linked {
        std::fs::rename(&tmp, &latest).map_err(|e| io(&latest, e))?;
        return Ok(None);
    }
    crate::output::files::write_atomic(
        &latest,
        format!("{}\n", target.to_string_lossy()).as_bytes(),
    )?;
    Ok(Some(format!(
        "{} is a file naming the newest run (no symbolic links here)",
        latest.display()
    )))
}

/// The newest run directory of `<name_dir>` (what `latest` points at), if any.
pub fn latest(name_dir: &Path) -> Option<PathBuf> {
    let l = name_dir.join(LATEST);
    let target = match std::fs::read_link(&l) {
        Ok(t) => t,
        Err(_) => PathBuf::from(std::fs::read_to_string(&l).ok()?.trim()),
    };
    let dir = name_dir.join(target);
    dir.is_dir().then_some(dir)
}

/// What a directory of the history holds: a run (its summary `<name>.json`), a sweep
/// (`sweep.json`) or a programme run (`results.json`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Run,
    Sweep,
    Programme,
}

impl Kind {
    /// Its name in `rig runs`' kind column.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Run => "run",
            Kind::Sweep => "sweep",
            Kind::Programme => "programme",
        }
    }

    /// The file that says what a directory of this kind holds, for entries named `name`.
    pub fn record(self, name: &str) -> String {
        match self {
            Kind::Run => format!("{name}.json"),
            Kind::Sweep => "sweep.json".into(),
            Kind::Programme => "results.json".into(),
        }
    }
}

/// What `dir` (an entry of `<root>/<name>/`) holds, if it is one of the history's.
pub fn kind_of(dir: &Path, name: &str) -> Option<Kind> {
    [Kind::Run, Kind::Sweep, Kind::Programme]
        .into_iter()
        .find(|k| dir.join(k.record(name)).is_file())
}

/// The name a sweep of scenario `scenario` has in the history (`sweep-<scenario>`): its own
/// entry, so that its `latest` is never a run's.
pub fn sweep_name(scenario: &str) -> String {
    format!("sweep-{scenario}")
}

/// The name a run of programme `programme` has in the history (`programme-<programme>`).
pub fn programme_name(programme: &str) -> String {
    format!("programme-{programme}")
}

/// The directory a sweep or a programme run named `name` writes into when given no `--out`:
/// with `resume`, the newest of `<root>/<name>/` when there is one (its `latest`), else a new
/// one, `<root>/<name>/<stamp>-<hash>` ([`new_run_dir`]); `hash` is of what it runs.
pub fn job_dir(root: &Path, name: &str, hash: &str, resume: bool) -> PathBuf {
    let newest = if resume { latest(&root.join(name)) } else { None };
    newest.unwrap_or_else(|| new_run_dir(root, name, hash))
}

/// The run directories of `<name_dir>`, oldest first (their names start with the UTC time);
/// only directories that hold a run's summary `<name>.json`, a sweep's or a programme's record
/// ([`kind_of`]).
pub fn runs_of(name_dir: &Path) -> Vec<PathBuf> {
    let Some(name) = name_dir.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Vec::new();
    };
    let Ok(entries) = std::fs::read_dir(name_dir) else {
        return Vec::new();
    };
    let mut dirs: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| e.file_name() != LATEST && e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| e.path())
        .filter(|p| kind_of(p, &name).is_some())
        .collect();
    dirs.sort();
    dirs
}

/// The scenario names with runs under `root`, sorted.
pub fn names(root: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(root) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .filter(|e| !runs_of(&e.path()).is_empty())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// After a run of `name` wrote into `dir` (its summary included): removes the files an
/// earlier run of that name left there that this one did not rewrite (its recording when
/// `recorded` is false; the plots of `all_kinds`, every instrument's, but those it `drew`), so
/// that the directory holds one run's files. Returns what it removed.
pub fn remove_stale(
    dir: &Path,
    name: &str,
    recorded: bool,
    (drew, all_kinds): (&[&str], &[&str]),
) -> Result<Vec<PathBuf>, RigError> {
    let drawn = plot_files(name, drew);
    let mut removed = Vec::new();
    for f in run_files(name, all_kinds) {
        let stale = (f.ends_with(".rrd") && !recorded) || (is_plot(&f) && !drawn.contains(&f));
        let p = dir.join(&f);
        if stale && p.is_file() {
            std::fs::remove_file(&p).map_err(|e| {
                RigError::other(format!(
                    "{}: cannot remove an earlier run's file: {e}",
                    p.display()
                ))
            })?;
            removed.push(p);
        }
    }
    Ok(removed)
}

/// The summary file a run reference names, for `rig diff` and `rig compare --run`:
/// - a summary file (`DIR/NAME.json`);
/// - a run directory (the one `NAME.json` in it that holds a run summary; a sweep's
///   `sweep.json`, a programme's `results.json`);
/// - `NAME` (the newest run of that scenario under `root`) or `NAME~K` (the K-th before it);
/// - `NAME/RUN` (a run directory under `root/NAME`).
pub fn resolve(reference: &str, root: &Path) -> Result<PathBuf, RigError> {
    let p = Path::new(reference);
    if p.is_file() {
        return Ok(p.to_path_buf());
    }
    if p.is_dir() {
        return summary_in(p);
    }
    let under = root.join(reference);
    if under.is_dir() && !runs_of(&under).is_empty() {
        let newest = latest(&under).or_else(|| runs_of(&under).pop()).expect("runs exist");
        return summary_in(&newest);
    }
    if under.is_dir() {
        return summary_in(&under);
    }
    if let Some((name, back)) = reference.rsplit_once('~')
        && let Ok(k) = back.parse::<usize>()
    {
        let runs = runs_of(&root.join(name));
        let newest = latest(&root.join(name))
            .and_then(|l| runs.iter().position(|r| *r == l))
            .or(runs.len().checked_sub(1));
        return match newest.and_then(|i| i.checked_sub(k)) {
            Some(i) => summary_in(&runs[i]),
            None => Err(RigError::input(format!(
                "{reference:?}: {} has {} run(s) of {name}; {name}~{k} would be the {k}-th before the newest",
                root.display(),
                runs.len()
            ))),
        };
    }
    Err(RigError::input(format!(
        "{reference:?}: no such summary file or run directory, and no runs of a scenario of that name under {} \
         (`rig runs` lists them)",
        root.display()
    )))
}

/// The one run summary in a directory (a `*.json` file with a `provenance` block), or a
/// sweep's `sweep.json` or a programme's `results.json` when the directory holds one.
fn summary_in(dir: &Path) -> Result<PathBuf, RigError> {
    for k in [Kind::Sweep, Kind::Programme] {
        let record = dir.join(k.record(""));
        if record.is_file() {
            return Ok(record);
        }
    }
    let bad = |m: String| RigError::input(format!("{}: {m}", dir.display()));
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| bad(e.to_string()))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter(|p| read_summary(p).is_ok_and(|v| v.get("provenance").is_some()))
        .collect();
    found.sort();
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(bad("holds no run summary (NAME.json)".into())),
        _ => Err(bad(format!(
            "holds the summaries of several runs; name one: {}",
            found.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        ))),
    }
}

/// A summary file, parsed (bad input naming the file when it is not one).
pub fn read_summary(path: &Path) -> Result<serde_json::Value, RigError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| RigError::input(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| RigError::input(format!("{}: not a run summary (JSON): {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// Known dates: the epoch, a leap day, the end of a century year that is not a leap year.
    #[test]
    fn stamps_are_utc_dates() {
        assert_eq!(utc_stamp(UNIX_EPOCH), "19700101T000000.000Z");
        // 2024-02-29 12:34:56.789 UTC is 1709210096.789 s after the epoch.
        assert_eq!(
            utc_stamp(UNIX_EPOCH + Duration::from_millis(1_709_210_096_789)),
            "20240229T123456.789Z"
        );
        // 2100-03-01 00:00:00 UTC (2100 is not a leap year): 4107542400 s.
        assert_eq!(
            utc_stamp(UNIX_EPOCH + Duration::from_secs(4_107_542_400)),
            "21000301T000000.000Z"
        );
    }

    /// Stale files are those of the outputs this run did not write; the summary is never one.
    #[test]
    fn removes_only_what_was_not_rewritten() {
        let dir = std::env::temp_dir().join(format!("gyro-rig-history-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Two instruments' plot kinds: one draws azimuth and tilt, the other tilt, heading
        // error and spiral.
        let (one, other) = (["azimuth", "tilt"], ["tilt", "heading-error", "spiral"]);
        let all = ["azimuth", "tilt", "heading-error", "spiral"];
        for f in run_files("a", &all).into_iter().chain(["b.rrd".to_string()]) {
            std::fs::write(dir.join(f), b"x").unwrap();
        }
        // A run of the first with its plots: the recording goes, and the other's plots a run of
        // that name left (its heading error and spiral; its tilt plot has the first's name).
        std::fs::write(dir.join("a.json"), br#"{"scenario": "a"}"#).unwrap();
        let removed = remove_stale(&dir, "a", false, (&one, &all)).unwrap();
        let other_only = ["heading-error.png", "heading-error.svg", "spiral.png", "spiral.svg"];
        let want: Vec<_> = std::iter::once("a.rrd".to_string())
            .chain(other_only.map(|f| format!("a-{f}")))
            .map(|f| dir.join(f))
            .collect();
        assert_eq!(removed, want);
        assert!(dir.join("b.rrd").exists(), "another name's file is not this run's");
        // A run of the other with its plots: the first's azimuth plot goes.
        let removed = remove_stale(&dir, "a", true, (&other, &all)).unwrap();
        assert_eq!(removed, [dir.join("a-azimuth.png"), dir.join("a-azimuth.svg")]);
        // Without plots: the rest go (the tilt plot).
        let removed = remove_stale(&dir, "a", true, (&[], &all)).unwrap();
        assert_eq!(removed.len(), 2, "{removed:?}");
        assert!(dir.join("a.json").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
