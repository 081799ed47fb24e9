//! One deck coordinate (pitch, roll, heave or heading) against time: harmonics and a recorded
//! column, with their first and second derivatives.

use crate::config::motion_file::{RecordedMotion, Spline};
use std::sync::Arc;

/// A sinusoid `a·sin(σt + φ0)` with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    pub freq_rad_s: f64,
    pub phase_rad: f64,
}

impl Harmonic {
    /// (value, first derivative, second derivative) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let arg = self.freq_rad_s * t + self.phase_rad;
        let (s, c) = arg.sin_cos();
        let a = self.amplitude;
        let w = self.freq_rad_s;
        (a * s, a * w * c, -a * w * w * s)
    }
}

/// One deck coordinate (pitch, roll, heave or heading) against time: a sum of harmonics plus,
/// for a recorded motion, a spline through the recorded samples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signal {
    pub harmonics: Vec<Harmonic>,
    pub recorded: Option<Recorded>,
}

/// A column of a recorded motion, scaled to rig units (rad, m).
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    pub data: Arc<RecordedMotion>,
    pub column: Column,
    pub scale: f64,
}

/// Which column of a recorded motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    Pitch,
    Roll,
    Heave,
    Heading,
}

impl Recorded {
    /// The column's spline, when the file has the column.
    fn spline(&self) -> Option<&Spline> {
        match self.column {
            Column::Pitch => Some(&self.data.pitch_deg),
            Column::Roll => Some(&self.data.roll_deg),
            Column::Heave => self.data.heave_m.as_ref(),
            Column::Heading => self.data.heading_deg.as_ref(),
        }
    }
}

impl Signal {
    /// (value, first derivative, second derivative) at `t`: the sum over the harmonics and
    /// the recorded spline's value and derivatives. A harmonic of zero amplitude adds +0.0 or
    /// −0.0 to a sum that starts at +0.0, which leaves it as it is: it is skipped, and with it
    /// its sine and cosine (a still deck's coordinates cost nothing).
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        for h in self.harmonics.iter().filter(|h| h.amplitude != 0.0) {
            let (x, v, a) = h.eval(t);
            out = (out.0 + x, out.1 + v, out.2 + a);
        }
        if let Some(r) = &self.recorded
            && let Some(sp) = r.spline()
        {
            let (x, v, a) = sp.eval(t);
            out = (out.0 + r.scale * x, out.1 + r.scale * v, out.2 + r.scale * a);
        }
        out
    }

    /// Whether it moves at all.
    pub fn is_still(&self) -> bool {
        self.harmonics.iter().all(|h| h.amplitude == 0.0 || h.freq_rad_s == 0.0)
            && self.recorded.as_ref().is_none_or(|r| r.spline().is_none())
    }

    pub(super) fn recorded_column(
        data: &Option<Arc<RecordedMotion>>,
        column: Column,
        scale: f64,
    ) -> Option<Recorded> {
        data.as_ref().map(|d| Recorded { data: d.clone(), column, scale })
    }
}
