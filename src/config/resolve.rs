//! The scenario resolved once into what each stage of a run uses ([`Resolved`]): the deck's
//! motion as its list of components whatever its source, the plant's model and instrument
//! parameters, the loop's gains and sensor chain, the vehicle over the Earth, the run's span and
//! estimation window, the outputs wanted, and the scenario as written back (for provenance).
//!
//! [`Scenario::resolve`] is the one place a scenario is turned into stage inputs; below
//! `experiment` no function takes a [`Scenario`] (`tests/sources.rs` checks it). Each field keeps
//! the key's default and units as documented in [`crate::config::scenario`] and
//! docs/scenario.md.

use crate::config::harmonic::MotionHarmonic;
use crate::config::limits::MAX_OMEGA_DT;
use crate::config::messages::{fixed, num};
use crate::config::motion_file::RecordedMotion;
pub use crate::config::scenario::{
    BankMode, Correction, Gyro, InputsAt, Integrator, Mode, MotionSource, Scenario, Sensor,
    SensorKind, Vehicle,
};
use std::sync::Arc;

/// Everything a run's stages use, resolved from one [`Scenario`].
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// `name`: the run's file stem; default "scenario".
    pub name: String,
    /// `description`; default empty.
    pub description: String,
    /// The model and instrument: what `physics::plant::Plant` is built from.
    pub plant: PlantInputs,
    /// The deck's motion, whatever form the scenario gave it in.
    pub deck: Deck,
    /// `[vehicle]`: speed, latitude, the Earth's rotation, the manoeuvre profile.
    pub vehicle: Vehicle,
    /// `[correction]`: the loop's mode, gains, digital controller and torque limit.
    pub correction: Correction,
    /// `[sensor]`: the sensor in the loop and its imperfections.
    pub sensor: Sensor,
    /// The run's length, estimation window and divergence bound.
    pub span: Span,
    /// The sampling of what is observed and recorded.
    pub outputs: Outputs,
    /// The scenario as written back, for the provenance and the recording.
    pub written: Written,
}

/// What the plant is built from: the MJCF, the integration, the `[gyro]` overrides and the
/// instrument's mounting.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantInputs {
    /// `sim.model_path`: the MJCF to load; `None` (default): the built-in
    /// `models/directional_gyro.xml`.
    pub model_path: Option<String>,
    /// `sim.timestep_s`: MuJoCo's timestep (s); default 0.002.
    pub timestep_s: f64,
    /// `sim.integrator`; default rk4.
    pub integrator: Integrator,
    /// `[gyro]`: the instrument's parameters (`None`: the model's value) and imperfections.
    pub gyro: Gyro,
    /// `motion.offset_m`: z_c, the gimbal centre above the rolling centre along the deck
    /// normal (m); default 2.
    pub offset_m: f64,
    /// The scenario's own rates the timestep must resolve (checked with the model's).
    pub timestep_bound: TimestepBound,
}

/// Which form `[motion]` was given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionForm {
    /// One harmonic by the single keys (`motion.pitch_amplitude_deg`, …); the default.
    Single,
    /// `[[motion.harmonics]]`.
    Harmonics,
    /// `motion.spectrum`, realised as harmonics with `motion.seed`.
    Spectrum,
    /// `motion.file`, a recorded motion.
    Recorded,
    /// `motion.source = "inputs"`: from outside the rig, at its communication points.
    Inputs,
}

/// The deck's motion as its components, whatever its source.
#[derive(Debug, Clone, PartialEq)]
pub struct Deck {
    /// The form it was given in (a single harmonic's closed forms hold for it alone).
    pub form: MotionForm,
    /// The components: the single keys' one harmonic (pitch phase 0, roll phase Δ), the
    /// harmonics as given, or the spectrum's realisation; empty for a recorded motion.
    pub harmonics: Vec<MotionHarmonic>,
    /// The recorded motion (`motion.file`, read and checked when the scenario was loaded);
    /// `None` otherwise.
    pub recorded: Option<Arc<RecordedMotion>>,
    /// `motion.offset_m`: z_c (m); default 2.
    pub offset_m: f64,
    /// `motion.heading_deg`: ψ (deg, clockwise from North); default 0. A recorded heading
    /// column replaces it.
    pub heading_deg: f64,
    /// `motion.inputs_at` when the motion comes from outside (`motion.source = "inputs"`);
    /// `None`: prescribed.
    pub inputs: Option<InputsAt>,
}

