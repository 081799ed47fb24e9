//! Scenario files (TOML): what to simulate. Every key has a default; unknown keys are errors.
//!
//! Angles are given in degrees in the file (keys end in `_deg`); [`crate::base::units`] converts.
//! `--set KEY=VALUE` overrides are applied to the parsed TOML document before it is checked,
//! so they obey exactly the same rules as keys written in the file.
//!
//! This file holds the schema and its defaults; the checks are in [`crate::config::validate`],
//! `--set` in [`crate::config::set`], the wording of messages in [`crate::config::messages`].

use crate::base::error::RigError;
pub use crate::config::harmonic::MotionHarmonic;
pub use crate::config::limits::{MAX_HARMONICS, MAX_OMEGA_DT, MAX_SAMPLES};
pub use crate::config::messages::{fixed, num, with_origin};
use crate::config::messages::{plain_message, toml_syntax_message, value_at};
pub use crate::config::motion_form::SINGLE_HARMONIC_KEYS;
use crate::config::motion_form::check_motion_form;
pub use crate::config::set::apply_set;
use crate::config::set::set_for_path;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A complete, validated description of one experiment.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    pub sim: Sim,
    pub correction: Correction,
    pub sensor: Sensor,
    pub motion: Motion,
    pub vehicle: Vehicle,
    pub gyro: Gyro,
    /// The instrument on the deck, by its name (`instrument = "…"`, docs/instruments.md);
    /// `None`, the default: the registry's first instrument. Left out of the serialised scenario
    /// when `None`, so a scenario that names no instrument keeps its hash.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub instrument: Option<String>,
    /// The instrument's own tables (`[compass]`), as given: each read and checked by the
    /// instrument it belongs to, which writes it back in its canonical form (the scenario's
    /// instrument refuses a table that is not its own: an unknown key). Serialised last.
    #[serde(flatten, skip_deserializing)]
    pub tables: std::collections::BTreeMap<String, toml::Value>,
}

