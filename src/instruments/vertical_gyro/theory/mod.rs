//! The vertical gyro's closed forms and its simplified model (the small-angle equations),
//! derived in docs/vertical-gyro.md. Nothing here steps MuJoCo; the
//! closed forms are held against the simplified model in `theory_tests` (beside this folder:
//! a test builds its trajectories from scenarios, which no stage takes).

pub mod acceleration;
pub mod lin2;
pub mod quasi;
pub mod rolling;
pub mod simplified;
pub mod straight;
pub mod turn;
