//! The gyro-compass's free swing about its settle point (docs/gyrocompass.md#closed-forms):
//! the slow pair's solution from an offset of azimuth and tilt. Used by the settling time and
//! by the swing a manoeuvre leaves (`theory::ballistic`).

use std::f64::consts::PI;

/// A free damped swing of the azimuth about its settle point, x = α − α_s, from x(0) = x₀ and
/// the tilt's offset y₀ = θ(0) − θ_s, with the slow pair s = −σ ± i·ω_d of the quartic
/// (`Forms`): ẋ(0) = −k·y₀, k = P/H + ω_N, and
/// x = e^(−σt)·(x₀·cos ω_d t + b·sin ω_d t), b = (ẋ₀ + σ·x₀)/ω_d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSwing {
    pub decay_per_s: f64,
    pub freq_rad_s: f64,
    /// x₀ and b (rad).
    pub cos_rad: f64,
    pub sin_rad: f64,
}

impl FreeSwing {
    /// The swing with the slow pair (`decay_per_s` σ, `freq_rad_s` ω_d) and the tilt's
    /// coefficient k = P/H + ω_N in α̇ = −k·(θ − θ_s), from the offsets `(x0, y0)` (rad) of
    /// azimuth and tilt from the settle point.
    pub fn new(decay_per_s: f64, freq_rad_s: f64, k: f64, (x0, y0): (f64, f64)) -> Self {
        FreeSwing {
            decay_per_s,
            freq_rad_s,
            cos_rad: x0,
            sin_rad: (-k * y0 + decay_per_s * x0) / freq_rad_s,
        }
    }

    /// x at `t` after the start (rad).
    pub fn at(&self, t: f64) -> f64 {
        let (s, c) = (self.freq_rad_s * t).sin_cos();
        (-self.decay_per_s * t).exp() * (self.cos_rad * c + self.sin_rad * s)
    }

    /// The same swing seen from `dt` later (s): its x and b there.
    pub fn shifted(&self, dt: f64) -> FreeSwing {
        let (sigma, wd) = (self.decay_per_s, self.freq_rad_s);
        let x = self.at(dt);
        // ẋ = e^(−σt)·((ω_d·b − σ·x₀)·cos ω_d t − (ω_d·x₀ + σ·b)·sin ω_d t).
        let (s, c) = (wd * dt).sin_cos();
        let xd = (-sigma * dt).exp()
            * ((wd * self.sin_rad - sigma * self.cos_rad) * c
                - (wd * self.cos_rad + sigma * self.sin_rad) * s);
        FreeSwing { cos_rad: x, sin_rad: (xd + sigma * x) / wd, ..*self }
    }

    /// The envelope's amplitude at the start, √(x₀² + b²) (rad).
    pub fn amplitude_rad(&self) -> f64 {
        self.cos_rad.hypot(self.sin_rad)
    }

    /// The first extreme after the start: (time after the start (s), x there (rad)). ẋ = 0
    /// where tan ω_d t = (ω_d·b − σ·x₀)/(σ·b + ω_d·x₀): the first positive root.
    pub fn first_extreme(&self) -> (f64, f64) {
        let (sigma, wd) = (self.decay_per_s, self.freq_rad_s);
        let phase = (wd * self.sin_rad - sigma * self.cos_rad)
            .atan2(sigma * self.sin_rad + wd * self.cos_rad);
        let mut t = phase.rem_euclid(PI) / wd;
        if t <= 0.0 {
            t = PI / wd;
        }
        (t, self.at(t))
    }

    /// The largest |x| from the start on (rad, signed): the start or the first extreme (each
    /// later extreme is the one before times the swing ratio).
    pub fn largest_rad(&self) -> f64 {
        let (_, e) = self.first_extreme();
        if e.abs() > self.cos_rad.abs() { e } else { self.cos_rad }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first extreme is where a fine scan of x finds the first turn of its slope, and the
    /// shifted swing is the same curve: for swings released with and without a tilt offset,
    /// either sign of b. The scan's step (a 1e5th of the period) bounds the time to 1e-5 of a
    /// period; x there to its second order, far below 1e-9.
    #[test]
    fn first_extreme_and_shift_are_the_curves() {
        for (x0, y0) in [(0.1, 0.0), (0.1, 2e-3), (-0.05, -4e-3), (0.0, 1e-3)] {
            let s = FreeSwing::new(4e-4, 1.2e-3, 0.03, (x0, y0));
            let (t1, x1) = s.first_extreme();
            let step = 2.0 * PI / s.freq_rad_s / 1e5;
            let slope = |t: f64| s.at(t + step) - s.at(t);
            let turn =
                (1..200_000).map(|i| i as f64 * step).find(|&t| slope(t) * slope(0.0) <= 0.0);
            let turn = turn.expect("turns within two periods");
            assert!((turn - t1).abs() < 2.0 * step, "{x0} {y0}: {turn} vs {t1}");
            assert!((s.at(turn) - x1).abs() < 1e-9, "{x0} {y0}");
            let later = s.shifted(300.0);
            for t in [0.0, 100.0, 2000.0] {
                assert!((later.at(t) - s.at(t + 300.0)).abs() < 1e-12, "{x0} {y0} at {t}");
            }
            assert!(s.largest_rad().abs() >= x1.abs().max(x0.abs()) - 1e-15);
        }
    }
}
