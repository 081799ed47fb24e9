//! The rerun transport every instrument's recording goes through: the sinks (the `.rrd`
//! file, written as `<name>.rrd.partial` and renamed to `<name>.rrd` when closed, so a
//! finished file is never half-written; a diverged run still closes and keeps it; and
//! optionally a live viewer, `--spawn` or `--connect URL`, both fed through one multi-sink),
//! scalars sent as columnar chunks on the `sim_time` timeline, and a recording read back
//! through rerun's own decoder.

use crate::base::error::RigError;
pub use crate::output::scene_log::rec_err;
use rerun::sink::LogSink;
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Samples per chunk sent to the stream (100 s of simulated time at 50 Hz, about half a second
/// of wall time for a live viewer). Rerun's encoder costs about a million instructions per chunk
/// whatever its size (schema, validation, the file's manifest), as much as ten MuJoCo steps:
/// with 1000-sample chunks that was 4% of a run's CPU at 50 Hz; 5000 cuts it five-fold.
pub const CHUNK: usize = 5000;

/// Live viewing besides (or instead of) the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Live {
    /// Spawn a viewer (`rerun` from PATH, or `executable`) on `port` (default
    /// [`DEFAULT_VIEWER_PORT`]) and stream to it; a viewer already listening there is used.
    Spawn { executable: Option<String>, port: Option<u16> },
    /// Stream to a running viewer at a gRPC proxy URL, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    Connect(String),
}

/// rerun's default viewer port.
pub const DEFAULT_VIEWER_PORT: u16 = 9876;

/// A live viewer may hold up a run by at most this much in total: the connection check, the
/// wait for a spawned viewer to listen and the final flush each have their own bound below.
/// How long the connection check waits for a viewer's TCP port.
const LIVE_CONNECT_TIMEOUT: Duration = Duration::from_secs(1);
/// How long `--spawn` waits for the spawned viewer to listen on its port.
const SPAWN_BIND_TIMEOUT: Duration = Duration::from_secs(5);
/// How long closing waits for a live viewer to take the last data (after an interrupt: the
/// shorter bound, the user asked to stop).
const LIVE_FLUSH_TIMEOUT: Duration = Duration::from_secs(3);
const LIVE_FLUSH_TIMEOUT_INTERRUPTED: Duration = Duration::from_millis(500);
/// Messages queued for a live viewer; when it does not keep up, newer ones are dropped (the
/// file gets everything).
const LIVE_QUEUE: usize = 512;

enum LiveCmd {
    Log(rerun::log::LogMsg),
    Flush(std::sync::mpsc::SyncSender<Result<(), rerun::sink::SinkFlushError>>),
}

/// A live-viewer sink that never blocks the run: messages go through a bounded queue to a
/// thread that owns rerun's gRPC sink (whose send and drop block while a viewer is
/// unreachable); a full queue drops the message and counts it; a flush waits a bounded time
/// and gives up early on SIGINT/SIGTERM. The thread is never joined: if the viewer never
/// answers it is left behind and ends with the process.
struct LiveSink {
    tx: std::sync::mpsc::SyncSender<LiveCmd>,
    dropped: std::sync::Arc<std::sync::atomic::AtomicU64>,
}

impl LiveSink {
    fn new(inner: Box<dyn LogSink>) -> (LiveSink, std::sync::Arc<std::sync::atomic::AtomicU64>) {
        let (tx, rx) = std::sync::mpsc::sync_channel::<LiveCmd>(LIVE_QUEUE);
        let spawned = std::thread::Builder::new().name("rig-live-viewer".into()).spawn(move || {
            for cmd in rx {
                match cmd {
                    LiveCmd::Log(m) => inner.send(m),
                    LiveCmd::Flush(done) => {
                        let _ = done.try_send(inner.flush_blocking(LIVE_FLUSH_TIMEOUT));
                    }
                }
            }
            // Dropping rerun's gRPC sink may block for ever on a dead viewer: do it here, off
            // the run's threads.
            drop(inner);
        });
        if let Err(e) = spawned {
            eprintln!("rig: warning: cannot start the live-viewer thread ({e}); live view off");
        }
        let dropped = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
        (LiveSink { tx, dropped: dropped.clone() }, dropped)
    }
}

