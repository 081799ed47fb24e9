//! The FMI 2.0 co-simulation FMU's interface, shared by `rig fmu` (which writes
//! `modelDescription.xml` and packs the FMU) and the FMU library (`fmu/`, which maps value
//! references to the rig's state): the variables, their value references, units and defaults
//! (docs/fmu.md).
//!
//! Inputs are the correction torques, read by the rig's digital layer at its control instants;
//! outputs are the instrument's state after each `fmi2DoStep` and the reading the law gets next;
//! parameters are the scenario's numeric and boolean keys, each with the FMU's scenario value
//! as its start.

use crate::config::scenario::{MotionSource, Scenario};
use crate::motion::received::{INPUT_NAMES, N_INPUTS};

/// Value references of the inputs and outputs; parameters start at [`FIRST_PARAMETER_VR`].
pub const OUTER_TORQUE_VR: u32 = 0;
pub const INNER_TORQUE_VR: u32 = 1;
pub const FIRST_PARAMETER_VR: u32 = 1000;
/// The motion inputs' value references (`motion.source = "inputs"` only): `motion_` and each
/// of [`INPUT_NAMES`], from this one on, in its order.
pub const FIRST_MOTION_VR: u32 = 100;

/// The motion inputs of a scenario whose deck moves as the master says
/// (docs/fmu.md#the-decks-motion-as-inputs): `motion_pitch_rad`, `motion_pitch_rate_rad_s`, …
pub fn motion_ports() -> Vec<(u32, String, &'static str)> {
    INPUT_NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| (FIRST_MOTION_VR + i as u32, format!("motion_{n}"), unit_of(n)))
        .collect()
}

/// The motion input with value reference `vr`: its index in a sample.
pub fn motion_input(vr: u32) -> Option<usize> {
    vr.checked_sub(FIRST_MOTION_VR).map(|i| i as usize).filter(|&i| i < N_INPUTS)
}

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

/// The type of a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

impl Value {
    /// The FMI type's name: `Real`, `Integer` or `Boolean`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
        }
    }

    /// As a `--set` value (TOML).
    pub fn toml(&self) -> String {
        match self {
            Value::Real(x) => format!("{x:?}"),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
        }
    }
}

/// A scenario key exposed as an FMU parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub vr: u32,
    /// The scenario key, e.g. `motion.roll_phase_deg`.
    pub key: String,
    pub start: Value,
    pub unit: &'static str,
}

/// The unit of a key, from its name's suffix (every scenario key carries its unit).
pub fn unit_of(key: &str) -> &'static str {
    const SUFFIXES: &[(&str, &str)] = &[
        ("_n_m_s_rad", "N.m.s/rad"),
        ("_kg_m2", "kg.m2"),
        ("_n_m_s", "N.m.s"),
        ("_n_m", "N.m"),
        ("_rad_s", "rad/s"),
        ("_deg_s", "deg/s"),
        ("_deg_rms", "deg"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_m_s2", "m/s2"),
        ("_m_s", "m/s"),
        ("_per_s2", "1/s2"),
        ("_per_s", "1/s"),
        ("_hz", "Hz"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    SUFFIXES.iter().find(|(s, _)| key.ends_with(s)).map_or("", |(_, u)| u)
}

/// The scenario's keys that may change between runs of the FMU: every number and boolean of
/// the resolved scenario (lists, strings and unset optional keys are left out: they stay as
/// packed), in the scenario's key order.
pub fn parameters(s: &Scenario) -> Vec<Parameter> {
    let v = serde_json::to_value(s).expect("a scenario serialises");
    let mut out = Vec::new();
    walk("", &v, &mut out);
    out.into_iter()
        .enumerate()
        .map(|(i, (key, start))| Parameter {
            vr: FIRST_PARAMETER_VR + i as u32,
            unit: unit_of(&key),
            key,
            start,
        })
        .collect()
}

fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, Value)>) {
    let serde_json::Value::Object(map) = v else { return };
    for (k, x) in map {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match x {
            serde_json::Value::Object(_) => walk(&key, x, out),
            serde_json::Value::Bool(b) => out.push((key, Value::Boolean(*b))),
            serde_json::Value::Number(n) if n.is_i64() || n.is_u64() => {
                // Integers of the scenario (seeds, counts) as FMI Integers when they fit.
                if let Some(i) = n.as_i64().and_then(|i| i32::try_from(i).ok()) {
                    out.push((key, Value::Integer(i as i64)));
                }
            }
            serde_json::Value::Number(n) => {
                out.push((key, Value::Real(n.as_f64().expect("finite"))))
            }
            _ => {}
        }
    }
}

