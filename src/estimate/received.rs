//! A motion received from outside (`motion.source = "inputs"`, docs/scenario.md#motion-from-outside)
//! over a run's estimation window: its harmonic content fitted ([`fit`], by
//! [`crate::estimate::harmonics`]) on a steady heading with the vehicle at rest — the case the
//! closed forms hold in — or why it is not that case; the run's inputs with that motion
//! prescribed ([`FittedMotion::as_prescribed`]), from which an instrument computes its closed
//! forms; and the summary's `motion_inputs` block ([`report`]). Instrument-free: every
//! instrument driven from outside takes its closed forms' motion and its report from here.

use crate::base::units::deg;
use crate::config::harmonic::MotionHarmonic;
use crate::config::resolve::{InputsAt, MotionForm, Resolved};
use crate::motion::received::{INTERPOLATION, Received, ReceivedMotion};

/// Largest change of the received heading about its mean over the window (rad), and largest
/// speed of the received vehicle (m/s), for the motion to count as the closed forms' case (a
/// steady heading, a vehicle at rest): 1e-6, far below any turn or way a ship makes.
pub const STEADY: f64 = 1e-6;

/// The harmonic content fitted to a received motion, and its heading.
#[derive(Debug, Clone)]
pub struct FittedMotion {
    pub components: Vec<MotionHarmonic>,
    pub heading_deg: f64,
}

/// The received motion at the observation times `t_s` within the estimation window
/// `[settle_s, end_s]`, fitted: its components on a steady heading with the vehicle at rest, or
/// why it is not that case.
pub fn fit(
    r: &ReceivedMotion,
    t_s: &[f64],
    settle_s: f64,
    end_s: f64,
) -> Result<FittedMotion, String> {
    let t: Vec<f64> = t_s.iter().copied().filter(|&x| x >= settle_s && x <= end_s).collect();
    let at: Vec<Received> = t.iter().filter_map(|&x| r.at(x)).collect();
    if at.len() != t.len() || t.is_empty() {
        return Err("no motion received over the estimation window".into());
    }
    let heading: Vec<f64> = at.iter().map(|m| m.heading.0).collect();
    let mean_heading = heading.iter().sum::<f64>() / heading.len() as f64;
    let turn = heading.iter().map(|h| (h - mean_heading).abs()).fold(0.0, f64::max);
    if turn > STEADY {
        return Err(format!(
            "the received heading changes by up to {:.3e}° about its mean over the window: the closed forms hold on a steady heading",
            deg(turn)
        ));
    }
    let speed = at.iter().map(|m| m.north.1.hypot(m.east.1)).fold(0.0, f64::max);
    if speed > STEADY {
        return Err(format!(
            "the received vehicle moves (up to {speed:.3e} m/s over the window): closed forms from a received track are not made yet"
        ));
    }
    let col = |f: &dyn Fn(&Received) -> f64| at.iter().map(f).collect::<Vec<f64>>();
    let (p, rl, hv) = (col(&|m| m.pitch.0), col(&|m| m.roll.0), col(&|m| m.heave.0));
    crate::estimate::harmonics::fit(&t, [&p, &rl, &hv])
        .map(|components| FittedMotion { components, heading_deg: deg(mean_heading) })
}

impl FittedMotion {
    /// The fitted frequencies (rad/s).
    pub fn frequencies_rad_s(&self) -> Vec<f64> {
        self.components.iter().map(|c| c.frequency_rad_s).collect()
    }

    /// The run's inputs with the fitted motion prescribed: one harmonic as the single keys
    /// give it (pitch phase 0, the others relative to it: a shift of time, which no steady
    /// closed form sees), several as harmonics.
    pub fn as_prescribed(&self, r: &Resolved) -> Resolved {
        let mut out = r.clone();
        out.deck.inputs = None;
        out.deck.recorded = None;
        out.deck.heading_deg = self.heading_deg;
        out.deck.harmonics = self.components.clone();
        out.deck.form = MotionForm::Harmonics;
        if let [one] = self.components.as_slice() {
            let shift = if one.pitch_amplitude_deg > 0.0 {
                one.pitch_phase_deg
            } else {
                one.roll_phase_deg
            };
            out.deck.form = MotionForm::Single;
            out.deck.harmonics = vec![MotionHarmonic {
                pitch_phase_deg: one.pitch_phase_deg - shift,
                roll_phase_deg: one.roll_phase_deg - shift,
                heave_phase_deg: one.heave_phase_deg - shift,
                ..*one
            }];
        }
        out
    }
}

/// The summary's `motion_inputs` of a run driven from outside: its feed (`feed`, the feed's
/// name), the time the inputs describe, the delay, the interpolation, the samples received, and
/// what the closed forms were fitted to over `window_s` (or why they are null).
pub fn report(
    r: &ReceivedMotion,
    feed: Option<String>,
    fitted: &Result<FittedMotion, String>,
    window_s: [f64; 2],
) -> serde_json::Value {
    let closed_forms = match fitted {
        Ok(f) => serde_json::json!({
            "fitted_over_s": window_s,
            "heading_deg": f.heading_deg,
            "components": f.components,
        }),
        Err(why) => serde_json::json!({ "null_because": why }),
    };
    serde_json::json!({
        "feed": feed,
        "inputs_at": match r.at { InputsAt::End => "end", InputsAt::Start => "start" },
        "delay_s": r.delay_s,
        "interpolation": INTERPOLATION,
        "samples": r.samples().len(),
        "closed_forms_from": closed_forms,
    })
}
