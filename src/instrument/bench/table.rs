//! The variants' lines of a bench's human table: a heading and one row per variant, its CPU and
//! wall µs per step, its ratio of CPU medians to (a), its simulated seconds per wall second and
//! its paired CPU and wall ratios. "÷ (a)" is the ratio of the medians shown beside it;
//! "paired" the median of each repetition's own ratio (the variants interleaved, so both saw the
//! same load), which is what a budget and the JSON's ratios are. The two differ when the load
//! changes between repetitions.

use crate::instrument::bench::stats::VariantReport;

/// The heading line of the variants' rows.
pub fn variant_heading() -> String {
    format!(
        "{:<30} {:>12} {:>9} {:>12} {:>14} {:>12} {:>12}\n",
        "variant",
        "CPU µs/step",
        "÷ (a)",
        "wall µs/step",
        "sim s/wall s",
        "paired CPU",
        "paired wall"
    )
}

/// One variant's row: `v` against the bare loop's CPU µs per step `bare_cpu_us`, with its paired
/// CPU and wall ratios (`ratio`, `ratio_wall`).
pub fn variant_row(
    name: &str,
    v: &VariantReport,
    bare_cpu_us: f64,
    (ratio, ratio_wall): (f64, f64),
) -> String {
    format!(
        "{name:<30} {:>12.3} {:>9.3} {:>12.3} {:>14.1} {:>12.3} {:>12.3}\n",
        v.cpu_us_per_step,
        v.cpu_us_per_step / bare_cpu_us,
        v.us_per_step,
        v.sim_s_per_wall_s,
        ratio,
        ratio_wall
    )
}

/// The lines under the rows that say what the variants and the ratios are.
pub const RATIOS_NOTE: &str = "(b), (c): the run's stepping loop (deck drive, law, observation, samples; recording in (c)), as the run times it\n÷ (a): ratio of the CPU medians; paired: median over the repetitions of each one's ratio to (a) (the budget's)\n";

/// The line of the set-up the whole runs of (b) and (c) pay once and (a) does not (`setup_ms`,
/// CPU or wall as `clock` says), and the machine's load average before and after.
pub fn setup_line(setup_ms: f64, clock: &str, load: [f64; 2]) -> String {
    format!(
        "\nset-up (model load + reset), once per run, in the whole runs of (b) and (c) and not in (a): {setup_ms:.2} ms {clock}; load average {:.2} → {:.2} on {} CPUs\n",
        load[0],
        load[1],
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0)
    )
}

/// The line of the whole run calls: (b) and (c) timed around the run, set-up, closed forms,
/// summary and files included (paired CPU ratios to (a)).
pub fn whole_run_line(rig: f64, recording: f64) -> String {
    format!(
        "whole run (set-up, closed forms, summary and files included) ÷ (a), paired CPU: (b) {rig:.3}, (c) {recording:.3}\n"
    )
}
