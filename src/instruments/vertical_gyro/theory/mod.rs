//! The vertical gyro's closed forms and its simplified model (the small-angle equations),
//! derived in docs/vertical-gyro.md. Nothing here steps MuJoCo.

pub mod simplified;
pub mod straight;
