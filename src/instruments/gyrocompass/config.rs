//! The gyro-compass's own scenario table (`[compass]`): its design and initial state, read and
//! checked here (the registry hands the table over, `Instrument::check_table`) and written back
//! without the keys at their defaults, so a compass scenario written before a key existed keeps
//! its hash.

use crate::base::error::RigError;
use crate::config::messages::{num, plain_message, value_at};
use crate::config::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// The table's name in a scenario.
pub const TABLE: &str = "compass";

/// The instrument's name: `instrument = "gyrocompass"`, `--instrument gyrocompass`.
pub const NAME: &str = "gyrocompass";

/// The gyro-compass's design and initial state (`[compass]`). The design fixes the pendulous
/// moment P and the damping torque D from the model's angular momentum H
/// (docs/gyrocompass.md#the-design): the undamped period is `design_period_s` at
/// `design_latitude_deg`, the damping ratio there `damping_ratio`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Compass {
    /// Latitude at which the design holds (deg, default 45).
    pub design_latitude_deg: f64,
    /// Undamped period at the design latitude by the classic formula (s); default (none) the
    /// Schuler period 2π·√(R/g) = 5063.5 s (84.4 min): a Schuler-tuned compass.
    pub design_period_s: Option<f64>,
    /// Damping ratio ζ at the design latitude (default 0.33: each swing 0.33 of the one
    /// before, the classic 3:1); 0 is the undamped compass.
    pub damping_ratio: f64,
    /// The liquid's viscous drag on the sphere turning in its case (N·m·s/rad, about each
    /// axis); default the model's ball-joint damping (3e-4 in models/gyrocompass.xml). It
    /// damps the nutation at c·(A + C)/(2·A·C), which the damping torque alone makes grow at
    /// ≈ D/(2H) (docs/gyrocompass.md#inertia-and-drag).
    pub sphere_damping_n_m_s_rad: Option<f64>,
    /// The spin axis' azimuth East of true North at t = 0 (deg, default 0).
    pub initial_azimuth_deg: f64,
    /// The spin axis' elevation above the level plane at t = 0 (deg, default 0).
    pub initial_tilt_deg: f64,
    /// How the compass seeks the meridian (default `pendulous`, the bottom-heavy sphere);
    /// `electric`: a balanced sphere whose pendulous and damping torques a torquer makes from
    /// a level sensor (docs/gyrocompass.md#the-compensated-design).
    #[serde(skip_serializing_if = "CompassDesign::is_pendulous")]
    pub design: CompassDesign,
    /// The electric design's level filter: the first-order time constant of the apparent
    /// tilt the torquer uses (s, default 60, long against the sea's 6–15 s; at least 1).
    /// The pendulous design has no filter and does not read it.
    #[serde(skip_serializing_if = "is_default_filter")]
    pub level_filter_s: f64,
    /// The twin-gyro design's linkage spring: its stiffness on the scissor angle ε, each
    /// rotor's turn about the sphere's vertical from ±α (N·m/rad, default the model's fixed
    /// tendon "linkage": 0.5 in models/gyrocompass_twin.xml). It sets the linkage's own mode
    /// (≈ √(P·K)/(2·H·sin α), a 117-s period by default) and the residual rolling error
    /// (∝ K): docs/gyrocompass.md#the-twin-gyro-compass. The other designs do not read it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linkage_stiffness_n_m_rad: Option<f64>,
    /// The twin-gyro design's linkage dashpot on the scissor angle (N·m·s/rad, default the
    /// model's tendon damping: 4): it damps the linkage's own mode (ζ 0.22 by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linkage_damping_n_m_s_rad: Option<f64>,
    /// The twin-gyro design's scissor angle at t = 0 (deg, default its rest under the Earth's
    /// rate about the sphere's North axis, where the linkage stays still): another angle
    /// releases the linkage's own mode, which the summary then fits (`linkage.period_s`,
    /// `linkage.damping_ratio`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_scissor_deg: Option<f64>,
}

/// The written-back scenario leaves the electric design's keys out at their defaults, so a
/// compass scenario written before they existed keeps its hash.
fn is_default_filter(v: &f64) -> bool {
    *v == DEFAULT_LEVEL_FILTER_S
}

impl CompassDesign {
    pub fn is_pendulous(&self) -> bool {
        *self == CompassDesign::Pendulous
    }

    /// The name in a scenario (`compass.design`).
    pub fn as_str(&self) -> &'static str {
        match self {
            CompassDesign::Pendulous => "pendulous",
            CompassDesign::Electric => "electric",
            CompassDesign::TwinGyro => "twin-gyro",
        }
    }
}

/// How the compass makes its pendulous torque (docs/gyrocompass.md).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CompassDesign {
    /// The bottom-heavy gyro-sphere: P = m·g·l from its centre of mass below the joint.
    #[default]
    Pendulous,
    /// The electrically controlled compass: the sphere balanced (l = 0), the torques −P·θ_f
    /// about the horizontal axis across the spin axis and −D·θ_f about the vertical from the
    /// level sensor's apparent tilt θ_f, low-pass filtered.
    Electric,
    /// The twin-gyro compass (the Anschütz design): the bottom-heavy sphere with two rotors
    /// at ±α from its North axis, linked to turn equally and oppositely against a spring
    /// (models/gyrocompass_twin.xml), which makes it stiff about its North–South axis too.
    TwinGyro,
}

