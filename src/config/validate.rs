//! The scenario's checks: every value against its allowed range, the motion's form, the
//! timestep against the loop's fastest mode. Each message names the key, the value and the
//! allowed range.

use crate::config::limits::{MAX_HARMONICS, MAX_SAMPLES};
use crate::config::messages::num;
use crate::config::scenario::{
    BankMode, Correction, Gyro, MAX_BANK_DEG, Motion, Scenario, Sensor, Sim, SpinMotorKind, Vehicle,
};

impl Scenario {
    /// Checks values against their allowed ranges; the message names key, value and range.
    pub fn validate(&self) -> Result<(), String> {
        check_name(&self.name)?;
        self.sim.validate()?;
        self.correction.validate(self.sim.timestep_s)?;
        self.sensor.validate()?;
        self.motion.validate()?;
        self.vehicle.validate(self.sim.duration_s)?;
        self.gyro.validate()?;
        self.check_motion_source()?;
        // The physical limits of what the rig models (crate::config::ranges).
        crate::config::ranges::check(self)
    }

    /// With the deck's motion from outside (`motion.source = "inputs"`): the vehicle's track
    /// comes from the inputs too, so no `[vehicle]` speed, profile or turn keys. Whether the
    /// scenario's instrument takes a motion from outside is its own to say
    /// (`Instrument::motion_inputs`, checked by `crate::instruments::checked`).
    fn check_motion_source(&self) -> Result<(), String> {
        use crate::config::scenario::MotionSource;
        if self.motion.source != MotionSource::Inputs {
            return Ok(());
        }
        let v = &self.vehicle;
        let defaults = crate::config::scenario::Vehicle::default();
        let mut set = Vec::new();
        if v.speed_m_s != 0.0 {
            set.push(format!("vehicle.speed_m_s = {}", num(v.speed_m_s)));
        }
        if !v.profile.is_empty() {
            set.push("vehicle.profile".to_string());
        }
        if v.turn_ramp_s != defaults.turn_ramp_s {
            set.push("vehicle.turn_ramp_s".to_string());
        }
        if v.bank != defaults.bank {
            set.push("vehicle.bank".to_string());
        }
        if set.is_empty() {
            return Ok(());
        }
        Err(format!(
            "motion.source = \"inputs\" takes the vehicle's track over the Earth from the inputs \
             too (its North and East position and velocity): {} cannot be given with it \
             (vehicle.latitude_deg and vehicle.earth_rotation can: the start latitude and the \
             Earth's rotation)",
            set.join(", ")
        ))
    }

    /// Checks that the timestep resolves the fastest mode of the loop: `ω·dt ≤ MAX_OMEGA_DT`
    /// for every `(name, ω in rad/s)` in `model_modes` (from the loaded model: nutation,
    /// pendulum, servos) and for the scenario's own rates (rolling σ, correction ε, √(k_i/H)).
    /// The message names the key, its value, the bound and the largest safe timestep.
    pub fn check_timestep(&self, model_modes: &[(&str, f64)]) -> Result<(), String> {
        self.resolve().plant.timestep_bound.check(model_modes)
    }
}

/// `v` itself when finite, else a message naming the key.
fn finite(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() { Ok(v) } else { Err(format!("{key} = {} is not a finite number", num(v))) }
}

fn positive(key: &str, v: f64) -> Result<(), String> {
    if finite(key, v)? > 0.0 { Ok(()) } else { Err(format!("{key} = {} must be > 0", num(v))) }
}

fn non_negative(key: &str, v: f64) -> Result<(), String> {
    if finite(key, v)? >= 0.0 { Ok(()) } else { Err(format!("{key} = {} must be ≥ 0", num(v))) }
}

