//! Units of limits: a limit is written in any unit of the field's dimension (an angle, a rate
//! as an angle per interval such as `deg/10min`, a speed, a time, a length) and converted to
//! the field's own unit, which its name carries (`_deg_per_h`, `_rad_s`, `_deg_s`, `_deg`,
//! `_rad`, `_m_s`, `_s`, `_m`).

/// A unit as its dimension and its size in SI units (angles in rad, times in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub dimension: Dimension,
    /// Size of one of this unit in SI (rad, rad/s, m/s, s, m or 1).
    pub si: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Angle,
    AngularRate,
    Speed,
    Time,
    Length,
    Number,
}

impl Dimension {
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Angle => "an angle",
            Dimension::AngularRate => "an angular rate",
            Dimension::Speed => "a speed",
            Dimension::Time => "a time",
            Dimension::Length => "a length",
            Dimension::Number => "a pure number",
        }
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

fn angle(s: &str) -> Option<f64> {
    Some(match s {
        "deg" | "°" => DEG,
        "rad" => 1.0,
        "mrad" => 1e-3,
        "arcmin" | "'" => DEG / 60.0,
        "arcsec" | "\"" => DEG / 3600.0,
        _ => return None,
    })
}

fn time(s: &str) -> Option<f64> {
    Some(match s {
        "s" => 1.0,
        "min" => 60.0,
        "h" => 3600.0,
        _ => return None,
    })
}

/// An interval such as `h`, `10min`, `10 min`, `15min`, `2.5 s`.
fn interval(s: &str) -> Option<f64> {
    let s = s.trim();
    let split = s.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(s.len());
    let (count, name) = (s[..split].trim(), s[split..].trim());
    let n = if count.is_empty() {
        1.0
    } else {
        count.parse::<f64>().ok().filter(|n| n.is_finite() && *n > 0.0)?
    };
    Some(n * time(name)?)
}

/// Parses a unit: `deg`, `rad`, `mrad`, `arcmin`, `arcsec`; a rate `ANGLE/INTERVAL` with the
/// interval in `s`, `min` or `h`, optionally preceded by a count (`deg/h`, `deg/10min`,
/// `arcsec/s`); `m/s`; `s`, `min`, `h`; `m`; `1` (a pure number). `None` if not one of these.
pub fn parse(text: &str) -> Option<Unit> {
    let t = text.trim();
    if let Some((a, b)) = t.split_once('/') {
        if a.trim() == "m" && b.trim() == "s" {
            return Some(Unit { dimension: Dimension::Speed, si: 1.0 });
        }
        return Some(Unit {
            dimension: Dimension::AngularRate,
            si: angle(a.trim())? / interval(b)?,
        });
    }
    if let Some(a) = angle(t) {
        return Some(Unit { dimension: Dimension::Angle, si: a });
    }
    if let Some(s) = time(t) {
        return Some(Unit { dimension: Dimension::Time, si: s });
    }
    match t {
        "m" => Some(Unit { dimension: Dimension::Length, si: 1.0 }),
        "1" | "" => Some(Unit { dimension: Dimension::Number, si: 1.0 }),
        _ => None,
    }
}

/// The unit a field's name carries, and its written form: `drift_deg_per_h` → deg/h. An
/// element of an array field (`turn.pitch_error_deg.3`) has its array's unit.
pub fn of_field(field: &str) -> (Unit, &'static str) {
    let field = match field.rsplit_once('.') {
        Some((array, index)) if !index.is_empty() && index.bytes().all(|b| b.is_ascii_digit()) => {
            array
        }
        _ => field,
    };
    let suffixes: [(&str, &str); 8] = [
        ("_deg_per_h", "deg/h"),
        // Before `_s`: a rate per second (`natural_frequency_rad_s`) is not a time.
        ("_rad_s", "rad/s"),
        ("_deg_s", "deg/s"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_m_s", "m/s"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    for (suffix, unit) in suffixes {
        if field.ends_with(suffix) {
            return (parse(unit).expect("a known unit"), unit);
        }
    }
    (parse("1").expect("a known unit"), "1")
}

/// The units accepted, for messages.
pub const ACCEPTED: &str = "deg, rad, mrad, arcmin, arcsec; ANGLE/INTERVAL such as deg/h, deg/10min, arcsec/s; m/s; s, min, h; m; 1";

#[cfg(test)]
mod tests {
    use super::*;

    /// One degree per 10 min is 6 deg/h (so 4° per 10 min is 24), per 15 min 4 deg/h (3° per
    /// 15 min is 12); arcmin and arcsec are 1/60 and 1/3600 of a degree; a speed is not a rate
    /// of an angle.
    #[test]
    fn rates_per_interval_convert_to_deg_per_h() {
        let per_h = parse("deg/h").unwrap().si;
        for (u, want) in [
            ("deg/10min", 6.0),
            ("deg/10 min", 6.0),
            ("deg/15min", 4.0),
            ("arcmin/min", 1.0),
            ("arcsec/s", 1.0),
            ("deg/h", 1.0),
        ] {
            let got = parse(u).unwrap().si / per_h;
            assert!((got - want).abs() < 1e-12 * want, "{u}: {got}");
        }
        assert_eq!(parse("m/s").unwrap().dimension, Dimension::Speed);
        assert_eq!(parse("arcmin").unwrap().si * 60.0, parse("deg").unwrap().si);
        for bad in ["furlong", "deg/fortnight", "deg/0min", "deg/-1h", "m/h"] {
            assert!(parse(bad).is_none(), "{bad}");
        }
        assert_eq!(of_field("drift_deg_per_h").1, "deg/h");
        assert_eq!(of_field("turn.tilt_amplitude_deg").1, "deg");
        assert_eq!(of_field("turn.pitch_error_deg.3").1, "deg");
        assert_eq!(of_field("velocity_error_m_s").1, "m/s");
        assert_eq!(of_field("deck_tracking_error_rad").1, "rad");
        assert_eq!(of_field("natural_frequency_rad_s").1, "rad/s");
        assert_eq!(of_field("input_rate_deg_s").0.dimension, Dimension::AngularRate);
    }
}
