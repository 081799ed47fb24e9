//! Parameter sweeps: one or two scenario keys over lists of values, every point run with the
//! multibody model, the simplified equations and the closed form; parallel on threads (each
//! point its own MuJoCo model and data), shardable across a cluster, mergeable.
//!
//! Results depend only on the points, never on `--jobs` or the shard: rows are keyed by the
//! point's index in the full grid (first parameter outermost).

use crate::base::error::RigError;
use crate::base::monitor::Monitor;
use crate::config::scenario::Scenario;
use crate::instrument::{part, parts};
use crate::instruments::directional_gyro::compare;
use crate::instruments::directional_gyro::pipeline::{self, RunOptions};
use crate::instruments::gyrocompass::config::Instrument;
use crate::output::files::write_atomic;
use crate::output::plot::{self, PALETTE, Series, Style};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// One swept key and its values (as TOML literals, e.g. `15`, `"pendulum"`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Param {
    pub key: String,
    pub values: Vec<String>,
}

impl Param {
    /// Numeric values, when every value is a number.
    pub fn numeric(&self) -> Option<Vec<f64>> {
        self.values.iter().map(|v| v.parse::<f64>().ok()).collect()
    }
}

/// `start:stop:step` (inclusive of stop within 1e-9 of a step) or a comma list.
pub fn parse_values(key: &str, spec: &str) -> Result<Vec<String>, RigError> {
    let bad = |why: String| RigError::input(format!("--values {spec:?} for {key}: {why}"));
    let parts: Vec<&str> = spec.split(':').collect();
    if parts.len() == 3 {
        let num =
            |s: &str| s.trim().parse::<f64>().map_err(|_| bad(format!("{s:?} is not a number")));
        let (a, b, step) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if !(a.is_finite() && b.is_finite() && step.is_finite()) || step == 0.0 {
            return Err(bad("expected start:stop:step with finite numbers and a step ≠ 0".into()));
        }
        // The range runs from start to stop, up or down (180:0:45 = 180, 135, …, 0): the
        // step's sign is not needed to say which way.
        let step = if b < a { -step.abs() } else { step.abs() };
        let n = ((b - a) / step + 1e-9).floor() as usize;
        if n > 100_000 {
            return Err(bad(format!("{} points is more than 100000", n + 1)));
        }
        // Values are formatted exactly (shortest round-trip) so rows are reproducible.
        return Ok((0..=n).map(|i| format!("{}", a + i as f64 * step)).collect());
    }
    if parts.len() != 1 {
        return Err(bad("expected start:stop:step or a comma list".into()));
    }
    let vals: Vec<String> = spec.split(',').map(|v| v.trim().to_string()).collect();
    if vals.iter().any(|v| v.is_empty()) {
        return Err(bad("empty value in the list".into()));
    }
    Ok(vals)
}

/// One point's results.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Row {
    pub index: usize,
    pub values: Vec<String>,
    /// `ok`, `diverged at T s: …`, or `error: …`.
    pub status: String,
    pub drift_multibody_deg_per_h: Option<f64>,
    pub drift_simplified_deg_per_h: Option<f64>,
    pub drift_closed_form_deg_per_h: Option<f64>,
    pub tilt_multibody_deg: Option<f64>,
    pub tilt_simplified_deg: Option<f64>,
    pub tilt_closed_form_deg: Option<f64>,
    pub azimuth_swing_multibody_deg: Option<f64>,
    /// The vehicle's longest turn (summary `turn`): the multibody drift over its steady part
    /// and the steady-turn closed form; absent unless the scenario turns (and then the CSV
    /// has the two columns).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_drift_multibody_deg_per_h: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_drift_closed_form_deg_per_h: Option<f64>,
    /// The summary's other headline numbers, multibody and closed form (`rig run`'s table):
    /// mean tilt, the gimbal error's mean and amplitude, the velocity read-out (integral
    /// modes). Absent in a `sweep.json` of an older rig.
    #[serde(default)]
    pub tilt_mean_multibody_deg: Option<f64>,
    #[serde(default)]
    pub tilt_mean_closed_form_deg: Option<f64>,
    #[serde(default)]
    pub gimbal_error_mean_multibody_deg: Option<f64>,
    #[serde(default)]
    pub gimbal_error_mean_closed_form_deg: Option<f64>,
    #[serde(default)]
    pub gimbal_error_amplitude_multibody_deg: Option<f64>,
    #[serde(default)]
    pub gimbal_error_amplitude_closed_form_deg: Option<f64>,
    #[serde(default)]
    pub velocity_estimate_multibody_m_s: Option<f64>,
    #[serde(default)]
    pub velocity_estimate_closed_form_m_s: Option<f64>,
    pub steps: u64,
    pub wall_time_s: f64,
    /// The run's warnings (its quality flags and MuJoCo's), as `rig run` prints them; empty
    /// when all is well.
    #[serde(default)]
    pub warnings: Vec<String>,
    /// An instrument's own columns (`instrument::part::Part::sweep_columns`, e.g. the
    /// gyro-compass's `heading_error_deg`, `analytic.heading_error_deg`), by name; the values
    /// the point has. Absent for the directional gyro, whose columns are the fields above.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub columns: BTreeMap<String, f64>,
}