/// The keys of [`Scenario`] itself (its sections and top-level values); any other top-level
/// key of a scenario file is an instrument's table ([`Scenario::tables`]).
pub const KEYS: [&str; 9] = [
    "name",
    "description",
    "sim",
    "correction",
    "sensor",
    "motion",
    "vehicle",
    "gyro",
    "instrument",
];

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Sim {
    /// Simulated time (s).
    pub duration_s: f64,
    /// MuJoCo timestep (s).
    pub timestep_s: f64,
    pub integrator: Integrator,
    /// Rate of observation samples (drift fit) and of scalar logging (Hz).
    pub record_hz: f64,
    /// Rate of 3-D transforms in the recording (Hz): every k-th observation sample is also a
    /// transform frame, k = max(1, round(record_hz / transform_hz)), so it is capped at record_hz.
    pub transform_hz: f64,
    /// Initial interval excluded from drift and amplitude estimates (s).
    pub settle_s: f64,
    /// Bound on |β| (deg) beyond which the run is declared diverged.
    pub max_tilt_deg: f64,
    /// MJCF file to load instead of the built-in `models/directional_gyro.xml`.
    pub model_path: Option<String>,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    Rk4,
    Implicit,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Correction {
    pub mode: Mode,
    /// ε = k/H, the specific correction rate (1/s).
    pub epsilon_per_s: f64,
    /// k_i/H: "schuler" (g/R) or a number in 1/s².
    pub integral_gain: IntegralGain,
    /// Latitude compensation: a constant torque −H·Ω_v on the inner axis, Ω_v = Ω_E·sin(lat) +
    /// V_E·tan(lat)/R (Earth rate and the start speed's transport rate, at the start latitude),
    /// so H follows the level frame's turn about the vertical (the usual DG latitude nut).
    pub latitude_compensation: bool,
    /// Sample rate of the digital controller (Hz): the reading is sampled and the torque held
    /// (zero-order hold) between samples; absent: every step. At most 1/sim.timestep_s.
    pub sample_hz: Option<f64>,
    /// Limit on the magnitude of each commanded torque (N·m); absent: none.
    pub max_torque_n_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    None,
    Positional,
    IntegralPositional,
    Integral,
}

impl Mode {
    pub const ALL: [Mode; 4] =
        [Mode::None, Mode::Positional, Mode::IntegralPositional, Mode::Integral];

    pub fn as_str(self) -> &'static str {
        match self {
            Mode::None => "none",
            Mode::Positional => "positional",
            Mode::IntegralPositional => "integral-positional",
            Mode::Integral => "integral",
        }
    }

    pub fn parse(s: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.as_str() == s)
    }

    /// Whether the loop has an integrator (and so a velocity estimate).
    pub fn has_integrator(self) -> bool {
        matches!(self, Mode::IntegralPositional | Mode::Integral)
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum IntegralGain {
    Named(SchulerTag),
    PerS2(f64),
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SchulerTag {
    Schuler,
}

impl IntegralGain {
    /// k_i/H in 1/s².
    pub fn per_s2(self) -> f64 {
        match self {
            IntegralGain::Named(SchulerTag::Schuler) => {
                crate::base::units::G_M_S2 / crate::base::units::EARTH_RADIUS_M
            }
            IntegralGain::PerS2(v) => v,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Sensor {
    pub kind: SensorKind,
    /// Null offset b (deg): the sensor reads s − b, so the loop holds H at a tilt b; default 0.
    pub bias_deg: f64,
    /// White noise added to each sample, RMS (deg); default 0.
    pub noise_deg_rms: f64,
    /// Quantisation step of the reading (deg); default 0 (none).
    pub resolution_deg: f64,
    /// Seed of the noise generator: the same seed gives the same run; default 0.
    pub seed: u64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SensorKind {
    /// The MJCF pendulum's joint angle (a physical sensor with its own dynamics).
    Pendulum,
    /// Apparent vertical from the accelerometer site at the gimbal centre.
    Ideal,
}

/// Where the deck's motion comes from (`motion.source`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MotionSource {
    /// The scenario's own keys: harmonics, a spectrum or a recorded file (the default).
    #[default]
    Prescribed,
    /// From outside the rig, at its communication points: an FMU's input variables, a
    /// lock-step client's motion frames, or a Python callable (docs/scenario.md#motion-from-outside).
    Inputs,
}

/// The time the motion inputs handed over with a communication step describe
/// (`motion.inputs_at`; docs/scenario.md#motion-from-outside).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum InputsAt {
    /// The step's end, t + h (a Gauss–Seidel master: the ship stepped first): the deck follows
    /// the cubic Hermite between the step's two ends, without delay (the default).
    #[default]
    End,
    /// The step's start, t (a Jacobi master): the deck follows the received motion one
    /// communication step late, along the Hermite between the last two samples.
    Start,
}

/// The deck's motion: one harmonic given by the single-harmonic keys, or a sum of harmonics
/// (`[[motion.harmonics]]`). The two forms exclude each other (checked on the TOML document,
/// see [`SINGLE_HARMONIC_KEYS`]); use [`Motion::components`] rather than the single keys.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Motion {
    /// θ_m, pitch amplitude (deg), positive bow up.
    pub pitch_amplitude_deg: f64,
    /// φ_m, roll amplitude (deg), positive starboard down.
    pub roll_amplitude_deg: f64,
    /// σ, rolling frequency (rad/s), shared by pitch, roll and heave.
    pub frequency_rad_s: f64,
    /// Δ, roll phase relative to pitch (deg).
    pub roll_phase_deg: f64,
    /// z_c, height of the gimbal centre above the rolling centre along the deck normal (m).
    pub offset_m: f64,
    /// ψ, heading (deg, clockwise from North).
    pub heading_deg: f64,
    /// Heave amplitude of the rolling centre (m), at σ.
    pub heave_amplitude_m: f64,
    /// Heave phase relative to pitch (deg).
    pub heave_phase_deg: f64,
    /// A sum of harmonics instead of the single-harmonic keys; empty: the single harmonic.
    pub harmonics: Vec<MotionHarmonic>,
    /// A recorded motion instead (CSV `t_s,pitch_deg,roll_deg[,heave_m][,heading_deg]`, see
    /// [`crate::config::motion_file`]), relative to the scenario file's directory; default none.
    pub file: Option<String>,
    /// An irregular sea instead: a wave spectrum realised as harmonics
    /// ([`crate::config::spectrum`]); default none.
    pub spectrum: Option<crate::config::spectrum::Spectrum>,
    /// Seed of the spectrum's random phases; default 1.
    pub seed: u64,
    /// The file's contents, read and checked when the scenario is loaded.
    #[serde(skip)]
    pub recorded: Option<std::sync::Arc<crate::config::motion_file::RecordedMotion>>,
    /// Where the motion comes from; default prescribed (the keys above).
    pub source: MotionSource,
    /// With `source = "inputs"`: the time the inputs of a communication step describe; default
    /// its end.
    pub inputs_at: InputsAt,
}

impl Motion {
    /// The motion as a list of harmonics: `harmonics`, or the one harmonic of the single keys
    /// (pitch phase 0, roll phase Δ); empty for a recorded motion (`file`) and for one from
    /// outside (`source = "inputs"`).
    pub fn components(&self) -> Vec<MotionHarmonic> {
        if self.file.is_some() || self.source == MotionSource::Inputs {
            return Vec::new();
        }
        if let Some(sp) = &self.spectrum {
            return sp.realise(self.seed);
        }
        if !self.harmonics.is_empty() {
            return self.harmonics.clone();
        }
        vec![MotionHarmonic {
            frequency_rad_s: self.frequency_rad_s,
            pitch_amplitude_deg: self.pitch_amplitude_deg,
            roll_amplitude_deg: self.roll_amplitude_deg,
            pitch_phase_deg: 0.0,
            roll_phase_deg: self.roll_phase_deg,
            heave_amplitude_m: self.heave_amplitude_m,
            heave_phase_deg: self.heave_phase_deg,
        }]
    }
}

/// Written back without the single-harmonic keys when harmonics are given, so a serialised
/// scenario parses again.
impl Serialize for Motion {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = ser.serialize_struct("Motion", 12)?;
        let inputs = self.source == MotionSource::Inputs;
        let single =
            self.harmonics.is_empty() && self.file.is_none() && self.spectrum.is_none() && !inputs;
        for (key, v) in [
            ("pitch_amplitude_deg", self.pitch_amplitude_deg),
            ("roll_amplitude_deg", self.roll_amplitude_deg),
            ("frequency_rad_s", self.frequency_rad_s),
            ("roll_phase_deg", self.roll_phase_deg),
        ] {
            if single { st.serialize_field(key, &v)? } else { st.skip_field(key)? }
        }
        st.serialize_field("offset_m", &self.offset_m)?;
        // From outside, the heading is an input; the prescribed motion's keys are left out.
        if inputs {
            st.skip_field("heading_deg")?
        } else {
            st.serialize_field("heading_deg", &self.heading_deg)?
        }
        for (key, v) in [
            ("heave_amplitude_m", self.heave_amplitude_m),
            ("heave_phase_deg", self.heave_phase_deg),
        ] {
            if single { st.serialize_field(key, &v)? } else { st.skip_field(key)? }
        }
        if self.harmonics.is_empty() {
            st.skip_field("harmonics")?
        } else {
            st.serialize_field("harmonics", &self.harmonics)?
        }
        match &self.file {
            Some(f) => st.serialize_field("file", f)?,
            None => st.skip_field("file")?,
        }
        match &self.spectrum {
            Some(sp) => st.serialize_field("spectrum", sp)?,
            None => st.skip_field("spectrum")?,
        }
        if inputs {
            st.skip_field("seed")?;
            st.serialize_field("source", &self.source)?;
            st.serialize_field("inputs_at", &self.inputs_at)?;
        } else {
            // Left out at the prescribed default, so a prescribed scenario's hash is what it was.
            st.serialize_field("seed", &self.seed)?;
            st.skip_field("source")?;
            st.skip_field("inputs_at")?;
        }
        st.end()
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Vehicle {
    /// Initial speed over ground along the heading (m/s).
    pub speed_m_s: f64,
    pub latitude_deg: f64,
    pub earth_rotation: bool,
    /// The profile: from each segment's `t_s` until the next one's, a constant acceleration
    /// along the track `accel_m_s2` and the turn rate `turn_rate_deg_s` (before the first
    /// segment: neither).
    pub profile: Vec<ProfileSegment>,
    /// Time over which a segment's new turn rate is reached, along a quintic smoothstep (s);
    /// default 5. (Left out of the resolved scenario at its default, so results of runs
    /// without turns keep their provenance.)
    #[serde(skip_serializing_if = "is_default_turn_ramp")]
    pub turn_ramp_s: f64,
    /// How the deck rolls in a turn; default coordinated.
    #[serde(skip_serializing_if = "is_default_bank")]
    pub bank: BankMode,
}

/// Default of `vehicle.turn_ramp_s` (s): a few seconds, like a ship's rudder or an aircraft's
/// roll-in.
pub const DEFAULT_TURN_RAMP_S: f64 = 5.0;
/// Largest coordinated bank the profile may ask for (deg): a load factor of 2.
pub const MAX_BANK_DEG: f64 = 60.0;

fn is_default_turn_ramp(v: &f64) -> bool {
    *v == DEFAULT_TURN_RAMP_S
}

fn is_default_bank(b: &BankMode) -> bool {
    *b == BankMode::default()
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The deck's roll in a turn.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum BankMode {
    /// φ_b = atan(V·ψ̇/g) added to the roll: the deck normal follows the specific force of the
    /// turn (an aircraft's coordinated turn).
    #[default]
    Coordinated,
    /// No roll from the turn: a flat turn (a ship, to first order); the apparent vertical then
    /// leans off the deck normal.
    None,
}

/// One segment of the vehicle profile.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProfileSegment {
    pub t_s: f64,
    /// Acceleration along the track (m/s²); default 0.
    #[serde(default)]
    pub accel_m_s2: f64,
    /// Turn rate, clockwise seen from above (deg/s); default 0 (straight).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub turn_rate_deg_s: f64,
}

impl Vehicle {
    /// The speed profile (crate::base::profile).
    pub fn speed_profile(&self) -> crate::base::profile::SpeedProfile {
        crate::base::profile::SpeedProfile {
            initial_speed_m_s: self.speed_m_s,
            segments: self.profile.iter().map(|g| (g.t_s, g.accel_m_s2)).collect(),
        }
    }

    /// The turn-rate profile (crate::base::profile).
    pub fn turn_profile(&self) -> crate::base::profile::TurnProfile {
        let segs: Vec<(f64, f64)> = self
            .profile
            .iter()
            .map(|g| (g.t_s, crate::base::units::rad(g.turn_rate_deg_s)))
            .collect();
        crate::base::profile::TurnProfile::new(&segs, self.turn_ramp_s)
    }

    /// Whether the vehicle ever turns.
    pub fn turns(&self) -> bool {
        self.profile.iter().any(|g| g.turn_rate_deg_s != 0.0)
    }
}

/// Instrument parameters; `None` keeps the value in the MJCF model.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Gyro {
    /// Ω, rotor speed relative to the housing (rad/s); model default 2500.
    pub rotor_speed_rad_s: Option<f64>,
    /// Viscous damping of the outer gimbal bearing (N·m·s/rad); model default 2e-4.
    pub outer_damping_n_m_s_rad: Option<f64>,
    /// Viscous damping of the inner gimbal bearing (N·m·s/rad); model default 2e-4.
    pub inner_damping_n_m_s_rad: Option<f64>,
    /// Pendulum arm length (pivot to bob centre of mass, m); model default 0.0025.
    pub pendulum_length_m: Option<f64>,
    /// Pendulum damping ratio ζ; model default 0.7.
    pub pendulum_damping_ratio: Option<f64>,
    /// Initial inertial rate of the housing about the inner axis (rad/s), to excite nutation;
    /// default 0 (the rig starts the gimbals with no rate across H).
    pub nutation_kick_rad_s: f64,
    /// Initial elevation of H above the level plane (deg), e.g. to start a free Schuler
    /// oscillation; default 0.
    pub initial_tilt_deg: f64,
    /// The rotor's centre of mass moved along the spin axis (towards +H) by this much (m):
    /// a pendulous rotor; default 0.
    pub rotor_offset_along_spin_m: f64,
    /// The housing's (inner gimbal's) centre of mass moved along its own z axis — the deck
    /// normal when the gimbal angles are zero — by this much (m); default 0.
    pub housing_offset_along_normal_m: f64,
    /// Coulomb (dry) friction torque of the outer gimbal bearing (N·m); default 0.
    pub outer_friction_n_m: f64,
    /// Coulomb (dry) friction torque of the inner gimbal bearing (N·m); default 0.
    pub inner_friction_n_m: f64,
    /// Stiffness kv of the spin drive, a velocity servo (N·m·s/rad): torque kv·(Ω − ω_rel);
    /// model default 2e-3 (J/kv = 10 ms).
    pub spin_servo_kv_n_m_s_rad: Option<f64>,
    /// The spin drive: the model's velocity servo, or a slip-type (induction) motor with Kloss's
    /// torque–speed curve; default servo.
    pub spin_motor: SpinMotorKind,
    /// Breakdown torque T_k of the induction motor (N·m); default 0.01.
    pub spin_motor_breakdown_torque_n_m: f64,
    /// Slip s_k at the breakdown torque; default 0.25.
    pub spin_motor_breakdown_slip: f64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpinMotorKind {
    /// The model's `spin_motor` velocity servo.
    #[default]
    Servo,
    /// Kloss's torque–speed curve, synchronous at Ω.
    Induction,
}

impl Default for Gyro {
    fn default() -> Self {
        Gyro {
            rotor_speed_rad_s: None,
            outer_damping_n_m_s_rad: None,
            inner_damping_n_m_s_rad: None,
            pendulum_length_m: None,
            pendulum_damping_ratio: None,
            nutation_kick_rad_s: 0.0,
            initial_tilt_deg: 0.0,
            rotor_offset_along_spin_m: 0.0,
            housing_offset_along_normal_m: 0.0,
            outer_friction_n_m: 0.0,
            inner_friction_n_m: 0.0,
            spin_servo_kv_n_m_s_rad: None,
            spin_motor: SpinMotorKind::Servo,
            spin_motor_breakdown_torque_n_m: 0.01,
            spin_motor_breakdown_slip: 0.25,
        }
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "scenario".into(),
            description: String::new(),
            sim: Sim::default(),
            correction: Correction::default(),
            sensor: Sensor::default(),
            motion: Motion::default(),
            vehicle: Vehicle::default(),
            gyro: Gyro::default(),
            instrument: None,
            tables: Default::default(),
        }
    }
}

impl Default for Sim {
    fn default() -> Self {
        Sim {
            duration_s: 300.0,
            timestep_s: 0.002,
            integrator: Integrator::Rk4,
            record_hz: 50.0,
            transform_hz: 25.0,
            settle_s: 30.0,
            max_tilt_deg: 10.0,
            model_path: None,
        }
    }
}

impl Default for Correction {
    fn default() -> Self {
        Correction {
            mode: Mode::Positional,
            epsilon_per_s: 0.1,
            integral_gain: IntegralGain::Named(SchulerTag::Schuler),
            latitude_compensation: false,
            sample_hz: None,
            max_torque_n_m: None,
        }
    }
}

impl Default for Sensor {
    fn default() -> Self {
        Sensor {
            kind: SensorKind::Ideal,
            bias_deg: 0.0,
            noise_deg_rms: 0.0,
            resolution_deg: 0.0,
            seed: 0,
        }
    }
}

impl Default for Motion {
    fn default() -> Self {
        Motion {
            pitch_amplitude_deg: crate::base::units::deg(0.05),
            roll_amplitude_deg: crate::base::units::deg(0.05),
            frequency_rad_s: 1.0,
            roll_phase_deg: 0.0,
            offset_m: 2.0,
            heading_deg: 0.0,
            heave_amplitude_m: 0.0,
            heave_phase_deg: 0.0,
            harmonics: Vec::new(),
            file: None,
            spectrum: None,
            seed: 1,
            recorded: None,
            source: MotionSource::Prescribed,
            inputs_at: InputsAt::End,
        }
    }
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle {
            speed_m_s: 0.0,
            latitude_deg: 0.0,
            earth_rotation: false,
            profile: Vec::new(),
            turn_ramp_s: DEFAULT_TURN_RAMP_S,
            bank: BankMode::default(),
        }
    }
}

/// Built-in scenario files, embedded so `rig run --mode …` works from any directory.
pub const BUILTIN: &[(&str, &str)] = &[
    ("paper-positional-phase0", include_str!("../../scenarios/paper-positional-phase0.toml")),
    ("paper-positional-phase90", include_str!("../../scenarios/paper-positional-phase90.toml")),
    ("paper-integral", include_str!("../../scenarios/paper-integral.toml")),
    (
        "paper-integral-positional-phase90",
        include_str!("../../scenarios/paper-integral-positional-phase90.toml"),
    ),
];

/// The paper's scenario for a correction mode (`rig run --mode`).
pub fn builtin_for_mode(mode: Mode) -> Result<(&'static str, &'static str), RigError> {
    let name = match mode {
        Mode::Positional | Mode::None => "paper-positional-phase0",
        Mode::IntegralPositional => "paper-integral-positional-phase90",
        Mode::Integral => "paper-integral",
    };
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .copied()
        .ok_or_else(|| RigError::input(format!("no built-in scenario named {name}")))
}

/// The paper's scenario for a mode name (`rig run --mode`), with overrides, and its origin
/// for messages. `none` runs the positional case's deck with the correction off, named
/// `paper-none-phase0` so it does not overwrite the positional results.
pub fn paper_scenario(mode_name: &str, sets: &[String]) -> Result<(Scenario, String), RigError> {
    let mode = Mode::parse(mode_name).ok_or_else(|| {
        let allowed: Vec<&str> = Mode::ALL.iter().map(|m| m.as_str()).collect();
        RigError::input(format!(
            "--mode {mode_name:?}: unknown mode (allowed: {})",
            allowed.join(" | ")
        ))
    })?;
    let (name, text) = builtin_for_mode(mode)?;
    let origin = format!("built-in scenario {name}");
    let mut pre = Vec::new();
    if mode == Mode::None {
        pre = vec!["correction.mode=none".to_string(), "name=paper-none-phase0".to_string()];
    }
    pre.extend_from_slice(sets);
    Ok((Scenario::from_toml(text, &origin, &pre)?, origin))
}

impl Scenario {
    /// Reads, overrides and validates a scenario file.
    pub fn load(path: &Path, sets: &[String]) -> Result<Scenario, RigError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            RigError::input(format!("{}: cannot read scenario: {e}", path.display()))
        })?;
        let mut s = Scenario::from_toml(&text, &path.display().to_string(), sets)?;
        s.resolve_model_path(path, sets);
        Ok(s)
    }

    /// A relative `sim.model_path` written in the scenario file `path` is relative to the
    /// file's directory; one given with `--set` (in `sets`) is relative to the working
    /// directory, like any command-line argument.
    pub fn resolve_model_path(&mut self, path: &Path, sets: &[String]) {
        if let Some(model) = self.sim.model_path.as_mut()
            && set_for_path(sets, "sim.model_path").is_none()
            && Path::new(model.as_str()).is_relative()
        {
            let dir = path.parent().unwrap_or(Path::new(""));
            *model = dir.join(model.as_str()).display().to_string();
        }
    }

    /// Parses TOML text (`origin` names it in messages), applies `--set` overrides, validates.
    pub fn from_toml(text: &str, origin: &str, sets: &[String]) -> Result<Scenario, RigError> {
        let mut doc: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| RigError::input(toml_syntax_message(origin, text, &e)))?;
        for set in sets {
            apply_set(&mut doc, set).map_err(|e| with_origin(origin, e))?;
        }
        check_motion_form(&doc).map_err(|e| RigError::input(format!("{origin}: {e}")))?;
        // Every top-level key that is not the scenario's own is an instrument's table, read by
        // its instrument (Scenario::tables).
        let tables: std::collections::BTreeMap<String, toml::Value> = doc
            .keys()
            .filter(|k| !KEYS.contains(&k.as_str()))
            .cloned()
            .collect::<Vec<_>>()
            .into_iter()
            .filter_map(|k| doc.remove(&k).map(|v| (k, v)))
            .collect();
        // The document is kept to quote the offending value in a message.
        let kept = doc.clone();
        let scenario: Scenario = serde_path_to_error::deserialize(toml::Value::Table(doc))
            .map_err(|e| {
                let path = e.path().to_string();
                let inner = e.into_inner();
                let from_set = set_for_path(sets, &path)
                    .map(|s| format!(" (from --set {s:?})"))
                    .unwrap_or_default();
                let value = value_at(&kept, &path).map(|v| format!(" = {v}")).unwrap_or_default();
                RigError::input(format!(
                    "{origin}: key {path}{value}{from_set}: {}",
                    plain_message(&path, inner.message().trim())
                ))
            })?;
        let mut scenario = scenario;
        scenario.tables = tables;
        scenario.validate().map_err(|e| {
            RigError::input(format!(
                "{origin}: {}",
                crate::config::messages::with_set_note(e, sets)
            ))
        })?;
        scenario.load_motion_file(origin).map_err(|e| RigError::input(format!("{origin}: {e}")))?;
        Ok(scenario)
    }

    /// Reads `motion.file`, relative to the directory of the scenario file `origin` (the
    /// working directory when `origin` is not a file), into `motion.recorded`.
    fn load_motion_file(&mut self, origin: &str) -> Result<(), String> {
        let Some(file) = &self.motion.file else {
            return Ok(());
        };
        if file.is_empty() || file.contains('\0') {
            return Err(format!(
                "motion.file = {file:?} must be a non-empty file path without NUL characters"
            ));
        }
        let origin = Path::new(origin);
        let base =
            if origin.is_file() { origin.parent().unwrap_or(Path::new("")) } else { Path::new("") };
        let rec =
            crate::config::motion_file::RecordedMotion::load(&base.join(file), self.sim.duration_s)
                .map_err(|e| format!("motion.file = {file:?}: {e}"))?;
        if rec.heading_deg.is_some() {
            if self.motion.heading_deg != 0.0 {
                return Err(format!(
                    "motion.heading_deg = {} and the heading_deg column of motion.file = {file:?}: give the heading once",
                    self.motion.heading_deg
                ));
            }
            let v = &self.vehicle;
            if v.speed_m_s != 0.0 || !v.profile.is_empty() {
                return Err(format!(
                    "motion.file = {file:?} has a heading_deg column: a recorded heading turns the deck in place and \
                     needs vehicle.speed_m_s = 0 and no vehicle.profile (a vehicle that turns along its track: \
                     vehicle.profile with turn_rate_deg_s)"
                ));
            }
        }
        self.motion.recorded = Some(std::sync::Arc::new(rec));
        Ok(())
    }
}

