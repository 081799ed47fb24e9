//! The directional gyro's FMU variables (docs/fmu.md), shared by `rig fmu` (its
//! `modelDescription.xml`, through the gyro's dialect) and the run behind its FMU
//! ([`super::fmu_run`], which maps value references to the rig's state): its inputs and outputs, their value references, units
//! and descriptions; the parameters and the motion inputs are every FMU's
//! (`crate::transport::fmi`).
//!
//! Inputs are the correction torques, read by the rig's digital layer at its control instants;
//! outputs are the instrument's state after each `fmi2DoStep` and the reading the law gets next.

use crate::config::scenario::{MotionSource, Scenario};
use crate::transport::fmi::{self, Head};

/// Value references of the torque inputs; the outputs follow ([`PORTS`]).
pub const OUTER_TORQUE_VR: u32 = 0;
pub const INNER_TORQUE_VR: u32 = 1;

/// An input or output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Port {
    pub vr: u32,
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub input: bool,
    /// Boolean (else Real).
    pub boolean: bool,
}

const fn real(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Port {
    Port { vr, name, unit, description, input: false, boolean: false }
}

/// Inputs and outputs, in value-reference order. Names that scripts rely on:
/// `outer_torque_n_m`, `inner_torque_n_m`, `sensor_rad`, `alpha_rad`, `beta_rad`, `h_n_m_s`.
pub const PORTS: &[Port] = &[
    Port {
        input: true,
        ..real(
            OUTER_TORQUE_VR,
            "outer_torque_n_m",
            "N.m",
            "correction torque about the outer axis; positive raises H",
        )
    },
    Port {
        input: true,
        ..real(
            INNER_TORQUE_VR,
            "inner_torque_n_m",
            "N.m",
            "torque about the inner axis; positive turns H clockwise",
        )
    },
    real(
        2,
        "sensor_rad",
        "rad",
        "the reading the law gets at the next control instant (after bias, noise, resolution); between instants the last one",
    ),
    real(
        3,
        "raw_sensor_rad",
        "rad",
        "the same sensor before its imperfections, at the current state",
    ),
    real(4, "alpha_rad", "rad", "azimuth of H, clockwise from North in the level frame, unwrapped"),
    real(5, "beta_rad", "rad", "elevation of H above the level plane"),
    real(6, "h_n_m_s", "N.m.s", "angular momentum H = J*Omega of the instrument"),
    real(7, "outer_gimbal_rad", "rad", "outer gimbal joint angle (the heading indication)"),
    real(8, "inner_gimbal_rad", "rad", "inner gimbal joint angle"),
    real(9, "pendulum_rad", "rad", "pendulum joint angle"),
    real(10, "spin_rate_rad_s", "rad/s", "rotor spin rate relative to the housing"),
    real(11, "deck_yaw_rad", "rad", "deck heading hinge"),
    real(12, "deck_pitch_rad", "rad", "deck pitch hinge, bow up positive"),
    real(13, "deck_roll_rad", "rad", "deck roll hinge, starboard down positive"),
    real(14, "deck_yaw_rate_rad_s", "rad/s", "deck heading hinge rate"),
    real(15, "deck_pitch_rate_rad_s", "rad/s", "deck pitch hinge rate"),
    real(16, "deck_roll_rate_rad_s", "rad/s", "deck roll hinge rate"),
    real(17, "vehicle_east_m", "m", "rolling centre East of its start, inertial"),
    real(18, "vehicle_north_m", "m", "rolling centre North of its start, inertial"),
    real(19, "vehicle_up_m", "m", "rolling centre above its start, inertial"),
    real(20, "vehicle_speed_m_s", "m/s", "speed of the rolling centre, inertial"),
    real(
        21,
        "drift_deg_per_h",
        "deg/h",
        "the rig's drift estimate over the estimation window, once the run is complete (0 before)",
    ),
    real(
        22,
        "tilt_amplitude_deg",
        "deg",
        "the rig's tilt amplitude estimate, once the run is complete (0 before)",
    ),
    Port {
        boolean: true,
        ..real(
            23,
            "run_complete",
            "",
            "true once the run has reached sim.duration_s and its estimates are set",
        )
    },
];

/// `modelDescription.xml` for a scenario of the directional gyro, with the model identifier of
/// the library and a GUID: its [`PORTS`], the motion inputs when the deck moves as the master
/// says, and the scenario's parameters.
pub fn model_description(
    s: &Scenario,
    model_identifier: &str,
    guid: &str,
    generation_tool: &str,
) -> String {
    let params = fmi::parameters(s);
    let units = PORTS.iter().map(|p| p.unit).chain(params.iter().map(|p| p.unit)).collect();
    let what = "directional gyroscope with horizontal correction on a rolling deck";
    let step_s = s.correction.sample_hz.map_or(s.sim.timestep_s, |hz| 1.0 / hz);
    let head = Head { model_identifier, guid, generation_tool, what, step_s, states: true };
    let mut x = fmi::header(&s.name, s.sim.duration_s, &head, units);
    let mut index = 0;
    let mut outputs = Vec::new();
    for p in PORTS {
        index += 1;
        let unit = fmi::unit_attribute(p.unit);
        let (causality, variability, initial, ty) = match (p.input, p.boolean) {
            (true, _) => ("input", "continuous", "", format!("<Real start=\"0\"{unit}/>")),
            (false, true) => {
                ("output", "discrete", " initial=\"calculated\"", "<Boolean/>".to_string())
            }
            (false, false) => {
                ("output", "continuous", " initial=\"calculated\"", format!("<Real{unit}/>"))
            }
        };
        if !p.input {
            outputs.push(index);
        }
        x += &fmi::variable(
            index,
            p.name,
            p.vr,
            (causality, variability, initial),
            p.description,
            &ty,
        );
    }
    if s.motion.source == MotionSource::Inputs {
        x += &fmi::motion_variables(&mut index);
    }
    x += &fmi::parameter_variables(&params, &mut index);
    x += &fmi::structure(&outputs);
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ports lie below the parameters' and the motion inputs' value references, in order,
    /// each name once.
    #[test]
    fn ports_fit_below_the_shared_ranges() {
        assert!(PORTS.iter().all(|q| q.vr < fmi::FIRST_MOTION_VR));
        assert!(PORTS.windows(2).all(|w| w[0].vr + 1 == w[1].vr));
        assert_eq!((PORTS[0].vr, PORTS[1].vr), (OUTER_TORQUE_VR, INNER_TORQUE_VR));
        let mut names: Vec<&str> = PORTS.iter().map(|p| p.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PORTS.len());
    }
}
