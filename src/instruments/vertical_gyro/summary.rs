//! The vertical gyro's summary (docs/vertical-gyro.md#summary): what a run measured from its
//! observed series, each number beside its closed form (`analytic`, `turn.analytic`,
//! `acceleration.analytic`, `rolling.analytic`), or `null` there with the reason.

use crate::base::units::deg;
use crate::config::resolve::Resolved;
use crate::instrument::summary::{Head, InstrumentSummary, standard_json};
use crate::instruments::vertical_gyro::erection::{Erection, Law};
use crate::instruments::vertical_gyro::forms::{
    AccelerationForms, Analytic, Forms, RollingForms, TurnForms, bearing_drag,
};
use crate::instruments::vertical_gyro::keys::Vertical;
use crate::instruments::vertical_gyro::plant::Params;
use crate::instruments::vertical_gyro::samples::Samples;
use crate::output::table::num;
use serde::Serialize;

/// The turn's errors, indicated minus true, after 90°, 180°, 270° and 360°.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnMeasured {
    /// When the heading had turned by each angle (s), from the closed form's trajectory.
    pub t_s: [Option<f64>; 4],
    pub pitch_error_deg: [Option<f64>; 4],
    pub roll_error_deg: [Option<f64>; 4],
    pub analytic: TurnForms,
}

/// The acceleration's error at its end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccelerationMeasured {
    pub pitch_error_deg: Option<f64>,
    pub roll_error_deg: Option<f64>,
    pub analytic: AccelerationForms,
}

/// The rolling deck's rectified tilt: the mean error over the estimation window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollingMeasured {
    pub tilt_deg: Option<f64>,
    pub pitch_error_deg: Option<f64>,
    pub roll_error_deg: Option<f64>,
    pub analytic: RollingForms,
}

/// What a run (or the simplified model) measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measured {
    /// The first time the spin axis' tilt from the true vertical fell to `erected_within_deg`
    /// (s; linear between samples); 0 when it starts within, `null` when it never does.
    pub erection_time_s: Option<f64>,
    pub erected_within_deg: f64,
    /// The mean pitch and roll errors over the estimation window [sim.settle_s, end] (deg)
    /// and the tilt they make, hypot(pitch, roll).
    pub steady_tilt_deg: Option<f64>,
    pub steady_pitch_error_deg: Option<f64>,
    pub steady_roll_error_deg: Option<f64>,
    pub turn: Option<TurnMeasured>,
    pub acceleration: Option<AccelerationMeasured>,
    pub rolling: Option<RollingMeasured>,
}

/// The gyro as simulated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Model {
    pub h_n_m_s: f64,
    pub nutation_rad_s: f64,
    pub bearing_drag: f64,
    pub erection: &'static str,
    /// ε (deg/min) or τ (s), as the law has it.
    pub erection_rate_deg_per_min: Option<f64>,
    pub erection_time_constant_s: Option<f64>,
}

pub fn model_summary(p: &Params, e: &Erection) -> Model {
    let relay = e.law == Law::ConstantRate;
    Model {
        h_n_m_s: p.h_n_m_s,
        nutation_rad_s: p.nutation_rad_s,
        bearing_drag: bearing_drag(p),
        erection: if relay { "constant-rate" } else { "proportional" },
        erection_rate_deg_per_min: relay.then(|| deg(e.rate_rad_s) * 60.0),
        erection_time_constant_s: (!relay).then_some(e.time_constant_s),
    }
}

/// A run's summary.
#[derive(Debug, Clone)]
pub struct VerticalSummary {
    pub head: Head,
    pub measured: Measured,
    pub analytic: Forms,
    pub model: Model,
}

/// The value of `y` at `t` (linear between samples); `None` outside the series.
fn at(t_s: &[f64], y: &[f64], t: f64) -> Option<f64> {
    let (first, last) = (*t_s.first()?, *t_s.last()?);
    if !(first..=last + 1e-9).contains(&t) {
        return None;
    }
    let k = t_s.partition_point(|&x| x < t).clamp(1, t_s.len().max(2) - 1);
    if t_s.len() == 1 {
        return Some(y[0]);
    }
    let (a, b) = (t_s[k - 1], t_s[k]);
    let w = if b > a { ((t - a) / (b - a)).clamp(0.0, 1.0) } else { 1.0 };
    Some(y[k - 1] + w * (y[k] - y[k - 1]))
}

/// The first time `y` falls to `within` (linear between samples).
fn first_within(t_s: &[f64], y: &[f64], within: f64) -> Option<f64> {
    if *y.first()? <= within {
        return Some(0.0);
    }
    (1..t_s.len()).find(|&k| y[k] <= within).map(|k| {
        let (a, b) = (y[k - 1], y[k]);
        t_s[k - 1] + (t_s[k] - t_s[k - 1]) * (a - within) / (a - b)
    })
}

