//! Embeds the run-time search path for the MuJoCo library that ./setup.sh unpacks, so that
//! `target/release/rig` and the test binaries run without LD_LIBRARY_PATH/DYLD_LIBRARY_PATH.
//!
//! Two entries, in this order:
//! 1. `<binary's directory>/../lib` (`$ORIGIN` on Linux, `@loader_path` on macOS): an
//!    installed `PREFIX/bin/rig` finds `PREFIX/lib` first (./install.sh lays it out so) and
//!    does not depend on the checkout;
//! 2. the checkout's `third_party/mujoco/lib`, for the binaries in `target/` (their `../lib`
//!    does not exist).
//!
//! On macOS the library's install name is `@rpath/mujoco.framework/Versions/A/libmujoco.3.17.0.dylib`
//! (as shipped in the wheel), so ./setup.sh and ./install.sh put the file at that path below
//! each entry; on Linux the soname is `libmujoco.so.3.17.0`, directly in it.
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("third_party/mujoco/lib");
    // The target's OS, not the host's (build scripts are compiled for the host).
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let (lib, origin) = match os.as_str() {
        "macos" => ("libmujoco.dylib", "@loader_path"),
        _ => ("libmujoco.so", "$ORIGIN"),
    };
    if !dir.join(lib).exists() {
        println!("cargo::warning=MuJoCo not found in {}: run ./setup.sh first", dir.display());
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{origin}/../lib");
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo::rerun-if-changed=build.rs");
}
