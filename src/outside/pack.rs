//! `rig fmu`: packs a scenario as an FMI 2.0 co-simulation FMU (docs/fmu.md).
//!
//! ```text
//! NAME.fmu
//! ├── modelDescription.xml          variables, units, parameters with the scenario's values
//! ├── binaries/linux64/gyro_rig.so  the FMU library (crate fmu/), RUNPATH $ORIGIN first
//! ├── binaries/linux64/libmujoco.so.3.17.0
//! └── resources/
//!     ├── scenario.toml             the resolved scenario, sim.model_path = "model.xml"
//!     ├── model.xml                 the MJCF the FMU loads (an instrument's built-in model:
//!     │                             only if its dialect packs it, `Dialect::packed_model`,
//!     │                             else none, the library carries it)
//!     └── guid                      the GUID of modelDescription.xml, checked at fmi2Instantiate
//! ```

use crate::base::error::RigError;
use crate::config::scenario::Scenario;
use crate::instrument::controller::{VectorLaw, vector_law};
use crate::instrument::dialect::FmuIds;
use crate::instrument::{Instrument, RunOptions};
use crate::output::zip::Zip;
use crate::outside::fmi_vector;
use std::path::{Path, PathBuf};

/// Whether an FMU can be packed for the instrument `it`: every one of the rig's own instruments
/// with a controller interface (its FMU in its own dialect, `Instrument::dialect`, or the
/// interface's, [`fmi_vector`]); `Err` says why not for an instrument without one, or one
/// registered by a program's own crate, which the FMU library does not carry.
pub fn serves(it: &dyn Instrument) -> Result<(), &'static str> {
    it.controller()?;
    if !crate::instruments::ALL.iter().any(|i| i.part().name == it.part().name) {
        return Err("the FMU library carries the rig's own instruments only: an instrument \
             registered by a program's own crate is not in it (its law runs from Python, \
             `run(scenario, law=…)`, or over lock-step, `rig serve`)");
    }
    Ok(())
}

/// Checks before packing that the scenario's FMU can run as its instrument takes it: a law
/// from the master ([`fmi_vector::Takes::Law`]) is handed to one step of the scenario, which the
/// instrument refuses with its reason when it takes none (a compass whose design has no
/// torquers); a motion from the master needs an instrument that takes one. An FMU in an
/// instrument's own dialect takes what its description says, nothing to check here.
pub fn check_takes(s: &Scenario, it: &dyn Instrument) -> Result<(), RigError> {
    let iface = it.controller().map_err(RigError::input)?;
    if it.dialect().is_some() {
        return Ok(());
    }
    if fmi_vector::takes(s) == fmi_vector::Takes::Motion {
        return it.motion_inputs().map_err(RigError::input);
    }
    struct Zero;
    impl VectorLaw for Zero {
        fn name(&self) -> &str {
            "zero"
        }
        fn actuate(&mut self, _: f64, _: &[f64], _: &mut [f64]) {}
    }
    let mut one = s.clone();
    one.sim.duration_s = s.sim.timestep_s;
    let opts = RunOptions { law: Some(vector_law(iface, || Zero)), ..RunOptions::default() };
    crate::instruments::run(&one, &opts).map(|_| ())
}

/// The FMU's model identifier: the library is `binaries/linux64/<it>.so`.
pub const MODEL_IDENTIFIER: &str = "gyro_rig";
/// The FMU library's file name as cargo builds it.
pub const LIBRARY_FILE: &str = "libgyro_rig_fmu.so";

/// Where the built FMU library is: beside the running `rig` (target/release/), or in an
/// installed prefix's `lib/`.
pub fn find_library() -> Result<PathBuf, RigError> {
    let exe = std::env::current_exe()
        .map_err(|e| RigError::other(format!("cannot find the rig executable: {e}")))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    let candidates = [dir.join(LIBRARY_FILE), dir.join("../lib").join(LIBRARY_FILE)];
    candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        RigError::other(format!(
            "the FMU library {LIBRARY_FILE} is not beside {} nor in its ../lib: build it with `cargo build --release -p gyro-rig-fmu`",
            exe.display()
        ))
    })
}

