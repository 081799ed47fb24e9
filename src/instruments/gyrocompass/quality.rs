//! The gyro-compass's quality flags: when its estimates cannot be trusted, a warning that says
//! why, in the summary's `warnings` and under the run's table (docs/gyrocompass.md#quality-flags).
//!
//! The heading error and the settle tilt are means over the estimation window [sim.settle_s,
//! end]; they are the settle point's only when the swing from the release has died out by the
//! window's start, or the window holds whole periods of what is left of it.

/// What the flags look at, from the scenario, the run and its closed forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// The estimation window (s): its first and last samples; `None` when the run gave none.
    pub window_s: Option<[f64; 2]>,
    /// The damped swing's period (s), closed form (`analytic.period_s`).
    pub period_s: f64,
    /// When the swing from the release comes within the settling band for good (s): the
    /// closed form's (`analytic.settling_time_s`; `None` where it has none).
    pub settling_time_s: Option<f64>,
    /// The settling band (deg), `settle_within_deg`.
    pub within_deg: f64,
    /// The swing's decay rate σ (1/s), closed form: ζ·ω_d/√(1 − ζ²) from `analytic.period_s`
    /// and `analytic.damping_ratio`.
    pub decay_per_s: f64,
    /// The vehicle accelerates or turns at some time (a profile with a non-zero segment).
    pub manoeuvre: bool,
}

/// The warnings for a compass run (empty when its estimates can be trusted).
pub fn warnings(q: &Inputs) -> Vec<String> {
    let Some([t0, t1]) = q.window_s else {
        return vec![
            "no estimate: the run ended before sim.settle_s; the heading error and the settle tilt are null"
                .into(),
        ];
    };
    if q.manoeuvre {
        // The window's means then hold the response to the manoeuvre, not a settle point.
        return vec![
            "the vehicle manoeuvres: the heading error and the settle tilt over the window hold the response to it; the manoeuvre's own fields are in `manoeuvre`"
                .into(),
        ];
    }
    let mut out = Vec::new();
    if let Some(settled_s) = q.settling_time_s
        && settled_s > t0
    {
        out.push(format!(
            "the compass is still swinging at the window's start ({t0:.0} s): it comes within {}° of its settle point only at {settled_s:.0} s (closed form); lengthen sim.settle_s",
            q.within_deg
        ));
    }
    // What is left of the swing at the window's start: its envelope is the band at the
    // settling time and decays at σ. Below a tenth of the band, a mean over part of a period
    // is off by less than that.
    let left_deg = q.settling_time_s.map(|ts| q.within_deg * (-q.decay_per_s * (t0 - ts)).exp());
    if t1 - t0 < q.period_s
        && let Some(left_deg) = left_deg
        && left_deg > 0.1 * q.within_deg
    {
        out.push(format!(
            "estimation window {:.0} s is shorter than one period of the compass's swing ({:.0} s), which still swings by about {left_deg:.2}° at its start: the heading error and the settle tilt are means over part of a swing",
            t1 - t0,
            q.period_s
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in settle-45N run's inputs: settled at 4043 s, window [10800, 16200] s against
    /// a period of 5362 s.
    fn settled() -> Inputs {
        Inputs {
            window_s: Some([10800.0, 16200.0]),
            period_s: 5362.0,
            settling_time_s: Some(4043.0),
            within_deg: 1.0,
            decay_per_s: 4.1e-4,
            manoeuvre: false,
        }
    }

    /// The settled run raises nothing; each condition raises its own warning, and a
    /// manoeuvre replaces the swing's.
    #[test]
    fn each_condition_raises_its_warning() {
        assert!(warnings(&settled()).is_empty());
        let short = warnings(&Inputs { window_s: Some([600.0, 1200.0]), ..settled() });
        assert_eq!(short.len(), 2, "{short:?}");
        assert!(short[0].contains("still swinging") && short[0].contains("4043"), "{short:?}");
        assert!(short[1].contains("shorter than one period") && short[1].contains("5362"));
        // 957 s after settling the envelope is 1°·e^(−0.39) = 0.68°: a short window counts.
        let window_only = warnings(&Inputs { window_s: Some([5000.0, 6000.0]), ..settled() });
        assert_eq!(window_only.len(), 1, "{window_only:?}");
        assert!(window_only[0].contains("1000 s is shorter"), "{window_only:?}");
        assert!(window_only[0].contains("0.68°"), "{window_only:?}");
        // 6757 s after it, 0.06°: the same short window does not.
        assert!(warnings(&Inputs { window_s: Some([10800.0, 11800.0]), ..settled() }).is_empty());
        let undamped = Inputs { settling_time_s: None, ..settled() };
        assert!(warnings(&undamped).is_empty());
        let turn =
            warnings(&Inputs { manoeuvre: true, window_s: Some([600.0, 1200.0]), ..settled() });
        assert_eq!(turn.len(), 1);
        assert!(turn[0].contains("manoeuvres"));
        let none = warnings(&Inputs { window_s: None, ..settled() });
        assert!(none[0].starts_with("no estimate"));
    }
}
