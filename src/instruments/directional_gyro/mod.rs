//! The directional gyroscope with horizontal correction (docs/physics.md): its plant, sensor,
//! correction laws and digital controller (physics/), its closed forms and simplified model
//! (theory/), its pipeline, summary, recording, plots, comparison and benchmark.

pub mod bench;
pub mod compare;
pub mod layout;
pub mod part;
pub mod paths;
pub mod physics;
pub mod pipeline;
pub mod plots;
pub mod record;
pub mod scene;
pub mod summary;
pub mod theory;
