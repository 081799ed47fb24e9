//! Physical ranges of the keys whose type and sign checks pass values the rig cannot simulate
//! (a vehicle at 1e9 m/s, an instrument 1e6 m above the rolling centre: both diverged within
//! 0.01 s after MuJoCo's "Nan, Inf or huge value" warnings). Each bound is a physical limit of
//! what the rig models, written beside it; docs/scenario.md lists them.

use crate::base::units::{EARTH_RADIUS_M, G_M_S2};
use crate::config::motion_file::{MAX_DECK_ANGLE_DEG, MAX_HEAVE_M};
use crate::config::scenario::{Gyro, Scenario, num};

/// Largest |`motion.offset_m`| (m): the instrument's height above the rolling centre. The
/// tallest ships carry their mastheads about 70 m above the waterline; 100 m is above any
/// vehicle's instrument.
pub const MAX_OFFSET_M: f64 = 100.0;

/// Largest |`sim.max_tilt_deg`| (deg): a tilt of H of 90° or more is H past the vertical,
/// where the tilt and azimuth the rig measures lose their meaning.
pub const MAX_TILT_BOUND_DEG: f64 = 90.0;

/// Largest vehicle acceleration along the track (m/s²), about 10 g: more than a piloted
/// vehicle sustains (fighter aircraft are limited to about 9 g).
pub const MAX_ACCEL_M_S2: f64 = 100.0;

/// Largest viscous damping of a gimbal bearing (N·m·s/rad), `gyro.outer_damping_n_m_s_rad`
/// and `gyro.inner_damping_n_m_s_rad`: 50× the aviation DG's 2e-4 and 10× the marine DG's
/// 1e-3. Beyond it the bearing is a brake: its time constant I/c (31 ms on the built-in
/// instrument's inner axis, 3.12e-4 kg·m²) nears the rolling's and the timestep's scale, and
/// the drag c·θ̇ on the paper's rolling (5e-4 N·m) is 100× the positional correction's torque
/// ε·H·s at the rolling's tilt.
pub const MAX_DAMPING_N_M_S_RAD: f64 = 0.01;

/// Largest Coulomb friction torque of a gimbal bearing (N·m), `gyro.outer_friction_n_m` and
/// `gyro.inner_friction_n_m`: 1000× the 1e-5 N·m of an instrument ball bearing (which already
/// gives the aviation DG a 0.11° dead band of positional correction). At 0.01 N·m the built-in
/// H (0.05 N·m·s) precesses at M_f/H = 0.2 rad/s against it: a seized bearing, not a gyro.
pub const MAX_FRICTION_N_M: f64 = 0.01;

/// Largest |`gyro.nutation_kick_rad_s`| (rad/s): 0.4% of the built-in rotor's 2500 rad/s, so
/// the gyroscopic approximation behind the nutation frequency still holds; it opens a nutation
/// cone of kick/ω_n = 0.08 rad (4.6°) on the built-in instrument, half the default
/// `sim.max_tilt_deg`.
pub const MAX_NUTATION_KICK_RAD_S: f64 = 10.0;

/// Largest `gyro.pendulum_length_m` (m): 40× the built-in 2.5 mm arm and longer than an
/// instrument case is wide (a few cm): the pendulum hangs inside the housing.
pub const MAX_PENDULUM_LENGTH_M: f64 = 0.1;

/// Largest `gyro.pendulum_damping_ratio`: liquid-damped pendulums are built at ζ ≈ 0.5–0.7,
/// and beyond critical damping the lag only grows (at ζ = 2 it is 4× the critical one's). An
/// overdamped pendulum's fast pole is ω_p·(ζ + √(ζ² − 1)), 3.7·ω_p at ζ = 2; the timestep
/// bound is taken at ω_p, so with ω_p·dt ≤ 0.5 that pole keeps x ≤ 1.9, inside RK4's
/// stability limit 2.78 for a real pole.
pub const MAX_PENDULUM_DAMPING_RATIO: f64 = 2.0;

/// Largest |`vehicle.profile[].turn_rate_deg_s`| (deg/s): a quarter turn per second, above any
/// vehicle's sustained turn (a ship turns at a few deg/s, a car at up to about 30, an aircraft's
/// sustained turn at about 25 deg/s).
pub const MAX_TURN_RATE_DEG_S: f64 = 90.0;

/// The first cosmic velocity √(g·R) (m/s), about 7.9 km/s: at that speed over the curved
/// Earth V²/R = g and the apparent gravity of the level frame vanishes; the rig's vehicle stays
/// on the surface, so its speed must stay below it.
pub fn max_speed_m_s() -> f64 {
    (G_M_S2 * EARTH_RADIUS_M).sqrt()
}

