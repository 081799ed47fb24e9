//! The command line through the real binary: bad input → exit 2 and nothing written;
//! divergence → exit 3 with partial results; SIGINT/SIGTERM → clean stop with partial results;
//! an existing output is not clobbered by bad input; repeated runs give identical numbers.

mod common;
use common::{out_dir, read_json, repo};
use gyro_rig::output::rerun as record;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

fn rig(args: &[&str]) -> Output {
    common::rig_cmd().args(args).output().expect("rig starts")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn phase0() -> String {
    repo("scenarios/paper-positional-phase0.toml").display().to_string()
}

/// Names of the files in a directory (sorted).
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// What a finished run leaves in its output directory: summary, recording, samples and the
/// plots.
fn run_outputs(name: &str) -> Vec<String> {
    let mut v: Vec<String> =
        ["json", "rrd", "samples.arrow"].map(|e| format!("{name}.{e}")).to_vec();
    v.extend(["azimuth.png", "azimuth.svg", "tilt.png", "tilt.svg"].map(|e| format!("{name}-{e}")));
    v.sort();
    v
}

/// A scenario file in a scratch directory.
fn write_scenario(dir: &Path, file: &str, text: &str) -> String {
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// One bad-input case: scenario text, extra arguments, fragments the message must contain.
struct Bad {
    what: &'static str,
    toml: &'static str,
    sets: &'static [&'static str],
    want: &'static [&'static str],
}

