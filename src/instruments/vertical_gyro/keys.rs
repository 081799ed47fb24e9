//! The vertical gyro's scenario table `[vertical]`: its keys with their defaults, their ranges
//! and what each means (docs/vertical-gyro.md#the-vertical-keys), and the erection system
//! they resolve to.

use crate::base::error::RigError;
use crate::base::units::rad;
use crate::config::messages::{num, plain_message, value_at};
use crate::config::scenario::Scenario;
use crate::instruments::vertical_gyro::erection::{
    DEFAULT_DEAD_BAND_DEG, DEFAULT_ERECTED_WITHIN_DEG, DEFAULT_FAST_RATE_DEG_PER_MIN,
    DEFAULT_FAST_TIME_CONSTANT_S, DEFAULT_LEVEL_TIME_CONSTANT_S, DEFAULT_RATE_DEG_PER_MIN,
    DEFAULT_TIME_CONSTANT_S, Erection, Law, rad_s_from_deg_per_min,
};
use serde::{Deserialize, Serialize};

/// The instrument's name (`instrument = "vertical-gyro"`) and its table's name in a scenario.
pub const NAME: &str = "vertical-gyro";
pub const TABLE: &str = "vertical";

/// `vertical.erection`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ErectionLaw {
    #[default]
    ConstantRate,
    Proportional,
}

/// `[vertical]`, in the scenario's units.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Vertical {
    pub erection: ErectionLaw,
    pub erection_rate_deg_per_min: f64,
    pub erection_time_constant_s: f64,
    pub dead_band_deg: f64,
    pub fast_erect_s: f64,
    pub fast_erection_rate_deg_per_min: f64,
    pub fast_erection_time_constant_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutout_turn_rate_deg_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutout_specific_force_g: Option<f64>,
    pub level_time_constant_s: f64,
    pub initial_tilt_deg: f64,
    pub initial_tilt_azimuth_deg: f64,
    pub erected_within_deg: f64,
}

impl Default for Vertical {
    fn default() -> Self {
        Vertical {
            erection: ErectionLaw::ConstantRate,
            erection_rate_deg_per_min: DEFAULT_RATE_DEG_PER_MIN,
            erection_time_constant_s: DEFAULT_TIME_CONSTANT_S,
            dead_band_deg: DEFAULT_DEAD_BAND_DEG,
            fast_erect_s: 0.0,
            fast_erection_rate_deg_per_min: DEFAULT_FAST_RATE_DEG_PER_MIN,
            fast_erection_time_constant_s: DEFAULT_FAST_TIME_CONSTANT_S,
            cutout_turn_rate_deg_s: None,
            cutout_specific_force_g: None,
            level_time_constant_s: DEFAULT_LEVEL_TIME_CONSTANT_S,
            initial_tilt_deg: 0.0,
            initial_tilt_azimuth_deg: 0.0,
            erected_within_deg: DEFAULT_ERECTED_WITHIN_DEG,
        }
    }
}

/// The fastest erection rate accepted (deg/min): 10 °/s, beyond any erection system (fast
/// erection runs at tens of °/min); the closed forms want it far below the turn's and the
/// sea's rates.
pub const MAX_RATE_DEG_PER_MIN: f64 = 600.0;
/// The longest time constant accepted (s): a day; a longer one no longer erects.
pub const MAX_TIME_CONSTANT_S: f64 = 86_400.0;
/// The widest dead band accepted (deg): a levelling switch's is 0.1–0.25°.
pub const MAX_DEAD_BAND_DEG: f64 = 5.0;
/// The slowest level accepted (s): a lag beyond 10 s is no longer short against the erection.
pub const MAX_LEVEL_TIME_CONSTANT_S: f64 = 10.0;

impl Vertical {
    pub fn is_default(&self) -> bool {
        *self == Vertical::default()
    }

