//! What an instrument is, in names and words ([`Part`]): the data the shared rig lays out
//! without knowing the instrument — its name and table in a scenario, its docs and model, the
//! fields a programme may judge, its headline number, its plots, the columns of a sweep and of
//! `rig runs`.

/// An instrument's names, words and columns (docs/instruments.md).
#[derive(Debug, Clone, Copy)]
pub struct Part {
    /// Its name in a scenario (`instrument = "…"`) and on the command line.
    pub name: &'static str,
    /// Its own scenario table (`[compass]`), if it has one.
    pub table: Option<&'static str>,
    /// Its documentation page.
    pub docs: &'static str,
    /// The built-in model (`sim.model_path` default) and the names a model must have.
    pub model: &'static str,
    /// The names (joints, bodies, actuators, …) a model must have.
    pub model_names: &'static [&'static str],
    /// What it reads and the laws that act on it (the loop), in words.
    pub sensor: &'static str,
    /// The laws that act on it, in words.
    pub laws: &'static str,
    /// What its recording holds.
    pub recording: &'static str,
    /// The built-in scenario `rig run --instrument NAME` runs.
    pub reference_scenario: &'static str,
    /// The summary fields a programme's criterion may judge (dotted paths into the summary
    /// JSON), and the closed forms it may compare them with.
    pub fields: &'static [&'static str],
    /// The closed forms (dotted paths) a criterion may compare the fields with.
    pub references: &'static [&'static str],
    /// Its headline number: what a sweep plots and prints first.
    pub headline: Headline,
    /// The columns `rig runs` lists for each run: (header, unit, summary path).
    pub runs_columns: &'static [(&'static str, &'static str, &'static str)],
    /// The plots a run writes into its directory, `<name>-<kind>.png` and `.svg`.
    pub plots: &'static [&'static str],
    /// A programme's two plots of its runs' series.
    pub trace: TraceLabels,
    /// The columns of `sweep.csv` (and of a sweep's rows in `sweep.json`), in order.
    pub sweep_columns: &'static [SweepColumn],
    /// What `rig sweep` prints per point: the title of its numbers and (header, column, width)
    /// of each.
    pub sweep_table: (&'static str, &'static [(&'static str, &'static str, usize)]),
    /// Sweep columns renamed, (old, new): still read under the old name for one release — an
    /// old `sweep.json` loads (`rig sweep --resume`, `rig sweep merge`) with its columns renamed, Python's
    /// `Sweep.columns` and `Sweep.statistics` answer the old key — each with a deprecation note
    /// on stderr (docs/results.md#renamed-fields). Empty for an instrument that renamed none.
    pub renamed_columns: &'static [(&'static str, &'static str)],
    /// The rows a programme's report shows of each run's instrument as simulated, after its
    /// model and before the timestep: (label, summary path), the path a JSON pointer to a text
    /// when it starts with `/`, else a dotted path to a number; "—" where a run has none.
    pub report_rows: &'static [(&'static str, &'static str)],
}

impl Part {
    /// The current name of a sweep column given by its old name ([`Part::renamed_columns`]),
    /// `None` when `name` is no old name.
    pub fn renamed_column(&self, name: &str) -> Option<&'static str> {
        self.renamed_columns.iter().find(|(old, _)| *old == name).map(|(_, new)| *new)
    }
}

/// The headline number of an instrument.
#[derive(Debug, Clone, Copy)]
pub struct Headline {
    /// The summary field and its closed form (dotted paths).
    pub field: &'static str,
    /// Its closed form (a dotted path into the summary).
    pub reference: &'static str,
    /// Its name and unit in labels (`drift`, `deg/h`), and the file stem of a sweep's plots.
    pub label: &'static str,
    /// Its unit in labels.
    pub unit: &'static str,
    /// The file stem of a sweep's plots of it.
    pub stem: &'static str,
    /// The sweep columns of the multibody value, the simplified model's and the closed form's,
    /// and the simplified model's name in a legend.
    pub multibody: &'static str,
    /// The sweep column of the simplified model's value.
    pub simplified: &'static str,
    /// The sweep column of the closed form's value.
    pub closed_form: &'static str,
    /// The simplified model's name in a legend.
    pub simplified_label: &'static str,
}

/// One column of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepColumn {
    /// Its name (the header in `sweep.csv`).
    pub name: &'static str,
    /// Written only when some row has a value for the column named here (the turn's columns,
    /// only for a turning vehicle); `None`: always written. A row without a value leaves a
    /// column written only so out of its JSON as well.
    pub when: Option<&'static str>,
}

impl SweepColumn {
    /// A column always written.
    pub const fn always(name: &'static str) -> SweepColumn {
        SweepColumn { name, when: None }
    }
}

/// How a programme plots its runs' two series ([`crate::instrument::Samples::trace`]).
#[derive(Debug, Clone, Copy)]
pub struct TraceLabels {
    /// Each plot's file suffix (`<test>-<suffix>.png`), its title word, and its y-axis label.
    pub files: [&'static str; 2],
    /// Each plot's title word.
    pub titles: [&'static str; 2],
    /// Each plot's y-axis label.
    pub y_labels: [&'static str; 2],
    /// What the series are of, in the titles ("H").
    pub of: &'static str,
    /// The fields a criterion draws on each plot, each with whether it is a rate per hour
    /// (drawn as the line ±L·t; otherwise a level).
    pub drawn: [&'static [(&'static str, bool)]; 2],
}