const BAD: &[Bad] = &[
    Bad {
        what: "malformed TOML",
        toml: "name = \"x\"\n[sim]\nduration_s = = 3\n",
        sets: &[],
        want: &["bad.toml:3:14", "line 3, column 14", "malformed TOML"],
    },
    Bad {
        what: "unknown key",
        toml: "[sim]\nduraton_s = 3.0\n",
        sets: &[],
        want: &["bad.toml", "sim.duraton_s", "unknown field", "duration_s"],
    },
    Bad {
        what: "wrong type",
        toml: "[sim]\nduration_s = \"long\"\n",
        sets: &[],
        want: &["sim.duration_s", "\"long\"", "expected a number"],
    },
    Bad {
        what: "non-finite number",
        toml: "[motion]\nroll_phase_deg = nan\n",
        sets: &[],
        want: &["motion.roll_phase_deg = NaN", "finite"],
    },
    Bad {
        what: "infinite duration",
        toml: "[sim]\nduration_s = inf\n",
        sets: &[],
        want: &["sim.duration_s = inf", "finite"],
    },
    Bad {
        what: "timestep = 0",
        toml: "[sim]\ntimestep_s = 0.0\n",
        sets: &[],
        want: &["sim.timestep_s = 0", "> 0"],
    },
    Bad {
        what: "timestep < 0",
        toml: "[sim]\ntimestep_s = -0.001\n",
        sets: &[],
        want: &["sim.timestep_s = -0.001", "> 0"],
    },
    Bad {
        what: "duration ≤ 0",
        toml: "[sim]\nduration_s = 0\n",
        sets: &[],
        want: &["sim.duration_s = 0", "> 0"],
    },
    Bad {
        what: "negative amplitude",
        toml: "[motion]\npitch_amplitude_deg = -2.0\n",
        sets: &[],
        want: &["motion.pitch_amplitude_deg = -2", "≥ 0"],
    },
    Bad {
        what: "settle ≥ duration",
        toml: "[sim]\nduration_s = 60.0\nsettle_s = 60.0\n",
        sets: &[],
        want: &["sim.settle_s = 60", "< sim.duration_s = 60"],
    },
    Bad {
        what: "coarse timestep",
        toml: "[sim]\ntimestep_s = 0.01\n",
        sets: &[],
        want: &[
            "sim.timestep_s = 0.01",
            "nutation",
            "ω·dt = 1.2510 exceeds 0.5",
            "largest safe timestep",
        ],
    },
    Bad {
        what: "unknown mode",
        toml: "[correction]\nmode = \"psitional\"\n",
        sets: &[],
        want: &["correction.mode", "psitional", "positional"],
    },
    Bad {
        what: "unknown sensor",
        toml: "[sensor]\nkind = \"laser\"\n",
        sets: &[],
        want: &["sensor.kind", "laser", "pendulum"],
    },
    Bad {
        what: "missing MJCF",
        toml: "[sim]\nmodel_path = \"no/such/model.xml\"\n",
        sets: &[],
        want: &["no/such/model.xml", "Error opening file"],
    },
    Bad {
        what: "bad --set syntax",
        toml: "",
        sets: &["--set", "motion.roll_phase_deg"],
        want: &["--set \"motion.roll_phase_deg\"", "KEY=VALUE"],
    },
    Bad {
        what: "bad --set key",
        toml: "",
        sets: &["--set", "motion.rol_phase_deg=90"],
        want: &["motion.rol_phase_deg", "--set", "unknown field"],
    },
    Bad {
        what: "bad --set value",
        toml: "",
        sets: &["--set", "sim.record_hz=-5"],
        want: &["sim.record_hz = -5", "> 0"],
    },
    Bad {
        what: "unsafe name",
        toml: "name = \"../elsewhere\"\n",
        sets: &[],
        want: &["name = \"../elsewhere\"", "output files"],
    },
    Bad {
        what: "turn ramps overlap",
        toml: "[vehicle]\nprofile = [{ t_s = 10.0, turn_rate_deg_s = 1.0 }, { t_s = 12.0 }]\n",
        sets: &[],
        want: &[
            "vehicle.profile[1].t_s = 12",
            "vehicle.profile[0]",
            "vehicle.turn_ramp_s = 5",
            "t_s ≥ 15",
        ],
    },
    Bad {
        what: "bank beyond 60°",
        toml: "[vehicle]\nspeed_m_s = 200.0\nprofile = [{ t_s = 10.0, turn_rate_deg_s = 5.0 }]\n",
        sets: &[],
        want: &[
            "vehicle.profile[0].turn_rate_deg_s = 5",
            "200 m/s",
            "±60°",
            "vehicle.bank = \"none\"",
        ],
    },
    Bad {
        what: "turn ramp ≤ 0",
        toml: "[vehicle]\nturn_ramp_s = 0.0\n",
        sets: &[],
        want: &["vehicle.turn_ramp_s = 0", "> 0"],
    },
    Bad {
        what: "unknown bank",
        toml: "[vehicle]\nbank = \"skid\"\n",
        sets: &[],
        want: &["vehicle.bank", "skid", "coordinated"],
    },
    // An enum key in the rig's words, not serde's ("data did not match any variant of untagged enum").
    Bad {
        what: "integral gain misspelt",
        toml: "[correction]\nintegral_gain = \"shuler\"\n",
        sets: &[],
        want: &["correction.integral_gain = \"shuler\"", "allowed: \"schuler\"", "1/s²"],
    },
    // Physical ranges: these used to pass and diverge within 0.01 s.
    Bad {
        what: "speed beyond √(g·R)",
        toml: "[vehicle]\nspeed_m_s = 1e9\n",
        sets: &[],
        want: &["vehicle.speed_m_s", "1e9", "7906"],
    },
    Bad {
        what: "instrument far above the deck",
        toml: "",
        sets: &["--set", "motion.offset_m=1e6"],
        want: &["motion.offset_m", "1e6", "100"],
    },
    // The instrument's physical ranges (src/config/ranges.rs says how each bound was chosen).
    Bad {
        what: "bearing damping of a brake",
        toml: "[gyro]\ninner_damping_n_m_s_rad = 0.5\n",
        sets: &[],
        want: &["gyro.inner_damping_n_m_s_rad = 0.5", "[0, 0.01]"],
    },
    Bad {
        what: "seized bearing",
        toml: "[gyro]\nouter_friction_n_m = 2.0\n",
        sets: &[],
        want: &["gyro.outer_friction_n_m = 2", "[0, 0.01]"],
    },
    Bad {
        what: "nutation kick near the rotor's speed",
        toml: "",
        sets: &["--set", "gyro.nutation_kick_rad_s=500"],
        want: &["gyro.nutation_kick_rad_s = 500", "[-10, 10]", "--set"],
    },
    Bad {
        what: "pendulum longer than the case",
        toml: "[gyro]\npendulum_length_m = 2.5\n",
        sets: &[],
        want: &["gyro.pendulum_length_m = 2.5", "(0, 0.1]"],
    },
    Bad {
        what: "pendulum far beyond critical damping",
        toml: "[gyro]\npendulum_damping_ratio = 7\n",
        sets: &[],
        want: &["gyro.pendulum_damping_ratio = 7", "[0, 2]"],
    },
    Bad {
        what: "turn faster than any vehicle",
        toml: "[vehicle]\nprofile = [{ t_s = 10.0, turn_rate_deg_s = 400.0 }]\n",
        sets: &[],
        want: &["vehicle.profile[0].turn_rate_deg_s = 400", "[−90, 90]"],
    },
];

