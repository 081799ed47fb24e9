//! Horizontal-correction laws: the torques on the gimbal axes from the sensor reading.
//!
//! A law is anything that implements [`CorrectionLaw`]: at each control instant it sees a
//! [`LawInput`] (the readings, the time, the time since its last call, the deck's motion), keeps
//! whatever state it needs, and returns [`Torques`] for the outer axis (the correction motor)
//! and the inner axis. The rig calls it every step, or at `correction.sample_hz` with the torque
//! held in between (the digital layer, [`crate::instruments::directional_gyro::physics::controller`]).
//!
//! The built-in laws are [`LinearLaw`]: `M = −(k_i·∫s dt + k·s)` with `k = ε·H`
//! (docs/physics.md#the-correction-loop): positional `k_i = 0`, integral `k = 0`,
//! integral-positional both. Divided by H this is the paper's eq. (1)–(2):
//! `β̇ = −ε·s − (k_i/H)·∫s dt` (M about the outer axis precesses H in elevation).

use crate::base::error::RigError;
use crate::config::scenario::{Correction, Mode};
use crate::instrument::controller::{ControllerInterface, Signal};
use crate::instrument::options::{Law, RunOptions};
use crate::instruments::directional_gyro::theory::gains::{
    integral_for_velocity_rad_s, specific_gains, velocity_from_integral_m_s,
};
use crate::motion::DeckState;

/// What a law sees at one control instant.
#[derive(Debug, Clone, Copy)]
pub struct LawInput<'a> {
    /// Time of the sample (s).
    pub t_s: f64,
    /// Time since the previous call (s): the timestep, or the sample period of a sampled
    /// controller (the first call gets the same value).
    pub dt_s: f64,
    /// The reading of the configured sensor (`sensor.kind`) after the sensor's bias, noise and
    /// resolution (rad): the tilt s of H above the apparent horizontal.
    pub reading_rad: f64,
    /// The same sensor's raw reading (rad), before bias, noise and resolution.
    pub raw_rad: f64,
    /// The deck's joint state (positions, rates, accelerations of the six deck joints, in
    /// `crate::motion` order) at the middle of the coming step: what a rate gyro on the deck
    /// would measure. [`crate::motion::deck_angular_velocity`] turns it into a vector.
    pub deck: &'a DeckState,
    /// H = J·Ω of the instrument (N·m·s), for laws written per unit H.
    pub h_n_m_s: f64,
    /// The instrument's state at `t_s`, for a law that asks for it ([`CorrectionLaw::wants_state`]):
    /// an outside controller's view (`rig serve`, the FMU). `None` for the others.
    pub state: Option<&'a LawState>,
}

/// The instrument's state at a control instant, beyond the reading: what an outside controller
/// (a lock-step client, an FMU's master) sees. All at the current state, before the step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawState {
    /// α, the azimuth of H clockwise from North in the level frame (rad), unwrapped.
    pub alpha_rad: f64,
    /// β, the elevation of H above the level plane (rad).
    pub beta_rad: f64,
    /// Outer and inner gimbal joint angles (rad).
    pub outer_rad: f64,
    pub inner_rad: f64,
    /// Pendulum joint angle (rad).
    pub pendulum_rad: f64,
    /// Rotor spin rate relative to the housing (rad/s).
    pub spin_rate_rad_s: f64,
    /// The rolling centre relative to its start, inertial (m), and its velocity (m/s).
    pub vehicle_position_m: [f64; 3],
    pub vehicle_velocity_m_s: [f64; 3],
}

/// Torques a law commands (N·m): about the outer axis (the correction motor; positive raises H)
/// and about the inner axis (positive turns H clockwise, towards East). The latitude
/// compensation torque, when on, is added to the inner one by the rig.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Torques {
    pub outer_n_m: f64,
    pub inner_n_m: f64,
}

/// A correction law. `Send` so that sweeps can run laws on worker threads.
pub trait CorrectionLaw: Send {
    /// A short name for messages and the summary.
    fn name(&self) -> &str;

    /// The torques for the coming hold interval; called once per control instant, in time order.
    fn torques(&mut self, input: &LawInput) -> Torques;

    /// Called once before the first step with the vehicle's North speed (m/s), so that an
    /// integrating law can start aligned with it; default: nothing.
    fn align_velocity(&mut self, _north_speed_m_s: f64) {}

    /// The law's integrator state ∫s dt (rad·s) for the recording, if it has one.
    fn integral_rad_s(&self) -> Option<f64> {
        None
    }

    /// The North speed the law's integrator measures (m/s), if it measures one.
    fn velocity_estimate_m_s(&self) -> Option<f64> {
        None
    }

