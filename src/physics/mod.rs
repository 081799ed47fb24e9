//! The multibody rig every instrument shares: the exact deck drive, MuJoCo's messages and the
//! numerics every plant sets (integrator, timestep, the stages that add nothing), and the
//! position stage taken ahead of a step for an observation (`positions_ahead`).

pub mod deck_drive;
pub mod messages;
pub mod model;
pub mod positions_ahead;
pub mod specific_force;
pub mod stages;