impl LogSink for LiveSink {
    fn send(&self, msg: rerun::log::LogMsg) {
        if self.tx.try_send(LiveCmd::Log(msg)).is_err() {
            self.dropped.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), rerun::sink::SinkFlushError> {
        use rerun::sink::SinkFlushError;
        use std::sync::mpsc::RecvTimeoutError;
        let signalled_before = crate::base::interrupt::requested().is_some();
        let bound =
            if signalled_before { LIVE_FLUSH_TIMEOUT_INTERRUPTED } else { LIVE_FLUSH_TIMEOUT };
        let deadline = std::time::Instant::now() + timeout.min(bound);
        let (done_tx, done_rx) = std::sync::mpsc::sync_channel(1);
        if self.tx.try_send(LiveCmd::Flush(done_tx)).is_err() {
            return Err(SinkFlushError::failed("the viewer does not keep up (queue full)"));
        }
        loop {
            match done_rx.recv_timeout(Duration::from_millis(50)) {
                Ok(r) => return r,
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(SinkFlushError::failed("the live-viewer thread ended"));
                }
                Err(RecvTimeoutError::Timeout) => {
                    let signalled =
                        !signalled_before && crate::base::interrupt::requested().is_some();
                    if signalled || std::time::Instant::now() >= deadline {
                        return Err(SinkFlushError::Timeout);
                    }
                }
            }
        }
    }
}

/// Whether something accepts TCP connections at a proxy URL's host and port (within
/// [`LIVE_CONNECT_TIMEOUT`]); the reason when not.
fn reachable(uri: &rerun::external::re_uri::ProxyUri) -> Result<(), String> {
    use std::net::ToSocketAddrs;
    let hostport = format!("{}:{}", uri.origin.host, uri.origin.port);
    let addrs: Vec<_> =
        hostport.to_socket_addrs().map_err(|e| format!("{hostport}: {e}"))?.collect();
    let mut why = format!("{hostport}: no address");
    for a in addrs {
        match std::net::TcpStream::connect_timeout(&a, LIVE_CONNECT_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(e) => why = format!("{a}: {e}"),
        }
    }
    Err(why)
}

