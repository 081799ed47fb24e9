//! A correction law that is not built in: relay ("bang-bang") erection with a dead band and a
//! cut-out above a deck rate, as many real directional gyros erect.
//!
//! Outside the dead band the erection motor gives a fixed precession rate towards the apparent
//! horizontal, `M = −H·rate·sign(s)`; inside it (|s| ≤ dead band) nothing; and while the deck
//! turns faster than the cut-out rate (|ω_deck| above it, e.g. in a turn or heavy rolling, when
//! the pendulum cannot be trusted) the erection is switched off.
//!
//! ```sh
//! cargo run --release --example relay                      # scenarios/relay-erection.toml
//! cargo run --release --example relay -- FILE.toml [KEY=VALUE ...] [--force]
//! ```
//!
//! (`--force` replaces the results of a different run of the same name in `out/`, as
//! `rig run --force`.)
//!
//! It runs through the rig's pipeline (`experiment::run` with `RunOptions::with_law`): the scenario's digital
//! layer (sample rate, sensor errors, torque limit), the recording, the plots and the summary,
//! written to `out/`.

use gyro_rig::config::scenario::Scenario;
use gyro_rig::experiment::{self, RunOptions};
use gyro_rig::motion::deck_angular_velocity;
use gyro_rig::physics::correction::{CorrectionLaw, LawInput, Torques};
use std::path::PathBuf;
use std::process::ExitCode;

/// Relay erection with a dead band and a rate cut-out.
#[derive(Debug, Clone)]
pub struct RelayLaw {
    /// Precession rate of H while the relay is on (rad/s).
    pub erection_rate_rad_s: f64,
    /// Half-width of the dead band in the reading (rad).
    pub dead_band_rad: f64,
    /// Deck angular rate above which the erection is cut out (rad/s).
    pub cutout_rate_rad_s: f64,
    /// Whether the relay was cut out at the last sample (for the example's report).
    pub cut_out: bool,
    /// Time spent cut out (s).
    pub cut_out_s: f64,
}

impl RelayLaw {
    /// A typical aviation DG's erection: 2°/min, dead band 0.1°, cut-out at 5°/s.
    pub fn typical() -> RelayLaw {
        RelayLaw {
            erection_rate_rad_s: (2.0f64 / 60.0).to_radians(),
            dead_band_rad: 0.1f64.to_radians(),
            cutout_rate_rad_s: 5.0f64.to_radians(),
            cut_out: false,
            cut_out_s: 0.0,
        }
    }
}

impl CorrectionLaw for RelayLaw {
    fn name(&self) -> &str {
        "relay"
    }

    fn torques(&mut self, input: &LawInput) -> Torques {
        let deck_rate = deck_angular_velocity(&input.deck.q, &input.deck.qd).norm();
        self.cut_out = deck_rate > self.cutout_rate_rad_s;
        if self.cut_out {
            self.cut_out_s += input.dt_s;
            return Torques::default();
        }
        let s = input.reading_rad;
        let outer = if s.abs() <= self.dead_band_rad { 0.0 } else { -input.h_n_m_s * self.erection_rate_rad_s * s.signum() };
        Torques { outer_n_m: outer, inner_n_m: 0.0 }
    }
}

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let force = args.iter().any(|a| a == "--force");
    args.retain(|a| a != "--force");
    let default = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/relay-erection.toml");
    let path = args.first().map(PathBuf::from).unwrap_or(default);
    let sets: Vec<String> = args.iter().skip(1).cloned().collect();
    let result = Scenario::load(&path, &sets).and_then(|scenario| {
        let law = RelayLaw::typical();
        println!(
            "relay erection: {:.2}°/min outside ±{:.2}°, cut out above {:.1}°/s of deck rate",
            law.erection_rate_rad_s.to_degrees() * 60.0,
            law.dead_band_rad.to_degrees(),
            law.cutout_rate_rad_s.to_degrees()
        );
        let invocation = experiment::Invocation { origin: Some(path.display().to_string()), overrides: sets.clone(), overwrite: force };
        let opts = RunOptions { out_dir: Some("out".into()), record: true, progress: true, plots: true, invocation, ..RunOptions::default() };
        experiment::run(&scenario, &opts.with_law(move || law.clone()))
    });
    match result {
        Ok(run) => {
            print!("{}", run.summary.table());
            if let Some(m) = run.summary.tilt_mean_deg {
                println!("mean tilt {m:.4}° over the estimation window; summary out/{}.json", run.summary.scenario);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("relay: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
