//! The example's run-time search path for MuJoCo, as the rig's own build script sets it for
//! `rig`: `<binary's directory>/../lib` (an installed layout), then the checkout's
//! `third_party/mujoco/lib` (which ./setup.sh fills) for the binaries in `target/`.
fn main() {
    let manifest: std::path::PathBuf =
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR").into();
    let dir = manifest.join("../../third_party/mujoco/lib");
    let dir = dir.canonicalize().unwrap_or(dir);
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let origin = if os == "macos" { "@loader_path" } else { "$ORIGIN" };
    println!("cargo::rustc-link-arg=-Wl,-rpath,{origin}/../lib");
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo::rerun-if-changed=build.rs");
}
