//! Horizon sensors: the tilt `s` of H above the apparent horizontal (docs/conventions.md#the-sensor-reading: the paper's s = β − δ,
//! here δ = −W_N/g is the elevation of the apparent horizon along H, so s = β + W_N/g).
//!
//! Both readings are computed from the plant's **current** state, without MuJoCo's sensor
//! stage (docs/physics.md#integrators-and-timestep):
//! - **ideal**: the elevation of H above the plane normal to the specific force `f = a − g` at
//!   the gimbal centre. The gimbal centre is fixed to the prescribed deck, so its acceleration
//!   `a` follows exactly from the trajectory (`motion::DeckState`); H is the housing's y axis,
//!   posed from the current deck and gimbal joint angles;
//! - **pendulum**: the pendulum hinge's current angle (its axis is −x of the housing, so the
//!   angle is s directly).
//!
//! The MJCF's `accel` and `pendulum_angle` sensors are kept for validation only
//! ([`Sensor::accelerometer_reading`]: the two agree at the same state, see the tests below).

use crate::config::scenario::SensorKind;
use crate::instruments::directional_gyro::physics::plant::Plant;
use crate::motion::{self, DeckState, PITCH, ROLL, YAW};
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};

/// Reads the configured sensor from the plant's current state.
#[derive(Debug, Clone, Copy)]
pub struct Sensor {
    pub kind: SensorKind,
    /// The built-in chain: no fixed rotations, outer axis ẑ, inner axis x̂ — H in the deck frame
    /// is then (−sin q_o cos q_i, cos q_o cos q_i, sin q_i), as in `Plant::reset`.
    plain_gimbals: bool,
    /// Fixed rotations of the chain deck → instrument → outer gimbal (body frames) and
    /// outer gimbal → housing, and the two gimbal joint axes, from the model.
    deck_to_outer: UnitQuaternion<f64>,
    outer_to_housing: UnitQuaternion<f64>,
    outer_axis: Unit<Vector3<f64>>,
    inner_axis: Unit<Vector3<f64>>,
    deck_qpos: [usize; 3],
    outer_qpos: usize,
    inner_qpos: usize,
    pendulum_qpos: usize,
    /// Gimbal centre above the rolling centre along the deck normal (m).
    offset_m: f64,
}

