//! How to run (not what to simulate: that is the scenario), and what a run gives back, for any
//! instrument: [`RunOptions`] in, [`RunOutput`] out.

use crate::base::clock::LoopTime;
use crate::base::monitor::Monitor;
use crate::instrument::summary::RunSummary;
use crate::motion::feed::MotionInputs;
use crate::output::rerun::Live;
use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;

/// How to run. `RunOptions::default()`: nothing written, the instrument's built-in laws, no
/// provenance.
#[derive(Clone, Default)]
pub struct RunOptions {
    /// Output directory for the recording, the plots and the summary; `None` writes nothing.
    pub out_dir: Option<PathBuf>,
    /// Write the rerun recording.
    pub record: bool,
    /// Also stream the recording to a live viewer.
    pub live: Option<Live>,
    /// Show a progress bar on stderr (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Write the instrument's plots (`Part::plots`) into `out_dir`.
    pub plots: bool,
    /// A law of the caller's over the instrument's controller interface
    /// ([`crate::instrument::controller::ControllerInterface`]) instead of its built-in one;
    /// an instrument that has no such interface, or another one, refuses it (bad input): a law
    /// is never dropped.
    pub law: Option<Law>,
    /// How the run was asked for: the summary's provenance, and whether it may replace a
    /// different run's results (`invocation.overwrite`).
    pub invocation: Invocation,
    /// Watched by the caller: stopped on its request (as on SIGINT, partial results kept), its
    /// progress count set to the whole simulated seconds ([`Monitor`]); `None`: not watched.
    pub monitor: Option<Arc<Monitor>>,
    /// The deck's motion from outside, for a scenario with `motion.source = "inputs"` (which
    /// needs it; a prescribed motion refuses it, [`crate::motion::feed::take`]): its feed,
    /// asked at the communication points. Only an instrument that takes a motion from outside
    /// (`Instrument::motion_inputs`) is handed one.
    pub motion: Option<MotionInputs>,
    /// Where the run leaves the time of its stepping loop alone ([`LoopTime`]: the bench's
    /// rig loop, without the run's set-up, closed forms and summary); `None`: not timed.
    pub loop_time: Option<Arc<LoopTime>>,
}

impl std::fmt::Debug for RunOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("out_dir", &self.out_dir)
            .field("record", &self.record)
            .field("live", &self.live)
            .field("progress", &self.progress)
            .field("plots", &self.plots)
            .field("law", &self.law.as_ref().map(|l| l.interface))
            .field("invocation", &self.invocation)
            .field("monitor", &self.monitor)
            .field("motion", &self.motion.as_ref().map(|_| "motion from outside"))
            .field("loop_time", &self.loop_time)
            .finish()
    }
}

/// How a run was asked for, for its provenance and the overwrite check.
#[derive(Debug, Clone, Default)]
pub struct Invocation {
    /// The scenario file or built-in scenario, as given.
    pub origin: Option<String>,
    /// `--set` overrides (and `--record-hz`) as typed.
    pub overrides: Vec<String>,
    /// Replace the results of a different run under the same name (`--force`).
    pub overwrite: bool,
}

/// A law of the caller's, made afresh for each run (a law keeps state), so one [`RunOptions`]
/// can run many times, on sweep workers too. It is written for one controller interface
/// (`interface`, [`crate::instrument::controller::ControllerInterface::name`]); what `make`
/// returns is that interface's law type, boxed, which the instrument takes back out.
#[derive(Clone)]
pub struct Law {
    /// The controller interface the law is written for.
    pub interface: &'static str,
    make: Arc<dyn Fn() -> Box<dyn Any + Send> + Send + Sync>,
}

impl Law {
    /// A law for the interface named `interface`; `make` gives a fresh one per run.
    pub fn new(
        interface: &'static str,
        make: impl Fn() -> Box<dyn Any + Send> + Send + Sync + 'static,
    ) -> Law {
        Law { interface, make: Arc::new(make) }
    }

    /// A fresh law, boxed as its interface's law type.
    pub fn make(&self) -> Box<dyn Any + Send> {
        (self.make)()
    }
}

/// One observed series of a run: its name (with its unit, `alpha_rad`), the values row after
/// row and how many columns a row has (1 for a scalar, 3 for a vector).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name, with its unit.
    pub name: &'static str,
    /// Values per row: 1 for a scalar, 3 for a vector.
    pub columns: usize,
    /// The values, row after row.
    pub values: Vec<f64>,
}

/// A run's observed samples, as its instrument keeps them.
pub trait Samples: std::fmt::Debug + Send + Sync + Any {
    /// Every series, `t_s` first, one row per observation.
    fn series(&self) -> Vec<Series>;
    /// The two series a programme's plots draw (`Part::trace`): (t in s, value in deg).
    fn trace(&self) -> [Vec<(f64, f64)>; 2];
    /// The samples as `Any`, for [`RunOutput::samples_as`].
    fn as_any(&self) -> &dyn Any;
    /// The unit of each column of `series` (`series.columns` of them, UCUM's ASCII form: `rad`,
    /// `m/s2`, `N.m`, `1` for a dimensionless value), for the run's samples file and `rig
    /// export`: by default the unit its name ends in
    /// ([`crate::output::export::columns::unit_of`]), none (empty) where it ends in none. An
    /// instrument gives here its vectors' units and those of names whose ending means something
    /// else.
    fn units(&self, series: &Series) -> Vec<&'static str> {
        let unit = crate::output::export::columns::unit_of(series.name).unwrap_or("");
        vec![unit; series.columns]
    }
}

/// The samples as the columns of their file (`<name>.samples.arrow`, `rig export`): each
/// series' values split into one column per value of a row
/// ([`crate::output::export::columns::column_names`]), with their units ([`Samples::units`]).
pub fn columns(s: &dyn Samples) -> Vec<crate::output::export::Column> {
    let mut out = Vec::new();
    for series in s.series() {
        let n = series.columns.max(1);
        let names = crate::output::export::column_names(series.name, n);
        let units = s.units(&series);
        for (k, name) in names.into_iter().enumerate() {
            out.push(crate::output::export::Column {
                name,
                series: series.name.to_string(),
                unit: units.get(k).copied().unwrap_or("").to_string(),
                values: series.values.iter().skip(k).step_by(n).copied().collect(),
            });
        }
    }
    out
}

/// A finished run: its summary and its samples.
#[derive(Debug)]
pub struct RunOutput {
    /// The run's summary.
    pub summary: RunSummary,
    /// The run's observed samples.
    pub samples: Box<dyn Samples>,
}

impl RunOutput {
    /// The instrument's own samples type, when it is `T`.
    pub fn samples_as<T: Samples>(&self) -> Option<&T> {
        self.samples.as_any().downcast_ref::<T>()
    }
}