impl Sim {
    fn validate(&self) -> Result<(), String> {
        let s = self;
        positive("sim.duration_s", s.duration_s)?;
        positive("sim.timestep_s", s.timestep_s)?;
        if s.timestep_s > s.duration_s {
            return Err(format!(
                "sim.timestep_s = {} exceeds sim.duration_s = {}",
                num(s.timestep_s),
                num(s.duration_s)
            ));
        }
        positive("sim.record_hz", s.record_hz)?;
        if 1.0 / s.record_hz < s.timestep_s {
            return Err(format!(
                "sim.record_hz = {} is faster than the timestep allows (at most {} Hz for sim.timestep_s = {})",
                num(s.record_hz),
                num(1.0 / s.timestep_s),
                num(s.timestep_s)
            ));
        }
        positive("sim.transform_hz", s.transform_hz)?;
        non_negative("sim.settle_s", s.settle_s)?;
        if s.settle_s >= s.duration_s {
            return Err(format!(
                "sim.settle_s = {} must be < sim.duration_s = {} (nothing would be left to estimate)",
                num(s.settle_s),
                num(s.duration_s)
            ));
        }
        let samples = s.duration_s * s.record_hz;
        if samples > MAX_SAMPLES {
            return Err(format!(
                "sim.duration_s × sim.record_hz = {} × {} = {samples:.3e} observation samples exceeds {MAX_SAMPLES:e} \
                 (each sample is kept in memory, ≈ 200 bytes): shorten the run or lower sim.record_hz",
                num(s.duration_s),
                num(s.record_hz)
            ));
        }
        positive("sim.max_tilt_deg", s.max_tilt_deg)?;
        if let Some(p) = &s.model_path
            && (p.is_empty() || p.contains('\0'))
        {
            return Err(format!(
                "sim.model_path = {p:?} must be a non-empty file path without NUL characters"
            ));
        }
        Ok(())
    }
}

impl Correction {
    fn validate(&self, timestep_s: f64) -> Result<(), String> {
        non_negative("correction.epsilon_per_s", self.epsilon_per_s)?;
        non_negative("correction.integral_gain", self.integral_gain.per_s2())?;
        if let Some(hz) = self.sample_hz {
            positive("correction.sample_hz", hz)?;
            if hz * timestep_s > 1.0 + 1e-9 {
                return Err(format!(
                    "correction.sample_hz = {hz} must be within (0, {}] (at most one sample per step of sim.timestep_s = {timestep_s})",
                    1.0 / timestep_s
                ));
            }
        }
        if let Some(m) = self.max_torque_n_m {
            positive("correction.max_torque_n_m", m)?;
        }
        Ok(())
    }
}

impl Sensor {
    fn validate(&self) -> Result<(), String> {
        if !(finite("sensor.bias_deg", self.bias_deg)?.abs() < 10.0) {
            return Err(format!("sensor.bias_deg = {} must be within (-10, 10)", self.bias_deg));
        }
        non_negative("sensor.noise_deg_rms", self.noise_deg_rms)?;
        non_negative("sensor.resolution_deg", self.resolution_deg)?;
        for (key, v) in [
            ("sensor.noise_deg_rms", self.noise_deg_rms),
            ("sensor.resolution_deg", self.resolution_deg),
        ] {
            if v >= 10.0 {
                return Err(format!("{key} = {v} must be within [0, 10)"));
            }
        }
        Ok(())
    }
}

