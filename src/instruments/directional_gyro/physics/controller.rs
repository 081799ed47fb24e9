//! The digital controller: the layer between the raw sensor reading and the correction law.
//!
//! Per control instant: the raw reading s → the sensor's imperfections (`sensor.bias_deg`:
//! reading s − b; `sensor.noise_deg_rms`: plus Gaussian noise, a fresh draw per sample, from a
//! seeded generator; `sensor.resolution_deg`: rounded to a multiple of the resolution) → the law
//! → the torque limit (`correction.max_torque_n_m`, on each axis) → held on the motors until the
//! next sample (`correction.sample_hz`, zero-order hold; absent: every step). With none of these
//! keys set the layer passes the reading and the torques through untouched (the built-in laws
//! give bit-identical results).
//!
//! The hold delays the torque by T/2 on average, the phase lag e^{−pT/2} of
//! docs/physics.md#the-digital-controller.

pub use crate::base::rng::SplitMix64;
use crate::base::units::rad;
use crate::config::resolve::{Correction, Sensor};
use crate::instruments::directional_gyro::physics::correction::{
    CorrectionLaw, LawInput, LawState, Torques,
};
use crate::motion::DeckState;

/// The sensor's imperfections, in radians.
#[derive(Debug, Clone)]
pub struct SensorErrors {
    pub bias_rad: f64,
    pub noise_rms_rad: f64,
    pub resolution_rad: f64,
    rng: SplitMix64,
}

impl SensorErrors {
    /// The imperfections of `[sensor]`; `None` when it has none.
    pub fn new(c: &Sensor) -> Option<SensorErrors> {
        let e = SensorErrors {
            bias_rad: rad(c.bias_deg),
            noise_rms_rad: rad(c.noise_deg_rms),
            resolution_rad: rad(c.resolution_deg),
            rng: SplitMix64::new(c.seed),
        };
        (e.bias_rad != 0.0 || e.noise_rms_rad != 0.0 || e.resolution_rad != 0.0).then_some(e)
    }

    /// The reading the law sees: (s − b + n), rounded to the resolution.
    pub fn apply(&mut self, s_rad: f64) -> f64 {
        let mut r = s_rad - self.bias_rad;
        if self.noise_rms_rad > 0.0 {
            r += self.noise_rms_rad * self.rng.normal();
        }
        if self.resolution_rad > 0.0 {
            r = self.resolution_rad * (r / self.resolution_rad).round();
        }
        r
    }
}

/// The law with its digital layer: sampling, hold, sensor errors and torque limit.
pub struct DigitalController {
    law: Box<dyn CorrectionLaw>,
    errors: Option<SensorErrors>,
    /// Sample period (s), `None`: every step.
    period_s: Option<f64>,
    next_sample_s: f64,
    last_sample_s: Option<f64>,
    max_torque_n_m: Option<f64>,
    h_n_m_s: f64,
    /// The torques held on the motors (N·m).
    pub held: Torques,
    /// The reading the law last saw (rad).
    pub last_reading_rad: f64,
    /// Whether the law asked for the instrument's state ([`CorrectionLaw::wants_state`]), and
    /// that state for the coming sample ([`DigitalController::set_state`]).
    wants_state: bool,
    state: Option<LawState>,
    /// The sample taken for the law and not yet decided on.
    pending: Option<Sample>,
}

impl DigitalController {
    /// The law `law` behind `[correction]`'s digital layer (sample rate, torque limit) and
    /// `[sensor]`'s imperfections, on an instrument of angular momentum `h_n_m_s`.
    pub fn new(
        law: Box<dyn CorrectionLaw>,
        correction: &Correction,
        sensor: &Sensor,
        h_n_m_s: f64,
    ) -> DigitalController {
        DigitalController {
            wants_state: law.wants_state(),
            state: None,
            pending: None,
            law,
            errors: SensorErrors::new(sensor),
            period_s: correction.sample_hz.map(|hz| 1.0 / hz),
            next_sample_s: 0.0,
            last_sample_s: None,
            max_torque_n_m: correction.max_torque_n_m,
            h_n_m_s,
            held: Torques::default(),
            last_reading_rad: 0.0,
        }
    }

