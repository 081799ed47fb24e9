//! gyro-rig: a MuJoCo test rig for a directional gyroscope with horizontal correction on a
//! rolling deck.
//!
//! The crate is cut into layers; a module imports only from layers below its own, never
//! sideways into a layer above, so there is no import cycle:
//!
//! ```text
//!  cli/        args (the flags every command shares: which scenario, where a run goes)
//!  programme/  spec · parse · parse_criterion · units · criteria · runner · results · plots ·
//!              report · html · junit · write · cli — test programmes with limits, and reports
//!  tools/      compare · compass_compare · sweep · bench · runs · pool   commands built on
//!              whole experiments
//!  instrument/ part · parts · gyro · compass   what each instrument brings (its model and
//!              names, loop, reference scenario, summary fields, closed forms), which the
//!              tools ask it for
//!  outside/    wire · lockstep · serve · fmi · pack   a correction law from outside the rig
//!  experiment  the pipeline: set up → advance → observe → estimate → summarise → write; a
//!              gyro-compass scenario goes to compass/
//!  compass/    plant · run · record · manoeuvre · torquer · ode   the gyro-compass's plant,
//!              pipeline, what a run writes besides its summary, what a speed or course change
//!              does to it, its torquers, and its small-angle equations (docs/gyrocompass.md)
//!  output/     record · scene · scene_log · blueprint · paths · plot · run_plots · report ·
//!              compass_summary · compass_record · compass_blueprint · compass_plots · files ·
//!              progress · history (the run directories)
//!  physics/    plant (MuJoCo) · sensor · correction · controller · spin_drive · observe ·
//!              deck_drive (the exact deck drive every instrument shares) · stages · messages
//!  theory/     analytic (closed forms) · simplified (the paper's ODE) · gains · compass (the
//!              gyro-compass's closed forms) · compass_swing (its free swing) · compass_ballistic
//!              (after a manoeuvre) · compass_manoeuvre (its record) ·
//!              compass_rolling (the intercardinal rolling error) — no MuJoCo
//!  estimate/   drift (least-squares fits of observed series) · quality (when not to trust them)
//!              · swing (the fit of a damped swing about a settle point)
//!  motion/     deck (the motion law) · signal · bank · track · earth · chain · periods: the
//!              deck and vehicle trajectory over the Earth
//!  config/     scenario (the TOML description of one experiment, validated) · instrument
//!              (which instrument, the compass's keys) · spectrum ·
//!              motion_file · harmonic · builtin (what the binary carries) · source (which
//!              scenario a command was given)
//!  base/       units · error · interrupt · monitor · rng
//! ```
//!
//! `MjModel` is configured once in [`physics::plant::Plant::new`] and not changed afterwards
//! except for the gravity vector of a moving, curved-Earth run (the one per-step model input,
//! see [`physics::plant::Plant::set_gravity`]); everything else that changes is `MjData`.

pub mod base;
pub mod cli;
pub mod compass;
pub mod config;
pub mod estimate;
pub mod experiment;
pub mod instrument;
pub mod motion;
pub mod output;
pub mod outside;
pub mod physics;
pub mod programme;
pub mod theory;
pub mod tools;

pub use base::error::RigError;
