//! Horizon sensors: the tilt `s` of H above the apparent horizontal (docs/conventions.md#the-sensor-reading: the paper's s = β − δ,
//! here δ = −W_N/g is the elevation of the apparent horizon along H, so s = β + W_N/g).
//!
//! Both sensors read MuJoCo's sensor array, which `mj_step` fills at the start of a step:
//! the controller is a sampled-data loop with one sample of latency (the torque applied over
//! [t, t+dt] uses s(t − dt)); the lag 1.5·dt vanishes as dt → 0 (timestep-convergence test).

use crate::physics::plant::Plant;
use crate::config::scenario::SensorKind;

/// Reads the configured sensor from the plant.
#[derive(Debug, Clone, Copy)]
pub struct Sensor {
    pub kind: SensorKind,
    accel_adr: usize,
    pendulum_adr: usize,
}

impl Sensor {
    pub fn new(kind: SensorKind, plant: &Plant) -> Sensor {
        Sensor { kind, accel_adr: plant.ids.accel_adr, pendulum_adr: plant.ids.pendulum_adr }
    }

    /// The reading s (rad).
    #[inline]
    pub fn read(&self, plant: &Plant) -> f64 {
        let sd = plant.data.sensordata();
        match self.kind {
            // The pendulum hinge's axis is −x of the housing, so its angle is s directly.
            SensorKind::Pendulum => sd[self.pendulum_adr],
            SensorKind::Ideal => apparent_tilt(&[sd[self.accel_adr], sd[self.accel_adr + 1], sd[self.accel_adr + 2]]),
        }
    }

    /// Both readings (ideal, pendulum) for logging.
    pub fn read_both(&self, plant: &Plant) -> (f64, f64) {
        let sd = plant.data.sensordata();
        (
            apparent_tilt(&[sd[self.accel_adr], sd[self.accel_adr + 1], sd[self.accel_adr + 2]]),
            sd[self.pendulum_adr],
        )
    }
}

/// Elevation of the housing's spin axis (y) above the plane normal to the specific force `f`
/// (the accelerometer's reading in the housing frame: at rest it reads +g along Up).
#[inline]
pub fn apparent_tilt(f: &[f64; 3]) -> f64 {
    f[1].atan2(f[0].hypot(f[2]))
}