/// The measured fields from the observed series (multibody or simplified), with the estimation
/// window's first and last sample times.
pub fn measure(
    smp: &Samples,
    r: &Resolved,
    v: &Vertical,
    forms: &Forms,
) -> (Measured, Option<[f64; 2]>) {
    let (pe, re, tilt) = (smp.pitch_error_rad(), smp.roll_error_rad(), smp.tilt_rad());
    let t = &smp.t_s;
    let window: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= r.span.settle_s).collect();
    let mean = |y: &[f64]| {
        (!window.is_empty())
            .then(|| deg(window.iter().map(|&i| y[i]).sum::<f64>() / window.len() as f64))
    };
    let (sp, sr) = (mean(&pe), mean(&re));
    let steady = sp.zip(sr).map(|(p, q)| p.hypot(q));
    let err_at = |time: Option<f64>| {
        let time = time?;
        Some((deg(at(t, &pe, time)?), deg(at(t, &re, time)?)))
    };
    let turn = forms.turn.as_ref().map(|f| {
        let e = f.t_s.map(err_at);
        TurnMeasured {
            t_s: f.t_s,
            pitch_error_deg: e.map(|x| x.map(|x| x.0)),
            roll_error_deg: e.map(|x| x.map(|x| x.1)),
            analytic: f.clone(),
        }
    });
    let acceleration = forms.acceleration.as_ref().map(|f| {
        let e = err_at(Some(f.t_s));
        AccelerationMeasured {
            pitch_error_deg: e.map(|x| x.0),
            roll_error_deg: e.map(|x| x.1),
            analytic: f.clone(),
        }
    });
    let rolling = forms.rolling.as_ref().map(|f| RollingMeasured {
        tilt_deg: steady,
        pitch_error_deg: sp,
        roll_error_deg: sr,
        analytic: f.clone(),
    });
    let m = Measured {
        erection_time_s: first_within(t, &tilt, crate::base::units::rad(v.erected_within_deg)),
        erected_within_deg: v.erected_within_deg,
        steady_tilt_deg: steady,
        steady_pitch_error_deg: sp,
        steady_roll_error_deg: sr,
        turn,
        acceleration,
        rolling,
    };
    let window_s = window.first().zip(window.last()).map(|(&a, &b)| [t[a], t[b]]);
    (m, window_s)
}

/// The summary body: the measured fields, `analytic`, the model.
#[derive(Serialize)]
struct Body<'a> {
    #[serde(flatten)]
    measured: &'a Measured,
    analytic: &'a Analytic,
    vertical_model: &'a Model,
}

impl InstrumentSummary for VerticalSummary {
    fn head(&self) -> &Head {
        &self.head
    }

    fn head_mut(&mut self) -> &mut Head {
        &mut self.head
    }

    fn json(&self, pretty: bool) -> String {
        let body = Body {
            measured: &self.measured,
            analytic: &self.analytic.analytic,
            vertical_model: &self.model,
        };
        standard_json(&self.head, &body, pretty)
    }

    fn table(&self) -> String {
        let h = &self.head;
        let m = &self.measured;
        let a = &self.analytic.analytic;
        let mut s = format!("{} (instrument {})\n", h.scenario, h.instrument);
        s += &h.timing_line();
        s += &format!("{:<34} {:>12} {:>12}\n", "", "multibody", "closed form");
        let row = |name: &str, mb: Option<f64>, cf: Option<f64>| {
            format!("{name:<34} {:>12} {:>12}\n", num(mb), num(cf))
        };
        s += &row(
            &format!("erection to {}° (s)", m.erected_within_deg),
            m.erection_time_s,
            a.erection_time_s,
        );
        s += &row("steady tilt (deg)", m.steady_tilt_deg, a.steady_tilt_deg);
        if let Some(tu) = &m.turn {
            for k in 0..4 {
                let angle = crate::instruments::vertical_gyro::theory::turn::TURN_ANGLES_DEG[k];
                s += &row(
                    &format!("turn {angle}°: pitch error (deg)"),
                    tu.pitch_error_deg[k],
                    tu.analytic.pitch_error_deg[k],
                );
                s += &row(
                    &format!("turn {angle}°: roll error (deg)"),
                    tu.roll_error_deg[k],
                    tu.analytic.roll_error_deg[k],
                );
            }
            for why in &tu.analytic.reasons {
                s += &format!("  — {why}\n");
            }
        }
        if let Some(ac) = &m.acceleration {
            s += &row(
                "acceleration: pitch error (deg)",
                ac.pitch_error_deg,
                ac.analytic.pitch_error_deg,
            );
            if let Some(why) = &ac.analytic.reason {
                s += &format!("  — {why}\n");
            }
        }
        if let Some(ro) = &m.rolling {
            s += &row("rolling deck: tilt (deg)", ro.tilt_deg, ro.analytic.tilt_deg);
            if let Some(why) = &ro.analytic.reason {
                s += &format!("  — {why}\n");
            }
        }
        for why in [&a.erection_time_reason, &a.steady_tilt_reason].into_iter().flatten() {
            s += &format!("  — {why}\n");
        }
        s += &h.footer();
        s
    }

    fn clone_summary(&self) -> Box<dyn InstrumentSummary> {
        Box::new(self.clone())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