/// `UnitQuaternion` from MuJoCo's (w, x, y, z).
fn quat(q: &[f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
}

impl Sensor {
    pub fn new(kind: SensorKind, plant: &Plant) -> Sensor {
        let m = plant.model();
        let ids = &plant.ids;
        let axis = |qadr: usize| {
            let j = (0..m.ffi().njnt as usize)
                .find(|&j| m.jnt_qposadr()[j] as usize == qadr)
                .expect("joint of a qpos address");
            let a = m.jnt_axis()[j];
            Unit::new_normalize(Vector3::new(a[0], a[1], a[2]))
        };
        let deck_to_outer =
            quat(&m.body_quat()[ids.instrument_body]) * quat(&m.body_quat()[ids.outer_body]);
        let outer_to_housing = quat(&m.body_quat()[ids.housing_body]);
        let (outer_axis, inner_axis) = (axis(ids.outer_qpos), axis(ids.inner_qpos));
        let identity = |q: &UnitQuaternion<f64>| q.angle() == 0.0;
        Sensor {
            kind,
            plain_gimbals: identity(&deck_to_outer)
                && identity(&outer_to_housing)
                && *outer_axis == Vector3::z()
                && *inner_axis == Vector3::x(),
            deck_to_outer,
            outer_to_housing,
            outer_axis,
            inner_axis,
            deck_qpos: [ids.deck_qpos[YAW], ids.deck_qpos[PITCH], ids.deck_qpos[ROLL]],
            outer_qpos: ids.outer_qpos,
            inner_qpos: ids.inner_qpos,
            pendulum_qpos: ids.pendulum_qpos,
            offset_m: m.body_pos()[ids.instrument_body][2],
        }
    }

    /// The reading s (rad) at the current state; `deck` is the prescribed deck state and
    /// `gravity` MuJoCo's gravity vector (world) at the current time.
    #[inline]
    pub fn read(&self, plant: &Plant, deck: &DeckState, gravity: &Vector3<f64>) -> f64 {
        match self.kind {
            SensorKind::Pendulum => self.pendulum(plant),
            SensorKind::Ideal => self.ideal(plant, deck, gravity),
        }
    }

    /// The ideal reading (rad): tilt of H above the plane normal to the specific force.
    #[inline]
    pub fn ideal(&self, plant: &Plant, deck: &DeckState, gravity: &Vector3<f64>) -> f64 {
        tilt_above_normal_plane(
            &self.spin_axis_world(plant),
            &self.specific_force_world(deck, gravity),
        )
    }

    /// The pendulum's reading (rad): its joint angle.
    #[inline]
    pub fn pendulum(&self, plant: &Plant) -> f64 {
        plant.data.qpos()[self.pendulum_qpos]
    }

    /// H's direction (the housing's y axis) in the world, from the current deck and gimbal
    /// joint angles: `R_deck · R_fixed · Rot(outer axis, q_o) · R_fixed · Rot(inner axis, q_i) · ŷ`.
    #[inline]
    pub fn spin_axis_world(&self, plant: &Plant) -> Vector3<f64> {
        let q = plant.data.qpos();
        let r_deck =
            motion::deck_rotation(q[self.deck_qpos[0]], q[self.deck_qpos[1]], q[self.deck_qpos[2]]);
        if self.plain_gimbals {
            let (so, co) = q[self.outer_qpos].sin_cos();
            let (si, ci) = q[self.inner_qpos].sin_cos();
            return r_deck * Vector3::new(-so * ci, co * ci, si);
        }
        let r_housing = self.deck_to_outer
            * UnitQuaternion::from_axis_angle(&self.outer_axis, q[self.outer_qpos])
            * self.outer_to_housing
            * UnitQuaternion::from_axis_angle(&self.inner_axis, q[self.inner_qpos]);
        r_deck * (r_housing * Vector3::y())
    }

    /// Specific force at the gimbal centre in the world (m/s²): [`specific_force_at`] the
    /// gimbal centre's height.
    #[inline]
    pub fn specific_force_world(&self, deck: &DeckState, gravity: &Vector3<f64>) -> Vector3<f64> {
        specific_force_at(deck, gravity, self.offset_m)
    }

    /// The configured reading from MuJoCo's `sensordata` as the last `mj_step` left it (the
    /// state at the start of that step): the `stale_sensor` configuration of
    /// [`crate::instruments::directional_gyro::physics::plant::Engine`], one step stale.
    pub fn stale_reading(&self, plant: &Plant) -> f64 {
        match self.kind {
            SensorKind::Pendulum => plant.data.sensordata()[plant.ids.pendulum_adr],
            SensorKind::Ideal => Self::accelerometer_reading(plant),
        }
    }

    /// The ideal reading from MuJoCo's accelerometer (`sensordata`, housing frame), valid only
    /// right after a forward pass with the sensor stage on ([`Plant::forward_with_sensors`]):
    /// for validation against [`Sensor::ideal`].
    pub fn accelerometer_reading(plant: &Plant) -> f64 {
        let sd = plant.data.sensordata();
        let a = plant.ids.accel_adr;
        apparent_tilt(&[sd[a], sd[a + 1], sd[a + 2]])
    }
}

/// Elevation of the unit vector `h` above the plane normal to `f`: atan2(h·f, |h × f|).
#[inline]
pub fn tilt_above_normal_plane(h: &Vector3<f64>, f: &Vector3<f64>) -> f64 {
    h.dot(f).atan2(h.cross(f).norm())
}

/// Elevation of the housing's spin axis (y) above the plane normal to the specific force `f`
/// (the accelerometer's reading in the housing frame: at rest it reads +g along Up).
#[inline]
pub fn apparent_tilt(f: &[f64; 3]) -> f64 {
    f[1].atan2(f[0].hypot(f[2]))
}

/// The reading held over a step. The controller is a sample-and-hold: the torque set at t acts
/// over [t, t + dt], so a reading taken at t lags the interval's middle by dt/2. Holding the
/// extrapolated mid-step value `s(t) + (s(t) − s(t − dt))/2` removes that lag to O(dt²)
/// (docs/physics.md#integrators-and-timestep).
#[derive(Debug, Clone, Copy, Default)]
pub struct MidStepHold {
    last_rad: Option<f64>,
}

impl MidStepHold {
    /// The value to hold over the coming step, from the reading at its start.
    #[inline]
    pub fn hold(&mut self, s_rad: f64) -> f64 {
        let held = match self.last_rad {
            Some(prev) => s_rad + 0.5 * (s_rad - prev),
            None => s_rad,
        };
        self.last_rad = Some(s_rad);
        held
    }
}

/// Specific force (m/s², world) at the point `offset_m` above the rolling centre along the
/// deck normal: `a − g`, with the point's acceleration `a = p̈_rc + ω̇ × r + ω × (ω × r)`,
/// `r = R_deck·(0, 0, z_c)`, from the prescribed deck state (rolling-centre acceleration, deck
/// ω and ω̇ from the hinge chain). The gyro's gimbal centre and the compass's pivot.
#[inline]
pub fn specific_force_at(deck: &DeckState, gravity: &Vector3<f64>, offset_m: f64) -> Vector3<f64> {
    let hinge = |v: &[f64; motion::N_DECK]| [v[YAW], v[PITCH], v[ROLL]];
    let (q, qd, qdd) = (hinge(&deck.q), hinge(&deck.qd), hinge(&deck.qdd));
    let (w, wd) = motion::chain_rates(&q, &qd, &qdd);
    let r: Rotation3<f64> = motion::deck_rotation(q[0], q[1], q[2]);
    let c = r * Vector3::new(0.0, 0.0, offset_m);
    let a_rc = Vector3::new(deck.qdd[motion::EAST], deck.qdd[motion::NORTH], deck.qdd[motion::UP]);
    a_rc + wd.cross(&c) + w.cross(&w.cross(&c)) - gravity
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilt_formulas_agree_for_the_housing_y_axis() {
        let f = [0.3, -0.7, 9.6];
        let a = apparent_tilt(&f);
        let b = tilt_above_normal_plane(&Vector3::y(), &Vector3::new(f[0], f[1], f[2]));
        assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        // s = atan(f_y / |f_xz|): −0.7 / hypot(0.3, 9.6).
        assert!((a - (-0.7f64 / 0.3f64.hypot(9.6)).atan()).abs() < 1e-15);
    }

    /// The rig's readings against MuJoCo's own sensors at the same state: the deck on its
    /// trajectory at t (with the drive's pure feed-forward, so MuJoCo's deck acceleration is the
    /// trajectory's), gimbals and pendulum at arbitrary angles and rates, one `mj_forward` with
    /// the sensor stage on. Cases: the paper's rolling; and heave, heading 30°, 20 m/s on the
    /// rotating Earth at 45° N (gravity turning with the level frame, Coriolis terms).
    #[test]
    fn readings_match_mujocos_accelerometer_and_joint_sensor_at_the_same_state() {
        use crate::config::scenario::Scenario;
        use crate::instruments::directional_gyro::physics::observe::Observer;
        use crate::motion::DeckMotion;
        let paper = "[motion]\npitch_amplitude_deg = 2.8647890\nroll_amplitude_deg = 2.8647890\nroll_phase_deg = 90.0\nfrequency_rad_s = 1.0\noffset_m = 2.0\n";
        let moving = "[motion]\npitch_amplitude_deg = 4.0\nroll_amplitude_deg = 6.0\nroll_phase_deg = 40.0\nfrequency_rad_s = 0.8\noffset_m = 1.5\nheading_deg = 30.0\nheave_amplitude_m = 1.0\n[vehicle]\nspeed_m_s = 20.0\nlatitude_deg = 45.0\nearth_rotation = true\n";
        let mut worst = (0.0f64, 0.0f64);
        for (text, t) in [(paper, 7.3), (moving, 11.9)] {
            let s = Scenario::from_toml(text, "test", &[]).expect("scenario").resolve();
            let motion = DeckMotion::of(&s);
            let mut plant = Plant::new(&s.plant).expect("plant");
            plant.reset(&motion);
            let sensor = Sensor::new(SensorKind::Ideal, &plant);
            let (deck, gravity) = motion.joints_and_gravity(t);
            let ids = plant.ids.clone();
            {
                let q = plant.data.qpos_mut();
                for k in 0..motion::N_DECK {
                    q[ids.deck_qpos[k]] = deck.q[k];
                }
                q[ids.outer_qpos] = 0.4;
                q[ids.inner_qpos] = -0.15;
                q[ids.pendulum_qpos] = 0.02;
            }
            {
                let v = plant.data.qvel_mut();
                for k in 0..motion::N_DECK {
                    v[ids.deck_dof[k]] = deck.qd[k];
                }
                v[ids.outer_dof] = 0.03;
                v[ids.inner_dof] = -0.02;
                v[ids.pendulum_dof] = 0.1;
            }
            plant.set_gravity(&gravity);
            plant.drive_deck(&deck, 0.0);
            plant.forward_with_sensors();
            let (mine, mujoco) =
                (sensor.ideal(&plant, &deck, &gravity), Sensor::accelerometer_reading(&plant));
            assert!(sensor.plain_gimbals, "the built-in chain takes the closed form");
            let general = Sensor { plain_gimbals: false, ..sensor };
            let h_err = (sensor.spin_axis_world(&plant) - Observer::h_world(&plant))
                .norm()
                .max((general.spin_axis_world(&plant) - Observer::h_world(&plant)).norm());
            println!(
                "ideal: rig {mine:.15e}, accelerometer {mujoco:.15e}, diff {:e}; |ΔH| {h_err:e}",
                mine - mujoco
            );
            worst = (worst.0.max((mine - mujoco).abs()), worst.1.max(h_err));
            assert!(mine.abs() > 1e-3, "the state must tilt the apparent vertical: {mine}");
            assert_eq!(
                sensor.pendulum(&plant),
                plant.data.sensordata()[ids.pendulum_adr],
                "pendulum angle"
            );
        }
        // H: the same rotations composed in another order, round-off (≈ 1e-16 per product).
        assert!(worst.1 < 1e-14, "H direction differs from MuJoCo's xmat by {:e}", worst.1);
        // The ideal reading: MuJoCo's deck accelerates at gear·ctrl/(armature + the chain's own
        // inertia, ~200 kg·m²), i.e. at the trajectory's acceleration to ~2e-8 relative (the 1e10
        // armature approximates the prescribed motion): ≤ 2e-8·θ̈·z_c/g ≈ 2e-10 rad. Measured
        // worst 4.1e-11 rad (0.09-rad reading); the bound is 3× that.
        assert!(
            worst.0 < 1.2e-10,
            "ideal reading differs from MuJoCo's accelerometer by {:e} rad",
            worst.0
        );
    }

    /// The hold extrapolates linearly: a ramp s = c·t is held at its mid-step value exactly.
    #[test]
    fn mid_step_hold_is_exact_on_a_ramp() {
        let mut h = MidStepHold::default();
        assert_eq!(h.hold(1.0), 1.0, "no history: the reading itself");
        assert_eq!(h.hold(2.0), 2.5);
        assert_eq!(h.hold(3.0), 3.5);
    }
}
