//! Each test's azimuth and tilt plots with its limits drawn: every run's α − α₀ and β (the
//! gyro-compass's heading error and tilt) (the min/max band of a long run), and as dashed lines the limits that are lines on these
//! axes (a drift limit L is the lines ±L·t, an amplitude or mean limit a level); a criterion on
//! another quantity is named in the header as not drawn.

use super::criteria::CriterionResult;
use super::results::TestResult;
use super::runner::RunRecord;
use super::spec::Check;
use crate::base::error::RigError;
use crate::instrument::part::TraceLabels;
use crate::output::plot::{PALETTE, Series, Style, xy_chart_with_notes};
use std::path::{Path, PathBuf};

/// A drawn limit line: its legend label (empty for the second of a pair), its two ends, and
/// whether it is a closed form's.
type DrawnLine = (String, Vec<(f64, f64)>, bool);

/// What a criterion draws on a plot: lines y = slope·t + level for t over the run, and a label.
struct LimitLine {
    label: String,
    /// (slope per s, level) of each line.
    lines: Vec<(f64, f64)>,
    closed_form: bool,
}

fn fmt(v: f64) -> String {
    crate::output::plot::tick(v)
}

/// The lines a criterion draws on the first plot (`first`) or the second, if any: the fields
/// its instrument draws there (`TraceLabels::drawn`).
fn limit_lines(
    c: &CriterionResult,
    (first, labels): (bool, &TraceLabels),
    single_run: bool,
) -> Option<LimitLine> {
    let cr = &c.criterion;
    let f = cr.field.as_str();
    let drawn = labels.drawn[if first { 0 } else { 1 }];
    let (_, per_hour) = *drawn.iter().find(|(name, _)| *name == f)?;
    // A rate in deg/h is a slope in deg/s on these axes; anything else a level.
    let as_line = |v: f64| if per_hour { (v / 3600.0, 0.0) } else { (0.0, v) };
    let amplitude = cr.field.ends_with("amplitude_deg");
    match &cr.check {
        // A limit on the deviation from a closed form: about the closed form, for one run.
        Check::Limit { comparison, limit, from: Some(_), .. } => {
            let cf = c.reference.filter(|_| single_run)?;
            let lines = if comparison.on_magnitude() {
                vec![as_line(cf + limit), as_line(cf - limit)]
            } else {
                vec![as_line(cf + limit)]
            };
            Some(LimitLine {
                label: format!("closed form {} ± {}", fmt(cf), fmt(*limit)),
                lines,
                closed_form: true,
            })
        }
        Check::Limit { comparison, limit, .. } => {
            let both = comparison.on_magnitude() || amplitude;
            let lines =
                if both { vec![as_line(*limit), as_line(-*limit)] } else { vec![as_line(*limit)] };
            let what = match (both, comparison.upper()) {
                (true, _) => format!("±{}", fmt(*limit)),
                (false, true) => format!("≤ {}", fmt(*limit)),
                (false, false) => format!("≥ {}", fmt(*limit)),
            };
            Some(LimitLine {
                label: format!("limit {what} {}", cr.unit),
                lines,
                closed_form: false,
            })
        }
        // A closed form differs from run to run: drawn for a single run only.
        Check::ClosedForm { within_percent, .. } if single_run => {
            let cf = c.reference?;
            let (lo, hi) =
                (cf - cf.abs() * within_percent / 100.0, cf + cf.abs() * within_percent / 100.0);
            let mut lines = vec![as_line(lo), as_line(hi)];
            if amplitude {
                lines.extend([as_line(-lo), as_line(-hi)]);
            }
            Some(LimitLine {
                label: format!("closed form {} ± {within_percent}%", fmt(cf)),
                lines,
                closed_form: true,
            })
        }
        Check::ClosedForm { .. } => None,
        Check::Near { target, within_percent, .. } => {
            let (lo, hi) = (
                target - target.abs() * within_percent / 100.0,
                target + target.abs() * within_percent / 100.0,
            );
            let mut lines = vec![as_line(lo), as_line(hi)];
            if amplitude {
                lines.extend([as_line(-lo), as_line(-hi)]);
            }
            Some(LimitLine {
                label: format!("target {} ± {within_percent}%", fmt(*target)),
                lines,
                closed_form: false,
            })
        }
    }
}

