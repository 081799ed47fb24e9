//! A run's summary (docs/cli.md#summary-json): the head every instrument's summary shares
//! ([`Head`]: what ran, how long, on which deck, how it ended, where from) and the instrument's
//! own body, its measured fields and closed forms. Each instrument's summary type holds a
//! [`Head`] and its own fields and implements [`InstrumentSummary`]; the shared rig (the command
//! line's exit codes, sweeps, programmes, the run history) holds any of them as a
//! [`RunSummary`] and reads the head, the JSON and the table.

use crate::output::provenance::Provenance;
use crate::output::table::{num, timestep_text};
use std::any::Any;
use std::fmt::Debug;

/// What every run's summary says, whatever the instrument.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Head {
    /// The scenario's `name`.
    pub scenario: String,
    /// The instrument's name (`instrument` in the scenario).
    pub instrument: String,
    /// Simulated time reached (s).
    pub sim_time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// The timestep (s).
    pub timestep_s: f64,
    /// True North speed at the end of the run (m/s).
    pub true_speed_m_s: f64,
    /// Largest |desired − actual| deck hinge angle (rad) at observation times.
    pub deck_tracking_error_rad: f64,
    /// Largest |desired − actual| deck slide position (m) at observation times.
    pub deck_tracking_error_m: f64,
    /// The samples the estimates were taken over (s): first and last; `null` when none.
    pub estimation_window_s: Option<[f64; 2]>,
    /// The run diverged (a non-finite state, a bound passed).
    pub diverged: bool,
    /// When it diverged (s).
    pub diverged_at_s: Option<f64>,
    /// Why it diverged.
    pub divergence_reason: Option<String>,
    /// Stopped by SIGINT/SIGTERM or by the caller: partial results.
    pub interrupted: bool,
    /// The run was ended by its controller (an outside controller disconnected, sent a
    /// malformed frame or did not answer in time): when and why.
    pub stopped_by_controller: Option<String>,
    /// An outside controller's own report (docs/lockstep.md#the-summary).
    pub controller: Option<serde_json::Value>,
    /// The deck's motion from outside (`motion.source = "inputs"`,
    /// docs/scenario.md#motion-from-outside): its feed, the time the inputs describe, the
    /// interpolation, the samples received, and what the closed forms were fitted to (or why
    /// they are null) — `crate::estimate::received::report`. Absent for a prescribed motion.
    pub motion_inputs: Option<serde_json::Value>,
    /// The recording's file, when one was written.
    pub recording: Option<String>,
    /// Warnings about the run (MuJoCo's own among them), oldest first.
    pub warnings: Vec<String>,
    /// What was run (docs/cli.md#summary-json).
    pub provenance: Provenance,
}

impl Head {
    /// A table's second line: simulated time, steps, timestep, wall time and the speed-up.
    pub fn timing_line(&self) -> String {
        format!(
            "simulated {:.1} s in {} steps of {}, wall {:.2} s ({:.0}× real time)\n",
            self.sim_time_s,
            self.steps,
            timestep_text(self.timestep_s),
            self.wall_time_s,
            self.sim_time_s / self.wall_time_s.max(1e-9)
        )
    }

    /// A table's last lines: the warnings, how the run ended early if it did, the recording.
    pub fn footer(&self) -> String {
        let mut s = String::new();
        for w in &self.warnings {
            s += &format!("warning: {w}\n");
        }
        if self.diverged {
            s += &format!(
                "DIVERGED at t = {} s: {}: partial results\n",
                num(self.diverged_at_s),
                self.divergence_reason.as_deref().unwrap_or("")
            );
        }
        if let Some(why) = &self.stopped_by_controller {
            s += &format!(
                "STOPPED by the outside controller {why}: partial results, not the scenario's numbers\n"
            );
        }
        if self.interrupted {
            s += &format!(
                "INTERRUPTED at t = {} s: partial results, not the scenario's numbers\n",
                num(Some(self.sim_time_s))
            );
        }
        if let Some(r) = &self.recording {
            s += &format!("recording {r}\n");
        }
        s
    }
}

/// One instrument's summary: the [`Head`] and its own fields.
pub trait InstrumentSummary: Debug + Send + Sync + Any {
    /// The shared head.
    fn head(&self) -> &Head;
    /// The shared head, to fill in (how the run ended, its provenance).
    fn head_mut(&mut self) -> &mut Head;
    /// The summary JSON (`rig run --json`, `<name>.json`), the head's keys where the
    /// instrument puts them; `pretty`: indented, as the file.
    fn json(&self, pretty: bool) -> String;
    /// The table `rig run` prints.
    fn table(&self) -> String;
    /// A boxed copy (what [`RunSummary`]'s `Clone` uses).
    fn clone_summary(&self) -> Box<dyn InstrumentSummary>;
    /// The summary as `Any`, for [`RunSummary::downcast_ref`].
    fn as_any(&self) -> &dyn Any;
}