/// Checks the keys against their physical ranges; the message names the key, the value, the
/// range and why.
pub fn check(s: &Scenario) -> Result<(), String> {
    let m = &s.motion;
    if m.offset_m.abs() > MAX_OFFSET_M {
        return Err(format!(
            "motion.offset_m = {} must be within [−{MAX_OFFSET_M}, {MAX_OFFSET_M}] m (the instrument's height above the \
             rolling centre; no vehicle's is higher)",
            num(m.offset_m)
        ));
    }
    if s.sim.max_tilt_deg >= MAX_TILT_BOUND_DEG {
        return Err(format!(
            "sim.max_tilt_deg = {} must be within (0, {MAX_TILT_BOUND_DEG}) (at 90° H is vertical and its tilt has no meaning)",
            num(s.sim.max_tilt_deg)
        ));
    }
    let heave = std::iter::once(("motion.heave_amplitude_m".to_string(), m.heave_amplitude_m))
        .chain(m.harmonics.iter().enumerate().map(|(i, h)| {
            (format!("motion.harmonics[{i}].heave_amplitude_m"), h.heave_amplitude_m)
        }));
    for (key, v) in heave {
        if v > MAX_HEAVE_M {
            return Err(format!(
                "{key} = {} must be within [0, {MAX_HEAVE_M}] m (twice the largest wave recorded at sea; is it in metres?)",
                num(v)
            ));
        }
    }
    let v_max = max_speed_m_s();
    let v = &s.vehicle;
    if v.speed_m_s.abs() >= v_max {
        return Err(format!(
            "vehicle.speed_m_s = {} must be below {v_max:.0} m/s in magnitude (√(g·R): faster, the vehicle would leave the \
             Earth's surface)",
            num(v.speed_m_s)
        ));
    }
    for (i, seg) in v.profile.iter().enumerate() {
        if seg.accel_m_s2.abs() > MAX_ACCEL_M_S2 {
            return Err(format!(
                "vehicle.profile[{i}].accel_m_s2 = {} must be within [−{MAX_ACCEL_M_S2}, {MAX_ACCEL_M_S2}] m/s² (about 10 g)",
                num(seg.accel_m_s2)
            ));
        }
    }
    // The speed is linear between the profile's breakpoints: its extremes are at them and at
    // the end of the run.
    let speed = v.speed_profile();
    let times = v
        .profile
        .iter()
        .map(|g| g.t_s)
        .chain([0.0, s.sim.duration_s])
        .filter(|&t| t >= 0.0 && t <= s.sim.duration_s);
    for t in times {
        let (_, vt, _) = speed.eval(t);
        if vt.abs() >= v_max {
            return Err(format!(
                "vehicle.profile reaches {} m/s at t = {} s, beyond {v_max:.0} m/s (√(g·R): faster, the vehicle would leave \
                 the Earth's surface)",
                num(vt),
                num(t)
            ));
        }
    }
    let angle = |key: &str, v: f64| -> Result<(), String> {
        if v.abs() >= MAX_DECK_ANGLE_DEG {
            return Err(format!(
                "{key} = {} must be within (−{MAX_DECK_ANGLE_DEG}, {MAX_DECK_ANGLE_DEG}) (the deck's gimbal-lock margin)",
                num(v)
            ));
        }
        Ok(())
    };
    angle("motion.pitch_amplitude_deg", m.pitch_amplitude_deg)?;
    angle("motion.roll_amplitude_deg", m.roll_amplitude_deg)?;
    for (i, seg) in v.profile.iter().enumerate() {
        if seg.turn_rate_deg_s.abs() > MAX_TURN_RATE_DEG_S {
            return Err(format!(
                "vehicle.profile[{i}].turn_rate_deg_s = {} must be within [−{MAX_TURN_RATE_DEG_S}, {MAX_TURN_RATE_DEG_S}] \
                 deg/s (a quarter turn per second, above any vehicle's sustained turn)",
                num(seg.turn_rate_deg_s)
            ));
        }
    }
    check_gyro(&s.gyro)
}

