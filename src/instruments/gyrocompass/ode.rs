//! The gyro-compass's simplified model: its small-angle equations (docs/gyrocompass.md#small-angle-equations)
//!
//! ```text
//! α̇ = ω_U − k·θ − (P/H)·f_N/g,     k = P/H + ω_N
//! θ̇ = ω_N·α − ω_E − d·θ,           d = D/H
//! ```
//!
//! (for the electric design, its torques on the filtered apparent tilt θ_f,
//! τ·θ̇_f = θ + f_N/g − θ_f: α̇ = ω_U − ω_N·θ − (P/H)·θ_f, θ̇ = ω_N·α − ω_E − d·θ_f)
//! integrated in time on the run's own trajectory (the level frame's rates and the specific
//! force at each instant, `gyrocompass::run::level_rates`), sampled when the multibody run samples,
//! and measured as it is (`gyrocompass::run::measure`): the compass's twin of the directional gyro's
//! simplified equations (`theory::simplified`). What it leaves out, and the multibody model
//! has: the sphere's inertias and the liquid's drag (the quartic's slow pair, which the closed
//! forms keep), the apparent vertical's lean (the f_E terms), the swing's nonlinearity, and the
//! deck's rolling (the equations see the rolling centre's level frame only).

use crate::base::units::{G_M_S2, rad};
use crate::config::resolve::Resolved;
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::plant::Params;
use crate::instruments::gyrocompass::run::{Samples, level_rates, sample_times};
use crate::motion::DeckMotion;

/// Longest integration step (s), and the most of the design's period a step may be: RK4's
/// relative error per swing is ~(ω₀·dt)⁵/120, below 1e-12 at a thousandth of the period; 0.5 s
/// also resolves a turn's or a speed change's ramp (seconds).
const MAX_STEP_S: f64 = 0.5;
const MAX_STEP_PER_PERIOD: f64 = 1e-3;

/// The state's rates at (α, θ, θ_f) with the level frame's rates `w` (rad/s). The pendulous
/// design's torques take the tilt and the specific force (θ + f_N/g); the electric design's
/// (`Design::level_filter_s` = τ) take the filtered apparent tilt θ_f, which follows
/// θ + f_N/g at 1/τ (docs/gyrocompass.md#the-compensated-design); θ_f is idle otherwise.
fn rates(
    p: &Params,
    w: &crate::instruments::gyrocompass::theory::forms::LevelRates,
    x: [f64; 3],
) -> [f64; 3] {
    let [a, th, filtered] = x;
    let d = &p.design;
    let (ph, dh) = (d.pendulous_n_m / d.h_n_m_s, d.damping_n_m_rad / d.h_n_m_s);
    let apparent = th + w.north_specific_force_m_s2 / G_M_S2;
    let (torque_tilt, filter_rate) = match d.level_filter_s {
        Some(tau) => (filtered, (apparent - filtered) / tau),
        None => (apparent, 0.0),
    };
    let damping_tilt = if d.level_filter_s.is_some() { filtered } else { th };
    [
        w.up_rad_s - w.north_rad_s * th - ph * torque_tilt,
        w.north_rad_s * a - w.east_rad_s - dh * damping_tilt,
        filter_rate,
    ]
}

/// The equations integrated (RK4) from the release `compass.initial_*` over the run of `s`
/// with the compass `p` as simulated at timestep `dt_s`, sampled at the multibody run's
/// observation times; the heading error is −α.
pub fn run(s: &Resolved, c: &Compass, p: &Params, dt_s: f64) -> Samples {
    let motion = DeckMotion::new(&s.deck, &s.vehicle, s.span.duration_s);
    let times = sample_times(s, dt_s);
    let max_step = MAX_STEP_S.min(MAX_STEP_PER_PERIOD * c.period_s());
    let (a0, th0) = (rad(c.initial_azimuth_deg), rad(c.initial_tilt_deg));
    // The filter starts settled on the apparent tilt at the release.
    let mut x = [a0, th0, th0 + level_rates(s, &motion, 0.0).north_specific_force_m_s2 / G_M_S2];
    let mut smp = Samples::default();
    let push = |t: f64, x: [f64; 3], smp: &mut Samples| {
        smp.t_s.push(t);
        smp.azimuth_rad.push(x[0]);
        smp.tilt_rad.push(x[1]);
        smp.heading_error_rad.push(-x[0]);
    };
    push(0.0, x, &mut smp);
    let w_at = |t: f64| level_rates(s, &motion, t);
    let along =
        |x: [f64; 3], k: [f64; 3], h: f64| [x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2]];
    for pair in times.windows(2) {
        let (t0, t1) = (pair[0], pair[1]);
        let n = ((t1 - t0) / max_step).ceil().max(1.0) as usize;
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let (w0, wm, w1) = (w_at(t), w_at(t + 0.5 * h), w_at(t + h));
            let k1 = rates(p, &w0, x);
            let k2 = rates(p, &wm, along(x, k1, 0.5 * h));
            let k3 = rates(p, &wm, along(x, k2, 0.5 * h));
            let k4 = rates(p, &w1, along(x, k3, h));
            for (j, xj) in x.iter_mut().enumerate() {
                *xj += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        push(t1, x, &mut smp);
    }
    smp
}
