//! The FMU library's run-time search path for MuJoCo: `$ORIGIN` first (inside an unzipped FMU
//! `libmujoco.so.3.17.0` lies beside the library in `binaries/linux64/`), then the checkout's
//! `third_party/mujoco/lib` (for the library loaded straight from `target/release/`).
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../third_party/mujoco/lib");
    let dir = dir.canonicalize().unwrap_or(dir);
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let origin = if os == "macos" { "@loader_path" } else { "$ORIGIN" };
    println!("cargo::rustc-link-arg=-Wl,-rpath,{origin}");
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo::rerun-if-changed=build.rs");
}
