//! Figures that cannot go stale: every command a page of the documentation site shows with a
//! figure (README.md and every page of docs/, `common::site_pages`) is marked beside it,
//! re-run here once, and each figure checked against what it prints now.
//!
//! The marks are HTML comments (invisible on GitHub and on the site), each on its own line
//! after the block (paragraph, table or fenced block) that shows the figure:
//!
//! - `<!-- run: ID = ARGS -->` — a command: `rig ARGS`, run from the repository's root, `{out}`
//!   replaced by a fresh directory. Its JSON is its stdout (`--json`), or `{out}/sweep.json`.
//!   An ID is one run for the whole site: a figure on one page may use a run declared on
//!   another (the main job is run once, not once per page).
//! - `<!-- figure: ID PATH = SHOWN [tol T] -->` — the block shows SHOWN (U+2212 or `-` for
//!   minus); the run's JSON value at PATH (`a.b`, `a[0]`; `file:NAME` is the size of
//!   `{out}/NAME` in MB) is within T of it, by default half a unit of SHOWN's last digit (the
//!   figure as printed).
//! - `<!-- timing: SHOWN | MACHINE -->` — a wall- or CPU-time figure: machine-dependent, so its
//!   value is not checked; the block (with the paragraph before it) must show it and say on
//!   what it was measured (MACHINE).
//!
//! Every fenced block on any page that is a printed summary table (its first line starts with
//! `scenario `) carries at least one figure mark.

mod common;
use common::{out_dir, repo, rig_cmd, site_pages};
use std::collections::BTreeMap;

#[derive(Debug)]
enum Mark {
    Run { id: String, args: String },
    Figure { id: String, path: String, shown: String, tol: Option<f64>, block: String },
    Timing { shown: String, machine: String, block: String },
}

/// The block a mark on line `i` belongs to: the fenced block ending just above it, or the
/// paragraph or table above it (other marks skipped).
fn block_above(lines: &[&str], i: usize) -> String {
    block_start(lines, i).1
}

/// A timing's block and the paragraph before it (where a printed table's machine is said).
fn timing_block(lines: &[&str], i: usize) -> String {
    let (start, block) = block_start(lines, i);
    let mut k = start;
    while k > 0 && (lines[k - 1].trim().is_empty() || lines[k - 1].trim_start().starts_with("<!--"))
    {
        k -= 1;
    }
    format!("{}\n{block}", block_above(lines, k))
}

/// The first line of the block above line `i`, and the block.
fn block_start(lines: &[&str], i: usize) -> (usize, String) {
    let mut j = i;
    while j > 0 && lines[j - 1].trim_start().starts_with("<!--") {
        j -= 1;
    }
    if j == 0 {
        return (0, String::new());
    }
    let end = j;
    if lines[j - 1].trim_start().starts_with("```") {
        j -= 1;
        while j > 0 && !lines[j - 1].trim_start().starts_with("```") {
            j -= 1;
        }
        let start = j.saturating_sub(1);
        return (start, lines[start..end].join("\n"));
    }
    while j > 0 && !lines[j - 1].trim().is_empty() {
        j -= 1;
    }
    (j, lines[j..end].join("\n"))
}

