//! The FMU of an instrument whose law from outside is a vector law over its controller
//! interface (an instrument without a dialect of its own, `Instrument::dialect`): its
//! variables, generated from the interface's signals (docs/fmu.md#any-instruments-interface).
//!
//! Two kinds, by the scenario's motion:
//! - **the law from the master** (the deck's motion prescribed): the interface's observations
//!   are outputs, its actuations inputs, held over each communication step;
//! - **the deck's motion from the master** (`motion.source = "inputs"`): the motion inputs of
//!   [`crate::transport::fmi::motion_ports`], the instrument's own built-in law. Not both at once: the
//!   instrument's observations at a control instant read the deck's motion over the coming
//!   step (the compass's level sensor, the specific force at mid-step), which a master gives
//!   only with the `fmi2DoStep` that follows those observations.
//!
//! Both have the summary fields a programme may judge (`Part::fields`) as outputs once the run
//! is complete, `run_complete`, and the scenario's parameters
//! ([`crate::transport::fmi::parameters`]).

use crate::config::scenario::{MotionSource, Scenario};
use crate::instrument::controller::ControllerInterface;
use crate::transport::fmi::{self, Head};

/// The first observation's value reference (observation i is `FIRST_OBSERVATION_VR + i`).
pub const FIRST_OBSERVATION_VR: u32 = 0;
/// The first actuation's value reference.
pub const FIRST_ACTUATION_VR: u32 = 50;
/// The first summary field's value reference (`summary.<field>`, in `Part::fields` order).
pub const FIRST_SUMMARY_VR: u32 = 200;
/// `run_complete` (Boolean).
pub const RUN_COMPLETE_VR: u32 = 299;

/// What the master gives such an FMU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Takes {
    /// The actuations (its law); the deck's motion is the scenario's.
    Law,
    /// The deck's motion; the law is the instrument's own.
    Motion,
}

/// What a scenario's FMU takes from the master.
pub fn takes(s: &Scenario) -> Takes {
    if s.motion.source == MotionSource::Inputs { Takes::Motion } else { Takes::Law }
}

/// The variable of an observation, actuation or summary field by value reference: its kind
/// and index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Port {
    Observation(usize),
    Actuation(usize),
    Summary(usize),
}

/// The port at `vr` of an FMU of `iface` with `fields` summary fields taking `takes`.
pub fn port(vr: u32, iface: &ControllerInterface, fields: usize, takes: Takes) -> Option<Port> {
    let within =
        |first: u32, n: usize| vr.checked_sub(first).map(|i| i as usize).filter(|&i| i < n);
    let law = takes == Takes::Law;
    if let Some(i) = within(FIRST_OBSERVATION_VR, iface.observations.len()).filter(|_| law) {
        return Some(Port::Observation(i));
    }
    if let Some(i) = within(FIRST_ACTUATION_VR, iface.actuations.len()).filter(|_| law) {
        return Some(Port::Actuation(i));
    }
    within(FIRST_SUMMARY_VR, fields).map(Port::Summary)
}

/// The `summary.<field>` variable's name of a summary field.
pub fn summary_name(field: &str) -> String {
    format!("summary.{field}")
}