/// The MuJoCo library this process runs with (its path from /proc/self/maps).
pub fn find_mujoco() -> Result<PathBuf, RigError> {
    let maps = std::fs::read_to_string("/proc/self/maps")
        .map_err(|e| RigError::other(format!("/proc/self/maps: {e}")))?;
    maps.lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| Path::new(p).file_name().is_some_and(|n| n.to_string_lossy().starts_with("libmujoco.so")))
        .map(PathBuf::from)
        .ok_or_else(|| RigError::other("cannot find the MuJoCo library this rig runs with (no libmujoco.so in /proc/self/maps)"))
}

/// A GUID for the FMU: from its model description's text (the same scenario and rig, the same
/// GUID), in the 8-4-4-4-12 form.
fn guid_of(text: &str) -> String {
    let a = crate::base::hash::fnv1a64(text.as_bytes());
    let b = crate::base::hash::fnv1a64(format!("{text}\u{1}").as_bytes());
    let h = format!("{a:016x}{b:016x}");
    format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}

/// Writes `out` (the .fmu) for scenario `s` with the FMU library and MuJoCo at the given paths.
pub fn pack(s: &Scenario, out: &Path, library: &Path, mujoco: &Path) -> Result<(), RigError> {
    if !(cfg!(target_os = "linux") && cfg!(target_arch = "x86_64")) {
        return Err(RigError::other("rig fmu packs binaries/linux64 only: run it on Linux x86-64"));
    }
    let read =
        |p: &Path| std::fs::read(p).map_err(|e| RigError::other(format!("{}: {e}", p.display())));
    let it = crate::instruments::of(s)?;
    let iface = it.controller().map_err(RigError::input)?;
    let dialect = it.dialect();
    let model = match &s.sim.model_path {
        Some(p) => Some(
            std::fs::read_to_string(p)
                .map_err(|e| RigError::input(format!("sim.model_path {p}: {e}")))?,
        ),
        // The library carries the built-in models but those a dialect packs.
        None => dialect.and_then(|d| d.packed_model()).map(String::from),
    };
    if model.as_ref().is_some_and(|m| m.contains("<include")) {
        return Err(RigError::input(
            "the model includes other files (<include>): rig fmu packs one MJCF file; inline them first",
        ));
    }
    let mut packed = s.clone();
    if model.is_some() {
        packed.sim.model_path = Some("model.xml".into());
    }
    let toml = toml::to_string(&packed).expect("a scenario serialises");
    let tool = format!("gyro-rig {} (rig fmu)", env!("CARGO_PKG_VERSION"));
    let describe = |guid: &str| match dialect {
        Some(d) => {
            let ids = FmuIds { model_identifier: MODEL_IDENTIFIER, guid, generation_tool: &tool };
            d.model_description(&packed, ids)
        }
        None => {
            let part = it.part();
            let what = format!("{} ({})", part.name, iface.name);
            let ids = (MODEL_IDENTIFIER, guid, tool.as_str());
            fmi_vector::model_description(&packed, iface, part.fields, &what, ids)
        }
    };
    let guid = guid_of(&(describe("") + &toml));
    let description = describe(&guid);
    let mujoco_name =
        mujoco.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut z = Zip::default();
    z.add("modelDescription.xml", description.as_bytes(), 0o644)?;
    z.add(&format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &read(library)?, 0o755)?;
    z.add(&format!("binaries/linux64/{mujoco_name}"), &read(mujoco)?, 0o755)?;
    z.add("resources/scenario.toml", toml.as_bytes(), 0o644)?;
    if let Some(model) = &model {
        z.add("resources/model.xml", model.as_bytes(), 0o644)?;
    }
    z.add("resources/guid", guid.as_bytes(), 0o644)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| RigError::input(format!("--out {}: {e}", out.display())))?;
    }
    crate::output::files::write_atomic(out, &z.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The GUID has the registry form and follows the text.
    #[test]
    fn guid_form() {
        let g = guid_of("a");
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(g.matches('-').count(), 4);
        assert_ne!(g, guid_of("b"));
        assert_eq!(g, guid_of("a"));
    }
}
