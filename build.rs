//! Embeds an rpath to the MuJoCo library that ./setup.sh unpacks, so that `target/release/rig`
//! and the test binaries run without LD_LIBRARY_PATH.
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("third_party/mujoco/lib");
    if !dir.join("libmujoco.so").exists() {
        println!(
            "cargo::warning=MuJoCo not found in {}: run ./setup.sh first",
            dir.display()
        );
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo::rerun-if-changed=build.rs");
}
