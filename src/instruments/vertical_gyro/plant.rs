//! The vertical gyro's plant: models/vertical_gyro.xml loaded (embedded, or a file), its names
//! resolved once, the deck driven by the shared exact drive, and the erection system closed
//! around the case: the sensor reads the apparent vertical in the case's axes from the current
//! state, the law commands a rate of the spin axis, the two torquers make it.

use crate::base::error::RigError;
use crate::config::limits::MAX_OMEGA_DT;
use crate::config::resolve::Integrator;
use crate::instruments::vertical_gyro::erection::{Erection, Gates, Level, sensed_tilt};
use crate::motion::{self, DeckMotion, DeckState, N_DECK, PITCH, ROLL, YAW};
use crate::physics::deck_drive::{DECK_PD_BANDWIDTH_RAD_S, DeckDrive, deck_addresses};
use crate::physics::model::{inertia_about, load_model};
use crate::physics::positions_ahead::PositionsAhead;
use crate::physics::specific_force::specific_force_at;
use mujoco_rs::prelude::*;
use nalgebra::{Complex, Rotation3, Vector3};

/// The built-in model (`sim.model_path` default): models/vertical_gyro.xml, carried by the
/// binary (`config::builtin`).
pub const BUILTIN_MODEL: &str = "builtin:vertical_gyro";

/// How to load and step the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// An MJCF file instead of the built-in model.
    pub model_path: Option<String>,
    pub timestep_s: f64,
    pub integrator: Integrator,
    /// The gimbal centre above the rolling centre along the deck normal (m).
    pub offset_m: f64,
}

/// Indices into MuJoCo's arrays, resolved by name once.
#[derive(Debug, Clone)]
struct Ids {
    deck_qpos: [usize; N_DECK],
    deck_dof: [usize; N_DECK],
    deck_act: [usize; N_DECK],
    outer_qpos: usize,
    inner_qpos: usize,
    spin_qpos: usize,
    outer_dof: usize,
    inner_dof: usize,
    spin_dof: usize,
    spin_act: usize,
    outer_act: usize,
    inner_act: usize,
    /// The gimbal joints (their axes in the world) and the case's body (its attitude).
    outer_jnt: usize,
    inner_jnt: usize,
    housing_body: usize,
}

/// The instrument as simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub rotor_speed_rad_s: f64,
    /// J, the rotor's inertia about its spin axis (kg·m²), and H = J·Ω (N·m·s).
    pub spin_inertia_kg_m2: f64,
    pub h_n_m_s: f64,
    /// Inertias about the pitch (inner) and roll (outer) gimbal axes (kg·m²).
    pub inner_inertia_kg_m2: f64,
    pub outer_inertia_kg_m2: f64,
    /// Nutation H/√(I_inner·I_outer) (rad/s).
    pub nutation_rad_s: f64,
    /// Viscous damping of the roll (outer) and pitch (inner) gimbal bearings (N·m·s/rad).
    pub outer_damping_n_m_s_rad: f64,
    pub inner_damping_n_m_s_rad: f64,
    /// The spin servo's rate kv/J (rad/s).
    pub spin_servo_rad_s: f64,
}

/// MuJoCo model and data of the vertical gyro.
pub struct VgPlant {
    pub data: MjData<Box<MjModel>>,
    ids: Ids,
    pub params: Params,
    /// The deck chain, driven exactly (`crate::physics::deck_drive`).
    pub deck: DeckDrive,
    /// Gear of the outer and inner torquers (torque = gear·ctrl).
    torquer_gear: (f64, f64),
    pub timestep_s: f64,
    pub offset_m: f64,
    /// The erection sensor's level (its lag's state).
    level: Level,
    /// MuJoCo's position stage of the current state, taken by the erection system for the
    /// case's attitude and reused by the next step.
    positions: PositionsAhead,
}

/// What the erection system saw and did in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Erecting {
    /// The sensed tilt, through the level's lag (rad, case axes).
    pub tilt: Complex<f64>,
    /// The commanded rate of the spin axis (rad/s, case axes).
    pub command: Complex<f64>,
    /// The torquers' torques (N·m) on the outer (roll) and inner (pitch) axes.
    pub torque_n_m: (f64, f64),
    pub gates: Gates,
}

