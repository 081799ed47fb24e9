//! `setup.sh` picks the MuJoCo wheel for the platform: the selection alone, for every
//! supported platform and an unsupported one (`--print-wheel`, no download), and on this
//! machine the library `./setup.sh` installed is the one its selection names.

mod common;
use common::repo;
use std::collections::BTreeMap;
use std::process::Command;

/// `setup.sh --print-wheel OS ARCH`: exit code, the `key value` lines, stderr.
fn print_wheel(os: &str, arch: &str) -> (Option<i32>, BTreeMap<String, String>, String) {
    let o = Command::new("bash")
        .arg(repo("setup.sh"))
        .args(["--print-wheel", os, arch])
        .output()
        .expect("bash runs");
    let fields = String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter_map(|l| l.split_once(' ').map(|(k, v)| (k.to_string(), v.to_string())))
        .collect();
    (o.status.code(), fields, String::from_utf8_lossy(&o.stderr).into_owned())
}

/// (uname -s, uname -m, wheel platform tag, library in the wheel, its place under lib/).
const SUPPORTED: [(&str, &str, &str, &str, &str); 3] = [
    (
        "Linux",
        "x86_64",
        "manylinux_2_28_x86_64",
        "mujoco/libmujoco.so.3.17.0",
        "libmujoco.so.3.17.0",
    ),
    (
        "Linux",
        "aarch64",
        "manylinux_2_28_aarch64",
        "mujoco/libmujoco.so.3.17.0",
        "libmujoco.so.3.17.0",
    ),
    // The dylib's install name is @rpath/mujoco.framework/Versions/A/libmujoco.3.17.0.dylib.
    (
        "Darwin",
        "arm64",
        "macosx_11_0_arm64",
        "mujoco/libmujoco.3.17.0.dylib",
        "mujoco.framework/Versions/A/libmujoco.3.17.0.dylib",
    ),
];

#[test]
fn each_supported_platform_gets_its_own_pinned_wheel() {
    let mut hashes = Vec::new();
    for (os, arch, tag, lib, dest) in SUPPORTED {
        let (code, f, err) = print_wheel(os, arch);
        assert_eq!(code, Some(0), "{os} {arch}: {err}");
        let wheel = &f["wheel"];
        assert!(
            wheel.starts_with("mujoco-3.17.0-cp311-cp311-") && wheel.ends_with(".whl"),
            "{os} {arch}: {wheel}"
        );
        // The wheel's platform tag (one of its compatible tags) is the one pip is asked for.
        assert!(
            wheel.contains(tag) && f["platform"] == tag,
            "{os} {arch}: {wheel} / {}",
            f["platform"]
        );
        let sha = &f["sha256"];
        assert!(
            sha.len() == 64 && sha.chars().all(|c| c.is_ascii_hexdigit()),
            "{os} {arch}: sha256 {sha}"
        );
        assert_eq!(f["library"], format!("{lib} -> third_party/mujoco/lib/{dest}"), "{os} {arch}");
        hashes.push(sha.clone());
    }
    hashes.sort();
    hashes.dedup();
    assert_eq!(hashes.len(), SUPPORTED.len(), "one distinct wheel per platform");
}

#[test]
fn an_unsupported_platform_is_refused_with_the_list_of_supported_ones() {
    for (os, arch) in [
        ("Darwin", "x86_64"),
        ("Linux", "riscv64"),
        ("MINGW64_NT-10.0", "x86_64"),
        ("FreeBSD", "amd64"),
    ] {
        let (code, f, err) = print_wheel(os, arch);
        assert_eq!(code, Some(1), "{os} {arch}");
        assert!(f.is_empty(), "{os} {arch}: nothing on stdout");
        assert!(err.contains(&format!("unsupported platform: {os} {arch}")), "{err}");
        assert!(err.contains("Linux x86_64, Linux aarch64 and macOS arm64"), "{err}");
    }
}

/// This machine: the library ./setup.sh installed is the selected wheel's, verified by the
/// selected hash (setup.sh leaves `.verified-<sha256>` only after checking it).
#[test]
fn this_platform_is_set_up_from_its_selected_wheel() {
    let uname = |flag: &str| {
        let o = Command::new("uname").arg(flag).output().expect("uname runs");
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    let (os, arch) = (uname("-s"), uname("-m"));
    let (code, f, err) = print_wheel(&os, &arch);
    assert_eq!(code, Some(0), "{os} {arch} is not supported here: {err}");
    let dest = f["library"].rsplit(" -> ").next().unwrap().to_string();
    let dir = repo("third_party/mujoco");
    assert!(repo(&dest).is_file(), "{dest} missing: run ./setup.sh");
    assert!(
        dir.join(format!(".verified-{}", f["sha256"])).is_file(),
        "no verification mark for {}",
        f["sha256"]
    );
    // Idempotent: a second run does nothing and succeeds at once.
    let o = Command::new("bash").arg(repo("setup.sh")).output().unwrap();
    assert!(o.status.success() && o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_arguments_are_a_usage_error() {
    for args in [&["--print-wheel", "Linux"][..], &["--bogus"][..]] {
        let o = Command::new("bash").arg(repo("setup.sh")).args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("usage"), "{args:?}");
    }
}
