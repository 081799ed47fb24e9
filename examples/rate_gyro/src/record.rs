//! What a rate-gyro run writes besides its summary: the rerun recording, through the rig's
//! transport (`gyro_rig::output::rerun`) with a layout of the rig's parts
//! (`gyro_rig::output::blueprint`), and the deflection plot (`gyro_rig::output::plot`).
//!
//! The recording holds, on the `sim_time` timeline, the gimbal's deflection
//! (`plots/deflection/multibody`), the closed-form steady deflection at each sample's input
//! rate (`plots/deflection/steady_closed_form`) and the input rate
//! (`plots/rate/input_deg_s`), in two time-series views.

use gyro_rig::RigError;
use gyro_rig::output::blueprint::{ContainerKind, Corner2D, Layout, container, time_series};
use gyro_rig::output::plot::{PALETTE, Series, Style, xy_chart_with_notes};
use gyro_rig::output::rerun::{CHUNK, Live, open_stream, send_scalars};
use gyro_rig::output::table::num;
use std::path::{Path, PathBuf};

/// The recording's entities.
pub const DEFLECTION: &str = "plots/deflection/multibody";
pub const STEADY: &str = "plots/deflection/steady_closed_form";
pub const RATE: &str = "plots/rate/input_deg_s";

/// The series a run records and plots (deg and deg/s at the sample times).
pub struct Recorded<'a> {
    pub t_s: &'a [f64],
    pub deflection_deg: &'a [f64],
    pub steady_deg: &'a [f64],
    pub input_rate_deg_s: &'a [f64],
}

/// The layout: the deflection above the input rate, the whole run on each time axis.
fn layout(duration_s: f64) -> Layout {
    Layout::new(container(
        ContainerKind::Vertical,
        vec![
            time_series("gimbal deflection (deg)", "deflection", duration_s, Corner2D::RightBottom),
            time_series("input rate (deg/s)", "rate", duration_s, Corner2D::RightBottom),
        ],
        &[2.0, 1.0],
    ))
}

/// Writes the recording `<name>.rrd` into `dir` (and streams it to `live`), at the run's end;
/// returns the file's path (none without `dir`) and the transport's warnings.
pub fn write_recording(
    name: &str,
    (dir, live): (Option<&Path>, Option<&Live>),
    duration_s: f64,
    r: &Recorded,
) -> Result<(Option<PathBuf>, Vec<String>), RigError> {
    let opened = open_stream(name, dir, live, &layout(duration_s))?;
    let n = r.t_s.len();
    for start in (0..n).step_by(CHUNK) {
        let end = (start + CHUNK).min(n);
        let t = &r.t_s[start..end];
        for (path, v) in
            [(DEFLECTION, r.deflection_deg), (STEADY, r.steady_deg), (RATE, r.input_rate_deg_s)]
        {
            send_scalars(&opened.stream, path, t, v[start..end].to_vec(), 1)?;
        }
    }
    opened.close()
}

/// Writes `<name>-deflection.png` and `.svg` into `dir`: the multibody deflection, the
/// simplified model's and the closed-form steady deflection, with the step response's numbers
/// in the header.
pub fn write_plot(
    dir: &Path,
    name: &str,
    r: &Recorded,
    simplified_deg: &[f64],
    notes: &[String],
) -> Result<Vec<PathBuf>, RigError> {
    let pts =
        |v: &[f64]| -> Vec<(f64, f64)> { r.t_s.iter().copied().zip(v.iter().copied()).collect() };
    let (mb, ode, cf) = (pts(r.deflection_deg), pts(simplified_deg), pts(r.steady_deg));
    let series = [
        Series { label: "multibody", points: &mb, color: PALETTE[0], style: Style::Line },
        Series {
            label: "simplified (one-DOF equation)",
            points: &ode,
            color: PALETTE[1],
            style: Style::Dashed,
        },
        Series {
            label: "closed form, steady k·θ = H·ω·cos θ",
            points: &cf,
            color: PALETTE[2],
            style: Style::Line,
        },
    ];
    xy_chart_with_notes(
        &dir.join(format!("{name}-deflection")),
        &format!("{name}: the rate gyro's gimbal deflection"),
        notes,
        "time (s)",
        "deflection θ (deg)",
        &series,
    )
}

/// The plot's header lines: each measured number beside its closed form.
pub fn notes(m: &crate::measure::Measured, a: &crate::theory::Analytic) -> Vec<String> {
    vec![
        format!(
            "steady deflection {} deg (closed form {}); overshoot {} ({})",
            num(m.steady_deflection_deg),
            num(Some(a.steady_deflection_deg)),
            num(m.overshoot),
            num(a.overshoot)
        ),
        format!(
            "ω_n {} rad/s ({}); ζ {} ({}); peak after {} s ({})",
            num(m.natural_frequency_rad_s),
            num(Some(a.natural_frequency_rad_s)),
            num(m.damping_ratio),
            num(Some(a.damping_ratio)),
            num(m.peak_time_s),
            num(a.peak_time_s)
        ),
    ]
}
