//! What a compass run writes besides its summary (docs/gyrocompass.md#recording): the rerun
//! recording ([`crate::instruments::gyrocompass::recorder`]) and the static plots
//! ([`crate::instruments::gyrocompass::plots`]). Per observation it adds to the observed angles what
//! they are read against: the closed-form settle point at that instant's speed, course,
//! latitude and deck motion (`gyrocompass::run::settle_point_deg`, the summary's forms at that
//! instant; none while the vehicle accelerates or turns), the deck's attitude and the
//! vehicle's speed and heading (as prescribed).

use crate::base::error::RigError;
use crate::base::units::deg;
use crate::config::resolve::Resolved;
use crate::instruments::gyrocompass::plant::CompassPlant;
use crate::instruments::gyrocompass::plots::{CompassSeries, write_compass_plots};
use crate::instruments::gyrocompass::recorder::{CompassObservation, CompassRecorder, SceneInput};
use crate::instruments::gyrocompass::summary::CompassSummary;
use crate::instruments::gyrocompass::theory::forms::{Forms, LevelRates};
use crate::motion::DeckMotion;
use crate::output::rerun::Live;
use crate::output::scene::SceneIds;
use mujoco_rs::prelude::*;
use std::path::Path;

/// The recording (when asked for) and the closed-form settle point beside every sample.
pub struct RunWriter {
    recorder: Option<CompassRecorder>,
    /// The closed-form settle point at each sample: heading error and tilt (deg; NaN where
    /// no closed form holds).
    settle_heading_error_deg: Vec<f64>,
    settle_tilt_deg: Vec<f64>,
}

/// The spiral's tilt magnification: the undamped swing's azimuth over tilt amplitude,
/// ω_d/ω_N (θ̇ = ω_N·α, docs/gyrocompass.md#small-angle-equations), rounded to the nearest
/// (in ratio) of 1, 2 or 5 times a power of ten so the factor reads plainly; 1 where it does
/// not hold.
pub fn tilt_display_gain(forms: &Forms, rates: &LevelRates) -> f64 {
    let ratio = forms.damped_rad_s / rates.north_rad_s;
    if !ratio.is_finite() || ratio <= 1.0 {
        return 1.0;
    }
    let decade = 10f64.powf(ratio.log10().floor());
    let nearest = |m: f64| (ratio / (m * decade)).ln().abs();
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().min_by(|a, b| nearest(*a).total_cmp(&nearest(*b)));
    step.unwrap_or(1.0) * decade
}

/// The bodies the 3-D scene is built around (ids, the deck, the sphere), when the model names
/// them (a model without a body "deck" is drawn without its scene); the rotors' spin joints
/// ("spin", or the twin-gyro's "spin_east" and "spin_west") are not drawn.
fn scene_ids(m: &MjModel) -> Option<(SceneIds, usize, usize)> {
    let body = |n: &str| m.name_to_id(MjtObjBase::mjOBJ_BODY, n);
    let spin =
        |n: &str| m.name_to_id(MjtObjBase::mjOBJ_JOINT, n).map(|j| m.jnt_qposadr()[j] as usize);
    let spin_qpos = match spin("spin") {
        Some(q) => [Some(q), None],
        None => [Some(spin("spin_east")?), Some(spin("spin_west")?)],
    };
    let ids = SceneIds { spin_qpos, instrument_body: body("instrument")?, housing_body: None };
    Some((ids, body("deck")?, body("sphere")?))
}

/// The design as simulated, as the model document's rows.
fn model_rows(s: &Resolved, plant: &CompassPlant) -> Vec<(String, String)> {
    let p = &plant.params;
    let d = &p.design;
    let row = |k: &str, v: String| (k.to_string(), v);
    let mut rows = vec![
        row("model", plant.model_path.clone()),
        row("timestep (s)", format!("{}", plant.timestep_s)),
        row("integrator", format!("{:?}", s.plant.integrator).to_lowercase()),
        row("angular momentum H (N·m·s)", format!("{:.5}", d.h_n_m_s)),
        row("rotor speed Ω (rad/s)", format!("{:.1}", p.rotor_speed_rad_s)),
        row("pendulous moment P = m·g·l (N·m)", format!("{:.5}", d.pendulous_n_m)),
        row("pendulum length l (m)", format!("{:.5}", p.pendulum_length_m)),
        row("damping torque D (N·m/rad of tilt)", format!("{:.4e}", d.damping_n_m_rad)),
        row("liquid drag c (N·m·s/rad)", format!("{:.3e}", d.viscous_n_m_s_rad)),
        row("nutation ω_n (rad/s)", format!("{:.2}", p.nutation_rad_s)),
        row(
            "sphere's pendulum about its spin axis (rad/s)",
            format!("{:.3}", p.roll_pendulum_rad_s),
        ),
        row("case height above the rolling centre (m)", format!("{}", s.plant.offset_m)),
    ];
    if let Some(l) = &p.linkage {
        rows.extend([
            row("twin rotors: H each (N·m·s)", format!("{:.5}", l.rotor_h_n_m_s)),
            row("twin rotors: ±α from North (deg)", format!("{:.3}", deg(l.half_angle_rad))),
            row("linkage spring K (N·m/rad)", format!("{}", l.stiffness_n_m_rad)),
            row("linkage dashpot b (N·m·s/rad)", format!("{}", l.damping_n_m_s_rad)),
            row("scissor inertia 2·J_f (kg·m²)", format!("{:.5}", l.scissor_inertia_kg_m2)),
        ]);
    }
    rows
}

