//! The rerun recording: scalar series on the `sim_time` timeline, sent in columnar chunks so
//! that logging costs little per sample, plus static context (scenario, parameters, summary).
//!
//! The file is written as `<name>.rrd.partial` and renamed to `<name>.rrd` when closed, so a
//! finished recording is never half-written; a diverged run still closes (and keeps) its file.

use crate::error::RigError;
use crate::observe::Observation;
use crate::units::deg;
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::{Path, PathBuf};

/// Samples per chunk sent to the stream (≈ 20 s of simulated time at 50 Hz).
const CHUNK: usize = 1000;

/// One scalar series: entity path (units in the name) and how to get it from an observation.
struct Series {
    path: &'static str,
    get: fn(&Observation, &Context) -> f64,
    values: Vec<f64>,
}

/// Per-run constants the series need.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    pub alpha0_rad: f64,
    /// Closed-form drift (rad/s), drawn as the line ω·t beside α − α₀.
    pub analytic_drift_rad_s: f64,
}

fn series() -> Vec<Series> {
    fn s(path: &'static str, get: fn(&Observation, &Context) -> f64) -> Series {
        Series { path, get, values: Vec::with_capacity(CHUNK) }
    }
    vec![
        s("azimuth/alpha_minus_alpha0_deg", |o, c| deg(o.alpha_rad - c.alpha0_rad)),
        s("azimuth/analytic_drift_line_deg", |o, c| deg(c.analytic_drift_rad_s * o.t_s)),
        s("tilt/beta_deg", |o, _| deg(o.beta_rad)),
        s("gimbal/outer_deg", |o, _| deg(o.outer_rad)),
        s("gimbal/inner_deg", |o, _| deg(o.inner_rad)),
        s("sensor/pendulum_deg", |o, _| deg(o.pendulum_rad)),
        s("sensor/ideal_deg", |o, _| deg(o.ideal_rad)),
        s("sensor/reading_deg", |o, _| deg(o.sensor_rad)),
        s("correction/torque_n_m", |o, _| o.torque_n_m),
        s("correction/integral_rad_s", |o, _| o.integral_rad_s),
        s("velocity/estimate_m_s", |o, _| o.velocity_estimate_m_s),
        s("velocity/true_m_s", |o, _| o.true_speed_m_s),
        s("deck/pitch_deg", |o, _| deg(o.pitch_rad)),
        s("deck/roll_deg", |o, _| deg(o.roll_rad)),
        s("heading/reading_deg", |o, _| deg(o.heading_reading_rad)),
        s("heading/error_deg", |o, _| deg(o.heading_error_rad)),
    ]
}

/// Writes a run to an `.rrd` file.
pub struct Recorder {
    stream: RecordingStream,
    partial: PathBuf,
    path: PathBuf,
    times: Vec<f64>,
    series: Vec<Series>,
    ctx: Context,
}

impl Recorder {
    /// Opens `<dir>/<name>.rrd.partial`.
    pub fn create(dir: &Path, name: &str, ctx: Context) -> Result<Recorder, RigError> {
        let path = dir.join(format!("{name}.rrd"));
        let partial = dir.join(format!("{name}.rrd.partial"));
        let stream = RecordingStreamBuilder::new("gyro-rig")
            .save(&partial)
            .map_err(|e| RigError::other(format!("{}: cannot create recording: {e}", partial.display())))?;
        Ok(Recorder { stream, partial, path, times: Vec::with_capacity(CHUNK), series: series(), ctx })
    }

    /// Logs a text document as static context.
    pub fn log_text(&self, path: &str, markdown: &str) -> Result<(), RigError> {
        self.stream
            .log_static(path, &rerun::TextDocument::from_markdown(markdown))
            .map_err(|e| RigError::other(format!("recording: {e}")))
    }

    /// Buffers one sample; sends a chunk when full.
    pub fn push(&mut self, o: &Observation) -> Result<(), RigError> {
        self.times.push(o.t_s);
        for s in &mut self.series {
            s.values.push((s.get)(o, &self.ctx));
        }
        if self.times.len() >= CHUNK { self.flush_chunk() } else { Ok(()) }
    }

    fn flush_chunk(&mut self) -> Result<(), RigError> {
        if self.times.is_empty() {
            return Ok(());
        }
        let times = std::mem::take(&mut self.times);
        for s in &mut self.series {
            let values = std::mem::take(&mut s.values);
            let col = rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
            let cols = rerun::Scalars::new(values)
                .columns_of_unit_batches()
                .map_err(|e| RigError::other(format!("recording: {e}")))?;
            self.stream
                .send_columns(s.path, [col], cols)
                .map_err(|e| RigError::other(format!("recording: {e}")))?;
            s.values.reserve(CHUNK);
        }
        self.times.reserve(CHUNK);
        Ok(())
    }

    /// Sends what is buffered, flushes and closes the file, renames it into place.
    pub fn finish(mut self) -> Result<PathBuf, RigError> {
        self.flush_chunk()?;
        self.stream
            .flush_blocking()
            .map_err(|e| RigError::other(format!("recording: {e}")))?;
        drop(self.stream);
        std::fs::rename(&self.partial, &self.path)
            .map_err(|e| RigError::other(format!("{}: cannot rename recording: {e}", self.path.display())))?;
        Ok(self.path)
    }
}

/// What a recording holds, read back through rerun's own decoder.
#[derive(Debug, Clone, Default)]
pub struct RrdContents {
    /// Rows per entity path, temporal data only.
    pub temporal_rows: std::collections::BTreeMap<String, usize>,
    /// Entity paths with static data.
    pub static_entities: std::collections::BTreeSet<String>,
    /// Messages decoded.
    pub messages: usize,
}

/// Decodes every message of an `.rrd` file; fails on any decoding error.
pub fn read_back(path: &Path) -> Result<RrdContents, String> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = RrdContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| format!("{}: {e}", path.display()))?;
        out.messages += 1;
        if let LogMsg::ArrowMsg(_, arrow) = msg {
            let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| format!("{}: {e}", path.display()))?;
            let entity = chunk.entity_path().to_string();
            if chunk.is_static() {
                out.static_entities.insert(entity);
            } else {
                *out.temporal_rows.entry(entity).or_default() += chunk.num_rows();
            }
        }
    }
    Ok(out)
}