    /// Whether the law wants [`LawInput::state`] filled in (it costs the rig a little per
    /// sample); default: no.
    fn wants_state(&self) -> bool {
        false
    }

    /// Why the law asks the run to stop now (e.g. an outside controller went away), if it does;
    /// the run then ends as an interrupted one does, keeping its partial results. Polled after
    /// every call of [`CorrectionLaw::torques`]; default: never.
    fn stop_request(&self) -> Option<String> {
        None
    }

    /// Who computes the torques, for the summary's provenance, when that is not the rig
    /// (an outside controller); default: none.
    fn provenance(&self) -> Option<String> {
        None
    }

    /// The law's own report for the summary (`controller` in the summary JSON), e.g. an
    /// outside controller's timing; default: none.
    fn report(&self) -> Option<serde_json::Value> {
        None
    }
}

/// The directional gyro's controller interface: what a [`CorrectionLaw`] reads at each control
/// instant ([`LawInput`], with [`LawState`] for an outside controller) and the [`Torques`] it
/// writes (`Instrument::controller`).
pub static INTERFACE: ControllerInterface = ControllerInterface {
    name: "directional-gyro correction torques",
    observations: &[
        Signal { name: "t_s", unit: "s", description: "time of the sample" },
        Signal { name: "dt_s", unit: "s", description: "time since the previous call" },
        Signal {
            name: "reading_rad",
            unit: "rad",
            description: "the sensor's reading of H's tilt above the apparent horizontal, after bias, noise and resolution",
        },
        Signal {
            name: "raw_rad",
            unit: "rad",
            description: "the same, before bias, noise and resolution",
        },
        Signal {
            name: "deck",
            unit: "m, rad (and rates)",
            description: "the six deck joints' positions, rates and accelerations at mid-step",
        },
        Signal { name: "h_n_m_s", unit: "N·m·s", description: "H = J·Ω of the instrument" },
        Signal {
            name: "alpha_rad",
            unit: "rad",
            description: "H's azimuth in the level frame (outside controllers)",
        },
        Signal {
            name: "beta_rad",
            unit: "rad",
            description: "H's elevation above the level plane (outside controllers)",
        },
        Signal {
            name: "outer_rad",
            unit: "rad",
            description: "outer gimbal angle (outside controllers)",
        },
        Signal {
            name: "inner_rad",
            unit: "rad",
            description: "inner gimbal angle (outside controllers)",
        },
        Signal {
            name: "pendulum_rad",
            unit: "rad",
            description: "pendulum angle (outside controllers)",
        },
        Signal {
            name: "spin_rate_rad_s",
            unit: "rad/s",
            description: "rotor spin rate (outside controllers)",
        },
        Signal {
            name: "vehicle_position_m",
            unit: "m",
            description: "the rolling centre's position, inertial (outside controllers)",
        },
        Signal {
            name: "vehicle_velocity_m_s",
            unit: "m/s",
            description: "its velocity (outside controllers)",
        },
    ],
    actuations: &[
        Signal {
            name: "outer_torque_n_m",
            unit: "N·m",
            description: "torque about the outer axis (the correction motor; positive raises H)",
        },
        Signal {
            name: "inner_torque_n_m",
            unit: "N·m",
            description: "torque about the inner axis (positive turns H towards East)",
        },
    ],
};

/// A correction law of the caller's for a run's options (`RunOptions::law`): `make()` gives a
/// fresh one per run.
pub fn law<L: CorrectionLaw + 'static>(make: impl Fn() -> L + Send + Sync + 'static) -> Law {
    Law::new(INTERFACE.name, move || {
        Box::new(Box::new(make()) as Box<dyn CorrectionLaw>) as Box<dyn std::any::Any + Send>
    })
}

/// A fresh correction law out of a run's `law`; bad input when it was written for another
/// instrument's interface.
pub fn taken(law: &Law) -> Result<Box<dyn CorrectionLaw>, RigError> {
    if law.interface != INTERFACE.name {
        return Err(RigError::input(format!(
            "a law for the interface {:?} cannot run the directional gyro, whose interface is {:?}",
            law.interface, INTERFACE.name
        )));
    }
    law.make().downcast::<Box<dyn CorrectionLaw>>().map(|b| *b).map_err(|_| {
        RigError::other(format!("a law made for {:?} is not a correction law", INTERFACE.name))
    })
}

/// `RunOptions::with_law`: the options with a correction law of the caller's.
pub trait WithLaw {
    /// These options with a correction law of the caller's, `make()` giving a fresh one per run.
    fn with_law<L: CorrectionLaw + 'static>(
        self,
        make: impl Fn() -> L + Send + Sync + 'static,
    ) -> RunOptions;
}

