//! The multibody instrument: the MuJoCo plant, the horizon sensor, the correction law, its
//! digital controller and the observation of the state.

pub mod controller;
pub mod correction;
pub mod deck_drive;
pub mod messages;
pub mod observe;
pub mod plant;
pub mod sensor;
pub mod spin_drive;
pub mod stages;
