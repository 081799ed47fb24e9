//! The gyro-rig as an FMI 2.0 co-simulation FMU (docs/fmu.md): the C functions an FMI importer
//! calls, over the rig's own stepping interface.
//!
//! The directional gyro's FMU — the one instrument with a dialect of its own
//! (`Instrument::dialect`), its variables those of
//! `gyro_rig::instruments::directional_gyro::outside::fmu_ports` — steps the gyro's pipeline
//! itself. One instance is one run: `fmi2ExitInitializationMode` builds the scenario (the FMU's
//! `resources/scenario.toml` with the parameters that were set) and sets the run up through
//! the rig's pipeline with `InputLaw` as the correction law — so the torques the master sets
//! meet the same digital layer (`correction.sample_hz`, `correction.max_torque_n_m`) and sensor
//! chain as a built-in law's. `fmi2DoStep(t, h)` takes whole rig steps to the one nearest the
//! target time `t + h` (its `clock` module, [`gyro_rig::instruments::directional_gyro::pipeline::step`]), then takes the coming
//! control instant's sample ahead so that the outputs show the reading the law gets next.
//! Chosen over running the pipeline on a worker thread: one thread, no hand-over per step, and
//! a communication step that need not be a multiple of the control period.
//!
//! Every other instrument's FMU — its law a vector law over its controller interface — runs
//! the instrument's own pipeline on a worker thread that meets `fmi2DoStep` at each
//! communication point (its `vector` module): that pipeline owns its loop.
//!
//! Nothing is written to stdout; errors go through the master's logger.

#![allow(clippy::missing_safety_doc)]

mod clock;
mod state;
mod vector;

use gyro_rig::config::scenario::{InputsAt, MotionSource, Scenario};
use gyro_rig::instruments::directional_gyro::outside::fmu_ports::{
    INNER_TORQUE_VR, OUTER_TORQUE_VR, PORTS,
};
use gyro_rig::instruments::directional_gyro::physics::correction::WithLaw;
use gyro_rig::instruments::directional_gyro::physics::correction::{
    CorrectionLaw, LawInput, Torques,
};
use gyro_rig::instruments::directional_gyro::pipeline::{self, Rig, RunOptions, View};
use gyro_rig::motion::feed::{MotionFeed, MotionInputs};
use gyro_rig::motion::received::{MotionSample, N_INPUTS};
use gyro_rig::outside::fmi_vector;
use gyro_rig::transport::fmi::{self, Parameter, Value};
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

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

/// The ship's motion the master set (`motion.source = "inputs"`), taken by the rig at each
/// `fmi2DoStep` as the state at the step's end or start (`motion.inputs_at`).
struct InputMotion {
    values: Arc<Mutex<[f64; N_INPUTS]>>,
    instance: String,
}

impl MotionFeed for InputMotion {
    fn sample(&mut self, t_s: f64) -> Result<MotionSample, String> {
        Ok(MotionSample { t_s, values: *self.values.lock().unwrap_or_else(|e| e.into_inner()) })
    }
    fn name(&self) -> String {
        format!("FMI 2.0 master (FMU instance \"{}\"): the motion_* input variables", self.instance)
    }
}

/// The torques the master set, read by the rig's digital layer at its control instants.
struct InputLaw {
    inputs: Arc<Mutex<Torques>>,
    instance: String,
}

