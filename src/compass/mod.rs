//! The marine gyro-compass, the rig's second instrument (docs/gyrocompass.md): a pendulous,
//! damped gyro-sphere on the same deck over the rotating Earth, which seeks the meridian.
//!
//! plant (its MJCF on the shared exact deck drive) · run (its pipeline) · record (its
//! recording and plots) · manoeuvre (what a speed or course change does to it, measured and in
//! closed form) · torquer (the damping torquer, and the electric design's level sensor and
//! torquers) · ode (its small-angle equations integrated on the run's trajectory: the
//! simplified model) · twin (the twin-gyro design's linkage and rotors in the plant). Its
//! closed forms are in `theory::compass` (the twin's own in `theory::compass_twin`), the fit
//! of its swing in `estimate::swing`, its summary fields in `output::compass_summary`.

pub mod manoeuvre;
pub mod ode;
pub mod plant;
pub mod record;
pub mod rolling;
pub mod run;
pub mod torquer;
pub mod twin;
