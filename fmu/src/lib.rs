//! The gyro-rig as an FMI 2.0 co-simulation FMU (docs/fmu.md): the C functions an FMI importer
//! calls, over the rig's own stepping interface.
//!
//! One instance is one run, behind the instrument-agnostic `FmuRun`
//! (`gyro_rig::instrument::fmu_run`) that `fmi2Instantiate` gets for the scenario's instrument
//! (`gyro_rig::outside::fmu_vector_run::fmu_run`): an instrument's own when it has a dialect
//! (`Instrument::dialect`), the vector run over its controller interface otherwise. This
//! library keeps the instance's phase, its logging, the parameters, the motion inputs as the
//! master set them, and the master's clock against the rig's steps (its `clock` module):
//! `fmi2ExitInitializationMode` builds the scenario (the FMU's `resources/scenario.toml` with
//! the parameters that were set) and sets the run up; `fmi2DoStep(t, h)` takes the run to the
//! rig step nearest the target time `t + h`; FMU states (its `state` module) are the run's
//! when it has them.
//!
//! Nothing is written to stdout; errors go through the master's logger.

#![allow(clippy::missing_safety_doc)]

mod clock;
mod state;

use gyro_rig::config::scenario::{MotionSource, Scenario};
use gyro_rig::instrument::fmu_run::{FmuRun, MotionValues};
use gyro_rig::motion::received::N_INPUTS;
use gyro_rig::outside::fmu_vector_run::fmu_run;
use gyro_rig::transport::fmi::{self, Parameter, Value};
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::path::PathBuf;

type Status = c_int;
const OK: Status = 0;
const WARNING: Status = 1;
const ERROR: Status = 3;
const FATAL: Status = 4;

type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    Terminated,
}

/// An instance's messages to the master's logger.
pub(crate) struct Logging {
    name: CString,
    logger: Option<Logger>,
    env: *mut c_void,
    on: bool,
}

impl Logging {
    fn log(&self, status: Status, category: &str, msg: &str) {
        if status == OK && !self.on {
            return;
        }
        let Some(logger) = self.logger else { return };
        let cat = CString::new(category).unwrap_or_default();
        // The message is the format (importers such as fmpy print it as it is); a '%' is
        // doubled so that a printf-style logger prints it as one.
        let text = CString::new(msg.replace('\0', " ").replace('%', "%%")).unwrap_or_default();
        // SAFETY: the master's logger, called as FMI 2.0 defines it, with no variadic arguments.
        unsafe { logger(self.env, self.name.as_ptr(), status, cat.as_ptr(), text.as_ptr()) };
    }

    /// An OK message of the run (`logAll`).
    fn info(&self, msg: &str) {
        self.log(OK, "logAll", msg);
    }

    fn error(&self, msg: &str) -> Status {
        self.log(ERROR, "logStatusError", msg);
        ERROR
    }
}

pub(crate) struct Instance {
    /// The run: set up from `fmi2ExitInitializationMode` to reset.
    run: Box<dyn FmuRun>,
    logging: Logging,
    resources: PathBuf,
    params: Vec<Parameter>,
    values: Vec<Value>,
    stop_time_s: Option<f64>,
    /// The motion inputs as the master set them, whether the scenario takes them, and their
    /// values when the run was set up (its first sample).
    motion: MotionValues,
    takes_motion: bool,
    motion_at_start: MotionValues,
    phase: Phase,
    n_steps: u64,
    timestep_s: f64,
}

impl Instance {
    fn log(&self, status: Status, category: &str, msg: &str) {
        self.logging.log(status, category, msg);
    }

    fn error(&self, msg: &str) -> Status {
        self.logging.error(msg)
    }

    fn parameter(&self, vr: c_uint) -> Option<usize> {
        vr.checked_sub(fmi::FIRST_PARAMETER_VR)
            .map(|i| i as usize)
            .filter(|&i| i < self.params.len())
    }

    /// Whether the run is set up.
    fn set_up(&self) -> bool {
        self.run.is_set_up()
    }

    /// The scenario of the run: the FMU's with the parameters that were set.
    fn scenario(&self) -> Result<Scenario, String> {
        let mut sets: Vec<String> = self
            .params
            .iter()
            .zip(&self.values)
            .filter(|(p, v)| p.start != **v)
            .map(|(p, v)| format!("{}={}", p.key, v.toml()))
            .collect();
        if let Some(t) = self.stop_time_s {
            sets.push(format!("sim.duration_s={t:?}"));
        }
        let file = self.resources.join("scenario.toml");
        Scenario::load(&file, &sets)
            .and_then(gyro_rig::instruments::checked)
            .map_err(|e| e.to_string())
    }