/// `modelDescription.xml` of the FMU of an instrument (`what`, in words) with the controller
/// interface `iface` and the summary fields `fields`, for scenario `s`.
pub fn model_description(
    s: &Scenario,
    iface: &ControllerInterface,
    fields: &[&str],
    what: &str,
    (model_identifier, guid, generation_tool): (&str, &str, &str),
) -> String {
    let params = fmi::parameters(s);
    let takes = takes(s);
    let law = takes == Takes::Law;
    let signals = iface.observations.iter().chain(iface.actuations).filter(|_| law);
    let units = signals
        .map(|g| g.unit)
        .chain(params.iter().map(|p| p.unit))
        .chain(fields.iter().map(|f| fmi::unit_of(f)))
        .collect();
    // The law runs at every step: the default communication step is the timestep.
    let head = Head {
        model_identifier,
        guid,
        generation_tool,
        what,
        step_s: s.sim.timestep_s,
        states: false,
    };
    let mut x = fmi::header(&s.name, s.sim.duration_s, &head, units);
    let mut index = 0;
    let mut outputs = Vec::new();
    let calculated = ("output", "continuous", " initial=\"calculated\"");
    if law {
        for (i, o) in iface.observations.iter().enumerate() {
            index += 1;
            outputs.push(index);
            let vr = FIRST_OBSERVATION_VR + i as u32;
            let what = format!(
                "{} (at the coming control instant, the communication point; after the run's last step the last one)",
                o.description
            );
            let ty = format!("<Real{}/>", fmi::unit_attribute(o.unit));
            x += &fmi::variable(index, o.name, vr, calculated, &what, &ty);
        }
        for (j, a) in iface.actuations.iter().enumerate() {
            index += 1;
            let vr = FIRST_ACTUATION_VR + j as u32;
            let what = format!("{} (held over the communication step)", a.description);
            let ty = format!("<Real start=\"0\"{}/>", fmi::unit_attribute(a.unit));
            x += &fmi::variable(index, a.name, vr, ("input", "continuous", ""), &what, &ty);
        }
    } else {
        x += &fmi::motion_variables(&mut index);
    }
    for (j, f) in fields.iter().enumerate() {
        index += 1;
        outputs.push(index);
        let vr = FIRST_SUMMARY_VR + j as u32;
        let what = format!(
            "the run's summary field {f} once the run is complete (0 before; NaN where the summary has none)"
        );
        let ty = format!("<Real{}/>", fmi::unit_attribute(fmi::unit_of(f)));
        x += &fmi::variable(index, &summary_name(f), vr, calculated, &what, &ty);
    }
    index += 1;
    outputs.push(index);
    x += &fmi::variable(
        index,
        "run_complete",
        RUN_COMPLETE_VR,
        ("output", "discrete", " initial=\"calculated\""),
        "true once the run has reached sim.duration_s and its summary fields are set",
        "<Boolean/>",
    );
    x += &fmi::parameter_variables(&params, &mut index);
    x += &fmi::structure(&outputs);
    x
}

// The ranges do not overlap: 50 observations, 50 actuations, the motion inputs, 99 summary
// fields, then the parameters.
const _: () = assert!(
    FIRST_ACTUATION_VR + 50 <= fmi::FIRST_MOTION_VR
        && fmi::FIRST_MOTION_VR + crate::motion::received::N_INPUTS as u32 <= FIRST_SUMMARY_VR
        && FIRST_SUMMARY_VR + 99 <= RUN_COMPLETE_VR
        && RUN_COMPLETE_VR < fmi::FIRST_PARAMETER_VR
);

#[cfg(test)]
mod tests {
    use super::*;

    /// Every instrument's interface and summary fields fit their ranges, and each port's value
    /// reference maps back to it.
    #[test]
    fn every_interface_fits() {
        for it in crate::instruments::ALL {
            let (Ok(iface), fields) = (it.controller(), it.part().fields) else { continue };
            assert!(iface.observations.len() <= 50 && iface.actuations.len() <= 50);
            assert!(fields.len() <= 99, "{}", it.part().name);
            let n = fields.len();
            for i in 0..iface.observations.len() {
                let vr = FIRST_OBSERVATION_VR + i as u32;
                assert_eq!(port(vr, iface, n, Takes::Law), Some(Port::Observation(i)));
                assert_eq!(port(vr, iface, n, Takes::Motion), None);
            }
            for j in 0..iface.actuations.len() {
                let vr = FIRST_ACTUATION_VR + j as u32;
                assert_eq!(port(vr, iface, n, Takes::Law), Some(Port::Actuation(j)));
            }
            assert_eq!(
                port(FIRST_SUMMARY_VR + n as u32 - 1, iface, n, Takes::Motion),
                Some(Port::Summary(n - 1))
            );
            assert_eq!(port(FIRST_SUMMARY_VR + n as u32, iface, n, Takes::Law), None);
        }
    }
}
