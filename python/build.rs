//! Lays out what the wheel carries beside the extension module, and where the module finds
//! MuJoCo at run time:
//!
//! - the MuJoCo library that ../setup.sh unpacked (`third_party/mujoco/lib/`) is copied into
//!   `gyro_rig/` at the same path below it (Linux: `libmujoco.so.3.17.0`, its soname; macOS:
//!   `mujoco.framework/Versions/A/libmujoco.3.17.0.dylib`, its install name below `@rpath`),
//!   and the module's run-time search path is its own directory (`$ORIGIN` / `@loader_path`),
//!   so an installed wheel needs neither the checkout nor LD_LIBRARY_PATH;
//!
//! The shipped models and scenarios need no copies: the rig's library carries them
//! (`config::builtin`), so the extension does. maturin packs `gyro_rig/` after cargo has
//! built the module (pyproject.toml includes the git-ignored library copy), so
//! `pip install ./python` gets it fresh.
use std::path::{Path, PathBuf};

fn main() {
    // At run time, not `env!`: the folder this script was compiled in may have moved since.
    let here = PathBuf::from(
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"),
    );
    let root = here.parent().expect("python/ is inside the checkout").to_path_buf();
    let package = here.join("gyro_rig");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let (link, origin) = match os.as_str() {
        "macos" => ("libmujoco.dylib", "@loader_path"),
        _ => ("libmujoco.so", "$ORIGIN"),
    };
    let lib_dir = root.join("third_party/mujoco/lib");
    match std::fs::canonicalize(lib_dir.join(link)) {
        Ok(real) => {
            let rel = real
                .strip_prefix(std::fs::canonicalize(&lib_dir).expect("lib dir"))
                .expect("library below lib/")
                .to_path_buf();
            copy_if_changed(&real, &package.join(&rel));
            println!("cargo::rerun-if-changed={}", real.display());
            println!("cargo::rerun-if-changed={}", package.join(&rel).display());
        }
        Err(_) => println!(
            "cargo::warning=MuJoCo not found in {}: run ./setup.sh first",
            lib_dir.display()
        ),
    }
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,{origin}");
    println!("cargo::rerun-if-changed=build.rs");
}

fn copy_if_changed(from: &Path, to: &Path) {
    let same = match (std::fs::read(from), std::fs::read(to)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if !same {
        std::fs::create_dir_all(to.parent().expect("a file's folder"))
            .expect("create the package's data folder");
        std::fs::copy(from, to)
            .unwrap_or_else(|e| panic!("copy {} to {}: {e}", from.display(), to.display()));
    }
}