    /// Builds the scenario and sets the run up (once per run).
    fn start(&mut self) -> Result<(), String> {
        if self.set_up() {
            return Ok(());
        }
        let s = self.scenario()?;
        let (dt, n_steps) = (s.sim.timestep_s, (s.sim.duration_s / s.sim.timestep_s).round());
        let instance = self.logging.name.to_string_lossy().into_owned();
        self.run.set_up(s, self.motion, &instance)?;
        self.timestep_s = dt;
        self.n_steps = n_steps as u64;
        self.motion_at_start = self.motion;
        Ok(())
    }

    fn do_step(&mut self, current: f64, h: f64) -> Status {
        if self.phase != Phase::Stepping {
            return self.error(
                "fmi2DoStep outside the stepping phase (call fmi2ExitInitializationMode first)",
            );
        }
        let done = self.run.steps();
        match clock::steps_to(current, h, done, self.timestep_s, self.n_steps) {
            Ok(k) => self.advance(k),
            Err(why) => self.error(&why),
        }
    }

    /// `k` rig steps with the inputs as they are.
    fn advance(&mut self, k: u64) -> Status {
        let logging = &self.logging;
        match self.run.advance(k, self.motion, &|m| logging.info(m)) {
            Ok(()) => OK,
            Err(why) => self.error(&why),
        }
    }

    fn real(&self, vr: c_uint) -> Option<f64> {
        self.run.real(vr).or_else(|| self.input_or_parameter(vr))
    }

    /// A motion input (when the scenario takes them) or a Real parameter at `vr`.
    fn input_or_parameter(&self, vr: c_uint) -> Option<f64> {
        if let Some(k) = fmi::motion_input(vr).filter(|_| self.takes_motion) {
            return Some(self.motion[k]);
        }
        match self.parameter(vr).map(|i| self.values[i]) {
            Some(Value::Real(x)) => Some(x),
            _ => None,
        }
    }
}

/// The instance behind a component pointer.
unsafe fn inst<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    // SAFETY: a component is a pointer fmi2Instantiate returned, or null.
    unsafe { (c as *mut Instance).as_mut() }
}

/// Runs an FMI call, turning a panic into fmi2Fatal (a panic must not cross into C).
fn guard(f: impl FnOnce() -> Status) -> Status {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or(FATAL)
}

/// The `n` values of a C array (none when `n` is 0, whatever the pointer).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    // SAFETY: the master passes arrays of n elements.
    if n == 0 || p.is_null() { &[] } else { unsafe { std::slice::from_raw_parts(p, n) } }
}
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    // SAFETY: as `slice`.
    if n == 0 || p.is_null() { &mut [] } else { unsafe { std::slice::from_raw_parts_mut(p, n) } }
}

/// `file:///a/b%20c/resources` → `/a/b c/resources`.
fn path_of_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file://")?;
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    let rest = if rest.starts_with('/') { rest.to_string() } else { format!("/{rest}") };
    let b = rest.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