impl VgPlant {
    /// Loads the model, sets timestep, integrator and the gimbal centre's height, and checks
    /// the timestep against the model's fastest modes (ω·dt ≤ the rig's bound).
    pub fn new(s: &Settings) -> Result<VgPlant, RigError> {
        let origin = s.model_path.as_deref().unwrap_or(BUILTIN_MODEL);
        let model =
            load_model(origin).map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
        let mut m = Box::new(model);
        let ids = resolve(&m, origin)?;
        m.opt_mut().timestep = s.timestep_s;
        m.opt_mut().integrator = match s.integrator {
            Integrator::Rk4 => MjtIntegrator::mjINT_RK4 as i32,
            Integrator::Implicit => MjtIntegrator::mjINT_IMPLICIT as i32,
        };
        crate::physics::stages::disable_noop_stages(&mut m);
        crate::physics::stages::disable_sensor_stage(&mut m);
        let instrument = body(&m, "instrument", origin)?;
        m.body_pos_mut()[instrument] = [0.0, 0.0, s.offset_m];
        let params = params(&m, &ids, origin)?;
        let modes = [
            ("nutation ω_n", params.nutation_rad_s),
            ("spin servo's rate kv/J", params.spin_servo_rad_s),
            ("deck drive's PD bandwidth", DECK_PD_BANDWIDTH_RAD_S),
        ];
        let dt = s.timestep_s;
        if let Some((name, w)) = modes.iter().find(|(_, w)| w * dt > MAX_OMEGA_DT) {
            return Err(RigError::input(format!(
                "sim.timestep_s = {dt} is too long for the vertical gyro's {name} ({w:.4} rad/s): ω·dt = {:.3} exceeds {MAX_OMEGA_DT}; use sim.timestep_s ≤ {:.6}",
                w * dt,
                MAX_OMEGA_DT / w
            )));
        }
        let deck = DeckDrive::new(&m, ids.deck_qpos, ids.deck_dof, ids.deck_act)
            .map_err(|e| RigError::input(format!("model {origin}: {e}")))?;
        let torquer_gear =
            (m.actuator_gear()[ids.outer_act][0], m.actuator_gear()[ids.inner_act][0]);
        Ok(VgPlant {
            data: MjData::new(m),
            ids,
            params,
            deck,
            torquer_gear,
            timestep_s: dt,
            offset_m: s.offset_m,
            level: Level::default(),
            positions: PositionsAhead::new(),
        })
    }

    /// Checks the erection system against the model's nutation (bad input otherwise): the
    /// proportional law feeds the nutation at 1/τ, which the bearings must outdamp,
    /// ½·(c_i/I_i + c_o/I_o) > 1/τ (the nutation pair's real part, −½·(c_i/I_i + c_o/I_o) + 1/τ,
    /// docs/vertical-gyro.md#parameters); the relay switches with whatever the sensor reads, so
    /// its level must read the nutation attenuated, ω_n·T ≥ 5 (read directly the relay pumps it:
    /// 6.6e-4 rad off the dead band's edge, tests/vertical_gyro.rs).
    pub fn check_erection(&self, e: &Erection) -> Result<(), RigError> {
        let p = &self.params;
        let decay = 0.5
            * (p.inner_damping_n_m_s_rad / p.inner_inertia_kg_m2
                + p.outer_damping_n_m_s_rad / p.outer_inertia_kg_m2);
        match e.law {
            crate::instruments::vertical_gyro::erection::Law::Proportional => {
                let tau = e.time_constant_s.min(if e.fast_erect_s > 0.0 {
                    e.fast_time_constant_s
                } else {
                    f64::INFINITY
                });
                if 1.0 / tau >= decay {
                    return Err(RigError::input(format!(
                        "vertical: the proportional law's time constant {tau} s feeds the nutation faster than the bearings damp it ({decay:.4} 1/s): use a time constant above {:.2} s (docs/vertical-gyro.md#parameters)",
                        1.0 / decay
                    )));
                }
            }
            crate::instruments::vertical_gyro::erection::Law::ConstantRate => {
                let x = p.nutation_rad_s * e.level_time_constant_s;
                if x < 5.0 {
                    return Err(RigError::input(format!(
                        "vertical.level_time_constant_s = {} is too short for the constant-rate law: its level reads the {:.1} rad/s nutation nearly unattenuated (ω_n·T = {x:.2} < 5) and the relay pumps it; use at least {:.4} s (docs/vertical-gyro.md#the-erection-sensor)",
                        e.level_time_constant_s,
                        p.nutation_rad_s,
                        5.0 / p.nutation_rad_s
                    )));
                }
            }
        }
        Ok(())
    }

