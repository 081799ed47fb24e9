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

/// Prefixes a bad-input message with the scenario's origin (file name); other errors pass.
pub fn with_origin(origin: &str, e: RigError) -> RigError {
    match e {
        RigError::Input(m) => RigError::Input(format!("{origin}: {m}")),
        other => other,
    }
}
