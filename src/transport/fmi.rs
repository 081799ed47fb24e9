//! What every FMI 2.0 co-simulation FMU of the rig shares, used by `rig fmu` (which writes
//! `modelDescription.xml` and packs the FMU) and the FMU library (`fmu/`, which maps value
//! references to the rig's state): the parameters (the scenario's numeric and boolean keys,
//! each with the FMU's scenario value as its start) and their value references, the motion
//! inputs, units from key names, and the model description's head, variables and structure
//! (docs/fmu.md). The inputs and outputs are an instrument's: its controller interface's
//! (`crate::outside::fmi_vector`) or its own dialect's (`crate::instrument::dialect`).

use crate::motion::received::{INPUT_NAMES, N_INPUTS};

/// The parameters' value references start here; an FMU's inputs and outputs lie below.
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
/// the resolved scenario (`scenario`, as it serialises; lists, strings and unset optional keys
/// are left out: they stay as packed), in the scenario's key order.
pub fn parameters(scenario: &impl serde::Serialize) -> Vec<Parameter> {
    let v = serde_json::to_value(scenario).expect("a scenario serialises");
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

/// The model description of the scenario named `model_name`, run to `stop_time_s`, up to its
/// variables: the head, the capability flags, the units (`units`, the empty one left out), the
/// log categories and the default experiment.
pub fn header(model_name: &str, stop_time_s: f64, h: &Head, units: Vec<&str>) -> String {
    let mut units: Vec<&str> = units.into_iter().filter(|u| !u.is_empty()).collect();
    units.sort();
    units.dedup();
    let mut x = String::new();
    x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += &format!(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" generationTool=\"{}\" \
         variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n",
        xml_escape(model_name),
        h.guid,
        xml_escape(&format!("gyro-rig: {} (MuJoCo); scenario {}", h.what, model_name)),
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
        stop_time_s, h.step_s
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
        let s = crate::config::scenario::Scenario::from_toml(
            "",
            "test",
            &["motion.roll_phase_deg=90".into()],
        )
        .unwrap();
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
    }
}