    /// Places the deck on its trajectory at t = 0 and the case with its spin axis leaning by
    /// `lean` (level frame: East + i·North, rad of tilt), turning in space only along its spin
    /// axis (no nutation); spins the rotor.
    pub fn reset(&mut self, motion: &DeckMotion, lean: Complex<f64>) {
        self.data.reset();
        self.level = Level::default();
        let deck = motion.joints(0.0);
        let level = motion.level(0.0);
        let ids = self.ids.clone();
        let r_deck = motion::deck_rotation(deck.q[YAW], deck.q[PITCH], deck.q[ROLL]);
        let tilt = lean.norm();
        let horizontal = if tilt > 0.0 { lean * (tilt.sin() / tilt) } else { lean };
        let h_level = Vector3::new(horizontal.re, horizontal.im, tilt.cos());
        let h = level.r_level * h_level;
        let h_d = r_deck.inverse() * h;
        // Case z in the deck frame: Ry(−q_o)·Rx(−q_i)·ẑ = (−cos q_i·sin q_o, sin q_i, cos q_i·cos q_o).
        let q_i = h_d.y.clamp(-1.0, 1.0).asin();
        let q_o = (-h_d.x).atan2(h_d.z);
        let (a_o, a_i) = axes(&r_deck, q_o);
        let w = motion::deck_angular_velocity(&deck.q, &deck.qd);
        // The case's rate across H vanishes: along a_i (⟂ H) and along e2 = H × a_i.
        let e2 = h.cross(&a_i);
        let qd_i = -w.dot(&a_i);
        let qd_o = -w.dot(&e2) / a_o.dot(&e2);
        let spin = self.params.rotor_speed_rad_s;
        self.deck.place(&mut self.data, &deck);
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
        self.set_gravity(&level.gravity_m_s2);
        self.data.forward();
    }

    /// The erection system for the coming step: the sensor's reading of the specific force at
    /// the gimbal centre (from the desired deck state `mid` and MuJoCo's `gravity`) in the
    /// case's current axes, the cut-outs' gates (the heading's rate, the specific force), the
    /// law's command at `t_s`, and the torquers that make it. Held over the step.
    pub fn erect(
        &mut self,
        e: &Erection,
        t_s: f64,
        mid: &DeckState,
        gravity: &Vector3<f64>,
        turn_rate_rad_s: f64,
    ) -> Erecting {
        // The case's attitude and the gimbal axes once per step, from MuJoCo's position stage
        // of this state (which the step then reuses): the sensor and the torquers share them.
        let p = self.poses();
        let (tilt, gates) =
            self.sense_in(&p.r_case, e.level_time_constant_s, mid, gravity, turn_rate_rad_s);
        let command = e.command(t_s, tilt, &gates);
        let torque_n_m = self.torquers(command, &p);
        Erecting { tilt, command, torque_n_m, gates }
    }

    /// The erection sensor for the coming step, as [`VgPlant::erect`] reads it: the sensed tilt
    /// through the level's lag `level_time_constant_s` (rad, case axes), and the cut-outs'
    /// gates.
    pub fn sense(
        &mut self,
        level_time_constant_s: f64,
        mid: &DeckState,
        gravity: &Vector3<f64>,
        turn_rate_rad_s: f64,
    ) -> (Complex<f64>, Gates) {
        // The case's attitude as the built-in erection takes it (MuJoCo's position stage), so a
        // law from outside reads the same tilt bit for bit.
        let r_case = self.poses().r_case;
        self.sense_in(&r_case, level_time_constant_s, mid, gravity, turn_rate_rad_s)
    }

    /// [`VgPlant::sense`] with the case's attitude `r_case` of the current state given.
    fn sense_in(
        &mut self,
        r_case: &Rotation3<f64>,
        level_time_constant_s: f64,
        mid: &DeckState,
        gravity: &Vector3<f64>,
        turn_rate_rad_s: f64,
    ) -> (Complex<f64>, Gates) {
        let f = specific_force_at(mid, gravity, self.offset_m);
        let raw = sensed_tilt(&(r_case.inverse() * f));
        let tilt = self.level.read(raw, self.timestep_s, level_time_constant_s);
        (tilt, Gates::new(turn_rate_rad_s, &f))
    }