fn marks(file: &str) -> Vec<Mark> {
    let text = std::fs::read_to_string(repo(file)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(body) =
            line.trim().strip_prefix("<!--").and_then(|l| l.strip_suffix("-->")).map(str::trim)
        else {
            continue;
        };
        let at = format!("{file}:{}", i + 1);
        if let Some(rest) = body.strip_prefix("run:") {
            let (id, args) = rest.split_once('=').unwrap_or_else(|| panic!("{at}: run: ID = ARGS"));
            out.push(Mark::Run { id: id.trim().into(), args: args.trim().into() });
        } else if let Some(rest) = body.strip_prefix("figure:") {
            let (lhs, rhs) =
                rest.split_once('=').unwrap_or_else(|| panic!("{at}: figure: ID PATH = SHOWN"));
            let mut l = lhs.split_whitespace();
            let (id, path) = (l.next().unwrap().to_string(), l.next().unwrap().to_string());
            let mut r = rhs.split_whitespace();
            let shown = r.next().unwrap().to_string();
            let tol = match (r.next(), r.next()) {
                (Some("tol"), Some(t)) => {
                    Some(t.parse().unwrap_or_else(|_| panic!("{at}: tol {t}")))
                }
                (None, _) => None,
                _ => panic!("{at}: figure: ID PATH = SHOWN [tol T]"),
            };
            out.push(Mark::Figure { id, path, shown, tol, block: block_above(&lines, i) });
        } else if let Some(rest) = body.strip_prefix("timing:") {
            let (shown, machine) =
                rest.split_once('|').unwrap_or_else(|| panic!("{at}: timing: SHOWN | MACHINE"));
            out.push(Mark::Timing {
                shown: shown.trim().into(),
                machine: machine.trim().into(),
                block: timing_block(&lines, i),
            });
        }
    }
    out
}

/// A figure as printed and half a unit of its last digit.
fn printed(shown: &str) -> (f64, f64) {
    let t = shown.replace('−', "-");
    let v: f64 = t.parse().unwrap_or_else(|_| panic!("figure {shown:?} is not a number"));
    let (mantissa, exp) = match t.split_once(['e', 'E']) {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().unwrap()),
        None => (t.clone(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    (v, 0.5 * 10f64.powi(exp - decimals))
}

/// The value at `a.b[0].c` of a JSON document. A key may hold dots itself (a sweep's column
/// `analytic.drift_deg_per_h` in `statistics`): the longest key that leads to a value wins.
fn at<'a>(v: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    walk(v, &path.split('.').collect::<Vec<_>>())
}

fn walk<'a>(v: &'a serde_json::Value, parts: &[&str]) -> Option<&'a serde_json::Value> {
    if parts.is_empty() {
        return Some(v);
    }
    (1..=parts.len()).rev().find_map(|n| {
        let joined = parts[..n].join(".");
        let (key, index) = match joined.split_once('[') {
            Some((k, i)) => (k, Some(i.trim_end_matches(']').parse::<usize>().ok()?)),
            None => (joined.as_str(), None),
        };
        let mut here = v;
        if !key.is_empty() {
            here = here.get(key)?;
        }
        if let Some(i) = index {
            here = here.get(i)?;
        }
        walk(here, &parts[n..])
    })
}

struct Done {
    json: serde_json::Value,
    out: std::path::PathBuf,
}