impl Deck {
    /// The one harmonic of a motion given by the single keys; `None` for any other form.
    pub fn single(&self) -> Option<&MotionHarmonic> {
        match (self.form, self.harmonics.as_slice()) {
            (MotionForm::Single, [one]) => Some(one),
            _ => None,
        }
    }

    /// The deck's angle amplitude, the larger of pitch and roll (deg): one harmonic's own
    /// amplitude; several: the root-sum-square of theirs (√2 × the RMS angle); a recorded
    /// motion: the largest recorded angle.
    pub fn angle_amplitude_deg(&self) -> f64 {
        if let Some(rec) = &self.recorded {
            return rec.pitch_deg.max_abs().max(rec.roll_deg.max_abs());
        }
        if let [one] = self.harmonics.as_slice() {
            return one.pitch_amplitude_deg.abs().max(one.roll_amplitude_deg.abs());
        }
        let rss = |f: fn(&MotionHarmonic) -> f64| {
            self.harmonics.iter().map(|h| f(h).powi(2)).sum::<f64>().sqrt()
        };
        rss(|h| h.pitch_amplitude_deg).max(rss(|h| h.roll_amplitude_deg))
    }
}

/// The run's length and estimation window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// `sim.duration_s`: simulated time (s); default 300. The estimation window ends here.
    pub duration_s: f64,
    /// `sim.settle_s`: the initial interval left out of the estimates (s); default 30. The
    /// estimation window starts here.
    pub settle_s: f64,
    /// `sim.max_tilt_deg`: |β| beyond which the run is declared diverged (deg); default 10.
    pub max_tilt_deg: f64,
}

impl Span {
    /// The estimation window as planned (s): from the settling time to the run's end.
    pub fn window_s(&self) -> (f64, f64) {
        (self.settle_s, self.duration_s)
    }
}

/// What is observed and recorded, how often.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// `sim.record_hz`: observation samples (the fits) and scalar logging (Hz); default 50.
    pub record_hz: f64,
    /// `sim.transform_hz`: 3-D transforms in the recording (Hz), capped at `record_hz`;
    /// default 25.
    pub transform_hz: f64,
}

/// The scenario as written back.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Compact TOML: what the scenario hash is taken of.
    pub toml: String,
    /// The scenario hash ([`scenario_hash`]): what tells two runs apart.
    pub hash: String,
    /// Pretty TOML: what the recording shows.
    pub toml_pretty: String,
    /// JSON: the summary's `provenance.scenario`.
    pub json: serde_json::Value,
}

/// The timestep bound's inputs from the scenario: the step and the scenario's own rates
/// (rolling, correction ε, √(k_i/H)), each named by its key.
#[derive(Debug, Clone, PartialEq)]
pub struct TimestepBound {
    /// `sim.timestep_s` (s).
    pub timestep_s: f64,
    /// `(name, ω in rad/s)`.
    pub modes: Vec<(&'static str, f64)>,
}

impl TimestepBound {
    /// The scenario's own rates: the motion's fastest, ε and √κ of the law in use.
    fn of(s: &Scenario) -> TimestepBound {
        let (eps, kappa) = s.correction.specific_gains();
        let m = &s.motion;
        let fastest =
            |h: Vec<MotionHarmonic>| h.iter().map(|h| h.frequency_rad_s).fold(0.0, f64::max);
        let mut modes = vec![if m.spectrum.is_some() {
            (
                "fastest spectral component (motion.spectrum.max_frequency_ratio / peak_period_s)",
                fastest(m.components()),
            )
        } else if m.harmonics.is_empty() {
            ("rolling frequency σ (motion.frequency_rad_s)", m.frequency_rad_s)
        } else {
            ("fastest harmonic (motion.harmonics[].frequency_rad_s)", fastest(m.harmonics.clone()))
        }];
        if eps > 0.0 {
            modes.push(("correction rate ε (correction.epsilon_per_s)", eps));
        }
        if kappa > 0.0 {
            modes.push(("integral loop √(k_i/H) (correction.integral_gain)", kappa.sqrt()));
        }
        TimestepBound { timestep_s: s.sim.timestep_s, modes }
    }

