//! `models/scene.xml` (floor, lights, cameras around the rig for MuJoCo's own viewer) and
//! model loading: MuJoCo compiles both files, nothing in the scene can collide, the rig
//! gives the same result on the scene as on the bare model, and a file MuJoCo rejects is
//! reported with MuJoCo's whole message.

mod common;
use common::{out_dir, repo, run, scenario};
use gyro_rig::instruments::directional_gyro::physics::plant::Plant;
use gyro_rig::physics::model::load_model;
use mujoco_rs::prelude::*;

fn load(file: &str) -> MjModel {
    let path = repo(file).display().to_string();
    load_model(&path).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn mujoco_compiles_the_model_and_the_scene() {
    let plain = load("models/directional_gyro.xml");
    let scene = load("models/scene.xml");
    let (p, s) = (plain.ffi(), scene.ffi());
    // The scene adds a floor geom, a light and two cameras, and not a single body or joint.
    assert_eq!((s.nbody, s.njnt, s.nu), (p.nbody, p.njnt, p.nu));
    assert_eq!(s.ngeom, p.ngeom + 1);
    assert_eq!((s.nlight, s.ncam), (p.nlight + 1, 2));
    let floor = scene.name_to_id(MjtObjBase::mjOBJ_GEOM, "floor").expect("a geom named floor");
    assert_eq!(scene.geom_type()[floor], mujoco_rs::mujoco_c::_mjtGeomBase::mjGEOM_PLANE);
    // No geom of the scene takes part in contacts (and contacts are disabled besides), so
    // the floor never touches the deck, whatever the motion.
    for g in 0..s.ngeom as usize {
        assert_eq!(
            (scene.geom_contype()[g], scene.geom_conaffinity()[g]),
            (0, 0),
            "geom {g} can collide"
        );
    }
    assert_ne!(
        s.opt.disableflags & MjtDisableBit::mjDSBL_CONTACT as i32,
        0,
        "contacts are disabled"
    );
}

/// The rig on the scene: the same bodies, joints and actuators in the same order, and a
/// floor that exerts no force, so the run is the same computation: bit-identical numbers.
#[test]
fn the_rig_runs_on_the_scene_with_the_same_result() {
    let sets = ["sim.duration_s=60", "sim.settle_s=10"];
    let plain = run(&scenario("paper-positional-phase0", &sets));
    let model = format!("sim.model_path={:?}", repo("models/scene.xml").display().to_string());
    let on_scene = run(&scenario("paper-positional-phase0", &[sets[0], sets[1], &model]));
    let (a, b) = (&plain.summary, &on_scene.summary);
    assert!(!a.head.diverged && !b.head.diverged);
    assert_eq!(a.head.steps, b.head.steps);
    let bits = |v: Option<f64>| v.expect("estimated").to_bits();
    assert_eq!(
        bits(a.drift_deg_per_h),
        bits(b.drift_deg_per_h),
        "{:?} vs {:?}",
        a.drift_deg_per_h,
        b.drift_deg_per_h
    );
    assert_eq!(bits(a.tilt_amplitude_deg), bits(b.tilt_amplitude_deg));
    // And it is the paper's drift: the 60-s run is 0.28% off the closed form −5.204 deg/h
    // (measured); 1% is 3.5× that.
    let drift = b.drift_deg_per_h.unwrap();
    println!(
        "drift: model {:?}, scene {drift}, closed form {}",
        a.drift_deg_per_h, a.analytic.drift_deg_per_h
    );
    assert!((drift / a.analytic.drift_deg_per_h - 1.0).abs() < 0.01, "{drift}");
}

/// A rejected file: MuJoCo's message arrives whole (mujoco-rs alone keeps 99 characters),
/// with the element and line at its end.
#[test]
fn a_long_mujoco_error_arrives_whole() {
    let dir = out_dir("scene-long-error");
    let xml = dir.join("broken.xml");
    let attr =
        "an_attribute_mujoco_does_not_know_with_a_name_long_enough_to_push_the_line_number_out";
    std::fs::write(&xml, format!("<mujoco>\n  <worldbody>\n    <geom type=\"sphere\" size=\"1\" {attr}=\"1\"/>\n  </worldbody>\n</mujoco>\n"))
        .unwrap();
    let path = xml.display().to_string();
    let err = load_model(&path).expect_err("MuJoCo rejects the file");
    assert!(err.contains(&format!("unrecognized attribute: '{attr}'")), "{err}");
    assert!(err.contains("Element 'geom', line 3"), "{err}");
    assert!(err.len() > 99, "{} characters", err.len());
    // Through the rig: the same text after the model's name.
    let s = scenario("paper-positional-phase0", &[&format!("sim.model_path={path:?}")]);
    let e = Plant::new(&s.resolve().plant).err().expect("bad input").to_string();
    assert!(e.contains(&format!("model {path}")) && e.contains("Element 'geom', line 3"), "{e}");
}
