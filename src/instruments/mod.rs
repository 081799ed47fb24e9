//! The instruments on the deck, one folder each (everything of one instrument: its model
//! contract, plant, pipeline, closed forms, summary, recording, plots and comparison), and the
//! registry that lists them.
//!
//! The registry is [`ALL`], one line per instrument, plus what a program built on the rig
//! registers ([`register`], as `gyro_rig::cli::main_with(&[&MyInstrument])` does): the command
//! line, Python, sweeps and programmes find a scenario's instrument here by its name, and know
//! it only through [`Instrument`].

pub mod directional_gyro;
pub mod gyrocompass;
pub mod vertical_gyro;

use crate::base::error::RigError;
use crate::config::scenario::{MotionSource, Scenario};
use crate::instrument::{Instrument, RunOptions, RunOutput};
use std::sync::RwLock;

/// The rig's own instruments; the first is the default (a scenario that names none).
pub static ALL: &[&dyn Instrument] =
    &[&directional_gyro::DirectionalGyro, &gyrocompass::Gyrocompass, &vertical_gyro::VerticalGyro];

/// Instruments registered by a program built on the rig (its own crate's), after [`ALL`].
static EXTRA: RwLock<Vec<&'static dyn Instrument>> = RwLock::new(Vec::new());

/// Registers instruments of the caller's besides [`ALL`], once per process, with the scenarios
/// and models each carries ([`Instrument::builtins`]); an instrument whose name is already
/// registered is refused (a name is the instrument's key in scenarios and summaries), and so is
/// a built-in file's name the rig already carries.
pub fn register(extra: &[&'static dyn Instrument]) -> Result<(), RigError> {
    let mut list = EXTRA.write().expect("no panics while holding the lock");
    for &i in extra {
        let name = i.part().name;
        if ALL.iter().chain(list.iter()).any(|j| j.part().name == name) {
            return Err(RigError::input(format!(
                "instrument {name:?} is registered twice (an instrument's name is its key)"
            )));
        }
        crate::config::builtin::register(i.builtins()).map_err(RigError::input)?;
        list.push(i);
    }
    Ok(())
}

/// Every registered instrument: [`ALL`], then the caller's.
pub fn all() -> Vec<&'static dyn Instrument> {
    let extra = EXTRA.read().expect("no panics while holding the lock");
    ALL.iter().copied().chain(extra.iter().copied()).collect()
}

/// The default instrument: the one a scenario without `instrument` puts on the deck.
pub fn default() -> &'static dyn Instrument {
    ALL[0]
}

/// The names of the registered instruments, in order.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|i| i.part().name).collect()
}

/// The registered instrument named `name`.
pub fn named(name: &str) -> Option<&'static dyn Instrument> {
    all().into_iter().find(|i| i.part().name == name)
}

/// The instrument a scenario names (`instrument`; none: the default), or bad input naming the
/// known ones.
pub fn of(s: &Scenario) -> Result<&'static dyn Instrument, RigError> {
    match s.instrument.as_deref() {
        None => Ok(default()),
        Some(name) => named(name).ok_or_else(|| {
            RigError::input(format!(
                "instrument = {name:?}: no such instrument (known: {})",
                names().join(", ")
            ))
        }),
    }
}

/// The scenario with its instrument checked: a known one (its name left out when it is the
/// default, as a scenario that names none), and its tables its own, each read and written back
/// in its canonical form by the instrument ([`Instrument::check_table`]); a motion from outside
/// only for an instrument that takes one ([`Instrument::motion_inputs`]). Bad input names the
/// key (a table that is not the instrument's is an unknown key).
pub fn checked(mut s: Scenario) -> Result<Scenario, RigError> {
    let it = of(&s)?;
    takes_motion(it, s.motion.source == MotionSource::Inputs)?;
    if s.instrument.as_deref() == Some(default().part().name) {
        s.instrument = None;
    }
    let own = it.part().table;
    let tables = std::mem::take(&mut s.tables);
    for (key, table) in tables {
        if Some(key.as_str()) != own {
            let owner = all().into_iter().find(|i| i.part().table == Some(key.as_str()));
            let why = match owner {
                Some(o) => format!(
                    "the table of instrument = {:?}, and this scenario's instrument is {:?}",
                    o.part().name,
                    it.part().name
                ),
                None => {
                    // The scenario's own keys, and every instrument's table.
                    let mut allowed: Vec<&str> = crate::config::scenario::KEYS.to_vec();
                    allowed.extend(all().iter().filter_map(|i| i.part().table));
                    format!(
                        "unknown field `{key}`, expected one of {}",
                        allowed.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                    )
                }
            };
            return Err(RigError::input(format!("key {key}: {why}")));
        }
        if let Some(canonical) = it.check_table(&table).map_err(RigError::input)? {
            s.tables.insert(key, canonical);
        }
    }
    Ok(s)
}

/// Runs a scenario on its instrument: the one entry point of a run for the command line,
/// Python, sweeps and programmes. A motion from outside (in the scenario or in `o`) only for
/// an instrument that takes one: it is never dropped.
/// A run with an output directory keeps its samples there beside its summary, whole or partial
/// as it ended (`<name>.samples.arrow`, crate::output::export::record), for `rig export` and
/// `gyro_rig.load`.
pub fn run(s: &Scenario, o: &RunOptions) -> Result<RunOutput, RigError> {
    use crate::output::export::record;
    let it = of(s)?;
    takes_motion(it, s.motion.source == MotionSource::Inputs || o.motion.is_some())?;
    let out = it.run(s, o)?;
    if let Some(dir) = &o.out_dir {
        let columns = crate::instrument::options::columns(out.samples.as_ref());
        record::write(&record::samples_file(dir, &s.name), &columns)?;
    }
    Ok(out)
}

/// `Ok` unless a motion from outside is asked for (`asked`) of an instrument that takes none;
/// then bad input with the instrument's reason ([`Instrument::motion_inputs`]).
fn takes_motion(it: &dyn Instrument, asked: bool) -> Result<(), RigError> {
    match it.motion_inputs() {
        Err(why) if asked => Err(RigError::input(format!(
            "motion.source = \"inputs\" (the deck's motion from outside the rig): instrument = \"{}\" does not take it: {why}",
            it.part().name
        ))),
        _ => Ok(()),
    }
}

/// `Ok` when `front` serves the scenario's instrument (`serves` of it is `Ok`); else bad input
/// naming the scenario (`origin`), the instrument, the instrument's own reason and the
/// instruments `front` does serve.
pub fn require(
    s: &Scenario,
    front: &str,
    origin: &str,
    serves: impl Fn(&dyn Instrument) -> Result<(), &'static str>,
) -> Result<&'static dyn Instrument, RigError> {
    let it = of(s)?;
    let Err(why) = serves(it) else {
        return Ok(it);
    };
    let allowed: Vec<String> = all()
        .into_iter()
        .filter(|i| serves(*i).is_ok())
        .map(|i| format!("instrument = \"{}\"", i.part().name))
        .collect();
    Err(RigError::input(format!(
        "{origin}: instrument = \"{}\" is not supported by `{front}`: {why}; allowed here: {}",
        it.part().name,
        if allowed.is_empty() { "none".to_string() } else { allowed.join(", ") }
    )))
}

/// Whether a summary's `instrument` (absent: the default) is the default instrument's: a
/// record written for the default names none, as its scenario does.
pub fn is_default(name: &str) -> bool {
    name == default().part().name
}
