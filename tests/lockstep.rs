//! `rig serve`: a correction law from outside the rig over the lock-step socket
//! (docs/lockstep.md), driven by the shipped clients (Python, C) and by test clients that
//! misbehave.

mod common;

use common::{out_dir, read_json, repo, rig_cmd};
use gyro_rig::instruments::directional_gyro::outside::wire::{self as gyro, FRAMES, GyroFrame};
use gyro_rig::transport::wire::{self, Frame};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// 60 s of the paper's positional case (Δ = 0): the estimation window 30–60 s holds four
/// rolling periods, a real drift estimate at a fifth of the default run's cost.
const SHORT: &str = "sim.duration_s=60";

/// Starts `rig serve` of the short positional case on a free port with extra arguments; returns
/// it and the address it printed on stderr (the rest of stderr is drained in a thread into the
/// returned handle).
fn serve(
    out: &std::path::Path,
    extra: &[&str],
) -> (Child, String, std::thread::JoinHandle<String>) {
    serve_case(&["--mode".into(), "positional".into(), "--set".into(), SHORT.into()], out, extra)
}

/// [`serve`] of the case `case` (its scenario flags).
fn serve_case(
    case: &[std::ffi::OsString],
    out: &std::path::Path,
    extra: &[&str],
) -> (Child, String, std::thread::JoinHandle<String>) {
    let mut child = rig_cmd()
        .arg("serve")
        .args(case)
        .args(["--listen", "127.0.0.1:0", "--json", "--no-record", "--no-plots"])
        .arg("--out")
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    err.read_line(&mut line).unwrap();
    let addr = line
        .strip_prefix("rig serve: listening on ")
        .and_then(|r| r.split_whitespace().next())
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    let rest = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    (child, addr, rest)
}

fn reference_drift() -> f64 {
    reference_drift_with(&[])
}

