//! The electric gyro-compass's controller interface (docs/gyrocompass.md#its-law-from-outside):
//! at every step a law of the caller's reads the level sensor and writes the two torquers'
//! torques, in place of the built-in filter and gains (`torquer::Electric`).
//!
//! Only the electric design has one: the pendulous and twin-gyro spheres make their pendulous
//! torque by their own weight, and a law from outside for them is refused with that reason
//! ([`NOT_ELECTRIC`], `torquer::of`).

use crate::instrument::controller::{ControllerInterface, Signal};

/// Observation indices ([`INTERFACE`]'s order).
pub const T_S: usize = 0;
pub const DT_S: usize = 1;
pub const APPARENT_TILT_RAD: usize = 2;
pub const TILT_RAD: usize = 3;
pub const PENDULOUS_N_M: usize = 4;
pub const DAMPING_N_M_RAD: usize = 5;
pub const FILTER_S: usize = 6;
/// Actuation indices.
pub const ACROSS_TORQUE_N_M: usize = 0;
pub const VERTICAL_TORQUE_N_M: usize = 1;

/// The electric compass's controller interface (`Instrument::controller`): its level sensor
/// and its design's numbers in, its two torquers' torques out, once per step.
pub static INTERFACE: ControllerInterface = ControllerInterface {
    name: "electric gyro-compass torquers",
    observations: &[
        Signal {
            name: "t_s",
            unit: "s",
            description: "time of the control instant (the step's start)",
        },
        Signal { name: "dt_s", unit: "s", description: "the step the torques are held over" },
        Signal {
            name: "apparent_tilt_rad",
            unit: "rad",
            description: "the level sensor's reading: the spin axis' tilt asin(h·f/|f|) against the specific force f at the pivot, at mid-step",
        },
        Signal {
            name: "tilt_rad",
            unit: "rad",
            description: "the spin axis' tilt above the true level plane (an ideal level pick-off)",
        },
        Signal {
            name: "pendulous_n_m",
            unit: "N·m",
            description: "the design's pendulous gain P (constant through the run)",
        },
        Signal {
            name: "damping_n_m_rad",
            unit: "N·m/rad",
            description: "the design's damping gain D (constant through the run)",
        },
        Signal {
            name: "filter_s",
            unit: "s",
            description: "compass.level_filter_s, the built-in law's filter time constant (constant through the run)",
        },
    ],
    actuations: &[
        Signal {
            name: "across_torque_n_m",
            unit: "N·m",
            description: "torque about the horizontal axis across the spin axis, h × Up normalised (the built-in law: −P·θ_f)",
        },
        Signal {
            name: "vertical_torque_n_m",
            unit: "N·m",
            description: "torque about the level frame's vertical (the built-in law: −D·θ_f)",
        },
    ],
};

/// Why a compass of another design takes no law from outside.
pub const NOT_ELECTRIC: &str = "only compass.design = \"electric\" has torquers for a law to \
     drive: the pendulous and twin-gyro spheres make their pendulous torque by their own weight \
     (set compass.design = \"electric\")";
