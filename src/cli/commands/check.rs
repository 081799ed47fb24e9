//! `rig check`: a scenario validated against its instrument's model (the MJCF meets the
//! instrument's contract, the timestep resolves its fastest modes) without running it, and
//! `rig check --model FILE`: an MJCF against an instrument's model contract.

use crate::base::error::RigError;
use crate::cli::args::ScenarioArgs;
use crate::cli::commands::exit::load;
use crate::config::scenario;
use crate::instrument::Instrument;
use std::path::{Path, PathBuf};

/// `rig check FILE|NAME [--model M.xml] [--print]`: validates the scenario and everything that
/// depends on the model (MJCF, timestep bound), by its instrument. With `--print` the resolved
/// scenario is the whole of stdout (a file that reads back) and the "ok" line goes to stderr.
pub fn check_cmd(
    file: Option<String>,
    mut which: ScenarioArgs,
    model: Option<PathBuf>,
    print: bool,
) -> Result<i32, RigError> {
    which
        .sets
        .extend(model.iter().map(|m| format!("sim.model_path={:?}", m.display().to_string())));
    if file.is_some() {
        which.scenario = file;
    }
    let (s, origin) = load(&which, None)?;
    let it = crate::instruments::of(&s)?;
    // The model's contract first, so that every breach is named, not just the first.
    if let Some(m) = &model {
        model_contract(m, &[it])?;
    }
    let detail = it.check(&s).map_err(|e| scenario::with_origin(&origin, e))?;
    let ok = format!("{origin}: ok ({}, {detail})", s.name);
    if print {
        let (text, hash) = crate::config::resolve::scenario_hash(&s);
        eprintln!("{ok}");
        println!("# resolved scenario {} from {origin} (scenario hash {hash})\n{text}", s.name);
    } else {
        println!("{ok}");
    }
    Ok(0)
}

/// `rig check --model FILE.xml`: loads the MJCF and checks it against every registered
/// instrument's model contract; ok when it meets one (naming which), else bad input listing
/// every breach of each contract, the closest first.
pub fn check_model(path: &Path) -> Result<i32, RigError> {
    let name = model_contract(path, &crate::instruments::all())?;
    println!("{}: ok (meets the {name} model contract)", path.display());
    Ok(0)
}

/// Loads an MJCF and checks it against the contracts of `instruments`: the name of the first it
/// meets, or bad input naming every missing or wrong element of each.
fn model_contract(path: &Path, instruments: &[&dyn Instrument]) -> Result<&'static str, RigError> {
    let origin = path.display().to_string();
    let m = crate::physics::model::load_model(&origin)
        .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
    let mut breaches: Vec<(&'static str, &'static str, Vec<String>)> = Vec::new();
    for it in instruments {
        let problems = it.model_problems(&m);
        if problems.is_empty() {
            return Ok(it.part().name);
        }
        breaches.push((it.part().name, it.part().docs, problems));
    }
    breaches.sort_by_key(|(_, _, p)| p.len());
    let text: Vec<String> = breaches
        .iter()
        .map(|(name, docs, problems)| {
            format!("the {name} model contract ({docs}):\n  - {}", problems.join("\n  - "))
        })
        .collect();
    Err(RigError::input(format!("model {origin} does not meet {}", text.join("\nnor "))))
}