fn run(id: &str, args: &str) -> Done {
    let out = out_dir(&format!("readme-figures-{id}"));
    let argv: Vec<String> =
        args.split_whitespace().map(|a| a.replace("{out}", out.to_str().unwrap())).collect();
    let o = rig_cmd().current_dir(repo("")).args(&argv).output().expect("rig starts");
    assert!(
        o.status.success(),
        "rig {args}: exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    let json = serde_json::from_slice(&o.stdout)
        .or_else(|_| {
            std::fs::read_to_string(out.join("sweep.json"))
                .map_err(|e| e.to_string())
                .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        })
        .unwrap_or_else(|e| panic!("rig {args}: no JSON on stdout nor in sweep.json: {e}"));
    Done { json, out }
}

/// Minus signs as ASCII and line breaks as spaces, so a figure or machine statement split over
/// two lines is found.
fn normalise(s: &str) -> String {
    s.replace('−', "-").split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Each marked figure is what its command prints now, each timing says on what machine it
/// was measured, and every printed table on every page of the site is marked.
#[test]
fn readme_figures_are_what_the_commands_print() {
    let mut all: Vec<(String, Mark)> = Vec::new();
    let files = site_pages();
    for f in &files {
        all.extend(marks(f).into_iter().map(|m| (f.clone(), m)));
    }
    let runs: Vec<(String, String)> = all
        .iter()
        .filter_map(|(_, m)| match m {
            Mark::Run { id, args } => Some((id.clone(), args.clone())),
            _ => None,
        })
        .collect();
    // Two at a time: this machine has two cores.
    let mut done: BTreeMap<String, Done> = BTreeMap::new();
    for pair in runs.chunks(2) {
        let handles: Vec<_> = pair
            .iter()
            .cloned()
            .map(|(id, args)| std::thread::spawn(move || (id.clone(), run(&id, &args))))
            .collect();
        for h in handles {
            let (id, d) = h.join().unwrap();
            assert!(done.insert(id.clone(), d).is_none(), "run {id} declared twice");
        }
    }
    let mut problems = Vec::new();
    let (mut figures, mut timings) = (0, 0);
    for (file, m) in &all {
        match m {
            Mark::Run { .. } => {}
            Mark::Figure { id, path, shown, tol, block } => {
                figures += 1;
                let what = format!("{file}: {id} {path} = {shown}");
                if !normalise(block).contains(&normalise(shown)) {
                    problems.push(format!("{what}: the block above does not show {shown}"));
                    continue;
                }
                let Some(d) = done.get(id) else {
                    problems.push(format!("{what}: no run {id}"));
                    continue;
                };
                let got = match path.strip_prefix("file:") {
                    Some(name) => {
                        std::fs::metadata(d.out.join(name)).ok().map(|m| m.len() as f64 / 1e6)
                    }
                    None => at(&d.json, path).and_then(|v| v.as_f64()),
                };
                let (want, half_digit) = printed(shown);
                match got {
                    Some(g) if (g - want).abs() <= tol.unwrap_or(half_digit) => {}
                    g => problems.push(format!(
                        "{what}: the command gives {g:?} (tolerance {})",
                        tol.unwrap_or(half_digit)
                    )),
                }
            }
            Mark::Timing { shown, machine, block } => {
                timings += 1;
                for s in [shown, machine] {
                    if !normalise(block).contains(&normalise(s)) {
                        problems.push(format!(
                            "{file}: timing {shown:?}: the block above does not say {s:?}"
                        ));
                    }
                }
            }
        }
    }
    // Every printed summary table on every page carries a figure mark.
    for f in &files {
        problems.extend(unmarked_tables(f));
    }
    assert!(problems.is_empty(), "{} problems:\n{}", problems.len(), problems.join("\n"));
    assert!(figures >= 30 && timings >= 3, "{figures} figures, {timings} timings checked");
}

/// The printed summary tables (fenced blocks whose first line starts with `scenario `) of a
/// page that carry no figure mark, as `file:line` problems.
fn unmarked_tables(file: &str) -> Vec<String> {
    let text = std::fs::read_to_string(repo(file)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut problems = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim_start().starts_with("```") {
            let start = i;
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                i += 1;
            }
            if lines.get(start + 1).is_some_and(|l| l.starts_with("scenario ")) {
                let marked = lines[(i + 1).min(lines.len())..]
                    .iter()
                    .take_while(|l| l.trim_start().starts_with("<!--"))
                    .any(|l| l.contains("figure:"));
                if !marked {
                    problems
                        .push(format!("{file}:{}: a printed table with no figure mark", start + 1));
                }
            }
        }
        i += 1;
    }
    problems
}

/// The check for unmarked tables finds one on a page and passes a marked one.
#[test]
fn an_unmarked_printed_table_is_found() {
    let dir = out_dir("readme-figures-unmarked");
    let page = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text).unwrap();
        dir.join(name).strip_prefix(repo("")).unwrap().display().to_string()
    };
    let table =
        "```\nscenario  paper-positional-phase0  (mode positional)\ndrift (deg/h) -5.2124\n```\n";
    let bare = page("bare.md", &format!("text\n\n{table}\nmore\n"));
    let marked =
        page("marked.md", &format!("{table}<!-- figure: pos drift_deg_per_h = -5.2124 -->\n"));
    assert_eq!(
        unmarked_tables(&bare),
        vec![format!("{bare}:3: a printed table with no figure mark")]
    );
    assert!(unmarked_tables(&marked).is_empty());
}