/// The electric design's level filter by default (s).
pub const DEFAULT_LEVEL_FILTER_S: f64 = 60.0;

impl Default for Compass {
    fn default() -> Self {
        Compass {
            design_latitude_deg: 45.0,
            design_period_s: None,
            damping_ratio: 0.33,
            sphere_damping_n_m_s_rad: None,
            initial_azimuth_deg: 0.0,
            initial_tilt_deg: 0.0,
            design: CompassDesign::Pendulous,
            level_filter_s: DEFAULT_LEVEL_FILTER_S,
            linkage_stiffness_n_m_rad: None,
            linkage_damping_n_m_s_rad: None,
            initial_scissor_deg: None,
        }
    }
}

impl Compass {
    pub fn is_default(&self) -> bool {
        *self == Compass::default()
    }

    /// The undamped period the design is tuned to (s): `design_period_s`, else Schuler's.
    pub fn period_s(&self) -> f64 {
        self.design_period_s.unwrap_or_else(crate::base::units::schuler_period_s)
    }

    /// Checks every key against its range; the message names key, value and range.
    pub fn validate(&self) -> Result<(), String> {
        // |φ| ≤ 80°: the design sets P through cos φ, and the pole has no meridian to seek.
        within("design_latitude_deg", self.design_latitude_deg, -80.0, 80.0)?;
        if let Some(t) = self.design_period_s {
            within("design_period_s", t, 10.0, 1e6)?;
        }
        within("damping_ratio", self.damping_ratio, 0.0, 0.95)?;
        if let Some(v) = self.sphere_damping_n_m_s_rad {
            within("sphere_damping_n_m_s_rad", v, 0.0, 100.0)?;
        }
        within("initial_azimuth_deg", self.initial_azimuth_deg, -60.0, 60.0)?;
        within("initial_tilt_deg", self.initial_tilt_deg, -10.0, 10.0)?;
        // At least 1 s: the torques are held over each step, and an unfiltered (or barely
        // filtered) tilt held so lags the nutation by half a step, which pumps it; up to an
        // hour: a longer filter than that is no longer short against the swing.
        within("level_filter_s", self.level_filter_s, 1.0, 3600.0)?;
        // A spring too weak lets the Earth's rate close the scissor far (ε_s = 2·H·sin α·ω_N/K:
        // 0.03 rad at 0.01 N·m/rad); one too stiff brings the linkage's own mode up to the sea's
        // periods, where it no longer holds the sphere (docs/gyrocompass.md#the-twin-gyro-compass).
        if let Some(k) = self.linkage_stiffness_n_m_rad {
            within("linkage_stiffness_n_m_rad", k, 0.01, 100.0)?;
        }
        if let Some(b) = self.linkage_damping_n_m_s_rad {
            within("linkage_damping_n_m_s_rad", b, 0.0, 100.0)?;
        }
        if let Some(e) = self.initial_scissor_deg {
            within("initial_scissor_deg", e, -5.0, 5.0)?;
        }
        let linkage_keys = [
            ("linkage_stiffness_n_m_rad", self.linkage_stiffness_n_m_rad),
            ("linkage_damping_n_m_s_rad", self.linkage_damping_n_m_s_rad),
            ("initial_scissor_deg", self.initial_scissor_deg),
        ];
        if let Some((key, _)) = linkage_keys.iter().find(|(_, v)| v.is_some() && !self.is_twin()) {
            return Err(format!(
                "compass.{key} is the twin-gyro linkage's; compass.design = \"{}\" has none (use compass.design = \"twin-gyro\")",
                self.design.as_str()
            ));
        }
        Ok(())
    }

    /// The level filter's time constant (s) when the design is electric, else `None`.
    pub fn electric_filter_s(&self) -> Option<f64> {
        (self.design == CompassDesign::Electric).then_some(self.level_filter_s)
    }

    /// Whether the design is the twin-gyro compass.
    pub fn is_twin(&self) -> bool {
        self.design == CompassDesign::TwinGyro
    }
}

/// `compass.KEY = v` within [lo, hi], else a message naming key, value and range.
fn within(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("compass.{key} = {} is out of range [{}, {}]", num(v), num(lo), num(hi)))
    }
}

impl Compass {
    /// `[compass]` as the scenario gave it, read and checked: bad input names the key
    /// (`compass.KEY`), the value and the allowed range.
    pub fn read(table: &toml::Value) -> Result<Compass, String> {
        let c: Compass = serde_path_to_error::deserialize(table.clone()).map_err(|e| {
            let path = format!("{TABLE}.{}", e.path());
            let shown = table
                .as_table()
                .and_then(|t| value_at(t, &e.path().to_string()))
                .map(|v| format!(" = {v}"))
                .unwrap_or_default();
            format!("key {path}{shown}: {}", plain_message(&path, e.inner().message().trim()))
        })?;
        c.validate()?;
        Ok(c)
    }

    /// The table written back: `None` when every key is at its default.
    pub fn canonical(&self) -> Option<toml::Value> {
        (!self.is_default()).then(|| toml::Value::try_from(self).expect("the table serialises"))
    }

    /// The scenario's compass (its `[compass]` table, defaults where it has none).
    pub fn of(s: &Scenario) -> Result<Compass, RigError> {
        match s.tables.get(TABLE) {
            None => Ok(Compass::default()),
            Some(t) => Compass::read(t).map_err(RigError::input),
        }
    }
}
