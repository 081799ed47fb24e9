//! The vertical gyro's pipeline: set up (the deck over the Earth, the plant with its erection
//! system checked, the closed forms) → advance (per step: gravity and the deck drive at the
//! step's middle, the erection sensor and law, the torquers, `mj_step`; at the observation
//! rate: the gimbal angles against the deck's true pitch and roll, the spin axis' lean) →
//! summarise (`summary::measure`, beside the closed forms) → write (the recording, the summary
//! JSON).

use crate::base::error::RigError;
use crate::base::units::rad;
use crate::config::resolve::Resolved;
use crate::instrument::options::RunOptions;
use crate::instrument::summary::Head;
use crate::instruments::vertical_gyro::erection::Erection;
use crate::instruments::vertical_gyro::forms::{Inputs, forms};
use crate::instruments::vertical_gyro::keys::Vertical;
use crate::instruments::vertical_gyro::plant::{Settings, VgPlant};
use crate::instruments::vertical_gyro::record::Recorder;
pub use crate::instruments::vertical_gyro::samples::Samples;
use crate::instruments::vertical_gyro::summary::{VerticalSummary, measure, model_summary};
use crate::motion::{DeckMotion, N_DECK, YAW};
use nalgebra::Complex;
use std::time::Instant;

/// The plant's settings from the resolved inputs.
pub fn settings(r: &Resolved) -> Settings {
    Settings {
        model_path: r.plant.model_path.clone(),
        timestep_s: r.plant.timestep_s,
        integrator: r.plant.integrator,
        offset_m: r.plant.offset_m,
    }
}

