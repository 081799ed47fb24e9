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
    builtin_files();
}

/// `$OUT_DIR/builtin_files.rs`, which `src/config/builtin.rs` includes: every shipped scenario
/// (`scenarios/*.toml`, by file stem), the data files they name (`scenarios/*.csv`, by file
/// name) and every self-contained model (`models/*.xml` without an `<include`, by file stem; a
/// model that includes others needs its files beside it, as `models/scene.xml` does), each
/// embedded with `include_str!`, sorted by name. Generated from the folders, so a scenario or a
/// model an instrument adds is built in without a line in the shared code.
fn builtin_files() {
    let root = manifest_dir();
    let list = |dir: &str, ext: &str, keep: &dyn Fn(&str) -> bool, by_stem: bool| {
        let mut entries: Vec<(String, String)> = std::fs::read_dir(root.join(dir))
            .unwrap_or_else(|e| panic!("{dir}/: {e}"))
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == ext))
            .filter(|p| keep(&std::fs::read_to_string(p).unwrap_or_default()))
            .map(|p| {
                let name = if by_stem { p.file_stem() } else { p.file_name() };
                (name.unwrap().to_string_lossy().into_owned(), p.display().to_string())
            })
            .collect();
        entries.sort();
        entries
            .iter()
            .map(|(n, p)| format!("    ({n:?}, include_str!({p:?})),\n"))
            .collect::<String>()
    };
    let all = |_: &str| true;
    let self_contained = |text: &str| !text.contains("<include");
    let code = format!(
        "/// The shipped scenarios, by name (the file stem), embedded.\n\
         pub const SCENARIOS: &[(&str, &str)] = &[\n{}];\n\n\
         /// The built-in models, by the name that follows [`PREFIX`].\n\
         pub const MODELS: &[(&str, &str)] = &[\n{}];\n\n\
         /// Data files the built-in scenarios name (`motion.file`), by file name.\n\
         pub const DATA: &[(&str, &str)] = &[\n{}];\n",
        list("scenarios", "toml", &all, true),
        list("models", "xml", &self_contained, true),
        list("scenarios", "csv", &all, false),
    );
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("builtin_files.rs"), code).expect("OUT_DIR is writable");
    println!("cargo::rerun-if-changed=scenarios");
    println!("cargo::rerun-if-changed=models");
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
