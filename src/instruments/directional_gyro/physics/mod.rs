//! The multibody gyro: the MuJoCo plant, the horizon sensor, the correction law, its digital
//! controller, the spin drive and the observation of the state.

pub mod configure;
pub mod contract;
pub mod controller;
pub mod correction;
pub mod engine;
pub mod ids;
pub mod observe;
pub mod plant;
pub mod sensor;
pub mod spin_drive;