    /// Torquer controls that precess the spin axis' tip at `rate` (rad/s, case axes): the world
    /// torque τ = H·(rate_x·x_case + rate_y·y_case) on the case, as the generalized forces of
    /// the two gimbal joints, τ·a_outer and τ·a_inner (a torque's work through each joint's
    /// rotation: the outer one carries H·rate_y·cos q_i, since the roll axis leans by the
    /// pitch gimbal's angle from the case's y axis). Returns their torques (N·m).
    pub fn command_rate(&mut self, rate: Complex<f64>) -> (f64, f64) {
        let p = self.poses();
        self.torquers(rate, &p)
    }

    /// [`VgPlant::command_rate`] from the case's attitude and the gimbal axes `p` of the
    /// current state.
    fn torquers(&mut self, rate: Complex<f64>, p: &Poses) -> (f64, f64) {
        let (a_o, a_i) = (p.outer_axis, p.inner_axis);
        let tau = (p.r_case * Vector3::new(rate.re, rate.im, 0.0)) * self.params.h_n_m_s;
        let (t_o, t_i) = (tau.dot(&a_o), tau.dot(&a_i));
        let ctrl = self.data.ctrl_mut();
        ctrl[self.ids.outer_act] = t_o / self.torquer_gear.0;
        ctrl[self.ids.inner_act] = t_i / self.torquer_gear.1;
        (t_o, t_i)
    }

    /// The case's attitude and the gimbal joints' axes in the world at the current state, from
    /// MuJoCo's position stage (`crate::physics::positions_ahead`: the step that follows reuses
    /// it, so it costs no more than the step's own). The same as [`VgPlant::case_rotation`] and
    /// [`axes`] from the joint angles, to rounding.
    fn poses(&mut self) -> Poses {
        self.positions.compute(&mut self.data);
        let m = self.data.xmat()[self.ids.housing_body];
        let axis = |j: usize| {
            let a = self.data.xaxis()[j];
            Vector3::new(a[0], a[1], a[2])
        };
        Poses {
            // xmat is row-major.
            r_case: Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_row_slice(&m)),
            outer_axis: axis(self.ids.outer_jnt),
            inner_axis: axis(self.ids.inner_jnt),
        }
    }

    /// The case's attitude in the world from the current joint angles:
    /// `R_deck·Ry(−q_o)·Rx(−q_i)` (the joints' axes −bow and −starboard).
    pub fn case_rotation(&self) -> Rotation3<f64> {
        let q = self.data.qpos();
        let d = |k: usize| q[self.ids.deck_qpos[k]];
        motion::deck_rotation(d(YAW), d(PITCH), d(ROLL))
            * Rotation3::from_axis_angle(&Vector3::y_axis(), -q[self.ids.outer_qpos])
            * Rotation3::from_axis_angle(&Vector3::x_axis(), -q[self.ids.inner_qpos])
    }

    /// The indicated pitch and roll (rad): the inner and outer gimbal angles.
    pub fn indicated(&self) -> (f64, f64) {
        let q = self.data.qpos();
        (q[self.ids.inner_qpos], q[self.ids.outer_qpos])
    }

    /// The spin axis' lean in the level frame `level`: its tilt from the vertical (rad) in
    /// the direction it leans (East + i·North), as [`VgPlant::reset`] takes it.
    pub fn lean(&self, level: &motion::Level) -> Complex<f64> {
        let h = level.r_level.inverse() * (self.case_rotation() * Vector3::z());
        let horizontal = Complex::new(h.x, h.y);
        let n = horizontal.norm();
        if n > 0.0 { horizontal * (n.atan2(h.z) / n) } else { horizontal }
    }

    pub fn set_gravity(&mut self, g: &Vector3<f64>) {
        self.data.model_opt_mut().gravity = [g.x, g.y, g.z];
    }

    /// Writes the deck drive for the coming step from the desired mid-step state (the
    /// runner's own drive, for a loop of the caller's).
    pub fn drive_deck(&mut self, mid: &DeckState, half_dt_s: f64) {
        self.deck.drive(&mut self.data, mid, half_dt_s);
    }

    /// One `mj_step`, reusing the position stage [`VgPlant::erect`] took of this state.
    pub fn step(&mut self) {
        self.positions.step(&mut self.data);
    }

    /// Whether the state is finite and MuJoCo raised no bad-acceleration warning.
    pub fn healthy(&self) -> bool {
        crate::physics::stages::healthy(&self.data)
    }

    /// Keeps the rotor's spin angle in (−π, π] (it is axisymmetric).
    pub fn wrap_spin(&mut self) {
        let adr = self.ids.spin_qpos;
        let q = &mut self.data.qpos_mut()[adr];
        *q = crate::base::units::wrap_pi(*q);
    }
}