    pub fn law(&self) -> &dyn CorrectionLaw {
        self.law.as_ref()
    }

    pub fn align_velocity(&mut self, north_speed_m_s: f64) {
        self.law.align_velocity(north_speed_m_s);
    }

    /// Whether the sensor layer changes the reading (then the recording shows the law's input).
    pub fn alters_reading(&self) -> bool {
        self.errors.is_some()
    }

    /// Whether the law wants the instrument's state with its input.
    pub fn wants_state(&self) -> bool {
        self.wants_state
    }

    /// Whether [`DigitalController::update`] at `t_s` takes a new sample (else it holds).
    #[inline]
    pub fn due(&self, t_s: f64, dt_s: f64) -> bool {
        self.period_s.is_none() || t_s + 0.5 * dt_s >= self.next_sample_s
    }

    /// The time the next sample is due (s) with a sample rate (`correction.sample_hz`); the
    /// time of the last one taken plus the period once it is taken.
    pub fn next_sample_s(&self) -> f64 {
        self.next_sample_s
    }

    /// The instrument's state for the next sample's [`LawInput::state`].
    pub fn set_state(&mut self, state: LawState) {
        self.state = Some(state);
    }

    /// Why the law asks the run to stop, if it does ([`CorrectionLaw::stop_request`]).
    #[inline]
    pub fn stop_request(&self) -> Option<String> {
        self.law.stop_request()
    }

    /// The torques to apply over the step [t, t + dt] from the raw reading `raw_rad` of the
    /// configured sensor: a new sample when one is due, else the held torques.
    /// ([`DigitalController::sample`] then [`DigitalController::decide`].)
    #[inline]
    pub fn update(&mut self, t_s: f64, dt_s: f64, raw_rad: f64, deck: &DeckState) -> Torques {
        self.sample(t_s, dt_s, raw_rad, deck);
        self.decide()
    }

    /// First half of [`DigitalController::update`]: when a sample is due at `t_s`, takes it
    /// (the sensor's imperfections applied) and keeps it for [`DigitalController::decide`].
    /// Does nothing when a sample for `t_s` is already kept (a caller that looked ahead).
    #[inline]
    pub fn sample(&mut self, t_s: f64, dt_s: f64, raw_rad: f64, deck: &DeckState) {
        if self.pending.as_ref().is_some_and(|p| p.t_s == t_s) {
            return;
        }
        let law_dt = match self.period_s {
            None => dt_s,
            Some(period) => {
                // Due when the step starts at or after the sample time (half a step of slack
                // for the rounding of t = i·dt).
                if !self.due(t_s, dt_s) {
                    return;
                }
                self.next_sample_s += period;
                let elapsed = self.last_sample_s.map_or(period, |last| t_s - last);
                self.last_sample_s = Some(t_s);
                elapsed
            }
        };
        let reading = match self.errors.as_mut() {
            Some(e) => e.apply(raw_rad),
            None => raw_rad,
        };
        self.last_reading_rad = reading;
        let state = if self.wants_state { self.state.take() } else { None };
        self.pending =
            Some(Sample { t_s, dt_s: law_dt, reading_rad: reading, raw_rad, deck: *deck, state });
    }

    /// The sample taken and not yet decided on, if any: its time, reading (rad) and state.
    pub fn pending(&self) -> Option<(f64, f64, Option<&LawState>)> {
        self.pending.as_ref().map(|p| (p.t_s, p.reading_rad, p.state.as_ref()))
    }

