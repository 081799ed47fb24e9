//! Commands built on whole experiments: three-model comparison, parameter sweeps, the benchmark.

pub mod bench;
pub mod compare;
pub mod pool;
pub mod runs;
pub mod sweep;