/// A whole sweep (or a shard of one).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepResult {
    pub scenario: String,
    /// The base scenario's TOML text and the `--set` overrides applied to every point.
    pub base_toml: String,
    pub base_sets: Vec<String>,
    pub params: Vec<Param>,
    /// Total points in the full grid (all shards).
    pub total_points: usize,
    pub rows: Vec<Row>,
    /// Not every point asked for has finished (interrupted, or a merge with
    /// `--allow-partial`): rows with status `ok` or `diverged …` are done, the rest are not.
    #[serde(default)]
    pub partial: bool,
    /// Per output over the rows with status `ok` (e.g. `drift_multibody_deg_per_h`): mean,
    /// sample standard deviation and the Student-t 95% interval of the mean. Recomputed from
    /// the rows by [`SweepResult::merge`], in index order, so a merged sweep carries the same
    /// bits as one run in a single process.
    #[serde(default)]
    pub statistics: BTreeMap<String, Statistic>,
    /// The base scenario's instrument (absent: the directional gyro): which columns the rows
    /// have (`instrument::part`).
    #[serde(default, skip_serializing_if = "Instrument::is_default")]
    pub instrument: Instrument,
}

/// Sample statistics of one output over the points of a sweep.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Statistic {
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1); `None` for a single point.
    pub std: Option<f64>,
    /// 95% confidence interval of the mean, `mean ∓ t₀.₉₇₅(n−1)·std/√n` (Student-t: the points
    /// are independent draws, e.g. over `motion.seed`, of an output with unknown variance);
    /// `None` for a single point.
    pub ci95: Option<[f64; 2]>,
    pub n: usize,
}

impl Statistic {
    /// Statistics of `values` in the order given (sums run in that order), `None` when empty.
    pub fn of(values: &[f64]) -> Option<Statistic> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        if n == 1 {
            return Some(Statistic { mean, std: None, ci95: None, n });
        }
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let std = var.sqrt();
        let half = student_t_quantile(0.975, (n - 1) as f64) * std / (n as f64).sqrt();
        Some(Statistic { mean, std: Some(std), ci95: Some([mean - half, mean + half]), n })
    }
}

/// One number of a row, absent when the point has none.
pub type RowValue = fn(&Row) -> Option<f64>;

/// The outputs of a row that get statistics, by their CSV/JSON names.
pub const OUTPUTS: [(&str, RowValue); 17] = [
    ("drift_multibody_deg_per_h", |r| r.drift_multibody_deg_per_h),
    ("drift_simplified_deg_per_h", |r| r.drift_simplified_deg_per_h),
    ("drift_closed_form_deg_per_h", |r| r.drift_closed_form_deg_per_h),
    ("tilt_multibody_deg", |r| r.tilt_multibody_deg),
    ("tilt_simplified_deg", |r| r.tilt_simplified_deg),
    ("tilt_closed_form_deg", |r| r.tilt_closed_form_deg),
    ("azimuth_swing_multibody_deg", |r| r.azimuth_swing_multibody_deg),
    ("turn_drift_multibody_deg_per_h", |r| r.turn_drift_multibody_deg_per_h),
    ("turn_drift_closed_form_deg_per_h", |r| r.turn_drift_closed_form_deg_per_h),
    ("tilt_mean_multibody_deg", |r| r.tilt_mean_multibody_deg),
    ("tilt_mean_closed_form_deg", |r| r.tilt_mean_closed_form_deg),
    ("gimbal_error_mean_multibody_deg", |r| r.gimbal_error_mean_multibody_deg),
    ("gimbal_error_mean_closed_form_deg", |r| r.gimbal_error_mean_closed_form_deg),
    ("gimbal_error_amplitude_multibody_deg", |r| r.gimbal_error_amplitude_multibody_deg),
    ("gimbal_error_amplitude_closed_form_deg", |r| r.gimbal_error_amplitude_closed_form_deg),
    ("velocity_estimate_multibody_m_s", |r| r.velocity_estimate_multibody_m_s),
    ("velocity_estimate_closed_form_m_s", |r| r.velocity_estimate_closed_form_m_s),
];

/// Statistics of every output over the `ok` rows, in the rows' order: the row's own
/// ([`OUTPUTS`]) and an instrument's columns ([`Row::columns`]).
pub fn statistics(rows: &[Row]) -> BTreeMap<String, Statistic> {
    let of = |get: &dyn Fn(&Row) -> Option<f64>| -> Option<Statistic> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.status == "ok")
            .filter_map(get)
            .filter(|x| x.is_finite())
            .collect();
        Statistic::of(&v)
    };
    let mut out: BTreeMap<String, Statistic> =
        OUTPUTS.iter().filter_map(|(name, get)| Some((name.to_string(), of(get)?))).collect();
    let names: std::collections::BTreeSet<&String> =
        rows.iter().flat_map(|r| r.columns.keys()).collect();
    for name in names {
        if let Some(st) = of(&|r: &Row| r.columns.get(name).copied()) {
            out.insert(name.clone(), st);
        }
    }
    out
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms: relative error < 1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    for (k, c) in C.iter().enumerate().skip(1) {
        a += c / (x + k as f64);
    }
    let t = x + 7.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularised incomplete beta I_x(a, b) by its continued fraction (modified Lentz).
fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    // The fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise.
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(1.0 - x, b, a);
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp() / a;
    let tiny = 1e-300;
    let (mut c, mut d) = (1.0, 1.0 - (a + b) * x / (a + 1.0));
    d = if d.abs() < tiny { tiny } else { d };
    d = 1.0 / d;
    let mut f = d;
    for m in 1..500 {
        let m = m as f64;
        for num in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + num * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = 1.0 + num / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            f *= c * d;
        }
        if (c * d - 1.0).abs() < 1e-16 {
            break;
        }
    }
    front * f
}

