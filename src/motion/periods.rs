//! The motion's frequencies as one component each, and the common period over which they all
//! repeat (the estimation window's unit).

/// Frequencies equal to 1e-9 relative: one component of the motion.
pub fn same_frequency(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Largest multiple of the slowest period searched for a common period.
pub const MAX_PERIOD_MULTIPLE: u32 = 1024;

/// The shortest T = m·2π/ω_min (m ≤ [`MAX_PERIOD_MULTIPLE`]) over which every frequency
/// completes a whole number of cycles (to 1e-6 of a cycle), so that every product of two
/// components (at ω_i ± ω_j) also averages out over T. Frequencies without such a common
/// period (incommensurate, or a ratio with a denominator above the bound) give the slowest
/// period 2π/ω_min: the drift fit then relies on the fitted harmonics to keep the others
/// from leaking into the slope (see `drift::fit_frequencies`). `None` when empty.
pub fn common_period_s(freqs_rad_s: &[f64]) -> Option<f64> {
    let w_min = freqs_rad_s.iter().copied().fold(f64::INFINITY, f64::min);
    if !(w_min.is_finite() && w_min > 0.0) {
        return None;
    }
    let base = 2.0 * std::f64::consts::PI / w_min;
    for m in 1..=MAX_PERIOD_MULTIPLE {
        let t = base * m as f64;
        let whole = freqs_rad_s.iter().all(|&w| {
            let cycles = w * t / (2.0 * std::f64::consts::PI);
            (cycles - cycles.round()).abs() < 1e-6
        });
        if whole {
            return Some(t);
        }
    }
    Some(base)
}