/// The outer (roll) and inner (pitch) joint axes in the world for the deck's attitude and the
/// outer angle: `R_deck·(−ŷ)` and `R_deck·Ry(−q_o)·(−x̂)`.
fn axes(r_deck: &Rotation3<f64>, q_o: f64) -> (Vector3<f64>, Vector3<f64>) {
    let r_outer = Rotation3::from_axis_angle(&Vector3::y_axis(), -q_o);
    (r_deck * -Vector3::y(), r_deck * (r_outer * -Vector3::x()))
}

/// The case's attitude and the outer (roll) and inner (pitch) joint axes in the world, as
/// MuJoCo's position stage has them ([`VgPlant::poses`]).
struct Poses {
    r_case: Rotation3<f64>,
    outer_axis: Vector3<f64>,
    inner_axis: Vector3<f64>,
}

/// Every breach of the model contract in a loaded MJCF (docs/vertical-gyro.md#the-model): the
/// deck chain, the gimbal and spin joints about their axes, the torquers, the bodies and the
/// rotor's speed; empty when it meets it.
pub fn contract_problems(m: &MjModel) -> Vec<String> {
    let mut out = Vec::new();
    let plain = |e: RigError| match e {
        RigError::Input(m) | RigError::Other(m) | RigError::Controller(m) => m,
    };
    if let Err(e) = resolve(m, "the model") {
        out.push(plain(e));
    }
    for name in ["instrument", "outer_gimbal", "housing", "rotor"] {
        if let Err(e) = body(m, name, "the model") {
            out.push(plain(e));
        }
    }
    if m.name_to_id(MjtObjBase::mjOBJ_NUMERIC, "rotor_speed_rad_s").is_none() {
        out.push("no <numeric name=\"rotor_speed_rad_s\"> (the vertical gyro needs it)".into());
    }
    out.extend(crate::physics::deck_drive::drive_kind_problems(m));
    out
}

fn body(m: &MjModel, name: &str, origin: &str) -> Result<usize, RigError> {
    m.name_to_id(MjtObjBase::mjOBJ_BODY, name).ok_or_else(|| {
        RigError::input(format!(
            "model {origin}: no body named \"{name}\" (the vertical gyro needs it)"
        ))
    })
}

fn resolve(m: &MjModel, origin: &str) -> Result<Ids, RigError> {
    let find = |kind: MjtObjBase, what: &str, name: &str| {
        m.name_to_id(kind, name).ok_or_else(|| {
            RigError::input(format!(
                "model {origin}: no {what} named \"{name}\" (the vertical gyro needs it)"
            ))
        })
    };
    let joint = |n: &str| find(MjtObjBase::mjOBJ_JOINT, "joint", n);
    let act = |n: &str| find(MjtObjBase::mjOBJ_ACTUATOR, "actuator", n);
    let deck = deck_addresses(m).map_err(|(what, name)| {
        RigError::input(format!(
            "model {origin}: no {what} named \"{name}\" (the vertical gyro needs it)"
        ))
    })?;
    let (outer, inner, spin) = (joint("outer")?, joint("inner")?, joint("spin")?);
    let expect = [
        (outer, [0.0, -1.0, 0.0], "outer"),
        (inner, [-1.0, 0.0, 0.0], "inner"),
        (spin, [0.0, 0.0, 1.0], "spin"),
    ];
    for (j, axis, name) in expect {
        let a = m.jnt_axis()[j];
        if m.jnt_type()[j] != MjtJoint::mjJNT_HINGE
            || (0..3).any(|k| (a[k] - axis[k]).abs() > 1e-12)
        {
            return Err(RigError::input(format!(
                "model {origin}: joint \"{name}\" must be a hinge about ({}, {}, {}) of its body (docs/vertical-gyro.md#the-model)",
                axis[0], axis[1], axis[2]
            )));
        }
    }
    Ok(Ids {
        deck_qpos: deck.0,
        deck_dof: deck.1,
        deck_act: deck.2,
        outer_qpos: m.jnt_qposadr()[outer] as usize,
        inner_qpos: m.jnt_qposadr()[inner] as usize,
        spin_qpos: m.jnt_qposadr()[spin] as usize,
        outer_jnt: outer,
        inner_jnt: inner,
        housing_body: body(m, "housing", origin)?,
        outer_dof: m.jnt_dofadr()[outer] as usize,
        inner_dof: m.jnt_dofadr()[inner] as usize,
        spin_dof: m.jnt_dofadr()[spin] as usize,
        spin_act: act("spin_motor")?,
        outer_act: act("outer_torquer")?,
        inner_act: act("inner_torquer")?,
    })
}

