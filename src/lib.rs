//! gyro-rig: a MuJoCo test rig for a directional gyroscope with horizontal correction on a
//! rolling deck. Data flows one way:
//! [`scenario`] → [`motion`] → [`plant`] ⇄ [`correction`] (via [`sensor`]) → [`observe`] →
//! [`drift`] → [`record`] / [`report`]; [`analytic`] holds the paper's closed forms and
//! [`experiment`] runs the pipeline.

pub mod analytic;
pub mod bench;
pub mod blueprint;
pub mod compare;
pub mod correction;
pub mod drift;
pub mod error;
pub mod experiment;
pub mod interrupt;
pub mod motion;
pub mod observe;
pub mod plant;
pub mod plot;
pub mod record;
pub mod report;
pub mod scenario;
pub mod scene;
pub mod sensor;
pub mod simplified;
pub mod sweep;
pub mod units;

pub use error::RigError;
