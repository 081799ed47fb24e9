//! Where a motion from outside comes from ([`MotionFeed`]): asked by the rig for the ship's
//! state at each communication point, whatever the front end (an FMU's input variables, a
//! lock-step client, a Python callable). Instrument-free: it feeds the deck.

use super::deck::DeckMotion;
use super::received::MotionSample;
use crate::base::error::RigError;
use crate::config::resolve::InputsAt;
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
/// (an FMU, at each `fmi2DoStep`: [`point`]).
#[derive(Clone)]
pub struct MotionInputs {
    pub feed: MotionFeedFactory,
    pub each_control_instant: bool,
}

/// The feed of a run whose deck may move from outside, checked against the motion it drives: a
/// motion from outside (`motion.received`) needs one, a prescribed motion takes none (a feed is
/// never dropped). The feed is made and asked for the first sample (t = 0, from which the plant
/// starts); with `motion.inputs_at = "start"` the deck lags the received motion by one control
/// period (`control_period_s`). `None` for a prescribed motion. Every instrument's pipeline
/// takes its feed here.
pub fn take(
    motion: &mut DeckMotion,
    inputs: Option<&MotionInputs>,
    control_period_s: f64,
) -> Result<Option<Box<dyn MotionFeed>>, RigError> {
    let Some(received) = motion.received.as_mut() else {
        if inputs.is_some() {
            return Err(RigError::input(
                "a motion from outside was given, but the scenario prescribes the deck's motion \
                 (set motion.source = \"inputs\" to take it)",
            ));
        }
        return Ok(None);
    };
    let Some(inputs) = inputs else {
        return Err(RigError::input(
            "motion.source = \"inputs\" takes the deck's motion from outside the rig: an FMU's \
             input variables (rig fmu), a lock-step client (rig serve) or a Python callable \
             (gyro_rig.run(scenario, motion=…)); this command has none",
        ));
    };
    if received.at == InputsAt::Start {
        received.delay_s = Some(control_period_s);
    }
    let mut feed = (inputs.feed)();
    let first = feed
        .sample(0.0)
        .map_err(|e| RigError::input(format!("the first motion sample (t = 0 s): {e}")))?;
    motion.receive(first).map_err(|e| RigError::input(format!("the first motion sample: {e}")))?;
    Ok(Some(feed))
}

/// A communication point of the motion from outside at `t_now_s`, the next at `t_next_s`: the
/// feed's sample for the time the inputs describe (the step's end, or with
/// `motion.inputs_at = "start"` its start) joins the received motion that drives the deck over
/// [t_now, t_next]. Nothing for a prescribed motion. A step longer than the delay of
/// `motion.inputs_at = "start"` is refused: it would need the ship's motion past its last
/// sample.
pub fn point(
    feed: &mut dyn MotionFeed,
    motion: &mut DeckMotion,
    t_now_s: f64,
    t_next_s: f64,
) -> Result<(), String> {
    let Some(r) = motion.received.as_ref() else {
        return Ok(());
    };
    let at_s = match (r.at, r.delay_s) {
        (InputsAt::Start, Some(d)) => {
            if t_next_s - t_now_s > d + 1e-9 * d.max(t_next_s) {
                return Err(format!(
                    "with motion.inputs_at = \"start\" the deck follows the received motion one control period (d = {d} s) late; a communication step from {t_now_s} s to {t_next_s} s is longer, and would need the ship's motion past its last sample"
                ));
            }
            t_now_s
        }
        _ => t_next_s,
    };
    let sample = feed.sample(at_s)?;
    motion.receive(sample)
}
