//! A sweep continued and joined: the finished points an earlier run of it keeps (`--resume`),
//! shards merged into one result (the same bits as one run), and what tells two sweeps apart.

use crate::base::error::RigError;
use crate::tools::sweep::SweepResult;
use crate::tools::sweep::row::{Row, is_done};
use crate::tools::sweep::spec::SweepSpec;
use crate::tools::sweep::stats::statistics;

/// The finished rows of an earlier run of the sweep `spec` continues (`--resume`): the same base
/// scenario, `--set` and swept keys, with the values the same or extended (more values, or
/// others: a finished point keeps its row when its values are a point of `spec`, renumbered to
/// that point). Returns the rows and how many finished rows fell outside the new grid; `Err`
/// says why `old` is another sweep.
pub fn carry_over(old: &SweepResult, spec: &SweepSpec) -> Result<(Vec<Row>, usize), String> {
    // The same sweep but for the values: compare with the new one given the old values.
    let mut same = spec.result(old.scenario.clone(), Vec::new(), true);
    let keys = |r: &SweepResult| r.params.iter().map(|p| p.key.clone()).collect::<Vec<_>>();
    if keys(old) != keys(&same) {
        return Err(difference(old, &same).unwrap_or_else(|| "the swept keys differ".into()));
    }
    same.params = old.params.clone();
    same.total_points = old.total_points;
    if let Some(why) = difference(old, &same) {
        return Err(why);
    }
    let index: std::collections::HashMap<Vec<String>, usize> =
        (0..spec.len()).map(|i| (spec.point(i), i)).collect();
    let done: Vec<&Row> = old.rows.iter().filter(|r| is_done(r)).collect();
    let kept: Vec<Row> = done
        .iter()
        .filter_map(|r| index.get(&r.values).map(|&i| Row { index: i, ..(*r).clone() }))
        .collect();
    let dropped = done.len() - kept.len();
    Ok((kept, dropped))
}

/// Joins the `sweep.json` of shard directories (each named, for messages, by `parts[i].0`):
/// [`SweepResult::merge_checked`], with the refusals naming the directories that hold different
/// sweeps or the same point.
pub fn merge_named(
    parts: Vec<(String, SweepResult)>,
    allow_partial: bool,
) -> Result<SweepResult, RigError> {
    let Some((first_name, first)) = parts.first() else {
        return Err(RigError::input("sweep merge: no results given"));
    };
    for (name, p) in &parts[1..] {
        if let Some(why) = difference(first, p) {
            return Err(RigError::input(format!(
                "sweep merge: {first_name} and {name} hold different sweeps: {why}"
            )));
        }
    }
    let mut seen: std::collections::BTreeMap<usize, &str> = std::collections::BTreeMap::new();
    for (name, p) in &parts {
        for r in &p.rows {
            if let Some(prev) = seen.insert(r.index, name) {
                let how = if prev == name {
                    format!("twice in {name}")
                } else {
                    format!("in both {prev} and {name}")
                };
                return Err(RigError::input(format!(
                    "sweep merge: point {} ({}) is {how}: a directory given twice, or shards of different --shard splits?",
                    r.index,
                    r.values.join(", ")
                )));
            }
        }
    }
    SweepResult::merge_checked(parts.into_iter().map(|(_, p)| p).collect(), allow_partial)
}

/// Indices `0..total` missing from `rows` (or not done), as compact ranges: `3, 5-8`.
pub fn missing_points(rows: &[Row], total: usize) -> Vec<usize> {
    let done: std::collections::BTreeSet<usize> =
        rows.iter().filter(|r| is_done(r)).map(|r| r.index).collect();
    (0..total).filter(|i| !done.contains(i)).collect()
}

/// `[0, 1, 2, 5, 7, 8]` → `0-2, 5, 7-8`.
pub fn ranges(indices: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let mut j = i;
        while j + 1 < indices.len() && indices[j + 1] == indices[j] + 1 {
            j += 1;
        }
        out.push(if j > i {
            format!("{}-{}", indices[i], indices[j])
        } else {
            format!("{}", indices[i])
        });
        i = j + 1;
    }
    out.join(", ")
}