    /// Checks every key against its range; the message names key, value and range.
    pub fn validate(&self) -> Result<(), String> {
        let lag = self.level_time_constant_s;
        within("level_time_constant_s", lag, Closed(0.0), Closed(MAX_LEVEL_TIME_CONSTANT_S))?;
        within(
            "erection_rate_deg_per_min",
            self.erection_rate_deg_per_min,
            Open(0.0),
            Closed(MAX_RATE_DEG_PER_MIN),
        )?;
        within(
            "fast_erection_rate_deg_per_min",
            self.fast_erection_rate_deg_per_min,
            Open(0.0),
            Closed(MAX_RATE_DEG_PER_MIN),
        )?;
        // τ ≥ 4·T keeps the lagged loop T·τ·s² + τ·s + 1 = 0 overdamped (real roots).
        let tau_min = (4.0 * lag).max(1.0);
        within(
            "erection_time_constant_s",
            self.erection_time_constant_s,
            Closed(tau_min),
            Closed(MAX_TIME_CONSTANT_S),
        )?;
        within(
            "fast_erection_time_constant_s",
            self.fast_erection_time_constant_s,
            Closed(tau_min),
            Closed(MAX_TIME_CONSTANT_S),
        )?;
        within("dead_band_deg", self.dead_band_deg, Closed(0.0), Closed(MAX_DEAD_BAND_DEG))?;
        within("fast_erect_s", self.fast_erect_s, Closed(0.0), Closed(3600.0))?;
        if let Some(r) = self.cutout_turn_rate_deg_s {
            within("cutout_turn_rate_deg_s", r, Open(0.0), Closed(90.0))?;
        }
        if let Some(g) = self.cutout_specific_force_g {
            within("cutout_specific_force_g", g, Open(0.0), Closed(1.0))?;
        }
        within("initial_tilt_deg", self.initial_tilt_deg, Closed(0.0), Open(45.0))?;
        within(
            "initial_tilt_azimuth_deg",
            self.initial_tilt_azimuth_deg,
            Open(f64::NEG_INFINITY),
            Open(f64::INFINITY),
        )?;
        within("erected_within_deg", self.erected_within_deg, Open(0.0), Open(45.0))?;
        Ok(())
    }

    /// The erection system in SI units.
    pub fn erection(&self) -> Erection {
        let mut e = Erection::new(match self.erection {
            ErectionLaw::ConstantRate => Law::ConstantRate,
            ErectionLaw::Proportional => Law::Proportional,
        });
        e.rate_rad_s = rad_s_from_deg_per_min(self.erection_rate_deg_per_min);
        e.time_constant_s = self.erection_time_constant_s;
        e.dead_band_rad = rad(self.dead_band_deg);
        e.fast_erect_s = self.fast_erect_s;
        e.fast_rate_rad_s = rad_s_from_deg_per_min(self.fast_erection_rate_deg_per_min);
        e.fast_time_constant_s = self.fast_erection_time_constant_s;
        e.cutout_turn_rate_rad_s = self.cutout_turn_rate_deg_s.map(rad);
        e.cutout_specific_force_g = self.cutout_specific_force_g;
        e.level_time_constant_s = self.level_time_constant_s;
        e
    }
}

impl Vertical {
    /// `[vertical]` as the scenario gave it, read and checked: bad input names the key
    /// (`vertical.KEY`), the value and the allowed range.
    pub fn read(table: &toml::Value) -> Result<Vertical, String> {
        let v: Vertical = serde_path_to_error::deserialize(table.clone()).map_err(|e| {
            let path = format!("{TABLE}.{}", e.path());
            let shown = table
                .as_table()
                .and_then(|t| value_at(t, &e.path().to_string()))
                .map(|v| format!(" = {v}"))
                .unwrap_or_default();
            format!("key {path}{shown}: {}", plain_message(&path, e.inner().message().trim()))
        })?;
        v.validate()?;
        Ok(v)
    }

    /// The table written back: only the keys off their defaults; `None` when none is.
    pub fn canonical(&self) -> Option<toml::Value> {
        if self.is_default() {
            return None;
        }
        let mut t = toml::Value::try_from(self).expect("the table serialises");
        let d = toml::Value::try_from(Vertical::default()).expect("the table serialises");
        if let (Some(t), Some(d)) = (t.as_table_mut(), d.as_table()) {
            t.retain(|k, v| d.get(k) != Some(v));
        }
        Some(t)
    }

    /// The scenario's `[vertical]` (defaults where it has none).
    pub fn of(s: &Scenario) -> Result<Vertical, RigError> {
        match s.tables.get(TABLE) {
            None => Ok(Vertical::default()),
            Some(t) => Vertical::read(t).map_err(RigError::input),
        }
    }
}

/// An end of a range: in it (closed) or not (open).
#[derive(Debug, Clone, Copy)]
enum End {
    Open(f64),
    Closed(f64),
}
use End::{Closed, Open};