/// `rig run --mode positional` over the short run with extra `--set`s: its drift.
fn reference_drift_with(sets: &[&str]) -> f64 {
    // A directory per call: tests run in parallel.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let out = out_dir(&format!(
        "lockstep-reference-{}",
        N.fetch_add(1, std::sync::atomic::Ordering::SeqCst)
    ));
    let o = rig_cmd()
        .args([
            "run",
            "--mode",
            "positional",
            "--set",
            SHORT,
            "--json",
            "--no-record",
            "--no-plots",
            "--out",
        ])
        .arg(&out)
        .args(sets.iter().flat_map(|s| ["--set", s]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["drift_deg_per_h"].as_f64().unwrap()
}

fn wait_with_timeout(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        assert!(t0.elapsed() < limit, "rig serve did not end within {limit:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The Python client applying the positional law over the socket gives `rig run --mode
/// positional`'s drift to 1e-9 relative (the same law on the same readings: the torques are
/// computed with the same operations, so the runs agree to rounding or better), prints it as
/// its last line, and the summary's provenance names the client.
#[test]
fn python_client_reproduces_the_built_in_law() {
    let reference = reference_drift();
    let out = out_dir("lockstep-python");
    let (mut rig, addr, err) = serve(&out, &[]);
    let client = Command::new("python3")
        .arg(repo("examples/lockstep_positional.py"))
        .arg(&addr)
        .arg("--quiet")
        .output()
        .unwrap();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(120));
    let err = err.join().unwrap();
    assert!(status.success(), "rig serve: {status:?}\n{err}");
    assert!(client.status.success(), "client: {}", String::from_utf8_lossy(&client.stderr));
    let text = String::from_utf8(client.stdout).unwrap();
    let last: f64 = text.lines().last().unwrap().trim().parse().unwrap();
    assert!(
        (last - reference).abs() <= 1e-9 * reference.abs(),
        "client printed {last}, rig run {reference}"
    );
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    let drift = sum["drift_deg_per_h"].as_f64().unwrap();
    assert!((drift - reference).abs() <= 1e-9 * reference.abs(), "serve {drift}, run {reference}");
    let prov = sum["provenance"]["controller"].as_str().unwrap();
    assert!(prov.contains("examples/lockstep_positional.py"), "{prov}");
    let c = &sum["controller"];
    // One answer per rig step (no correction.sample_hz): 60 s / (1/300 s).
    assert_eq!(c["control_periods"].as_u64(), Some(18_000), "{c}");
    assert_eq!(c["answers"].as_u64(), Some(18_000), "{c}");
    assert_eq!(c["overruns"].as_u64(), Some(0));
}

/// The other parts of the rig with an outside law: a 50-Hz digital controller on the 300-Hz
/// plant, a torque limit that clamps the client's torques, the pendulum sensor with noise,
/// rolling at Δ = 90° and a coordinated turn. The client meets exactly what the built-in law
/// meets: the same drift to 1e-9 relative, one observation per control period (60 s × 50 Hz).
#[test]
fn python_client_meets_the_digital_layer_and_the_sensor_chain() {
    let sets = [
        "correction.sample_hz=50",
        "correction.max_torque_n_m=2e-6",
        "sensor.kind=pendulum",
        "sensor.noise_deg_rms=0.01",
        "motion.roll_phase_deg=90",
        "vehicle.speed_m_s=10",
        "vehicle.profile=[{t_s = 0, turn_rate_deg_s = 1}]",
    ];
    let reference = reference_drift_with(&sets);
    let out = out_dir("lockstep-everything");
    let extra: Vec<&str> = sets.iter().flat_map(|s| ["--set", s]).collect();
    let (mut rig, addr, err) = serve(&out, &extra);
    let client = Command::new("python3")
        .arg(repo("examples/lockstep_positional.py"))
        .arg(&addr)
        .arg("--quiet")
        .output()
        .unwrap();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(120));
    assert!(status.success(), "{}", err.join().unwrap());
    assert!(client.status.success());
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    let drift = sum["drift_deg_per_h"].as_f64().unwrap();
    assert!((drift - reference).abs() <= 1e-9 * reference.abs(), "serve {drift}, run {reference}");
    assert_eq!(sum["controller"]["control_periods"].as_u64(), Some(3000));
    assert_eq!(sum["sensor"], "pendulum");
}

/// The C client, compiled here with the system's C compiler, gives the same drift.
#[test]
fn c_client_reproduces_the_built_in_law() {
    let bin = out_dir("lockstep-c").join("lockstep_client");
    let cc = Command::new("cc")
        .args(["-O2", "-Wall", "-Werror", "-o"])
        .arg(&bin)
        .arg(repo("examples/lockstep_client.c"))
        .output()
        .unwrap();
    assert!(cc.status.success(), "cc: {}", String::from_utf8_lossy(&cc.stderr));
    let out = out_dir("lockstep-c-run");
    let (mut rig, addr, err) = serve(&out, &[]);
    let (host, port) = addr.rsplit_once(':').unwrap();
    let client = Command::new(&bin).args([host, port]).output().unwrap();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(120));
    assert!(status.success(), "{}", err.join().unwrap());
    assert!(client.status.success(), "{}", String::from_utf8_lossy(&client.stderr));
    // The C client prints the summary JSON the end frame carried.
    let sum: serde_json::Value = serde_json::from_slice(&client.stdout).unwrap();
    let reference = reference_drift();
    let drift = sum["drift_deg_per_h"].as_f64().unwrap();
    assert!(
        (drift - reference).abs() <= 1e-9 * reference.abs(),
        "C client {drift}, rig run {reference}"
    );
    assert!(sum["provenance"]["controller"].as_str().unwrap().contains("lockstep_client.c"));
}