/// Every bad input exits 2 with a message naming the file, key, value and range,
/// and creates nothing: the output directory does not even appear.
#[test]
fn bad_input_exits_2_names_key_and_writes_nothing() {
    let scratch = out_dir("cli-bad-input");
    for b in BAD {
        let file = write_scenario(&scratch, "bad.toml", b.toml);
        let out = scratch.join("out");
        let mut args = vec!["run", "--scenario", &file, "--out", out.to_str().unwrap()];
        args.extend_from_slice(b.sets);
        let o = rig(&args);
        let err = stderr(&o);
        println!("{}: {}", b.what, err.trim());
        assert_eq!(o.status.code(), Some(2), "{}: exit code; stderr: {err}", b.what);
        assert!(err.contains("bad.toml"), "{}: message does not name the file: {err}", b.what);
        for w in b.want {
            assert!(err.contains(w), "{}: message lacks {w:?}: {err}", b.what);
        }
        assert!(o.stdout.is_empty(), "{}: stdout not empty", b.what);
        assert!(!out.exists(), "{}: the output directory was created", b.what);
    }
}

/// An invalid MJCF file: MuJoCo's own parser message is passed on, exit 2.
#[test]
fn invalid_mjcf_passes_mujoco_message_on() {
    let scratch = out_dir("cli-bad-mjcf");
    let xml = scratch.join("broken.xml");
    std::fs::write(&xml, "<mujoco><worldbody><body></mujoco>\n").unwrap();
    let file = write_scenario(
        &scratch,
        "s.toml",
        &format!("[sim]\nmodel_path = {:?}\n", xml.display().to_string()),
    );
    let o = rig(&["check", &file]);
    let err = stderr(&o);
    println!("{err}");
    assert_eq!(o.status.code(), Some(2));
    assert!(err.contains("s.toml") && err.contains("broken.xml") && err.contains("XML"), "{err}");
}

/// A gyro-compass scenario given to a command it cannot serve (the FMU and `rig serve` of the
/// pendulous reference compass, which has no torquers for a law): exit 2, the scenario named
/// with the compass's own reason, before anything runs or is written. Sweep, compare and
/// analytic take it (tests/compass_tools.rs); the electric compass's law over `rig serve` is
/// tests/python/test_lockstep_instruments.py, in its FMU tests/python/test_fmu_instruments.py.
#[test]
fn outside_controller_commands_refuse_the_gyrocompass() {
    let compass = phase0().replace("paper-positional-phase0", "gyrocompass-settle-45N");
    let out = std::env::temp_dir().join(format!("rig-gyro-only-{}", std::process::id()));
    let out_s = out.display().to_string();
    let o = rig(&["fmu", "--scenario", &compass, "--out", &out_s]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "fmu: {err}");
    let pendulous = gyro_rig::instruments::gyrocompass::controller::NOT_ELECTRIC;
    assert!(err.contains("gyrocompass-settle-45N") && err.contains(pendulous), "fmu: {err}");
    assert!(!out.exists(), "fmu wrote {out_s}");
    // Analytic takes it, and runs nothing: the compass's closed forms.
    let o = rig(&["analytic", "--scenario", &compass]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["instrument"], "gyrocompass");
    assert!(v["period_s"].as_f64().is_some_and(|p| p > 5000.0), "{v}");
}

