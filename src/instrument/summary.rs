//! A run's summary (docs/cli.md#summary-json): the head every instrument's summary shares
//! ([`Head`]: what ran, how long, on which deck, how it ended, where from) and the instrument's
//! own body, its measured fields and closed forms. Each instrument's summary type holds a
//! [`Head`] and its own fields and implements [`InstrumentSummary`]; the shared rig (the command
//! line's exit codes, sweeps, programmes, the run history) holds any of them as a
//! [`RunSummary`] and reads the head, the JSON and the table.

use crate::output::provenance::Provenance;
use std::any::Any;
use std::fmt::Debug;

/// What every run's summary says, whatever the instrument.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Head {
    /// The scenario's `name`.
    pub scenario: String,
    /// The instrument's name (`instrument` in the scenario).
    pub instrument: String,
    /// Simulated time reached (s), steps taken, wall time (s), the timestep (s).
    pub sim_time_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub timestep_s: f64,
    /// True North speed at the end of the run (m/s).
    pub true_speed_m_s: f64,
    /// Largest |desired − actual| deck hinge angle (rad) and slide position (m) at observation
    /// times.
    pub deck_tracking_error_rad: f64,
    pub deck_tracking_error_m: f64,
    /// The samples the estimates were taken over (s): first and last; `null` when none.
    pub estimation_window_s: Option<[f64; 2]>,
    /// The run diverged: when and why.
    pub diverged: bool,
    pub diverged_at_s: Option<f64>,
    pub divergence_reason: Option<String>,
    /// Stopped by SIGINT/SIGTERM or by the caller: partial results.
    pub interrupted: bool,
    /// The run was ended by its controller (an outside controller disconnected, sent a
    /// malformed frame or did not answer in time): when and why.
    pub stopped_by_controller: Option<String>,
    /// An outside controller's own report (docs/lockstep.md#the-summary).
    pub controller: Option<serde_json::Value>,
    /// The recording's file, when one was written.
    pub recording: Option<String>,
    /// Warnings about the run (MuJoCo's own among them), oldest first.
    pub warnings: Vec<String>,
    /// What was run (docs/cli.md#summary-json).
    pub provenance: Provenance,
}

/// One instrument's summary: the [`Head`] and its own fields.
pub trait InstrumentSummary: Debug + Send + Sync + Any {
    fn head(&self) -> &Head;
    fn head_mut(&mut self) -> &mut Head;
    /// The summary JSON (`rig run --json`, `<name>.json`), the head's keys where the
    /// instrument puts them; `pretty`: indented, as the file.
    fn json(&self, pretty: bool) -> String;
    /// The table `rig run` prints.
    fn table(&self) -> String;
    fn clone_summary(&self) -> Box<dyn InstrumentSummary>;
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
    pub fn new(s: impl InstrumentSummary) -> RunSummary {
        RunSummary(Box::new(s))
    }

    pub fn head(&self) -> &Head {
        self.0.head()
    }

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

/// The status of a run stopped by SIGINT/SIGTERM or its caller (its numbers are partial).
pub const INTERRUPTED: &str = "interrupted";

/// The value at a dotted path of a summary (`turn.drift_deg_per_h`, `analytic.period_s`), if
/// a finite number.
pub fn field(summary: &serde_json::Value, path: &str) -> Option<f64> {
    let pointer = format!("/{}", path.replace('.', "/"));
    summary.pointer(&pointer).and_then(|v| v.as_f64()).filter(|v| v.is_finite())
}