/// Student-t distribution function with `nu` degrees of freedom.
fn student_t_cdf(t: f64, nu: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(nu / (nu + t * t), 0.5 * nu, 0.5);
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The `p` quantile (0.5 < p < 1) of Student's t with `nu` degrees of freedom, by bisection
/// of the distribution function to 1e-12 relative.
pub fn student_t_quantile(p: f64, nu: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, nu) < p {
        hi *= 2.0;
    }
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, nu) < p { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// What to sweep.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub base_toml: String,
    pub origin: String,
    pub base_sets: Vec<String>,
    pub params: Vec<Param>,
}

impl SweepSpec {
    /// Number of points of the full grid.
    pub fn len(&self) -> usize {
        self.params.iter().map(|p| p.values.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Values of point `index` (first parameter outermost).
    pub fn point(&self, mut index: usize) -> Vec<String> {
        let mut out = vec![String::new(); self.params.len()];
        for (k, p) in self.params.iter().enumerate().rev() {
            out[k] = p.values[index % p.values.len()].clone();
            index /= p.values.len();
        }
        out
    }

    /// The scenario of a point.
    pub fn scenario(&self, values: &[String]) -> Result<Scenario, RigError> {
        let mut sets = self.base_sets.clone();
        sets.extend(self.params.iter().zip(values).map(|(p, v)| format!("{}={v}", p.key)));
        let mut s = Scenario::from_toml(&self.base_toml, &self.origin, &sets)?;
        // The origin is the base scenario's file: a model path in it is relative to it (a
        // built-in model's name is not a path).
        if !s
            .sim
            .model_path
            .as_deref()
            .is_some_and(|m| m.starts_with(crate::config::builtin::PREFIX))
        {
            s.resolve_model_path(std::path::Path::new(&self.origin), &sets);
        }
        Ok(s)
    }

    /// The base scenario's instrument (the directional gyro when the base does not load:
    /// [`Self::check`] refuses that).
    pub fn instrument(&self) -> Instrument {
        Scenario::from_toml(&self.base_toml, &self.origin, &self.base_sets)
            .map(|s| s.instrument)
            .unwrap_or_default()
    }

    /// A result of this sweep holding `rows`.
    pub fn result(&self, scenario: String, rows: Vec<Row>, partial: bool) -> SweepResult {
        SweepResult {
            instrument: self.instrument(),
            scenario,
            base_toml: self.base_toml.clone(),
            base_sets: self.base_sets.clone(),
            params: self.params.clone(),
            total_points: self.len(),
            statistics: statistics(&rows),
            rows,
            partial,
        }
    }

    /// Checks the base scenario and every point's scenario (bad input: exit 2).
    pub fn check(&self) -> Result<Scenario, RigError> {
        if self.params.is_empty() || self.params.len() > 2 {
            return Err(RigError::input(
                "sweep: give one or two --param KEY --values VALUES pairs",
            ));
        }
        let base = Scenario::from_toml(&self.base_toml, &self.origin, &self.base_sets)?;
        // Every point, before any is computed: a bad value is bad input (exit 2), not a
        // failed row found hours later.
        for index in 0..self.len() {
            self.scenario(&self.point(index)).map_err(|e| match e {
                RigError::Input(m) => RigError::input(format!(
                    "sweep point {index} ({}): {m}",
                    self.point(index).join(", ")
                )),
                other => other,
            })?;
        }
        Ok(base)
    }
}

fn run_point(
    spec: &SweepSpec,
    index: usize,
    record_dir: Option<&Path>,
    monitor: Option<&Arc<Monitor>>,
) -> Row {
    let values = spec.point(index);
    let mut row = Row { index, values: values.clone(), status: "ok".into(), ..Row::default() };
    let mut sc = match spec.scenario(&values) {
        Ok(s) => s,
        Err(e) => {
            row.status = format!("error: {e}");
            return row;
        }
    };
    sc.name = format!("{}-p{index:04}", sc.name);
    if sc.instrument != Instrument::DirectionalGyro {
        return part_point(spec, row, &sc, (record_dir, monitor));
    }
    let cf = compare::closed_form(&sc);
    let ode = compare::simplified_row(&sc);
    row.drift_closed_form_deg_per_h = cf.drift_deg_per_h;
    row.tilt_closed_form_deg = cf.tilt_amplitude_deg;
    row.drift_simplified_deg_per_h = ode.drift_deg_per_h;
    row.tilt_simplified_deg = ode.tilt_amplitude_deg;
    let opts = point_options(spec, &values, record_dir, monitor);
    match pipeline::run(&sc, &opts) {
        Ok(out) => {
            let s = out.summary;
            row.drift_multibody_deg_per_h = s.drift_deg_per_h;
            row.tilt_multibody_deg = s.tilt_amplitude_deg;
            row.azimuth_swing_multibody_deg = s.azimuth_swing_deg;
            let finite = |x: f64| x.is_finite().then_some(x);
            row.tilt_mean_multibody_deg = s.tilt_mean_deg;
            row.tilt_mean_closed_form_deg = s.analytic.tilt_mean_deg;
            row.gimbal_error_mean_multibody_deg = s.gimbal_error_mean_deg;
            row.gimbal_error_mean_closed_form_deg = finite(s.analytic.gimbal_error_mean_deg);
            row.gimbal_error_amplitude_multibody_deg = s.gimbal_error_amplitude_deg;
            row.gimbal_error_amplitude_closed_form_deg =
                finite(s.analytic.gimbal_error_amplitude_deg);
            row.velocity_estimate_multibody_m_s = s.velocity_estimate_m_s;
            row.velocity_estimate_closed_form_m_s = s.analytic.velocity_estimate_m_s;
            row.warnings = s.warnings.clone();
            if let Some(t) = &s.turn {
                row.turn_drift_multibody_deg_per_h = t.drift_deg_per_h;
                row.turn_drift_closed_form_deg_per_h = t.analytic.drift_deg_per_h;
            }
            row.steps = s.steps;
            row.wall_time_s = s.wall_time_s;
            row.status = run_status(&s);
        }
        Err(e) => row.status = format!("error: {e}"),
    }
    row
}

/// How a point's run is asked for: its provenance (the sweep's origin and the point's
/// overrides) and where it writes. The sweep itself refuses to replace a different sweep's
/// results, so a point may replace its own files in points/.
fn point_options(
    spec: &SweepSpec,
    values: &[String],
    record_dir: Option<&Path>,
    monitor: Option<&Arc<Monitor>>,
) -> RunOptions {
    let invocation = pipeline::Invocation {
        origin: Some(spec.origin.clone()),
        overrides: spec
            .base_sets
            .iter()
            .cloned()
            .chain(spec.params.iter().zip(values).map(|(p, v)| format!("{}={v}", p.key)))
            .collect(),
        overwrite: true,
    };
    RunOptions {
        out_dir: record_dir.map(Path::to_path_buf),
        record: record_dir.is_some(),
        invocation,
        monitor: monitor.cloned(),
        ..RunOptions::default()
    }
}

/// The status of a point whose run ended: `ok`, diverged or interrupted.
fn run_status(s: &crate::instruments::directional_gyro::summary::Summary) -> String {
    if s.diverged {
        format!(
            "diverged at {} s: {}",
            s.diverged_at_s.unwrap_or(f64::NAN),
            s.divergence_reason.clone().unwrap_or_default()
        )
    } else if s.interrupted {
        format!("{INTERRUPTED} at {} s", s.sim_time_s)
    } else {
        "ok".into()
    }
}

/// A point of an instrument with its own columns (the gyro-compass): the run's summary fields
/// its part names, the closed forms from the same summary, and `simplified.NAME` from its
/// small-angle equations integrated on the same trajectory.
fn part_point(
    spec: &SweepSpec,
    mut row: Row,
    sc: &Scenario,
    (record_dir, monitor): (Option<&Path>, Option<&Arc<Monitor>>),
) -> Row {
    let p = parts::of(sc.instrument);
    // The simplified model's fields by the summary's names (none when it cannot be set up:
    // the run below says why).
    let simplified = crate::instruments::gyrocompass::part::simplified(sc)
        .map(|m| serde_json::to_value(m).expect("fields serialise"))
        .unwrap_or_default();
    match pipeline::run(sc, &point_options(spec, &row.values, record_dir, monitor)) {
        Ok(out) => {
            let s = out.summary;
            let json = serde_json::to_value(&s).expect("summary serialises");
            for name in p.sweep_columns {
                let value = match name.strip_prefix("simplified.") {
                    Some(f) => part::field(&simplified, f),
                    None => part::field(&json, name),
                };
                if let Some(v) = value {
                    row.columns.insert(name.to_string(), v);
                }
            }
            row.warnings = s.warnings.clone();
            row.steps = s.steps;
            row.wall_time_s = s.wall_time_s;
            row.status = run_status(&s);
        }
        Err(e) => row.status = format!("error: {e}"),
    }
    row
}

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

/// Status of a point stopped by SIGINT/SIGTERM (its numbers are partial: not done).
pub const INTERRUPTED: &str = "interrupted";

/// Whether a row is finished work: `ok` or diverged (a divergence is a result); interrupted
/// and failed points are run again by `--resume`.
pub fn is_done(row: &Row) -> bool {
    row.status == "ok" || row.status.starts_with("diverged")
}

/// How to run a sweep (not what: that is the [`SweepSpec`]).
#[derive(Debug, Clone, Default)]
pub struct Settings<'a> {
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// `(i, n)`: every n-th point starting at i−1; all when `None`.
    pub shard: Option<(usize, usize)>,
    /// Write each point's recording and summary here.
    pub record_dir: Option<&'a Path>,
    pub progress: bool,
    /// Rows already done (`--resume`): kept, their points not run again.
    pub done: Vec<Row>,
    /// Write `sweep.csv` and `sweep.json` here as points finish (at most every
    /// [`CHECKPOINT_EVERY_S`]), so a killed sweep keeps its finished points.
    pub checkpoint: Option<&'a Path>,
    /// Watched by the caller ([`Monitor`]): a stop request acts as SIGINT does (no new point
    /// starts, running points stop and are kept as interrupted); the progress count is the
    /// number of finished points.
    pub monitor: Option<Arc<Monitor>>,
}

/// Least interval between checkpoint writes (s of wall time).
pub const CHECKPOINT_EVERY_S: f64 = 2.0;

/// Runs the points of `shard` (`(i, n)`: every n-th point starting at i−1; all when `None`)
/// on `jobs` threads.
pub fn run(
    spec: &SweepSpec,
    jobs: usize,
    shard: Option<(usize, usize)>,
    record_dir: Option<&Path>,
    progress: bool,
) -> SweepResult {
    run_with(spec, &Settings { jobs, shard, record_dir, progress, ..Settings::default() })
}

/// Runs the points of the shard not already done, on threads. On SIGINT/SIGTERM
/// ([`crate::base::interrupt`]) no new point starts, running points stop at their next
/// observation and are kept with status `interrupted at T s`; the result is `partial`.
pub fn run_with(spec: &SweepSpec, set: &Settings) -> SweepResult {
    let base = Scenario::from_toml(&spec.base_toml, &spec.origin, &spec.base_sets)
        .map(|s| s.name)
        .unwrap_or_default();
    let done: std::collections::BTreeMap<usize, Row> =
        set.done.iter().filter(|r| is_done(r)).map(|r| (r.index, r.clone())).collect();
    let indices: Vec<usize> = (0..spec.len())
        .filter(|i| match set.shard {
            Some((k, n)) => i % n == k - 1,
            None => true,
        })
        .filter(|i| !done.contains_key(i))
        .collect();
    let rows = Mutex::new(vec![None; indices.len()]);
    let last_checkpoint = Mutex::new(std::time::Instant::now());
    let bar = crate::output::progress::progress_bar(indices.len() as u64, "points", set.progress);
    let collect = |rows: &[Option<Row>]| -> SweepResult {
        let mut all: Vec<Row> =
            done.values().cloned().chain(rows.iter().flatten().cloned()).collect();
        all.sort_by_key(|r| r.index);
        let partial = rows.iter().any(|r| r.as_ref().is_none_or(|r| !is_done(r)));
        spec.result(base.clone(), all, partial)
    };
    crate::tools::pool::run_queue(
        indices.len(),
        set.jobs,
        || set.monitor.as_ref().is_some_and(|m| m.stop_requested()),
        |k| run_point(spec, indices[k], set.record_dir, set.monitor.as_ref()),
        |k, row| {
            if let Some(m) = &set.monitor {
                m.add_progress(1);
            }
            let mut guard = rows.lock().expect("no panics while holding the lock");
            guard[k] = Some(row);
            if let Some(dir) = set.checkpoint {
                let mut last = last_checkpoint.lock().expect("no panics while holding the lock");
                if last.elapsed().as_secs_f64() >= CHECKPOINT_EVERY_S {
                    // Best effort: the final write reports errors.
                    let _ = collect(&guard).write_tables(dir);
                    *last = std::time::Instant::now();
                }
            }
            drop(guard);
            if let Some(b) = &bar {
                b.inc(1);
            }
        },
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    collect(&rows.into_inner().expect("lock"))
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

/// One heat map of a grid: its file's suffix, what it shows, its colour bar's label, its scale
/// and its values.
type HeatMap<'a> = (&'a str, String, &'a str, plot::HeatScale, Vec<Vec<f64>>);

/// What a sweep plots of its headline number: the files' stem, the label and unit, the
/// simplified model's name, the closed form at a scenario (the dense curve), and the row's
/// multibody, simplified and closed-form values.
struct Headline<'a> {
    stem: &'a str,
    label: &'a str,
    unit: &'a str,
    simplified_label: &'a str,
    closed_form_at: &'a dyn Fn(&Scenario) -> Option<f64>,
    multibody: &'a dyn Fn(&Row) -> Option<f64>,
    simplified: &'a dyn Fn(&Row) -> Option<f64>,
    closed_form: &'a dyn Fn(&Row) -> Option<f64>,
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl SweepResult {
    /// `sweep.csv`: one row per point.
    pub fn csv(&self) -> String {
        let columns = parts::of(self.instrument).sweep_columns;
        if !columns.is_empty() {
            return self.part_csv(columns);
        }
        let mut out = String::from("index");
        for p in &self.params {
            out += &format!(",{}", p.key);
        }
        // The turn's columns only for a sweep of a turning vehicle (any row has them), so
        // other sweeps keep their columns.
        let turns = self.rows.iter().any(|r| r.turn_drift_closed_form_deg_per_h.is_some());
        out += ",status,drift_multibody_deg_per_h,drift_simplified_deg_per_h,drift_closed_form_deg_per_h,\
tilt_multibody_deg,tilt_simplified_deg,tilt_closed_form_deg,azimuth_swing_multibody_deg,";
        if turns {
            out += "turn_drift_multibody_deg_per_h,turn_drift_closed_form_deg_per_h,";
        }
        out += "tilt_mean_multibody_deg,tilt_mean_closed_form_deg,gimbal_error_mean_multibody_deg,\
gimbal_error_mean_closed_form_deg,gimbal_error_amplitude_multibody_deg,gimbal_error_amplitude_closed_form_deg,\
velocity_estimate_multibody_m_s,velocity_estimate_closed_form_m_s,warnings,steps,wall_time_s\n";
        for r in &self.rows {
            out += &format!("{}", r.index);
            for v in &r.values {
                out += &format!(",{}", csv_field(v));
            }
            out += &format!(
                ",{},{},{},{},{},{},{},{},",
                csv_field(&r.status),
                opt(r.drift_multibody_deg_per_h),
                opt(r.drift_simplified_deg_per_h),
                opt(r.drift_closed_form_deg_per_h),
                opt(r.tilt_multibody_deg),
                opt(r.tilt_simplified_deg),
                opt(r.tilt_closed_form_deg),
                opt(r.azimuth_swing_multibody_deg),
            );
            if turns {
                out += &format!(
                    "{},{},",
                    opt(r.turn_drift_multibody_deg_per_h),
                    opt(r.turn_drift_closed_form_deg_per_h)
                );
            }
            out += &format!(
                "{},{},{},{},{},{},{},{},",
                opt(r.tilt_mean_multibody_deg),
                opt(r.tilt_mean_closed_form_deg),
                opt(r.gimbal_error_mean_multibody_deg),
                opt(r.gimbal_error_mean_closed_form_deg),
                opt(r.gimbal_error_amplitude_multibody_deg),
                opt(r.gimbal_error_amplitude_closed_form_deg),
                opt(r.velocity_estimate_multibody_m_s),
                opt(r.velocity_estimate_closed_form_m_s)
            );
            // Several warnings in one field, separated by " | " (a warning may hold "; "); wall
            // time stays the last column (the one a comparison of two sweeps leaves out).
            out +=
                &format!("{},{},{}\n", csv_field(&r.warnings.join(" | ")), r.steps, r.wall_time_s);
        }
        out
    }

    /// `sweep.csv` of an instrument with its own columns: index, the swept values, status,
    /// the columns (empty where the point has no value), warnings, steps, wall time (last).
    fn part_csv(&self, columns: &[&str]) -> String {
        let mut out = String::from("index");
        for p in &self.params {
            out += &format!(",{}", csv_field(&p.key));
        }
        out += ",status";
        for c in columns {
            out += &format!(",{c}");
        }
        out += ",warnings,steps,wall_time_s\n";
        for r in &self.rows {
            out += &format!("{}", r.index);
            for v in &r.values {
                out += &format!(",{}", csv_field(v));
            }
            out += &format!(",{}", csv_field(&r.status));
            for c in columns {
                out += &format!(",{}", opt(r.columns.get(*c).copied()));
            }
            out +=
                &format!(",{},{},{}\n", csv_field(&r.warnings.join(" | ")), r.steps, r.wall_time_s);
        }
        out
    }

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

    /// Writes `sweep.csv` and `sweep.json` into `dir` (a checkpoint; [`Self::write`] adds the
    /// plots).
    pub fn write_tables(&self, dir: &Path) -> Result<(), RigError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| RigError::other(format!("{}: {e}", dir.display())))?;
        write_atomic(&dir.join("sweep.csv"), self.csv().as_bytes())?;
        let json = serde_json::to_string_pretty(self).expect("sweep serialises");
        write_atomic(&dir.join("sweep.json"), json.as_bytes())
    }

    /// Writes `sweep.csv`, `sweep.json` and the plots into `dir`; returns the plot paths.
    pub fn write(&self, dir: &Path, spec: &SweepSpec) -> Result<Vec<PathBuf>, RigError> {
        self.write_tables(dir)?;
        self.plots(dir, spec)
    }

    /// `sweep-histogram.png/.svg`: the multibody drift over the `ok` points, with the mean,
    /// its 95% interval and the mean closed form (needs two points).
    fn histogram(&self, dir: &Path) -> Result<Vec<PathBuf>, RigError> {
        let key = "drift_multibody_deg_per_h";
        let Some(st) = self.statistics.get(key).filter(|s| s.n >= 2) else {
            return Ok(Vec::new());
        };
        let values: Vec<f64> = self
            .rows
            .iter()
            .filter(|r| r.status == "ok")
            .filter_map(|r| r.drift_multibody_deg_per_h)
            .collect();
        let mean = format!("mean {:.4}", st.mean);
        let ci = st
            .ci95
            .map(|[lo, hi]| (lo, hi, format!("95% interval of the mean [{lo:.4}, {hi:.4}]")));
        let cf = self
            .statistics
            .get("drift_closed_form_deg_per_h")
            .map(|c| (c.mean, format!("closed form, mean {:.4}", c.mean)));
        let mut markers =
            vec![plot::Marker { label: &mean, x: st.mean, color: PALETTE[3], style: Style::Line }];
        if let Some((lo, hi, label)) = &ci {
            markers.push(plot::Marker { label, x: *lo, color: PALETTE[3], style: Style::Dashed });
            markers.push(plot::Marker {
                label: "",
                x: *hi,
                color: PALETTE[3],
                style: Style::Dashed,
            });
        }
        if let Some((x, label)) = &cf {
            markers.push(plot::Marker { label, x: *x, color: PALETTE[2], style: Style::Dashed });
        }
        let keys: Vec<&str> = self.params.iter().map(|p| p.key.as_str()).collect();
        plot::histogram(
            &dir.join("sweep-histogram"),
            &format!(
                "{}: multibody drift over {} ({} points)",
                self.scenario,
                keys.join(" × "),
                st.n
            ),
            "drift (deg/h)",
            &values,
            &markers,
        )
    }

    fn plots(&self, dir: &Path, spec: &SweepSpec) -> Result<Vec<PathBuf>, RigError> {
        let mut out = self.histogram(dir)?;
        out.extend(self.curves(dir, spec)?);
        Ok(out)
    }

    fn curves(&self, dir: &Path, spec: &SweepSpec) -> Result<Vec<PathBuf>, RigError> {
        let nums: Option<Vec<Vec<f64>>> = self.params.iter().map(Param::numeric).collect();
        let Some(nums) = nums else {
            return Ok(Vec::new());
        };
        let part = parts::of(self.instrument);
        if part.sweep_columns.is_empty() {
            return self.headline_plots(
                dir,
                spec,
                &nums,
                &Headline {
                    stem: "sweep-drift",
                    label: "drift",
                    unit: "deg/h",
                    simplified_label: "simplified ODE",
                    closed_form_at: &|sc| compare::closed_form(sc).drift_deg_per_h,
                    multibody: &|r| r.drift_multibody_deg_per_h,
                    simplified: &|r| r.drift_simplified_deg_per_h,
                    closed_form: &|r| r.drift_closed_form_deg_per_h,
                },
            );
        }
        // An instrument's own headline (`Part::headline`), from its columns; the closed form's
        // curve from the resolved inputs, as `rig analytic` (no run).
        let (measured, closed, label, unit) = part.headline;
        let stem = format!("sweep-{}", label.replace(' ', "-"));
        let simplified = format!("simplified.{measured}");
        self.headline_plots(
            dir,
            spec,
            &nums,
            &Headline {
                stem: &stem,
                label,
                unit,
                simplified_label: "small-angle equations",
                closed_form_at: &|sc| {
                    let forms = crate::instruments::gyrocompass::part::closed_forms(sc).ok()?;
                    part::field(&serde_json::json!({ "analytic": forms }), closed)
                },
                multibody: &|r| r.columns.get(measured).copied(),
                simplified: &|r| r.columns.get(&simplified).copied(),
                closed_form: &|r| r.columns.get(closed).copied(),
            },
        )
    }

    /// The plots of a sweep's headline number: over one key `STEM.png/.svg`, the closed form as
    /// a dense curve over the key's range, the simplified model and the multibody points; over
    /// two keys heat maps of the multibody value, the closed form and their difference
    /// (`STEM-multibody`, `STEM-closed-form`, `STEM-difference`, centred on zero: white where
    /// the models agree, grey where a point has no value).
    fn headline_plots(
        &self,
        dir: &Path,
        spec: &SweepSpec,
        nums: &[Vec<f64>],
        h: &Headline,
    ) -> Result<Vec<PathBuf>, RigError> {
        let value = |r: &Row, k: usize| r.values[k].parse::<f64>().unwrap_or(f64::NAN);
        let (label, unit) = (h.label, h.unit);
        if self.params.len() == 1 {
            let key = &self.params[0].key;
            let (lo, hi) = nums[0]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let curve: Vec<(f64, f64)> = (0..=200)
                .filter_map(|i| {
                    let x = lo + (hi - lo) * i as f64 / 200.0;
                    let sc = spec.scenario(&[format!("{x}")]).ok()?;
                    Some((x, (h.closed_form_at)(&sc)?))
                })
                .collect();
            let pts = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<(f64, f64)> {
                self.rows.iter().filter_map(|r| Some((value(r, 0), f(r)?))).collect()
            };
            let (mb, ode) = (pts(h.multibody), pts(h.simplified));
            return plot::xy_chart(
                &dir.join(h.stem),
                &format!("{}: {label} vs {key}", self.scenario),
                key,
                &format!("{label} ({unit})"),
                &[
                    Series {
                        label: "closed form",
                        points: &curve,
                        color: PALETTE[0],
                        style: Style::Line,
                    },
                    Series {
                        label: h.simplified_label,
                        points: &ode,
                        color: PALETTE[2],
                        style: Style::Dashed,
                    },
                    Series {
                        label: "multibody (MuJoCo)",
                        points: &mb,
                        color: PALETTE[3],
                        style: Style::Markers,
                    },
                ],
            );
        }
        let (xs, ys) = (&nums[1], &nums[0]);
        let grid = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<Vec<f64>> {
            let mut z = vec![vec![f64::NAN; xs.len()]; ys.len()];
            for r in &self.rows {
                z[r.index / xs.len()][r.index % xs.len()] = f(r).unwrap_or(f64::NAN);
            }
            z
        };
        let (kx, ky) = (&self.params[1].key, &self.params[0].key);
        let note = if self.partial {
            vec!["PARTIAL: grey cells were not run".to_string()]
        } else {
            vec![]
        };
        let unit_label = format!("{label} ({unit})");
        let diff_label = format!("mb − cf ({unit})");
        let difference = |r: &Row| Some((h.multibody)(r)? - (h.closed_form)(r)?);
        let maps: [HeatMap; 3] = [
            (
                "multibody",
                format!("multibody {label}"),
                &unit_label,
                plot::HeatScale::Range,
                grid(h.multibody),
            ),
            (
                "closed-form",
                format!("closed-form {label}"),
                &unit_label,
                plot::HeatScale::Range,
                grid(h.closed_form),
            ),
            (
                "difference",
                format!("{label}: multibody − closed form"),
                &diff_label,
                plot::HeatScale::Centered,
                grid(&difference),
            ),
        ];
        let mut out = Vec::new();
        for (file, what, axis, scale, z) in maps {
            out.extend(plot::heat_map_scaled(
                &dir.join(format!("{}-{file}", h.stem)),
                &format!("{}: {what} ({unit})", self.scenario),
                &note,
                (kx, ky, axis),
                (xs, ys, &z),
                scale,
            )?);
        }
        Ok(out)
    }

    /// Reads `sweep.json` from a result directory.
    pub fn read(dir: &Path) -> Result<SweepResult, RigError> {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| RigError::input(format!("{}: {e}", path.display())))?;
        serde_json::from_str(&text)
            .map_err(|e| RigError::input(format!("{}: not a sweep result: {e}", path.display())))
    }

