//! Flags every scenario command shares (`--mode`, `--scenario FILE|NAME`, `--instrument`,
//! `--set`) and the
//! flags of a run's outputs (`--out`, `--runs-dir`, `--force`, `--no-record`, `--no-plots`),
//! with what they resolve to: a scenario, and the directory a run writes into (the run
//! history, or exactly `--out DIR`).

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::config::source::Source;
use crate::output::history;
use clap::Args;
use std::path::PathBuf;

/// The correction modes `--mode` takes (shell completion offers them).
pub const MODES: [&str; 4] = ["none", "positional", "integral-positional", "integral"];

/// Which scenario a command works on: a built-in one (`--mode`, or a built-in name for
/// `--scenario`) or a file, with `--set` overrides.
#[derive(Args, Debug, Clone, Default)]
pub struct ScenarioArgs {
    /// The paper's built-in scenario for a correction mode (none → paper-none-phase0, positional →
    /// paper-positional-phase0, integral-positional → paper-integral-positional-phase90, integral →
    /// paper-integral).
    #[arg(long, value_name = "MODE", conflicts_with = "scenario", value_parser = clap::builder::PossibleValuesParser::new(MODES))]
    pub mode: Option<String>,
    /// A scenario file (TOML), or the name of a built-in scenario (`rig scenarios` lists them).
    #[arg(long, value_name = "FILE|NAME", value_hint = clap::ValueHint::FilePath)]
    pub scenario: Option<String>,
    /// An instrument's reference case (`rig scenarios` names each instrument's), as a built-in
    /// scenario; --set applies to it.
    #[arg(long, value_name = "INSTRUMENT", conflicts_with_all = ["mode", "scenario"], value_parser = clap::builder::PossibleValuesParser::new(crate::instruments::names()))]
    pub instrument: Option<String>,
    /// Override a scenario key, e.g. --set motion.roll_phase_deg=90 (repeatable, applied in
    /// order; a path given here is relative to the current directory).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

impl ScenarioArgs {
    /// Where the scenario comes from: `--instrument`'s reference case, `--mode`, `--scenario`,
    /// or `default_mode` when none is given (`None`: one is required).
    pub fn source(&self, default_mode: Option<&str>) -> Result<Source, RigError> {
        if let Some(name) = &self.instrument {
            let it = crate::instruments::named(name).ok_or_else(|| {
                RigError::input(format!(
                    "--instrument {name}: no such instrument (registered: {})",
                    crate::instruments::names().join(", ")
                ))
            })?;
            return Source::named(it.part().reference_scenario);
        }
        Source::choose(self.mode.as_deref(), self.scenario.as_deref(), default_mode)
    }

    /// The scenario, validated (its instrument's tables too, by its instrument), and its
    /// origin (file name or built-in name) for messages.
    pub fn load(&self, default_mode: Option<&str>) -> Result<(Scenario, String), RigError> {
        let src = self.source(default_mode)?;
        let s = crate::instruments::checked(src.load(&self.sets)?)
            .map_err(|e| crate::config::scenario::with_origin(&src.origin, e))?;
        Ok((s, src.origin))
    }
}

/// Where a run's results go and which of them are written.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Write exactly into this directory instead of the run history (an earlier run of the same
    /// name there is replaced only when it is the same scenario, or with --force; none of its
    /// files stay behind).
    #[arg(long, value_name = "DIR", value_hint = clap::ValueHint::DirPath)]
    pub out: Option<PathBuf>,
    /// Root of the run history: each run goes into RUNS_DIR/NAME/<UTC time>-<scenario hash>/,
    /// and RUNS_DIR/NAME/latest points at the newest.
    // The help text's `<UTC time>` is not HTML: rustdoc, not clap, would read it as a tag.
    #[allow(rustdoc::invalid_html_tags)]
    #[arg(long, value_name = "RUNS_DIR", default_value = "out", conflicts_with = "out", value_hint = clap::ValueHint::DirPath)]
    pub runs_dir: PathBuf,
    /// With --out: replace the results of a different run of the same name there.
    #[arg(long, requires = "out")]
    pub force: bool,
    /// Do not write the rerun recording.
    #[arg(long)]
    pub no_record: bool,
    /// Do not write the instrument's PNG and SVG plots (each instrument's own, which its page
    /// of the documentation names).
    #[arg(long)]
    pub no_plots: bool,
}

/// The directory one run writes into.
#[derive(Debug, Clone, PartialEq)]
pub struct RunTarget {
    pub dir: PathBuf,
    /// A new directory of the run history (else `--out DIR`).
    pub in_history: bool,
}

impl OutputArgs {
    /// The directory a run of `s` writes into: a new one of the history, or `--out DIR`.
    pub fn target(&self, s: &Scenario) -> RunTarget {
        match &self.out {
            Some(d) => RunTarget { dir: d.clone(), in_history: false },
            None => {
                let (_, hash) = crate::config::resolve::scenario_hash(s);
                RunTarget {
                    dir: history::new_run_dir(&self.runs_dir, &s.name, &hash),
                    in_history: true,
                }
            }
        }
    }
}

impl RunTarget {
    /// After a run of `name` wrote here (`recorded`: its recording; `drew`: the kinds of plot it
    /// wrote, its instrument's `Part::plots`, or none): points the history's `latest` at it, or,
    /// in `--out DIR`, removes what an earlier run of that name left and this one did not
    /// rewrite. Returns a note for stderr, if any.
    pub fn finish(
        &self,
        name: &str,
        recorded: bool,
        drew: &[&str],
    ) -> Result<Option<String>, RigError> {
        if self.in_history {
            history::set_latest(&self.dir)
        } else {
            history::remove_stale(&self.dir, name, recorded, (drew, &all_plot_kinds()))?;
            Ok(None)
        }
    }
}

/// Every registered instrument's kinds of plot (a run's directory may hold another
/// instrument's run of the same name before).
pub fn all_plot_kinds() -> Vec<&'static str> {
    let mut kinds = Vec::new();
    for i in crate::instruments::all() {
        for k in i.part().plots {
            if !kinds.contains(k) {
                kinds.push(*k);
            }
        }
    }
    kinds
}
