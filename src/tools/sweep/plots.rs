//! A sweep's plots of its instrument's headline number (`Part::headline`): the histogram over
//! the points, the closed form as a dense curve with the simplified model and the multibody
//! points over one key, heat maps over two.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::Instrument;
use crate::instrument::part::Headline;
use crate::output::plot::{self, PALETTE, Series, Style};
use crate::tools::sweep::SweepResult;
use crate::tools::sweep::row::Row;
use crate::tools::sweep::spec::{Param, SweepSpec};
use std::path::{Path, PathBuf};

/// One heat map of a grid: its file's suffix, what it shows, its colour bar's label, its scale
/// and its values.
type HeatMap<'a> = (&'a str, String, &'a str, plot::HeatScale, Vec<Vec<f64>>);

impl SweepResult {
    /// `sweep-histogram.png/.svg`: the multibody headline number over the `ok` points, with
    /// the mean, its 95% interval and the mean closed form (needs two points).
    fn histogram(&self, dir: &Path, h: &Headline) -> Result<Vec<PathBuf>, RigError> {
        let key = h.multibody;
        let Some(st) = self.statistics.get(key).filter(|s| s.n >= 2) else {
            return Ok(Vec::new());
        };
        let values: Vec<f64> =
            self.rows.iter().filter(|r| r.status == "ok").filter_map(|r| r.get(key)).collect();
        let mean = format!("mean {:.4}", st.mean);
        let ci = st
            .ci95
            .map(|[lo, hi]| (lo, hi, format!("95% interval of the mean [{lo:.4}, {hi:.4}]")));
        let cf = self
            .statistics
            .get(h.closed_form)
            .map(|c| (c.mean, format!("closed form, mean {:.4}", c.mean)));
        let mut markers =
            vec![plot::Marker { label: &mean, x: st.mean, color: PALETTE[3], style: Style::Line }];
        if let Some((lo, hi, label)) = &ci {
            markers.push(plot::Marker { label, x: *lo, color: PALETTE[3], style: Style::Dashed });
            markers.push(plot::Marker {
                label: "",
                x: *hi,
                color: PALETTE[3],
                style: Style::Dashed,
            });
        }
        if let Some((x, label)) = &cf {
            markers.push(plot::Marker { label, x: *x, color: PALETTE[2], style: Style::Dashed });
        }
        let keys: Vec<&str> = self.params.iter().map(|p| p.key.as_str()).collect();
        plot::histogram(
            &dir.join("sweep-histogram"),
            &format!(
                "{}: multibody {} over {} ({} points)",
                self.scenario,
                h.label,
                keys.join(" × "),
                st.n
            ),
            &format!("{} ({})", h.label, h.unit),
            &values,
            &markers,
        )
    }

    /// The plots of the sweep's headline number (`Part::headline`): the histogram, and the
    /// curve over one key or the heat maps over two.
    pub(super) fn plots(&self, dir: &Path, spec: &SweepSpec) -> Result<Vec<PathBuf>, RigError> {
        let Some(it) = self.instrument() else { return Ok(Vec::new()) };
        let h = &it.part().headline;
        let mut out = self.histogram(dir, h)?;
        out.extend(self.curves(dir, spec, it)?);
        Ok(out)
    }

    fn curves(
        &self,
        dir: &Path,
        spec: &SweepSpec,
        it: &dyn Instrument,
    ) -> Result<Vec<PathBuf>, RigError> {
        let nums: Option<Vec<Vec<f64>>> = self.params.iter().map(Param::numeric).collect();
        let Some(nums) = nums else {
            return Ok(Vec::new());
        };
        // The closed form's curve from the resolved inputs, as `rig analytic` (no run).
        let closed_form_at = |sc: &Scenario| it.headline_closed_form(sc);
        self.headline_plots(dir, spec, &nums, &it.part().headline, &closed_form_at)
    }

