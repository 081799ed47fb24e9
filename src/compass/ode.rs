//! The gyro-compass's simplified model: its small-angle equations (docs/gyrocompass.md#small-angle-equations)
//!
//! ```text
//! α̇ = ω_U − k·θ − (P/H)·f_N/g,     k = P/H + ω_N
//! θ̇ = ω_N·α − ω_E − d·θ,           d = D/H
//! ```
//!
//! integrated in time on the run's own trajectory (the level frame's rates and the specific
//! force at each instant, `compass::run::level_rates`), sampled when the multibody run samples,
//! and measured as it is (`compass::run::measure`): the compass's twin of the directional gyro's
//! simplified equations (`theory::simplified`). What it leaves out, and the multibody model
//! has: the sphere's inertias and the liquid's drag (the quartic's slow pair, which the closed
//! forms keep), the apparent vertical's lean (the f_E terms), the swing's nonlinearity, and the
//! deck's rolling (the equations see the rolling centre's level frame only).

use crate::base::units::{G_M_S2, rad};
use crate::compass::plant::Params;
use crate::compass::run::{Samples, level_rates, sample_times};
use crate::config::instrument::Compass;
use crate::config::resolve::Resolved;
use crate::motion::DeckMotion;

/// Longest integration step (s), and the most of the design's period a step may be: RK4's
/// relative error per swing is ~(ω₀·dt)⁵/120, below 1e-12 at a thousandth of the period; 0.5 s
/// also resolves a turn's or a speed change's ramp (seconds).
const MAX_STEP_S: f64 = 0.5;
const MAX_STEP_PER_PERIOD: f64 = 1e-3;

/// (α̇, θ̇) at azimuth α, tilt θ with the level frame's rates `w` (rad/s).
fn rates(p: &Params, w: &crate::theory::compass::LevelRates, (a, th): (f64, f64)) -> (f64, f64) {
    let d = &p.design;
    let ph = d.pendulous_n_m / d.h_n_m_s;
    let k = ph + w.north_rad_s;
    let fn_g = w.north_specific_force_m_s2 / G_M_S2;
    (
        w.up_rad_s - k * th - ph * fn_g,
        w.north_rad_s * a - w.east_rad_s - d.damping_n_m_rad / d.h_n_m_s * th,
    )
}

/// The equations integrated (RK4) from the release `compass.initial_*` over the run of `s`
/// with the compass `p` as simulated at timestep `dt_s`, sampled at the multibody run's
/// observation times; the heading error is −α.
pub fn run(s: &Resolved, c: &Compass, p: &Params, dt_s: f64) -> Samples {
    let motion = DeckMotion::new(&s.deck, &s.vehicle, s.span.duration_s);
    let times = sample_times(s, dt_s);
    let max_step = MAX_STEP_S.min(MAX_STEP_PER_PERIOD * c.period_s());
    let mut x = (rad(c.initial_azimuth_deg), rad(c.initial_tilt_deg));
    let mut smp = Samples::default();
    let push = |t: f64, (a, th): (f64, f64), smp: &mut Samples| {
        smp.t_s.push(t);
        smp.azimuth_rad.push(a);
        smp.tilt_rad.push(th);
        smp.heading_error_rad.push(-a);
    };
    push(0.0, x, &mut smp);
    let w_at = |t: f64| level_rates(s, &motion, t);
    for pair in times.windows(2) {
        let (t0, t1) = (pair[0], pair[1]);
        let n = ((t1 - t0) / max_step).ceil().max(1.0) as usize;
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let (w0, wm, w1) = (w_at(t), w_at(t + 0.5 * h), w_at(t + h));
            let k1 = rates(p, &w0, x);
            let k2 = rates(p, &wm, (x.0 + 0.5 * h * k1.0, x.1 + 0.5 * h * k1.1));
            let k3 = rates(p, &wm, (x.0 + 0.5 * h * k2.0, x.1 + 0.5 * h * k2.1));
            let k4 = rates(p, &w1, (x.0 + h * k3.0, x.1 + h * k3.1));
            x.0 += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            x.1 += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        push(t1, x, &mut smp);
    }
    smp
}
