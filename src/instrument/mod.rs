//! The contract every instrument on the deck implements (docs/instruments.md), and all the
//! shared rig knows of one: the [`Instrument`] trait, what it is in names and words
//! ([`part::Part`]), how it is run and what a run gives back ([`options`]), its summary's
//! shared head ([`summary`]), its controller interface ([`controller`]) and its own dialect for
//! the front ends from outside, if it has one ([`dialect`]), the run behind an FMU of it
//! ([`fmu_run`]), what its comparison and bench give
//! back ([`report`], [`mod@bench`]), and the deck-drive loop an instrument's pipeline steps its
//! plant with ([`runner`]).
//!
//! An instrument lives in a folder of its own (`src/instruments/<name>/`, or a crate of its own)
//! and is registered with one line (`crate::instruments::ALL`, or
//! `gyro_rig::cli::main_with(&[&MyInstrument])`); the command line, Python, sweeps and
//! programmes reach it only through this trait.

pub mod bench;
pub mod controller;
pub mod dialect;
pub mod fmu_run;
pub mod options;
pub mod part;
pub mod report;
pub mod runner;
pub mod summary;

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
pub use bench::{Bench, BenchOptions};
pub use controller::{ControllerInterface, Driven, Signal, VectorLaw, take_vector, vector_law};
pub use options::{Invocation, Law, RunOptions, RunOutput, Samples, Series};
pub use part::{Headline, Part, SweepColumn, TraceLabels};
pub use report::{BenchReport, Comparison};
pub use summary::{Head, InstrumentSummary, RunSummary};

/// One point of a sweep as its instrument computes it: the values of its columns
/// (`Part::sweep_columns`, by name; `None` where a model gives none) and the multibody run.
#[derive(Debug)]
pub struct SweepPoint {
    /// Each column's value (`Part::sweep_columns`, by name; `None` where a model gives none).
    pub values: Vec<(&'static str, Option<f64>)>,
    /// The multibody run's summary, or why it did not run.
    pub run: Result<RunSummary, RigError>,
}

impl SweepPoint {
    /// A point whose columns are read by name: `simplified.NAME` from the simplified model's
    /// fields (`simplified`, by the summary's names), every other column from the run's summary
    /// JSON; no values when the run failed (the run says why).
    pub fn from_summary(
        columns: &[&'static str],
        simplified: &serde_json::Value,
        run: Result<RunSummary, RigError>,
    ) -> SweepPoint {
        use crate::instrument::summary::field;
        let values = match &run {
            Ok(sum) => {
                let json = sum.value();
                columns
                    .iter()
                    .map(|name| {
                        let v = match name.strip_prefix("simplified.") {
                            Some(f) => field(simplified, f),
                            None => field(&json, name),
                        };
                        (*name, v)
                    })
                    .collect()
            }
            Err(_) => Vec::new(),
        };
        SweepPoint { values, run }
    }
}

/// An instrument: what differs between the instruments the rig tests, as behaviour. The
/// scenario handed to each method has been checked by the registry
/// (`crate::instruments::checked`): its instrument is this one and its tables are its own.
pub trait Instrument: Send + Sync {
    /// What it is, in names and words: its name, docs, model and the names the model must have,
    /// the summary fields a programme may judge and their closed forms, its headline number, its
    /// plots and its sweep columns.
    fn part(&self) -> &Part;

    /// Reads and checks its own scenario table (`Part::table`, e.g. `[compass]`) as the file and
    /// `--set` gave it; returns it in its canonical form (every key at its default left out;
    /// `None` when nothing is left), which is what the scenario writes back and hashes. Bad input
    /// is a message naming the key, the value and the allowed range. Without a table of its
    /// own an instrument has nothing to read.
    fn check_table(&self, table: &toml::Value) -> Result<Option<toml::Value>, String> {
        let _ = table;
        Err(format!("instrument = {:?} has no table of its own", self.part().name))
    }

    /// `rig check`: sets the scenario up against the instrument's model (the MJCF loads and meets
    /// its contract, the timestep resolves its fastest modes) without running it; the words `rig
    /// check` prints after the scenario's name (its loop and ω_n·dt).
    fn check(&self, s: &Scenario) -> Result<String, RigError>;

