//! The plant: the MuJoCo model (configured once at set-up; afterwards only its gravity vector
//! changes, on a moving curved-Earth run) and its data (the mutable state).
//!
//! `Plant::new` loads the MJCF, applies the scenario's instrument parameters and offset, and
//! resolves every name once; the hot loop then touches only indices.

//!
//! One concept per file: this one the plant and its stepping; [`super::engine`] how it is built
//! and stepped (the rig's and the benchmark's configurations); [`super::ids`] the names
//! resolved; [`super::contract`] the model contract checked; [`super::configure`] the scenario's
//! parameters applied to the model.

use crate::base::error::RigError;
use crate::config::resolve::PlantInputs;
use crate::instruments::directional_gyro::theory::analytic::Instrument;
use crate::motion::{self, DeckMotion, DeckState, N_DECK};
use crate::physics::deck_drive::{DECK_PD_BANDWIDTH_RAD_S, DeckDrive};
use crate::physics::model::load_model;
use crate::physics::positions_ahead::PositionsAhead;
use mujoco_rs::prelude::*;
use nalgebra::{Rotation3, Vector3};

pub use super::engine::Engine;
pub use super::ids::Ids;
use super::ids::resolve;

/// The built-in model, `models/directional_gyro.xml`, embedded in the binary.
pub const BUILTIN_MODEL: &str = include_str!("../../../../models/directional_gyro.xml");
/// Display name of the built-in model in messages.
pub const BUILTIN_MODEL_NAME: &str = "models/directional_gyro.xml";
/// The built-in model's name (crate::config::builtin::MODELS): what `sim.model_path` is by
/// default.
pub const BUILTIN_MODEL_PATH: &str = "builtin:directional_gyro";

/// Instrument parameters as the rig uses them (after scenario overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroParams {
    pub rotor_speed_rad_s: f64,
    /// Rotor inertia about the spin axis (kg·m²).
    pub rotor_spin_inertia_kg_m2: f64,
    /// H = J·Ω (N·m·s).
    pub h_n_m_s: f64,
    /// Inertia about the inner axis of housing + rotor + pendulum, at zero gimbal angles.
    pub inner_inertia_kg_m2: f64,
    /// Inertia about the outer axis of outer gimbal + housing + rotor + pendulum.
    pub outer_inertia_kg_m2: f64,
    /// The outer gimbal's own part of it (kg·m²).
    pub outer_gimbal_inertia_kg_m2: f64,
    /// Nutation frequency H/√(I_inner·I_outer) (rad/s).
    pub nutation_rad_s: f64,
    /// Housing inertia about the spin axis (kg·m²): what the roll swings about H.
    pub housing_spin_inertia_kg_m2: f64,
    pub outer_damping_n_m_s_rad: f64,
    pub inner_damping_n_m_s_rad: f64,
    pub pendulum_length_m: f64,
    pub pendulum_mass_kg: f64,
    /// Pendulum natural frequency √(m·g·l/I_pivot) (rad/s).
    pub pendulum_freq_rad_s: f64,
    pub pendulum_damping_ratio: f64,
    /// Spin servo's velocity gain kv = gain·gear² (N·m·s/rad).
    pub spin_servo_kv_n_m_s_rad: f64,
}

/// MuJoCo model + data of the rig, with resolved indices and the instrument's parameters.
pub struct Plant {
    pub data: MjData<Box<MjModel>>,
    /// The whole model as loaded (display geoms included) with the same scenario parameters:
    /// what the recording draws. `None` when it is the stepped model itself.
    display: Option<Box<MjModel>>,
    pub engine: Engine,
    pub ids: Ids,
    pub gyro: GyroParams,
    /// The deck chain, driven exactly (`crate::physics::deck_drive`).
    pub deck: DeckDrive,
    pub timestep_s: f64,
    /// Initial housing rate about the inner axis (rad/s), from the scenario.
    nutation_kick_rad_s: f64,
    /// Initial elevation of H (rad), from the scenario.
    initial_tilt_rad: f64,
    /// The position stage an observation took at the current state, for the next step.
    positions: PositionsAhead,
}

impl Plant {
    /// Loads the model and applies the instrument's parameters (`inputs`, from
    /// [`crate::config::resolve::Resolved::plant`]), for the rig's [`Engine::LEAN`].
    pub fn new(inputs: &PlantInputs) -> Result<Plant, RigError> {
        Self::with_engine(inputs, Engine::LEAN)
    }

