//! Fuzzing the front door (issue 7): the scenario parser, the `--set` parser and the model
//! loader never panic on any input; they return either a scenario that passes its own
//! validation or a clean bad-input error (exit code 2) that names the origin.

use gyro_rig::error::RigError;
use gyro_rig::plant::Plant;
use gyro_rig::scenario::{Gyro, Scenario, Sim, apply_set};
use proptest::prelude::*;

const ORIGIN: &str = "fuzz.toml";

/// Every leaf key path of the real scenario (from serialising one with every optional key
/// set), so the generators follow the schema as it grows.
fn key_paths() -> Vec<String> {
    let full = Scenario {
        sim: Sim { model_path: Some("m.xml".into()), ..Sim::default() },
        gyro: Gyro {
            rotor_speed_rad_s: Some(2500.0),
            outer_damping_n_m_s_rad: Some(2e-4),
            inner_damping_n_m_s_rad: Some(2e-4),
            pendulum_length_m: Some(0.0025),
            pendulum_damping_ratio: Some(0.7),
            ..Gyro::default()
        },
        ..Scenario::default()
    };
    fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
        for (k, v) in t {
            let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
            match v {
                toml::Value::Table(sub) => walk(&path, sub, out),
                _ => out.push(path),
            }
        }
    }
    let doc = toml::Table::try_from(&full).unwrap();
    let mut out = Vec::new();
    walk("", &doc, &mut out);
    out
}

/// TOML value texts: numbers of every awkward kind, enum names, strings, arrays, tables, junk.
fn value_text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop_oneof![
            Just("nan"), Just("+nan"), Just("-nan"), Just("inf"), Just("-inf"), Just("0"), Just("-0.0"), Just("1e308"),
            Just("-1e308"), Just("1e-320"), Just("9223372036854775807"), Just("-9223372036854775808"),
            Just("99999999999999999999"), Just("0x7f"), Just("1_000"), Just("true"), Just("false"), Just("[]"),
            Just("{}"), Just("\"\""), Just("\"rk4\""), Just("\"implicit\""), Just("\"euler\""), Just("\"none\""),
            Just("\"positional\""), Just("\"integral-positional\""), Just("\"integral\""), Just("\"schuler\""),
            Just("\"pendulum\""), Just("\"ideal\""), Just("\"a\\u0000b\""), Just("\"../x\""),
            Just("[{t_s = 0.0, accel_m_s2 = 1.0}]"), Just("[{t_s = 5.0}, {t_s = 1.0, accel_m_s2 = nan}]"),
            Just("1979-05-27T07:32:00Z"), Just("= ="), Just("\"unterminated"), Just("[1, 2"),
        ]
        .prop_map(str::to_string),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-1e6f64..1e6).prop_map(|v| format!("{v}")),
        (0.0f64..0.01).prop_map(|v| format!("{v:e}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "[a-z_\\-]{0,12}".prop_map(|s| format!("\"{s}\"")),
        "\\PC{0,16}",
    ]
}

/// A key: a real path, a mangled real path, or random text.
fn key_text(keys: Vec<String>) -> impl Strategy<Value = String> {
    let real = proptest::sample::select(keys);
    prop_oneof![
        4 => real.clone(),
        1 => (real.clone(), "[a-z]{1,3}").prop_map(|(k, x)| format!("{k}{x}")),
        1 => real.prop_map(|k| k.split('.').next_back().unwrap().to_string()),
        1 => "[a-z_.]{0,20}",
        1 => "\\PC{0,12}",
    ]
}

/// A scenario document assembled from sections and `key = value` lines.
fn document(keys: Vec<String>) -> impl Strategy<Value = String> {
    proptest::collection::vec((key_text(keys), value_text()), 0..12).prop_map(|kvs| {
        let mut text = String::new();
        for (k, v) in kvs {
            match k.rsplit_once('.') {
                Some((sec, leaf)) => text += &format!("[{sec}]\n{leaf} = {v}\n"),
                None => text += &format!("{k} = {v}\n"),
            }
        }
        text
    })
}

/// The property: a valid scenario (which passes its own checks, survives a TOML round trip
/// unchanged and can be handed to the model loader without a panic) or a clean bad-input
/// error naming the origin.
fn check(result: Result<Scenario, RigError>) -> Result<(), TestCaseError> {
    match result {
        Ok(s) => {
            prop_assert!(s.validate().is_ok());
            let text = toml::to_string(&s).expect("a valid scenario serialises");
            let again = Scenario::from_toml(&text, "round trip", &[]);
            prop_assert!(again.as_ref().is_ok_and(|a| *a == s), "round trip changed it: {again:?}\n{text}");
            // Model-dependent checks (MJCF, timestep bound): a plant or a bad-input error.
            if let Err(e) = Plant::new(&s) {
                prop_assert!(matches!(e, RigError::Input(_)), "{e}");
            }
        }
        Err(RigError::Input(m)) => {
            prop_assert!(m.starts_with(ORIGIN), "message does not name the origin: {m}");
        }
        Err(e) => prop_assert!(false, "not a bad-input error: {e}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Arbitrary text as a scenario file.
    #[test]
    fn any_text_parses_or_fails_cleanly(text in "\\PC{0,200}") {
        check(Scenario::from_toml(&text, ORIGIN, &[]))?;
    }

    /// Documents made of real (and nearly real) keys with awkward values.
    #[test]
    fn schema_like_documents_parse_or_fail_cleanly(text in document(key_paths())) {
        check(Scenario::from_toml(&text, ORIGIN, &[]))?;
    }

    /// `--set KEY=VALUE` overrides on the paper's scenario, with real keys and awkward values,
    /// plus raw strings that may lack '=' or carry junk.
    #[test]
    fn set_overrides_apply_or_fail_cleanly(
        sets in proptest::collection::vec(
            prop_oneof![
                4 => (key_text(key_paths()), value_text()).prop_map(|(k, v)| format!("{k}={v}")),
                1 => "\\PC{0,30}",
            ],
            0..6,
        )
    ) {
        let base = include_str!("../scenarios/paper-positional-phase0.toml");
        check(Scenario::from_toml(base, ORIGIN, &sets))?;
        // apply_set on its own, on an empty document: never panics, only bad-input errors.
        let mut doc = toml::Table::new();
        for s in &sets {
            if let Err(e) = apply_set(&mut doc, s) {
                prop_assert!(matches!(e, RigError::Input(_)));
            }
        }
    }
}

/// The key set the generators draw from is the real one (a sanity check of the fuzzer).
#[test]
fn key_paths_cover_the_schema() {
    let keys = key_paths();
    for k in ["sim.timestep_s", "sim.model_path", "correction.mode", "sensor.kind", "motion.roll_phase_deg", "gyro.rotor_speed_rad_s", "vehicle.profile"] {
        assert!(keys.iter().any(|x| x == k), "{k} missing from {keys:?}");
    }
}
