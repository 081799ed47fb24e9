//! The intercardinal rolling error of a run (docs/gyrocompass.md#the-intercardinal-rolling-error):
//! `theory::rolling`'s model built from the run's resolved deck and the compass as
//! simulated, and the closed forms with it (the settle point and the swing about it), for the
//! summary and for the recording's closed-form line.

use crate::config::resolve::Resolved;
use crate::instruments::gyrocompass::plant::Params;
use crate::instruments::gyrocompass::theory::forms::{Design, Forms, LevelRates};
use crate::instruments::gyrocompass::theory::rolling::{Rolling, Sphere, components};
use crate::motion::DeckMotion;

/// The intercardinal rolling model at `t` from the run's resolved deck harmonics and the
/// sphere as simulated (theory::rolling), with the level frame's `rates` then; `None`
/// for a recorded motion.
pub fn rolling_at(
    s: &Resolved,
    p: &Params,
    motion: &DeckMotion,
    (t, rates): (f64, &LevelRates),
) -> Option<Rolling> {
    Some(Rolling {
        sphere: Sphere {
            h_n_m_s: p.design.h_n_m_s,
            pendulous_n_m: p.sphere_pendulous_n_m,
            roll_inertia_kg_m2: p.roll_inertia_kg_m2,
            azimuth_inertia_kg_m2: p.design.azimuth_inertia_kg_m2,
            viscous_n_m_s_rad: p.design.viscous_n_m_s_rad,
            // The twin's scissor at rest under the level frame's rate about the North axis.
            linkage: p.linkage.map(|l| (l, l.static_scissor_rad(rates.north_rad_s))),
        },
        components: components(&s.deck)?,
        offset_m: s.deck.offset_m,
        heading_rad: motion.heading_at(t).0,
    })
}

/// The rolling error (rad, indication minus true heading) and the forms of the swing about
/// the rolling settle point (its restoring rate with the rolling torque's slope); on a still
/// deck (no components) the forms as they are and an error of 0; `None` for the error when
/// there is no settle point or the motion is recorded.
pub fn with_rolling(
    rolling: Option<Rolling>,
    d: &Design,
    (forms, rates): (Forms, &LevelRates),
) -> (Option<f64>, Forms) {
    let Some(r) = rolling else { return (None, forms) };
    if r.components.is_empty() {
        return (Some(0.0), forms);
    }
    let wn = rates.north_rad_s;
    match r.settle_azimuth_rad(forms.settle_azimuth_rad, wn) {
        None => (None, forms),
        Some(a) => (
            Some(forms.settle_azimuth_rad - a),
            forms.with_restoring(d, rates, r.restoring_rad_s(a, wn), a),
        ),
    }
}