    /// `rig check --model FILE`: every breach of its model contract in a loaded MJCF (a missing
    /// joint, a wrong joint type, an actuator on the wrong joint), empty when it meets it.
    fn model_problems(&self, m: &mujoco_rs::prelude::MjModel) -> Vec<String>;

    /// Runs the scenario: its pipeline, with the outputs, the law and the watch of `o`.
    fn run(&self, s: &Scenario, o: &RunOptions) -> Result<RunOutput, RigError>;

    /// `rig analytic`: its closed forms of the scenario, with what they were computed from, as
    /// the JSON text the command prints (indented).
    fn analytic(&self, s: &Scenario) -> Result<String, RigError>;

    /// Its simplified model's numbers of the scenario, by the run summary's field names.
    fn simplified(&self, s: &Scenario) -> Result<serde_json::Value, RigError>;

    /// `rig compare`: closed form, simplified model and the multibody run side by side; the run
    /// made as `o` says, or (`finished`: a finished run's summary JSON and where it is from, `rig
    /// compare --run`) taken from that run.
    fn compare(
        &self,
        s: &Scenario,
        o: &RunOptions,
        finished: Option<(&serde_json::Value, &str)>,
    ) -> Result<Comparison, RigError>;

    /// One point of a sweep: its columns' values and the multibody run made as `o` says.
    fn sweep_point(&self, s: &Scenario, o: &RunOptions) -> SweepPoint;

    /// The closed form of the headline number at a scenario (the dense curve of a sweep's plot),
    /// from the resolved inputs alone; `None` where it has none.
    fn headline_closed_form(&self, s: &Scenario) -> Option<f64>;

    /// The closed form a programme's criterion on `field` is judged against when it names none:
    /// by default the same name under `analytic.`, if the instrument has it.
    fn default_reference(&self, field: &str) -> Option<String> {
        let r = format!("analytic.{field}");
        self.part().references.contains(&r.as_str()).then_some(r)
    }

    /// Its controller interface: the named signals a law from outside the rig reads and writes
    /// (a Rust or Python law, `rig serve`'s lock-step client, an FMU's master); `Err` says why it
    /// has none, and every front end that would hand it a law refuses with that reason.
    fn controller(&self) -> Result<&'static ControllerInterface, &'static str>;

    /// Its own dialect for a law from outside (`rig serve`'s frames, `rig fmu`'s variables), which
    /// those front ends speak in place of its controller interface's generic frames and
    /// variables; `None` (the default): they speak the interface's.
    fn dialect(&self) -> Option<&'static dyn dialect::Dialect> {
        None
    }

    /// Whether it takes the deck's motion from outside (`motion.source = "inputs"`,
    /// docs/scenario.md#motion-from-outside: an FMU's motion inputs, a Python callable,
    /// [`RunOptions::motion`]): its pipeline takes the feed ([`crate::motion::feed::take`]),
    /// drives its deck from the received motion and reports it (`Head::motion_inputs`). `Err`
    /// says why not, and a scenario of it with a motion from outside is refused with that reason
    /// ([`crate::instruments::checked`]). By default it does not.
    fn motion_inputs(&self) -> Result<(), &'static str> {
        Err("its pipeline drives the deck from a prescribed motion only: it takes no feed of a \
             motion from outside")
    }

    /// Its bench (`rig bench`): its rig loop against the bare MuJoCo step of its own model and its
    /// other variants; `Err` says why it has none.
    fn bench(&self) -> Result<&dyn Bench, &'static str>;

    /// The scenarios and models it carries besides the rig's (`--scenario NAME`,
    /// `sim.model_path = "builtin:NAME"`, its `Part::reference_scenario` and `Part::model`):
    /// an instrument in a crate of its own embeds its files here, as the rig embeds its own
    /// (`crate::config::builtin`), so that they are found from any directory. Registered with the
    /// instrument; none by default.
    fn builtins(&self) -> crate::config::builtin::Builtins {
        crate::config::builtin::Builtins::default()
    }
}
