//! gyro-rig: a MuJoCo test rig for gyroscopic instruments on a moving deck — the directional
//! gyroscope with horizontal correction, the marine gyro-compass, and an engineer's own.
//!
//! The crate is cut into layers; a module imports only from its own layer and those below,
//! never sideways into a layer above, so there is no import cycle (tests/layers.rs reads this
//! diagram):
//!
//! ```text
//!  cli/          definition (the commands, clap) · app (their dispatch) · args · serve ·
//!                commands/ (one file per command) · main_with (a program's own instruments)
//!  programme/    spec · parse · parse_criterion · units · criteria · runner · results · plots ·
//!                report · html · junit · write · cli — test programmes with limits, and reports
//!  tools/        sweep/ (value · row · stats · spec · points · resume · csv · plots) · runs ·
//!                pool   commands built on whole runs of any instrument
//!  outside/      serve · pack · fmi_vector · fmu_vector_run   a law from outside the rig (`rig
//!                serve`, `rig fmu` and the run behind an FMU) for any instrument: its own
//!                dialect (Instrument::dialect) or its interface's
//!  instruments/  the registry (ALL, register, checked, run) · directional_gyro/ · gyrocompass/
//!                one folder per instrument: its model contract, plant, pipeline, closed forms,
//!                simplified model, summary, recording, plots, comparison, sweep columns, bench
//!  instrument/   the contract every instrument implements: the Instrument trait · part (its
//!                names, words and columns) · options (run options, laws, samples) · summary
//!                (the shared head) · controller (its interface) · report · bench · runner (the
//!                deck-drive loop an instrument steps its plant with) · dialect (its own frames,
//!                FMU variables and FMU run for a law from outside, if it has them) · fmu_run
//!                (what the FMU library needs of the run behind an instance)
//!  transport/    wire (the lock-step frames' codec) · link · realtime · lockstep (the exchange)
//!                · fmi (what every FMU's description shares): no instrument's frames
//!  output/       blueprint (layout parts) · rerun (the transport) · scene · scene_log · plot ·
//!                table · files · progress · provenance · history (the run directories) · zip
//!  physics/      deck_drive (the exact deck drive every instrument shares) · model (MuJoCo
//!                loading) · specific_force (at a point on the deck) · stages · messages ·
//!                positions_ahead (an observation's position stage, reused by the next step)
//!  estimate/     drift (least-squares fits of observed series) · quality (when not to trust
//!                them) · swing (the fit of a damped swing about a settle point) · harmonics
//!                (the harmonic content of a received motion) · received (its fit over the
//!                estimation window, the closed forms' motion and the summary's report)
//!  motion/       deck (the motion law) · signal · bank · track · earth · chain · periods ·
//!                received (a motion from outside, interpolated) · feed (where it comes from):
//!                the deck and vehicle trajectory over the Earth
//!  config/       scenario (the TOML description of one experiment, validated; an instrument's
//!                own table kept for it) · spectrum · motion_file · harmonic · builtin (what the
//!                binary carries) · source (which scenario a command was given)
//!  base/         units · error · interrupt · monitor · rng · hash · profile
//! ```
//!
//! The shared rig (everything but `instruments/`) knows no instrument: it reaches one through
//! [`instrument::Instrument`] and the registry, and no code outside an instrument's folder
//! branches on which instrument it is (tests/plugins.rs scans the sources).

pub mod base;
pub mod cli;
pub mod config;
pub mod estimate;
#[warn(missing_docs)]
pub mod instrument;
pub mod instruments;
pub mod motion;
pub mod output;
pub mod outside;
pub mod physics;
pub mod programme;
pub mod tools;
pub mod transport;

pub use base::error::RigError;
