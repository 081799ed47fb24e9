//! The gyro-compass through the tools (src/instrument, src/tools/compass_compare.rs,
//! src/compass/ode.rs, docs/gyrocompass.md#tools): a sweep's columns are its single runs'
//! summaries and its shards merge to the same bits; `rig analytic` gives the run's closed forms
//! bit for bit without a run; `rig compare` puts the closed forms, the small-angle equations and
//! the multibody run side by side; a programme judges its fields and limits.
//!
//! What it costs: six runs of 1 200 s of the short-period design (240 000 steps of 5 ms, ~11 µs
//! a step), one of 2 400 s for the programme and two of 1 000 s for compare's command line.

mod common;

use common::{out_dir, read_json, rel, repo, rig_cmd, scenario};
use gyro_rig::instrument::InstrumentSummary;
use gyro_rig::instrument::summary::field;
use gyro_rig::instruments::gyrocompass::config::Compass;
use gyro_rig::instruments::gyrocompass::part as compass;
use gyro_rig::instruments::gyrocompass::plant::CompassPlant;
use gyro_rig::instruments::gyrocompass::theory::forms::{Design, Forms, LevelRates};
use gyro_rig::tools::sweep::{self, Param, SweepResult, SweepSpec};

/// The short-period design of tests/gyrocompass.rs (undamped period 600 s at 45° N by the
/// classic formula, the liquid's drag 2e-3 N·m·s/rad so that the nutation decays), steaming at
/// 20 kn, released 2° East, sampled every 2 s, the window the last 300 s.
const SHORT_STEAMING: [&str; 8] = [
    "compass.design_period_s=600",
    "compass.sphere_damping_n_m_s_rad=0.002",
    "sim.duration_s=1200",
    "sim.settle_s=900",
    "sim.record_hz=0.5",
    "vehicle.speed_m_s=10.289",
    "compass.initial_azimuth_deg=2",
    "sim.timestep_s=0.005",
];

fn spec() -> SweepSpec {
    let path = repo("scenarios/gyrocompass-settle-45N.toml");
    SweepSpec {
        base_toml: std::fs::read_to_string(&path).unwrap(),
        origin: path.display().to_string(),
        base_sets: SHORT_STEAMING.iter().map(|s| s.to_string()).collect(),
        params: vec![Param {
            key: "motion.heading_deg".into(),
            values: vec!["0".into(), "135".into()],
        }],
    }
}

/// CSV rows without the wall-time column (the only field allowed to differ between runs).
fn rows_without_wall_time(r: &SweepResult) -> Vec<String> {
    r.csv().lines().map(|l| l.rsplit_once(',').unwrap().0.to_string()).collect()
}

fn rig_in(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    rig_cmd().current_dir(dir).args(args).output().expect("rig starts")
}