/// `--mode` with an unknown name: exit 2, the allowed names listed.
#[test]
fn unknown_mode_on_command_line_exits_2() {
    let scratch = out_dir("cli-bad-mode");
    let out = scratch.join("out");
    let o = rig(&["run", "--mode", "gyrocompass", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("integral-positional"), "{}", stderr(&o));
    assert!(!out.exists());
}

/// `rig check` validates the model-dependent timestep bound too, and its suggested timestep
/// passes.
#[test]
fn check_enforces_nutation_timestep_bound_and_suggestion_passes() {
    for f in ["paper-positional-phase0", "paper-positional-phase90"] {
        let o = rig(&["check", &repo(&format!("scenarios/{f}.toml")).display().to_string()]);
        assert_eq!(o.status.code(), Some(0), "{f}: {}", stderr(&o));
    }
    // A faster rotor (Ω = 5000 rad/s → ω_n ≈ 250 rad/s) at the default 2 ms: ω_n·dt ≈ 0.5004.
    let o = rig(&["check", &phase0(), "--set", "gyro.rotor_speed_rad_s=5000"]);
    let err = stderr(&o);
    println!("{err}");
    assert_eq!(o.status.code(), Some(2), "{err}");
    let suggested = err.split("sim.timestep_s = ").last().unwrap().trim();
    let o = rig(&[
        "check",
        &phase0(),
        "--set",
        "gyro.rotor_speed_rad_s=5000",
        "--set",
        &format!("sim.timestep_s={suggested}"),
    ]);
    assert_eq!(o.status.code(), Some(0), "suggested timestep {suggested} fails: {}", stderr(&o));
}

/// Bad input leaves existing outputs of the same name byte-identical and adds no file.
#[test]
fn bad_input_does_not_touch_existing_outputs() {
    let dir = out_dir("cli-no-clobber");
    let json = dir.join("paper-positional-phase0.json");
    let rrd = dir.join("paper-positional-phase0.rrd");
    std::fs::write(&json, b"{\"previous\": true}").unwrap();
    std::fs::write(&rrd, b"previous recording").unwrap();
    let before = listing(&dir);
    for sets in [
        ["--set", "sim.timestep_s=0.02"],
        ["--set", "sim.settle_s=1e9"],
        ["--set", "sim.model_path=missing.xml"],
    ] {
        let p = phase0();
        let mut args = vec!["run", "--scenario", p.as_str(), "--out", dir.to_str().unwrap()];
        args.extend_from_slice(&sets);
        let o = rig(&args);
        assert_eq!(o.status.code(), Some(2), "{sets:?}: {}", stderr(&o));
    }
    assert_eq!(listing(&dir), before);
    assert_eq!(std::fs::read(&json).unwrap(), b"{\"previous\": true}");
    assert_eq!(std::fs::read(&rrd).unwrap(), b"previous recording");
}

/// The physical divergence of docs/physics.md#nutation-and-bearing-damping: positional correction (the paper's ε = 0.1 1/s) with
/// frictionless gimbal bearings makes the nutation grow at +ε/2. A rate kick k = 0.05 rad/s
/// about the inner axis starts it at β₀ = k/ω_n; with sim.max_tilt_deg = 1 the run must stop
/// near t = ln(β_max/β₀)/(ε/2) ≈ 76 s, with exit 3, a message with the simulated time, and a
/// kept, decodable recording and summary marked diverged.
#[test]
fn undamped_nutation_under_positional_correction_diverges_with_exit_3() {
    let dir = out_dir("cli-diverge");
    let o = rig(&[
        "run",
        "--scenario",
        &phase0(),
        "--out",
        dir.to_str().unwrap(),
        "--json",
        "--set",
        "name=diverge",
        "--set",
        "motion.pitch_amplitude_deg=0",
        "--set",
        "motion.roll_amplitude_deg=0",
        "--set",
        "gyro.outer_damping_n_m_s_rad=0",
        "--set",
        "gyro.inner_damping_n_m_s_rad=0",
        "--set",
        "gyro.nutation_kick_rad_s=0.05",
        "--set",
        "sim.max_tilt_deg=1",
        "--set",
        "sim.settle_s=5",
        // 2 ms: RK4's numerical damping of the nutation, ω·(ω·dt)⁵/144, is 0.0008 1/s here
        // (0.010 1/s at the shipped 1/300 s, a fifth of the growth this test times).
        "--set",
        "sim.timestep_s=0.002",
    ]);
    let err = stderr(&o);
    println!("{err}");
    assert_eq!(o.status.code(), Some(3), "{err}");
    // stdout: exactly the summary JSON (docs/cli.md#summary-json), equal to the file written.
    let printed: Value = serde_json::from_slice(&o.stdout).expect("stdout is one JSON object");
    let s = read_json(&dir.join("diverge.json"));
    assert_eq!(printed, s);
    assert_eq!(s["diverged"], true);
    assert_eq!(s["interrupted"], false);
    let t = s["diverged_at_s"].as_f64().unwrap();
    assert!(err.contains(&format!("diverged at t = {t:.3} s")), "{err}");
    assert!(s["divergence_reason"].as_str().unwrap().contains("sim.max_tilt_deg"));
    let wn = s["model"]["nutation_rad_s"].as_f64().unwrap();
    let predicted = (1f64.to_radians() / (0.05 / wn)).ln() / 0.05;
    println!("diverged at {t} s, linear theory {predicted} s");
    // Measured 76.46 s against the linear theory's 75.53 s (+1.2%: near 1° the growth is no
    // longer exactly linear, and the 20-ms observation grid places the crossing); bound 4%,
    // about 3× that.
    assert!((t - predicted).abs() < 0.04 * predicted, "diverged at {t} s, predicted {predicted} s");
    assert!(s["sim_time_s"].as_f64().unwrap() < 300.0);
    let rrd = PathBuf::from(s["recording"].as_str().unwrap());
    let contents = record::read_back(&rrd).expect("recording decodes");
    let rows = contents.temporal_rows["plots/tilt/beta_deg"];
    // One row per observation at 50 Hz up to t, plus the initial one.
    assert_eq!(rows, (t * 50.0).round() as usize + 1, "rows {rows}");
    assert_eq!(listing(&dir), run_outputs("diverge"), "temporary files left");
}

/// Starts a long run, waits until it is stepping, sends `sig` after ~1 s, and checks the clean
/// stop: exit 128 + sig, summary with interrupted = true and partial estimates, the recording
/// flushed, renamed and decodable, no temporary file left.
fn interrupt_with(sig: i32, name: &str) {
    let dir = out_dir(name);
    let child = common::rig_cmd()
        .args([
            "run",
            "--scenario",
            &phase0(),
            "--out",
            dir.to_str().unwrap(),
            "--set",
            &format!("name={name}"),
            "--set",
            "sim.duration_s=100000",
            "--set",
            "sim.settle_s=5",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let partial = dir.join(format!("{name}.rrd.partial"));
    let start = Instant::now();
    while !partial.exists() {
        assert!(start.elapsed() < Duration::from_secs(30), "run did not start");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, sig) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    println!("{err}");
    assert_eq!(o.status.code(), Some(128 + sig), "{err}");
    let s = read_json(&dir.join(format!("{name}.json")));
    assert_eq!(s["interrupted"], true);
    assert_eq!(s["diverged"], false);
    let t = s["sim_time_s"].as_f64().unwrap();
    assert!(t > 5.0 && t < 100000.0, "sim_time_s {t}");
    assert!(err.contains(&format!("at t = {t:.3} s")), "{err}");
    // Partial estimates over what ran (≥ 1 s of wall time is ≫ the 5 s settle at ~180× real time).
    assert!(s["drift_deg_per_h"].as_f64().is_some(), "no partial drift estimate");
    assert!(s["tilt_amplitude_deg"].as_f64().is_some());
    let rrd = dir.join(format!("{name}.rrd"));
    assert_eq!(s["recording"].as_str().unwrap(), rrd.display().to_string());
    let contents = record::read_back(&rrd).expect("recording decodes");
    let rows = contents.temporal_rows["plots/tilt/beta_deg"];
    assert_eq!(
        rows,
        (t * 50.0).round() as usize + 1,
        "recording not flushed to the stop: {rows} rows"
    );
    assert!(contents.static_entities.contains("context/summary"));
    assert_eq!(listing(&dir), run_outputs(name), "temporary files left");
}

#[test]
fn sigint_stops_cleanly_with_partial_results() {
    interrupt_with(libc::SIGINT, "cli-sigint");
}

#[test]
fn sigterm_stops_cleanly_with_partial_results() {
    interrupt_with(libc::SIGTERM, "cli-sigterm");
}

/// Determinism: two runs of the same scenario in separate processes print byte-identical
/// summaries once wall_time_s is removed (MuJoCo steps single-threaded on the same inputs;
/// the rig uses no clock, random number or thread in the dynamics).
#[test]
fn repeated_runs_give_byte_identical_summary_numbers() {
    let dir = out_dir("cli-determinism");
    let mut texts = Vec::new();
    for k in 0..2 {
        let out = dir.join(format!("run{k}"));
        let o = rig(&[
            "run",
            "--scenario",
            &phase0(),
            "--out",
            out.to_str().unwrap(),
            "--json",
            "--no-record",
            "--set",
            "sim.duration_s=120",
            "--set",
            "sensor.kind=pendulum",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let mut v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(v["wall_time_s"].as_f64().unwrap() > 0.0);
        v.as_object_mut().unwrap().remove("wall_time_s");
        // The file written holds the same numbers.
        let mut f = read_json(&out.join("paper-positional-phase0.json"));
        f.as_object_mut().unwrap().remove("wall_time_s");
        assert_eq!(f, v);
        texts.push(serde_json::to_string(&v).unwrap());
    }
    println!("{}", texts[0]);
    assert_eq!(texts[0], texts[1], "summaries differ between identical runs");
}

/// A run started in an empty working directory leaves there exactly the files it reports
/// (`recording …`, `files …` and `run … (latest: …)` lines): no MuJoCo log, no stray
/// temporary. The run uses the default run history `out/NAME/<time>-<hash>/` relative to that
/// working directory, and an MJCF that makes MuJoCo warn would still leave nothing else (its
/// warnings go through the rig's handler).
#[test]
fn run_in_empty_directory_leaves_only_the_files_it_reports() {
    let cwd = out_dir("empty-cwd");
    let o = common::rig_cmd()
        .current_dir(&cwd)
        .args([
            "run",
            "--mode",
            "positional",
            "--set",
            "sim.duration_s=40",
            "--set",
            "sim.settle_s=10",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let mut reported: Vec<String> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("recording ").or_else(|| l.strip_prefix("files ")))
        .flat_map(|l| l.split(", ").map(str::to_string).collect::<Vec<_>>())
        .collect();
    let latest = stdout
        .lines()
        .find_map(|l| l.split("(latest: ").nth(1))
        .expect("a run line")
        .trim_end_matches(')');
    reported.push(latest.to_string());
    reported.sort();
    // Every file and link under the working directory (links listed, not followed).
    fn walk(dir: &Path, prefix: &str, found: &mut Vec<String>) {
        for name in listing(dir) {
            let p = dir.join(&name);
            let shown = if prefix.is_empty() { name.clone() } else { format!("{prefix}/{name}") };
            if p.is_symlink() || !p.is_dir() {
                found.push(shown);
            } else {
                walk(&p, &shown, found);
            }
        }
    }
    let mut found = Vec::new();
    walk(&cwd, "", &mut found);
    found.sort();
    assert_eq!(found, reported, "files in the working directory vs files reported:\n{stdout}");
    assert_eq!(
        found.len(),
        8,
        "summary, recording, samples, four plot files and the latest link: {found:?}"
    );
}

/// Every command that takes a scenario takes it the same ways (`--mode`, `--scenario`,
/// `--instrument`, `--set`), and every one that prints a result takes `--json`: read from each
/// command's own `--help`, so a command added without them fails here.
#[test]
fn every_scenario_command_takes_the_same_case_flags() {
    let scenario_commands =
        ["run", "compare", "analytic", "sweep", "bench", "serve", "fmu", "motion", "check"];
    let printing = ["run", "compare", "analytic", "sweep", "bench", "serve"];
    for cmd in scenario_commands {
        let o = rig(&[cmd, "--help"]);
        assert!(o.status.success(), "rig {cmd} --help: {}", stderr(&o));
        let help = String::from_utf8_lossy(&o.stdout);
        for flag in ["--mode", "--scenario", "--instrument", "--set"] {
            assert!(help.contains(flag), "rig {cmd} lacks {flag}:\n{help}");
        }
        if printing.contains(&cmd) {
            assert!(help.contains("--json"), "rig {cmd} lacks --json:\n{help}");
        }
    }
}

/// `--instrument` picks the instrument's reference case on any command (the compass's closed
/// forms, not the gyro's), a command that cannot serve it says why, and the name `--mode none`
/// gives its run is a scenario name.
#[test]
fn instrument_flag_and_run_names_work_on_every_command() {
    let by_flag = rig(&["analytic", "--instrument", "gyrocompass", "--json"]);
    assert!(by_flag.status.success(), "{}", stderr(&by_flag));
    let by_name = rig(&["analytic", "--scenario", "gyrocompass-settle-45N"]);
    assert!(by_name.status.success(), "{}", stderr(&by_name));
    let (a, b): (Value, Value) = (
        serde_json::from_slice(&by_flag.stdout).unwrap(),
        serde_json::from_slice(&by_name.stdout).unwrap(),
    );
    assert_eq!(a, b, "--instrument gyrocompass is gyrocompass-settle-45N");
    assert!(
        a.pointer("/analytic/heading_error_deg").is_some() || a.get("heading_error_deg").is_some(),
        "{a}"
    );
    assert!(a.get("drift_deg_per_h").is_none(), "no gyro key in the compass's closed forms: {a}");

    let check = rig(&["check", "--instrument", "directional-gyro"]);
    assert!(check.status.success(), "{}", stderr(&check));
    let none = rig(&["check", "--scenario", "paper-none-phase0", "--print"]);
    assert!(none.status.success(), "{}", stderr(&none));
    let text = String::from_utf8_lossy(&none.stdout);
    assert!(text.contains("name = \"paper-none-phase0\""), "{text}");
    assert!(text.contains("mode = \"none\""), "{text}");
}
