//! The columns of a run's samples: one per value of a row of each series, named after the
//! series (`alpha_rad`; a 3-vector's `h_level.x`, `.y`, `.z`; any other vector's `deck_q[0]`,
//! `deck_q[1]`, …), each with its unit.

/// One column of a run's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its name: the series' for a scalar, `series.x` or `series[i]` for a vector's column.
    pub name: String,
    /// The series it belongs to (`Series::name`).
    pub series: String,
    /// Its unit (`rad`, `m/s`, `N.m`, `1` for a dimensionless value); empty where its
    /// instrument gives none.
    pub unit: String,
    /// Its values, one per observation.
    pub values: Vec<f64>,
}

/// The column names of a series of `columns` values per row: its own name for a scalar,
/// `.x/.y/.z` for a 3-vector, `[0]`, `[1]`, … for any other vector.
pub fn column_names(series: &str, columns: usize) -> Vec<String> {
    match columns {
        1 => vec![series.to_string()],
        3 => ["x", "y", "z"].iter().map(|c| format!("{series}.{c}")).collect(),
        n => (0..n).map(|i| format!("{series}[{i}]")).collect(),
    }
}

/// The unit a series' name ends in, by the rig's naming of quantities (`alpha_rad`,
/// `torque_n_m`, `true_speed_m_s`, `t_s`), in UCUM's ASCII form (`N.m`, `m/s2`); the longest
/// suffix that matches wins. `None` for a name that ends in none of them. A name whose ending
/// means something else (an integral `…_rad_s` in rad·s) has its unit given by its instrument
/// (`Samples::units`).
pub fn unit_of(name: &str) -> Option<&'static str> {
    const SUFFIXES: &[(&str, &str)] = &[
        ("_deg_per_h", "deg/h"),
        ("_rad_s2", "rad/s2"),
        ("_rad_s", "rad/s"),
        ("_deg_s", "deg/s"),
        ("_m_s2", "m/s2"),
        ("_m_s", "m/s"),
        ("_n_m", "N.m"),
        ("_rad", "rad"),
        ("_deg", "deg"),
        ("_hz", "Hz"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    SUFFIXES.iter().filter(|(s, _)| name.ends_with(s)).max_by_key(|(s, _)| s.len()).map(|x| x.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scalars keep their name, 3-vectors take x/y/z, others an index.
    #[test]
    fn names_of_columns() {
        assert_eq!(column_names("alpha_rad", 1), ["alpha_rad"]);
        assert_eq!(column_names("h_level", 3), ["h_level.x", "h_level.y", "h_level.z"]);
        assert_eq!(column_names("q", 2), ["q[0]", "q[1]"]);
    }

    /// The longest matching ending decides: a rate is not read as an angle, nor a speed as a
    /// time; a name without a unit has none.
    #[test]
    fn units_from_names() {
        assert_eq!(unit_of("t_s"), Some("s"));
        assert_eq!(unit_of("alpha_rad"), Some("rad"));
        assert_eq!(unit_of("input_rate_rad_s"), Some("rad/s"));
        assert_eq!(unit_of("true_speed_m_s"), Some("m/s"));
        assert_eq!(unit_of("torque_n_m"), Some("N.m"));
        assert_eq!(unit_of("drift_deg_per_h"), Some("deg/h"));
        assert_eq!(unit_of("h_level"), None);
    }
}
