//! Commands built on whole experiments of any instrument: parameter sweeps, the run history's
//! listing and differences, the work queue.

pub mod pool;
pub mod runs;
pub mod sweep;
