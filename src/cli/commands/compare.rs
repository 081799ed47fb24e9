//! `rig compare` and `rig analytic`: the scenario's instrument's three models side by side,
//! and its closed forms alone.

use crate::base::error::RigError;
use crate::base::interrupt;
use crate::cli::args::ScenarioArgs;
use crate::cli::commands::exit::{compare_exit, load};
use crate::config::scenario;
use crate::instrument::options::RunOptions;
use crate::output::history;

/// `rig compare`: all three models, or with `--run` the closed form and the simplified
/// model of a finished run's scenario beside its multibody numbers.
pub fn compare_cmd(
    which: &ScenarioArgs,
    run: Option<&str>,
    runs_dir: &std::path::Path,
    json: bool,
) -> Result<i32, RigError> {
    let (s, origin, finished) = match run {
        Some(r) => {
            let path = history::resolve(r, runs_dir)?;
            let v = history::read_summary(&path)?;
            let origin = path.display().to_string();
            let s = crate::config::source::from_summary(&v, &origin)
                .and_then(crate::instruments::checked)
                .map_err(|e| scenario::with_origin(&origin, e))?;
            (s, origin, Some(v))
        }
        None => {
            let (s, origin) = load(which, None)?;
            (s, origin, None)
        }
    };
    let it = crate::instruments::of(&s)?;
    if finished.is_none() {
        interrupt::install()?;
    }
    let c = it
        .compare(&s, &RunOptions::default(), finished.as_ref().map(|v| (v, origin.as_str())))
        .map_err(|e| scenario::with_origin(&origin, e))?;
    if json {
        println!("{}", c.json);
    } else {
        print!("{}", c.table);
    }
    Ok(compare_exit(c.multibody.as_ref().map(|m| m.head()), c.diverged, c.interrupted))
}

/// `rig analytic`: the closed forms of the scenario's instrument.
pub fn analytic_cmd(which: &ScenarioArgs) -> Result<i32, RigError> {
    let (s, origin) = load(which, None)?;
    let report =
        crate::instruments::of(&s)?.analytic(&s).map_err(|e| scenario::with_origin(&origin, e))?;
    println!("{report}");
    Ok(0)
}