/// XML text with the five special characters escaped.
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// `modelDescription.xml` for a scenario of the directional gyro, with the model identifier of
/// the library and a GUID: its [`PORTS`], the motion inputs when the deck moves as the master
/// says, and the scenario's parameters.
pub fn model_description(
    s: &Scenario,
    model_identifier: &str,
    guid: &str,
    generation_tool: &str,
) -> String {
    let params = parameters(s);
    let units = PORTS.iter().map(|p| p.unit).chain(params.iter().map(|p| p.unit)).collect();
    let what = "directional gyroscope with horizontal correction on a rolling deck";
    let step_s = s.correction.sample_hz.map_or(s.sim.timestep_s, |hz| 1.0 / hz);
    let head = Head { model_identifier, guid, generation_tool, what, step_s, states: true };
    let mut x = header(s, &head, units);
    let mut index = 0;
    let mut outputs = Vec::new();
    for p in PORTS {
        index += 1;
        let unit = unit_attribute(p.unit);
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
        x += &variable(index, p.name, p.vr, (causality, variability, initial), p.description, &ty);
    }
    if s.motion.source == MotionSource::Inputs {
        x += &motion_variables(&mut index);
    }
    x += &parameter_variables(&params, &mut index);
    x += &structure(&outputs);
    x
}

/// What the head of a model description says besides the scenario: the library's model
/// identifier, the GUID, the tool, the instrument in words, the default communication step
/// and whether the FMU can get and set its state.
pub struct Head<'a> {
    pub model_identifier: &'a str,
    pub guid: &'a str,
    pub generation_tool: &'a str,
    pub what: &'a str,
    pub step_s: f64,
    pub states: bool,
}

/// ` unit="…"`, or nothing for a unitless variable.
pub fn unit_attribute(unit: &str) -> String {
    if unit.is_empty() { String::new() } else { format!(" unit=\"{}\"", xml_escape(unit)) }
}

/// One `ScalarVariable` line: its index, name, value reference, causality, variability and
/// initial attribute, description and type element.
pub fn variable(
    index: usize,
    name: &str,
    vr: u32,
    (causality, variability, initial): (&str, &str, &str),
    description: &str,
    ty: &str,
) -> String {
    format!(
        "    <!-- {index} --><ScalarVariable name=\"{}\" valueReference=\"{vr}\" causality=\"{causality}\" variability=\"{variability}\"{initial} description=\"{}\">{ty}</ScalarVariable>\n",
        xml_escape(name),
        xml_escape(description)
    )
}

/// The model description up to its variables: the head, the capability flags, the units
/// (`units`, the empty one left out), the log categories and the default experiment.
pub fn header(s: &Scenario, h: &Head, units: Vec<&str>) -> String {
    let mut units: Vec<&str> = units.into_iter().filter(|u| !u.is_empty()).collect();
    units.sort();
    units.dedup();
    let mut x = String::new();
    x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += &format!(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" generationTool=\"{}\" \
         variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n",
        xml_escape(&s.name),
        h.guid,
        xml_escape(&format!("gyro-rig: {} (MuJoCo); scenario {}", h.what, s.name)),
        xml_escape(h.generation_tool)
    );
    x += &format!(
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"{}\" \
         canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>\n",
        h.model_identifier, h.states
    );
    x += "  <UnitDefinitions>\n";
    for u in &units {
        x += &format!("    <Unit name=\"{}\"/>\n", xml_escape(u));
    }
    x += "  </UnitDefinitions>\n";
    x += "  <LogCategories>\n    <Category name=\"logStatusError\" description=\"errors, always logged\"/>\n    \
          <Category name=\"logStatusWarning\" description=\"warnings\"/>\n    \
          <Category name=\"logAll\" description=\"progress, with loggingOn\"/>\n  </LogCategories>\n";
    x += &format!(
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{:?}\" stepSize=\"{:?}\"/>\n",
        s.sim.duration_s, h.step_s
    );
    x += "  <ModelVariables>\n";
    x
}

