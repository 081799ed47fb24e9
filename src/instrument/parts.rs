//! Which part an instrument is, and what the commands ask of all of them.

use crate::instrument::part::Part;
use crate::instruments::gyrocompass::config::Instrument;

/// The part an instrument is.
pub fn of(instrument: Instrument) -> &'static Part {
    match instrument {
        Instrument::DirectionalGyro => &crate::instruments::directional_gyro::part::PART,
        Instrument::Gyrocompass => &crate::instruments::gyrocompass::part::PART,
    }
}

/// `Ok` when `rig COMMAND` supports `instrument`; else the message of bad input: the scenario
/// (`origin`), the instrument, why not, and the instruments the command allows.
pub fn require(instrument: Instrument, command: &str, origin: &str) -> Result<(), String> {
    let Some(why) = of(instrument).refusal(command) else {
        return Ok(());
    };
    let allowed: Vec<String> = Instrument::ALL
        .into_iter()
        .filter(|i| of(*i).refusal(command).is_none())
        .map(|i| format!("instrument = \"{}\"", i.as_str()))
        .collect();
    Err(format!(
        "{origin}: instrument = \"{}\" is not supported by `rig {command}`: {why}; allowed here: {}",
        instrument.as_str(),
        allowed.join(", ")
    ))
}
