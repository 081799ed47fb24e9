//! Where a motion from outside comes from ([`MotionFeed`]): asked by the rig for the ship's
//! state at each communication point, whatever the front end (an FMU's input variables, a
//! lock-step client, a Python callable). Instrument-free: it feeds the deck.

use super::received::MotionSample;
use std::sync::Arc;

/// A source of motion samples.
pub trait MotionFeed: Send {
    /// The ship's state at `t_s`, the time the inputs describe (`motion.inputs_at`); an error
    /// (why there is none) stops the run with what ran kept.
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String>;
    /// Who feeds it, for the summary: "FMI 2.0 master (…)".
    fn name(&self) -> String;
}

/// Makes a fresh feed per run (a feed may keep state), as a correction law's factory does.
pub type MotionFeedFactory = Arc<dyn Fn() -> Box<dyn MotionFeed> + Send + Sync>;

/// How a run takes a motion from outside: the feed, and whether the rig asks it at each of
/// its control instants (a lock-step client, a callable) or only when its caller says so
/// (an FMU, at each `fmi2DoStep`: `experiment::motion_point`).
#[derive(Clone)]
pub struct MotionInputs {
    pub feed: MotionFeedFactory,
    pub each_control_instant: bool,
}
