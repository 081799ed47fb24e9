//! `--set KEY=VALUE`: overrides applied to the parsed TOML document before it is checked, so
//! they obey the same rules as keys written in the file.

use crate::base::error::RigError;

/// The `--set` argument whose key is, contains or lies under `path` (for messages).
pub(crate) fn set_for_path<'a>(sets: &'a [String], path: &str) -> Option<&'a str> {
    sets.iter().rev().map(String::as_str).find(|s| {
        let key = s.split_once('=').map_or(*s, |(k, _)| k).trim();
        !key.is_empty()
            && (key == path
                || path.starts_with(&format!("{key}."))
                || key.starts_with(&format!("{path}.")))
    })
}

/// Applies one `KEY=VALUE` override (`motion.roll_phase_deg=90`) to a TOML document.
/// VALUE is read as a TOML value (number, boolean, string, array); a bare word is a string.
pub fn apply_set(doc: &mut toml::Table, set: &str) -> Result<(), RigError> {
    let (key, raw) = set.split_once('=').ok_or_else(|| {
        RigError::input(format!("--set {set:?}: expected KEY=VALUE, e.g. motion.roll_phase_deg=90"))
    })?;
    let key = key.trim();
    let raw = raw.trim();
    let parts: Vec<&str> = key.split('.').collect();
    if key.is_empty()
        || parts
            .iter()
            .any(|p| p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
    {
        return Err(RigError::input(format!(
            "--set {set:?}: {key:?} is not a key like section.name"
        )));
    }
    if raw.is_empty() {
        return Err(RigError::input(format!("--set {set:?}: missing value after '='")));
    }
    let value = match format!("v = {raw}").parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("parsed key v"),
        // Not TOML but a number to Rust: a float TOML does not take (1e400, or an integer
        // beyond 64 bits). Out of a 64-bit float's range is said so; else it is that float.
        Err(_) => match raw.parse::<f64>() {
            Ok(v) if !v.is_finite() => {
                return Err(RigError::input(format!(
                    "--set {set:?}: {raw} is out of range: numbers must be finite and below 1.8e308 in magnitude"
                )));
            }
            Ok(v) => toml::Value::Float(v),
            Err(_) => toml::Value::String(raw.to_string()),
        },
    };
    let (last, sections) = parts.split_last().expect("non-empty key");
    let mut table = doc;
    for sec in sections {
        let entry =
            table.entry(sec.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry
            .as_table_mut()
            .ok_or_else(|| RigError::input(format!("--set {set:?}: {sec} is not a section")))?;
    }
    table.insert(last.to_string(), value);
    Ok(())
}