/// A compass sweep over the course: its columns are the part's (the measured fields, their
/// closed forms and the small-angle equations'), each equal to the field of the point's own
/// single run bit for bit, and its closed forms to `rig analytic`'s for the point; the shards
/// of `rig sweep --shard`, merged by `rig sweep merge`, equal the sweep run in one process in
/// every column but wall time; the plot and the statistics are written.
#[test]
fn compass_sweep_columns_are_the_runs_and_shards_merge_to_the_same_bits() {
    let spec = spec();
    assert_eq!(spec.instrument().as_deref(), Some("gyrocompass"));
    let whole = sweep::run(&spec, 2, None, None, false);
    assert_eq!(whole.instrument.as_deref(), Some("gyrocompass"));
    assert!(whole.rows.iter().all(|r| r.status == "ok"), "{:?}", whole.rows);
    let header = whole.csv().lines().next().unwrap().to_string();
    let columns = compass::SWEEP_COLUMN_NAMES;
    assert_eq!(
        header,
        format!("index,motion.heading_deg,status,{},warnings,steps,wall_time_s", columns.join(","))
    );
    assert!(!header.contains("drift"), "no gyro column in a compass sweep: {header}");

    for row in &whole.rows {
        let mut s = spec.scenario(&row.values).unwrap();
        s.name = format!("{}-p{:04}", s.name, row.index);
        let sum = common::compass(&s).summary;
        let json: serde_json::Value = serde_json::from_str(&sum.json(false)).unwrap();
        let ode = serde_json::to_value(compass::simplified(&s).unwrap()).unwrap();
        for name in columns {
            let single = match name.strip_prefix("simplified.") {
                Some(f) => field(&ode, f),
                None => field(&json, name),
            };
            assert_eq!(
                row.get(name).map(|v| v.to_bits()),
                single.map(f64::to_bits),
                "point {}: {name}",
                row.index
            );
        }
        // `rig analytic`'s closed forms are the run's, bit for bit, with nothing run: the
        // estimation window is planned from the sampling (the forms are taken at its middle,
        // where a steaming ship's latitude has moved on).
        let report = compass::analytic_report(&s).unwrap();
        let mut compared = 0;
        for (k, v) in serde_json::to_value(&sum.analytic).unwrap().as_object().unwrap() {
            if let Some(x) = v.as_f64().filter(|_| report.get(k).is_some()) {
                assert_eq!(report[k].as_f64().map(f64::to_bits), Some(x.to_bits()), "{k}");
                compared += 1;
            }
        }
        // The compass's ten closed forms (the gyro's fields are null in its summary).
        assert!(compared >= 10, "{compared} closed forms compared");
        assert_eq!(report["estimation_window_s"], json["estimation_window_s"]);
    }
    // The physics, by sign and size only (tests/gyrocompass.rs holds it to its closed forms):
    // on 000° the speed error puts the settle point high by ~1.8° less the damping error's
    // 0.18°, on 135° low.
    assert!(whole.rows[0].get("analytic.speed_error_deg").unwrap() > 1.7);
    assert!(whole.rows[1].get("analytic.speed_error_deg").unwrap() < -1.2);
    assert!(whole.rows[0].get("settle_heading_error_deg").unwrap() > 1.5, "{:?}", whole.rows[0]);
    assert!(whole.rows[1].get("settle_heading_error_deg").unwrap() < -0.7, "{:?}", whole.rows[1]);
    assert!(whole.statistics.contains_key("heading_error_deg"), "{:?}", whole.statistics.keys());

    // Shards on the command line, merged: the same bits.
    let dir = out_dir("compass-sweep-shards");
    let base = repo("scenarios/gyrocompass-settle-45N.toml").display().to_string();
    let mut args: Vec<String> = vec!["sweep".into(), "--scenario".into(), base];
    for s in SHORT_STEAMING {
        args.extend(["--set".into(), s.into()]);
    }
    args.extend(
        ["--param", "motion.heading_deg", "--values", "0,135", "--jobs", "1"].map(String::from),
    );
    for (k, sub) in ["s1", "s2"].iter().enumerate() {
        let mut a = args.clone();
        a.extend(["--shard".into(), format!("{}/2", k + 1), "--out".into(), sub.to_string()]);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = rig_in(&dir, &a);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = rig_in(&dir, &["sweep", "merge", "s1", "s2", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("heading error (deg)") && text.contains("closed form"), "{text}");
    let merged = SweepResult::read(&dir.join("merged")).unwrap();
    assert_eq!(rows_without_wall_time(&merged), rows_without_wall_time(&whole));
    assert_eq!(
        serde_json::to_string(&merged.statistics).unwrap(),
        serde_json::to_string(&whole.statistics).unwrap()
    );
    for f in ["sweep.csv", "sweep.json", "sweep-heading-error.png", "sweep-heading-error.svg"] {
        assert!(dir.join("merged").join(f).exists(), "{f}");
    }
}

/// The small-angle equations integrated (compass::ode) against their own closed forms, the
/// gyroscopic limit of the quartic (no inertia, no drag), at 60° N where the design was not
/// tuned: the swing's period, damping ratio and settle point (the damping error) from a
/// release 5° East. Nothing is simulated in MuJoCo (the plant only gives the design).
#[test]
fn small_angle_equations_match_their_gyroscopic_closed_forms() {
    let s = scenario(
        "gyrocompass-settle-45N",
        &[
            "compass.design_period_s=600",
            "vehicle.latitude_deg=60",
            "compass.initial_azimuth_deg=5",
            "sim.duration_s=4000",
            "sim.settle_s=3500",
            "sim.record_hz=0.5",
        ],
    );
    let r = s.resolve();
    let plant = CompassPlant::new(&r.plant, &Compass::of(&s).unwrap()).unwrap();
    let d = plant.params.design;
    let gyroscopic =
        Design { tilt_inertia_kg_m2: 0.0, azimuth_inertia_kg_m2: 0.0, viscous_n_m_s_rad: 0.0, ..d };
    let forms = Forms::new(&gyroscopic, &LevelRates::at_rest(60f64.to_radians()));
    let m = compass::simplified(&s).unwrap();
    let period = 2.0 * std::f64::consts::PI / forms.damped_rad_s;
    // The series is the linear equations' solution to RK4's 1e-12 per swing, which the fit
    // recovers to its own convergence: measured 1.7e-12 in the period, 8.0e-12 in ζ, 1.0e-12 in
    // the settle point; 3e-11 is about 3× the largest, and an error in any of the equations'
    // terms (ω_N, k, d) fails by orders of magnitude.
    assert!(rel(m.period_s.unwrap(), period) < 3e-11, "{} vs {period}", m.period_s.unwrap());
    assert!(rel(m.damping_ratio.unwrap(), forms.damping_ratio) < 3e-11, "{m:?} {forms:?}");
    let settle = forms.heading_error_deg();
    assert!(rel(m.settle_heading_error_deg.unwrap(), settle) < 3e-11, "{m:?} vs {settle}");
    // The gyroscopic limit is not the compass: its inertias make the full quartic's swing 2 %
    // slower (docs/gyrocompass.md#inertia-and-drag), which the closed forms keep.
    let full = Forms::new(&d, &LevelRates::at_rest(60f64.to_radians()));
    assert!(full.damped_rad_s < 0.99 * forms.damped_rad_s, "{full:?} {forms:?}");
}

/// `rig compare` of a compass scenario: the three models by the summary's names, the
/// multibody column the run's own (here, and from a finished run with `--run`), the closed
/// forms `rig analytic`'s, and the table's rows.
#[test]
fn compare_puts_the_compass_models_side_by_side() {
    let dir = out_dir("compass-compare");
    let base = repo("scenarios/gyrocompass-settle-45N.toml").display().to_string();
    let sets = [
        "compass.design_period_s=600",
        "compass.sphere_damping_n_m_s_rad=0.002",
        "sim.duration_s=1000",
        "sim.settle_s=800",
        "sim.record_hz=0.5",
    ];
    let mut args: Vec<&str> = vec!["--scenario", &base];
    for s in &sets {
        args.extend(["--set", s]);
    }
    let with = |head: &[&str], tail: &[&str]| -> Vec<String> {
        head.iter().chain(&args).chain(tail).map(|s| s.to_string()).collect()
    };
    let run = with(&["run"], &["--json", "--out", "run", "--no-plots"]);
    let o = rig_in(&dir, &run.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();

    let o = rig_in(&dir, &["compare", "--run", "run", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(c["instrument"], "gyrocompass");
    for k in ["heading_error_deg", "settle_heading_error_deg", "period_s", "damping_ratio"] {
        assert_eq!(c["multibody"][k], summary[k], "{k}");
    }
    for k in ["heading_error_deg", "period_s", "damping_ratio", "swing_ratio", "settle_tilt_deg"] {
        assert_eq!(c["closed_form"][k], summary["analytic"][k], "{k}");
        assert!(c["simplified"][k].is_number(), "{k}: {c}");
    }
    assert!(c["multibody_from"].as_str().is_some_and(|p| p.starts_with("run/")), "{c}");
    // The same scenario run by compare itself: the same multibody numbers (a run is
    // deterministic), and the table.
    let cmp = with(&["compare"], &[]);
    let o = rig_in(&dir, &cmp.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    for w in
        ["instrument gyrocompass", "heading error (deg)", "period (s)", "simplified", "mb − cf"]
    {
        assert!(table.contains(w), "{w}: {table}");
    }
    let period = summary["period_s"].as_f64().unwrap();
    assert!(table.contains(&gyro_rig::output::table::num(Some(period))), "{period}: {table}");
}

/// A compass programme: its fields and closed forms judged, a limit on the deviation from a
/// closed form (the settle point less the damping error), and a limit the compass fails (its
/// uncorrected damping error) failing the programme (exit 4) until marked expected to fail;
/// the changed limits are judged again with `--resume` without running anything; the report
/// shows the compass as simulated. The shipped
/// type-approval programme reads, and a gyro field on a compass test is refused by name.
#[test]
fn a_compass_programme_judges_its_fields_and_can_fail() {
    let dir = out_dir("compass-programme");
    let base = repo("scenarios/gyrocompass-settle-45N.toml").display().to_string();
    let text = format!(
        r#"name = "compass-short"
[[test]]
name = "settle"
scenario = {base:?}
set = {{ "compass.design_period_s" = 600, "compass.sphere_damping_n_m_s_rad" = 0.002, "sim.duration_s" = 2400, "sim.settle_s" = 1800, "sim.record_hz" = 0.5, "vehicle.latitude_deg" = 60 }}
[[test.criterion]]
name = "settling time vs closed form"
field = "settling_time_s"
within_percent = 1
source = "rig"
note = "measured 562.0 s against 561.7 s at 60° N (tests/gyrocompass.rs); samples every 2 s"
[[test.criterion]]
name = "latitude-corrected"
field = "settle_heading_error_deg"
closed_form = "analytic.damping_error_deg"
comparison = "abs<="
limit = 0.01
unit = "deg"
source = "rig"
note = "the settle point less the damping error: measured −1.9e-4°"
[[test.criterion]]
name = "uncorrected"
field = "settle_heading_error_deg"
comparison = "abs<="
limit = 0.2
unit = "deg"
source = "rig"
note = "the damping error at 60° N is −0.316°: this fails"
"#
    );
    let file = dir.join("p.toml");
    std::fs::write(&file, &text).unwrap();
    let o = rig_in(&dir, &["programme", "run", "p.toml", "--out", "out", "--jobs", "1"]);
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    let results = read_json(&dir.join("out/results.json"));
    let outcomes: Vec<(String, String)> = results["tests"][0]["criteria"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["criterion"]["name"].as_str().unwrap().to_string(),
                c["outcome"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(
        outcomes,
        [
            ("settling time vs closed form".to_string(), "pass".to_string()),
            ("latitude-corrected".into(), "pass".into()),
            ("uncorrected".into(), "fail".into())
        ],
        "{results}"
    );
    let dev = &results["tests"][0]["criteria"][1];
    let (v, cf) = (dev["value"].as_f64().unwrap(), dev["reference"].as_f64().unwrap());
    assert!(cf < -0.3 && (v - cf).abs() < 0.01, "{dev}");
    assert!(dir.join("out/plots/settle-azimuth.png").exists());
    // The report's instrument is the compass as simulated: its built-in model and its own rows
    // (H = 5 N·m·s, the pendulous design), never the directional gyro's.
    let md = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(
        md.contains("| model | built-in models/gyrocompass.xml |")
            && md.contains("| design | pendulous |")
            && md.contains("| H (N·m·s) | 5.0000 |")
            && !md.contains("directional_gyro")
            && !md.contains("correction mode"),
        "{md}"
    );

    // Marked expected to fail: the same runs, judged again, pass.
    let marked = text.replace(
        "note = \"the damping error at 60° N is −0.316°: this fails\"",
        "note = \"the damping error at 60° N is −0.316°\"\nexpected_to_fail = \"no latitude corrector\"",
    );
    std::fs::write(&file, &marked).unwrap();
    let o = rig_in(&dir, &["programme", "run", "p.toml", "--out", "out", "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
    let again = read_json(&dir.join("out/results.json"));
    assert_eq!(again["timing"]["session"]["runs_run"], 0, "{again}");
    assert_eq!(again["tests"][0]["criteria"][2]["outcome"], "expected-fail", "{again}");

    let o = rig_in(
        &dir,
        &[
            "programme",
            "list",
            &repo("programmes/gyrocompass-type-approval.toml").display().to_string(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(
        &file,
        text.replace("field = \"settling_time_s\"", "field = \"drift_deg_per_h\""),
    )
    .unwrap();
    let o = rig_in(&dir, &["programme", "list", "p.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("\"drift_deg_per_h\"")
            && err.contains("instrument = \"gyrocompass\"")
            && err.contains("heading_error_deg"),
        "{err}"
    );
}

/// Each part's built-in model has the names the part says a model must have, and
/// docs/instruments.md lists each part's fields, closed forms and sweep columns, its
/// reference scenario and the commands that refuse it.
#[test]
fn each_part_is_its_model_and_its_documentation() {
    let doc = std::fs::read_to_string(repo("docs/instruments.md")).unwrap();
    for i in gyro_rig::instruments::all() {
        let p = i.part();
        let mjcf = gyro_rig::config::builtin::model(p.model).expect("a built-in model");
        for name in p.model_names {
            assert!(mjcf.contains(&format!("name=\"{name}\"")), "{}: {name}", p.model);
        }
        let section = doc
            .split("\n## ")
            .find(|s| s.lines().next().unwrap_or("").contains(&format!("`{}`)", p.name)))
            .expect("a section per part");
        let columns = p.sweep_columns.iter().map(|c| &c.name);
        for name in p.fields.iter().chain(p.references).chain(columns) {
            assert!(section.contains(&format!("`{name}`")), "docs/instruments.md: {name}");
        }
        assert!(section.contains(&format!("`{}`", p.reference_scenario)));
        assert!(gyro_rig::config::builtin::scenario(p.reference_scenario).is_some());
        // The commands that refuse it, through its trait: the outside controllers without a
        // controller interface, the bench without a bench.
        let refused = [("serve", i.controller().is_err()), ("fmu", i.controller().is_err())]
            .into_iter()
            .chain([("bench", i.bench().is_err())]);
        for (command, _) in refused.filter(|(_, r)| *r) {
            assert!(section.contains(&format!("`rig {command}`")), "{command}");
        }
    }
}
