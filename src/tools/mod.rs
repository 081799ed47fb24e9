//! Commands built on whole experiments: three-model comparison (the gyro's, compare; the
//! gyro-compass's, compass_compare), parameter sweeps, the benchmark.

pub mod bench;
pub mod compare;
pub mod compass_compare;
pub mod pool;
pub mod runs;
pub mod sweep;
