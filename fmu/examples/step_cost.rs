//! The FMU's own cost per `fmi2DoStep` from a native caller, against the rig's own step, in
//! one process on the same scenario (docs/fmu.md#cost):
//!
//! ```sh
//! rig fmu --mode positional --out target/positional.fmu
//! cargo run --release -p gyro-rig-fmu --example step_cost -- target/positional.fmu [REPS]
//! ```
//!
//! (a) the rig: `pipeline::set_up` then `advance` with its built-in positional law (no
//! recording, no files); (b) the FMU, unzipped and loaded with `dlopen`: per step `fmi2GetReal`
//! of the reading and H, `fmi2SetReal` of −ε·H·s, `fmi2DoStep` of one rig step — what a master
//! does. Both over the FMU's whole `sim.duration_s`, interleaved, REPS times (default 3); the
//! medians of process CPU time per step and their ratio are printed.

use gyro_rig::config::scenario::Scenario;
use gyro_rig::instruments::directional_gyro::pipeline::{self, RunOptions};
use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::path::Path;

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const c_void,
    c_int,
    c_int,
) -> *mut c_void;
type Setup = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type Mode = unsafe extern "C" fn(*mut c_void) -> c_int;
type GetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64) -> c_int;
type SetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *const f64) -> c_int;
type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
type Free = unsafe extern "C" fn(*mut c_void);

fn cpu_s() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid timespec for the process CPU clock.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

unsafe fn sym<T: Copy>(lib: *mut c_void, name: &str) -> T {
    let c = CString::new(name).unwrap();
    // SAFETY: the FMU exports the FMI 2.0 functions with these signatures.
    let p = unsafe { libc::dlsym(lib, c.as_ptr()) };
    assert!(!p.is_null(), "the FMU does not export {name}");
    unsafe { std::mem::transmute_copy(&p) }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let fmu = Path::new(args.first().expect("usage: step_cost FILE.fmu [REPS]"));
    let reps: usize = args.get(1).map(|r| r.parse().expect("REPS")).unwrap_or(3);
    let dir = std::env::temp_dir().join(format!("gyro-rig-step-cost-{}", std::process::id()));
    let unzip = std::process::Command::new("python3")
        .args(["-m", "zipfile", "-e"])
        .arg(fmu)
        .arg(&dir)
        .status()
        .unwrap();
    assert!(unzip.success(), "cannot unzip {}", fmu.display());
    let resources = dir.join("resources");
    let scenario = Scenario::load(&resources.join("scenario.toml"), &[]).unwrap();
    let guid =
        CString::new(std::fs::read_to_string(resources.join("guid")).unwrap().trim()).unwrap();
    let uri = CString::new(format!("file://{}", resources.display())).unwrap();
    let so = CString::new(dir.join("binaries/linux64/gyro_rig.so").display().to_string()).unwrap();
    // SAFETY: loading the FMU's library; its symbols are the FMI 2.0 functions.
    let lib = unsafe { libc::dlopen(so.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
    assert!(!lib.is_null(), "dlopen failed");
    let (instantiate, setup, enter, exit, get, set, step, free): (
        Instantiate,
        Setup,
        Mode,
        Mode,
        GetReal,
        SetReal,
        DoStep,
        Free,
    ) = unsafe {
        (
            sym(lib, "fmi2Instantiate"),
            sym(lib, "fmi2SetupExperiment"),
            sym(lib, "fmi2EnterInitializationMode"),
            sym(lib, "fmi2ExitInitializationMode"),
            sym(lib, "fmi2GetReal"),
            sym(lib, "fmi2SetReal"),
            sym(lib, "fmi2DoStep"),
            sym(lib, "fmi2FreeInstance"),
        )
    };
    let dt = scenario.sim.timestep_s;
    let n = (scenario.sim.duration_s / dt).round() as u64;
    let eps = scenario.correction.epsilon_per_s;
    let rig = || {
        let t0 = cpu_s();
        let mut r = pipeline::set_up(&scenario, &RunOptions::default()).unwrap();
        pipeline::advance(&mut r, false).unwrap();
        (cpu_s() - t0) / n as f64
    };
    let fmu_run = || unsafe {
        let t0 = cpu_s();
        let c =
            instantiate(c"bench".as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), std::ptr::null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(enter(c), 0);
        assert_eq!(exit(c), 0);
        let (outs, input) = ([2u32, 6u32], [0u32]);
        let mut v = [0.0; 2];
        for i in 0..n {
            get(c, outs.as_ptr(), 2, v.as_mut_ptr());
            let m = -(eps * v[1] * v[0]);
            set(c, input.as_ptr(), 1, &m);
            assert_eq!(step(c, i as f64 * dt, dt, 1), 0);
        }
        free(c);
        (cpu_s() - t0) / n as f64
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for k in 0..reps {
        if k % 2 == 0 {
            a.push(rig());
            b.push(fmu_run());
        } else {
            b.push(fmu_run());
            a.push(rig());
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (ma, mb) = (median(&mut a), median(&mut b));
    println!(
        "scenario {} ({} steps of {dt} s, {reps} repetitions, medians of process CPU time)",
        scenario.name, n
    );
    println!("rig step (set-up + advance)        {:.3} µs/step", ma * 1e6);
    println!("FMU fmi2DoStep (+ GetReal, SetReal) {:.3} µs/step", mb * 1e6);
    println!("ratio FMU / rig                    {:.3}", mb / ma);
    let _ = std::fs::remove_dir_all(&dir);
}
