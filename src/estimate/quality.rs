//! Quality flags: when an estimate of a run cannot be trusted, a warning that says why. They
//! go into the summary's `warnings` and under the tables (docs/cli.md#quality-flags).

/// What the flags look at, from the scenario and the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// The estimation window (s), `None` when the run gave no estimate.
    pub window_s: Option<(f64, f64)>,
    /// Period of the rolling (s), `None` on a still deck.
    pub rolling_period_s: Option<f64>,
    /// Schuler period (s) when the loop has an integrator (its free oscillation is the slowest
    /// motion of the loop), else `None`.
    pub schuler_period_s: Option<f64>,
    /// Observation rate (Hz).
    pub samples_per_s: f64,
    /// Largest deck angle amplitude, pitch or roll (rad).
    pub deck_amplitude_rad: f64,
    /// The vehicle accelerates or turns at some time (a profile with a non-zero segment).
    pub manoeuvre: bool,
    /// The vehicle turns, and whether its longest turn holds a whole steady turn to fit.
    pub turn: Option<bool>,
}

/// Fewest periods of the slowest motion a window must hold: with one, a fitted harmonic and
/// the trend are barely separable; two keep the leakage of a mis-set phase below the trend.
pub const MIN_PERIODS: f64 = 2.0;
/// Fewest samples per rolling period: the fit has the second harmonic 2σ, which needs more
/// than 4 (Nyquist); 10 keep its amplitude error small.
pub const MIN_SAMPLES_PER_PERIOD: f64 = 10.0;
/// Largest relative error of the small-angle linearisation the closed form may carry: the
/// first neglected term of sin a ≈ a is a²/6 of it (docs/physics.md#small-angle-validity).
pub const MAX_LINEARISATION_ERROR: f64 = 0.01;

/// The warnings for a run (empty when every estimate can be trusted).
pub fn warnings(q: &Inputs) -> Vec<String> {
    let mut out = Vec::new();
    let Some((t0, t1)) = q.window_s else {
        out.push("no estimate: the run ended before sim.settle_s (or the fit was singular); drift and amplitudes are null".into());
        return out;
    };
    let len = t1 - t0;
    let slowest = match (q.schuler_period_s, q.rolling_period_s) {
        (Some(s), _) => Some((s, "the Schuler oscillation")),
        (None, Some(r)) => Some((r, "the rolling")),
        (None, None) => None,
    };
    if let Some((p, what)) = slowest
        && len < MIN_PERIODS * p
    {
        out.push(format!(
            "estimation window {len:.1} s is shorter than two periods of {what} ({:.1} s): drift and amplitudes may still hold part of that oscillation",
            MIN_PERIODS * p
        ));
    }
    if let Some(p) = q.rolling_period_s {
        let n = q.samples_per_s * p;
        if n < MIN_SAMPLES_PER_PERIOD {
            out.push(format!(
                "{n:.1} samples per rolling period (sim.record_hz = {}) is below {MIN_SAMPLES_PER_PERIOD}: the fitted amplitudes and swing are unreliable",
                q.samples_per_s
            ));
        }
    }
    let lin = q.deck_amplitude_rad * q.deck_amplitude_rad / 6.0;
    if lin > MAX_LINEARISATION_ERROR {
        out.push(format!(
            "deck amplitude {:.1}° is beyond the closed form's small-angle validity (linearisation error ≈ a²/6 = {:.0}%): compare with the multibody numbers only",
            q.deck_amplitude_rad.to_degrees(),
            100.0 * lin
        ));
    }
    if q.rolling_period_s.is_none() && q.manoeuvre {
        out.push(
            "tilt amplitude and azimuth swing on a still deck with a manoeuvre are the half peak-to-peak and the peak-to-peak of the response to it, not of an oscillation"
                .into(),
        );
    }
    match q.turn {
        Some(true) => out.push(
            "the vehicle turns: drift and amplitudes of the whole window mix straight and turning legs; the turn's own are in `turn`".into(),
        ),
        Some(false) => out.push(
            "the longest turn holds less than one whole turn after its ramp and five loop time constants: no turn estimate (lengthen the turn or the run)".into(),
        ),
        None => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn good() -> Inputs {
        Inputs {
            window_s: Some((30.0, 300.0)),
            rolling_period_s: Some(std::f64::consts::TAU),
            schuler_period_s: None,
            samples_per_s: 50.0,
            deck_amplitude_rad: 0.05,
            manoeuvre: false,
            turn: None,
        }
    }

    /// The paper's positional case raises nothing; each condition raises its own warning.
    #[test]
    fn each_condition_raises_its_warning() {
        assert!(warnings(&good()).is_empty(), "{:?}", warnings(&good()));
        let short = Inputs { window_s: Some((30.0, 36.0)), ..good() };
        assert!(warnings(&short)[0].contains("shorter than two periods of the rolling"));
        let schuler = Inputs { schuler_period_s: Some(5067.0), ..good() };
        assert!(warnings(&schuler)[0].contains("Schuler"));
        let sparse = Inputs { samples_per_s: 1.0, ..good() };
        assert!(warnings(&sparse)[0].contains("samples per rolling period"));
        let big = Inputs { deck_amplitude_rad: 79f64.to_radians(), ..good() };
        assert!(warnings(&big)[0].contains("small-angle"));
        // 14° is the 1% bound: a²/6 = 0.0597/6 ≈ 0.995%.
        assert!(warnings(&Inputs { deck_amplitude_rad: 14f64.to_radians(), ..good() }).is_empty());
        let still = Inputs { rolling_period_s: None, manoeuvre: true, ..good() };
        assert!(warnings(&still)[0].contains("not of an oscillation"));
        assert!(warnings(&Inputs { window_s: None, ..good() })[0].starts_with("no estimate"));
        assert!(warnings(&Inputs { turn: Some(true), ..good() })[0].contains("turning legs"));
        assert!(warnings(&Inputs { turn: Some(false), ..good() })[0].contains("no turn estimate"));
    }
}