unsafe fn cstr(p: *const c_char) -> String {
    // SAFETY: a NUL-terminated string from the master, or null.
    if p.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    let r = std::panic::catch_unwind(|| {
        // SAFETY: the master's arguments, as FMI 2.0 defines them.
        let (name, guid, location) = unsafe { (cstr(name), cstr(guid), cstr(resource_location)) };
        let f = unsafe { functions.as_ref() };
        let logging = Logging {
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            logger: f.and_then(|f| f.logger),
            env: f.map_or(std::ptr::null_mut(), |f| f.component_environment),
            on: logging_on != 0,
        };
        if fmu_type != 1 {
            logging.error("this FMU is for co-simulation only (fmuType fmi2CoSimulation)");
            return std::ptr::null_mut();
        }
        let Some(dir) = path_of_uri(&location) else {
            logging.error(&format!("fmuResourceLocation {location:?} is not a file:// URI"));
            return std::ptr::null_mut();
        };
        let packed = std::fs::read_to_string(dir.join("guid")).unwrap_or_default();
        if packed.trim() != guid {
            logging.error(&format!(
                "GUID {guid:?} is not this FMU's ({:?}, in {})",
                packed.trim(),
                dir.display()
            ));
            return std::ptr::null_mut();
        }
        let run = Scenario::load(&dir.join("scenario.toml"), &[])
            .map_err(|e| e.to_string())
            .and_then(|s| {
                let it = gyro_rig::instruments::of(&s).map_err(|e| e.to_string())?;
                Ok((fmu_run(it, &s)?, s))
            });
        let (run, s) = match run {
            Ok(r) => r,
            Err(e) => {
                logging.error(&format!("the FMU's scenario: {e}"));
                return std::ptr::null_mut();
            }
        };
        let params = fmi::parameters(&s);
        let i = Box::new(Instance {
            run,
            logging,
            resources: dir,
            values: params.iter().map(|p| p.start).collect(),
            params,
            stop_time_s: None,
            motion: [0.0; N_INPUTS],
            takes_motion: s.motion.source == MotionSource::Inputs,
            motion_at_start: [0.0; N_INPUTS],
            phase: Phase::Instantiated,
            n_steps: 0,
            timestep_s: 0.0,
        });
        Box::into_raw(i) as *mut c_void
    });
    r.unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: made by Box::into_raw in fmi2Instantiate, freed once.
        let _ = std::panic::catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    on: c_int,
    _n: usize,
    _cats: *const *const c_char,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    i.logging.on = on != 0;
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tol_defined: c_int,
    _tol: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    guard(|| {
        if i.phase != Phase::Instantiated {
            return i.error("fmi2SetupExperiment after initialization");
        }
        if start != 0.0 {
            return i.error(&format!("startTime {start} s: the rig's runs start at 0 s"));
        }
        i.stop_time_s = (stop_defined != 0).then_some(stop);
        OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    if i.phase != Phase::Instantiated {
        return i.error("fmi2EnterInitializationMode twice");
    }
    i.phase = Phase::Initialization;
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    guard(|| {
        if i.phase != Phase::Initialization {
            return i.error("fmi2ExitInitializationMode outside initialization mode");
        }
        match i.start() {
            Ok(()) => {
                i.phase = Phase::Stepping;
                OK
            }
            Err(e) => i.error(&e),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    i.phase = Phase::Terminated;
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    guard(|| {
        i.run.stop();
        i.values = i.params.iter().map(|p| p.start).collect();
        i.stop_time_s = None;
        i.run.clear_inputs();
        i.motion = [0.0; N_INPUTS];
        i.phase = Phase::Instantiated;
        OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current: f64,
    h: f64,
    _no_set_prior: c_int,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    guard(|| i.do_step(current, h))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    i.error("fmi2CancelStep: fmi2DoStep always completes before it returns")
}

/// Outputs asked for in initialization mode need the run set up (the parameters are then fixed).
fn ready(i: &mut Instance) -> Result<(), Status> {
    if i.phase == Phase::Initialization && !i.set_up() {
        i.start().map_err(|e| i.error(&e))?;
    }
    Ok(())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    guard(|| {
        if vr.iter().any(|&r| i.run.is_output(r))
            && let Err(s) = ready(i)
        {
            return s;
        }
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            match i.real(*r) {
                Some(x) => *v = x,
                None => {
                    return i
                        .error(&format!("fmi2GetReal: no Real variable with value reference {r}"));
                }
            }
        }
        OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    let (vr, value) = unsafe { (slice(vr, n), slice(value, n)) };
    guard(|| {
        for (&r, &v) in vr.iter().zip(value) {
            if let Some(k) = fmi::motion_input(r).filter(|_| i.takes_motion) {
                // Checked when the rig takes it (finite, in range), naming the input.
                i.motion[k] = v;
                continue;
            }
            match i.run.set_real(r, v) {
                Some(Ok(())) => continue,
                Some(Err(why)) => return i.error(&why),
                None => {}
            }
            if let Err(s) = set_parameter(i, "fmi2SetReal", r, Value::Real(v)) {
                return s;
            }
        }
        OK
    })
}

/// Sets the parameter with value reference `r` to `v` for the FMI call `call`: an error when
/// there is no parameter of `v`'s type there, or when it is fixed already.
fn set_parameter(i: &mut Instance, call: &str, r: c_uint, v: Value) -> Result<(), Status> {
    let same = |k: &usize| i.params[*k].start.type_name() == v.type_name();
    let Some(k) = i.parameter(r).filter(same) else {
        return Err(i.error(&format!(
            "{call}: no settable {} parameter with value reference {r}",
            v.type_name()
        )));
    };
    settable(i, k)?;
    i.values[k] = v;
    Ok(())
}

/// The value of the parameter with value reference `r` for `call`, which reads the type of
/// `like`: an error when there is none of that type there.
fn parameter_value(i: &Instance, call: &str, r: c_uint, like: Value) -> Result<Value, Status> {
    match i.parameter(r).map(|k| i.values[k]) {
        Some(v) if v.type_name() == like.type_name() => Ok(v),
        _ => Err(
            i.error(&format!("{call}: no {} variable with value reference {r}", like.type_name()))
        ),
    }
}

/// A parameter may change until the run is set up.
fn settable(i: &Instance, k: usize) -> Result<(), Status> {
    if i.set_up() || !matches!(i.phase, Phase::Instantiated | Phase::Initialization) {
        return Err(i.error(&format!(
            "parameter {} is fixed once the run is set up: set it before fmi2ExitInitializationMode (or after fmi2Reset)",
            i.params[k].key
        )));
    }
    Ok(())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    for (&r, v) in vr.iter().zip(value.iter_mut()) {
        match parameter_value(i, "fmi2GetInteger", r, Value::Integer(0)) {
            Ok(Value::Integer(x)) => *v = x as c_int,
            Ok(_) => return ERROR, // not reached: the type was checked
            Err(s) => return s,
        }
    }
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    for (&r, v) in vr.iter().zip(value.iter_mut()) {
        *v = if let Some(b) = i.run.boolean(r) {
            b as c_int
        } else {
            match parameter_value(i, "fmi2GetBoolean", r, Value::Boolean(false)) {
                Ok(Value::Boolean(b)) => b as c_int,
                Ok(_) => return ERROR, // not reached: the type was checked
                Err(s) => return s,
            }
        };
    }
    OK
}

/// `fmi2SetInteger` and `fmi2SetBoolean`: their variables are parameters only, each value made
/// a [`Value`] of the type by `$of` and set by [`set_parameter`].
macro_rules! parameter_setter {
    ($name:ident, $of:expr) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: *mut c_void,
            vr: *const c_uint,
            n: usize,
            value: *const c_int,
        ) -> Status {
            let Some(i) = (unsafe { inst(c) }) else { return ERROR };
            let (vr, value) = unsafe { (slice(vr, n), slice(value, n)) };
            let of: fn(c_int) -> Value = $of;
            for (&r, &v) in vr.iter().zip(value) {
                if let Err(s) = set_parameter(i, stringify!($name), r, of(v)) {
                    return s;
                }
            }
            OK
        }
    };
}

parameter_setter!(fmi2SetInteger, |v| Value::Integer(v as i64));
parameter_setter!(fmi2SetBoolean, |v| Value::Boolean(v != 0));

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    if n == 0 { OK } else { i.error("fmi2GetString: this FMU has no String variables") }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    if n == 0 { OK } else { i.error("fmi2SetString: this FMU has no String variables") }
}

/// The FMI functions this FMU does not provide (its capability flags say so): an error.
macro_rules! unsupported {
    ($($name:ident ( $($arg:ident : $ty:ty),* );)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: *mut c_void, $($arg: $ty),*) -> Status {
            $(let _ = $arg;)*
            match unsafe { inst(c) } {
                Some(i) => i.error(concat!(stringify!($name), " is not supported by this FMU (see its capability flags)")),
                None => ERROR,
            }
        }
    )*};
}

unsupported! {
    fmi2SerializedFMUstateSize(s: *mut c_void, size: *mut usize);
    fmi2SerializeFMUstate(s: *mut c_void, bytes: *mut c_char, size: usize);
    fmi2DeSerializeFMUstate(bytes: *const c_char, size: usize, s: *mut *mut c_void);
    fmi2GetDirectionalDerivative(u: *const c_uint, nu: usize, z: *const c_uint, nz: usize, dv: *const f64, dz: *mut f64);
    fmi2SetRealInputDerivatives(vr: *const c_uint, n: usize, order: *const c_int, value: *const f64);
    fmi2GetRealOutputDerivatives(vr: *const c_uint, n: usize, order: *const c_int, value: *mut f64);
}

/// Status queries: no asynchronous steps, so only `fmi2LastSuccessfulTime` has an answer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut Status,
) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    i.log(WARNING, "logStatusWarning", "fmi2GetStatus: no asynchronous steps here");
    ERROR
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> Status {
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    // fmi2LastSuccessfulTime = 2
    if kind == 2 && !value.is_null() {
        unsafe { *value = i.run.t_s() };
        return OK;
    }
    ERROR
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    _c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Status {
    ERROR
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> Status {
    // fmi2Terminated = 3: true once the run has reached its end.
    let Some(i) = (unsafe { inst(c) }) else { return ERROR };
    if kind == 3 && !value.is_null() {
        unsafe { *value = i.run.over() as c_int };
        return OK;
    }
    ERROR
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    _c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Status {
    ERROR
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Resource URIs as importers write them: with and without `localhost`, percent-encoded.
    #[test]
    fn resource_uris() {
        assert_eq!(
            path_of_uri("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(path_of_uri("file://localhost/x/"), Some(PathBuf::from("/x/")));
        assert_eq!(path_of_uri("http://x"), None);
        assert_eq!(path_of_uri("file:///bad%zz"), None);
    }
}