impl Motion {
    fn validate(&self) -> Result<(), String> {
        let m = self;
        non_negative("motion.pitch_amplitude_deg", m.pitch_amplitude_deg)?;
        non_negative("motion.roll_amplitude_deg", m.roll_amplitude_deg)?;
        for (key, v) in [
            ("motion.pitch_amplitude_deg", m.pitch_amplitude_deg),
            ("motion.roll_amplitude_deg", m.roll_amplitude_deg),
        ] {
            if v >= 80.0 {
                return Err(format!(
                    "{key} = {} must be within [0, 80) (the deck angles' gimbal-lock margin)",
                    num(v)
                ));
            }
        }
        non_negative("motion.frequency_rad_s", m.frequency_rad_s)?;
        finite("motion.roll_phase_deg", m.roll_phase_deg)?;
        if let Some(sp) = &m.spectrum {
            sp.validate()?;
            let parts = sp.realise(m.seed);
            for (key, v) in [
                ("pitch", parts.iter().map(|h| h.pitch_amplitude_deg).sum::<f64>()),
                ("roll", parts.iter().map(|h| h.roll_amplitude_deg).sum::<f64>()),
            ] {
                if v >= 80.0 {
                    return Err(format!(
                        "motion.spectrum: the realised {key} amplitudes sum to {v:.1}°, which must be below 80 (the deck angles' \
                         gimbal-lock margin): lower significant_height_m or the significant amplitudes"
                    ));
                }
            }
        }
        if m.harmonics.len() > MAX_HARMONICS {
            return Err(format!(
                "motion.harmonics has {} entries, more than {MAX_HARMONICS}",
                m.harmonics.len()
            ));
        }
        let (mut pitch_sum, mut roll_sum) = (0.0, 0.0);
        for (i, h) in m.harmonics.iter().enumerate() {
            let key = |k: &str| format!("motion.harmonics[{i}].{k}");
            positive(&key("frequency_rad_s"), h.frequency_rad_s)?;
            non_negative(&key("pitch_amplitude_deg"), h.pitch_amplitude_deg)?;
            non_negative(&key("roll_amplitude_deg"), h.roll_amplitude_deg)?;
            non_negative(&key("heave_amplitude_m"), h.heave_amplitude_m)?;
            finite(&key("pitch_phase_deg"), h.pitch_phase_deg)?;
            finite(&key("roll_phase_deg"), h.roll_phase_deg)?;
            finite(&key("heave_phase_deg"), h.heave_phase_deg)?;
            pitch_sum += h.pitch_amplitude_deg;
            roll_sum += h.roll_amplitude_deg;
        }
        for (key, v) in [("pitch_amplitude_deg", pitch_sum), ("roll_amplitude_deg", roll_sum)] {
            if v >= 80.0 {
                return Err(format!(
                    "motion.harmonics: the {key} values sum to {v}, which must be below 80 (the deck angles' gimbal-lock margin)"
                ));
            }
        }
        finite("motion.offset_m", m.offset_m)?;
        finite("motion.heading_deg", m.heading_deg)?;
        non_negative("motion.heave_amplitude_m", m.heave_amplitude_m)?;
        finite("motion.heave_phase_deg", m.heave_phase_deg)?;
        Ok(())
    }
}

impl Vehicle {
    fn validate(&self, duration_s: f64) -> Result<(), String> {
        finite("vehicle.speed_m_s", self.speed_m_s)?;
        let lat = finite("vehicle.latitude_deg", self.latitude_deg)?;
        if !(-90.0..=90.0).contains(&lat) {
            return Err(format!("vehicle.latitude_deg = {} must be within [-90, 90]", num(lat)));
        }
        positive("vehicle.turn_ramp_s", self.turn_ramp_s)?;
        let mut last_t = f64::NEG_INFINITY;
        let mut last_rate = 0.0;
        for (i, seg) in self.profile.iter().enumerate() {
            let t = finite(&format!("vehicle.profile[{i}].t_s"), seg.t_s)?;
            finite(&format!("vehicle.profile[{i}].accel_m_s2"), seg.accel_m_s2)?;
            finite(&format!("vehicle.profile[{i}].turn_rate_deg_s"), seg.turn_rate_deg_s)?;
            if t < 0.0 || t <= last_t {
                return Err(format!(
                    "vehicle.profile[{i}].t_s = {} must be ≥ 0 and later than the previous segment's",
                    num(t)
                ));
            }
            if i > 0
                && self.profile[i - 1].turn_rate_deg_s != last_rate
                && t < last_t + self.turn_ramp_s
            {
                return Err(format!(
                    "vehicle.profile[{i}].t_s = {} starts before the turn-rate change of vehicle.profile[{}] (t_s = {}) has \
                     ramped over vehicle.turn_ramp_s = {} s: start it at t_s ≥ {} or shorten the ramp",
                    num(t),
                    i - 1,
                    num(last_t),
                    num(self.turn_ramp_s),
                    num(last_t + self.turn_ramp_s)
                ));
            }
            if i > 0 {
                last_rate = self.profile[i - 1].turn_rate_deg_s;
            }
            last_t = t;
        }
        if self.turns() && self.bank == BankMode::Coordinated {
            self.check_bank(duration_s)?;
        }
        Ok(())
    }

