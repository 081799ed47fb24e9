//! `rig scenarios` and `rig motion`.

use crate::base::error::RigError;
use crate::cli::args::ScenarioArgs;
use crate::cli::commands::exit::load;
use crate::config::builtin;
use crate::config::source::Source;
use std::path::PathBuf;

/// `rig scenarios`: the built-in scenarios with their descriptions.
pub fn scenarios_cmd() -> Result<i32, RigError> {
    for name in builtin::names() {
        let s = Source::named(name)?.load(&[])?;
        println!("{name}\n    {}", s.description);
    }
    println!(
        "(rig run --scenario NAME, or any command's --scenario NAME; `rig check NAME --print > NAME.toml` to start a file from one)"
    );
    Ok(0)
}

/// `rig motion`.
pub fn motion_cmd(
    which: &ScenarioArgs,
    rate_hz: f64,
    out: Option<PathBuf>,
) -> Result<i32, RigError> {
    let (s, _) = load(which, None)?;
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e4) {
        return Err(RigError::input(format!("--rate-hz {rate_hz}: must be within (0, 10000]")));
    }
    let note =
        format!("deck motion of scenario {}, written by `rig motion` at {rate_hz} Hz", s.name);
    let text =
        crate::motion::DeckMotion::of(&s.resolve()).csv(s.sim.duration_s, rate_hz, Some(&note));
    match out {
        Some(p) => crate::output::files::write_atomic(&p, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(0)
}
