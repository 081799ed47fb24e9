//! Fuzzing the front door: the scenario parser, the `--set` parser and the model
//! loader never panic on any input; they return either a scenario that passes its own
//! validation or a clean bad-input error (exit code 2) that names the origin.

use gyro_rig::base::error::RigError;
use gyro_rig::config::scenario::{Gyro, Scenario, Sim, apply_set};
use gyro_rig::instruments::directional_gyro::physics::plant::Plant;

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
            spin_servo_kv_n_m_s_rad: Some(2e-3),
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

/// A small seeded generator (SplitMix64): deterministic cases, no extra dependency (a
/// property-testing crate would change the dependency features of test builds and force a
/// second full build of rerun).
struct Gen(gyro_rig::base::rng::SplitMix64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
    fn f64_any(&mut self) -> f64 {
        f64::from_bits(self.next())
    }
    /// Text of up to `n` characters: TOML punctuation, ASCII, and arbitrary Unicode scalars.
    fn text(&mut self, n: usize) -> String {
        const TOML_PUNCTUATION: &[char] = &[
            '[', ']', '{', '}', '=', '"', '\'', '.', ',', '#', '\n', '\\', ' ', '\t', '-', '+', '_',
        ];
        let len = self.below(n + 1);
        (0..len)
            .map(|_| match self.below(4) {
                0 => *self.pick(TOML_PUNCTUATION),
                1 | 2 => (b' ' + self.below(95) as u8) as char,
                _ => char::from_u32(self.below(0x11_0000) as u32).unwrap_or('\u{FFFD}'),
            })
            .collect()
    }
    fn word(&mut self, alphabet: &[u8], n: usize) -> String {
        let len = self.below(n + 1);
        (0..len).map(|_| *self.pick(alphabet) as char).collect()
    }
}

const CASES: u64 = 512;

/// TOML value texts: numbers of every awkward kind, enum names, strings, arrays, tables, junk.
fn value_text(g: &mut Gen) -> String {
    const FIXED: &[&str] = &[
        "nan",
        "+nan",
        "-nan",
        "inf",
        "-inf",
        "0",
        "-0.0",
        "1e308",
        "-1e308",
        "1e-320",
        "9223372036854775807",
        "-9223372036854775808",
        "99999999999999999999",
        "0x7f",
        "1_000",
        "true",
        "false",
        "[]",
        "{}",
        "\"\"",
        "\"rk4\"",
        "\"implicit\"",
        "\"euler\"",
        "\"none\"",
        "\"positional\"",
        "\"integral-positional\"",
        "\"integral\"",
        "\"schuler\"",
        "\"pendulum\"",
        "\"ideal\"",
        "\"a\\u0000b\"",
        "\"../x\"",
        "[{t_s = 0.0, accel_m_s2 = 1.0}]",
        "[{t_s = 5.0}, {t_s = 1.0, accel_m_s2 = nan}]",
        "1979-05-27T07:32:00Z",
        "= =",
        "\"unterminated",
        "[1, 2",
    ];
    match g.below(7) {
        0 | 1 => g.pick(FIXED).to_string(),
        2 => format!("{:?}", g.f64_any()),
        3 => format!("{}", (g.next() as f64 / u64::MAX as f64 - 0.5) * 2e6),
        4 => format!("{:e}", g.next() as f64 / u64::MAX as f64 * 0.01),
        5 => format!("\"{}\"", g.word(b"abcdefghijklmnopqrstuvwxyz_-", 12)),
        _ => g.text(16),
    }
}

/// A key: a real path, a mangled real path, or random text.
fn key_text(g: &mut Gen, keys: &[String]) -> String {
    let real = g.pick(keys).clone();
    match g.below(8) {
        0..=3 => real,
        4 => format!("{real}{}", g.word(b"abc", 3)),
        5 => real.split('.').next_back().unwrap().to_string(),
        6 => g.word(b"abcdefghijklmnopqrstuvwxyz_.", 20),
        _ => g.text(12),
    }
}

