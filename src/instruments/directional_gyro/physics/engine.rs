//! How the directional gyro's plant is built and stepped: the rig's configuration and the
//! benchmark's baseline.

/// How the plant is built and stepped. [`Engine::LEAN`] is the rig's; [`Engine::REFERENCE`] the
/// earlier configuration, kept as the benchmark's baseline. Each switch on its own leaves the
/// physics unchanged except `stale_sensor` (tests/bench.rs compares the summaries).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Engine {
    /// Step the whole MJCF, display geoms included. Off: the model is compiled without its
    /// display-only elements (`mjs_discardVisual`: every geom here is contact-free and every
    /// body has an explicit inertial, so the dynamics are the same); the recording still draws
    /// the whole model ([`crate::instruments::directional_gyro::physics::plant::Plant::display_model`]).
    pub display_geoms: bool,
    /// Run MuJoCo's sensor stage in every `mj_step`. Off: the controller computes its reading
    /// from the current state (`physics::sensor`) and the MJCF sensors serve validation only.
    pub sensor_stage: bool,
    /// The controller reads `sensordata` as the last `mj_step` left it (the state at the start
    /// of that step: 1.5·dt old over the next step) instead of the current state. Needs
    /// `sensor_stage`.
    pub stale_sensor: bool,
    /// Refuse a timestep beyond the ω·dt bound (`TimestepBound::check`). Off only for the
    /// benchmark's accuracy frontier, which shows what lies past the bound.
    pub timestep_bound: bool,
}

impl Engine {
    pub const LEAN: Engine = Engine {
        display_geoms: false,
        sensor_stage: false,
        stale_sensor: false,
        timestep_bound: true,
    };
    pub const REFERENCE: Engine = Engine {
        display_geoms: true,
        sensor_stage: true,
        stale_sensor: true,
        timestep_bound: true,
    };
}

impl Default for Engine {
    fn default() -> Engine {
        Engine::LEAN
    }
}
