//! The wording of the scenario's messages: numbers printed compactly, TOML syntax errors with
//! line and column, serde's type errors in plain words, the origin in front.

use crate::base::error::RigError;

/// A number for a message, compact at any magnitude: as Rust writes it (the shortest form that
/// reads back to the same value: `0.002`, `2500`, `2.8648`) within 1e-4 ≤ |v| < 1e6, in
/// exponent form outside (`1e300`, `-2.5e-9`), so that no value prints hundreds of digits.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `v` with `decimals` decimals below 1e6 in magnitude, else in exponent form with as many.
pub fn fixed(v: f64, decimals: usize) -> String {
    if v.abs() < 1e6 || !v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.decimals$e}")
    }
}

/// "origin:line:column: malformed TOML …" from the toml crate's error and its byte span.
pub(crate) fn toml_syntax_message(origin: &str, text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim();
    match e.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let before = text.get(..start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!(
                "{origin}:{line}:{column}: malformed TOML (line {line}, column {column}): {msg}"
            )
        }
        None => format!("{origin}: malformed TOML: {msg}"),
    }
}

/// serde's "invalid type: string \"abc\", expected f64" in plain words: "expected a number,
/// got the text \"abc\"". Other messages pass unchanged.
pub(crate) fn plain_type_message(msg: &str) -> String {
    if msg.starts_with("data did not match any variant") {
        return "not a value this key takes".into();
    }
    let Some(rest) = msg.strip_prefix("invalid type: ") else {
        return msg.to_string();
    };
    let Some((got, want)) = rest.rsplit_once(", expected ") else {
        return msg.to_string();
    };
    let want = match want {
        "f64" | "f32" => "a number",
        "u64" | "u32" | "usize" | "i64" | "i32" => "a whole number",
        "a boolean" | "bool" => "true or false",
        w => w,
    };
    let got = got.replacen("string ", "the text ", 1).replacen("boolean ", "", 1).replacen(
        "floating point ",
        "the number ",
        1,
    );
    format!("expected {want}, got {got}")
}

/// The value at a dotted key path (`correction.integral_gain`, `vehicle.profile[0].t_s`) of a
/// scenario document, as TOML writes it, for messages.
pub(crate) fn value_at(doc: &toml::Table, path: &str) -> Option<String> {
    let mut v: Option<&toml::Value> = None;
    let mut table = Some(doc);
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let got = table?.get(key)?;
        let got = match index {
            Some(i) => got.as_array()?.get(i)?,
            None => got,
        };
        table = got.as_table();
        v = Some(got);
    }
    let text = v?.to_string();
    (text.chars().count() <= 80).then_some(text)
}

/// What a key of an enum type allows, for messages (serde's wording names Rust types).
fn allowed(path: &str) -> Option<&'static str> {
    Some(match path {
        "correction.integral_gain" => "\"schuler\" (k_i/H = g/R) or a number ≥ 0 (k_i/H in 1/s²)",
        "correction.mode" => "\"none\", \"positional\", \"integral-positional\" or \"integral\"",
        "sensor.kind" => "\"ideal\" or \"pendulum\"",
        "sim.integrator" => "\"rk4\" or \"implicit\"",
        "vehicle.bank" => "\"coordinated\" or \"none\"",
        "gyro.spin_motor" => "\"servo\" or \"induction\"",
        _ => return None,
    })
}

/// serde's message for a key in the rig's words: what is allowed for an enum key (serde said
/// "data did not match any variant of untagged enum IntegralGain"), "expected a number, got
/// the text …" for a type error ([`plain_type_message`]); others pass unchanged.
pub(crate) fn plain_message(path: &str, msg: &str) -> String {
    let enum_error = msg.starts_with("data did not match any variant")
        || msg.starts_with("unknown variant")
        || (msg.starts_with("invalid type") && allowed(path).is_some());
    match allowed(path) {
        Some(a) if enum_error => format!("allowed: {a}"),
        _ => plain_type_message(msg),
    }
}

/// A check's message ("key = value must be …") with the `--set` argument the value came from,
/// if it came from one, so the user sees which of their arguments to change.
pub(crate) fn with_set_note(msg: String, sets: &[String]) -> String {
    let Some((key, _)) = msg.split_once(" = ") else {
        return msg;
    };
    if key.contains(' ') {
        return msg;
    }
    // `vehicle.profile[0].t_s` was set as `vehicle.profile=[…]`.
    let path: String = key.split('[').next().unwrap_or(key).to_string();
    match crate::config::set::set_for_path(sets, &path) {
        Some(s) => format!("{msg} (from --set {s:?})"),
        None => msg,
    }
}

/// Prefixes a bad-input message with the scenario's origin (file name); other errors pass.
pub fn with_origin(origin: &str, e: RigError) -> RigError {
    match e {
        RigError::Input(m) => RigError::Input(format!("{origin}: {m}")),
        other => other,
    }
}