    /// The coordinated bank stays within ±[`MAX_BANK_DEG`]: |V·ψ̇| is checked at 64 points of
    /// every piece between the profile's breakpoints (V is linear and ψ̇ monotone on a piece).
    fn check_bank(&self, duration_s: f64) -> Result<(), String> {
        let (speed, turn) = (self.speed_profile(), self.turn_profile());
        let mut cuts = turn.breakpoints();
        cuts.push(0.0);
        cuts.push(duration_s);
        cuts.retain(|&t| (0.0..=duration_s).contains(&t));
        cuts.sort_by(f64::total_cmp);
        for w in cuts.windows(2) {
            for j in 0..=64 {
                let t = w[0] + (w[1] - w[0]) * j as f64 / 64.0;
                let (_, v, a) = speed.eval(t);
                let bank = crate::base::units::deg(
                    crate::base::profile::coordinated_bank(v, a, &turn.eval(t)).0,
                );
                if bank.abs() > MAX_BANK_DEG {
                    let k = self.profile.iter().rposition(|g| g.t_s <= t).unwrap_or(0);
                    return Err(format!(
                        "vehicle.profile[{k}].turn_rate_deg_s = {} at {} m/s (t = {} s) needs a coordinated bank of {:.1}°, \
                         beyond ±{MAX_BANK_DEG}°: turn slower, fly slower, or set vehicle.bank = \"none\"",
                        num(self.profile[k].turn_rate_deg_s),
                        num(v),
                        num(t),
                        bank
                    ));
                }
            }
        }
        Ok(())
    }
}

impl Gyro {
    fn validate(&self) -> Result<(), String> {
        let g = self;
        if let Some(x) = g.rotor_speed_rad_s {
            positive("gyro.rotor_speed_rad_s", x)?;
        }
        if let Some(x) = g.outer_damping_n_m_s_rad {
            non_negative("gyro.outer_damping_n_m_s_rad", x)?;
        }
        if let Some(x) = g.inner_damping_n_m_s_rad {
            non_negative("gyro.inner_damping_n_m_s_rad", x)?;
        }
        if let Some(x) = g.pendulum_length_m {
            positive("gyro.pendulum_length_m", x)?;
        }
        if let Some(x) = g.pendulum_damping_ratio {
            non_negative("gyro.pendulum_damping_ratio", x)?;
        }
        finite("gyro.nutation_kick_rad_s", g.nutation_kick_rad_s)?;
        if !(finite("gyro.initial_tilt_deg", g.initial_tilt_deg)?.abs() < 45.0) {
            return Err(format!(
                "gyro.initial_tilt_deg = {} must be within (-45, 45)",
                num(g.initial_tilt_deg)
            ));
        }
        for (key, v) in [
            ("gyro.rotor_offset_along_spin_m", g.rotor_offset_along_spin_m),
            ("gyro.housing_offset_along_normal_m", g.housing_offset_along_normal_m),
        ] {
            if !(finite(key, v)?.abs() <= 0.01) {
                return Err(format!(
                    "{key} = {v} must be within [-0.01, 0.01] (a small unbalance of a body a few cm across)"
                ));
            }
        }
        non_negative("gyro.outer_friction_n_m", g.outer_friction_n_m)?;
        non_negative("gyro.inner_friction_n_m", g.inner_friction_n_m)?;
        if let Some(kv) = g.spin_servo_kv_n_m_s_rad {
            positive("gyro.spin_servo_kv_n_m_s_rad", kv)?;
            if g.spin_motor == SpinMotorKind::Induction {
                return Err(format!(
                    "gyro.spin_servo_kv_n_m_s_rad = {kv} is for the servo; with gyro.spin_motor = \"induction\" the stiffness is 2·T_k/(s_k·Ω) from gyro.spin_motor_breakdown_torque_n_m and gyro.spin_motor_breakdown_slip"
                ));
            }
        }
        positive("gyro.spin_motor_breakdown_torque_n_m", g.spin_motor_breakdown_torque_n_m)?;
        let sk = g.spin_motor_breakdown_slip;
        if !(finite("gyro.spin_motor_breakdown_slip", sk)? > 0.0 && sk <= 1.0) {
            return Err(format!("gyro.spin_motor_breakdown_slip = {sk} must be within (0, 1]"));
        }
        Ok(())
    }
}

/// Upper bound on ω·dt for the fastest mode of the loop (nutation by default).
///
/// The scenario name is the output file stem: one path component of safe characters.
pub(crate) fn check_name(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "name = {name:?} must be 1–100 characters of A–Z, a–z, 0–9, '_', '-', '.', not starting with '.' \
             (it names the output files)"
        ))
    }
}
