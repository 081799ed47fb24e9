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
use crate::config::scenario::Scenario;
use crate::motion::DeckState;
use crate::physics::correction::{CorrectionLaw, LawInput, Torques};

/// The sensor's imperfections, in radians.
#[derive(Debug, Clone)]
pub struct SensorErrors {
    pub bias_rad: f64,
    pub noise_rms_rad: f64,
    pub resolution_rad: f64,
    rng: SplitMix64,
}

impl SensorErrors {
    pub fn from_scenario(s: &Scenario) -> Option<SensorErrors> {
        let c = &s.sensor;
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
}

impl DigitalController {
    pub fn new(law: Box<dyn CorrectionLaw>, s: &Scenario, h_n_m_s: f64) -> DigitalController {
        DigitalController {
            law,
            errors: SensorErrors::from_scenario(s),
            period_s: s.correction.sample_hz.map(|hz| 1.0 / hz),
            next_sample_s: 0.0,
            last_sample_s: None,
            max_torque_n_m: s.correction.max_torque_n_m,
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

    /// The torques to apply over the step [t, t + dt] from the raw reading `raw_rad` of the
    /// configured sensor: a new sample when one is due, else the held torques.
    #[inline]
    pub fn update(&mut self, t_s: f64, dt_s: f64, raw_rad: f64, deck: &DeckState) -> Torques {
        let law_dt = match self.period_s {
            None => dt_s,
            Some(period) => {
                // Due when the step starts at or after the sample time (half a step of slack
                // for the rounding of t = i·dt).
                if t_s + 0.5 * dt_s < self.next_sample_s {
                    return self.held;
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
        let input = LawInput {
            t_s,
            dt_s: law_dt,
            reading_rad: reading,
            raw_rad,
            deck,
            h_n_m_s: self.h_n_m_s,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::{Correction, Mode};
    use crate::physics::correction::LinearLaw;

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
        assert!(SensorErrors::from_scenario(&scenario(&[])).is_none());
        let mut e = SensorErrors::from_scenario(&scenario(&[
            "sensor.bias_deg=0.1",
            "sensor.resolution_deg=0.01",
        ]))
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
        let mut d = DigitalController::new(Box::new(law), &s, 0.05);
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
        let mut d =
            DigitalController::new(Box::new(LinearLaw::new(&s2.correction, 0.05)), &s2, 0.05);
        assert_eq!(d.update(0.0, dt, 1e-3, &deck).outer_n_m, -4e-6);
    }
}
