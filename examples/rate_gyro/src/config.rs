//! The rate gyro's own scenario table, `[rate_gyro]`: what a scenario may change in the model
//! (the spring, the damper, the rotor's speed), read and checked here (the registry hands the
//! table over: `Instrument::check_table`) and written back with only the keys given.

use gyro_rig::RigError;
use gyro_rig::config::scenario::Scenario;

/// The instrument's name: `instrument = "rate-gyro"`, `--instrument rate-gyro`.
pub const NAME: &str = "rate-gyro";
/// Its table's name in a scenario.
pub const TABLE: &str = "rate_gyro";

/// `[rate_gyro]`: each key overrides the model's value; none given, the model's
/// (`models/rate_gyro.xml`: k = 0.01 N·m/rad, c = 6.7e-4 N·m·s/rad, Ω = 400 rad/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Table {
    /// The gimbal's spring k (N·m/rad), in (0, 100].
    pub stiffness_n_m_rad: Option<f64>,
    /// The gimbal's damper c (N·m·s/rad), in [0, 100].
    pub damping_n_m_s_rad: Option<f64>,
    /// The rotor's speed Ω (rad/s) relative to the gimbal at the start, in (0, 10000].
    pub rotor_speed_rad_s: Option<f64>,
}

/// The keys: (name, lowest, lowest allowed itself, highest).
const KEYS: [(&str, f64, bool, f64); 3] = [
    ("stiffness_n_m_rad", 0.0, false, 100.0),
    ("damping_n_m_s_rad", 0.0, true, 100.0),
    ("rotor_speed_rad_s", 0.0, false, 10000.0),
];

impl Table {
    /// `[rate_gyro]` as the scenario gave it, checked: an unknown key, a value that is not a
    /// number or one out of its range is refused with a message naming `rate_gyro.KEY`, the
    /// value and the range.
    pub fn read(table: &toml::Value) -> Result<Table, String> {
        let t =
            table.as_table().ok_or_else(|| format!("key {TABLE}: a table of keys, not {table}"))?;
        let mut out = Table::default();
        for (key, v) in t {
            let Some(&(_, lo, closed, hi)) = KEYS.iter().find(|k| k.0 == key) else {
                let known: Vec<String> = KEYS.iter().map(|k| format!("`{}`", k.0)).collect();
                return Err(format!(
                    "key {TABLE}.{key}: unknown field `{key}`, expected one of {}",
                    known.join(", ")
                ));
            };
            let x = v
                .as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| format!("key {TABLE}.{key} = {v}: a number, in (s, N·m, rad)"))?;
            let above = if closed { x >= lo } else { x > lo };
            if !(above && x <= hi && x.is_finite()) {
                let open = if closed { '[' } else { '(' };
                return Err(format!("{TABLE}.{key} = {x} is out of range {open}{lo}, {hi}]"));
            }
            let slot = match key.as_str() {
                "stiffness_n_m_rad" => &mut out.stiffness_n_m_rad,
                "damping_n_m_s_rad" => &mut out.damping_n_m_s_rad,
                _ => &mut out.rotor_speed_rad_s,
            };
            *slot = Some(x);
        }
        Ok(out)
    }

    /// The table written back (what the scenario hashes): the keys given, as floats; `None`
    /// when none is.
    pub fn canonical(&self) -> Option<toml::Value> {
        let given = [
            ("stiffness_n_m_rad", self.stiffness_n_m_rad),
            ("damping_n_m_s_rad", self.damping_n_m_s_rad),
            ("rotor_speed_rad_s", self.rotor_speed_rad_s),
        ];
        let t: toml::Table = given
            .iter()
            .filter_map(|(k, v)| v.map(|v| (k.to_string(), toml::Value::Float(v))))
            .collect();
        (!t.is_empty()).then_some(toml::Value::Table(t))
    }

    /// The scenario's table (none: the model's values).
    pub fn of(s: &Scenario) -> Result<Table, RigError> {
        match s.tables.get(TABLE) {
            None => Ok(Table::default()),
            Some(t) => Table::read(t).map_err(RigError::input),
        }
    }
}