impl RunWriter {
    /// Opens the recording when one is asked for (`dir`: the file's directory, `live`: a
    /// viewer), from the plant at t = 0 and the level frame's rates then; call after the
    /// first observation.
    pub fn open(
        s: &Resolved,
        plant: &CompassPlant,
        (dir, live): (Option<&Path>, Option<&Live>),
        rates0: &LevelRates,
    ) -> Result<RunWriter, RigError> {
        let recorder = if dir.is_some() || live.is_some() {
            let m = plant.data.model();
            let scene = scene_ids(m).map(|(ids, deck_body, spin_axis_body)| SceneInput {
                model: m,
                data: &plant.data,
                ids,
                deck_body,
                spin_axis_body,
            });
            let gain = tilt_display_gain(&Forms::new(&plant.params.design, rates0), rates0);
            let rows = model_rows(s, plant);
            Some(CompassRecorder::create(s, &rows, gain, scene, dir, live)?)
        } else {
            None
        };
        Ok(RunWriter {
            recorder,
            settle_heading_error_deg: Vec::new(),
            settle_tilt_deg: Vec::new(),
        })
    }

    /// A sample observed now, `[t (s), azimuth, tilt, heading error (rad)]`, and the
    /// closed-form settle point at t (heading error, tilt (deg)): the settle point kept (a
    /// steady course's only), the observation recorded.
    pub fn observe(
        &mut self,
        plant: &CompassPlant,
        motion: &DeckMotion,
        [t, azimuth_rad, tilt_rad, heading_error_rad]: [f64; 4],
        settle_deg: (f64, f64),
    ) -> Result<(), RigError> {
        // The settle point is that of a steady course and speed: none while the vehicle
        // accelerates or turns (the compass is then thrown off it, and the steady state of
        // that instant's acceleration is no point it could reach).
        let steady = motion.speed.eval(t).2 == 0.0 && motion.heading_at(t).1 == 0.0;
        let (settle_he, settle_tilt) = if steady { settle_deg } else { (f64::NAN, f64::NAN) };
        self.settle_heading_error_deg.push(settle_he);
        self.settle_tilt_deg.push(settle_tilt);
        let Some(r) = self.recorder.as_mut() else {
            return Ok(());
        };
        // The deck's attitude relative to the level frame as prescribed (a coordinated turn's
        // bank in the roll), which the exact drive holds to the summary's
        // `deck_tracking_error_rad`; the deck joints themselves turn from MuJoCo's inertial
        // world, the Earth's rotation included.
        let [(pitch_rad, _, _), (roll_rad, _, _), _] = motion.coordinates(t);
        let level = motion.level(t);
        let o = CompassObservation {
            t_s: t,
            azimuth_rad,
            tilt_rad,
            heading_error_rad,
            settle_heading_error_deg: settle_he,
            settle_tilt_deg: settle_tilt,
            pitch_rad,
            roll_rad,
            speed_m_s: motion.speed.eval(t).1,
            heading_rad: motion.heading_at(t).0,
        };
        r.push(&o, Some((&plant.data, &level.r_level)))
    }

    /// Closes the recording (the summary table in it; its path into `summary.recording`,
    /// the live view's warnings into its warnings), then writes the plots into `plots_dir`
    /// if given, from the run's samples `[t (s), azimuth, tilt, heading error (rad)]`.
    pub fn finish(
        self,
        s: &Resolved,
        [t_s, azimuth, tilt, heading_error]: [&[f64]; 4],
        summary: &mut CompassSummary,
        plots_dir: Option<&Path>,
    ) -> Result<(), RigError> {
        if let Some(r) = self.recorder {
            let (path, warnings) = r.finish(&summary.table())?;
            summary.head.recording = path.map(|p| p.display().to_string());
            summary.head.warnings.extend(warnings);
        }
        if let Some(dir) = plots_dir {
            let degrees = |v: &[f64]| v.iter().copied().map(deg).collect::<Vec<_>>();
            let series = CompassSeries {
                t_s,
                azimuth_deg: &degrees(azimuth),
                tilt_deg: &degrees(tilt),
                heading_error_deg: &degrees(heading_error),
                settle_heading_error_deg: &self.settle_heading_error_deg,
                settle_tilt_deg: &self.settle_tilt_deg,
            };
            write_compass_plots(dir, &s.name, &series, summary)?;
        }
        Ok(())
    }
}