    /// The plots of a sweep's headline number: over one key `STEM.png/.svg`, the closed form as
    /// a dense curve over the key's range, the simplified model and the multibody points; over
    /// two keys heat maps of the multibody value, the closed form and their difference
    /// (`STEM-multibody`, `STEM-closed-form`, `STEM-difference`, centred on zero: white where
    /// the models agree, grey where a point has no value).
    fn headline_plots(
        &self,
        dir: &Path,
        spec: &SweepSpec,
        nums: &[Vec<f64>],
        h: &Headline,
        closed_form_at: &dyn Fn(&Scenario) -> Option<f64>,
    ) -> Result<Vec<PathBuf>, RigError> {
        let value = |r: &Row, k: usize| r.values[k].parse::<f64>().unwrap_or(f64::NAN);
        let (label, unit) = (h.label, h.unit);
        if self.params.len() == 1 {
            let key = &self.params[0].key;
            let (lo, hi) = nums[0]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let curve: Vec<(f64, f64)> = (0..=200)
                .filter_map(|i| {
                    let x = lo + (hi - lo) * i as f64 / 200.0;
                    let sc = spec.scenario(&[format!("{x}")]).ok()?;
                    Some((x, closed_form_at(&sc)?))
                })
                .collect();
            let pts = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<(f64, f64)> {
                self.rows.iter().filter_map(|r| Some((value(r, 0), f(r)?))).collect()
            };
            let (mb, ode) = (pts(&|r| r.get(h.multibody)), pts(&|r| r.get(h.simplified)));
            return plot::xy_chart(
                &dir.join(h.stem),
                &format!("{}: {label} vs {key}", self.scenario),
                key,
                &format!("{label} ({unit})"),
                &[
                    Series {
                        label: "closed form",
                        points: &curve,
                        color: PALETTE[0],
                        style: Style::Line,
                    },
                    Series {
                        label: h.simplified_label,
                        points: &ode,
                        color: PALETTE[2],
                        style: Style::Dashed,
                    },
                    Series {
                        label: "multibody (MuJoCo)",
                        points: &mb,
                        color: PALETTE[3],
                        style: Style::Markers,
                    },
                ],
            );
        }
        let (xs, ys) = (&nums[1], &nums[0]);
        let grid = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<Vec<f64>> {
            let mut z = vec![vec![f64::NAN; xs.len()]; ys.len()];
            for r in &self.rows {
                z[r.index / xs.len()][r.index % xs.len()] = f(r).unwrap_or(f64::NAN);
            }
            z
        };
        let (kx, ky) = (&self.params[1].key, &self.params[0].key);
        let note = if self.partial {
            vec!["PARTIAL: grey cells were not run".to_string()]
        } else {
            vec![]
        };
        let unit_label = format!("{label} ({unit})");
        let diff_label = format!("mb − cf ({unit})");
        let difference = |r: &Row| Some(r.get(h.multibody)? - r.get(h.closed_form)?);
        let maps: [HeatMap; 3] = [
            (
                "multibody",
                format!("multibody {label}"),
                &unit_label,
                plot::HeatScale::Range,
                grid(&|r| r.get(h.multibody)),
            ),
            (
                "closed-form",
                format!("closed-form {label}"),
                &unit_label,
                plot::HeatScale::Range,
                grid(&|r| r.get(h.closed_form)),
            ),
            (
                "difference",
                format!("{label}: multibody − closed form"),
                &diff_label,
                plot::HeatScale::Centered,
                grid(&difference),
            ),
        ];
        let mut out = Vec::new();
        for (file, what, axis, scale, z) in maps {
            out.extend(plot::heat_map_scaled(
                &dir.join(format!("{}-{file}", h.stem)),
                &format!("{}: {what} ({unit})", self.scenario),
                &note,
                (kx, ky, axis),
                (xs, ys, &z),
                scale,
            )?);
        }
        Ok(out)
    }
}