/// The `[gyro]` keys against their physical ranges (the constants above say why).
fn check_gyro(g: &Gyro) -> Result<(), String> {
    let within = |key: &str, v: f64, lo: f64, hi: f64, why: &str| -> Result<(), String> {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(format!("{key} = {} must be within [{}, {}] ({why})", num(v), num(lo), num(hi)))
        }
    };
    let bearing = "a bearing with more is a brake, not a gimbal bearing";
    if let Some(c) = g.outer_damping_n_m_s_rad {
        within("gyro.outer_damping_n_m_s_rad", c, 0.0, MAX_DAMPING_N_M_S_RAD, bearing)?;
    }
    if let Some(c) = g.inner_damping_n_m_s_rad {
        within("gyro.inner_damping_n_m_s_rad", c, 0.0, MAX_DAMPING_N_M_S_RAD, bearing)?;
    }
    let seized = "1000× an instrument bearing's: the gimbal would be seized";
    within("gyro.outer_friction_n_m", g.outer_friction_n_m, 0.0, MAX_FRICTION_N_M, seized)?;
    within("gyro.inner_friction_n_m", g.inner_friction_n_m, 0.0, MAX_FRICTION_N_M, seized)?;
    within(
        "gyro.nutation_kick_rad_s",
        g.nutation_kick_rad_s,
        -MAX_NUTATION_KICK_RAD_S,
        MAX_NUTATION_KICK_RAD_S,
        "a small fraction of the rotor's speed",
    )?;
    if let Some(l) = g.pendulum_length_m
        && !(l > 0.0 && l <= MAX_PENDULUM_LENGTH_M)
    {
        return Err(format!(
            "gyro.pendulum_length_m = {} must be within (0, {MAX_PENDULUM_LENGTH_M}] m (the pendulum hangs inside the \
             instrument's case)",
            num(l)
        ));
    }
    if let Some(z) = g.pendulum_damping_ratio {
        within(
            "gyro.pendulum_damping_ratio",
            z,
            0.0,
            MAX_PENDULUM_DAMPING_RATIO,
            "beyond critical damping the lag only grows",
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(sets: &[&str]) -> Result<(), String> {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_toml("", "t", &sets).map_err(|e| e.to_string())?;
        check(&s)
    }

    /// The bounds refuse what diverged (1e9 m/s, 1e6 m) and pass what the shipped scenarios use.
    #[test]
    fn physical_ranges() {
        assert!(with(&[]).is_ok());
        let e = with(&["vehicle.speed_m_s=1e9"]).unwrap_err();
        assert!(e.contains("vehicle.speed_m_s = 1e9") && e.contains("7906"), "{e}");
        assert!(with(&["vehicle.speed_m_s=7000"]).is_ok());
        let e = with(&["motion.offset_m=1e6"]).unwrap_err();
        assert!(e.contains("motion.offset_m = 1e6") && e.contains("[−100, 100]"), "{e}");
        assert!(with(&["motion.offset_m=-30"]).is_ok());
        let e = with(&["sim.max_tilt_deg=90"]).unwrap_err();
        assert!(e.contains("sim.max_tilt_deg"), "{e}");
        let e = with(&["motion.heave_amplitude_m=2500"]).unwrap_err();
        assert!(e.contains("motion.heave_amplitude_m = 2500"), "{e}");
        let e = with(&["vehicle.profile=[{t_s = 0, accel_m_s2 = 200}]"]).unwrap_err();
        assert!(e.contains("vehicle.profile[0].accel_m_s2 = 200"), "{e}");
        let e = with(&[
            "vehicle.profile=[{t_s = 0, accel_m_s2 = 90}]",
            "sim.duration_s=100",
            "sim.settle_s=1",
        ])
        .unwrap_err();
        assert!(e.contains("vehicle.profile reaches 9000 m/s at t = 100 s"), "{e}");
        for (set, want) in [
            (
                "gyro.inner_damping_n_m_s_rad=0.02",
                "gyro.inner_damping_n_m_s_rad = 0.02 must be within [0, 0.01]",
            ),
            ("gyro.outer_friction_n_m=1", "gyro.outer_friction_n_m = 1 must be within [0, 0.01]"),
            (
                "gyro.nutation_kick_rad_s=-11",
                "gyro.nutation_kick_rad_s = -11 must be within [-10, 10]",
            ),
            ("gyro.pendulum_length_m=0.2", "gyro.pendulum_length_m = 0.2 must be within (0, 0.1]"),
            (
                "gyro.pendulum_damping_ratio=3",
                "gyro.pendulum_damping_ratio = 3 must be within [0, 2]",
            ),
            (
                "vehicle.profile=[{t_s = 0, turn_rate_deg_s = 100}]",
                "turn_rate_deg_s = 100 must be within",
            ),
        ] {
            let e = with(&[set]).unwrap_err();
            assert!(e.contains(want), "{set}: {e}");
        }
        assert!(
            with(&["gyro.inner_damping_n_m_s_rad=0.01", "gyro.pendulum_damping_ratio=2"]).is_ok()
        );
    }
}
