//! The form of `[motion]` as written: one harmonic by its single keys, `[[motion.harmonics]]`,
//! a recorded `file` or a `spectrum`, which exclude each other. Checked on the TOML document
//! before it is read into a [`crate::config::scenario::Scenario`].

/// The single-harmonic keys of `[motion]`, which `[[motion.harmonics]]` replaces.
pub const SINGLE_HARMONIC_KEYS: [&str; 6] = [
    "pitch_amplitude_deg",
    "roll_amplitude_deg",
    "frequency_rad_s",
    "roll_phase_deg",
    "heave_amplitude_m",
    "heave_phase_deg",
];

/// Refuses `[[motion.harmonics]]` or `motion.file` together with single-harmonic keys, and
/// the two together (names the keys).
pub fn check_motion_form(doc: &toml::Table) -> Result<(), String> {
    let Some(motion) = doc.get("motion").and_then(toml::Value::as_table) else {
        return Ok(());
    };
    let inputs = motion.get("source").and_then(toml::Value::as_str) == Some("inputs");
    if inputs {
        let mixed: Vec<String> = SINGLE_HARMONIC_KEYS
            .iter()
            .chain(&["harmonics", "file", "spectrum", "seed", "heading_deg"])
            .filter(|k| motion.contains_key(**k))
            .map(|k| format!("motion.{k}"))
            .collect();
        if !mixed.is_empty() {
            return Err(format!(
                "motion.source = \"inputs\" (the deck's motion from outside the rig) cannot be \
                 combined with {}: the inputs give pitch, roll, heading and heave",
                mixed.join(", ")
            ));
        }
        return Ok(());
    }
    if motion.contains_key("spectrum") {
        let mut mixed: Vec<String> = SINGLE_HARMONIC_KEYS
            .iter()
            .filter(|k| motion.contains_key(**k))
            .map(|k| format!("motion.{k}"))
            .collect();
        for k in ["harmonics", "file"] {
            if motion.contains_key(k) {
                mixed.push(format!("motion.{k}"));
            }
        }
        if !mixed.is_empty() {
            return Err(format!(
                "motion.spectrum (an irregular sea) cannot be combined with {}: the spectrum gives pitch, roll and heave",
                mixed.join(", ")
            ));
        }
        return Ok(());
    }
    if motion.contains_key("file") {
        let mut mixed: Vec<String> = SINGLE_HARMONIC_KEYS
            .iter()
            .filter(|k| motion.contains_key(**k))
            .map(|k| format!("motion.{k}"))
            .collect();
        if motion.contains_key("harmonics") {
            mixed.push("motion.harmonics".into());
        }
        if !mixed.is_empty() {
            return Err(format!(
                "motion.file (a recorded motion) cannot be combined with {}: the file gives pitch, roll and heave",
                mixed.join(", ")
            ));
        }
        return Ok(());
    }
    if !motion.contains_key("harmonics") {
        return Ok(());
    }
    let mixed: Vec<String> = SINGLE_HARMONIC_KEYS
        .iter()
        .filter(|k| motion.contains_key(**k))
        .map(|k| format!("motion.{k}"))
        .collect();
    if mixed.is_empty() {
        return Ok(());
    }
    Err(format!(
        "motion.harmonics cannot be combined with the single-harmonic key{} {}: give either \
         [[motion.harmonics]] entries (frequency_rad_s, pitch_/roll_amplitude_deg, pitch_/roll_phase_deg, \
         heave_amplitude_m, heave_phase_deg) or the single-harmonic keys",
        if mixed.len() > 1 { "s" } else { "" },
        mixed.join(", ")
    ))
}