    /// Checks that the timestep resolves the fastest mode of the loop: `ω·dt ≤ MAX_OMEGA_DT`
    /// for every `(name, ω in rad/s)` in `model_modes` (from the loaded model: nutation,
    /// pendulum, servos) and for the scenario's own rates. The message names the key, its
    /// value, the bound and the largest safe timestep.
    pub fn check(&self, model_modes: &[(&str, f64)]) -> Result<(), String> {
        let mut modes: Vec<(&str, f64)> = model_modes.to_vec();
        modes.extend(self.modes.iter().copied());
        let dt = self.timestep_s;
        if let Some((name, w)) = modes.iter().find(|(_, w)| !w.is_finite()) {
            return Err(format!(
                "the {name} = {} rad/s is not finite: check the [gyro] and model parameters",
                num(*w)
            ));
        }
        let (name, w) =
            modes.into_iter().fold(("", 0.0f64), |best, m| if m.1 > best.1 { m } else { best });
        if w * dt > MAX_OMEGA_DT {
            let safe = MAX_OMEGA_DT / w;
            // Rounded down to two significant digits, so the suggestion itself passes.
            let scale = 10f64.powf(safe.log10().floor() - 1.0);
            let suggest = (safe / scale).floor() * scale;
            return Err(format!(
                "sim.timestep_s = {} is too coarse for the {name} = {} rad/s: ω·dt = {} exceeds {MAX_OMEGA_DT} \
                 (RK4 accuracy bound); the largest safe timestep is {safe:.4e} s, e.g. sim.timestep_s = {suggest:.2e}",
                num(dt),
                fixed(w, 4),
                fixed(w * dt, 4)
            ));
        }
        Ok(())
    }
}

impl Scenario {
    /// The stage inputs of this scenario ([`Resolved`]): the one step from the scenario's keys
    /// to what the stages use.
    pub fn resolve(&self) -> Resolved {
        let m = &self.motion;
        let from_outside = m.source == MotionSource::Inputs;
        let form = if from_outside {
            MotionForm::Inputs
        } else if m.file.is_some() {
            MotionForm::Recorded
        } else if m.spectrum.is_some() {
            MotionForm::Spectrum
        } else if !m.harmonics.is_empty() {
            MotionForm::Harmonics
        } else {
            MotionForm::Single
        };
        let (toml, hash) = scenario_hash(self);
        Resolved {
            name: self.name.clone(),
            description: self.description.clone(),
            plant: PlantInputs {
                model_path: self.sim.model_path.clone(),
                timestep_s: self.sim.timestep_s,
                integrator: self.sim.integrator,
                gyro: self.gyro.clone(),
                offset_m: m.offset_m,
                timestep_bound: TimestepBound::of(self),
            },
            deck: Deck {
                form,
                harmonics: m.components(),
                recorded: m.recorded.clone(),
                offset_m: m.offset_m,
                heading_deg: m.heading_deg,
                inputs: from_outside.then_some(m.inputs_at),
            },
            vehicle: self.vehicle.clone(),
            correction: self.correction.clone(),
            sensor: self.sensor.clone(),
            span: Span {
                duration_s: self.sim.duration_s,
                settle_s: self.sim.settle_s,
                max_tilt_deg: self.sim.max_tilt_deg,
            },
            outputs: Outputs { record_hz: self.sim.record_hz, transform_hz: self.sim.transform_hz },
            written: Written {
                toml,
                hash,
                toml_pretty: toml::to_string_pretty(self).unwrap_or_default(),
                json: serde_json::to_value(self).expect("a scenario serialises"),
            },
        }
    }
}

/// The resolved scenario's TOML and its hash, 16 hex digits of FNV-1a (what tells two runs
/// apart).
pub fn scenario_hash(s: &Scenario) -> (String, String) {
    let text = toml::to_string(s).expect("a scenario serialises");
    let hash = format!("{:016x}", crate::base::hash::fnv1a64(text.as_bytes()));
    (text, hash)
}