/// Waits up to [`SPAWN_BIND_TIMEOUT`] for a spawned viewer to listen on `port`; gives up early
/// on SIGINT/SIGTERM.
fn wait_for_viewer(port: u16) -> bool {
    let addr = std::net::SocketAddr::from(([127, 0, 0, 1], port));
    let start = std::time::Instant::now();
    while start.elapsed() < SPAWN_BIND_TIMEOUT && crate::base::interrupt::requested().is_none() {
        if std::net::TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_ok() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    false
}

/// The sinks of a recording.
pub struct Opened {
    pub stream: RecordingStream,
    pub file: Option<(PathBuf, PathBuf)>,
    /// The live viewer's URL and the count of messages it did not take.
    pub live: Option<(String, std::sync::Arc<std::sync::atomic::AtomicU64>)>,
    pub warnings: Vec<String>,
}

/// Sets up the sinks: the file under `dir` (if any) and the live viewer (if any). A malformed
/// URL or a viewer that cannot be started is bad input; a viewer that is not listening costs a
/// warning and the run goes on without it.
pub fn open_stream(
    name: &str,
    dir: Option<&Path>,
    live: Option<&Live>,
    layout: &crate::output::blueprint::Layout,
) -> Result<Opened, RigError> {
    use rerun::external::re_uri::{ProxyUri, RedapUri};
    let mut sinks: Vec<Box<dyn LogSink>> = Vec::new();
    let mut warnings = Vec::new();
    let parse = |url: &str, what: &str| -> Result<ProxyUri, RigError> {
        match url.parse::<RedapUri>() {
            Ok(RedapUri::Proxy(uri)) => Ok(uri),
            Ok(_) => Err(RigError::input(format!(
                "{what} {url:?}: not a viewer proxy URL (expected e.g. rerun+http://127.0.0.1:9876/proxy)"
            ))),
            Err(e) => Err(RigError::input(format!(
                "{what} {url:?}: {e} (expected e.g. rerun+http://127.0.0.1:9876/proxy)"
            ))),
        }
    };
    let target = match live {
        None => None,
        Some(Live::Connect(url)) => {
            let uri = parse(url, "--connect")?;
            match reachable(&uri) {
                Ok(()) => Some((url.clone(), uri)),
                Err(why) => {
                    warnings.push(format!("live viewer: --connect {url}: not reachable ({why}); running without a live view"));
                    None
                }
            }
        }
        Some(Live::Spawn { executable, port }) => {
            let port = port.unwrap_or(DEFAULT_VIEWER_PORT);
            let opts = rerun::SpawnOptions {
                executable_path: executable.clone(),
                port,
                wait_for_bind: false,
                ..Default::default()
            };
            let info = rerun::spawn(&opts).map_err(|e| {
                RigError::input(format!(
                    "--spawn: cannot start the rerun viewer: {e}\n(install the matching viewer with `pip install rerun-sdk==0.36.3`, or use --connect URL)"
                ))
            })?;
            let url = format!("rerun+http://127.0.0.1:{}/proxy", info.port);
            if wait_for_viewer(info.port) {
                Some((url.clone(), parse(&url, "--spawn")?))
            } else {
                warnings.push(format!(
                    "live viewer: --spawn: the viewer did not listen on port {} within {} s (no display?); running without a live view",
                    info.port,
                    SPAWN_BIND_TIMEOUT.as_secs()
                ));
                None
            }
        }
    };
    let live = target.map(|(url, uri)| {
        let (sink, dropped) = LiveSink::new(Box::new(rerun::sink::GrpcSink::new(uri)));
        sinks.push(Box::new(sink));
        (url, dropped)
    });
    for w in &warnings {
        eprintln!("rig: warning: {w}");
    }
    // The file last: a viewer that cannot be reached leaves nothing on disk.
    let mut file = None;
    if let Some(dir) = dir {
        let path = dir.join(format!("{name}.rrd"));
        let partial = dir.join(format!("{name}.rrd.partial"));
        let sink = rerun::sink::FileSink::new(&partial).map_err(|e| {
            RigError::other(format!("{}: cannot create recording: {e}", partial.display()))
        })?;
        sinks.push(Box::new(sink));
        file = Some((partial, path));
    }
    let stream = RecordingStreamBuilder::new(crate::output::blueprint::APP_ID)
        .recording_name(name)
        .set_sinks(sinks)
        .map_err(rec_err)?;
    layout.send(&stream).map_err(rec_err)?;
    Ok(Opened { stream, file, live, warnings })
}

impl Opened {
    /// Flushes and closes the sinks, renames the file into place; returns the file's path if
    /// one was written, and the warnings (those about the live view added: a viewer that did
    /// not take everything costs at most the live flush bound, never the file).
    pub fn close(self) -> Result<(Option<PathBuf>, Vec<String>), RigError> {
        let flushed = self.stream.flush_blocking();
        let mut warnings = self.warnings;
        let earlier = warnings.len();
        if let Some((url, dropped)) = &self.live {
            let dropped = dropped.load(std::sync::atomic::Ordering::Relaxed);
            let file = if self.file.is_some() { "; the file is complete" } else { "" };
            if let Err(e) = &flushed {
                warnings.push(format!("live viewer {url}: did not take all data ({e}){file}"));
            } else if dropped > 0 {
                warnings.push(format!(
                    "live viewer {url}: too slow, {dropped} messages not shown{file}"
                ));
            }
            for w in warnings.iter().skip(earlier) {
                eprintln!("rig: warning: {w}");
            }
        } else {
            flushed.map_err(rec_err)?;
        }
        drop(self.stream);
        match self.file {
            Some((partial, path)) => {
                std::fs::rename(&partial, &path).map_err(|e| {
                    RigError::other(format!("{}: cannot rename recording: {e}", path.display()))
                })?;
                Ok((Some(path), warnings))
            }
            None => Ok((None, warnings)),
        }
    }
}

/// Sends `n` scalars per row (`values` row after row) at `times` (s) on the `sim_time`
/// timeline, as one columnar chunk.
pub fn send_scalars(
    stream: &RecordingStream,
    path: &str,
    times: &[f64],
    values: Vec<f64>,
    n: usize,
) -> Result<(), RigError> {
    let col = rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
    let cols = rerun::Scalars::new(values)
        .columns(std::iter::repeat_n(n, times.len()))
        .map_err(rec_err)?;
    stream.send_columns(path, [col], cols).map_err(rec_err)
}

/// One row of 2-D points read back: (sim_time in s, the row's positions).
pub type PointRow = (f64, Vec<[f32; 2]>);

/// What a recording holds, read back through rerun's own decoder.
#[derive(Debug, Clone, Default)]
pub struct RrdContents {
    /// Rows per entity path, temporal data of the recording store only.
    pub temporal_rows: std::collections::BTreeMap<String, usize>,
    /// Entity paths with static data (recording store).
    pub static_entities: std::collections::BTreeSet<String>,
    /// Entity paths in blueprint stores (the layout).
    pub blueprint_entities: std::collections::BTreeSet<String>,
    /// Scalar rows per entity: (sim_time in s, one value per line), in file order.
    pub scalars: std::collections::BTreeMap<String, Vec<(f64, Vec<f64>)>>,
    /// 2-D point rows per entity, in file order.
    pub points2d: std::collections::BTreeMap<String, Vec<PointRow>>,
    /// The layout's view titles (blueprint stores).
    pub view_names: std::collections::BTreeSet<String>,
    /// Messages decoded.
    pub messages: usize,
}

/// Decodes every message of an `.rrd` file; fails on any decoding error.
pub fn read_back(path: &Path) -> Result<RrdContents, String> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let scalar_component = rerun::Scalars::descriptor_scalars().component;
    let points_component = rerun::Points2D::descriptor_positions().component;
    let name_component =
        rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint::descriptor_display_name()
            .component;
    let sim_time = rerun::TimelineName::from_static_str("sim_time");
    let mut out = RrdContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| format!("{}: {e}", path.display()))?;
        out.messages += 1;
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            let chunk =
                Chunk::from_arrow_msg(&arrow).map_err(|e| format!("{}: {e}", path.display()))?;
            let entity = chunk.entity_path().to_string();
            let entity = entity.trim_start_matches('/').to_string();
            if store.kind() == rerun::StoreKind::Blueprint {
                for names in chunk.iter_slices::<String>(name_component) {
                    out.view_names.extend(names.iter().map(|n| n.to_string()));
                }
                out.blueprint_entities.insert(entity);
            } else if chunk.is_static() {
                out.static_entities.insert(entity);
            } else {
                *out.temporal_rows.entry(entity.clone()).or_default() += chunk.num_rows();
                if let Some(times) = chunk.timelines().get(&sim_time) {
                    let times = times.times_raw().to_vec();
                    let rows: Vec<Vec<f64>> =
                        chunk.iter_slices::<f64>(scalar_component).map(|s| s.to_vec()).collect();
                    if !rows.is_empty() {
                        let e = out.scalars.entry(entity.clone()).or_default();
                        e.extend(times.iter().zip(rows).map(|(&ns, v)| (ns as f64 * 1e-9, v)));
                    }
                    let points: Vec<Vec<[f32; 2]>> = chunk
                        .iter_slices::<[f32; 2]>(points_component)
                        .map(|s| s.to_vec())
                        .collect();
                    if !points.is_empty() {
                        let e = out.points2d.entry(entity).or_default();
                        e.extend(times.iter().zip(points).map(|(&ns, v)| (ns as f64 * 1e-9, v)));
                    }
                }
            }
        }
    }
    Ok(out)
}