    /// Second half of [`DigitalController::update`]: the law on the kept sample, the torque
    /// limit, and the result held; without a kept sample, the held torques.
    #[inline]
    pub fn decide(&mut self) -> Torques {
        let Some(p) = self.pending.take() else { return self.held };
        let input = LawInput {
            t_s: p.t_s,
            dt_s: p.dt_s,
            reading_rad: p.reading_rad,
            raw_rad: p.raw_rad,
            deck: &p.deck,
            h_n_m_s: self.h_n_m_s,
            state: p.state.as_ref(),
        };
        let mut t = self.law.torques(&input);
        if let Some(max) = self.max_torque_n_m {
            t.outer_n_m = t.outer_n_m.clamp(-max, max);
            t.inner_n_m = t.inner_n_m.clamp(-max, max);
        }
        self.held = t;
        t
    }
}

/// A sample taken by [`DigitalController::sample`], waiting for the law.
#[derive(Debug, Clone)]
struct Sample {
    t_s: f64,
    dt_s: f64,
    reading_rad: f64,
    raw_rad: f64,
    deck: DeckState,
    state: Option<LawState>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::{Mode, Scenario};
    use crate::instruments::directional_gyro::physics::correction::LinearLaw;

    fn scenario(sets: &[&str]) -> Scenario {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_toml("", "test", &sets).unwrap()
    }

    /// The generator's normals have mean 0 and variance 1 (100 000 draws: the standard error
    /// of the mean is 0.0032 and of the variance 0.0045; bounds at about 3×), and a seed
    /// reproduces its sequence.
    #[test]
    fn normal_draws_are_standard_and_reproducible() {
        let mut g = SplitMix64::new(7);
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|_| g.normal()).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.015, "variance {var}");
        let mut h = SplitMix64::new(7);
        assert_eq!(x[..5], (0..5).map(|_| h.normal()).collect::<Vec<_>>()[..]);
        assert_ne!(SplitMix64::new(8).next_u64(), SplitMix64::new(7).next_u64());
    }

    /// Bias shifts the null, resolution rounds to its grid; without either the reading passes
    /// through bit for bit.
    #[test]
    fn sensor_errors() {
        assert!(SensorErrors::new(&scenario(&[]).sensor).is_none());
        let mut e = SensorErrors::new(
            &scenario(&["sensor.bias_deg=0.1", "sensor.resolution_deg=0.01"]).sensor,
        )
        .unwrap();
        let r = e.apply(rad(0.1234));
        assert!((r - rad(0.02)).abs() < 1e-15, "{r}");
    }

    /// Zero-order hold at 10 Hz on a 2-ms step: a sample every 50 steps, the law sees dt = 0.1 s,
    /// the torque is held in between, and the limit clamps it.
    #[test]
    fn hold_and_limit() {
        let s = scenario(&["correction.sample_hz=10", "correction.max_torque_n_m=4e-6"]);
        let c = Correction { mode: Mode::Integral, ..s.correction.clone() };
        let law = LinearLaw::new(&c, 0.05);
        let mut d = DigitalController::new(Box::new(law), &s.correction, &s.sensor, 0.05);
        let deck = DeckState::default();
        let dt = 0.002;
        let mut samples = 0;
        let mut last_integral = 0.0;
        for i in 0..500 {
            let t = d.update(i as f64 * dt, dt, 1e-3, &deck);
            let integral = d.law().integral_rad_s().unwrap();
            if integral != last_integral {
                samples += 1;
                assert_eq!(i % 50, 0, "sample at step {i}");
            }
            last_integral = integral;
            assert!(t.outer_n_m.abs() <= 4e-6);
        }
        assert_eq!(samples, 10, "one sample per 0.1 s over 1 s");
        // 10 samples of s·T = 1e-3·0.1 each.
        assert!((last_integral - 1e-3).abs() < 1e-15, "{last_integral}");
        // Positional part alone: −ε·H·s = −5e-6 N·m, clamped to the 4e-6 limit.
        let s2 = scenario(&["correction.max_torque_n_m=4e-6"]);
        let law = LinearLaw::new(&s2.correction, 0.05);
        let mut d = DigitalController::new(Box::new(law), &s2.correction, &s2.sensor, 0.05);
        assert_eq!(d.update(0.0, dt, 1e-3, &deck).outer_n_m, -4e-6);
    }
}