/// `vertical.KEY = v` within the range, else a message naming key, value and range.
fn within(key: &str, v: f64, lo: End, hi: End) -> Result<(), String> {
    let above = match lo {
        Open(a) => v > a,
        Closed(a) => v >= a,
    };
    let below = match hi {
        Open(b) => v < b,
        Closed(b) => v <= b,
    };
    if v.is_finite() && above && below {
        return Ok(());
    }
    let range = match (lo, hi) {
        (Open(a), Open(b)) if a.is_infinite() && b.is_infinite() => "finite".to_string(),
        (lo, hi) => {
            let (l, a) = match lo {
                Open(a) => ("(", a),
                Closed(a) => ("[", a),
            };
            let (r, b) = match hi {
                Open(b) => (")", b),
                Closed(b) => ("]", b),
            };
            format!("{l}{}, {}{r}", num(a), num(b))
        }
    };
    Err(format!("vertical.{key} = {} is out of range {range}", num(v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults pass; each range is probed at its ends: a value at a closed end passes,
    /// at an open end and just outside a closed one fails with a message naming the key.
    #[test]
    fn ranges_are_checked_at_their_ends() {
        assert!(Vertical::default().validate().is_ok());
        let probe = |f: &dyn Fn(&mut Vertical, f64), v: f64| {
            let mut k = Vertical::default();
            f(&mut k, v);
            k.validate()
        };
        type Set = fn(&mut Vertical, f64);
        let cases: [(&str, Set, f64, bool); 12] = [
            ("erection_rate_deg_per_min", |k, v| k.erection_rate_deg_per_min = v, 0.0, false),
            ("erection_rate_deg_per_min", |k, v| k.erection_rate_deg_per_min = v, 600.0, true),
            ("erection_rate_deg_per_min", |k, v| k.erection_rate_deg_per_min = v, 600.001, false),
            ("erection_time_constant_s", |k, v| k.erection_time_constant_s = v, 1.0, true),
            ("erection_time_constant_s", |k, v| k.erection_time_constant_s = v, 0.999, false),
            ("dead_band_deg", |k, v| k.dead_band_deg = v, 5.0, true),
            ("dead_band_deg", |k, v| k.dead_band_deg = v, -1e-9, false),
            ("level_time_constant_s", |k, v| k.level_time_constant_s = v, 10.001, false),
            ("cutout_specific_force_g", |k, v| k.cutout_specific_force_g = Some(v), 0.0, false),
            ("cutout_turn_rate_deg_s", |k, v| k.cutout_turn_rate_deg_s = Some(v), 90.0, true),
            ("initial_tilt_deg", |k, v| k.initial_tilt_deg = v, 45.0, false),
            ("initial_tilt_azimuth_deg", |k, v| k.initial_tilt_azimuth_deg = v, f64::NAN, false),
        ];
        for (key, set, v, ok) in cases {
            let r = probe(&set, v);
            assert_eq!(r.is_ok(), ok, "{key} = {v}: {r:?}");
            if let Err(m) = r {
                assert!(m.contains(&format!("vertical.{key}")), "{m}");
            }
        }
        // The level's 10 s at the bound fails only through the time constant it then needs.
        let mut k = Vertical {
            level_time_constant_s: 10.0,
            erection_time_constant_s: 40.0,
            ..Vertical::default()
        };
        k.fast_erection_time_constant_s = 40.0;
        assert!(k.validate().is_ok(), "{:?}", k.validate());
    }

    /// The docs' key table (docs/scenario.md#vertical) lists exactly these keys, each with this
    /// code's default.
    #[test]
    fn the_docs_table_is_the_code() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.md"))
                .unwrap();
        let start = text.find("## [vertical]").expect("the keys' section");
        let rows: Vec<(String, String)> = text[start..]
            .lines()
            .skip_while(|l| !l.starts_with("| key"))
            .skip(2)
            .take_while(|l| l.starts_with('|'))
            .map(|l| {
                let c: Vec<&str> = l.split('|').map(str::trim).collect();
                (c[1].trim_matches('`').to_string(), c[2].to_string())
            })
            .collect();
        let code = toml::Value::try_from(Vertical::default()).unwrap();
        let code = code.as_table().unwrap();
        let mut names: Vec<&String> = rows.iter().map(|r| &r.0).collect();
        names.sort();
        let mut want: Vec<String> = code.keys().cloned().collect();
        want.extend(["cutout_turn_rate_deg_s".into(), "cutout_specific_force_g".into()]);
        want.sort();
        assert_eq!(names, want.iter().collect::<Vec<_>>(), "documented keys vs the code's");
        for (key, default) in &rows {
            let shown = default.split_whitespace().next().unwrap_or("").trim_matches('`');
            match code.get(key) {
                None => assert_eq!(shown, "none", "{key}"),
                Some(toml::Value::String(s)) => assert_eq!(shown, format!("\"{s}\""), "{key}"),
                Some(v) => {
                    let x = v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap();
                    assert_eq!(shown.parse::<f64>().ok(), Some(x), "{key}: docs {shown}, code {x}");
                }
            }
        }
    }
}
