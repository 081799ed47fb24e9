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
    source_revision();
}

/// `RIG_SOURCE_REVISION`: `git rev-parse HEAD`, the commit the build was made from (changes not
/// yet committed are not marked), for the summary's provenance. Without git or outside a
/// checkout nothing is set and the build goes on.
fn source_revision() {
    let git = |args: &[&str]| -> Option<String> {
        let out = std::process::Command::new("git").args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
    };
    let Some(rev) = git(&["rev-parse", "HEAD"]) else { return };
    println!("cargo::rustc-env=RIG_SOURCE_REVISION={rev}");
    // Rebuild when HEAD moves (a commit or a checkout).
    if let Some(path) = git(&["rev-parse", "--git-path", "HEAD"]) {
        println!("cargo::rerun-if-changed={}", std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path).display());
    }
    if let Some(head_ref) = git(&["symbolic-ref", "-q", "HEAD"])
        && let Some(path) = git(&["rev-parse", "--git-path", &head_ref])
    {
        println!("cargo::rerun-if-changed={}", std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path).display());
    }
}
