//! Where the linear loop's closed forms hold (docs/cli.md#which-closed-forms-hold-where-the-composition-matrix).
//! The closed forms are those of a linear, continuous loop; three settings of the digital layer
//! take the rig's loop out of it, each beyond a bound computed from the run's own inputs:
//!
//! - a torque limit (`correction.max_torque_n_m`) below the torque the linear loop asks for:
//!   the loop saturates;
//! - a sensor resolution (`sensor.resolution_deg`) coarse against the reading's swing: the
//!   quantiser is then no longer dithered into a linear gain by the rolling;
//! - a sample period (`correction.sample_hz`) long against the fastest rate in the loop: the
//!   hold is no longer the delay T/2 of the model.
//!
//! Past a bound the forms of the loop (drift, tilt amplitude and mean, velocity estimate, the
//! Schuler amplitude, the turn's) are null; the kinematic ones (gimbal error) stay.

use crate::base::units::{EARTH_RADIUS_M, EARTH_RATE_RAD_S, rad};
use crate::config::resolve::Resolved;
use crate::instruments::directional_gyro::theory::analytic::{
    self, Instrument, LoopModel, Rolling,
};
use crate::instruments::directional_gyro::theory::turn::SteadyTurn;

/// Largest ω·T (ω the fastest of the rolling's frequencies, ε, √κ and the turn's rate, T the
/// sample period) for which the hold is the model's delay T/2: the hold's magnitude,
/// sinc(ωT/2), is then within 4% of 1 (measured on the paper's positional case: drift 3.2%,
/// tilt amplitude 3.7% off at ωT = 1; 3.2% and 14% at ωT = 2; 47% at ωT = 4).
pub const MAX_SAMPLED_OMEGA_T: f64 = 1.0;

/// Fewest reading amplitudes per resolution step for the rolling to dither the quantiser into a
/// linear gain (measured on the paper's positional case, reading amplitude 0.58°: drift and tilt
/// amplitude within 3.4% of the closed form for a step up to 0.5°, where the mean tilt is off
/// by 1.2 × itself).
pub const MIN_READING_PER_RESOLUTION: f64 = 2.0;

/// The quantiser's shift of the mean tilt, as a fraction of the resolution step (measured 0.9–2%
/// of the step on the paper's positional case for steps of 0.02°–0.5°): the mean tilt's closed
/// form holds while this is within [`TOLERANCE`] of it.
pub const RESOLUTION_MEAN_SHIFT: f64 = 0.02;

/// What "holds" means here: within 5% of the multibody value.
pub const TOLERANCE: f64 = 0.05;

/// Margin on the linear loop's peak torque before the limit counts as never reached (the peak is
/// a sum of amplitudes, an upper bound; the margin covers the transient's overshoot).
pub const TORQUE_MARGIN: f64 = 1.5;

/// What the heading mean of the rolling's drift in a turn leaves of the drift's swing over the
/// heading, as a fraction of half its range, for a turn at r over rolling whose slowest
/// significant component is at σ: `max(1%, 10·(r/σ)²)` — the heading mean is the quasi-static
/// limit r ≪ σ. Measured: 0.24% and 0.7% (r/σ = 0.017: the shipped turn on a deck rolling 10°,
/// roll only and with pitch in phase), 1.1% (r/σ = 0.07, the paper's rolling in a 4 deg/s turn),
/// 10% (r/σ = 0.14, two harmonics at 1 and 0.5 rad/s in that turn).
pub fn turn_rolling_residual(turn_rate_rad_s: f64, slowest_rad_s: f64) -> f64 {
    (10.0 * (turn_rate_rad_s / slowest_rad_s).powi(2)).max(0.01)
}

/// Drifts below this are compared with it instead (rad/s, 0.05 deg/h): the scale of a drift.
pub const DRIFT_FLOOR_RAD_S: f64 = 0.05 / 3600.0 * std::f64::consts::PI / 180.0;

/// Whether the rolling `parts`, whose drift swings with the heading by ±`swing_rad_s` through
/// a turn at `turn_rate_rad_s`, average out to within [`TOLERANCE`] of the turn's drift
/// `drift_rad_s` (rad/s).
pub fn turn_rolling_averages_out(
    parts: &[Rolling],
    turn_rate_rad_s: f64,
    swing_rad_s: f64,
    drift_rad_s: f64,
) -> bool {
    let slowest = significant(parts).iter().map(|r| r.freq_rad_s).fold(f64::INFINITY, f64::min);
    let residual = turn_rolling_residual(turn_rate_rad_s.abs(), slowest);
    residual * swing_rad_s <= TOLERANCE * drift_rad_s.abs().max(DRIFT_FLOOR_RAD_S)
}