/// The plant of a scenario with its erection system checked against the model's nutation.
pub fn plant(r: &Resolved, e: &Erection) -> Result<VgPlant, RigError> {
    let plant = VgPlant::new(&settings(r))?;
    plant.check_erection(e)?;
    Ok(plant)
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct VerticalRun {
    pub summary: VerticalSummary,
    pub samples: Samples,
}

/// Runs a vertical-gyro scenario, resolved, with its `[vertical]` keys, as `out` says (its
/// outputs, provenance and watch; a law of the caller's is refused before, by
/// `Instrument::run`).
pub fn run(r: &Resolved, v: &Vertical, out: &RunOptions) -> Result<VerticalRun, RigError> {
    let wall = Instant::now();
    if let Some(dir) = &out.out_dir {
        crate::output::provenance::check_overwrite(
            dir,
            &r.name,
            &r.written.hash,
            out.invocation.overwrite,
        )?;
        crate::output::files::prepare_dir(dir)?;
    }
    crate::physics::messages::take();
    let e = v.erection();
    let motion = DeckMotion::of(r);
    let mut plant = plant(r, &e)?;
    let params = plant.params;
    let inputs = Inputs { r, v, e, params: &params, motion: &motion };
    let closed = forms(&inputs);
    plant.reset(&motion, inputs.initial_lean_level());
    let dt = plant.timestep_s;
    let n_steps = (r.span.duration_s / dt).round() as u64;
    let obs_every = ((1.0 / (r.outputs.record_hz * dt)).round() as u64).max(1);
    let mut smp = Samples::default();
    let mut track = (0.0f64, 0.0f64);
    let mut stop: Option<(f64, String)> = None;
    let mut interrupted = false;
    let mut warnings = Vec::new();
    smp.push(&plant, &motion, 0.0);
    let sinks = (out.out_dir.as_deref().filter(|_| out.record), out.live.as_ref());
    let mut recorder = Recorder::open(r, &plant, sinks, &closed, v.erected_within_deg)?;
    if let Some(rec) = recorder.as_mut() {
        rec.observe(&plant, &motion, &smp)?;
    }
    let bar = crate::output::progress::progress_bar(
        r.span.duration_s.ceil() as u64,
        "s simulated",
        out.progress,
    );
    let mut steps = 0u64;
    while steps < n_steps {
        let t = steps as f64 * dt;
        let t_mid = t + 0.5 * dt;
        let (mid, gravity) = motion.joints_and_gravity(t_mid);
        plant.set_gravity(&gravity);
        plant.drive_deck(&mid, 0.5 * dt);
        let turn_rate = motion.heading_at(t_mid).1;
        plant.erect(&e, t_mid, &mid, &gravity, turn_rate);
        plant.step();
        steps += 1;
        if !steps.is_multiple_of(obs_every) && steps != n_steps {
            continue;
        }
        plant.wrap_spin();
        let t_now = steps as f64 * dt;
        if !plant.healthy() {
            stop = Some((t_now, "non-finite state or MuJoCo bad-acceleration warning".into()));
            break;
        }
        smp.push(&plant, &motion, t_now);
        if let Some(rec) = recorder.as_mut() {
            rec.observe(&plant, &motion, &smp)?;
        }
        let want = motion.joints(t_now).q;
        let got = plant.deck_q();
        for k in 0..N_DECK {
            let err = (want[k] - got[k]).abs();
            if k < YAW { track.1 = track.1.max(err) } else { track.0 = track.0.max(err) }
        }
        if crate::base::interrupt::requested().is_some() {
            interrupted = true;
            break;
        }
        if let Some(why) = out.monitor.as_ref().and_then(|m| m.stop_reason()) {
            warnings.push(format!("stopped at t = {t_now:.3} s: {why}"));
            interrupted = true;
            break;
        }
        if let Some(m) = &out.monitor {
            m.set_progress(t_now as u64);
        }
        if let Some(b) = &bar {
            b.set_position(t_now as u64);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    warnings.extend(crate::physics::messages::take());
    let end_s = steps as f64 * dt;
    let (measured, window_s) = measure(&smp, r, v, &closed);
    let head = Head {
        scenario: r.name.clone(),
        instrument: crate::instruments::vertical_gyro::keys::NAME.into(),
        sim_time_s: end_s,
        steps,
        wall_time_s: 0.0,
        timestep_s: dt,
        true_speed_m_s: r.vehicle.speed_profile().eval(end_s).1,
        deck_tracking_error_rad: track.0,
        deck_tracking_error_m: track.1,
        estimation_window_s: window_s,
        diverged: stop.is_some(),
        diverged_at_s: stop.as_ref().map(|x| x.0),
        divergence_reason: stop.map(|x| x.1),
        interrupted,
        warnings,
        provenance: crate::output::provenance::provenance(&r.written),
        ..Head::default()
    };
    let mut summary =
        VerticalSummary { head, measured, analytic: closed, model: model_summary(&params, &e) };
    summary.head.provenance.origin = out.invocation.origin.clone();
    summary.head.provenance.overrides = out.invocation.overrides.clone();
    // The recording's summary table says the wall time (the recording's closing not in it).
    summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    if let Some(rec) = recorder {
        let table = crate::instrument::summary::InstrumentSummary::table(&summary);
        let (path, w) = rec.finish(&table)?;
        summary.head.recording = path.map(|p| p.display().to_string());
        summary.head.warnings.extend(w);
        summary.head.wall_time_s = wall.elapsed().as_secs_f64();
    }
    if let Some(dir) = &out.out_dir {
        let json = crate::instrument::summary::InstrumentSummary::json(&summary, true);
        crate::output::files::write_atomic(&dir.join(format!("{}.json", r.name)), json.as_bytes())?;
    }
    Ok(VerticalRun { summary, samples: smp })
}

/// The simplified model (`theory::simplified`) run on the scenario's trajectory from the same
/// start, sampled as the multibody run is: its samples in the run's form (the indicated angles
/// as true plus the model's errors; the lean in the level frame).
pub fn simplified_samples(r: &Resolved, v: &Vertical) -> Samples {
    use crate::instruments::vertical_gyro::theory::simplified;
    let e = v.erection();
    let motion = DeckMotion::of(r);
    let lean0 = simplified::initial_lean(
        rad(v.initial_tilt_deg),
        rad(v.initial_tilt_azimuth_deg),
        rad(r.deck.heading_deg),
    );
    let series = simplified::run(&motion, &e, lean0, r.span.duration_s, 1.0 / r.outputs.record_hz);
    let mut smp = Samples::default();
    for k in 0..series.t_s.len() {
        let t = series.t_s[k];
        let c = motion.coordinates(t);
        smp.t_s.push(t);
        smp.true_pitch_rad.push(c[0].0);
        smp.true_roll_rad.push(c[1].0);
        smp.indicated_pitch_rad.push(c[0].0 + series.pitch_error_rad[k]);
        smp.indicated_roll_rad.push(c[1].0 + series.roll_error_rad[k]);
        let u: Complex<f64> = series.lean[k];
        smp.lean_east_rad.push(u.re);
        smp.lean_north_rad.push(u.im);
    }
    smp
}