/// Why two sweeps' descriptions differ: the key or value that does, or `None` if they match.
pub fn difference(a: &SweepResult, b: &SweepResult) -> Option<String> {
    if a.params.len() != b.params.len() {
        return Some(format!("{} swept parameters vs {}", a.params.len(), b.params.len()));
    }
    for (k, (p, q)) in a.params.iter().zip(&b.params).enumerate() {
        if p.key != q.key {
            return Some(format!("parameter {}: --param {} vs --param {}", k + 1, p.key, q.key));
        }
        if p.values != q.values {
            let at = p.values.iter().zip(&q.values).position(|(x, y)| x != y);
            return Some(match at {
                Some(i) => format!(
                    "--values of {}: value {i} is {} vs {}",
                    p.key, p.values[i], q.values[i]
                ),
                None => format!(
                    "--values of {}: {} values vs {}",
                    p.key,
                    p.values.len(),
                    q.values.len()
                ),
            });
        }
    }
    if a.base_sets != b.base_sets {
        let only = |x: &[String], y: &[String]| {
            x.iter().filter(|s| !y.contains(s)).cloned().collect::<Vec<_>>().join(" ")
        };
        return Some(format!(
            "--set differs: [{}] vs [{}]",
            only(&a.base_sets, &b.base_sets),
            only(&b.base_sets, &a.base_sets)
        ));
    }
    if a.base_toml != b.base_toml {
        let (la, lb): (Vec<&str>, Vec<&str>) =
            (a.base_toml.lines().collect(), b.base_toml.lines().collect());
        let n = (0..la.len().max(lb.len())).find(|&i| la.get(i) != lb.get(i)).unwrap_or(0);
        return Some(format!(
            "base scenario differs at line {}: {:?} vs {:?}",
            n + 1,
            la.get(n).copied().unwrap_or("(end of file)"),
            lb.get(n).copied().unwrap_or("(end of file)")
        ));
    }
    (a.total_points != b.total_points)
        .then(|| format!("total_points {} vs {}", a.total_points, b.total_points))
}

impl SweepResult {
    /// Joins shard results of the same sweep; rows sorted by index. Refuses results of
    /// different sweeps (naming what differs), a point given twice, and (unless
    /// `allow_partial`) missing or unfinished points, naming their indices.
    pub fn merge_checked(
        parts: Vec<SweepResult>,
        allow_partial: bool,
    ) -> Result<SweepResult, RigError> {
        let mut it = parts.into_iter();
        let mut all = it.next().ok_or_else(|| RigError::input("sweep merge: no results given"))?;
        for p in it {
            if let Some(why) = difference(&all, &p) {
                return Err(RigError::input(format!(
                    "sweep merge: results of different sweeps ({} vs {}): {why}",
                    all.scenario, p.scenario
                )));
            }
            all.rows.extend(p.rows);
        }
        all.rows.sort_by_key(|r| r.index);
        for w in all.rows.windows(2) {
            if w[0].index == w[1].index {
                return Err(RigError::input(format!(
                    "sweep merge: point {} appears twice",
                    w[0].index
                )));
            }
        }
        let missing = missing_points(&all.rows, all.total_points);
        if !missing.is_empty() && !allow_partial {
            return Err(RigError::input(format!(
                "sweep merge: {} of {} points missing or unfinished: {} (a shard left out or interrupted? \
                 run it, or `rig sweep --resume` it, or merge with --allow-partial)",
                missing.len(),
                all.total_points,
                ranges(&missing)
            )));
        }
        all.partial = !missing.is_empty();
        all.statistics = statistics(&all.rows);
        Ok(all)
    }

    /// [`Self::merge_checked`] allowing missing points.
    pub fn merge(parts: Vec<SweepResult>) -> Result<SweepResult, RigError> {
        Self::merge_checked(parts, true)
    }
}