impl CorrectionLaw for InputLaw {
    fn name(&self) -> &str {
        "fmu-input"
    }
    fn torques(&mut self, _: &LawInput) -> Torques {
        *self.inputs.lock().unwrap_or_else(|e| e.into_inner())
    }
    fn wants_state(&self) -> bool {
        true
    }
    fn provenance(&self) -> Option<String> {
        Some(format!("FMI 2.0 co-simulation master (FMU instance \"{}\")", self.instance))
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    Terminated,
}

pub(crate) struct Instance {
    /// The run (it owns its resolved inputs), from `fmi2ExitInitializationMode` to reset.
    rig: Option<Rig>,
    name: CString,
    logger: Option<Logger>,
    env: *mut c_void,
    logging_on: bool,
    resources: PathBuf,
    params: Vec<Parameter>,
    values: Vec<Value>,
    stop_time_s: Option<f64>,
    inputs: Arc<Mutex<Torques>>,
    /// The motion inputs as the master set them, whether the scenario takes them, and their
    /// values when the run was set up (its first sample).
    motion: Arc<Mutex<[f64; N_INPUTS]>>,
    takes_motion: bool,
    motion_at_start: [f64; N_INPUTS],
    phase: Phase,
    view: View,
    n_steps: u64,
    timestep_s: f64,
    /// Drift (deg/h) and tilt amplitude (deg) once the run is complete.
    estimates: Option<(f64, f64)>,
    /// The run's communication steps so far: rig steps and the inputs they were taken with
    /// (an FMU state is these, replayed: [`state`]).
    history: Vec<(u64, Torques, [f64; N_INPUTS])>,
    /// An instrument other than the directional gyro: its run on a worker thread.
    vector: Option<vector::Vector>,
}

impl Instance {
    fn log(&self, status: Status, category: &str, msg: &str) {
        if status == OK && !self.logging_on {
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

    fn error(&self, msg: &str) -> Status {
        self.log(ERROR, "logStatusError", msg);
        ERROR
    }

    fn parameter(&self, vr: c_uint) -> Option<usize> {
        vr.checked_sub(fmi::FIRST_PARAMETER_VR)
            .map(|i| i as usize)
            .filter(|&i| i < self.params.len())
    }

    /// Whether the run is set up.
    fn set_up(&self) -> bool {
        self.rig.is_some() || self.vector.as_ref().is_some_and(|v| v.worker.is_some())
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
        let instance = self.name.to_string_lossy().into_owned();
        if let Some(v) = self.vector.as_mut() {
            let motion = *self.motion.lock().unwrap_or_else(|e| e.into_inner());
            self.timestep_s = s.sim.timestep_s;
            self.n_steps = (s.sim.duration_s / s.sim.timestep_s).round() as u64;
            self.motion_at_start = motion;
            let w = vector::Worker::start(s, v.iface, v.fields, v.takes, motion, instance)?;
            v.worker = Some(w);
            return Ok(());
        }
        let inputs = self.inputs.clone();
        let (motion, name) = (self.motion.clone(), instance.clone());
        let mut opts = RunOptions::default()
            .with_law(move || InputLaw { inputs: inputs.clone(), instance: instance.clone() });
        if self.takes_motion {
            opts.motion = Some(MotionInputs {
                feed: Arc::new(move || {
                    Box::new(InputMotion { values: motion.clone(), instance: name.clone() })
                        as Box<dyn MotionFeed>
                }),
                each_control_instant: false,
            });
            self.motion_at_start = *self.motion.lock().unwrap_or_else(|e| e.into_inner());
        }
        let mut rig = pipeline::set_up(&s, &opts).map_err(|e| e.to_string())?;
        self.timestep_s = s.sim.timestep_s;
        self.n_steps = (s.sim.duration_s / s.sim.timestep_s).round() as u64;
        pipeline::sample_ahead(&mut rig);
        self.view = pipeline::view(&rig);
        self.rig = Some(rig);
        self.history.clear();
        Ok(())
    }

    fn stop(&mut self) {
        if let Some(v) = self.vector.as_mut() {
            v.worker = None;
        }
        self.rig = None;
        self.estimates = None;
        self.view = View::default();
        self.history.clear();
    }

    fn do_step(&mut self, current: f64, h: f64) -> Status {
        if self.phase != Phase::Stepping {
            return self.error(
                "fmi2DoStep outside the stepping phase (call fmi2ExitInitializationMode first)",
            );
        }
        if self.vector.is_some() {
            return self.vector_step(current, h);
        }
        let done = (self.view.t_s / self.timestep_s).round() as u64;
        match clock::steps_to(current, h, done, self.timestep_s, self.n_steps) {
            Ok(k) => self.advance(k),
            Err(why) => self.error(&why),
        }
    }

    /// `fmi2DoStep` of an instrument whose run is on its worker thread: the step to the rig
    /// step nearest `current + h`, with the actuations and the motion as the master set them.
    fn vector_step(&mut self, current: f64, h: f64) -> Status {
        let motion = *self.motion.lock().unwrap_or_else(|e| e.into_inner());
        let (dt, n) = (self.timestep_s, self.n_steps);
        let done = self.vector.as_ref().map_or(0, |v| v.steps());
        let k = match clock::steps_to(current, h, done, dt, n) {
            Ok(k) => k,
            Err(why) => return self.error(&why),
        };
        let late = self.takes_motion
            && k > 1
            && self.scenario().is_ok_and(|s| s.motion.inputs_at == InputsAt::Start);
        if late {
            return self.error(&format!(
                "fmi2DoStep of {k} rig steps with motion.inputs_at = \"start\": the deck follows the received motion one rig step late, so a communication step longer than one step (sim.timestep_s = {dt} s) would need the ship's motion past its last sample"
            ));
        }
        let Some(v) = self.vector.as_mut() else { return ERROR };
        let result = match v.worker.as_mut() {
            Some(w) => w.step(done + k, &v.actuations, motion),
            None => Err("no run set up".into()),
        };
        let complete = v.complete();
        match result {
            Err(why) => self.error(&format!("fmi2DoStep: {why}")),
            Ok(()) => {
                if complete {
                    self.log(OK, "logAll", "run complete: its summary fields are set");
                }
                OK
            }
        }
    }

    /// `k` rig steps with the inputs as they are, the coming sample taken ahead, the outputs
    /// and, at the run's end, the estimates.
    fn advance(&mut self, k: u64) -> Status {
        let inputs = *self.inputs.lock().unwrap_or_else(|e| e.into_inner());
        let motion = *self.motion.lock().unwrap_or_else(|e| e.into_inner());
        let Some(rig) = self.rig.as_mut() else { return self.error("no run set up") };
        // The ship's motion over this communication step, from the rig's steps (not the
        // master's rounded times).
        let dt = self.timestep_s;
        let done = (self.view.t_s / dt).round() as u64;
        if let Err(why) = pipeline::motion_point(rig, done as f64 * dt, (done + k) as f64 * dt) {
            return self.error(&format!("fmi2DoStep: the motion inputs: {why}"));
        }
        self.history.push((k, inputs, motion));
        for _ in 0..k {
            match pipeline::step(rig) {
                Ok(false) => {}
                Ok(true) => break,
                Err(e) => return self.error(&e.to_string()),
            }
        }
        pipeline::sample_ahead(rig);
        self.view = pipeline::view(rig);
        if let Some(why) = pipeline::stop_reason(rig) {
            return self.error(&format!("the run ended early: {why}"));
        }
        if self.view.over && self.estimates.is_none() {
            let est = pipeline::estimate(rig);
            let sum = pipeline::summarise(rig, est.as_ref());
            self.estimates = Some((
                sum.drift_deg_per_h.unwrap_or(f64::NAN),
                sum.tilt_amplitude_deg.unwrap_or(f64::NAN),
            ));
            self.log(OK, "logAll", &format!("run complete: drift {:?} deg/h", sum.drift_deg_per_h));
        }
        OK
    }

    fn real(&self, vr: c_uint) -> Option<f64> {
        if let Some(x) = self.vector.as_ref().and_then(|v| v.real(vr)) {
            return Some(x);
        }
        if self.vector.is_some() {
            return self.input_or_parameter(vr);
        }
        let v = &self.view;
        let s = &v.state;
        let inputs = *self.inputs.lock().unwrap_or_else(|e| e.into_inner());
        let (yaw, pitch, roll) =
            (gyro_rig::motion::YAW, gyro_rig::motion::PITCH, gyro_rig::motion::ROLL);
        let p = s.vehicle_velocity_m_s;
        Some(match vr {
            0 => inputs.outer_n_m,
            1 => inputs.inner_n_m,
            2 => v.reading_rad,
            3 => v.raw_rad,
            4 => s.alpha_rad,
            5 => s.beta_rad,
            6 => v.h_n_m_s,
            7 => s.outer_rad,
            8 => s.inner_rad,
            9 => s.pendulum_rad,
            10 => s.spin_rate_rad_s,
            11 => v.deck_q[yaw],
            12 => v.deck_q[pitch],
            13 => v.deck_q[roll],
            14 => v.deck_qd[yaw],
            15 => v.deck_qd[pitch],
            16 => v.deck_qd[roll],
            17 => s.vehicle_position_m[0],
            18 => s.vehicle_position_m[1],
            19 => s.vehicle_position_m[2],
            20 => (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt(),
            21 => self.estimates.map_or(0.0, |e| e.0),
            22 => self.estimates.map_or(0.0, |e| e.1),
            _ => return self.input_or_parameter(vr),
        })
    }

    /// A motion input (when the scenario takes them) or a Real parameter at `vr`.
    fn input_or_parameter(&self, vr: c_uint) -> Option<f64> {
        if let Some(k) = fmi::motion_input(vr).filter(|_| self.takes_motion) {
            return Some(self.motion.lock().unwrap_or_else(|e| e.into_inner())[k]);
        }
        match self.parameter(vr).map(|i| self.values[i]) {
            Some(Value::Real(x)) => Some(x),
            _ => None,
        }
    }

    /// Whether reading `vr` needs the run set up (an output).
    fn is_output(&self, vr: c_uint) -> bool {
        match &self.vector {
            Some(v) => matches!(
                v.port(vr),
                Some(fmi_vector::Port::Observation(_) | fmi_vector::Port::Summary(_))
            ),
            None => (2..=22).contains(&vr),
        }
    }

    /// Simulated time now (s).
    fn t_s(&self) -> f64 {
        match &self.vector {
            Some(v) => v.steps() as f64 * self.timestep_s,
            None => self.view.t_s,
        }
    }

    /// Whether the run has reached its end.
    fn over(&self) -> bool {
        match &self.vector {
            Some(v) => v.complete(),
            None => self.view.over,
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
        let mut i = Box::new(Instance {
            rig: None,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            logger: f.and_then(|f| f.logger),
            env: f.map_or(std::ptr::null_mut(), |f| f.component_environment),
            logging_on: logging_on != 0,
            resources: PathBuf::new(),
            params: Vec::new(),
            values: Vec::new(),
            stop_time_s: None,
            inputs: Arc::new(Mutex::new(Torques::default())),
            motion: Arc::new(Mutex::new([0.0; N_INPUTS])),
            takes_motion: false,
            motion_at_start: [0.0; N_INPUTS],
            phase: Phase::Instantiated,
            view: View::default(),
            n_steps: 0,
            timestep_s: 0.0,
            estimates: None,
            history: Vec::new(),
            vector: None,
        });
        if fmu_type != 1 {
            i.error("this FMU is for co-simulation only (fmuType fmi2CoSimulation)");
            return std::ptr::null_mut();
        }
        let Some(dir) = path_of_uri(&location) else {
            i.error(&format!("fmuResourceLocation {location:?} is not a file:// URI"));
            return std::ptr::null_mut();
        };
        let packed = std::fs::read_to_string(dir.join("guid")).unwrap_or_default();
        if packed.trim() != guid {
            i.error(&format!(
                "GUID {guid:?} is not this FMU's ({:?}, in {})",
                packed.trim(),
                dir.display()
            ));
            return std::ptr::null_mut();
        }
        match Scenario::load(&dir.join("scenario.toml"), &[]) {
            Ok(s) => {
                i.takes_motion = s.motion.source == MotionSource::Inputs;
                match gyro_rig::instruments::of(&s).map(|it| (it, it.controller())) {
                    // An instrument of its own dialect: the directional gyro's FMU below (the
                    // only dialect this library speaks: its variables are the gyro's).
                    Ok((it, Ok(_))) if it.dialect().is_some() => {}
                    Ok((it, Ok(iface))) => {
                        let takes = fmi_vector::takes(&s);
                        i.vector = Some(vector::Vector::new(iface, it.part().fields, takes));
                    }
                    Ok((it, Err(why))) => {
                        i.error(&format!(
                            "the FMU's scenario: instrument = \"{}\" takes no law from outside: {why}",
                            it.part().name
                        ));
                        return std::ptr::null_mut();
                    }
                    Err(e) => {
                        i.error(&format!("the FMU's scenario: {e}"));
                        return std::ptr::null_mut();
                    }
                }
                i.params = fmi::parameters(&s);
                i.values = i.params.iter().map(|p| p.start).collect();
            }
            Err(e) => {
                i.error(&format!("the FMU's scenario: {e}"));
                return std::ptr::null_mut();
            }
        }
        i.resources = dir;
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
    i.logging_on = on != 0;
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
        i.stop();
        i.values = i.params.iter().map(|p| p.start).collect();
        i.stop_time_s = None;
        *i.inputs.lock().unwrap_or_else(|e| e.into_inner()) = Torques::default();
        if let Some(v) = i.vector.as_mut() {
            v.actuations.iter_mut().for_each(|a| *a = 0.0);
        }
        *i.motion.lock().unwrap_or_else(|e| e.into_inner()) = [0.0; N_INPUTS];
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
        if vr.iter().any(|&r| i.is_output(r))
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
                i.motion.lock().unwrap_or_else(|e| e.into_inner())[k] = v;
                continue;
            }
            if let Some(a) = i.vector.as_mut() {
                if let Some(fmi_vector::Port::Actuation(j)) = a.port(r) {
                    if v.is_finite() {
                        a.actuations[j] = v;
                        continue;
                    }
                    let name = a.iface.actuations[j].name;
                    return i.error(&format!("fmi2SetReal: {name} = {v} is not finite"));
                }
            } else if r == OUTER_TORQUE_VR || r == INNER_TORQUE_VR {
                if !v.is_finite() {
                    return i.error(&format!(
                        "fmi2SetReal: torque {v} N.m (value reference {r}) is not finite"
                    ));
                }
                let mut t = i.inputs.lock().unwrap_or_else(|e| e.into_inner());
                if r == OUTER_TORQUE_VR {
                    t.outer_n_m = v
                } else {
                    t.inner_n_m = v
                }
                continue;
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
    let run_complete = match i.vector {
        Some(_) => Some(fmi_vector::RUN_COMPLETE_VR),
        None => PORTS.iter().find(|p| p.boolean).map(|p| p.vr),
    };
    for (&r, v) in vr.iter().zip(value.iter_mut()) {
        *v = if Some(r) == run_complete {
            (i.estimates.is_some() || i.vector.as_ref().is_some_and(|v| v.complete())) as c_int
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
        unsafe { *value = i.t_s() };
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
        unsafe { *value = i.over() as c_int };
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