/// Why the linear loop's closed forms do not hold for this run, `None` when they do. `m` is
/// the loop as the summary models it, `parts` the motion's components, `tilt_rate_rad_s` the
/// constant tilt rate the loop holds off (rectification and imperfections), `turn` the
/// vehicle's steady turn if it turns.
pub fn nonlinear_loop(
    s: &Resolved,
    ins: &Instrument,
    m: &LoopModel,
    parts: &[Rolling],
    tilt_rate_rad_s: f64,
    turn: Option<&SteadyTurn>,
) -> Option<String> {
    let rolling: Vec<&Rolling> = significant(parts);
    if let Some(hz) = s.correction.sample_hz {
        let fastest = rolling
            .iter()
            .map(|r| r.freq_rad_s)
            .chain([m.eps_per_s, m.kappa_per_s2.sqrt()])
            .chain(turn.map(|t| t.rate_rad_s.abs()))
            .fold(0.0, f64::max);
        let wt = fastest / hz;
        if wt > MAX_SAMPLED_OMEGA_T {
            return Some(format!(
                "correction.sample_hz = {hz}: ω·T = {wt:.2} for the loop's fastest rate ω = {fastest:.3} rad/s exceeds {MAX_SAMPLED_OMEGA_T}, where the hold stops being the delay T/2"
            ));
        }
    }
    if let Some(limit) = s.correction.max_torque_n_m {
        let peak = peak_torque_n_m(s, ins, m, parts, tilt_rate_rad_s, turn);
        if limit < TORQUE_MARGIN * peak {
            return Some(format!(
                "correction.max_torque_n_m = {limit:e} N·m is within {TORQUE_MARGIN}× the linear loop's peak torque ≈ {peak:.3e} N·m: the loop saturates"
            ));
        }
    }
    let q = rad(s.sensor.resolution_deg);
    if q > 0.0 && m.eps_per_s + m.kappa_per_s2 > 0.0 {
        let reading = reading_amplitude_rad(m, parts);
        if reading < MIN_READING_PER_RESOLUTION * q {
            return Some(format!(
                "sensor.resolution_deg = {}: the reading swings by {:.3e}° only, less than {MIN_READING_PER_RESOLUTION} steps, so the quantiser is not dithered into a linear gain",
                s.sensor.resolution_deg,
                reading.to_degrees()
            ));
        }
    }
    None
}

/// Why the mean tilt's closed form `tilt_mean_rad` does not hold under the sensor's
/// resolution, `None` when it does: the quantiser shifts the mean by up to
/// [`RESOLUTION_MEAN_SHIFT`] of a step.
pub fn resolution_spoils_tilt_mean(s: &Resolved, tilt_mean_rad: f64) -> Option<String> {
    let q = rad(s.sensor.resolution_deg);
    (RESOLUTION_MEAN_SHIFT * q > TOLERANCE * tilt_mean_rad.abs()).then(|| {
        format!(
            "sensor.resolution_deg = {}: the quantiser shifts the mean tilt by up to {RESOLUTION_MEAN_SHIFT} of a step, more than {TOLERANCE} of the closed form's {:.3e}°",
            s.sensor.resolution_deg,
            tilt_mean_rad.to_degrees()
        )
    })
}

/// The components that move the deck (a recorded motion's spectrum has bins of every
/// frequency up to its Nyquist rate: those below 1% of the largest amplitude do not count).
fn significant(parts: &[Rolling]) -> Vec<&Rolling> {
    let amp = |r: &Rolling| r.pitch_amp_rad.max(r.roll_amp_rad);
    let top = parts.iter().map(amp).fold(0.0, f64::max);
    parts.iter().filter(|r| r.freq_rad_s > 0.0 && amp(r) > 0.01 * top).collect()
}

/// Root-sum-square of the reading's amplitudes over the components (rad).
fn reading_amplitude_rad(m: &LoopModel, parts: &[Rolling]) -> f64 {
    parts.iter().map(|r| analytic::reading_amplitude_rad(m, r).powi(2)).sum::<f64>().sqrt()
}

/// An upper bound of the torque the linear loop asks for (N·m): H times the sum of the
/// correction rate's amplitudes over the components and the turn, and of the constant rates it
/// holds off — the tilt rate, the level frame's turn at the largest speed (V/R) and the Earth's
/// rate — and of the start's ε·(|β₀| + |bias|).
fn peak_torque_n_m(
    s: &Resolved,
    ins: &Instrument,
    m: &LoopModel,
    parts: &[Rolling],
    tilt_rate_rad_s: f64,
    turn: Option<&SteadyTurn>,
) -> f64 {
    let rolling: f64 =
        parts.iter().map(|r| analytic::correction_rate_amplitude_rad_s(m, r)).sum::<f64>();
    let turning = turn
        .and_then(|t| crate::instruments::directional_gyro::theory::turn::steady_turn(m, t))
        .map_or(0.0, |r| r.correction_rate_amplitude_rad_s);
    let v = &s.vehicle;
    let profile = v.speed_profile();
    let fastest = v
        .profile
        .iter()
        .map(|g| g.t_s)
        .chain([0.0, s.span.duration_s])
        .map(|t| profile.eval(t).1.abs())
        .fold(0.0, f64::max);
    let earth = if v.earth_rotation { EARTH_RATE_RAD_S } else { 0.0 };
    let start =
        m.eps_per_s * (rad(s.plant.gyro.initial_tilt_deg).abs() + rad(s.sensor.bias_deg).abs());
    ins.h_n_m_s
        * (rolling + turning + tilt_rate_rad_s.abs() + fastest / EARTH_RADIUS_M + earth + start)
}