    /// The spec that produced this result (for plots after a merge).
    pub fn spec(&self) -> SweepSpec {
        SweepSpec {
            base_toml: self.base_toml.clone(),
            origin: format!("sweep base scenario {}", self.scenario),
            base_sets: self.base_sets.clone(),
            params: self.params.clone(),
        }
    }
}

/// `I/N` (1-based) → (I, N).
pub fn parse_shard(s: &str) -> Result<(usize, usize), RigError> {
    let bad = || RigError::input(format!("--shard {s:?}: expected I/N with 1 ≤ I ≤ N, e.g. 2/4"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) =
        (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against closed forms (ν = 1: tan(π(p − ½)); ν = 2: (2p − 1)/√(2p(1 − p))) and the
    /// tabulated t₀.₉₇₅ (10 significant digits); bisection stops at 1e-12 relative.
    #[test]
    fn student_t_quantiles() {
        let p: f64 = 0.975;
        let exact1 = (std::f64::consts::PI * (p - 0.5)).tan();
        let exact2 = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
        assert!((student_t_quantile(p, 1.0) / exact1 - 1.0).abs() < 1e-10);
        assert!((student_t_quantile(p, 2.0) / exact2 - 1.0).abs() < 1e-10);
        for (nu, table) in [
            (3.0, 3.182446305),
            (4.0, 2.776445105),
            (10.0, 2.228138852),
            (30.0, 2.042272456),
            (1000.0, 1.962339081),
        ] {
            let t = student_t_quantile(p, nu);
            assert!((t - table).abs() < 2e-9, "ν = {nu}: {t} against {table}");
        }
    }

    #[test]
    fn statistic_of_a_sample() {
        // 1..=5: mean 3, sample variance 2.5, t₀.₉₇₅(4) = 2.776445105.
        let s = Statistic::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!((s.mean, s.n), (3.0, 5));
        assert!((s.std.unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
        let half = 2.776445105 * 2.5f64.sqrt() / 5f64.sqrt();
        let [lo, hi] = s.ci95.unwrap();
        assert!((lo - (3.0 - half)).abs() < 1e-8 && (hi - (3.0 + half)).abs() < 1e-8, "{lo} {hi}");
        let one = Statistic::of(&[7.0]).unwrap();
        assert_eq!((one.mean, one.std, one.ci95, one.n), (7.0, None, None, 1));
        assert!(Statistic::of(&[]).is_none());
    }

    fn row(index: usize, drift: Option<f64>, status: &str) -> Row {
        Row {
            index,
            values: vec![format!("{index}")],
            status: status.into(),
            drift_multibody_deg_per_h: drift,
            drift_simplified_deg_per_h: drift.map(|d| d * 1.01),
            drift_closed_form_deg_per_h: Some(-5.2),
            tilt_multibody_deg: drift.map(|d| d.abs().sqrt()),
            tilt_simplified_deg: None,
            tilt_closed_form_deg: Some(0.058),
            azimuth_swing_multibody_deg: drift.map(|d| d / 3.0),
            steps: 1000,
            wall_time_s: 0.1 * index as f64,
            ..Row::default()
        }
    }

    /// Only `ok` rows count; an output missing from every row has no entry.
    #[test]
    fn statistics_skip_failed_rows() {
        let rows = vec![
            row(0, Some(-5.0), "ok"),
            row(1, Some(99.0), "diverged at 3 s: x"),
            row(2, Some(-5.5), "ok"),
        ];
        let st = statistics(&rows);
        assert_eq!(st["drift_multibody_deg_per_h"].n, 2);
        assert_eq!(st["drift_multibody_deg_per_h"].mean, -5.25);
        assert!(!st.contains_key("tilt_simplified_deg"));
    }

    /// sweep.json read back gives the same bits (serde_json's `float_roundtrip`: its default
    /// parser may be off by one ulp): 2000 rows of full-precision values from a fixed-seed
    /// generator (outputs of the size a sweep gives; wall time over the whole f64 range),
    /// through the JSON of a sweep, to identical CSV bytes and statistics.
    #[test]
    fn sweep_json_round_trips_every_bit() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let u = |b: u64| (b >> 11) as f64 / (1u64 << 53) as f64;
        let rows: Vec<Row> = (0..2000)
            .map(|i| {
                let mut r = row(i, Some(20.0 * u(next()) - 10.0), "ok");
                r.drift_simplified_deg_per_h = Some(20.0 * u(next()) - 10.0);
                r.drift_closed_form_deg_per_h = Some(-u(next()) * 1e-3);
                r.tilt_multibody_deg = Some(u(next()) * 1e-5);
                r.azimuth_swing_multibody_deg = Some(u(next()) * 0.1);
                let w = f64::from_bits(next()).abs();
                r.wall_time_s = if w.is_finite() { w } else { 0.5 };
                r
            })
            .collect();
        let sweep = SweepResult {
            scenario: "s".into(),
            base_toml: String::new(),
            base_sets: Vec::new(),
            params: vec![Param { key: "k".into(), values: Vec::new() }],
            total_points: rows.len(),
            statistics: statistics(&rows),
            rows,
            partial: false,
            instrument: Instrument::DirectionalGyro,
        };
        let back: SweepResult =
            serde_json::from_str(&serde_json::to_string_pretty(&sweep).unwrap()).unwrap();
        assert_eq!(back.csv(), sweep.csv());
        for (a, b) in back.rows.iter().zip(&sweep.rows) {
            assert_eq!(
                a.drift_multibody_deg_per_h.map(f64::to_bits),
                b.drift_multibody_deg_per_h.map(f64::to_bits)
            );
            assert_eq!(
                a.tilt_multibody_deg.map(f64::to_bits),
                b.tilt_multibody_deg.map(f64::to_bits)
            );
        }
        assert_eq!(
            serde_json::to_string(&back.statistics).unwrap(),
            serde_json::to_string(&sweep.statistics).unwrap()
        );
    }
    /// Value lists and ranges, and shard specs, parse; malformed ones are refused.
    #[test]
    fn values_spec_parses_ranges_and_lists() {
        assert_eq!(parse_values("k", "0:360:90").unwrap(), ["0", "90", "180", "270", "360"]);
        assert_eq!(parse_values("k", "0:1:0.25").unwrap().len(), 5);
        assert_eq!(parse_values("k", "ideal, pendulum").unwrap(), ["ideal", "pendulum"]);
        assert_eq!(parse_values("k", "180:0:45").unwrap(), ["180", "135", "90", "45", "0"]);
        assert_eq!(parse_values("k", "180:0:-45").unwrap(), parse_values("k", "180:0:45").unwrap());
        assert_eq!(parse_values("k", "1:0:0.25").unwrap(), ["1", "0.75", "0.5", "0.25", "0"]);
        for bad in ["0:1:0", "a:1:1", "0:1", "1,,2", "0:inf:1"] {
            assert!(parse_values("k", bad).is_err(), "{bad}");
        }
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        for bad in ["0/2", "3/2", "1", "x/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
