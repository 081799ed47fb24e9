//! A correction law that is not built in: relay ("bang-bang") erection with a dead band and a
//! cut-out above a deck rate, as many real directional gyros erect.
//!
//! Outside the dead band the erection motor gives a fixed precession rate towards the apparent
//! horizontal, `M = −H·rate·sign(s)`; inside it (|s| ≤ dead band) nothing; and while the deck
//! turns faster than the cut-out rate (|ω_deck| above it, e.g. in a turn or heavy rolling, when
//! the pendulum cannot be trusted) the erection is switched off.
//!
//! ```sh
//! cargo run --release --example relay                      # the built-in relay-erection
//! cargo run --release --example relay -- --scenario FILE|NAME [--set KEY=VALUE ...] [--out DIR [--force]]
//! cargo run --release --example relay -- --help
//! ```
//!
//! It takes the rig's own flags (`gyro_rig::cli::args`: `--mode`, `--scenario`, `--set`,
//! `--out`, `--runs-dir`, `--force`, `--no-record`, `--no-plots`) and runs through the rig's
//! pipeline (`pipeline::run` with `RunOptions::with_law`): the scenario's digital layer
//! (sample rate, sensor errors, torque limit), the recording, the plots and the summary, kept in
//! the run history `out/NAME/<time>-<hash>/` as `rig run` keeps them, or in `--out DIR`.

use clap::Parser;
use gyro_rig::cli::args::{OutputArgs, ScenarioArgs};
use gyro_rig::instrument::{Invocation, RunOptions};
use gyro_rig::instruments::directional_gyro::part::PART;
use gyro_rig::instruments::directional_gyro::physics::correction::WithLaw;
use gyro_rig::instruments::directional_gyro::physics::correction::{
    CorrectionLaw, LawInput, Torques,
};
use gyro_rig::instruments::directional_gyro::pipeline;
use gyro_rig::motion::deck_angular_velocity;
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
        let outer = if s.abs() <= self.dead_band_rad {
            0.0
        } else {
            -input.h_n_m_s * self.erection_rate_rad_s * s.signum()
        };
        Torques { outer_n_m: outer, inner_n_m: 0.0 }
    }
}

/// The example's command line: the rig's own flags for the scenario and the outputs.
#[derive(Parser, Debug)]
#[command(
    name = "relay",
    about = "A scenario run with relay erection (a correction law of your own) instead of correction.mode"
)]
struct RelayCli {
    #[command(flatten)]
    which: ScenarioArgs,
    #[command(flatten)]
    output: OutputArgs,
}

fn main() -> ExitCode {
    let mut cli = RelayCli::parse();
    if cli.which.mode.is_none() && cli.which.scenario.is_none() {
        cli.which.scenario = Some("relay-erection".into());
    }
    let law = RelayLaw::typical();
    println!(
        "relay erection: {:.2}°/min outside ±{:.2}°, cut out above {:.1}°/s of deck rate",
        law.erection_rate_rad_s.to_degrees() * 60.0,
        law.dead_band_rad.to_degrees(),
        law.cutout_rate_rad_s.to_degrees()
    );
    let result = cli.which.load(None).and_then(|(scenario, origin)| {
        let target = cli.output.target(&scenario);
        let invocation = Invocation {
            origin: Some(origin),
            overrides: cli.which.sets.clone(),
            overwrite: cli.output.force,
        };
        let opts = RunOptions {
            out_dir: Some(target.dir.clone()),
            record: !cli.output.no_record,
            progress: true,
            plots: !cli.output.no_plots,
            invocation,
            ..RunOptions::default()
        };
        let run = pipeline::run(&scenario, &opts.with_law(move || law.clone()))?;
        let drew: &[&str] = if cli.output.no_plots { &[] } else { PART.plots };
        if let Some(note) =
            target.finish(&scenario.name, run.summary.head.recording.is_some(), drew)?
        {
            eprintln!("relay: {note}");
        }
        Ok((run, target))
    });
    match result {
        Ok((run, target)) => {
            print!("{}", run.summary.table());
            if let Some(m) = run.summary.tilt_mean_deg {
                println!("mean tilt {m:.4}° over the estimation window");
            }
            println!(
                "summary {}",
                target.dir.join(format!("{}.json", run.summary.head.scenario)).display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("relay: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
