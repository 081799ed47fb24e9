//! Every instrument's law from outside, in Rust: a [`VectorLaw`] over the instrument's own
//! controller interface that re-implements its built-in law gives the built-in run's summary
//! and samples (the electric gyro-compass's filter and torquers; the vertical gyro's
//! constant-rate law with fast erection, and its proportional law with the turn cut-out), and
//! an instrument that cannot take one refuses it with the reason. The laws written in Python,
//! over lock-step and in an FMU are tests/python and python/tests.
//!
//! What it costs: four runs of 60–120 s of simulated time (a compass step ~11 µs, a vertical
//! gyro's ~8 µs), about 4 s of CPU on the 2-core VM.

mod common;

use gyro_rig::instrument::{ControllerInterface, RunOptions, VectorLaw, vector_law};
use gyro_rig::instruments::vertical_gyro::erection::{Erection, Gates, Law as Erect, relay};
use gyro_rig::{config::scenario::Scenario, instruments};
use nalgebra::Complex;

/// Every number of two summaries' JSON, walked side by side, equal to `rel` relative (the
/// wall times, the provenance and the controller's report aside: they say how, not what).
fn same_numbers(a: &serde_json::Value, b: &serde_json::Value, path: &str, rel: f64) {
    use serde_json::Value::*;
    match (a, b) {
        (Object(x), Object(y)) => {
            for (k, v) in x {
                if matches!(k.as_str(), "wall_time_s" | "provenance" | "controller") {
                    continue;
                }
                let w = y.get(k).unwrap_or_else(|| panic!("{path}.{k} missing"));
                same_numbers(v, w, &format!("{path}.{k}"), rel);
            }
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                same_numbers(v, w, &format!("{path}[{i}]"), rel);
            }
        }
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= rel * x.abs().max(y.abs()), "{path}: {x} vs {y}");
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

/// The run with the law, against the built-in run: every summary number and every sample.
fn equals_built_in(s: &Scenario, law: gyro_rig::instrument::Law) {
    let built_in = instruments::run(s, &RunOptions::default()).unwrap();
    let outside =
        instruments::run(s, &RunOptions { law: Some(law), ..RunOptions::default() }).unwrap();
    let (a, b) = (built_in.summary.value(), outside.summary.value());
    // The law's arithmetic is the built-in's, in the same order: bit for bit.
    same_numbers(&a, &b, "summary", 0.0);
    assert_eq!(built_in.samples.series(), outside.samples.series());
}

/// The electric compass's built-in law (`gyrocompass::torquer::Electric`), over its interface.
struct Electric {
    filtered: Option<f64>,
}

impl VectorLaw for Electric {
    fn name(&self) -> &str {
        "electric, from outside"
    }
    fn actuate(&mut self, _t_s: f64, o: &[f64], a: &mut [f64]) {
        let i = |n: &str| ELECTRIC.observation(n).unwrap();
        let (apparent, dt, tau) = (o[i("apparent_tilt_rad")], o[i("dt_s")], o[i("filter_s")]);
        let theta = match self.filtered {
            Some(prev) if tau > 0.0 => apparent + (prev - apparent) * (-dt / tau).exp(),
            _ => apparent,
        };
        self.filtered = Some(theta);
        a[0] = -o[i("pendulous_n_m")] * theta;
        a[1] = -o[i("damping_n_m_rad")] * theta;
    }
}

static ELECTRIC: &ControllerInterface = &gyro_rig::instruments::gyrocompass::controller::INTERFACE;
static VERTICAL: &ControllerInterface =
    &gyro_rig::instruments::vertical_gyro::controller::INTERFACE;

/// The electric compass on the rolling deck for 120 s (24 000 steps): its law from outside
/// gives the built-in run; the pendulous design refuses a law, naming the design.
#[test]
fn the_electric_compass_runs_its_law_from_outside() {
    let sets = ["sim.duration_s=120", "sim.settle_s=60", "sim.record_hz=2"];
    let s = common::scenario("gyrocompass-rolling-intercardinal-electric", &sets);
    let it = instruments::of(&s).unwrap();
    assert_eq!(it.controller().unwrap().name, ELECTRIC.name);
    equals_built_in(&s, vector_law(ELECTRIC, || Electric { filtered: None }));

    let mut pendulous = sets.to_vec();
    pendulous.push("compass.design=pendulous");
    let p = common::scenario("gyrocompass-rolling-intercardinal-electric", &pendulous);
    let o = RunOptions {
        law: Some(vector_law(ELECTRIC, || Electric { filtered: None })),
        ..RunOptions::default()
    };
    let e = instruments::run(&p, &o).unwrap_err().to_string();
    assert!(e.contains("compass.design = \"pendulous\"") && e.contains("electric"), "{e}");
    // A law written for another instrument's interface is refused, never dropped.
    let o = RunOptions {
        law: Some(vector_law(VERTICAL, || Electric { filtered: None })),
        ..RunOptions::default()
    };
    let e = instruments::run(&s, &o).unwrap_err().to_string();
    assert!(e.contains(VERTICAL.name) && e.contains(ELECTRIC.name), "{e}");
}

/// The vertical gyro's laws (`vertical_gyro::erection`), over its interface: the scenario's
/// erection system, read back from its observations' names.
struct Erecting {
    e: Erection,
}

impl VectorLaw for Erecting {
    fn name(&self) -> &str {
        "erection, from outside"
    }
    fn actuate(&mut self, _t_s: f64, o: &[f64], a: &mut [f64]) {
        let i = |n: &str| VERTICAL.observation(n).unwrap();
        let tilt = Complex::new(o[i("tilt_x_rad")], o[i("tilt_y_rad")]);
        let gates = Gates {
            turn_rate_rad_s: o[i("turn_rate_rad_s")],
            specific_force_g: o[i("specific_force_g")],
        };
        let t = o[i("t_s")];
        let r = if !self.e.is_on(&gates) {
            Complex::new(0.0, 0.0)
        } else {
            let stage = self.e.at(t);
            match self.e.law {
                Erect::ConstantRate => relay(tilt, stage.rate_rad_s, self.e.dead_band_rad),
                Erect::Proportional => -tilt / stage.time_constant_s,
            }
        };
        a[0] = r.re;
        a[1] = r.im;
    }
}

fn erecting(s: &Scenario) -> gyro_rig::instrument::Law {
    let e = gyro_rig::instruments::vertical_gyro::keys::Vertical::of(s).unwrap().erection();
    vector_law(VERTICAL, move || Erecting { e })
}

/// Erection from 5° with fast erection for 60 s (15 600 steps, the fast stage's end inside),
/// and the proportional law through the start of a turn with the turn cut-out (60 s: the turn
/// starts at 30 s): each law from outside gives the built-in run.
#[test]
fn the_vertical_gyro_runs_its_erection_law_from_outside() {
    let s = common::scenario("vertical-erection-5deg", &["sim.duration_s=60", "sim.settle_s=40"]);
    assert_eq!(instruments::of(&s).unwrap().controller().unwrap().name, VERTICAL.name);
    equals_built_in(&s, erecting(&s));
    let s = common::scenario(
        "vertical-turn-360-3dps-cutout",
        &["sim.duration_s=60", "vertical.erection=\"proportional\""],
    );
    equals_built_in(&s, erecting(&s));
}