/// Writes `<dir>/<test>-azimuth.png/.svg` and `<dir>/<test>-tilt.png/.svg`; returns the two PNGs.
pub fn write(dir: &Path, test: &TestResult, runs: &[&RunRecord]) -> Result<[PathBuf; 2], RigError> {
    // The runs' instrument (a test's runs are of one): its plots' labels.
    let it = runs
        .iter()
        .find_map(|r| r.trace.instrument.as_deref())
        .map_or(Some(crate::instruments::default()), crate::instruments::named)
        .ok_or_else(|| {
            RigError::input("a programme's runs of an instrument not registered here")
        })?;
    let trace = &it.part().trace;
    std::fs::create_dir_all(dir).map_err(|e| RigError::other(format!("{}: {e}", dir.display())))?;
    let t_end =
        runs.iter().flat_map(|r| r.trace.azimuth_deg.iter().map(|p| p.0)).fold(0.0_f64, f64::max);
    let single = runs.len() == 1;
    let (y_labels, of) = (trace.y_labels, trace.of);
    let mut out = Vec::new();
    for (k, y_label) in y_labels.into_iter().enumerate() {
        let (azimuth, what) = (k == 0, trace.files[k]);
        let labels: Vec<String> = runs
            .iter()
            .map(|r| if single { "multibody".to_string() } else { r.values.join(", ") })
            .collect();
        // Runs in blue, orange, green, purple; limits in red, closed forms in grey.
        let run_colors = [PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[4]];
        let mut series: Vec<Series> = runs
            .iter()
            .zip(&labels)
            .enumerate()
            .map(|(k, (r, label))| Series {
                label,
                points: if azimuth { &r.trace.azimuth_deg } else { &r.trace.tilt_deg },
                color: run_colors[k % run_colors.len()],
                style: if r.trace.band { Style::Band } else { Style::Line },
            })
            .collect();
        let limits: Vec<LimitLine> =
            test.criteria.iter().filter_map(|c| limit_lines(c, (azimuth, trace), single)).collect();
        let lines: Vec<DrawnLine> = limits
            .iter()
            .flat_map(|l| {
                l.lines.iter().enumerate().map(move |(j, &(slope, level))| {
                    let pts = vec![(0.0, level), (t_end, level + slope * t_end)];
                    (if j == 0 { l.label.clone() } else { String::new() }, pts, l.closed_form)
                })
            })
            .collect();
        for (label, pts, cf) in &lines {
            series.push(Series {
                label,
                points: pts,
                color: if *cf { crate::output::plot::GREY } else { PALETTE[3] },
                style: Style::Dashed,
            });
        }
        // Only labelled series in the legend row: the second line of a ± pair has none.
        let mut notes = Vec::new();
        let bands = if runs.iter().any(|r| r.trace.band) {
            " (long runs drawn as the min/max band of 1000 time bins)"
        } else {
            ""
        };
        if single {
            notes.push(format!("one run{bands}"));
        } else {
            notes.push(format!("{} runs over {}{bands}", runs.len(), test.params.join("; ")));
        }
        let not_drawn: Vec<String> = test
            .criteria
            .iter()
            .filter(|c| {
                limit_lines(c, (true, trace), single).is_none()
                    && limit_lines(c, (false, trace), single).is_none()
            })
            .map(|c| c.criterion.name.clone())
            .collect();
        if !not_drawn.is_empty() && azimuth {
            notes.push(format!("not drawn (not a line on these axes): {}", not_drawn.join(", ")));
        }
        let stem = dir.join(format!("{}-{what}", test.name));
        xy_chart_with_notes(
            &stem,
            &format!("{}: {} of {of}", test.name, trace.titles[k]),
            &notes,
            "time (s)",
            y_label,
            &series,
        )?;
        out.push(stem.with_extension("png"));
    }
    Ok([out[0].clone(), out[1].clone()])
}