impl Correction {
    /// (ε, κ): the law's specific gains ε = k/H (1/s) and κ = k_i/H (1/s²) — positional κ = 0,
    /// integral ε = 0, integral-positional both, none neither (docs/physics.md#the-correction-loop).
    pub fn specific_gains(&self) -> (f64, f64) {
        match self.mode {
            Mode::None => (0.0, 0.0),
            Mode::Positional => (self.epsilon_per_s, 0.0),
            Mode::IntegralPositional => (self.epsilon_per_s, self.integral_gain.per_s2()),
            Mode::Integral => (0.0, self.integral_gain.per_s2()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::validate::check_name;

    fn load(text: &str, sets: &[&str]) -> Result<Scenario, RigError> {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_toml(text, "test.toml", &sets)
    }

    /// An empty file is the documented defaults; `--set` reaches nested keys and takes TOML
    /// values, a bare word as a string.
    #[test]
    fn defaults_and_overrides() {
        assert_eq!(load("", &[]).unwrap(), Scenario::default());
        let s = load(
            "",
            &["motion.roll_phase_deg=90", "sensor.kind=pendulum", "correction.integral_gain=2e-6"],
        )
        .unwrap();
        assert_eq!(s.motion.roll_phase_deg, 90.0);
        assert_eq!(s.sensor.kind, SensorKind::Pendulum);
        assert_eq!(s.correction.integral_gain, IntegralGain::PerS2(2e-6));
    }

    /// Bad input names the origin, the key and the allowed range.
    #[test]
    fn messages_name_key_and_range() {
        let e = load("[vehicle]\nlatitude_deg = 95\n", &[]).unwrap_err().to_string();
        assert!(
            e.contains("test.toml")
                && e.contains("vehicle.latitude_deg = 95")
                && e.contains("[-90, 90]"),
            "{e}"
        );
        let e = load("", &["motion.pitch_amplitude_deg=85"]).unwrap_err().to_string();
        assert!(e.contains("motion.pitch_amplitude_deg") && e.contains("[0, 80)"), "{e}");
        let e = load("[sim]\nduration = 3\n", &[]).unwrap_err().to_string();
        assert!(e.contains("duration"), "unknown key named: {e}");
        let e = load("[sim\n", &[]).unwrap_err().to_string();
        assert!(e.contains("test.toml:1:"), "line of a syntax error: {e}");
        for bad in ["noequals", "=3", "a..b=1", "sim.duration_s="] {
            assert!(load("", &[bad]).is_err(), "{bad}");
        }
    }

    /// The timestep bound counts only the rates the law uses: ε is no mode of the integral
    /// loop (k = 0), so a large epsilon_per_s does not reject it; the positional loop is bound.
    #[test]
    fn timestep_bound_counts_the_laws_own_rates() {
        let integral =
            load("", &["correction.mode=integral", "correction.epsilon_per_s=300"]).unwrap();
        assert!(integral.check_timestep(&[]).is_ok());
        let positional = load("", &["correction.epsilon_per_s=300"]).unwrap();
        let e = positional.check_timestep(&[]).unwrap_err();
        assert!(e.contains("correction.epsilon_per_s") && e.contains("sim.timestep_s"), "{e}");
    }

    /// The name is a safe file stem.
    #[test]
    fn names_are_file_stems() {
        for ok in ["paper-integral", "a.b_c-1"] {
            assert!(check_name(ok).is_ok(), "{ok}");
        }
        for bad in ["", ".hidden", "a/b", "a b", &"x".repeat(101)] {
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn numbers_in_messages_are_compact() {
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(-2.5e-9), "-2.5e-9");
        assert_eq!(num(1.23456789e8), "1.23456789e8");
        assert_eq!(num(0.002), "0.002");
        assert_eq!(num(2500.0), "2500");
        assert_eq!(num(2.8648), "2.8648");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::INFINITY), "inf");
        assert_eq!(fixed(1.251, 4), "1.2510");
        assert_eq!(fixed(3.00004e20, 4), "3.0000e20");
    }

    /// A huge value gives a one-line message, not a number of 300 digits.
    #[test]
    fn a_huge_value_gives_a_short_message() {
        let e = load("[sim]\nduration_s = 1e300\n", &[]).unwrap_err().to_string();
        assert!(e.contains("sim.duration_s × sim.record_hz = 1e300 × 50"), "{e}");
        assert!(e.len() < 300, "{} characters: {e}", e.len());
        let e = load("[sim]\ntimestep_s = 1e300\n", &[]).unwrap_err().to_string();
        assert!(e.contains("sim.timestep_s = 1e300 exceeds sim.duration_s = 300"), "{e}");
        let e = Scenario::default().check_timestep(&[("rotor's nutation ω_n", 1e300)]).unwrap_err();
        assert!(e.contains("ω_n = 1.0000e300 rad/s: ω·dt = 2.0000e297 exceeds 0.5"), "{e}");
    }
}
