//! The multibody instrument: the MuJoCo plant, the horizon sensor, the correction law and the
//! observation of the state.

pub mod correction;
pub mod messages;
pub mod observe;
pub mod plant;
pub mod sensor;
pub mod stages;
