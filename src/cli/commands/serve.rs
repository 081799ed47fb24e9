//! The outside controllers' commands: `rig serve` (a lock-step client over TCP) and `rig fmu`
//! (an FMI 2.0 co-simulation FMU), for an instrument with a controller interface
//! (`Instrument::controller`); one without is refused with its own reason.

use crate::base::error::RigError;
use crate::base::interrupt;
use crate::cli::args::{OutputArgs, ScenarioArgs};
use crate::cli::commands::exit::{check_out_dir, load};
use crate::cli::commands::run::conclude;
use crate::config::scenario::{self, Scenario};
use crate::instrument::Instrument;
use crate::instrument::options::{Invocation, RunOptions};
use std::path::PathBuf;

/// The scenario's instrument when it has a controller interface; else bad input with its reason.
fn controller_served(
    s: &Scenario,
    front: &str,
    origin: &str,
) -> Result<&'static dyn Instrument, RigError> {
    crate::instruments::require(s, front, origin, |i| i.controller().map(|_| ()))
}

/// `rig serve`: the run's numbers as `rig run` prints them, the exit code as it ended; a
/// signal before the client came ends it with 130/143 and nothing written.
pub fn serve_cmd(
    which: ScenarioArgs,
    client: crate::cli::serve::ServeArgs,
    output: OutputArgs,
    json: bool,
) -> Result<i32, RigError> {
    use crate::outside::serve::{self, Served};
    let (s, origin) = load(&which, Some("integral"))?;
    let it = controller_served(&s, "rig serve", &origin)?;
    let iface = it.controller().expect("controller_served checked it");
    let options = client.options(&s)?;
    // Before the rig listens: a client would connect only to be told.
    let client_moves_deck = s.motion.source == scenario::MotionSource::Inputs;
    if let Some(why) = options.pacing.refuses_client_motion(client_moves_deck) {
        return Err(scenario::with_origin(&origin, RigError::input(why)));
    }
    let target = output.target(&s);
    check_out_dir("--out", &target.dir)?;
    let listener = serve::bind(&client.listen)?;
    let at = listener.local_addr().map(|a| a.to_string()).unwrap_or(client.listen.clone());
    // Before the line a client (or a test) waits for: a signal after it is always handled.
    interrupt::install()?;
    eprintln!(
        "rig serve: listening on {at} ({}, protocol {}, start {})",
        s.name,
        crate::transport::wire::VERSION,
        options.start.as_str()
    );
    let plots = !output.no_plots;
    let opts = RunOptions {
        out_dir: Some(target.dir.clone()),
        record: !output.no_record,
        // No progress bar on a paced run: a write to a slow (or paused) terminal inside the
        // loop would hold up its control instants.
        progress: !json && !client.realtime,
        plots,
        invocation: Invocation {
            origin: Some(origin.clone()),
            overrides: which.sets.clone(),
            overwrite: output.force,
        },
        ..RunOptions::default()
    };
    let summary = match serve::serve_any(&s, it, iface, listener, &options, &opts)
        .map_err(|e| scenario::with_origin(&origin, e))?
    {
        Served::Ran(summary, _) => *summary,
        Served::NotStarted(sig) => {
            if target.in_history {
                // The history's new directory (and its scenario's, if new), still empty.
                let _ = std::fs::remove_dir(&target.dir);
                let _ = target.dir.parent().map(std::fs::remove_dir);
            }
            eprintln!(
                "rig serve: {} before a client connected: no run started, nothing written",
                interrupt::signal_name(sig)
            );
            return Ok(128 + sig);
        }
    };
    if options.start == crate::transport::lockstep::Start::Free {
        let took_over =
            summary.head().controller.as_ref().and_then(|c| c["first_answer_t_s"].as_f64());
        match took_over {
            Some(t) if t > s.sim.settle_s => eprintln!(
                "rig serve: free-running start; the client took over at t = {t:.3} s, after sim.settle_s = {} s: the estimates include the time before (set sim.settle_s beyond {t:.3} s)",
                s.sim.settle_s
            ),
            Some(t) => {
                eprintln!("rig serve: free-running start; the client took over at t = {t:.3} s")
            }
            None => eprintln!("rig serve: free-running start; no client took over"),
        }
    }
    let head = summary.head().clone();
    let code = conclude(&target, &s.name, &summary, json, plots)?;
    if code == 0 && serve::never_taken_over(&head) {
        eprintln!(
            "rig serve: the run ended without the client's control; its results kept in {}",
            target.dir.display()
        );
        return Ok(serve::exit_code(&head));
    }
    Ok(code)
}

/// `rig fmu`.
pub fn fmu_cmd(which: &ScenarioArgs, out: Option<PathBuf>) -> Result<i32, RigError> {
    use crate::outside::pack;
    let (s, origin) = load(which, Some("integral"))?;
    let it = crate::instruments::require(&s, "rig fmu", &origin, pack::serves)?;
    // The scenario must set up (model, timestep bound) and its FMU run as its instrument takes
    // it before it is packed.
    it.check(&s).map_err(|e| scenario::with_origin(&origin, e))?;
    pack::check_takes(&s, it).map_err(|e| scenario::with_origin(&origin, e))?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.fmu", s.name)));
    let (library, mujoco) = (pack::find_library()?, pack::find_mujoco()?);
    pack::pack(&s, &out, &library, &mujoco)?;
    println!("{}: FMI 2.0 co-simulation FMU of {} ({origin})", out.display(), s.name);
    Ok(0)
}
