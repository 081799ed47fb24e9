//! A compass run's manoeuvre (a speed or course change from `vehicle.profile`): where it is,
//! what the multibody compass did after it, and the closed forms of
//! `theory::ballistic` on the same trajectory (docs/gyrocompass.md#after-a-manoeuvre).

use crate::base::units::deg;
use crate::config::scenario::Vehicle;
use crate::estimate::swing::fit_swing;
use crate::instruments::gyrocompass::summary::ManoeuvreMeasured;
use crate::instruments::gyrocompass::theory::ballistic::{
    ManoeuvreForms, manoeuvre_forms, settle_point,
};
use crate::instruments::gyrocompass::theory::forms::{Design, LevelRates};
use crate::instruments::gyrocompass::theory::swing::FreeSwing;
use crate::motion::DeckMotion;

/// The manoeuvre's span and the times inside it where the trajectory's acceleration or turn
/// rate breaks (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    pub start_s: f64,
    pub end_s: f64,
    /// Ascending, from `start_s` to `end_s`.
    pub nodes: Vec<f64>,
}

/// The manoeuvre: from the first profile segment that accelerates or turns to the start of
/// the segment after the last one that does, plus the turn-rate ramp when that segment stops
/// a turn; `None` when the vehicle never accelerates or turns. `Err` (a sentence) when it
/// does not end within the run.
pub fn span(v: &Vehicle, duration_s: f64) -> Option<Result<Span, String>> {
    let active = |i: usize| v.profile[i].accel_m_s2 != 0.0 || v.profile[i].turn_rate_deg_s != 0.0;
    let first = (0..v.profile.len()).find(|&i| active(i))?;
    let last = (0..v.profile.len()).rev().find(|&i| active(i))?;
    let Some(next) = v.profile.get(last + 1) else {
        return Some(Err(
            "the manoeuvre lasts to the run's end (the last vehicle.profile segment accelerates or turns)".into(),
        ));
    };
    let ramp = if v.profile[last].turn_rate_deg_s != 0.0 { v.turn_ramp_s } else { 0.0 };
    let (start_s, end_s) = (v.profile[first].t_s, next.t_s + ramp);
    if end_s >= duration_s {
        return Some(Err(format!("the manoeuvre ends at {end_s} s, not before the run's end")));
    }
    let mut nodes: Vec<f64> = v.profile.iter().map(|g| g.t_s).collect();
    nodes.extend(v.turn_profile().breakpoints());
    nodes.extend([start_s, end_s]);
    nodes.retain(|&t| t >= start_s && t <= end_s);
    nodes.sort_by(f64::total_cmp);
    nodes.dedup();
    Some(Ok(Span { start_s, end_s, nodes }))
}

/// The manoeuvre's closed forms (`theory::ballistic`) for the compass `design` on the
/// trajectory `motion`, the level frame's rates along it `rates`; `None` without a manoeuvre,
/// or when it has no settled state before it or does not end within the run ([`summarise`]'s
/// warnings say which).
pub fn forms(
    (vehicle, duration_s): (&Vehicle, f64),
    design: &Design,
    motion: &DeckMotion,
    rates: &dyn Fn(f64) -> LevelRates,
) -> Option<ManoeuvreForms> {
    let span = span(vehicle, duration_s)?.ok().filter(|s| s.start_s > 0.0)?;
    let along = |t: f64| (rates(t), motion.heading_at(t).1);
    let before = rates(span.start_s - 1e-6 * span.start_s.max(1.0));
    let after = rates(span.end_s);
    let dv = motion.north_speed_m_s(span.end_s) - motion.north_speed_m_s(span.start_s);
    Some(manoeuvre_forms(design, (&before, &after), &along, &span.nodes, dv))
}

/// The manoeuvre's measured part of a compass run's summary, and why its closed forms are
/// missing when they are.
#[derive(Debug, Clone, Default)]
pub struct After {
    pub measured: Option<ManoeuvreMeasured>,
    pub warnings: Vec<String>,
}

/// Measured fields of the run's manoeuvre, from the samples (times `t_s`, heading error
/// `heading_rad`), the compass `design` and the level frame's rates along the trajectory
/// (`rates`).
pub fn summarise(
    (vehicle, duration_s): (&Vehicle, f64),
    design: &Design,
    rates: &dyn Fn(f64) -> LevelRates,
    (t_s, heading_rad): (&[f64], &[f64]),
) -> After {
    let span = match span(vehicle, duration_s) {
        None => return After::default(),
        Some(Err(why)) => {
            return After {
                warnings: vec![format!("no manoeuvre fields: {why}")],
                ..After::default()
            };
        }
        Some(Ok(s)) => s,
    };
    let warnings = if span.start_s > 0.0 {
        Vec::new()
    } else {
        vec!["no closed forms for the manoeuvre: it starts at t = 0, with no settled state before it".into()]
    };
    After { measured: Some(measure(&span, design, rates, (t_s, heading_rad))), warnings }
}

/// What the multibody compass did: the heading error's change over the manoeuvre and its
/// offset from the settle point along the track from the end on.
fn measure(
    span: &Span,
    design: &Design,
    rates: &dyn Fn(f64) -> LevelRates,
    (t_s, heading_rad): (&[f64], &[f64]),
) -> ManoeuvreMeasured {
    let before = t_s.iter().rposition(|&t| t <= span.start_s);
    let end = t_s.iter().position(|&t| t >= span.end_s);
    let mut m = ManoeuvreMeasured {
        start_s: span.start_s,
        end_s: span.end_s,
        deflection_deg: before.zip(end).map(|(b, e)| deg(heading_rad[e] - heading_rad[b])),
        residual_deg: None,
        max_departure_deg: None,
        swing_amplitude_deg: None,
        first_extreme_deg: None,
        first_extreme_after_s: None,
        period_s: None,
        damping_ratio: None,
        settle_heading_error_deg: None,
    };
    let Some(e) = end else { return m };
    // The heading error less the settle point where the ship is (indication minus true
    // heading = −α, so the settle point's heading error is −α_s).
    let settle_at = |t: f64| -settle_point(design, &rates(t)).0;
    let times = &t_s[e..];
    let offset: Vec<f64> =
        times.iter().zip(&heading_rad[e..]).map(|(&t, &h)| h - settle_at(t)).collect();
    m.residual_deg = Some(deg(offset[0]));
    m.max_departure_deg =
        offset.iter().copied().max_by(|a, b| a.abs().total_cmp(&b.abs())).map(deg);
    if let Some(f) = fit_swing(times, &offset) {
        let swing = FreeSwing {
            decay_per_s: f.decay_per_s,
            freq_rad_s: f.freq_rad_s,
            cos_rad: f.cos_sin[0],
            sin_rad: f.cos_sin[1],
        };
        let (t1, x1) = swing.first_extreme();
        m.swing_amplitude_deg = Some(deg(swing.amplitude_rad()));
        m.first_extreme_deg = Some(deg(x1 + f.settle));
        m.first_extreme_after_s = Some(times[0] - span.end_s + t1);
        m.period_s = Some(f.period_s());
        m.damping_ratio = Some(f.damping_ratio());
        m.settle_heading_error_deg = Some(deg(settle_at(times[0]) + f.settle));
    }
    m
}