/// A client killed mid-run (SIGKILL, no goodbye) ends the run with exit code 4, the summary
/// of the part that ran written and marked, and no panic.
#[test]
fn killed_client_leaves_partial_results_and_exit_4() {
    let out = out_dir("lockstep-killed");
    let (mut rig, addr, err) = serve(&out, &[]);
    let mut client = Command::new("python3")
        .arg(repo("examples/lockstep_positional.py"))
        .arg(&addr)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The client's first stderr line comes after the hellos: the run is under way; kill it a
    // little later, mid-run (60 s simulated take several seconds of answers).
    let mut first = String::new();
    BufReader::new(client.stderr.take().unwrap()).read_line(&mut first).unwrap();
    assert!(first.starts_with("lockstep: paper-positional-phase0"), "{first}");
    std::thread::sleep(Duration::from_millis(300));
    client.kill().unwrap();
    client.wait().unwrap();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(60));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(4), "{err}");
    assert!(err.contains("stopped") && err.contains("disconnected"), "{err}");
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    let t = sum["sim_time_s"].as_f64().unwrap();
    assert!((0.0..60.0).contains(&t), "partial run of {t} s");
    assert!(sum["stopped_by_controller"].as_str().unwrap().contains("disconnected"), "{sum}");
    assert_eq!(sum["controller"]["ended"]["cause"], "disconnected");
}

/// A client that closes after a known number of answers: the run stops at that control
/// instant exactly (t = N·dt), exit 4.
#[test]
fn client_leaving_after_n_answers_stops_the_run_there() {
    let out = out_dir("lockstep-leave");
    let (mut rig, addr, err) = serve(&out, &[]);
    let client = Command::new("python3")
        .arg(repo("examples/lockstep_positional.py"))
        .args([&addr, "--quiet", "--stop-after", "3000"])
        .output()
        .unwrap();
    assert!(client.status.success());
    let status = wait_with_timeout(&mut rig, Duration::from_secs(60));
    assert_eq!(status.code(), Some(4), "{}", err.join().unwrap());
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    assert_eq!(sum["steps"].as_u64(), Some(3000));
    assert_eq!(sum["controller"]["answers"].as_u64(), Some(3000));
}

/// A frame as a test client reads it: the directional gyro's own, or a shared one.
#[derive(Debug)]
enum Got {
    Gyro(GyroFrame),
    Shared(Frame),
}

/// The first frame of `buf` (the shared codec with the gyro's dialect), the gyro's decoded.
fn decode(buf: &[u8]) -> Result<Option<(Got, usize)>, wire::WireError> {
    Ok(wire::decode(buf, Some(&FRAMES))?.map(|(f, used)| match gyro::of(&f) {
        Some(g) => (Got::Gyro(g), used),
        None => (Got::Shared(f), used),
    }))
}

/// A test client: connects, takes the hello, gives its own.
fn connect(addr: &str, name: &str) -> (TcpStream, gyro::Hello) {
    let mut s = TcpStream::connect(addr).unwrap();
    let mut buf = Vec::new();
    let hello = loop {
        let mut chunk = [0u8; 65536];
        let n = s.read(&mut chunk).unwrap();
        assert!(n > 0);
        buf.extend_from_slice(&chunk[..n]);
        if let Some((Got::Gyro(GyroFrame::Hello(h)), _)) = decode(&buf).unwrap() {
            break h;
        }
    };
    s.write_all(&wire::encode(&Frame::ClientHello(name.into()))).unwrap();
    (s, hello)
}

/// A client that never answers: `--timeout-s` ends the run, exit 4, cause "timeout".
#[test]
fn silent_client_times_out() {
    let out = out_dir("lockstep-silent");
    let (mut rig, addr, err) = serve(&out, &["--timeout-s", "0.5"]);
    let (s, hello) = connect(&addr, "silent");
    assert_eq!(hello.h_n_m_s, 0.05);
    assert_eq!(hello.epsilon_per_s, 0.1);
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    drop(s);
    assert_eq!(status.code(), Some(4), "{}", err.join().unwrap());
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    assert_eq!(sum["controller"]["ended"]["cause"], "timeout");
    assert_eq!(sum["steps"].as_u64(), Some(0));
}

