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
