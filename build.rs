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
/// The package's folder as cargo gives it when it runs this script (not `env!`, which would
/// keep the folder the script was compiled in, wrong once `target/` is copied or moved).
fn manifest_dir() -> std::path::PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR").into()
}

fn main() {
    let dir = manifest_dir().join("third_party/mujoco/lib");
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
    source_revision();
}

/// `RIG_SOURCE_REVISION`: `git rev-parse HEAD`, the commit the build was made from (changes not
/// yet committed are not marked), for the summary's provenance. Without git or outside a
/// checkout nothing is set and the build goes on.
fn source_revision() {
    let git = |args: &[&str]| -> Option<String> {
        let out = std::process::Command::new("git")
            .args(args)
            .current_dir(manifest_dir())
            .output()
            .ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
    };
    let Some(rev) = git(&["rev-parse", "HEAD"]) else {
        return;
    };
    println!("cargo::rustc-env=RIG_SOURCE_REVISION={rev}");
    // Rebuild when HEAD moves (a commit or a checkout).
    if let Some(path) = git(&["rev-parse", "--git-path", "HEAD"]) {
        println!("cargo::rerun-if-changed={}", manifest_dir().join(path).display());
    }
    if let Some(head_ref) = git(&["symbolic-ref", "-q", "HEAD"])
        && let Some(path) = git(&["rev-parse", "--git-path", &head_ref])
    {
        println!("cargo::rerun-if-changed={}", manifest_dir().join(path).display());
    }
}
