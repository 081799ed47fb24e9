//! Recorded deck motion (`motion.file`): a CSV of deck attitude against time, checked and
//! interpolated by C2 cubic splines.
//!
//! Columns (a header line names them, in any order): `t_s`, `pitch_deg`, `roll_deg`, and
//! optionally `heave_m` and `heading_deg`. Times strictly increasing, no gaps (no interval
//! longer than [`MAX_GAP_RATIO`] × the median interval), every value finite, the file covering
//! [0, `sim.duration_s`]. Blank lines and lines starting with `#` are skipped.
//!
//! Interpolation: a cubic spline through every sample, with end slopes from the cubic through
//! the first (last) four samples. Its value, rate and acceleration are one piecewise cubic and
//! its first two derivatives, so the deck drive's q, q̇ and q̈ are consistent with each other
//! (q̈ continuous, piecewise linear). The accelerations are the part that matters (the gimbal
//! centre's acceleration `z_c·θ̈` is what the sensor sees), so the sampling is accepted only
//! when they are resolved: the spline through every other sample is compared with the full
//! spline at the left-out samples; for an O(h²) acceleration error that difference is 3× the
//! full spline's own error (Richardson), which must stay below [`MAX_ACCEL_ERROR`] of the RMS
//! acceleration.

use std::path::Path;

/// Largest interval allowed, as a multiple of the median interval (a dropped sample in a
/// uniformly sampled file gives 2×).
pub const MAX_GAP_RATIO: f64 = 1.5;

/// Largest estimated RMS error of the interpolated accelerations at the samples, relative to
/// their RMS. A sinusoid sampled at N points per period has (2π/N)²/12 there (about twice
/// the RMS error along the curve): 1% needs N ≥ 18.
pub const MAX_ACCEL_ERROR: f64 = 0.01;

