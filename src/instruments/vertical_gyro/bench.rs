//! The vertical gyro's bench (`rig bench --instrument vertical-gyro`): the shared bench of its
//! rig loop against the bare MuJoCo step of its own model (`crate::instrument::bench::loops`),
//! and its timestep frontier — the erection time and the steady tilt of its reference case
//! (`vertical-erection-5deg`, 120 s) against RK4 at 1 ms.

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::bench::{FrontierSpec, LoopBench, Timing, bare_loop_of};
use crate::instruments::vertical_gyro::VerticalGyro;
use crate::instruments::vertical_gyro::forms::Inputs;
use crate::instruments::vertical_gyro::keys::Vertical;
use crate::instruments::vertical_gyro::pipeline::plant;
use crate::instruments::vertical_gyro::plant::VgPlant;
use crate::motion::DeckMotion;
use crate::physics::deck_drive::DECK_PD_BANDWIDTH_RAD_S;

/// The vertical gyro's plant built from the scenario and reset as its run resets it.
fn reset_plant(s: &Scenario) -> Result<VgPlant, RigError> {
    let (r, v) = (s.resolve(), Vertical::of(s)?);
    let e = v.erection();
    let motion = DeckMotion::of(&r);
    let mut p = plant(&r, &e)?;
    let params = p.params;
    let lean = Inputs { r: &r, v: &v, e, params: &params, motion: &motion }.initial_lean_level();
    p.reset(&motion, lean);
    Ok(p)
}

/// (a) `mj_step` only, `n_steps(s)` times, on the vertical gyro's plant after reset.
pub fn bare_loop(s: &Scenario) -> Result<Timing, RigError> {
    let plant = reset_plant(s)?;
    let dt = plant.timestep_s;
    bare_loop_of(s, plant, dt, |p| p.data.step(), VgPlant::healthy)
}

/// ω·dt of the model's fastest mode (its nutation, the spin servo, the deck drive's PD).
fn fastest_omega_dt(s: &Scenario) -> Result<f64, RigError> {
    let p = reset_plant(s)?;
    let q = &p.params;
    let w = [q.nutation_rad_s, q.spin_servo_rad_s, DECK_PD_BANDWIDTH_RAD_S];
    Ok(w.iter().fold(0.0f64, |m, w| m.max(*w)) * p.timestep_s)
}

/// The vertical gyro's frontier: 1/260 s is its nutation's ω·dt = 0.48; 4.5 ms is past the
/// bound.
pub const FRONTIER: FrontierSpec = FrontierSpec {
    fields: &["erection_time_s", "steady_tilt_deg"],
    timesteps_s: &[0.002, 0.003, 1.0 / 260.0, 0.0045],
    reference_dt_s: 0.001,
    duration_s: None,
    tolerance_rel: 1e-3,
};

/// The vertical gyro's bench, as its `Instrument::bench` gives it.
pub static BENCH: LoopBench = LoopBench {
    instrument: &VerticalGyro,
    bare: bare_loop,
    fastest_omega_dt,
    frontier: Some(FRONTIER),
};