/// Garbage after the hello: random bytes, and frames with valid headers and random payloads,
/// each against a fresh `rig serve`: every one ends with exit 4 (never a panic's 101) and a
/// summary naming a protocol error or a disconnection.
#[test]
fn garbage_ends_the_run_cleanly() {
    let mut g = gyro_rig::base::rng::SplitMix64::new(2025);
    for case in 0..6 {
        let out = out_dir(&format!("lockstep-garbage-{case}"));
        let (mut rig, addr, err) = serve(&out, &["--timeout-s", "2"]);
        let (mut s, _) = connect(&addr, "garbage");
        let n = 1 + (g.next_u64() % 200) as usize;
        let mut bytes: Vec<u8> = (0..n).map(|_| g.next_u64() as u8).collect();
        if case % 2 == 1 && n >= 8 {
            bytes[..4].copy_from_slice(&((n - 4) as u32).to_le_bytes());
            bytes[4..6].copy_from_slice(&wire::VERSION.to_le_bytes());
            bytes[6..8].copy_from_slice(&(1 + (g.next_u64() % 5) as u16).to_le_bytes());
        }
        let _ = s.write_all(&bytes);
        let _ = s.shutdown(std::net::Shutdown::Write);
        let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
        let err = err.join().unwrap();
        assert_eq!(status.code(), Some(4), "case {case} ({bytes:02x?}): {err}");
        let sum = read_json(&out.join("paper-positional-phase0.json"));
        let cause = sum["controller"]["ended"]["cause"].as_str().unwrap().to_string();
        assert!(["protocol error", "disconnected", "timeout"].contains(&cause.as_str()), "{cause}");
    }
}

