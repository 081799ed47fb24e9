//! The marine gyro-compass, the rig's second instrument (docs/gyrocompass.md): a pendulous,
//! damped gyro-sphere on the same deck over the rotating Earth, which seeks the meridian.
//!
//! theory (closed forms, no MuJoCo) · fit (the damped swing) · summary (its summary fields) ·
//! plant (its MJCF on the shared exact deck drive) · run (its pipeline).

pub mod fit;
pub mod plant;
pub mod run;
pub mod summary;
pub mod theory;
