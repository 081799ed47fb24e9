//! The vertical gyro's closed forms and its simplified model (the small-angle equations),
//! derived in docs/vertical-gyro.md. Nothing here steps MuJoCo.

pub mod acceleration;
pub mod lin2;
pub mod quasi;
pub mod rolling;
pub mod simplified;
pub mod straight;
pub mod turn;

#[cfg(test)]
mod tests;