/// `--realtime --start wait`: simulated time keeps to the wall clock from the client's first
/// instant (2 s of it takes at least 2 s), and
/// the summary holds the overruns and the lateness distribution; a client that answers one
/// control period in 30 late by 30 ms (deadline 10 ms) has at least those counted as overruns.
#[test]
fn realtime_counts_overruns_and_lateness() {
    let out = out_dir("lockstep-realtime");
    // The later --set wins over serve()'s 60 s.
    let extra = [
        "--set",
        "sim.duration_s=2",
        "--set",
        "sim.settle_s=0",
        "--realtime",
        "--start",
        "wait",
        "--deadline-ms",
        "10",
    ];
    let (mut rig, addr, _err) = serve(&out, &extra);
    let (mut s, hello) = connect(&addr, "slow every 30th");
    let t0 = Instant::now();
    let mut delayed = 0;
    let (_, status_frame) = answer_all(&mut s, &hello, |o| {
        if o.sample % 30 == 29 {
            std::thread::sleep(Duration::from_millis(30));
            delayed += 1;
        }
    });
    let wall = t0.elapsed().as_secs_f64();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    assert!(status.success(), "{status:?}");
    assert_eq!(status_frame.status, 0);
    // Paced: 2 s simulated cannot take less than 2 s of wall clock (less the first instant's
    // and the last period's: 1/300 s).
    assert!(wall > 2.0 - 2.0 / 300.0, "2 s simulated in {wall} s of wall clock");
    let sum: serde_json::Value = serde_json::from_str(&status_frame.summary_json).unwrap();
    let c = &sum["controller"];
    assert_eq!(c["realtime"], true);
    assert_eq!(c["deadline_ms"].as_f64(), Some(10.0));
    assert_eq!(c["control_periods"].as_u64(), Some(600));
    let overruns = c["overruns"].as_u64().unwrap();
    assert!(
        overruns >= delayed,
        "{overruns} overruns, {delayed} answers delayed past the deadline: {c}"
    );
    let lat = &c["lateness_ms"];
    let (p50, p99, max) =
        (lat["p50"].as_f64().unwrap(), lat["p99"].as_f64().unwrap(), lat["max"].as_f64().unwrap());
    assert!(p50 <= p99 && p99 <= max, "{lat}");
    // The delayed answers are at least 30 ms late: the maximum shows them, and the round trip
    // (the client's part) holds them; the first one is listed.
    assert!(max >= 30.0, "{lat}");
    assert!(c["round_trip_ms"]["max"].as_f64().unwrap() >= 30.0, "{c}");
    let listed: Vec<u64> =
        c["overrun_samples"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    assert!(listed.contains(&29), "{c}");
}

/// Answers every observation with the positional law until the end frame, `before(o)` first;
/// returns the first observation's time (s) and the end frame.
fn answer_all(
    s: &mut TcpStream,
    hello: &gyro::Hello,
    mut before: impl FnMut(&gyro::Observation),
) -> (f64, wire::End) {
    let k = hello.epsilon_per_s * hello.h_n_m_s;
    let mut buf = Vec::new();
    let mut first_t_s = None;
    loop {
        let mut chunk = [0u8; 65536];
        let n = s.read(&mut chunk).unwrap();
        assert!(n > 0, "rig closed without an end frame");
        buf.extend_from_slice(&chunk[..n]);
        while let Some((f, used)) = decode(&buf).unwrap() {
            buf.drain(..used);
            match f {
                Got::Gyro(GyroFrame::Observation(o)) => {
                    first_t_s.get_or_insert(o.t_s);
                    before(&o);
                    let t = gyro::Torques {
                        sample: o.sample,
                        outer_n_m: -(k * o.reading_rad),
                        inner_n_m: 0.0,
                    };
                    // The rig may have ended the run already (a late answer to its last
                    // instant): its end frame is still to be read.
                    let _ = s.write_all(&gyro::encode(&GyroFrame::Torques(t)));
                }
                Got::Shared(Frame::End(e)) => {
                    return (first_t_s.expect("observations before the end"), e);
                }
                other => panic!("unexpected {other:?}"),
            }
        }
    }
}

/// `--realtime` starts free-running: the plant runs, paced, before any client; a client that
/// connects 1 s later gets its first observation at about t = 1 s of simulated time (less the
/// rig's set-up after its "listening" line: at most a few tenths of a second), takes over with
/// its first answer, and the summary records when. The run still has every control instant
/// (3 s × 300 Hz), of which the client saw those from its connection on.
#[test]
fn realtime_starts_free_running_until_the_client_answers() {
    let out = out_dir("lockstep-free-start");
    let extra = ["--set", "sim.duration_s=3", "--set", "sim.settle_s=0", "--realtime"];
    let (mut rig, addr, err) = serve(&out, &extra);
    std::thread::sleep(Duration::from_secs(1));
    let (mut s, hello) = connect(&addr, "late starter");
    let (first_t_s, end) = answer_all(&mut s, &hello, |_| {});
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert!(status.success(), "{err}");
    // sim.settle_s = 0: the estimates include the free-running second, and stderr says so.
    assert!(err.contains("the client took over at t = "), "{err}");
    assert!(err.contains("the estimates include the time before"), "{err}");
    assert_eq!(end.status, 0);
    let sum: serde_json::Value = serde_json::from_str(&end.summary_json).unwrap();
    let c = &sum["controller"];
    assert_eq!(c["start"], "free");
    assert!(first_t_s > 0.5 && first_t_s < 3.0, "first observation at t = {first_t_s} s: {c}");
    let connected = c["connected_t_s"].as_f64().unwrap();
    let first_answer = c["first_answer_t_s"].as_f64().unwrap();
    assert_eq!(connected, first_t_s, "{c}");
    assert!(first_answer >= first_t_s, "{c}");
    assert_eq!(c["control_periods"].as_u64(), Some(900));
    // One observation per control instant from the connection on: 900 − connected/dt.
    let before = (connected * 300.0).round() as u64;
    assert_eq!(c["observations"].as_u64(), Some(900 - before), "{c}");
    assert_eq!(sum["steps"].as_u64(), Some(900));
}

/// `--start free` without `--realtime` is refused (exit 2) naming both flags: nothing would
/// pace the plant before the client.
#[test]
fn free_start_needs_realtime() {
    let o = rig_cmd()
        .args(["serve", "--mode", "positional", "--listen", "127.0.0.1:0", "--start", "free"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--start free needs --realtime"), "{err}");
}

/// A free start with no client at all: `--timeout-s` (0.5 s of the paced run) ends it with
/// exit 4 and the partial results of the time it ran alone.
#[test]
fn free_start_without_a_client_times_out_with_partial_results() {
    let out = out_dir("lockstep-free-timeout");
    let extra = [
        "--set",
        "sim.duration_s=10",
        "--set",
        "sim.settle_s=0",
        "--realtime",
        "--timeout-s",
        "0.5",
    ];
    let (mut rig, _addr, err) = serve(&out, &extra);
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(4), "{err}");
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    let t = sum["sim_time_s"].as_f64().unwrap();
    // Paced: 0.5 s on the wall clock is 0.5 s simulated, and the stop comes at the next
    // control instant (1/300 s later), or later on a loaded machine.
    assert!((0.5..5.0).contains(&t), "stopped at t = {t} s");
    let c = &sum["controller"];
    assert_eq!(c["ended"]["cause"], "timeout");
    assert_eq!(c["first_answer_t_s"], serde_json::Value::Null);
    assert_eq!(c["observations"].as_u64(), Some(0));
    assert!(sum["provenance"]["controller"].as_str().unwrap().contains("no client"), "{sum}");
}

/// A free start that reaches the run's end without any client (the scenario shorter than
/// `--timeout-s`): the whole run is kept, but it tested no controller: exit 4.
#[test]
fn free_start_that_never_gets_a_client_exits_4() {
    let out = out_dir("lockstep-free-alone");
    let extra = ["--set", "sim.duration_s=1", "--set", "sim.settle_s=0", "--realtime"];
    let (mut rig, _addr, err) = serve(&out, &extra);
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(4), "{err}");
    assert!(err.contains("without the client's control"), "{err}");
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    assert_eq!(sum["steps"].as_u64(), Some(300));
    assert_eq!(sum["controller"]["first_answer_t_s"], serde_json::Value::Null);
}

/// Sends SIGINT to a child process.
fn interrupt(child: &Child) {
    // SAFETY: kill only sends a signal to the child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) }, 0);
}

/// Ctrl-C while `rig serve` waits for its client: exit 130 as an interrupted `rig run`. With
/// the default start (wait) no run has started: nothing is written, stderr says so. With a
/// free start the plant has been running: its partial results are kept, marked interrupted.
#[test]
fn sigint_before_the_client_connects_exits_130() {
    let out = out_dir("lockstep-sigint-wait");
    let (mut rig, _addr, err) = serve(&out, &[]);
    std::thread::sleep(Duration::from_millis(200));
    interrupt(&rig);
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("SIGINT before a client connected"), "{err}");
    assert!(!out.join("paper-positional-phase0.json").exists());

    let out = out_dir("lockstep-sigint-free");
    let extra = ["--set", "sim.duration_s=10", "--set", "sim.settle_s=0", "--realtime"];
    let (mut rig, _addr, err) = serve(&out, &extra);
    std::thread::sleep(Duration::from_millis(500));
    interrupt(&rig);
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    assert_eq!(status.code(), Some(130), "{}", err.join().unwrap());
    let sum = read_json(&out.join("paper-positional-phase0.json"));
    assert_eq!(sum["interrupted"], true);
    let t = sum["sim_time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < 10.0, "interrupted at t = {t} s");
    assert_eq!(sum["controller"]["first_answer_t_s"], serde_json::Value::Null);
}

/// `rig serve` of the scenario whose deck moves as its client says (protocol version 2's
/// motion frames), with extra arguments.
fn serve_inputs(
    out: &std::path::Path,
    extra: &[&str],
) -> (Child, String, std::thread::JoinHandle<String>) {
    let file = repo("examples/cosim/ship-inputs-positional.toml");
    serve_case(&["--scenario".into(), file.into_os_string()], out, extra)
}

/// A client of protocol version 1 (its hello's version field 1) is refused before the run
/// starts: exit 4, nothing written, and stderr says what version 2 changed.
#[test]
fn a_version_1_client_is_refused_with_the_reason() {
    let out = out_dir("lockstep-version-1");
    let (mut rig, addr, err) = serve(&out, &["--timeout-s", "5"]);
    let (mut s, _) = {
        let mut s = TcpStream::connect(&addr).unwrap();
        let mut buf = Vec::new();
        let hello = loop {
            let mut chunk = [0u8; 65536];
            let n = s.read(&mut chunk).unwrap();
            buf.extend_from_slice(&chunk[..n]);
            if let Some((Got::Gyro(GyroFrame::Hello(h)), _)) = decode(&buf).unwrap() {
                break h;
            }
        };
        (s, hello)
    };
    let mut old = wire::encode(&Frame::ClientHello("a version-1 client".into()));
    old[4..6].copy_from_slice(&1u16.to_le_bytes());
    s.write_all(&old).unwrap();
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(4), "{err}");
    assert!(
        err.contains("protocol version 1: an older client")
            && err.contains("version 2")
            && err.contains("motion frames"),
        "{err}"
    );
    assert!(!out.join("ship-inputs-positional.json").exists());
}

