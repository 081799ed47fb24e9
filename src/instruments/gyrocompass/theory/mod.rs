//! The gyro-compass's closed forms (docs/gyrocompass.md): its settle point, swing and period
//! (forms), its free swing (swing), after a manoeuvre (ballistic, manoeuvre) and the
//! intercardinal rolling error (rolling), the twin-gyro design's own (twin). Nothing here touches MuJoCo.

pub mod ballistic;
pub mod forms;
pub mod manoeuvre;
pub mod rolling;
pub mod swing;
pub mod twin;
