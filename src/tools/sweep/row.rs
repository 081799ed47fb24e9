//! One point's row of a sweep: its index and values, how its run ended, its instrument's
//! columns (`Part::sweep_columns`), steps, wall time and warnings.

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One point's results.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Row {
    pub index: usize,
    pub values: Vec<String>,
    /// `ok`, `diverged at T s: …`, `interrupted at T s` or `error: …`.
    pub status: String,
    /// The instrument's columns (`Part::sweep_columns`), in its order, each at the top level of
    /// the row's JSON (`null` where a model gives none); a column written only for some sweeps
    /// (`SweepColumn::when`) is absent where the point has no value.
    #[serde(flatten)]
    pub columns: Columns,
    pub steps: u64,
    pub wall_time_s: f64,
    /// The run's warnings (its quality flags and MuJoCo's), as `rig run` prints them; empty
    /// when all is well.
    #[serde(default)]
    pub warnings: Vec<String>,
}

impl Row {
    /// The value of a column, when the point has one.
    pub fn get(&self, column: &str) -> Option<f64> {
        self.columns.0.iter().find(|(n, _)| n == column).and_then(|(_, v)| *v)
    }

    /// Whether the row has the column at all (with a value or `null`).
    pub fn has(&self, column: &str) -> bool {
        self.columns.0.iter().any(|(n, _)| n == column)
    }
}

/// A row's columns by name, in their order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Columns(pub Vec<(String, Option<f64>)>);

impl Serialize for Columns {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Columns {
    fn deserialize<D: Deserializer<'de>>(de: D) -> Result<Columns, D::Error> {
        struct Ordered;
        impl<'de> Visitor<'de> for Ordered {
            type Value = Columns;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a sweep row's columns: numbers or null by name")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Columns, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Option<f64>>()? {
                    out.push((k, v));
                }
                Ok(Columns(out))
            }
        }
        de.deserialize_map(Ordered)
    }
}

/// Whether a row is finished work: `ok` or diverged (a divergence is a result); interrupted
/// and failed points are run again by `--resume`.
pub fn is_done(row: &Row) -> bool {
    row.status == "ok" || row.status.starts_with("diverged")
}
