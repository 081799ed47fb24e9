//! The vertical gyro's controller interface (docs/vertical-gyro.md#its-erection-law-from-outside):
//! at every step a law of the caller's reads the erection sensor and what the cut-outs watch,
//! and commands the precession of the spin axis that the rig's torquers make, in place of the
//! built-in constant-rate or proportional law (`erection::Erection::command`).
//!
//! The actuations are the commanded precession rates of the spin axis' tip rather than the
//! torquers' torques: an erection system is specified as a rate (°/min, or a time constant),
//! and the torques that give a rate depend on H and on the gimbals' angles
//! (`VgPlant::command_rate`), which the rig knows and a law need not.

use crate::base::error::RigError;
use crate::instrument::controller::{ControllerInterface, Driven, Signal, take_vector};
use crate::instrument::options::Law;
use crate::instruments::vertical_gyro::erection::Erection;
use crate::instruments::vertical_gyro::keys::NAME;
use crate::instruments::vertical_gyro::plant::VgPlant;
use crate::motion::DeckState;
use nalgebra::{Complex, Vector3};

/// Observation indices ([`INTERFACE`]'s order).
pub const T_S: usize = 0;
pub const DT_S: usize = 1;
pub const TILT_X_RAD: usize = 2;
pub const TILT_Y_RAD: usize = 3;
pub const TURN_RATE_RAD_S: usize = 4;
pub const SPECIFIC_FORCE_G: usize = 5;
/// Actuation indices.
pub const RATE_X_RAD_S: usize = 0;
pub const RATE_Y_RAD_S: usize = 1;

/// The vertical gyro's controller interface (`Instrument::controller`).
pub static INTERFACE: ControllerInterface = ControllerInterface {
    name: "vertical-gyro erection rates",
    observations: &[
        Signal {
            name: "t_s",
            unit: "s",
            description: "time of the control instant: the middle of the coming step, where the built-in law's fast-erection stage is looked up",
        },
        Signal { name: "dt_s", unit: "s", description: "the step the command is held over" },
        Signal {
            name: "tilt_x_rad",
            unit: "rad",
            description: "the erection sensor's reading through its level's lag: the spin axis' lean from the apparent vertical along the case's x axis (≈ starboard)",
        },
        Signal {
            name: "tilt_y_rad",
            unit: "rad",
            description: "the same along the case's y axis (≈ bow)",
        },
        Signal {
            name: "turn_rate_rad_s",
            unit: "rad/s",
            description: "the heading's rate, which the turn cut-out watches",
        },
        Signal {
            name: "specific_force_g",
            unit: "g",
            description: "the specific force's magnitude at the gimbal centre, which the acceleration cut-out watches",
        },
    ],
    actuations: &[
        Signal {
            name: "rate_x_rad_s",
            unit: "rad/s",
            description: "commanded precession of the spin axis' tip along the case's x axis (against the tilt erects)",
        },
        Signal {
            name: "rate_y_rad_s",
            unit: "rad/s",
            description: "the same along the case's y axis",
        },
    ],
};

/// What drives the torquers: the scenario's law, or the caller's.
pub enum Erector {
    BuiltIn,
    Outside(Box<Driven>),
}

impl Erector {
    /// The erector of a run: the caller's law when `law` is given, else the scenario's.
    pub fn new(law: Option<&Law>) -> Result<Erector, RigError> {
        Ok(match law {
            None => Erector::BuiltIn,
            Some(l) => Erector::Outside(Box::new(Driven::new(
                take_vector(l, &INTERFACE, NAME)?,
                &INTERFACE,
            ))),
        })
    }

    /// The erection for the coming step at `t_s` (its middle): the sensor read (its level's lag
    /// `e.level_time_constant_s`, the instrument's either way), the command and the torquers.
    pub fn erect(
        &mut self,
        plant: &mut VgPlant,
        (e, t_s, dt_s): (&Erection, f64, f64),
        (mid, gravity): (&DeckState, &Vector3<f64>),
        turn_rate_rad_s: f64,
    ) {
        match self {
            Erector::BuiltIn => {
                plant.erect(e, t_s, mid, gravity, turn_rate_rad_s);
            }
            Erector::Outside(d) => {
                let (tilt, gates) =
                    plant.sense(e.level_time_constant_s, mid, gravity, turn_rate_rad_s);
                let o = &mut d.observations;
                o[T_S] = t_s;
                o[DT_S] = dt_s;
                o[TILT_X_RAD] = tilt.re;
                o[TILT_Y_RAD] = tilt.im;
                o[TURN_RATE_RAD_S] = gates.turn_rate_rad_s;
                o[SPECIFIC_FORCE_G] = gates.specific_force_g;
                let a = d.actuate(t_s);
                plant.command_rate(Complex::new(a[RATE_X_RAD_S], a[RATE_Y_RAD_S]));
            }
        }
    }

    /// The outside law, when there is one.
    pub fn outside(&self) -> Option<&Driven> {
        match self {
            Erector::Outside(d) => Some(d),
            Erector::BuiltIn => None,
        }
    }
}
