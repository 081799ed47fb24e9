//! An instrument's controller interface: the named signals a law from outside the rig reads
//! (observations) and writes (actuations) at each control instant — a Rust law, a Python law,
//! a lock-step client of `rig serve`, an FMU's master. An instrument without one says why
//! (`Instrument::controller`), and every front end that would hand it a law refuses with that
//! reason.

/// One signal of the interface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Signal {
    /// Its name, with its unit (`reading_rad`, `outer_torque_n_m`).
    pub name: &'static str,
    /// Its unit, as written in the interface's descriptions (`rad`, `N·m`).
    pub unit: &'static str,
    /// What it is, in words.
    pub description: &'static str,
}

/// The signals a law reads and writes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerInterface {
    /// The interface's name: a [`crate::instrument::options::Law`] says which it was written for.
    pub name: &'static str,
    /// What the law reads at each control instant.
    pub observations: &'static [Signal],
    /// What it writes, held until the next instant.
    pub actuations: &'static [Signal],
}

impl ControllerInterface {
    /// The index of the observation named `name`.
    pub fn observation(&self, name: &str) -> Option<usize> {
        self.observations.iter().position(|s| s.name == name)
    }

    /// The index of the actuation named `name`.
    pub fn actuation(&self, name: &str) -> Option<usize> {
        self.actuations.iter().position(|s| s.name == name)
    }
}

/// A law over an interface whose signals are scalars, as vectors in the interface's order:
/// what an instrument without a law type of its own takes from outside (a Python law, a
/// lock-step client, an FMU's master), and what it adapts into its own actuators. The
/// instrument calls [`VectorLaw::actuate`] at each control instant, in time order.
pub trait VectorLaw: Send {
    /// A short name for messages and the summary.
    fn name(&self) -> &str;

    /// One control instant at `t_s`: `observations` (one value per
    /// [`ControllerInterface::observations`], in its order) in, `actuations` (one per
    /// [`ControllerInterface::actuations`]) out. `actuations` holds the previous instant's
    /// values (zeros at the first), so a law that leaves one alone holds it.
    fn actuate(&mut self, t_s: f64, observations: &[f64], actuations: &mut [f64]);

    /// Why the law asks the run to stop now (an outside controller went away), if it does; the
    /// run then ends keeping its partial results. Polled after every call; default: never.
    fn stop_request(&self) -> Option<String> {
        None
    }

    /// Who computes the actuations, for the summary's provenance, when that is not the rig;
    /// default: none.
    fn provenance(&self) -> Option<String> {
        None
    }

    /// The law's own report for the summary (`controller` in the summary JSON); default: none.
    fn report(&self) -> Option<serde_json::Value> {
        None
    }
}

/// A [`VectorLaw`] of the caller's for a run's options (`RunOptions::law`) of an instrument
/// whose interface is `interface`: `make()` gives a fresh one per run.
pub fn vector_law<L: VectorLaw + 'static>(
    interface: &'static ControllerInterface,
    make: impl Fn() -> L + Send + Sync + 'static,
) -> crate::instrument::options::Law {
    crate::instrument::options::Law::new(interface.name, move || {
        Box::new(Box::new(make()) as Box<dyn VectorLaw>) as Box<dyn std::any::Any + Send>
    })
}

/// A fresh [`VectorLaw`] out of a run's `law` for the instrument `instrument` whose interface
/// is `interface`; bad input when the law was written for another interface.
pub fn take_vector(
    law: &crate::instrument::options::Law,
    interface: &ControllerInterface,
    instrument: &str,
) -> Result<Box<dyn VectorLaw>, crate::base::error::RigError> {
    use crate::base::error::RigError;
    if law.interface != interface.name {
        return Err(RigError::input(format!(
            "a law for the interface {:?} cannot run instrument = \"{instrument}\", whose \
             interface is {:?}",
            law.interface, interface.name
        )));
    }
    law.make().downcast::<Box<dyn VectorLaw>>().map(|b| *b).map_err(|_| {
        RigError::other(format!("a law made for {:?} is not a vector law", interface.name))
    })
}

/// A [`VectorLaw`] as an instrument's pipeline drives it: its observation and actuation
/// buffers (allocated once), and when and why it asked the run to stop.
pub struct Driven {
    law: Box<dyn VectorLaw>,
    /// The observations of the coming call, to be filled in by the instrument.
    pub observations: Vec<f64>,
    actuations: Vec<f64>,
    stop: Option<(f64, String)>,
}

impl Driven {
    /// `law` over `interface`: buffers of its lengths, the actuations zero.
    pub fn new(law: Box<dyn VectorLaw>, interface: &ControllerInterface) -> Driven {
        Driven {
            law,
            observations: vec![0.0; interface.observations.len()],
            actuations: vec![0.0; interface.actuations.len()],
            stop: None,
        }
    }

    /// One control instant at `t_s` with [`Driven::observations`] as filled in: the law's
    /// actuations (held from the last instant once it asked to stop).
    pub fn actuate(&mut self, t_s: f64) -> &[f64] {
        if self.stop.is_none() {
            self.law.actuate(t_s, &self.observations, &mut self.actuations);
            if let Some(why) = self.law.stop_request() {
                self.stop = Some((t_s, why));
            }
        }
        &self.actuations
    }

    /// Whether the law asked the run to stop.
    pub fn stopped(&self) -> bool {
        self.stop.is_some()
    }

    /// The law's part of a run's summary head: how it stopped the run, its report, and its
    /// provenance.
    pub fn conclude(&self, head: &mut crate::instrument::summary::Head) {
        head.stopped_by_controller =
            self.stop.as_ref().map(|(t, why)| format!("at t = {t:.6} s: {why}"));
        head.controller = self.law.report();
        head.provenance.controller = self.law.provenance();
    }
}