/// Any instrument's summary, as the shared rig holds it.
#[derive(Debug)]
pub struct RunSummary(Box<dyn InstrumentSummary>);

impl Clone for RunSummary {
    fn clone(&self) -> Self {
        RunSummary(self.0.clone_summary())
    }
}

impl RunSummary {
    /// Holds an instrument's own summary.
    pub fn new(s: impl InstrumentSummary) -> RunSummary {
        RunSummary(Box::new(s))
    }

    /// The shared head.
    pub fn head(&self) -> &Head {
        self.0.head()
    }

    /// The shared head, to fill in.
    pub fn head_mut(&mut self) -> &mut Head {
        self.0.head_mut()
    }

    /// The summary JSON on one line (`rig run --json`).
    pub fn to_json(&self) -> String {
        self.0.json(false)
    }

    /// The summary JSON indented (the run's `<name>.json`).
    pub fn to_json_pretty(&self) -> String {
        self.0.json(true)
    }

    /// The summary as a JSON value, for lookups by path.
    pub fn value(&self) -> serde_json::Value {
        serde_json::from_str(&self.to_json()).expect("a summary's JSON reads back")
    }

    /// The table `rig run` prints.
    pub fn table(&self) -> String {
        self.0.table()
    }

    /// The instrument's own summary type, when it is `T`.
    pub fn downcast_ref<T: InstrumentSummary>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref::<T>()
    }

    /// How a finished run ended, for a sweep's row or a programme's record: `ok`, `diverged at
    /// T s: why`, or `interrupted at T s`.
    pub fn status(&self) -> String {
        let h = self.head();
        if h.diverged {
            format!(
                "diverged at {} s: {}",
                h.diverged_at_s.unwrap_or(f64::NAN),
                h.divergence_reason.clone().unwrap_or_default()
            )
        } else if h.interrupted {
            format!("{INTERRUPTED} at {} s", h.sim_time_s)
        } else {
            "ok".into()
        }
    }
}

/// The summary JSON in the rig's standard layout: the head's run keys (scenario, instrument,
/// times and steps), the instrument's own fields (`body`, flattened: its measured values and its
/// `analytic` block), the head's deck keys and estimation window, how it ended, the warnings and
/// the provenance. An instrument without a layout of its own writes this one.
pub fn standard_json<B: serde::Serialize>(head: &Head, body: &B, pretty: bool) -> String {
    #[derive(serde::Serialize)]
    struct View<'a, B> {
        scenario: &'a str,
        instrument: &'a str,
        sim_time_s: f64,
        steps: u64,
        wall_time_s: f64,
        timestep_s: f64,
        #[serde(flatten)]
        body: &'a B,
        true_speed_m_s: f64,
        deck_tracking_error_rad: f64,
        deck_tracking_error_m: f64,
        estimation_window_s: Option<[f64; 2]>,
        diverged: bool,
        diverged_at_s: Option<f64>,
        divergence_reason: &'a Option<String>,
        interrupted: bool,
        #[serde(skip_serializing_if = "Option::is_none")]
        stopped_by_controller: &'a Option<String>,
        #[serde(skip_serializing_if = "Option::is_none")]
        controller: &'a Option<serde_json::Value>,
        #[serde(skip_serializing_if = "Option::is_none")]
        motion_inputs: &'a Option<serde_json::Value>,
        recording: &'a Option<String>,
        warnings: &'a [String],
        provenance: &'a Provenance,
    }
    let h = head;
    let v = View {
        scenario: &h.scenario,
        instrument: &h.instrument,
        sim_time_s: h.sim_time_s,
        steps: h.steps,
        wall_time_s: h.wall_time_s,
        timestep_s: h.timestep_s,
        body,
        true_speed_m_s: h.true_speed_m_s,
        deck_tracking_error_rad: h.deck_tracking_error_rad,
        deck_tracking_error_m: h.deck_tracking_error_m,
        estimation_window_s: h.estimation_window_s,
        diverged: h.diverged,
        diverged_at_s: h.diverged_at_s,
        divergence_reason: &h.divergence_reason,
        interrupted: h.interrupted,
        stopped_by_controller: &h.stopped_by_controller,
        controller: &h.controller,
        motion_inputs: &h.motion_inputs,
        recording: &h.recording,
        warnings: &h.warnings,
        provenance: &h.provenance,
    };
    if pretty { serde_json::to_string_pretty(&v) } else { serde_json::to_string(&v) }
        .expect("summary serialises")
}

/// The status of a run stopped by SIGINT/SIGTERM or its caller (its numbers are partial).
pub const INTERRUPTED: &str = "interrupted";

/// The value at a dotted path of a summary (`turn.drift_deg_per_h`, `analytic.period_s`), if
/// a finite number.
pub fn field(summary: &serde_json::Value, path: &str) -> Option<f64> {
    let pointer = format!("/{}", path.replace('.', "/"));
    summary.pointer(&pointer).and_then(|v| v.as_f64()).filter(|v| v.is_finite())
}
