//! The multibody rig every instrument shares: the exact deck drive, MuJoCo's messages and the
//! numerics every plant sets (integrator, timestep, the stages that add nothing).

pub mod deck_drive;
pub mod messages;
pub mod model;
pub mod stages;