/// A C2 cubic spline `y(t)` through samples, with its first two derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl Spline {
    /// The largest magnitude of the values it passes through.
    pub fn max_abs(&self) -> f64 {
        self.y.iter().fold(0.0, |a, y| a.max(y.abs()))
    }

    /// The spline through `(t, y)` (t strictly increasing, at least 4 points).
    pub fn new(t: &[f64], y: &[f64]) -> Spline {
        let n = t.len();
        assert!(n >= 4 && y.len() == n, "a spline needs at least 4 samples");
        // End slopes: derivative of the cubic through four end samples (exact for cubics).
        let slope = |ts: [f64; 4], ys: [f64; 4], at: f64| -> f64 {
            let mut d = 0.0;
            for j in 0..4 {
                // d/dt of the Lagrange basis polynomial ℓ_j at `at`.
                let mut sum = 0.0;
                for k in 0..4 {
                    if k == j {
                        continue;
                    }
                    let mut prod = 1.0 / (ts[j] - ts[k]);
                    for l in 0..4 {
                        if l != j && l != k {
                            prod *= (at - ts[l]) / (ts[j] - ts[l]);
                        }
                    }
                    sum += prod;
                }
                d += ys[j] * sum;
            }
            d
        };
        let d0 = slope([t[0], t[1], t[2], t[3]], [y[0], y[1], y[2], y[3]], t[0]);
        let d1 = slope(
            [t[n - 4], t[n - 3], t[n - 2], t[n - 1]],
            [y[n - 4], y[n - 3], y[n - 2], y[n - 1]],
            t[n - 1],
        );
        // Clamped spline: tridiagonal system for the knot second derivatives (Thomas algorithm).
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let (mut sub, mut diag, mut sup, mut rhs) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        diag[0] = 2.0 * h[0];
        sup[0] = h[0];
        rhs[0] = 6.0 * ((y[1] - y[0]) / h[0] - d0);
        for i in 1..n - 1 {
            sub[i] = h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i];
            rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        }
        sub[n - 1] = h[n - 2];
        diag[n - 1] = 2.0 * h[n - 2];
        rhs[n - 1] = 6.0 * (d1 - (y[n - 1] - y[n - 2]) / h[n - 2]);
        for i in 1..n {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
        }
        Spline { t: t.to_vec(), y: y.to_vec(), m }
    }

    /// (value, first derivative, second derivative) at `t`; beyond the ends, the end cubic.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        let i = match self.t.partition_point(|&x| x <= t) {
            0 => 0,
            k => (k - 1).min(n - 2),
        };
        let h = self.t[i + 1] - self.t[i];
        let a = (self.t[i + 1] - t) / h;
        let b = (t - self.t[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let y = a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let yd = (self.y[i + 1] - self.y[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0
            + (3.0 * b * b - 1.0) / 6.0 * h * m1;
        let ydd = a * m0 + b * m1;
        (y, yd, ydd)
    }

    /// Estimated RMS error of the interpolated second derivative relative to its RMS, from
    /// the spline through every other sample (see the module notes); 0 for a straight line or
    /// a constant (accelerations below 1e-9 of the values' scale over a sampling interval²).
    pub fn relative_accel_error(&self) -> Option<f64> {
        let even: Vec<usize> = (0..self.t.len()).step_by(2).collect();
        if even.len() < 4 {
            return None;
        }
        let te: Vec<f64> = even.iter().map(|&i| self.t[i]).collect();
        let ye: Vec<f64> = even.iter().map(|&i| self.y[i]).collect();
        let half = Spline::new(&te, &ye);
        let (mut err2, mut acc2, mut n) = (0.0, 0.0, 0usize);
        for i in (1..self.t.len() - 1).step_by(2) {
            let full = self.m[i];
            let coarse = half.eval(self.t[i]).2;
            err2 += ((coarse - full) / 3.0).powi(2);
            n += 1;
        }
        for &m in &self.m {
            acc2 += m * m;
        }
        let acc_rms = (acc2 / self.m.len() as f64).sqrt();
        let err_rms = (err2 / n.max(1) as f64).sqrt();
        // Accelerations at the rounding level of the values (a constant column) count as none.
        let mut dts: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        dts.sort_by(f64::total_cmp);
        let h = dts[dts.len() / 2];
        let floor = 1e-9 * self.y.iter().fold(0.0f64, |a, y| a.max(y.abs())) / (h * h);
        Some(if acc_rms > floor { err_rms / acc_rms } else { 0.0 })
    }
}

/// A recorded motion, read and checked; splines in the file's units (deg, m).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedMotion {
    /// The file as resolved (for messages).
    pub path: String,
    pub t_s: Vec<f64>,
    pub pitch_deg: Spline,
    pub roll_deg: Spline,
    pub heave_m: Option<Spline>,
    pub heading_deg: Option<Spline>,
    /// Median sampling interval (s).
    pub median_dt_s: f64,
}

const COLUMNS: [&str; 5] = ["t_s", "pitch_deg", "roll_deg", "heave_m", "heading_deg"];

/// Largest magnitude of each column's values, and why (`None`: any finite value).
/// - pitch and roll below [`MAX_DECK_ANGLE_DEG`]: the deck's pitch–roll Cardan pair locks at
///   90°; the margin is the one the harmonic amplitudes get (`motion.pitch_amplitude_deg`);
/// - heave within [`MAX_HEAVE_M`]: twice the largest wave recorded at sea (the Draupner wave,
///   25.6 m crest to trough, 1995) — a larger value is a unit mistake (mm for m), not a sea;
/// - time and heading: any finite value (a heading may wind up over many turns).
const LIMITS: [Option<(f64, &str)>; 5] = [
    None,
    Some((MAX_DECK_ANGLE_DEG, "the deck's pitch–roll gimbal-lock margin")),
    Some((MAX_DECK_ANGLE_DEG, "the deck's pitch–roll gimbal-lock margin")),
    Some((MAX_HEAVE_M, "twice the largest wave recorded at sea; is the column in metres?")),
    None,
];

/// Largest deck pitch or roll (deg), as for `motion.pitch_amplitude_deg`.
pub const MAX_DECK_ANGLE_DEG: f64 = 80.0;

/// Largest heave (m) of a recorded motion.
pub const MAX_HEAVE_M: f64 = 50.0;

impl RecordedMotion {
    /// Reads and checks `path`; the file must cover [0, `duration_s`]. Errors name the file,
    /// line, column and value.
    pub fn load(path: &Path, duration_s: f64) -> Result<RecordedMotion, String> {
        // `builtin:NAME`: a data file the binary carries (crate::config::builtin::DATA).
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(stem) = name.strip_prefix(crate::config::builtin::PREFIX) {
            let text = crate::config::builtin::data(stem)
                .ok_or_else(|| format!("no built-in data file named {name:?}"))?;
            return Self::parse(text, name, duration_s);
        }
        let shown = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
        Self::parse(&text, &shown, duration_s)
    }

    /// Parses and checks CSV text (`shown` names it in messages).
    pub fn parse(text: &str, shown: &str, duration_s: f64) -> Result<RecordedMotion, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| {
            format!("{shown}: empty file (expected a header t_s,pitch_deg,roll_deg)")
        })?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut col = [None; 5];
        for (j, name) in names.iter().enumerate() {
            let k = COLUMNS.iter().position(|c| c == name).ok_or_else(|| {
                format!("{shown}:1: unknown column {name:?} (allowed: {})", COLUMNS.join(", "))
            })?;
            if col[k].replace(j).is_some() {
                return Err(format!("{shown}:1: column {name:?} appears twice"));
            }
        }
        for k in 0..3 {
            if col[k].is_none() {
                return Err(format!(
                    "{shown}:1: missing column {:?} (required: t_s, pitch_deg, roll_deg)",
                    COLUMNS[k]
                ));
            }
        }
        let mut data: [Vec<f64>; 5] = Default::default();
        for (ln, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(format!(
                    "{shown}:{}: {} fields, the header has {}",
                    ln + 1,
                    fields.len(),
                    names.len()
                ));
            }
            for k in 0..5 {
                let Some(j) = col[k] else { continue };
                let v: f64 = fields[j].parse().map_err(|_| {
                    format!("{shown}:{}: {} = {:?} is not a number", ln + 1, COLUMNS[k], fields[j])
                })?;
                if !v.is_finite() {
                    return Err(format!(
                        "{shown}:{}: {} = {v} is not a finite number",
                        ln + 1,
                        COLUMNS[k]
                    ));
                }
                if let Some((bound, why)) = LIMITS[k]
                    && v.abs() > bound
                {
                    return Err(format!(
                        "{shown}:{}: {} = {v} is outside [−{bound}, {bound}] ({why})",
                        ln + 1,
                        COLUMNS[k]
                    ));
                }
                data[k].push(v);
            }
        }
        let t = &data[0];
        if t.len() < 8 {
            return Err(format!("{shown}: {} samples; at least 8 are needed", t.len()));
        }
        for i in 1..t.len() {
            if t[i] <= t[i - 1] {
                return Err(format!(
                    "{shown}: t_s must increase strictly: sample {} has t_s = {} after t_s = {}",
                    i + 1,
                    t[i],
                    t[i - 1]
                ));
            }
        }
        let mut dts: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        dts.sort_by(f64::total_cmp);
        let median = dts[dts.len() / 2];
        if let Some(i) = t.windows(2).position(|w| w[1] - w[0] > MAX_GAP_RATIO * median) {
            return Err(format!(
                "{shown}: gap between t_s = {} and {} ({} s, more than {MAX_GAP_RATIO} × the median interval {median} s)",
                t[i],
                t[i + 1],
                t[i + 1] - t[i]
            ));
        }
        if t[0] > 0.0 || t[t.len() - 1] < duration_s {
            return Err(format!(
                "{shown}: covers t_s = {} to {}; it must cover 0 to sim.duration_s = {duration_s}",
                t[0],
                t[t.len() - 1]
            ));
        }
        let spline = |k: usize| col[k].map(|_| Spline::new(t, &data[k]));
        let rec = RecordedMotion {
            path: shown.to_string(),
            t_s: t.clone(),
            pitch_deg: spline(1).expect("required column"),
            roll_deg: spline(2).expect("required column"),
            heave_m: spline(3),
            heading_deg: spline(4),
            median_dt_s: median,
        };
        let coarse = [
            ("pitch_deg", Some(&rec.pitch_deg)),
            ("roll_deg", Some(&rec.roll_deg)),
            ("heave_m", rec.heave_m.as_ref()),
        ];
        for (name, s) in coarse {
            let Some(err) = s.and_then(Spline::relative_accel_error) else {
                continue;
            };
            if err > MAX_ACCEL_ERROR {
                return Err(format!(
                    "{shown}: sampling too coarse for the deck drive: the {name} accelerations are interpolated with an \
                     estimated RMS error of {:.2}% (limit {}%) at the median interval {median} s; record at least \
                     ~18 samples per period of the fastest motion",
                    100.0 * err,
                    100.0 * MAX_ACCEL_ERROR
                ));
            }
        }
        Ok(rec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic is reproduced exactly (end slopes exact for cubics, clamped spline then exact),
    /// with its derivatives, on non-uniform knots.
    #[test]
    fn spline_reproduces_a_cubic() {
        let f = |t: f64| {
            (1.0 - 2.0 * t + 0.5 * t * t - 0.3 * t * t * t, -2.0 + t - 0.9 * t * t, 1.0 - 1.8 * t)
        };
        let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.3 + 0.01 * (i % 3) as f64).collect();
        let y: Vec<f64> = t.iter().map(|&t| f(t).0).collect();
        let s = Spline::new(&t, &y);
        for x in [0.0, 0.77, 2.5, 5.0, 5.69] {
            let (a, b) = (s.eval(x), f(x));
            assert!(
                (a.0 - b.0).abs() < 1e-11 && (a.1 - b.1).abs() < 1e-10 && (a.2 - b.2).abs() < 1e-9,
                "{x}: {a:?} {b:?}"
            );
        }
    }

    /// A sinusoid at 40 samples per period: value, rate and acceleration to the spline's
    /// O(h⁴), O(h³), O(h²) errors ((σh)²/12 = 2.1e-3 relative for the acceleration at the
    /// knots), and the Richardson estimate of the acceleration error: it measures the knot
    /// error (2.2e-3), which bounds the RMS error along the curve (measured 0.92e-3: between
    /// knots the two parts of the error partly cancel) by a factor of 2.4.
    #[test]
    fn spline_of_a_sinusoid_and_its_error_estimate() {
        let h = 2.0 * std::f64::consts::PI / 40.0;
        let t: Vec<f64> = (0..400).map(|i| i as f64 * h).collect();
        let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let s = Spline::new(&t, &y);
        let (mut e0, mut e1, mut e2) = (0.0f64, 0.0f64, 0.0f64);
        let mut err2 = 0.0;
        let n = 3000;
        for k in 0..n {
            let x = 5.0 + k as f64 * 0.013;
            let (a, b, c) = s.eval(x);
            e0 = e0.max((a - x.sin()).abs());
            e1 = e1.max((b - x.cos()).abs());
            e2 = e2.max((c + x.sin()).abs());
            err2 += (c + x.sin()).powi(2);
        }
        assert!(e0 < 1e-5 && e1 < 1e-3 && e2 < 3e-3, "{e0} {e1} {e2}");
        let true_rel = (err2 / n as f64).sqrt() / 0.5f64.sqrt();
        let est = s.relative_accel_error().unwrap();
        let knots = (2.0 * std::f64::consts::PI / 40.0).powi(2) / 12.0;
        assert!((est / knots - 1.0).abs() < 0.15, "estimate {est} against the knot error {knots}");
        assert!(
            est > true_rel && est < 3.0 * true_rel,
            "estimate {est} against the RMS error {true_rel}"
        );
    }

    fn csv(rows: &[(f64, f64, f64)]) -> String {
        let mut s = String::from("t_s,pitch_deg,roll_deg\n");
        for r in rows {
            s += &format!("{},{},{}\n", r.0, r.1, r.2);
        }
        s
    }

    fn sine_rows(n: usize, dt: f64) -> Vec<(f64, f64, f64)> {
        (0..n).map(|i| i as f64 * dt).map(|t| (t, 3.0 * t.sin(), 2.0 * (t + 0.5).sin())).collect()
    }

    #[test]
    fn bad_files_are_refused_with_reasons() {
        let ok = sine_rows(400, 0.05);
        assert!(RecordedMotion::parse(&csv(&ok), "f.csv", 19.0).is_ok());
        let mut unsorted = ok.clone();
        unsorted.swap(10, 11);
        let e = RecordedMotion::parse(&csv(&unsorted), "f.csv", 19.0).unwrap_err();
        assert!(e.contains("increase strictly") && e.contains("sample 12"), "{e}");
        let mut gap = ok.clone();
        gap.remove(50);
        let e = RecordedMotion::parse(&csv(&gap), "f.csv", 19.0).unwrap_err();
        assert!(e.contains("gap between t_s = 2.45"), "{e}");
        let mut nan = ok.clone();
        nan[7].2 = f64::NAN;
        let e = RecordedMotion::parse(&csv(&nan), "f.csv", 19.0).unwrap_err();
        assert!(e.contains("f.csv:9: roll_deg = NaN is not a finite number"), "{e}");
        let e = RecordedMotion::parse(&csv(&ok), "f.csv", 25.0).unwrap_err();
        assert!(e.contains("must cover 0 to sim.duration_s = 25"), "{e}");
        // 1 rad/s sampled every 0.5 s (12.6 per period): accelerations off by ~2%.
        let e = RecordedMotion::parse(&csv(&sine_rows(60, 0.5)), "f.csv", 19.0).unwrap_err();
        assert!(e.contains("too coarse"), "{e}");
        let e = RecordedMotion::parse("t_s,pitch_deg\n0,1\n", "f.csv", 1.0).unwrap_err();
        assert!(e.contains("missing column \"roll_deg\""), "{e}");
        let e = RecordedMotion::parse("t_s,pitch_deg,roll_deg,yaw\n", "f.csv", 1.0).unwrap_err();
        assert!(e.contains("unknown column \"yaw\""), "{e}");
        let e = RecordedMotion::parse("t_s,pitch_deg,roll_deg\n0,1,\n", "f.csv", 1.0).unwrap_err();
        assert!(e.contains("roll_deg = \"\" is not a number"), "{e}");
    }

    /// Angles beyond the deck's gimbal-lock margin and heave beyond any sea are refused,
    /// naming the line, column and bound (a 200° pitch used to pass and diverge at 0.92 s).
    #[test]
    fn values_beyond_physical_ranges_are_refused() {
        let mut rows = sine_rows(400, 0.05);
        rows[20].1 = 200.0;
        let e = RecordedMotion::parse(&csv(&rows), "f.csv", 19.0).unwrap_err();
        assert!(
            e.contains("f.csv:22: pitch_deg = 200 is outside [−80, 80]")
                && e.contains("gimbal-lock"),
            "{e}"
        );
        let heave: String = "t_s,pitch_deg,roll_deg,heave_m\n".to_string()
            + &(0..400)
                .map(|i| format!("{},0,0,{}\n", i as f64 * 0.05, if i == 9 { 2500.0 } else { 0.0 }))
                .collect::<String>();
        let e = RecordedMotion::parse(&heave, "f.csv", 19.0).unwrap_err();
        assert!(
            e.contains("f.csv:11: heave_m = 2500 is outside [−50, 50]") && e.contains("metres"),
            "{e}"
        );
    }
}
