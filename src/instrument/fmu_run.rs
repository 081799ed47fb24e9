//! The run behind an FMU (the `fmu/` crate, the library `rig fmu` packs; docs/fmu.md): what
//! the FMI 2.0 functions need of one instance's run, whichever instrument it is. An instrument
//! with a dialect of its own gives its own ([`crate::instrument::dialect::Dialect::fmu_run`]);
//! every other instrument's is the vector run over its controller interface
//! (`crate::outside::fmu_vector_run`). The FMU library keeps the instance's phase, its logging,
//! the parameters, the motion inputs as the master set them and the master's clock against the
//! rig's steps, and asks the run for the rest.

use crate::config::scenario::Scenario;
use crate::motion::received::N_INPUTS;
use std::any::Any;

/// The master's motion inputs (`motion_*`, `crate::transport::fmi::motion_ports`) as it set
/// them, in `crate::motion::received` order.
pub type MotionValues = [f64; N_INPUTS];

/// Where a run's informational messages go: the master's logger, as an OK status in the
/// `logAll` category (printed only when the master turned logging on).
pub type Log<'a> = &'a dyn Fn(&str);

/// One FMU instance's run, from `fmi2Instantiate` (not yet set up) through its set-up at
/// `fmi2ExitInitializationMode`, its communication steps, to `fmi2Reset` or `fmi2FreeInstance`.
/// Errors are the messages the FMU gives the master's logger, as they are.
pub trait FmuRun {
    /// Sets the run of `s` (the FMU's scenario with the parameters that were set) up, with the
    /// motion inputs at their first values `motion`, for the FMU instance named `instance`
    /// (which its law and motion feed name as their provenance); why it cannot be.
    fn set_up(&mut self, s: Scenario, motion: MotionValues, instance: &str) -> Result<(), String>;

    /// Whether the run is set up (from [`FmuRun::set_up`] to [`FmuRun::stop`]).
    fn is_set_up(&self) -> bool;

    /// Rig steps taken (0 before the run is set up).
    fn steps(&self) -> u64;

    /// Simulated time now (s).
    fn t_s(&self) -> f64;

    /// One communication step of `k` rig steps (the FMU's clock says how many), with the inputs
    /// as they are and the motion inputs `motion`; what it has to say on the way through `log`.
    fn advance(&mut self, k: u64, motion: MotionValues, log: Log) -> Result<(), String>;

    /// The Real input or output at value reference `vr`; `None` when the run has none there
    /// (the FMU then looks among the motion inputs and the parameters).
    fn real(&self, vr: u32) -> Option<f64>;

    /// Whether reading `vr` needs the run set up: an output of the run.
    fn is_output(&self, vr: u32) -> bool;

    /// Sets the Real input at `vr` to `v`, held until the master sets it again; `None` when the
    /// run has no input there (the FMU then looks among the parameters), `Some(Err)` when `v`
    /// cannot be taken (not finite).
    fn set_real(&mut self, vr: u32, v: f64) -> Option<Result<(), String>>;

    /// The Boolean output at `vr` (`run_complete`); `None` when the run has none there.
    fn boolean(&self, vr: u32) -> Option<bool>;

    /// Whether the run has reached its end (`fmi2Terminated`).
    fn over(&self) -> bool;

    /// Ends the run (`fmi2Reset`, an FMU state set), keeping the inputs as they are.
    fn stop(&mut self);

    /// The inputs back to their start values (`fmi2Reset`).
    fn clear_inputs(&mut self);

    /// Its FMU states (`canGetAndSetFMUstate`), or why it has none (the message for the
    /// master's logger; the model description says `canGetAndSetFMUstate="false"` then).
    fn states(&mut self) -> Result<&mut dyn FmuStates, &'static str>;
}

/// The run's part of an FMU state: what the FMU library does not keep itself (the parameters,
/// the stop time, the phase and the motion inputs it does).
pub trait FmuStates {
    /// The run's part of a state now.
    fn save(&self) -> Box<dyn Any>;

    /// Back to `saved` (what [`FmuStates::save`] gave, of this kind of run), the run just set
    /// up afresh when it was set up at the state, stopped when it was not: the run brought to
    /// the state, then its inputs as they were; why the run could not be brought there.
    fn restore(&mut self, saved: &dyn Any, log: Log) -> Result<(), String>;
}
