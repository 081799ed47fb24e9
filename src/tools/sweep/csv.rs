//! `sweep.csv`: one row per point — its index, the swept values, its status, its instrument's
//! columns (`Part::sweep_columns`; a column written only for some sweeps when a row has a value
//! for it), warnings, steps and wall time (last: the one a comparison of two sweeps leaves out).

use crate::tools::sweep::SweepResult;

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl SweepResult {
    /// The columns written: the instrument's, a conditional one only when some row has a value
    /// for the column it waits on.
    pub fn columns(&self) -> Vec<&'static str> {
        let Some(it) = self.instrument() else { return Vec::new() };
        it.part()
            .sweep_columns
            .iter()
            .filter(|c| c.when.is_none_or(|w| self.rows.iter().any(|r| r.get(w).is_some())))
            .map(|c| c.name)
            .collect()
    }

    /// `sweep.csv`: one row per point.
    pub fn csv(&self) -> String {
        let columns = self.columns();
        let mut out = String::from("index");
        for p in &self.params {
            out += &format!(",{}", csv_field(&p.key));
        }
        out += ",status";
        for c in &columns {
            out += &format!(",{c}");
        }
        out += ",warnings,steps,wall_time_s\n";
        for r in &self.rows {
            out += &format!("{}", r.index);
            for v in &r.values {
                out += &format!(",{}", csv_field(v));
            }
            out += &format!(",{}", csv_field(&r.status));
            for c in &columns {
                out += &format!(",{}", opt(r.get(c)));
            }
            // Several warnings in one field, separated by " | " (a warning may hold "; ").
            out +=
                &format!(",{},{},{}\n", csv_field(&r.warnings.join(" | ")), r.steps, r.wall_time_s);
        }
        out
    }
}