/// A scenario document assembled from sections and `key = value` lines.
fn document(g: &mut Gen, keys: &[String]) -> String {
    let mut text = String::new();
    for _ in 0..g.below(12) {
        let (k, v) = (key_text(g, keys), value_text(g));
        match k.rsplit_once('.') {
            Some((sec, leaf)) => text += &format!("[{sec}]\n{leaf} = {v}\n"),
            None => text += &format!("{k} = {v}\n"),
        }
    }
    text
}

/// The property: a valid scenario (which passes its own checks, survives a TOML round trip
/// unchanged and can be handed to the model loader without a panic) or a clean bad-input
/// error naming the origin.
fn check(case: &str, result: Result<Scenario, RigError>) {
    match result {
        Ok(s) => {
            assert!(s.validate().is_ok(), "{case}");
            let text = toml::to_string(&s).expect("a valid scenario serialises");
            let again = Scenario::from_toml(&text, "round trip", &[]);
            assert!(
                again.as_ref().is_ok_and(|a| *a == s),
                "round trip changed it: {again:?}\n{text}\ncase: {case}"
            );
            // Model-dependent checks (MJCF, timestep bound): a plant or a bad-input error.
            if let Err(e) = Plant::new(&s.resolve().plant) {
                assert!(matches!(e, RigError::Input(_)), "{e}\ncase: {case}");
            }
        }
        Err(RigError::Input(m)) => {
            assert!(m.starts_with(ORIGIN), "message does not name the origin: {m}\ncase: {case}")
        }
        Err(e) => panic!("not a bad-input error: {e}\ncase: {case}"),
    }
}

/// Arbitrary text as a scenario file.
#[test]
fn any_text_parses_or_fails_cleanly() {
    let mut g = Gen(gyro_rig::base::rng::SplitMix64::new(1));
    for _ in 0..CASES {
        let text = g.text(200);
        check(&text, Scenario::from_toml(&text, ORIGIN, &[]));
    }
}

/// Documents made of real (and nearly real) keys with awkward values.
#[test]
fn schema_like_documents_parse_or_fail_cleanly() {
    let keys = key_paths();
    let mut g = Gen(gyro_rig::base::rng::SplitMix64::new(2));
    for _ in 0..CASES {
        let text = document(&mut g, &keys);
        check(&text, Scenario::from_toml(&text, ORIGIN, &[]));
    }
}

/// `--set KEY=VALUE` overrides on the paper's scenario, with real keys and awkward values,
/// plus raw strings that may lack '=' or carry junk.
#[test]
fn set_overrides_apply_or_fail_cleanly() {
    let keys = key_paths();
    let base = include_str!("../scenarios/paper-positional-phase0.toml");
    let mut g = Gen(gyro_rig::base::rng::SplitMix64::new(3));
    for _ in 0..CASES {
        let sets: Vec<String> = (0..g.below(6))
            .map(|_| {
                if g.below(5) < 4 {
                    format!("{}={}", key_text(&mut g, &keys), value_text(&mut g))
                } else {
                    g.text(30)
                }
            })
            .collect();
        let case = format!("{sets:?}");
        check(&case, Scenario::from_toml(base, ORIGIN, &sets));
        // apply_set on its own, on an empty document: never panics, only bad-input errors.
        let mut doc = toml::Table::new();
        for s in &sets {
            if let Err(e) = apply_set(&mut doc, s) {
                assert!(matches!(e, RigError::Input(_)), "{case}");
            }
        }
    }
}

/// The key set the generators draw from is the real one (a sanity check of the fuzzer).
#[test]
fn key_paths_cover_the_schema() {
    let keys = key_paths();
    for k in [
        "sim.timestep_s",
        "sim.model_path",
        "correction.mode",
        "sensor.kind",
        "motion.roll_phase_deg",
        "gyro.rotor_speed_rad_s",
        "vehicle.profile",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} missing from {keys:?}");
    }
}