/// The rotor speed from the model's numeric, H and the gimbal inertias about their axes
/// (every centre of mass on the gimbal centre), the bearing dampings and the servo's rate.
fn params(m: &MjModel, ids: &Ids, origin: &str) -> Result<Params, RigError> {
    let numeric =
        m.name_to_id(MjtObjBase::mjOBJ_NUMERIC, "rotor_speed_rad_s").ok_or_else(|| {
            RigError::input(format!("model {origin}: no <numeric name=\"rotor_speed_rad_s\">"))
        })?;
    let omega = m.numeric_data()[m.numeric_adr()[numeric] as usize];
    let (outer, housing, rotor) =
        (body(m, "outer_gimbal", origin)?, body(m, "housing", origin)?, body(m, "rotor", origin)?);
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let j = inertia_about(m, rotor, z) + m.dof_armature()[ids.spin_dof];
    let h = j * omega;
    let i_inner =
        inertia_about(m, housing, x) + inertia_about(m, rotor, x) + m.dof_armature()[ids.inner_dof];
    let i_outer = inertia_about(m, outer, y)
        + inertia_about(m, housing, y)
        + inertia_about(m, rotor, y)
        + m.dof_armature()[ids.outer_dof];
    let kv = m.actuator_gainprm()[ids.spin_act][0] * m.actuator_gear()[ids.spin_act][0].powi(2);
    Ok(Params {
        rotor_speed_rad_s: omega,
        spin_inertia_kg_m2: j,
        h_n_m_s: h,
        inner_inertia_kg_m2: i_inner,
        outer_inertia_kg_m2: i_outer,
        nutation_rad_s: h / (i_inner * i_outer).sqrt(),
        outer_damping_n_m_s_rad: m.dof_damping()[ids.outer_dof],
        inner_damping_n_m_s_rad: m.dof_damping()[ids.inner_dof],
        spin_servo_rad_s: kv / j,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The case's attitude and the gimbal axes from MuJoCo's position stage are those of the
    /// joint angles (`R_deck·Ry(−q_o)·Rx(−q_i)`, [`axes`]) to rounding, over deck and gimbal
    /// angles up to ±1 rad; and the step after them is `mj_step`'s, bit for bit.
    #[test]
    fn the_poses_from_mujoco_are_the_joint_angles_rotations() {
        let settings = Settings {
            model_path: None,
            timestep_s: 1.0 / 260.0,
            integrator: Integrator::Rk4,
            offset_m: 0.3,
        };
        let mut p = VgPlant::new(&settings).unwrap();
        let mut plain = VgPlant::new(&settings).unwrap();
        let mut x = 0.37_f64;
        let mut worst = 0.0_f64;
        for _ in 0..200 {
            let mut next = || {
                x = (x * 9.73 + 0.311).fract();
                2.0 * x - 1.0
            };
            let ids = p.ids.clone();
            let angles = [next(), next(), next(), next(), next()];
            for d in [&mut p, &mut plain] {
                let q = d.data.qpos_mut();
                q[ids.deck_qpos[YAW]] = angles[0];
                q[ids.deck_qpos[PITCH]] = angles[1];
                q[ids.deck_qpos[ROLL]] = angles[2];
                q[ids.outer_qpos] = angles[3];
                q[ids.inner_qpos] = angles[4];
            }
            let poses = p.poses();
            let r_deck = motion::deck_rotation(angles[0], angles[1], angles[2]);
            let (a_o, a_i) = axes(&r_deck, angles[3]);
            worst = worst
                .max((poses.r_case.matrix() - p.case_rotation().matrix()).abs().max())
                .max((poses.outer_axis - a_o).abs().max())
                .max((poses.inner_axis - a_i).abs().max());
            p.step();
            plain.data.step();
            let bits = |d: &VgPlant| -> Vec<u64> {
                d.data.qpos().iter().chain(d.data.qvel()).map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(&p), bits(&plain), "the step after the poses is mj_step's");
        }
        // Rounding of two routes through three rotations: measured 6.7e-16 (3 ulp of 1); 3×.
        assert!(worst < 2e-15, "largest difference {worst:e}");
    }
}