/// The motion inputs' variables (`motion.source = "inputs"`), numbered on from `index`.
pub fn motion_variables(index: &mut usize) -> String {
    let mut x = String::new();
    for (vr, name, unit) in motion_ports() {
        *index += 1;
        let unit = if unit.is_empty() { String::new() } else { format!(" unit=\"{unit}\"") };
        x += &format!(
            "    <!-- {index} --><ScalarVariable name=\"{name}\" valueReference=\"{vr}\" causality=\"input\" variability=\"continuous\" \
             description=\"the ship's motion: {} (motion.inputs_at: at the end or the start of the coming communication step)\"><Real start=\"0\"{unit}/></ScalarVariable>\n",
            &name["motion_".len()..]
        );
    }
    x
}

/// The parameters' variables, numbered on from `index`.
pub fn parameter_variables(params: &[Parameter], index: &mut usize) -> String {
    let mut x = String::new();
    for p in params {
        *index += 1;
        let ty = match p.start {
            Value::Real(v) => format!("<Real start=\"{v:?}\"{}/>", unit_attribute(p.unit)),
            Value::Integer(i) => format!("<Integer start=\"{i}\"/>"),
            Value::Boolean(b) => format!("<Boolean start=\"{b}\"/>"),
        };
        x += &format!(
            "    <!-- {index} --><ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"parameter\" variability=\"fixed\" \
             description=\"scenario key {}; start: this FMU's scenario value\">{ty}</ScalarVariable>\n",
            xml_escape(&p.key),
            p.vr,
            xml_escape(&p.key)
        );
    }
    x
}

/// The model structure: the outputs (by index), each also an initial unknown; the end.
pub fn structure(outputs: &[usize]) -> String {
    let mut x = String::from("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for i in outputs {
        x += &format!("      <Unknown index=\"{i}\"/>\n");
    }
    x += "    </Outputs>\n    <InitialUnknowns>\n";
    for i in outputs {
        x += &format!("      <Unknown index=\"{i}\"/>\n");
    }
    x += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units from key suffixes, the longest suffix first.
    #[test]
    fn units_from_key_names() {
        assert_eq!(unit_of("gyro.outer_damping_n_m_s_rad"), "N.m.s/rad");
        assert_eq!(unit_of("motion.frequency_rad_s"), "rad/s");
        assert_eq!(unit_of("sim.duration_s"), "s");
        assert_eq!(unit_of("motion.offset_m"), "m");
        assert_eq!(unit_of("correction.epsilon_per_s"), "1/s");
        assert_eq!(unit_of("sensor.seed"), "");
    }

    /// The default scenario's parameters: its numeric keys with their values, value references
    /// after the ports', and no list or string among them.
    #[test]
    fn parameters_of_a_scenario() {
        let s = Scenario::from_toml("", "test", &["motion.roll_phase_deg=90".into()]).unwrap();
        let p = parameters(&s);
        let phase = p.iter().find(|p| p.key == "motion.roll_phase_deg").unwrap();
        assert_eq!(phase.start, Value::Real(90.0));
        assert_eq!(phase.unit, "deg");
        assert!(p.iter().any(|p| p.key == "sensor.seed" && matches!(p.start, Value::Integer(0))));
        assert!(
            p.iter().any(|p| p.key == "vehicle.earth_rotation" && p.start == Value::Boolean(false))
        );
        assert!(!p.iter().any(|p| p.key == "name" || p.key.starts_with("vehicle.profile")));
        assert!(p.iter().all(|q| q.vr >= FIRST_PARAMETER_VR));
        assert!(PORTS.iter().all(|q| q.vr < FIRST_PARAMETER_VR));
    }
}