/// A motion from the client is exchanged in lock-step only: `--realtime` is refused before
/// the rig listens (exit 2), naming why and the file, for the directional gyro (its own
/// dialect) and the gyro-compass (its controller interface) alike.
#[test]
fn a_motion_from_the_client_refuses_realtime() {
    for file in ["ship-inputs-positional.toml", "ship-inputs-compass.toml"] {
        let o = rig_cmd()
            .arg("serve")
            .arg("--scenario")
            .arg(repo(&format!("examples/cosim/{file}")))
            .args(["--listen", "127.0.0.1:0", "--realtime", "--no-record", "--no-plots"])
            .arg("--out")
            .arg(out_dir("lockstep-inputs-realtime"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {err}");
        assert!(
            err.contains(&format!("{file}: motion.source = \"inputs\" with --realtime")),
            "{err}"
        );
        assert!(!err.contains("listening on"), "{file}: refused after listening: {err}");
    }
}

/// A client that answers the rig's second motion request with torques ends the run as a
/// protocol error: exit 4, the partial results kept, the summary naming what came instead.
#[test]
fn a_wrong_answer_to_a_motion_request_ends_the_run() {
    let out = out_dir("lockstep-motion-wrong");
    let (mut rig, addr, err) = serve_inputs(&out, &["--timeout-s", "5"]);
    let (mut s, hello) = connect(&addr, "wrong motion");
    assert!(hello.scenario_json.contains("\"inputs\""), "{}", hello.scenario_json);
    let mut buf = Vec::new();
    'run: loop {
        let mut chunk = [0u8; 65536];
        let n = s.read(&mut chunk).unwrap();
        if n == 0 {
            break;
        }
        buf.extend_from_slice(&chunk[..n]);
        while let Ok(Some((f, used))) = decode(&buf) {
            buf.drain(..used);
            match f {
                Got::Shared(Frame::MotionRequest(m)) if m.request == 0 => {
                    let values = [0.0; gyro_rig::motion::received::N_INPUTS];
                    let motion = wire::Motion { request: 0, t_s: m.t_s, values };
                    s.write_all(&wire::encode(&Frame::Motion(Box::new(motion)))).unwrap();
                }
                Got::Shared(Frame::MotionRequest(m)) => {
                    let t = gyro::Torques { sample: m.request, outer_n_m: 0.0, inner_n_m: 0.0 };
                    let _ = s.write_all(&gyro::encode(&GyroFrame::Torques(t)));
                }
                Got::Gyro(GyroFrame::Observation(o)) => {
                    let t = gyro::Torques { sample: o.sample, outer_n_m: 0.0, inner_n_m: 0.0 };
                    let _ = s.write_all(&gyro::encode(&GyroFrame::Torques(t)));
                }
                Got::Shared(Frame::End(_)) => break 'run,
                _ => {}
            }
        }
    }
    let status = wait_with_timeout(&mut rig, Duration::from_secs(30));
    let err = err.join().unwrap();
    assert_eq!(status.code(), Some(4), "{err}");
    let sum = read_json(&out.join("ship-inputs-positional.json"));
    let stopped = sum["stopped_by_controller"].as_str().unwrap_or_default();
    assert!(stopped.contains("expected the motion for request 1, got torques"), "{sum}");
    assert_eq!(sum["controller"]["ended"]["cause"], "protocol error");
}
