//! The master's clock against the rig's steps (docs/fmu.md#stepping): `fmi2DoStep(t, h)` is
//! taken to the rig step nearest the target time `t + h`, never counted from `h` alone, so a
//! master whose times are rounded (whole nanoseconds, a float sum `t += h`) never accumulates
//! its rounding into the rig's steps, and the run is `rig run`'s step for step.

/// How far (in rig steps) a communication point may lie from a whole rig step: 1e-3 of a step.
/// It admits every clock whose rounding is below it — whole nanoseconds (at most 0.5 ns, 1.5e-7
/// of a 300-Hz step), whole microseconds for steps of 0.5 ms and more, a float sum `t += h`
/// over any run (its error grows as N·ulp(t), 1e-9 of a step after 1e7 steps) — and refuses a
/// step that is not a whole number of rig steps (1.5 steps, or a 4-ms step on a 300-Hz rig).
pub const WHOLE_STEP_TOLERANCE: f64 = 1e-3;

/// Rig steps to take in `fmi2DoStep(current_s, h_s)` from `done` steps of `dt_s` each, of a run
/// of `n_steps`: the step nearest `current_s + h_s`, less `done`. An error (the message for the
/// master's logger) when `current_s` is not the FMU's time, when `current_s + h_s` is not
/// within [`WHOLE_STEP_TOLERANCE`] of a whole step, when it is not after the FMU's time, or
/// when it lies past the run's end.
pub fn steps_to(
    current_s: f64,
    h_s: f64,
    done: u64,
    dt_s: f64,
    n_steps: u64,
) -> Result<u64, String> {
    let tol = WHOLE_STEP_TOLERANCE;
    let now_s = done as f64 * dt_s;
    if !(current_s.is_finite() && ((current_s / dt_s) - done as f64).abs() <= tol) {
        return Err(format!(
            "fmi2DoStep at currentCommunicationPoint {current_s} s, but the FMU is at {now_s} s \
             (step {done} of sim.timestep_s = {dt_s} s; a communication point may differ from \
             its rig step by {tol} of a step)"
        ));
    }
    if !(h_s.is_finite() && h_s > 0.0) {
        return Err(format!("communication step {h_s} s: must be a positive number of seconds"));
    }
    let target_s = current_s + h_s;
    let exact = target_s / dt_s;
    let n = exact.round();
    if (exact - n).abs() > tol {
        let (below, above) = (exact.floor(), exact.floor() + 1.0);
        return Err(format!(
            "communication point t + h = {current_s} s + {h_s} s = {target_s} s is {exact} rig \
             steps (sim.timestep_s = {dt_s} s), not a whole step: the nearest are step {below} \
             ({} s) and step {above} ({} s), and a communication point may differ from its \
             step by {tol} of a step",
            below * dt_s,
            above * dt_s
        ));
    }
    let n = n as u64;
    if n <= done {
        return Err(format!(
            "communication point t + h = {target_s} s is the FMU's own step {n} (t = {now_s} s): \
             a communication step of {h_s} s is less than half a rig step (sim.timestep_s = \
             {dt_s} s)"
        ));
    }
    if n > n_steps {
        return Err(format!(
            "fmi2DoStep from {current_s} s by {h_s} s goes past the run's end at sim.duration_s \
             = {} s",
            n_steps as f64 * dt_s
        ));
    }
    Ok(n - done)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 300.0;

    /// A master whose times are whole nanoseconds: every point rounded to the nanosecond maps
    /// to its own step, one step per call, over a 10-hour run (1.08e7 steps).
    #[test]
    fn whole_nanosecond_times_take_one_step_each() {
        let n_steps = 10_800_000;
        let ns = |k: u64| (k as f64 * DT * 1e9).round() * 1e-9;
        for k in (0..n_steps).step_by(9_973).chain([n_steps - 1]) {
            let (t, t1) = (ns(k), ns(k + 1));
            assert_eq!(steps_to(t, t1 - t, k, DT, n_steps), Ok(1), "at step {k}");
        }
    }

    /// The issue a fixed step from h alone had: h = 0.003333333 s is 0.9999999 steps, and
    /// from the target time it is one step; two whole steps at once are two.
    #[test]
    fn a_step_rounded_to_the_nanosecond_is_one_step() {
        assert_eq!(steps_to(0.0, 0.003333333, 0, DT, 100), Ok(1));
        assert_eq!(steps_to(DT, 0.006666667, 1, DT, 100), Ok(2));
    }

    /// A point between steps is refused with both neighbours and the tolerance named.
    #[test]
    fn a_point_between_steps_names_its_neighbours() {
        let e = steps_to(0.0, 1.5 * DT, 0, DT, 100).unwrap_err();
        assert!(
            e.contains("1.5 rig steps") && e.contains("step 1 ") && e.contains("step 2 "),
            "{e}"
        );
        assert!(e.contains("0.001 of a step"), "{e}");
        // Just inside and just outside the tolerance.
        assert_eq!(steps_to(0.0, (1.0 + 0.9e-3) * DT, 0, DT, 100), Ok(1));
        assert!(steps_to(0.0, (1.0 + 1.1e-3) * DT, 0, DT, 100).is_err());
    }

    /// The master's time must be the FMU's; a step may not end before the next rig step or
    /// past the run's end.
    #[test]
    fn wrong_times_and_ends_are_refused() {
        assert!(steps_to(0.5, DT, 0, DT, 100).unwrap_err().contains("but the FMU is at 0 s"));
        assert!(steps_to(0.0, 1e-9, 0, DT, 100).unwrap_err().contains("less than half a rig step"));
        assert!(steps_to(0.0, 0.0, 0, DT, 100).unwrap_err().contains("positive"));
        assert!(steps_to(0.0, 101.0 * DT, 0, DT, 100).unwrap_err().contains("past the run's end"));
        assert_eq!(steps_to(0.0, 100.0 * DT, 0, DT, 100), Ok(100));
    }
}