impl WithLaw for RunOptions {
    fn with_law<L: CorrectionLaw + 'static>(
        self,
        make: impl Fn() -> L + Send + Sync + 'static,
    ) -> RunOptions {
        RunOptions { law: Some(law(make)), ..self }
    }
}

/// The built-in laws: `M = −(k_i·∫s dt + k·s)` on the outer axis, nothing on the inner.
#[derive(Debug, Clone)]
pub struct LinearLaw {
    pub mode: Mode,
    /// k = ε·H (N·m/rad).
    pub k_n_m_rad: f64,
    /// k_i (N·m/(rad·s)).
    pub ki_n_m_rad_s: f64,
    /// k_i/H (1/s²).
    pub ki_over_h_per_s2: f64,
    /// ∫s dt (rad·s).
    pub integral_rad_s: f64,
}

impl LinearLaw {
    pub fn new(c: &Correction, h_n_m_s: f64) -> LinearLaw {
        let (eps, kih) = specific_gains(c);
        LinearLaw {
            mode: c.mode,
            k_n_m_rad: eps * h_n_m_s,
            ki_n_m_rad_s: kih * h_n_m_s,
            ki_over_h_per_s2: kih,
            integral_rad_s: 0.0,
        }
    }

    /// Advances the integrator by `dt` with reading `s` and returns the outer torque (N·m).
    #[inline]
    pub fn update(&mut self, s_rad: f64, dt_s: f64) -> f64 {
        if self.mode.has_integrator() {
            self.integral_rad_s += s_rad * dt_s;
        }
        -(self.ki_n_m_rad_s * self.integral_rad_s + self.k_n_m_rad * s_rad)
    }
}

impl CorrectionLaw for LinearLaw {
    fn name(&self) -> &str {
        self.mode.as_str()
    }

    #[inline]
    fn torques(&mut self, input: &LawInput) -> Torques {
        Torques { outer_n_m: self.update(input.reading_rad, input.dt_s), inner_n_m: 0.0 }
    }

    /// Starts the integrator aligned with a known North speed (V̂_N = V), as an instrument
    /// initialised with the vehicle's speed; no effect without an integrator.
    fn align_velocity(&mut self, north_speed_m_s: f64) {
        if self.mode.has_integrator() && self.ki_over_h_per_s2 > 0.0 {
            self.integral_rad_s =
                integral_for_velocity_rad_s(self.ki_over_h_per_s2, north_speed_m_s);
        }
    }

    fn integral_rad_s(&self) -> Option<f64> {
        self.mode.has_integrator().then_some(self.integral_rad_s)
    }

    /// V̂_N = R·(k_i/H)·∫s dt (m/s), [`velocity_from_integral_m_s`].
    fn velocity_estimate_m_s(&self) -> Option<f64> {
        self.mode
            .has_integrator()
            .then(|| velocity_from_integral_m_s(self.ki_over_h_per_s2, self.integral_rad_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(deck: &DeckState, s: f64, dt: f64) -> LawInput<'_> {
        LawInput {
            t_s: 0.0,
            dt_s: dt,
            reading_rad: s,
            raw_rad: s,
            deck,
            h_n_m_s: 0.05,
            state: None,
        }
    }

    /// Positional: M = −ε·H·s; integral: M = −κ·H·Σ s·dt (rectangle rule), per call.
    #[test]
    fn linear_law_torques() {
        let deck = DeckState::default();
        let c = Correction { mode: Mode::Positional, epsilon_per_s: 0.1, ..Correction::default() };
        let mut law = LinearLaw::new(&c, 0.05);
        let t = law.torques(&input(&deck, 1e-3, 0.002));
        assert_eq!(t, Torques { outer_n_m: -0.1 * 0.05 * 1e-3, inner_n_m: 0.0 });
        assert_eq!(law.integral_rad_s(), None);

        let c = Correction {
            mode: Mode::Integral,
            integral_gain: crate::config::scenario::IntegralGain::PerS2(2e-6),
            ..c
        };
        let mut law = LinearLaw::new(&c, 0.05);
        law.torques(&input(&deck, 1e-3, 0.5));
        let t = law.torques(&input(&deck, 2e-3, 0.25));
        let integral = 1e-3 * 0.5 + 2e-3 * 0.25;
        assert_eq!(law.integral_rad_s(), Some(integral));
        assert!((t.outer_n_m + 2e-6 * 0.05 * integral).abs() < 1e-20, "{t:?}");
    }
}
