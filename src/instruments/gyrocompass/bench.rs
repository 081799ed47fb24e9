//! The gyro-compass's bench (`rig bench --instrument gyrocompass`): the shared bench of its rig
//! loop against the bare MuJoCo step of its own model (`crate::instrument::bench::loops`), and
//! its timestep frontier — the heading error and the settle tilt of a 600-s run from the release
//! against RK4 at 1 ms, so that its 5 ms is a measured choice.

use crate::base::error::RigError;
use crate::base::units::rad;
use crate::config::scenario::Scenario;
use crate::instrument::bench::{FrontierSpec, LoopBench, Timing, bare_loop_of};
use crate::instruments::gyrocompass::Gyrocompass;
use crate::instruments::gyrocompass::config::Compass;
use crate::instruments::gyrocompass::plant::CompassPlant;
use crate::motion::DeckMotion;
use crate::physics::deck_drive::DECK_PD_BANDWIDTH_RAD_S;

/// The compass's plant built from the scenario and reset as its run resets it.
fn reset_plant(s: &Scenario) -> Result<CompassPlant, RigError> {
    let (r, c) = (s.resolve(), Compass::of(s)?);
    let motion = DeckMotion::new(&r.deck, &r.vehicle, r.span.duration_s);
    let mut plant = CompassPlant::new(&r.plant, &c)?;
    plant.reset(&motion, (rad(c.initial_azimuth_deg), rad(c.initial_tilt_deg)));
    if let Some(e) = c.initial_scissor_deg {
        plant.set_scissor(rad(e));
    }
    Ok(plant)
}

/// (a) `mj_step` only, `n_steps(s)` times, on the compass's plant after reset.
pub fn bare_loop(s: &Scenario) -> Result<Timing, RigError> {
    let plant = reset_plant(s)?;
    let dt = plant.timestep_s;
    bare_loop_of(s, plant, dt, |p| p.data.step(), CompassPlant::healthy)
}

/// ω·dt of the compass model's fastest mode (its nutation, the sphere's pendulum, the spin
/// servo, the deck drive's PD).
fn fastest_omega_dt(s: &Scenario) -> Result<f64, RigError> {
    let p = CompassPlant::new(&s.resolve().plant, &Compass::of(s)?)?;
    let q = &p.params;
    let w = [q.nutation_rad_s, q.roll_pendulum_rad_s, q.spin_servo_rad_s, DECK_PD_BANDWIDTH_RAD_S];
    Ok(w.iter().fold(0.0f64, |m, w| m.max(*w)) * p.timestep_s)
}

/// The compass's frontier: 5 ms is the deck drive's ω·dt = 0.5; 6 ms is past it.
pub const FRONTIER: FrontierSpec = FrontierSpec {
    fields: &["heading_error_deg", "settle_tilt_deg"],
    timesteps_s: &[0.002, 0.0025, 0.004, 0.005, 0.006],
    reference_dt_s: 0.001,
    duration_s: Some(600.0),
    tolerance_rel: 1e-3,
};

/// The gyro-compass's bench, as its `Instrument::bench` gives it.
pub static BENCH: LoopBench = LoopBench {
    instrument: &Gyrocompass,
    bare: bare_loop,
    fastest_omega_dt,
    frontier: Some(FRONTIER),
};