    /// Loads the model and applies the instrument's parameters, for an engine configuration.
    pub fn with_engine(inputs: &PlantInputs, engine: Engine) -> Result<Plant, RigError> {
        let path = inputs.model_path.as_deref();
        let origin = path.unwrap_or(BUILTIN_MODEL_NAME).to_string();
        let model = load_model(path.unwrap_or(BUILTIN_MODEL_PATH))
            .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
        // A model wired otherwise than the rig assumes would run and give wrong numbers.
        let problems = Self::contract_problems(&model);
        if !problems.is_empty() {
            return Err(RigError::input(format!(
                "model {origin} does not meet the rig's contract (docs/model.md; `rig check --model` lists it):\n  - {}",
                problems.join("\n  - ")
            )));
        }
        let mut model = Box::new(model);
        let ids = resolve(&model, &origin)?;
        let gyro = Self::configure(&mut model, &ids, inputs, &origin)?;
        let (mut model, display) = if engine.display_geoms {
            (model, None)
        } else {
            let mut lean = Box::new(Self::without_display_geoms(inputs, &origin)?);
            let lean_ids = resolve(&lean, &origin)?;
            if lean_ids != ids || lean.ffi().nbody != model.ffi().nbody {
                return Err(RigError::input(format!(
                    "model {origin}: removing the display geoms renumbered the rig's bodies, joints or sensors"
                )));
            }
            Self::configure(&mut lean, &lean_ids, inputs, &origin)?;
            (lean, Some(model))
        };
        if !engine.sensor_stage {
            crate::physics::stages::disable_sensor_stage(&mut model);
        }
        // The timestep must resolve the model's fastest modes (scenario::MAX_OMEGA_DT).
        let spin_gear = model.actuator_gear()[ids.spin_act][0];
        let spin_servo = model.actuator_gainprm()[ids.spin_act][0] * spin_gear * spin_gear
            / gyro.rotor_spin_inertia_kg_m2;
        if engine.timestep_bound {
            inputs
                .timestep_bound
                .check(&[
                    ("rotor's nutation ω_n", gyro.nutation_rad_s),
                    ("pendulum's frequency ω_p", gyro.pendulum_freq_rad_s),
                    ("spin servo's rate kv/J", spin_servo),
                    ("deck drive's PD bandwidth", DECK_PD_BANDWIDTH_RAD_S),
                ])
                .map_err(RigError::input)?;
        }
        let deck = DeckDrive::new(&model, ids.deck_qpos, ids.deck_dof, ids.deck_act)
            .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
        let timestep_s = model.opt().timestep;
        let data = MjData::new(model);
        Ok(Plant {
            data,
            display,
            engine,
            ids,
            gyro,
            deck,
            timestep_s,
            nutation_kick_rad_s: inputs.gyro.nutation_kick_rad_s,
            initial_tilt_rad: crate::base::units::rad(inputs.gyro.initial_tilt_deg),
            positions: PositionsAhead::new(),
        })
    }

    /// The instrument's parameters the closed forms use ([`Instrument`]), as simulated.
    pub fn instrument(&self) -> Instrument {
        let g = &self.gyro;
        let mass = |body: usize| self.model().body_mass()[body];
        Instrument {
            h_n_m_s: g.h_n_m_s,
            housing_spin_inertia_kg_m2: g.housing_spin_inertia_kg_m2,
            rotor_spin_inertia_kg_m2: g.rotor_spin_inertia_kg_m2,
            spin_servo_kv_n_m_s_rad: g.spin_servo_kv_n_m_s_rad,
            pendulum_mass_kg: g.pendulum_mass_kg,
            pendulum_length_m: g.pendulum_length_m,
            inner_damping_n_m_s_rad: g.inner_damping_n_m_s_rad,
            outer_damping_n_m_s_rad: g.outer_damping_n_m_s_rad,
            inner_inertia_kg_m2: g.inner_inertia_kg_m2,
            outer_inertia_kg_m2: g.outer_inertia_kg_m2,
            outer_gimbal_inertia_kg_m2: g.outer_gimbal_inertia_kg_m2,
            pendulum_freq_rad_s: g.pendulum_freq_rad_s,
            pendulum_damping_ratio: g.pendulum_damping_ratio,
            rotor_mass_kg: mass(self.ids.rotor_body),
            housing_mass_kg: mass(self.ids.housing_body),
        }
    }

    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The model the recording draws: the whole MJCF, display geoms included, configured like
    /// the stepped model (bodies have the same indices in both).
    pub fn display_model(&self) -> &MjModel {
        self.display.as_deref().unwrap_or_else(|| self.data.model())
    }

    /// `mj_forward` with MuJoCo's sensor stage on, whatever the engine: fills `sensordata` for
    /// the current state (validation of the rig's own sensor reading). Leaves qpos and qvel
    /// untouched.
    pub fn forward_with_sensors(&mut self) {
        use mujoco_rs::mujoco_c::mjtDisableBit::mjDSBL_SENSOR;
        let flags = self.data.model().opt().disableflags;
        self.data.model_opt_mut().disableflags = flags & !(mjDSBL_SENSOR as i32);
        self.data.forward();
        self.data.model_opt_mut().disableflags = flags;
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.data.time()
    }

    /// Places the deck on its trajectory at t = 0 and the gimbals so that H points North,
    /// elevated by `gyro.initial_tilt_deg` (level by default), with no inertial angular velocity
    /// across H (no initial nutation); spins the rotor. At t = 0 the world is the level frame.
    pub fn reset(&mut self, motion: &DeckMotion) {
        self.data.reset();
        let deck = motion.joints(0.0);
        let ids = self.ids.clone();
        self.deck.place(&mut self.data, &deck);
        let r_deck =
            motion::deck_rotation(deck.q[motion::YAW], deck.q[motion::PITCH], deck.q[motion::ROLL]);
        let w_deck = motion::deck_angular_velocity(&deck.q, &deck.qd);
        // Target H in the deck frame; housing y = Rz(q_o)·Rx(q_i)·ŷ = (−sin q_o cos q_i, cos q_o cos q_i, sin q_i).
        let (sb, cb) = self.initial_tilt_rad.sin_cos();
        let h = Vector3::new(0.0, cb, sb);
        let v = r_deck.inverse() * h;
        let q_i = v.z.clamp(-1.0, 1.0).asin();
        let q_o = (-v.x).atan2(v.y);
        // Gimbal rates that cancel the deck's angular velocity across H:
        // e1 = inner axis (⟂ H), e2 = H × e1; ω·e1 = 0, ω·e2 = 0.
        let r_outer = r_deck * Rotation3::from_axis_angle(&Vector3::z_axis(), q_o);
        let z_o = r_outer * Vector3::z();
        let e1 = r_outer * Vector3::x();
        let e2 = h.cross(&e1);
        let qd_o = -w_deck.dot(&e2) / z_o.dot(&e2);
        let qd_i = -w_deck.dot(&e1) + self.nutation_kick_rad_s;
        let spin = self.gyro.rotor_speed_rad_s;
        {
            let qpos = self.data.qpos_mut();
            qpos[ids.outer_qpos] = q_o;
            qpos[ids.inner_qpos] = q_i;
        }
        {
            let qvel = self.data.qvel_mut();
            qvel[ids.outer_dof] = qd_o;
            qvel[ids.inner_dof] = qd_i;
            qvel[ids.spin_dof] = spin;
        }
        self.data.ctrl_mut()[ids.spin_act] = spin;
        self.data.forward();
    }

    /// Writes the deck drive for the step [t, t + dt] from the desired state at mid-step
    /// ([`crate::physics::deck_drive::deck_controls`]).
    #[inline]
    pub fn drive_deck(&mut self, mid: &DeckState, half_dt_s: f64) {
        self.deck.drive(&mut self.data, mid, half_dt_s);
    }

    /// Drives the rotor with an induction motor for the coming step (its curve at the current
    /// spin rate, through the velocity actuator).
    #[inline]
    pub fn drive_spin(
        &mut self,
        motor: &crate::instruments::directional_gyro::physics::spin_drive::InductionMotor,
    ) {
        let u = motor.control(self.data.qvel()[self.ids.spin_dof]);
        self.data.ctrl_mut()[self.ids.spin_act] = u;
    }

    /// Sets the correction torque on the outer axis and the compensation torque on the inner.
    #[inline]
    pub fn set_torques(&mut self, outer_n_m: f64, inner_n_m: f64) {
        let ctrl = self.data.ctrl_mut();
        ctrl[self.ids.correction_act] = outer_n_m;
        ctrl[self.ids.latitude_act] = inner_n_m;
    }

    /// Sets MuJoCo's (uniform) gravity vector, world frame (m/s²).
    #[inline]
    pub fn set_gravity(&mut self, g: &Vector3<f64>) {
        self.data.model_opt_mut().gravity = [g.x, g.y, g.z];
    }

    /// One MuJoCo step (`mj_step`), reusing the position stage of this state when
    /// [`Plant::current_poses`] took it (the same state bit for bit,
    /// `crate::physics::positions_ahead`).
    #[inline]
    pub fn step(&mut self) {
        self.positions.step(&mut self.data);
    }

    /// The bodies' poses (`xpos`, `xmat`) at the current state: MuJoCo's position stage, which
    /// the next [`Plant::step`] then need not compute again. Sensors and dynamics are left as
    /// they were.
    pub fn current_poses(&mut self) {
        self.positions.compute(&mut self.data);
    }

    /// Whether the state is finite and MuJoCo raised no bad-acceleration warning.
    pub fn healthy(&self) -> bool {
        let d = self.data.ffi();
        if d.warning[MjtWarning::mjWARN_BADQACC as usize].number > 0 {
            return false;
        }
        self.data.qpos().iter().all(|v| v.is_finite())
            && self.data.qvel().iter().all(|v| v.is_finite())
    }

    /// Keeps the rotor's spin angle in (−π, π] (the rotor is axisymmetric; this only keeps the
    /// number small for long runs).
    pub fn wrap_spin(&mut self) {
        let i = self.ids.spin_qpos;
        let q = &mut self.data.qpos_mut()[i];
        *q = crate::base::units::wrap_pi(*q);
    }

    /// Deck joint positions.
    pub fn deck_q(&self) -> [f64; N_DECK] {
        self.deck.q(&self.data)
    }
}
